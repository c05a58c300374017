#!/bin/sh
# A plant_server given the key file of another key set than the rest of the run (by hand, as an
# operator copying the wrong file): it refuses the coordinator's STARTs, and its failure line
# names both key sets, the other one and its own, with the fix, instead of blaming "its
# writer".
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
mkdir -p "$out/logs"
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set axes.0.input_influence=0.099 \
  --set axes.1.input_influence=0.077 --peer-timeout 2
"$DLC_BIN/dlc" keys --out "$out/run_keys" --axes 2 > "$out/keys.log"
"$DLC_BIN/dlc" keys --out "$out/old_keys" --axes 2 >> "$out/keys.log"
key_set() { sed -n 's/^key-set \([0-9a-f]*\)$/\1/p' "$1"; }
theirs=$(key_set "$out/run_keys/coordinator.key")
ours=$(key_set "$out/old_keys/plant.key")
[ -n "$theirs" ] && [ -n "$ours" ] && [ "$theirs" != "$ours" ] ||
  { echo "cannot read the key sets' ids" >&2; exit 1; }

plant_keys=$out/old_keys
start_keyed_run "$out/run_keys" run "$@"
trap 'kill $plant $agent0 $agent1 $coordinator 2>/dev/null || true' EXIT
status=0
wait $plant || status=$?
[ $status -ne 0 ] || { cat "$out/logs/plant.log"; echo "the plant ran with another key set" >&2; exit 1; }
for pid in $agent0 $agent1 $coordinator; do wait "$pid" || true; done
trap - EXIT
line=$(grep 'refused for their authentication' "$out/logs/plant.log" | tail -n 1)
echo "plant: $line"
want="were signed in key set $theirs (on DLC_REPETITION), this process holds key set $ours: give every process its file of one dlc keys set (--keys)"
echo "$line" | grep -qF "$want" || { cat "$out/logs/plant.log"; echo "the plant's line does not say: $want" >&2; exit 1; }
if echo "$line" | grep -q 'its writer run'; then
  echo "the plant still blames its writer" >&2
  exit 1
fi
echo "a plant of another key set: both key sets named"
