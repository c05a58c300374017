#!/bin/sh
# A stranger's run heard before an agent knows its session (a coordinator of another T, with a
# session of its own, repeating its START) never stops the agent (docs/protocol.md §4.2): the
# agents, started without --session, keep waiting and then run their own run, whose errors.csv
# equals dlc simulate's. An agent whose own coordinator never comes fails after its timeout in
# the one-line error form (§10), naming what it heard instead. Real processes over udpm in this
# private namespace.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
scenario="$DLC_SOURCE_DIR/scenarios/example1.yaml"
run_logged "$out/split_a.log" "$DLC_BIN/dlc" split "$scenario" --set repetitions=3 --out "$out/a"
run_logged "$out/split_b.log" "$DLC_BIN/dlc" split "$scenario" --set sample_time=0.01 \
  --set duration=0.5 --out "$out/b"

pids=""
cleanup() { for pid in $pids; do kill "$pid" 2>/dev/null || true; done; }
trap cleanup EXIT

"$DLC_BIN/coordinator" --config "$out/b/coordinator.yaml" --session 777 --out "$out/stranger" \
  --peer-timeout 60 --no-plots > "$out/stranger.log" 2>&1 &
pids="$pids $!"
for axis in 0 1; do
  "$DLC_BIN/axis_agent" --config "$out/a/axis$axis.yaml" --peer-timeout 10 \
    > "$out/agent$axis.log" 2>&1 &
  eval "agent$axis=\$!"
  pids="$pids $!"
done
sleep 2  # 40 of the stranger's STARTs, four times the 0.5 s any refusal waits
for axis in 0 1; do
  eval "pid=\$agent$axis"
  kill -0 "$pid" 2>/dev/null ||
    { echo "a stranger's START stopped axis_agent $axis:" >&2; cat "$out/agent$axis.log" >&2; exit 1; }
done

"$DLC_BIN/plant_server" --config "$out/a/plant.yaml" --session 4242 --peer-timeout 10 \
  > "$out/plant.log" 2>&1 &
pids="$pids $!"
status=0
timeout 60 "$DLC_BIN/coordinator" --config "$out/a/coordinator.yaml" --session 4242 \
  --out "$out/run" --no-plots > "$out/coordinator.log" 2>&1 || status=$?
[ "$status" -eq 0 ] || { echo "our run: coordinator exit $status" >&2; cat "$out"/*.log >&2; exit 1; }
for axis in 0 1; do
  eval "pid=\$agent$axis"
  status=0
  wait "$pid" || status=$?
  [ "$status" -eq 0 ] || { echo "axis_agent $axis exit $status" >&2; cat "$out/agent$axis.log" >&2; exit 1; }
  counted=$(sed -n 's/.*, out of range \([0-9]*\),.*/\1/p' "$out/agent$axis.log" | tail -n 1)
  [ "${counted:-0}" -ge 20 ] ||
    { echo "axis_agent $axis counted ${counted:-no} STARTs of the stranger's out of range" >&2; exit 1; }
  echo "axis_agent $axis: ran its run; the stranger's messages: out of range $counted"
done
run_logged "$out/simulate.log" "$DLC_BIN/dlc" simulate "$scenario" --set repetitions=3 \
  --out "$out/simulate" --no-plots
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/run/errors.csv"

# Its own coordinator never heard: the runtime failure in the error form, naming the stranger.
expect_exit lonely_agent 1 "axis_agent 0: error: no START on DLC_REPETITION within 1 s: is the coordinator running (same --lcm-url)? (heard only: the coordinator runs p = 50 samples of T = 0.01 s in lockstep mode, this agent's configuration p = 50 of T = 0.02 s" \
  "$DLC_BIN/axis_agent" --config "$out/a/axis0.yaml" --peer-timeout 1
echo "a stranger's run stopped no agent; a lonely agent fails in the error form"
