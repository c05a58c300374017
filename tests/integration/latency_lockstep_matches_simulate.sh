#!/bin/sh
# Usage: latency_lockstep_matches_simulate.sh fault_plan|nfqueue
# Lock-step over emulated separate machines (emulated_hosts.sh) with latency, which this kernel
# cannot add with netem. errors.csv must still equal `dlc simulate`'s to 1e-12 (Example 1 with
# a = 5, 10 repetitions; Example 2, 4 repetitions), and the latency must really have applied.
#   fault_plan: each agent's bus (a FaultyBus) holds back every message it receives for a uniform time in
#     (0, 5] ms ($DLC_LCM_FAULTS delay=1, see dlc/transport/fault_plan.h), so messages also get
#     reordered; each agent must report at least one delayed message per step and repetition.
#   nfqueue: latency in the kernel, for every process: on the plant's and both agents' hosts an
#     iptables rule queues each incoming LCM packet (UDP to 239.255.76.67:7667) to
#     tools/nfqueue_delay, which lets it through after 2 ms + uniform [0, 3] ms (reordering
#     too). Without the delayer the kernel would drop them, and each delayer must count at least
#     one packet per step and repetition. SKIP when nfqueue_delay is not built
#     (libnetfilter-queue-dev) or the kernel has no NFQUEUE.
# Needs root (creates its own namespaces; registered NO_NETNS); otherwise exits 77 (SKIP).
set -eu
. "$(dirname "$0")/common.sh"
mode=${1:-fault_plan}
require_programs dlc plant_server axis_agent coordinator
case $mode in
  fault_plan) ;;
  nfqueue)
    [ -x "$DLC_BIN/nfqueue_delay" ] ||
      { echo "SKIP: $DLC_BIN/nfqueue_delay not built (apt-get install libnetfilter-queue-dev, reconfigure)" >&2; exit 77; }
    command -v iptables > /dev/null 2>&1 || { echo "SKIP: no iptables" >&2; exit 77; } ;;
  *) echo "usage: $0 fault_plan|nfqueue" >&2; exit 2 ;;
esac
. "$here/emulated_hosts.sh"
emulated_hosts_up
fresh_out
example1() {
  emulated_hosts_study example1_a5 "$DLC_SOURCE_DIR/scenarios/example1.yaml" \
    --set plant.coupling=5 --set repetitions=10 --set "plots.repetitions=[1,10]"
}
example2() {
  emulated_hosts_study example2 "$DLC_SOURCE_DIR/scenarios/example2.yaml" \
    --set repetitions=4 --set "plots.repetitions=[1,2,4]"
}
messages=0  # outputs each agent needs over both studies: sum of repetitions x steps

if [ "$mode" = fault_plan ]; then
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
  example1
  check_delayed example1_a5
  example2
  check_delayed example2
  exit 0
fi

# nfqueue: one delayer per receiving host, started before its rule so that nothing is dropped.
delayers=""
seed=1
for host in plant agent0 agent1; do
  emulated_hosts_delay "$host" "$out/nfqueue_delay.$host.log" 2 3 "$seed" ||
    { echo "SKIP: no kernel latency here" >&2; exit 77; }
  delayers="$delayers $last_pid"
  seed=$((seed + 1))
done
example1
messages=$((messages + repetitions * steps))
example2
messages=$((messages + repetitions * steps))
for pid in $delayers; do kill -TERM "$pid"; done
for pid in $delayers; do wait "$pid" || { echo "an nfqueue_delay failed" >&2; exit 1; }; done
emulated_hosts_pids=""
for host in plant agent0 agent1; do
  line=$(grep 'delayed' "$out/nfqueue_delay.$host.log" || true)
  echo "$host: $line"
  delayed=$(echo "$line" | sed -n 's/.*delayed \([0-9]*\) packets.*/\1/p')
  [ "${delayed:-0}" -ge "$messages" ] ||
    { echo "$host: only ${delayed:-0} packets went through the delay queue (expected >= $messages)" >&2; exit 1; }
done
echo "every LCM packet into the plant and the agents was held 2-5 ms in the kernel: results unchanged"
