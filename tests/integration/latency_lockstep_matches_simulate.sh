#!/bin/sh
# Lock-step over emulated separate machines (emulated_hosts.sh) with latency on the links into
# the agents: each agent's LcmNode holds back every message it receives for a uniform time in
# (0, 5] ms ($DLC_LCM_FAULTS delay=1, see transport/fault_plan.h; this kernel has no netem),
# so the plant waits for inputs that come late and out of order. errors.csv must still equal
# `dlc simulate`'s to 1e-12 (Example 1 with a = 5, 10 repetitions; Example 2, 4 repetitions),
# and the agents must report that they really delayed every message they received.
# Needs root (creates its own namespaces; registered NO_NETNS); otherwise exits 77 (SKIP).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
for program in dlc plant_server axis_agent coordinator; do
  [ -x "$DLC_BIN/$program" ] || { echo "build $program first (target dlc_integration)" >&2; exit 1; }
done
out=$DLC_TEST_OUT
. "$here/emulated_hosts.sh"
emulated_hosts_up
rm -rf "$out"
mkdir -p "$out"
emulated_hosts_agent_env="DLC_LCM_FAULTS=delay=1.0,max_delay_ms=5,seed=20261213"

check_delayed() {  # check_delayed NAME: every agent delayed what it received
  for axis in 0 1; do
    line=$(grep 'injected receive faults' "$out/$1/logs/axis_agent$axis.log" || true)
    echo "$1: axis_agent $axis: ${line#*, injected }"
    delayed=$(echo "$line" | sed -n 's/.*delayed \([0-9]*\).*/\1/p')
    [ "${delayed:-0}" -ge "$((repetitions * steps))" ] ||
      { echo "$1: axis_agent $axis delayed ${delayed:-0} messages: did DLC_LCM_FAULTS reach it?" >&2; exit 1; }
  done
}

emulated_hosts_study example1_a5 "$DLC_SOURCE_DIR/scenarios/example1.yaml" \
  --set plant.coupling=5 --set repetitions=10 --set "plots.repetitions=[1,10]"
check_delayed example1_a5
emulated_hosts_study example2 "$DLC_SOURCE_DIR/scenarios/example2.yaml" \
  --set repetitions=4 --set "plots.repetitions=[1,2,4]"
check_delayed example2
