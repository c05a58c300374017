#!/bin/sh
# `dlc split` files are what each process knows, and the processes hold them to it (real
# processes over udpm in this private namespace):
#  - an agent given the plant's file (or the coordinator's) refuses it with one line, exit 2;
#  - the plant, the coordinator (and --scenario) given another process's file name whose it is
#    and the file they take, exit 2;
#  - a plant or an agent whose T differs from the coordinator's (same p) refuses the run with
#    one line naming both sample times, exit 1, within its bound, and the coordinator ends at
#    once naming the one that refused.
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

# Every program names whose file it was given and the one it takes (issue 16: the plant said
# "role: unknown key"), and a split file given as a scenario names its program.
expect_exit plant_given_an_agent 2 "role: this is axis_agent's file; plant_server --config takes plant.yaml" \
  "$DLC_BIN/plant_server" --config "$out/a/axis0.yaml"
expect_exit plant_given_the_coordinator 2 "role: this is coordinator's file; plant_server --config takes plant.yaml" \
  "$DLC_BIN/plant_server" --config "$out/a/coordinator.yaml"
expect_exit coordinator_given_an_agent 2 "role: this is axis_agent's file; coordinator --config takes coordinator.yaml" \
  "$DLC_BIN/coordinator" --config "$out/a/axis0.yaml" --out "$out/wrong"
expect_exit scenario_given_an_agent 2 "role: this is axis_agent's file of a dlc split, not a scenario; give it to axis_agent --config" \
  "$DLC_BIN/plant_server" --scenario "$out/a/axis0.yaml"

# A run (coordinator of split a, session pinned) heard by an agent of split b: the agent
# refuses it, and the coordinator ends at once naming that agent (not after --peer-timeout).
session=4242
"$DLC_BIN/coordinator" --config "$out/a/coordinator.yaml" --session $session --out "$out/run" \
  --peer-timeout 4 > "$out/coordinator.log" 2>&1 &
coordinator=$!
expect_exit agent_of_another_t 1 "T = 0.02 s in lockstep mode, this agent's configuration p = 50 of T = 0.01 s" \
  "$DLC_BIN/axis_agent" --config "$out/b/axis0.yaml" --session $session --peer-timeout 4
status=0
wait "$coordinator" || status=$?
[ "$status" -eq 1 ] && grep -qF "coordinator: error: axis_agent 0 refused the run at repetition 1 and quit: its file is of another split" "$out/coordinator.log" ||
  { echo "the coordinator should end at once naming the agent's refusal" >&2; cat "$out/coordinator.log" >&2; exit 1; }
echo "coordinator after the agent's refusal: exit $status, $(tail -n 1 "$out/coordinator.log")"

# The same with a plant of split b: it refuses, and the coordinator names it.
"$DLC_BIN/coordinator" --config "$out/a/coordinator.yaml" --session $session --out "$out/run2" \
  --peer-timeout 4 > "$out/coordinator2.log" 2>&1 &
coordinator=$!
expect_exit plant_of_another_t 1 "the coordinator runs p = 50 samples of T = 0.02 s in lockstep mode, this plant p = 50 of T = 0.01 s" \
  "$DLC_BIN/plant_server" --config "$out/b/plant.yaml" --session $session --peer-timeout 4
status=0
wait "$coordinator" || status=$?
[ "$status" -eq 1 ] && grep -qF "coordinator: error: plant_server refused the run at repetition 1 and quit: its file is of another split" "$out/coordinator2.log" ||
  { echo "the coordinator should end at once naming the plant's refusal" >&2; cat "$out/coordinator2.log" >&2; exit 1; }
echo "coordinator after the plant's refusal: exit $status, $(tail -n 1 "$out/coordinator2.log")"
echo "split files: every program refuses another's file; plant and agent refuse another T, and the coordinator names them"
