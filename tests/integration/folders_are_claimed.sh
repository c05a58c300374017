#!/bin/sh
# Output and memory folders that cannot be shared or lost, over real processes (Example 1,
# a = 5, T = 0.004, lock-step, 8 repetitions):
#   1. while a coordinator runs on --out, a second coordinator and dlc simulate on it are
#      refused at start naming its PID; a second axis_agent 0 on a --memory likewise;
#   2. the run completes equal to dlc simulate's; the coordinator started again with the same
#      arguments says the run is complete and exits 0 at once, every file byte for byte as it
#      was; with other arguments it is refused (files unchanged); --force runs it again, equal;
#   3. a read-only --out, a read-only --memory and a full --out are found at start (before any
#      peer is needed), naming the folder and errno; a disk that fills mid-run stops the
#      coordinator with errno and a partial-results line (as root: tmpfs mounts in a mount
#      namespace; else that part is skipped and said so).
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
mkdir -p "$out/logs"
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set sample_time=0.004 --set repetitions=8 \
  --set axes.0.input_influence=0.099 --set axes.1.input_influence=0.077
simulate "$out" "$scenario" "$@" --no-plots
session="--session 515151"  # every process of the run is given it, as dlc launch does

start_peers() {  # plant and agents, with the agents' memory in $1
  memory=$1
  shift
  "$DLC_BIN/plant_server" --scenario "$scenario" "$@" $session > "$out/logs/plant.log" 2>&1 &
  plant=$!
  "$DLC_BIN/axis_agent" --scenario "$scenario" "$@" $session --axis 0 --memory "$memory" \
    > "$out/logs/agent0.log" 2>&1 &
  agent0=$!
  "$DLC_BIN/axis_agent" --scenario "$scenario" "$@" $session --axis 1 --memory "$memory" \
    > "$out/logs/agent1.log" 2>&1 &
  agent1=$!
}
wait_peers() {
  wait $plant || true
  wait $agent0 || true
  wait $agent1 || true
}

# --- 1. one process per folder -----------------------------------------------------------------
start_peers "$out/memory" "$@"
"$DLC_BIN/coordinator" --scenario "$scenario" "$@" $session --out "$out/run" --no-plots \
  > "$out/logs/coordinator.log" 2>&1 &
coordinator=$!
trap 'kill $plant $agent0 $agent1 $coordinator 2>/dev/null || true' EXIT
wait_for_rep 1
# The run held still while the others try (its plant stopped, well within --peer-timeout), so
# that it cannot end before they are refused.
kill -STOP $plant
expect_exit second_coordinator 1 "--out $out/run is in use by process $coordinator" \
  "$DLC_BIN/coordinator" --scenario "$scenario" "$@" $session --out "$out/run" --no-plots
expect_exit simulate_on_it 1 "--out $out/run is in use by process $coordinator" \
  "$DLC_BIN/dlc" simulate "$scenario" "$@" --out "$out/run"
expect_exit second_agent 1 "--memory $out/memory is in use by process $agent0" \
  "$DLC_BIN/axis_agent" --scenario "$scenario" "$@" $session --axis 0 --memory "$out/memory"
