#!/bin/sh
# Runaway learning in a distributed run (issue 16), real processes over LCM. The chain of
# `dlc scenario chain --axes 4` with axis 0's gain 1e6 and no limits runs to numbers that are
# not finite; it used to count `rejected 200` and then blame a running agent (`no report on
# AXIS0_REPORT ... is axis_agent --axis 0 running?`). Now dlc launch warns before it starts,
# naming axes.0.gain; the first report that is not finite stops every process at once (exit 1,
# no peer timeout): the coordinator names the repetition, the axis and the fix, the agent says
# why it stopped, and the repetitions before are kept, equal to dlc simulate's (which stops at
# the same repetition), and dlc plot draws them. With axes.0.gain=20 the generated file's
# limits stop the run at limits.max_error. An early stop at the tolerance says so and plots its
# last repetition.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
scenario=$out/chain4.yaml
run_logged "$out/generate.log" "$DLC_BIN/dlc" scenario chain --axes 4 --out "$scenario"
set -- --set axes.0.gain=1e6 --set limits.max_error=0 --set limits.max_input=0 --no-plots

show() { cat "$out/launch.log" "$out"/launch/logs/*.log >&2; }
launch_that_fails "$scenario" "$@"
grep -q "^dlc launch: warning: learning will diverge: spectral radius [0-9.e+]* >= 1 because of axes.0.gain (axis 0's own loop" \
  "$out/launch.log" || { echo "no warning naming axes.0.gain" >&2; show; exit 1; }
line=$(grep "^coordinator: error: stopped at repetition [0-9]*, axis 0: rms(e) inf is not finite: learning runs away" \
  "$out/launch/logs/coordinator.log") || { echo "the coordinator does not say why" >&2; show; exit 1; }
case $line in
  *"(the report of axis_agent 0 on AXIS0_REPORT carries it)") ;;
  *) echo "the coordinator's line does not name the report: $line" >&2; exit 1 ;;
esac
# Stopped on the report itself: not after the peer timeout, blaming a running agent.
! grep -q "no report on AXIS0_REPORT" "$out/launch/logs/coordinator.log" ||
  { echo "blamed a running agent" >&2; show; exit 1; }
rep=$(echo "$line" | sed 's/^coordinator: error: stopped at repetition \([0-9]*\),.*/\1/')
grep -q "^axis_agent 0: stopped at repetition $rep, axis 0: rms(e) inf is not finite" \
  "$out/launch/logs/axis_agent0.log" || { echo "the agent does not say why it stopped" >&2; show; exit 1; }

# The repetitions before it, kept: dlc simulate stops at the same one and keeps the same rows.
status=0
"$DLC_BIN/dlc" simulate "$scenario" "$@" --out "$out/simulate" > "$out/simulate.log" 2>&1 || status=$?
[ $status -eq 1 ] || { echo "dlc simulate exit $status, expected 1" >&2; cat "$out/simulate.log" >&2; exit 1; }
grep -q "^dlc: error: stopped at repetition $rep, axis 0: rms(e) inf is not finite" "$out/simulate.log" ||
  { echo "dlc simulate stops elsewhere:" >&2; cat "$out/simulate.log" >&2; exit 1; }
rows=$(($(wc -l < "$out/launch/errors.csv") - 1))
[ $rows -eq $(((rep - 1) * 4)) ] ||
  { echo "errors.csv has $rows rows, expected $(((rep - 1) * 4))" >&2; exit 1; }
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/launch/errors.csv"
run_logged "$out/plot.log" "$DLC_BIN/dlc" plot "$out/launch"
[ -s "$out/launch/error_per_repetition.svg" ] || { echo "dlc plot drew nothing" >&2; exit 1; }
echo "gain 1e6: stopped at repetition $rep in $elapsed s, exit 1; $rows rows kept, equal to dlc simulate's, plotted"

# The issue's gain 20 (spectral radius 2): the generated limits stop it.
status=0
timeout 60 "$DLC_BIN/dlc" launch "$scenario" --set axes.0.gain=20 --no-plots --out "$out/limit" \
  > "$out/limit.log" 2>&1 || status=$?
[ $status -eq 1 ] || { echo "gain 20: dlc launch exit $status, expected 1" >&2; cat "$out/limit.log" >&2; exit 1; }
grep -q "^coordinator: error: stopped at repetition [0-9]*, axis 0: max|e| [0-9.e+]* is beyond limits.max_error 1000" \
  "$out/limit/logs/coordinator.log" || { cat "$out/limit.log" "$out/limit/logs/coordinator.log" >&2; exit 1; }
echo "gain 20: $(grep '^coordinator: error: stopped at' "$out/limit/logs/coordinator.log" | cut -c1-80)"

# An early stop at the tolerance (Example 1, rep 28 of 51) says so, and its plots draw rep 28.
run_logged "$out/tolerance.log" "$DLC_BIN/dlc" launch "$DLC_SOURCE_DIR/scenarios/example1.yaml" \
  --set tolerance=1e-3 --out "$out/tolerance"
grep -q "^coordinator: stopped at repetition 28 of 51: every axis's max|e| is below tolerance 0.001" \
  "$out/tolerance.log" || { echo "the early stop is not said" >&2; cat "$out/tolerance.log" >&2; exit 1; }
grep -q ">rep 28<" "$out/tolerance/error_history_axis0.svg" ||
  { echo "the plots do not draw the last repetition run (28)" >&2; exit 1; }
echo "tolerance: $(grep '^coordinator: stopped at' "$out/tolerance.log" | cut -c1-80); rep 28 plotted"
