#!/bin/sh
# A MuJoCo simulation that goes unstable over real processes (issue 18, item 5): the MJCF polar
# robot with axis 0's learning gain 1e12, in lock-step, whose input makes a later repetition's
# RK4 diverge. plant_server ends naming the repetition, the sample and the joint (its
# PlantFailure) and tells the coordinator (PLANT_STATUS FAILED), which ends the run at once
# naming where and keeping the repetitions done, equal to dlc simulate's (which stops at the
# same repetition and sample); the agents end naming the coordinator's abort. Before: the plant
# died on the exception and the coordinator blamed a silent plant after --peer-timeout. The
# run is over, not interrupted: the coordinator says what to change instead of --resume (which
# would repeat the failure), its journal is completed and dlc launch --resume says so.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
scenario="$DLC_SOURCE_DIR/scenarios/mujoco_polar_robot.yaml"
set -- --set axes.0.gain=1e12 --no-plots

show() { cat "$out/launch.log" "$out"/launch/logs/*.log >&2; }
status=0
"$DLC_BIN/dlc" simulate "$scenario" "$@" --out "$out/simulate" > "$out/simulate.log" 2>&1 ||
  status=$?
[ $status -eq 1 ] || { echo "dlc simulate exit $status, expected 1" >&2; cat "$out/simulate.log" >&2; exit 1; }
where=$(sed -n 's/^dlc: error: stopped at \(repetition [0-9]*, sample [0-9]*\): the MuJoCo simulation went unstable.*/\1/p' \
  "$out/simulate.log")
[ -n "$where" ] || { echo "dlc simulate does not say where it stopped" >&2; cat "$out/simulate.log" >&2; exit 1; }
rep=$(echo "$where" | sed 's/^repetition \([0-9]*\),.*/\1/')

launch_that_fails "$scenario" "$@"
grep -q "^plant_server: error: $where: the MuJoCo simulation went unstable at t = [0-9.e-]* s, joint 'r': MuJoCo warning: " \
  "$out/launch/logs/plant_server.log" || { echo "the plant does not name where and the joint" >&2; show; exit 1; }
grep -q "^coordinator: error: plant_server stopped the run at $where: its plant cannot go on" \
  "$out/launch/logs/coordinator.log" || { echo "the coordinator does not name the plant's failure" >&2; show; exit 1; }
! grep -q "no reply on PLANT_STATUS\|no PLANT_STATUS" "$out/launch/logs/coordinator.log" ||
  { echo "the coordinator blamed a silent plant" >&2; show; exit 1; }
for agent in 0 1; do
  grep -q "the coordinator ended the run at repetition $rep: another process refused it or could not go on" \
    "$out/launch/logs/axis_agent$agent.log" || { echo "axis_agent $agent does not name the abort" >&2; show; exit 1; }
done
# At once: well before a peer timeout (10 s).
[ $elapsed -lt 8 ] || { echo "took $elapsed s: waited for a timeout" >&2; show; exit 1; }
# The repetitions done, kept: the same rows as dlc simulate's.
rows=$(($(wc -l < "$out/launch/errors.csv") - 1))
[ $rows -eq $(((rep - 1) * 2)) ] ||
  { echo "errors.csv has $rows rows, expected $(((rep - 1) * 2))" >&2; exit 1; }
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/launch/errors.csv"
grep -q "^coordinator: partial results: .*; the run is over: resuming it would repeat the failure (the same inputs reach the same sample); lower the servo gains (plant.kp, plant.kd) or the model's timestep" \
  "$out/launch/logs/coordinator.log" || { echo "the coordinator does not say what to change" >&2; show; exit 1; }
! grep -q -- "--resume" "$out/launch.log" "$out/launch/logs/coordinator.log" ||
  { echo "a resume was advised for a run that would fail again" >&2; show; exit 1; }
[ -e "$out/launch/coordinator.completed" ] && [ ! -e "$out/launch/coordinator.journal" ] ||
  { echo "the failed run's journal is not completed" >&2; ls "$out/launch" >&2; exit 1; }
expect_exit resume_failed 0 "holds a completed run (coordinator.completed): nothing to resume" \
  "$DLC_BIN/dlc" launch "$scenario" "$@" --out "$out/launch" --resume
echo "stopped at $where in $elapsed s, exit 1; $rows rows kept, equal to dlc simulate's"
