#!/bin/sh
# A sender restarted with its clock set back (keyed run by hand): the coordinator is killed at
# repetition 3 and started again (it resumes from its journal) with its wall clock 60 s behind
# (LD_PRELOAD libwall_clock_offset.so). Its STARTs are outside the receivers' clock window, and
# the plant's and both agents' failure lines say so: the clock and by how much, not `replayed`
# with a hint about key files (as when the counter was per channel).
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
shim=$DLC_BIN/libwall_clock_offset.so
[ -f "$shim" ] || { echo "build wall_clock_offset first (target dlc_integration)" >&2; exit 1; }
skewed() { env LD_PRELOAD="$shim" DLC_TEST_WALL_CLOCK_OFFSET_S=-60 "$@"; }
behind=$(($(date +%s) - $(skewed date +%s)))
[ $behind -ge 59 ] && [ $behind -le 61 ] ||
  { echo "the wall clock shim does not work here (date is $behind s behind): skipped" >&2; exit 77; }
fresh_out
mkdir -p "$out/logs"
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set sample_time=0.004 --set repetitions=400 \
  --set axes.0.input_influence=0.099 --set axes.1.input_influence=0.077 --peer-timeout 3
"$DLC_BIN/dlc" keys --out "$out/keys" --axes 2 > "$out/keys.log"
keys=$out/keys

start_keyed_run "$keys" run "$@"
trap 'kill $plant $agent0 $agent1 $coordinator 2>/dev/null || true' EXIT
wait_for_rep 3
kill -KILL $coordinator
wait $coordinator 2>/dev/null || true
skewed "$DLC_BIN/coordinator" --scenario "$scenario" "$@" --keys "$keys/coordinator.key" \
  --out "$out/run" --no-plots > "$out/logs/coordinator_again.log" 2>&1 &
coordinator=$!
for pid in $plant $agent0 $agent1 $coordinator; do
  status=0
  wait "$pid" || status=$?
  [ $status -ne 0 ] || { tail -n 3 "$out"/logs/*.log; echo "a process ended well with a coordinator 60 s behind" >&2; exit 1; }
done
trap - EXIT

expect_line() {  # LOG TEXT: LOG's refusal line says TEXT, and nothing of key files
  line=$(grep 'refused for their authentication' "$out/logs/$1.log" | tail -n 1)
  echo "$1: $line"
  echo "$line" | grep -Eq "$2" || { cat "$out/logs/$1.log"; echo "$1 does not say '$2'" >&2; exit 1; }
  if echo "$line" | grep -q 'key file'; then
    echo "$1 blames the key files for a clock" >&2
    exit 1
  fi
}
skew='6[01]\.[0-9] s'
for log in plant agent0 agent1; do
  expect_line $log "most on DLC_REPETITION \([0-9]+ outside the clock window\).*its writer's clock is $skew behind this host's"
  # The silence line before it is the protocol's: the coordinator's messages stopped counting.
  grep -B1 'refused for their authentication' "$out/logs/$log.log" | head -n 1 | grep -q 'DLC_REPETITION' ||
    { cat "$out/logs/$log.log"; echo "$log's failure does not name DLC_REPETITION" >&2; exit 1; }
done
echo "a coordinator restarted 60 s behind: named by its clock and skew"
