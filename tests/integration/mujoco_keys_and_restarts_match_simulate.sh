#!/bin/sh
# A MuJoCo plant (the MJCF polar robot over 5 s, p = 50, so that a repetition lasts long enough
# to be cut; 16 repetitions, lock-step) over real processes with a key set, through what
# can interrupt a run, still equals `dlc simulate` bit for bit (errors.csv to compare_errors.sh,
# history.csv byte for byte):
#   1. the files of `dlc split` (the model file copied beside plant.yaml), each process with its
#      file of one `dlc keys` set, started by hand: plant_server SIGKILLed and started again
#      (it keeps nothing; the coordinator's START makes it run the repetition again), then
#      axis_agent 1 SIGKILLed and started again on its --memory.
#   2. `dlc launch --keys` SIGKILLed (its processes end on their own), then `dlc launch --resume
#      --keys` with the same arguments: the coordinator resumes from its journal.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
mkdir -p "$out/logs" "$out/memory"
scenario=$DLC_SOURCE_DIR/scenarios/mujoco_polar_robot.yaml
set -- --set duration=5 --set repetitions=16
simulate "$out" "$scenario" "$@" --no-plots
"$DLC_BIN/dlc" keys --out "$out/keys" --axes 2 > "$out/keys.log"
keys=$out/keys

# --- 1. by hand from dlc split: the plant, then an agent, killed and restarted ----------------
run_logged "$out/split.log" "$DLC_BIN/dlc" split "$scenario" "$@" --out "$out/split"
[ -s "$out/split/polar_robot.xml" ] || { echo "dlc split did not copy the model file" >&2; exit 1; }
session="--session 424242"
start_plant() {
  "$DLC_BIN/plant_server" --config "$out/split/plant.yaml" --keys "$keys/plant.key" $session \
    >> "$out/logs/plant.log" 2>&1 &
  plant=$!
}
start_agent() {
  "$DLC_BIN/axis_agent" --config "$out/split/axis$1.yaml" --keys "$keys/axis$1.key" $session \
    --memory "$out/memory" >> "$out/logs/agent$1.log" 2>&1 &
  eval "agent$1=\$!"
}
start_plant
start_agent 0
start_agent 1
"$DLC_BIN/coordinator" --config "$out/split/coordinator.yaml" --keys "$keys/coordinator.key" \
  $session --out "$out/distributed" --no-plots > "$out/logs/coordinator.log" 2>&1 &
coordinator=$!
trap 'kill $plant $agent0 $agent1 $coordinator 2>/dev/null || true' EXIT

wait_for_rep 4
sleep 0.05  # into the next repetition
kill -KILL $plant
wait $plant 2>/dev/null || true
echo "killed plant_server after $(progress) repetitions"
sleep 0.3
start_plant
wait_for_rep 9
sleep 0.05
kill -KILL $agent1
wait $agent1 2>/dev/null || true
echo "killed axis_agent 1 after $(progress) repetitions"
sleep 0.3
start_agent 1

finish_run
starts=$(grep -c '^plant_server: mujoco_polar_robot' "$out/logs/plant.log" || true)
[ "$starts" -eq 2 ] || { echo "expected 2 plant starts, saw $starts" >&2; cat "$out/logs/plant.log" >&2; exit 1; }
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/distributed/errors.csv"
cmp "$out/simulate/history.csv" "$out/distributed/history.csv"
echo "split files and keys, plant and agent killed and restarted: equal to dlc simulate's"

# --- 2. dlc launch --keys, SIGKILLed, then --resume ---------------------------------------------
run=$out/launch
: > "$out/first.log"  # emptied first: an earlier run's log would pass for this one's
"$DLC_BIN/dlc" launch "$scenario" "$@" --no-plots --keys "$keys" --out "$run" > "$out/first.log" 2>&1 &
launch=$!
wait_for_launch "$out/first.log" '^rep  *5/16'
kill -KILL $launch
wait $launch 2>/dev/null || true
i=0
until flock -n "$run" true; do  # its processes end on their own (bounded: 20 s)
  i=$((i + 1))
  [ $i -lt 200 ] || { echo "the killed run's processes still hold $run after 20 s" >&2; exit 1; }
  sleep 0.1
done
[ -s "$run/coordinator.journal" ] || { echo "no journal to resume from" >&2; exit 1; }
echo "dlc launch killed after $(($(wc -l < "$run/errors.csv") / 2)) of 16 repetitions"
run_logged "$out/resumed.log" "$DLC_BIN/dlc" launch "$scenario" "$@" --no-plots --keys "$keys" \
  --out "$run" --resume
grep -F "coordinator: resuming from $run/coordinator.journal" "$run/logs/coordinator.log" ||
  { cat "$run/logs/coordinator.log" >&2; exit 1; }
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$run/errors.csv"
cmp "$out/simulate/history.csv" "$run/history.csv"
echo "dlc launch --keys killed and resumed from its journal: equal to dlc simulate's"
