#!/bin/sh
# Usage: launch_resumes.sh INT|KILL
# `dlc launch` stopped in the middle of a run (SIGINT as Ctrl-C sends; SIGKILL of dlc launch
# alone, its processes then ending on their own) and `dlc launch --resume` with the same
# arguments: the run completes from its journal and errors.csv equals `dlc simulate`'s to 1e-12.
# Then the folder, holding a completed run: --resume says so (exit 0, files unchanged), a
# fresh launch is refused (files unchanged), --force clears it in full (a stale plot of a third
# axis included) and runs again; a folder holding a file of no dlc run is refused, nothing
# deleted. Example 1, a = 5, T = 0.004, 40 repetitions, lock-step.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
signal=${1:-}
case $signal in INT | KILL) ;; *) echo "usage: $0 INT|KILL" >&2; exit 2 ;; esac
fresh_out
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set sample_time=0.004 --set repetitions=40 --no-plots
simulate "$out" "$scenario" "$@"
run=$out/launch

: > "$out/first.log"  # emptied first: an earlier run's log would pass for this one's
"$DLC_BIN/dlc" launch "$scenario" "$@" --out "$run" > "$out/first.log" 2>&1 &
launch=$!
wait_for_launch "$out/first.log" '^rep  *5/40'
kill -$signal $launch
status=0
wait $launch || status=$?
if [ "$signal" = INT ]; then
  [ $status -eq 130 ] || { echo "dlc launch exit $status, expected 130" >&2; cat "$out/first.log" >&2; exit 1; }
  grep -F "dlc launch: to continue the run where it stopped: dlc launch --resume with the same arguments (--out $run)" \
    "$out/first.log" || { cat "$out/first.log" >&2; exit 1; }
  grep -F "run dlc launch --resume with the same arguments to continue it from $run/coordinator.journal" \
    "$run/logs/coordinator.log" || { cat "$run/logs/coordinator.log" >&2; exit 1; }
fi
# Its processes end (SIGTERM when dlc launch dies): the folder is free once the coordinator's
# lock is released (bounded: 20 s).
i=0
until flock -n "$run" true; do
  i=$((i + 1))
  [ $i -lt 200 ] || { echo "the interrupted run's processes still hold $run after 20 s" >&2; exit 1; }
  sleep 0.1
done
[ -s "$run/coordinator.journal" ] || { echo "no journal to resume from" >&2; exit 1; }
done_reps=$(($(wc -l < "$run/errors.csv") / 2))
echo "stopped by SIG$signal after $done_reps of 40 repetitions"

expect_exit fresh_on_interrupted 1 "holds an interrupted run (coordinator.journal): continue it with dlc launch --resume" \
  "$DLC_BIN/dlc" launch "$scenario" "$@" --out "$run"
run_logged "$out/resumed.log" "$DLC_BIN/dlc" launch "$scenario" "$@" --out "$run" --resume
grep -F "dlc launch: resuming the run in $run" "$out/resumed.log"
grep -F "coordinator: resuming from $run/coordinator.journal" "$run/logs/coordinator.log" ||
  { cat "$run/logs/coordinator.log" >&2; exit 1; }
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$run/errors.csv"
echo "resumed: errors.csv equal to dlc simulate's"

# --- the folder of a completed run ---------------------------------------------------------------
mkdir -p "$out/before"
cp -p "$run"/*.csv "$out/before/"
expect_same_files() {
  for file in "$out"/before/*; do
    cmp "$file" "$run/$(basename "$file")" || { echo "$(basename "$file") changed by $1" >&2; exit 1; }
  done
}
expect_exit resume_completed 0 "holds a completed run (coordinator.completed): nothing to resume" \
  "$DLC_BIN/dlc" launch "$scenario" "$@" --out "$run" --resume
expect_same_files "--resume of a completed run"
expect_exit fresh_on_completed 1 "holds the results of an earlier run" \
  "$DLC_BIN/dlc" launch "$scenario" "$@" --out "$run"
expect_same_files "a fresh launch refused"
echo "stale" > "$run/error_history_axis2.svg"  # as a 3-axis run would have left it
run_logged "$out/forced.log" "$DLC_BIN/dlc" launch "$scenario" --set plant.coupling=5 \
  --set sample_time=0.004 --set repetitions=3 --no-plots --out "$run" --force
grep -F "dlc launch: --force: cleared $run of an earlier run (deleted axes.csv, config, coordinator.completed, error_history_axis2.svg, errors.csv, history.csv, logs, memory, plant_stats.csv)" \
  "$out/forced.log" || { cat "$out/forced.log" >&2; exit 1; }
[ ! -e "$run/error_history_axis2.svg" ] || { echo "--force left a stale plot" >&2; exit 1; }
rows=$(($(wc -l < "$run/errors.csv") - 1))
[ $rows -eq 6 ] || { echo "after --force errors.csv has $rows rows, not 3 repetitions'" >&2; exit 1; }

expect_exit resume_nothing 1 "holds no interrupted run (no coordinator.journal): run without --resume" \
  "$DLC_BIN/dlc" launch "$scenario" "$@" --out "$out/empty" --resume
mkdir -p "$out/mine"
echo "notes" > "$out/mine/notes.txt"
expect_exit foreign_folder 1 "holds notes.txt, not of a dlc run: give an empty or new folder" \
  "$DLC_BIN/dlc" launch "$scenario" "$@" --out "$out/mine" --force
[ "$(ls -A "$out/mine")" = notes.txt ] || { echo "a foreign folder was changed: $(ls "$out/mine")" >&2; exit 1; }
echo "launch --resume after SIG$signal: equal to dlc simulate; reused folders refused or cleared in full"
