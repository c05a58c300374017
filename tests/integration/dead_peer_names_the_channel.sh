#!/bin/sh
# A process whose peer never appears (or goes away) ends on its own, non-zero, with one line
# naming the channel it waited on — real processes over udpm in this private namespace.
set -eu
. "$(dirname "$0")/common.sh"
require_programs plant_server axis_agent coordinator
fresh_out
scenario="$DLC_SOURCE_DIR/scenarios/example1.yaml"

expect_exit agent_alone nonzero "no START on DLC_REPETITION" \
  "$DLC_BIN/axis_agent" --scenario "$scenario" --axis 0 --set axes.0.input_influence=0.099 \
  --peer-timeout 1
expect_exit plant_alone nonzero "no START on DLC_REPETITION" \
  "$DLC_BIN/plant_server" --scenario "$scenario" --peer-timeout 1
expect_exit coordinator_alone nonzero "no reply on PLANT_STATUS" \
  "$DLC_BIN/coordinator" --scenario "$scenario" --out "$out/coordinator_alone" --peer-timeout 1

# With the plant but no agents: the plant names the first axis's input channel.
"$DLC_BIN/coordinator" --scenario "$scenario" --out "$out/no_agents" --peer-timeout 3 \
  > "$out/no_agents_coordinator.log" 2>&1 &
coordinator=$!
expect_exit plant_without_agents nonzero "no reply on AXIS0_INPUT" \
  "$DLC_BIN/plant_server" --scenario "$scenario" --peer-timeout 1
status=0
wait "$coordinator" || status=$?
[ "$status" -ne 0 ] || { echo "the coordinator should fail once the plant is gone" >&2; exit 1; }
grep -q "PLANT_STATUS" "$out/no_agents_coordinator.log" ||
  { cat "$out/no_agents_coordinator.log" >&2; exit 1; }
echo "coordinator after the plant died: exit $status, names PLANT_STATUS"
