#!/bin/sh
# Ctrl-C in the middle of `dlc launch` (SIGINT to it, as a terminal sends): every process stops,
# exit 130, and the repetitions done are kept: errors.csv and history.csv hold k complete
# repetitions (0 < k < the run's), equal to the first k of `dlc simulate`'s to 1e-12, and the
# coordinator and launch say where they are and that they are partial.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set sample_time=0.002 --set repetitions=400 --no-plots

mkdir -p "$out/launch"
: > "$out/launch.log"  # emptied first: an earlier run's log would pass for this one's
"$DLC_BIN/dlc" launch "$scenario" "$@" --out "$out/launch" > "$out/launch.log" 2>&1 &
launch=$!
# Interrupt once a few repetitions are done (bounded: 60 s).
wait_for_launch "$out/launch.log" '^rep  *5/400'
kill -INT $launch
status=0
wait $launch || status=$?
[ $status -eq 130 ] || { echo "dlc launch exit $status, expected 130" >&2; cat "$out/launch.log" >&2; exit 1; }
grep -q "dlc launch: partial results (the repetitions done) in" "$out/launch.log" ||
  { cat "$out/launch.log" >&2; exit 1; }
grep -q "coordinator: partial results: [0-9]* of 400 repetitions" "$out/launch/logs/coordinator.log" ||
  { cat "$out/launch/logs/coordinator.log" >&2; exit 1; }

rows=$(($(wc -l < "$out/launch/errors.csv") - 1))
done_reps=$((rows / 2))
[ $((done_reps * 2)) -eq $rows ] && [ $done_reps -ge 5 ] && [ $done_reps -lt 400 ] ||
  { echo "errors.csv has $rows rows: not 5..399 complete repetitions of 2 axes" >&2; exit 1; }
[ ! -e "$out/launch/error_per_repetition.svg" ] || { echo "plots of a partial run" >&2; exit 1; }

simulate "$out" "$scenario" --set plant.coupling=5 --set sample_time=0.002 \
  --set repetitions=$done_reps --no-plots
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/launch/errors.csv"
history_rows=$(($(wc -l < "$out/launch/history.csv") - 1))
[ $history_rows -eq $((done_reps * 2 * 501)) ] ||
  { echo "history.csv has $history_rows rows, expected $((done_reps * 2 * 501))" >&2; exit 1; }
echo "interrupted after $done_reps of 400 repetitions: kept, equal to dlc simulate's"
