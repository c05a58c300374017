#!/bin/sh
# The real processes (dlc launch: plant_server, two axis_agents, coordinator over udpm in this
# private network namespace) give the same errors.csv as the in-process `dlc simulate`, to 1e-12:
# Example 1 with a = 5 (51 repetitions), Example 2, the nonlinear robot (4 repetitions), and the
# three-axis chain (three agents; 10 repetitions), Example 2's robot as a MuJoCo model (the
# plant_server loads the model file dlc split copied beside plant.yaml; 4 repetitions) and the
# six-joint UR5e-class arm (six agents; 3 repetitions); and the coordinator's plots are
# simulate's.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out

check() {
  name=$1
  shift
  simulate_and_launch "$out/$name" "$@"
  expect_same_errors "$out/$name"
  # The coordinator draws its plots as simulate does, from the same numbers: the same files.
  for plot in "$out/$name/simulate"/*.svg; do
    cmp "$plot" "$out/$name/launch/${plot##*/}" ||
      { echo "$name: the coordinator's ${plot##*/} differs from simulate's" >&2; exit 1; }
  done
  [ -e "$out/$name/launch/error_per_repetition.svg" ] || { echo "$name: no plots" >&2; exit 1; }
  echo "$name: lock-step errors.csv equals dlc simulate's ($(($(wc -l < "$out/$name/launch/errors.csv") - 1)) rows)"
}

check example1_a5 "$DLC_SOURCE_DIR/scenarios/example1.yaml" --set plant.coupling=5
check example2 "$DLC_SOURCE_DIR/scenarios/example2.yaml" --set repetitions=4 \
  --set "plots.repetitions=[1,2,4]"
check three_axis_chain "$DLC_SOURCE_DIR/scenarios/three_axis_chain.yaml" --set repetitions=10
check mujoco_polar_robot "$DLC_SOURCE_DIR/scenarios/mujoco_polar_robot.yaml" --set repetitions=4 \
  --set "plots.repetitions=[1,2,4]"
check mujoco_ur5e_class_arm "$DLC_SOURCE_DIR/scenarios/mujoco_ur5e_class_arm.yaml" \
  --set repetitions=3 --set "plots.repetitions=[1,3]"
