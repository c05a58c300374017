#!/bin/sh
# The laws pd, lead and norm_optimal over real processes (dlc launch: plant_server, one
# axis_agent per axis, coordinator over udpm in this private network namespace) give errors.csv
# byte for byte as the in-process `dlc simulate`: Example 1 (a = 5) with each axis its own law
# (axes.N.rule), and the linearized robot (time-varying, so norm_optimal's agent gets its whole
# P_i block from dlc split) with norm_optimal and lead.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out

check() {
  name=$1
  shift
  simulate_and_launch "$out/$name" "$@"
  cmp "$out/$name/simulate/errors.csv" "$out/$name/launch/errors.csv" ||
    { echo "$name: lock-step errors.csv differs from dlc simulate's" >&2; exit 1; }
  echo "$name: lock-step errors.csv equals dlc simulate's byte for byte ($(($(wc -l < "$out/$name/launch/errors.csv") - 1)) rows)"
}

check example1_pd_norm_optimal "$DLC_SOURCE_DIR/scenarios/example1.yaml" --set repetitions=12 \
  --set plant.coupling=5 --set axes.0.rule=pd --set axes.0.derivative_gain=0.4 \
  --set axes.1.rule=norm_optimal --set axes.1.weight_r=0.001 --set "plots.repetitions=[1,12]"
check example1_lead "$DLC_SOURCE_DIR/scenarios/example1.yaml" --set repetitions=8 \
  --set learning.rule=lead --set axes.0.lead=1 --set axes.1.lead=3 --set "plots.repetitions=[1,8]"
check example2_norm_optimal_lead "$DLC_SOURCE_DIR/scenarios/example2.yaml" --set repetitions=4 \
  --set plant.model=linearized --set axes.0.rule=norm_optimal --set axes.0.weight_r=1e-8 \
  --set axes.1.rule=lead --set axes.1.lead=1 --set "plots.repetitions=[1,4]"
# The agent's file holds its own P_i (the block: the robot is time-varying) and nothing of the
# plant.
config=$out/example2_norm_optimal_lead/launch/config
grep -q 'lifted_plant: \[\[' "$config/axis0.yaml" ||
  { echo "example2: axis0.yaml holds no lifted_plant" >&2; exit 1; }
! grep -q '^plant:' "$config/axis0.yaml" || { echo "example2: axis0.yaml holds the plant" >&2; exit 1; }
