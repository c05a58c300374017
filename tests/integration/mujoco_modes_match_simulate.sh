#!/bin/sh
# The six-joint UR5e-class arm (plant.type: mujoco, six agents) over real processes in the two
# other protocol modes: batch, and realtime at real speed (T = 0.1 s, no input late on
# loopback), each give dlc simulate's errors.csv (3 repetitions). Lock-step is in
# lockstep_matches_simulate.sh.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out

scenario="$DLC_SOURCE_DIR/scenarios/mujoco_ur5e_class_arm.yaml"
for mode in batch realtime; do
  simulate "$out/$mode" "$scenario" --set repetitions=3 --no-plots
  launch "$out/$mode" "$DLC_BIN/dlc" launch "$scenario" --set repetitions=3 --no-plots \
    --set protocol.mode=$mode --set protocol.time_scale=1
  expect_same_errors "$out/$mode"
  echo "$mode: errors.csv equals dlc simulate's"
done
