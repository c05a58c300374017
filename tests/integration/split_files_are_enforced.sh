#!/bin/sh
# `dlc split` files are what each process knows, and the processes hold them to it (real
# processes over udpm in this private namespace):
#  - an agent given the plant's file (or the coordinator's) refuses it with one line, exit 2;
#  - a plant or an agent whose T differs from the coordinator's (same p) refuses the run with
#    one line naming both sample times, exit 1, within its bound.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
scenario="$DLC_SOURCE_DIR/scenarios/example1.yaml"

run_logged "$out/split_a.log" "$DLC_BIN/dlc" split "$scenario" --out "$out/a"
# The same p = 50 at half the sample time: another maneuver that p alone cannot tell apart.
run_logged "$out/split_b.log" "$DLC_BIN/dlc" split "$scenario" --set sample_time=0.01 \
  --set duration=0.5 --out "$out/b"
grep -q '^sample_time: 0.01$' "$out/b/axis0.yaml" || { cat "$out/b/axis0.yaml"; exit 1; }

expect_exit agent_given_the_plant 2 "plant: an agent's file holds only its own axis, nothing of the plant" \
  "$DLC_BIN/axis_agent" --config "$out/a/plant.yaml"
expect_exit agent_given_the_coordinator 2 "this is coordinator's file; axis_agent --config takes axis<i>.yaml" \
  "$DLC_BIN/axis_agent" --config "$out/a/coordinator.yaml"

# One run (coordinator and plant of split a, session pinned) heard by an agent of split b.
session=4242
"$DLC_BIN/coordinator" --config "$out/a/coordinator.yaml" --session $session --out "$out/run" \
  --peer-timeout 4 > "$out/coordinator.log" 2>&1 &
coordinator=$!
expect_exit agent_of_another_t 1 "T = 0.02 s in lockstep mode, this agent's configuration 50 of T = 0.01 s" \
  "$DLC_BIN/axis_agent" --config "$out/b/axis0.yaml" --session $session --peer-timeout 4
expect_exit plant_of_another_t 1 "the coordinator runs p = 50 samples of T = 0.02 s in lockstep mode, this plant p = 50 of T = 0.01 s" \
  "$DLC_BIN/plant_server" --config "$out/b/plant.yaml" --session $session --peer-timeout 4
status=0
wait "$coordinator" || status=$?
[ "$status" -ne 0 ] || { echo "the coordinator cannot succeed without a plant of its T" >&2; exit 1; }
echo "split files: an agent refuses the plant's file; plant and agent refuse another T"