kill -CONT $plant
status=0
wait $coordinator || status=$?
wait_peers
trap - EXIT
[ $status -eq 0 ] || { tail -n 5 "$out"/logs/*.log; exit 1; }
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/run/errors.csv"
rows=$(($(wc -l < "$out/run/errors.csv") - 1))
[ $rows -eq 16 ] || { echo "errors.csv has $rows rows, not 16: written twice?" >&2; exit 1; }
[ -s "$out/run/coordinator.completed" ] || { echo "no completed record" >&2; exit 1; }
echo "one coordinator wrote $out/run: $rows rows, equal to dlc simulate's"

# --- 2. a completed run is kept; --force runs it again ------------------------------------------
mkdir -p "$out/before"
cp -p "$out"/run/*.csv "$out/run/coordinator.completed" "$out/before/"
expect_same_files() {
  for file in "$out"/before/*; do
    cmp "$file" "$out/run/$(basename "$file")" ||
      { echo "$(basename "$file") changed by $1" >&2; exit 1; }
  done
}
start=$(date +%s)
expect_exit completed_again 0 "holds this run, completed (8 of 8 repetitions" \
  "$DLC_BIN/coordinator" --scenario "$scenario" "$@" $session --out "$out/run" --no-plots
# At once: not after a --peer-timeout (10 s) of waiting for a plant that is gone.
[ $(($(date +%s) - start)) -lt 5 ] || { echo "the completed run's coordinator waited" >&2; exit 1; }
expect_same_files "the coordinator started again"
expect_exit completed_other_run 1 "the record of a completed run of another run (repetitions 8 there, 9 here)" \
  "$DLC_BIN/coordinator" --scenario "$scenario" "$@" $session --set repetitions=9 --out "$out/run" --no-plots
expect_same_files "a coordinator of another run"
grep -F -- "--force" "$out/completed_other_run.log" > /dev/null ||
  { echo "the refusal does not name --force" >&2; exit 1; }

# Results without a journal (dlc simulate's) are no run to resume or replace unasked.
cp "$out/simulate/errors.csv" "$out/simulate_errors.csv"
expect_exit results_without_journal 1 "$out/simulate/errors.csv: results of another run (no coordinator.journal beside them); give another --out, or add --force" \
  "$DLC_BIN/coordinator" --scenario "$scenario" "$@" $session --out "$out/simulate" --no-plots
cmp "$out/simulate_errors.csv" "$out/simulate/errors.csv"
[ ! -e "$out/simulate/coordinator.journal" ] || { echo "a refused coordinator left a journal" >&2; exit 1; }

start_peers "$out/memory_again" "$@"
trap 'kill $plant $agent0 $agent1 2>/dev/null || true' EXIT
status=0
"$DLC_BIN/coordinator" --scenario "$scenario" "$@" $session --out "$out/run" --no-plots --force \
  > "$out/logs/forced.log" 2>&1 || status=$?
wait_peers
trap - EXIT
[ $status -eq 0 ] || { tail -n 5 "$out"/logs/*.log; exit 1; }
grep -F "coordinator: --force: deleted axes.csv, coordinator.completed, errors.csv, history.csv, plant_stats.csv in $out/run" \
  "$out/logs/forced.log" || { cat "$out/logs/forced.log" >&2; exit 1; }
grep -q '^rep  *8/8' "$out/logs/forced.log" || { echo "--force did not run it again" >&2; exit 1; }
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/run/errors.csv"
echo "--force: run again, equal to dlc simulate's"

# --- 3. folders that cannot be written, found at start ------------------------------------------
# unshare -m sh -c "$in_tmpfs" sh OPTIONS DIR fill|- COMMAND...: COMMAND in a mount namespace of
# its own with a tmpfs mounted at DIR (mount -o OPTIONS), first filled to its last block with
# `fill`.
in_tmpfs='mount -t tmpfs -o "$1" tmpfs "$2" &&
  { [ "$3" != fill ] || dd if=/dev/zero of="$2/fill" bs=4k 2>/dev/null || true; } &&
  shift 3 && exec "$@"'
if [ "$(id -u)" -ne 0 ] || ! unshare -m true 2>/dev/null; then
  echo "not root or no mount namespaces: the read-only and full folders are not tried here"
else
  erofs="Read-only file system"
  enospc="No space left on device"
  mkdir -p "$out/ro_out" "$out/ro_memory" "$out/full_out" "$out/full_sim" "$out/small_out"
  expect_exit read_only_out 1 "--out $out/ro_out: cannot create a file in it: $erofs" \
    unshare -m sh -c "$in_tmpfs" sh ro,size=1m "$out/ro_out" - \
    "$DLC_BIN/coordinator" --scenario "$scenario" "$@" $session --out "$out/ro_out"
  expect_exit read_only_memory 1 "--memory $out/ro_memory: cannot create its lock file $out/ro_memory/axis0.lock: $erofs" \
    unshare -m sh -c "$in_tmpfs" sh ro,size=1m "$out/ro_memory" - \
    "$DLC_BIN/axis_agent" --scenario "$scenario" "$@" $session --axis 0 --memory "$out/ro_memory"
  expect_exit full_out 1 "--out $out/full_out: cannot write a file in it: $enospc" \
    unshare -m sh -c "$in_tmpfs" sh size=64k "$out/full_out" fill \
    "$DLC_BIN/coordinator" --scenario "$scenario" "$@" $session --out "$out/full_out"
  expect_exit full_simulate 1 "--out $out/full_sim: cannot write a file in it: $enospc" \
    unshare -m sh -c "$in_tmpfs" sh size=64k "$out/full_sim" fill \
    "$DLC_BIN/dlc" simulate "$scenario" "$@" --out "$out/full_sim"
  # A disk that fills mid-run: the coordinator stops with the file and errno, and says where
  # the repetitions done are (its --out a 128 KiB tmpfs: about two repetitions' journal and CSVs).
  start_peers "$out/memory_full" "$@"
  trap 'kill $plant $agent0 $agent1 2>/dev/null || true' EXIT
  expect_exit fills_mid_run 1 "$enospc" \
    unshare -m sh -c "$in_tmpfs" sh size=128k "$out/small_out" - \
    "$DLC_BIN/coordinator" --scenario "$scenario" "$@" $session --out "$out/small_out" --no-plots
  kill $plant $agent0 $agent1 2>/dev/null || true
  wait_peers
  trap - EXIT
  grep -E "coordinator: partial results: [1-7] of 8 repetitions recorded in $out/small_out/coordinator.journal" \
    "$out/fills_mid_run.log" || { cat "$out/fills_mid_run.log" >&2; exit 1; }
  grep -q '^rep  *1/8' "$out/fills_mid_run.log" ||
    { echo "the disk filled before repetition 1: not mid-run" >&2; exit 1; }
  for log in read_only_out read_only_memory full_out; do
    ! grep -q "is plant_server running\|no START" "$out/$log.log" ||
      { echo "$log: found only after waiting for a peer" >&2; exit 1; }
  done
fi
echo "folders are claimed: shared ones refused, completed ones kept, unwritable ones found at start"
