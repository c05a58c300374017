#!/bin/sh
# Usage: process_restart_resumes.sh plant|coordinator [lockstep|batch] [noisy]
# SIGKILL the plant server or the coordinator in the middle of a run (twice, at different
# repetitions) and start it again with the same arguments: the run completes, and errors.csv
# equals `dlc simulate`'s to 1e-12 and history.csv equals it byte for byte.
#   plant: it keeps nothing; the coordinator's repeated START makes the new one run the
#     repetition again from step 0 (batch: collect the tables and play it again).
#   coordinator: it resumes from DIR/coordinator.journal at the first repetition not fully
#     recorded; while it is dead its CSVs already hold every repetition it recorded (checked
#     against simulate's first rows), and the journal is gone once the run has ended.
# batch: protocol.mode batch on the plant's clock at a quarter of real time, so that a kill
# lands while a table plays. noisy: measurement noise, a random disturbance, a load and
# saturating actuators (plant.noise, plant.load, limits.saturate_input): the restarted plant
# draws the same noise for the same repetition and sample, so the results are still simulate's. Example 1, a = 5, T = 0.004 (p = 250), as agent_restart_resumes.sh.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
victim=${1:-}
mode=${2:-lockstep}
noisy=${3:-}
case $victim in plant | coordinator) ;; *) echo "usage: $0 plant|coordinator [lockstep|batch]" >&2; exit 2 ;; esac
case $mode in lockstep | batch) ;; *) echo "usage: $0 plant|coordinator [lockstep|batch]" >&2; exit 2 ;; esac
fresh_out
mkdir -p "$out/logs" "$out/memory"
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
# C_i B_i of Example 1 (C_i, B_i = 1), given to every process alike (dlc launch computes it).
set -- --set plant.coupling=5 --set sample_time=0.004 --set repetitions=30 \
  --set "plots.repetitions=[1,30]" \
  --set axes.0.input_influence=0.099 --set axes.1.input_influence=0.077
[ "$mode" = lockstep ] || set -- "$@" --set protocol.mode=batch --set protocol.time_scale=0.25
case $noisy in
  '') ;;
  noisy) set -- "$@" --set plant.noise.seed=31 --set "plant.noise.output_std=[0.003,0.002]" \
    --set plant.noise.disturbance_std=0.05 --set plant.load.amplitude=0.2 \
    --set plant.load.frequency=2 --set "limits.saturate_input=[1.2,0.9]" ;;
  *) echo "usage: $0 plant|coordinator [lockstep|batch] [noisy]" >&2; exit 2 ;;
esac
simulate "$out" "$scenario" "$@"
# Every process is given the run's session, as dlc launch does; the restarted one too.
set -- "$@" --session 737373

start_plant() {
  "$DLC_BIN/plant_server" --scenario "$scenario" "$@" >> "$out/logs/plant.log" 2>&1 &
  plant=$!
}
start_coordinator() {
  "$DLC_BIN/coordinator" --scenario "$scenario" "$@" --out "$out/distributed" --no-plots \
    >> "$out/logs/coordinator.log" 2>&1 &
  coordinator=$!
}
start_plant "$@"
"$DLC_BIN/axis_agent" --scenario "$scenario" "$@" --axis 0 --memory "$out/memory" \
  > "$out/logs/agent0.log" 2>&1 &
agent0=$!
"$DLC_BIN/axis_agent" --scenario "$scenario" "$@" --axis 1 --memory "$out/memory" \
  > "$out/logs/agent1.log" 2>&1 &
agent1=$!
start_coordinator "$@"
trap 'kill $plant $agent0 $agent1 $coordinator 2>/dev/null || true' EXIT

kills=0
for at in 5 17; do
  wait_for_rep $at
  sleep 0.02  # into the next repetition
  if [ "$victim" = plant ]; then
    kill -KILL $plant
    wait $plant 2>/dev/null || true
  else
    kill -KILL $coordinator
    wait $coordinator 2>/dev/null || true
  fi
  kills=$((kills + 1))
  done_reps=$(progress)
  echo "killed $victim after $done_reps repetitions"
  if [ "$victim" = coordinator ]; then
    # What was done is on disk while the coordinator is dead: at least the repetitions it
    # reported, each row equal to simulate's.
    rows=$(($(wc -l < "$out/distributed/errors.csv") - 1))
    [ $((rows / 2)) -ge "$done_reps" ] ||
      { echo "errors.csv holds $rows rows after $done_reps repetitions" >&2; exit 1; }
    head -n $((2 * done_reps + 1)) "$out/simulate/errors.csv" > "$out/simulate_so_far.csv"
    head -n $((2 * done_reps + 1)) "$out/distributed/errors.csv" > "$out/distributed_so_far.csv"
    "$here/compare_errors.sh" "$out/simulate_so_far.csv" "$out/distributed_so_far.csv"
    [ -s "$out/distributed/coordinator.journal" ] || { echo "no journal after the kill" >&2; exit 1; }
  fi
  sleep 0.3
  if [ "$victim" = plant ]; then start_plant "$@"; else start_coordinator "$@"; fi
done

finish_run

if [ "$victim" = plant ]; then
  starts=$(grep -c '^plant_server: example1' "$out/logs/plant.log" || true)
  [ "$starts" -eq $((kills + 1)) ] || { echo "expected $((kills + 1)) plant starts, saw $starts" >&2; grep -h '^plant_server' "$out/logs/plant.log" >&2; exit 1; }
else
  resumed=$(grep -c 'coordinator: resuming from' "$out/logs/coordinator.log" || true)
  grep 'coordinator: resuming from' "$out/logs/coordinator.log"
  [ "$resumed" -eq $kills ] || { echo "expected $kills resumed coordinators, saw $resumed" >&2; exit 1; }
  [ ! -e "$out/distributed/coordinator.journal" ] || { echo "the finished run left its journal" >&2; exit 1; }
fi
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/distributed/errors.csv"
cmp "$out/simulate/history.csv" "$out/distributed/history.csv"
echo "history.csv: byte-identical to dlc simulate's"
cat "$out/distributed/plant_stats.csv"
echo "$mode${noisy:+ $noisy}: $victim killed $kills times and restarted: results unchanged"
