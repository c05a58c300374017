#!/bin/sh
# Every agent identifies its own C_iB_i at once (axes.N.input_influence: identify), over real
# processes in lock-step (plant_server, two axis_agents from the files of `dlc split`, the
# coordinator, over udpm in this private network namespace): the agents' files hold no
# model-derived number, axis_agent 1 is SIGKILLed in the middle of the identification, in its
# refinement and after it and restarted with its --memory, and errors.csv and history.csv equal
# `dlc simulate`'s byte for byte; each agent prints the estimate and the gain simulate prints. Then
# the same in protocol.mode batch, through dlc launch.
# Example 1, a = 5, T = 0.004 (p = 250) so that a repetition takes long enough to be cut.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
mkdir -p "$out/logs" "$out/memory"
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set sample_time=0.004 --set repetitions=12 \
  --set "plots.repetitions=[1,12]" \
  --set axes.0.input_influence=identify --set axes.1.input_influence=identify \
  --set axes.1.probe=0.5

simulate "$out" "$scenario" "$@" --no-plots
run_logged "$out/split.log" "$DLC_BIN/dlc" split "$scenario" "$@" --out "$out/split"

# No model-derived number reaches an agent: its file says identify, and nothing else of C_iB_i.
for i in 0 1; do
  file=$out/split/axis$i.yaml
  grep -q 'input_influence: identify' "$file" ||
    { echo "axis$i.yaml does not ask for identification:" >&2; cat "$file" >&2; exit 1; }
  if grep -Eq 'input_influence: *[-+.0-9]|gain:' "$file"; then
    echo "axis$i.yaml holds a model-derived number:" >&2
    cat "$file" >&2
    exit 1
  fi
done
grep -q 'input_influence: identify' "$out/split/plant.yaml"
echo "axis0.yaml and axis1.yaml hold no input_influence but identify"

agent() {
  "$DLC_BIN/axis_agent" --config "$out/split/axis$1.yaml" --memory "$out/memory" \
    >> "$out/logs/agent$1.log" 2>&1 &
}
"$DLC_BIN/plant_server" --config "$out/split/plant.yaml" > "$out/logs/plant.log" 2>&1 &
plant=$!
agent 0
agent0=$!
agent 1
agent1=$!
"$DLC_BIN/coordinator" --config "$out/split/coordinator.yaml" --out "$out/distributed" \
  > "$out/logs/coordinator.log" 2>&1 &
coordinator=$!
trap 'kill $plant $agent0 $agent1 $coordinator 2>/dev/null || true' EXIT

# Waits until axis_agent 1 has saved repetition $1 learned (its memory slots say so), at most
# 60 s: the kill then lands in repetition $1 + 1.
wait_for_learned() {
  i=0
  until grep -qs "^completed_repetitions $1\$" "$out/memory/axis1.learned.a" "$out/memory/axis1.learned.b"; do
    i=$((i + 1))
    [ $i -lt 6000 ] || { echo "axis_agent 1 never learned repetition $1" >&2; exit 1; }
    kill -0 $coordinator 2>/dev/null || { cat "$out/logs/coordinator.log"; exit 1; }
    sleep 0.01
  done
}

# After the reference repetition (its probe under way), with the refining probe under way
# (repetition 6), then after the identification.
for at in 1 5 8; do
  wait_for_learned $at
  kill -KILL $agent1
  wait $agent1 2>/dev/null || true
  echo "killed axis_agent 1 after $(progress) repetitions"
  sleep 0.3
  agent 1
  agent1=$!
done

finish_run

"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/distributed/errors.csv" 0
cmp "$out/simulate/errors.csv" "$out/distributed/errors.csv"
cmp "$out/simulate/history.csv" "$out/distributed/history.csv"
echo "errors.csv and history.csv: byte-identical to dlc simulate's"

# Each agent printed the line simulate printed: the same estimate, uncertainty and gain.
for i in 0 1; do
  line=$(sed -n "s/^dlc simulate: \(axis $i: identified .*\)/\1/p" "$out/simulate.log")
  [ -n "$line" ] || { echo "simulate printed no identification of axis $i" >&2; exit 1; }
  grep -qF "axis_agent $i: $line" "$out/logs/agent$i.log" ||
    { echo "axis_agent $i did not print '$line':" >&2; cat "$out/logs/agent$i.log" >&2; exit 1; }
  echo "$line"
done
# The agent restarted mid-identification said so, the one restarted after it gave the estimate
# from its memory, and its end-of-run report holds it.
grep -q 'identifying C_iB_i from its own input and output, 1 repetition done' "$out/logs/agent1.log" ||
  { echo "the agent restarted mid-identification did not resume it:" >&2; cat "$out/logs/agent1.log" >&2; exit 1; }
grep -q '^axis_agent 1: axis 1: estimated C_1B_1 = .* to be refined' "$out/logs/agent1.log" ||
  { echo "the agent restarted mid-refinement did not resume it:" >&2
    cat "$out/logs/agent1.log" >&2; exit 1; }
[ "$(grep -c '^axis_agent 1: axis 1: identified' "$out/logs/agent1.log")" -ge 2 ] ||
  { echo "the agent restarted after the identification did not restore it:" >&2; cat "$out/logs/agent1.log" >&2; exit 1; }
grep 'restart requests.*identified' "$out/logs/agent1.log" | tail -n 1
echo "identified over processes as in dlc simulate, across two restarts"

# protocol.mode batch (the probe goes out in the agents' tables): simulate's errors.csv too.
simulate "$out/batch" "$scenario" "$@" --no-plots
launch "$out/batch" "$DLC_BIN/dlc" launch "$scenario" "$@" --set protocol.mode=batch \
  --set protocol.time_scale=0
expect_same_errors "$out/batch"
grep -q "axis 1: identified C_1B_1 = .* (probe 0.5 on u(0))" "$out"/batch/launch/logs/*1*.log
echo "batch: errors.csv equals dlc simulate's"
