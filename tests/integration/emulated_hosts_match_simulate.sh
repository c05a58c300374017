#!/bin/sh
# The processes on four separate (emulated) machines: plant_server, axis_agent 0, axis_agent 1
# and coordinator each in its own network namespace with its own address on 10.77.0.0/24, joined
# by veth pairs to a bridge (see emulated_hosts.sh), talking LCM udpm with ?ttl=1 as on a LAN.
# Started by hand the way a user starts them on different hosts (the agents' C_i B_i read from
# `dlc analyze`'s analysis.json), they give the same errors.csv as `dlc simulate` to 1e-12:
# Example 1 with a = 5 (10 repetitions) and Example 2, the nonlinear robot (4 repetitions).
# The agents' eth0 packet counters show the messages really crossed the bridge.
# Needs root (creates its own namespaces; registered NO_NETNS); otherwise exits 77 (SKIP).
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
. "$here/emulated_hosts.sh"
emulated_hosts_up
fresh_out

emulated_hosts_study example1_a5 "$DLC_SOURCE_DIR/scenarios/example1.yaml" \
  --set plant.coupling=5 --set repetitions=10 --set "plots.repetitions=[1,10]"
emulated_hosts_study example2 "$DLC_SOURCE_DIR/scenarios/example2.yaml" \
  --set repetitions=4 --set "plots.repetitions=[1,2,4]"
