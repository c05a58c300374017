# Sourced by the emulated-hosts tests (sh), after common.sh: four "machines" on one emulated
# Ethernet segment.
# shellcheck shell=sh disable=SC2154,SC2015
# ($here, $out and common.sh's functions come from the sourcing test; `A && B || exit` is meant.)
#
#   namespace <prefix>-switch: bridge br0 (multicast snooping off: a plain hub for 239.x)
#   namespace <prefix>-plant   eth0 10.77.0.1/24 ──veth── port-plant  ┐
#   namespace <prefix>-agent0  eth0 10.77.0.2/24 ──veth── port-agent0 ├ br0
#   namespace <prefix>-agent1  eth0 10.77.0.3/24 ──veth── port-agent1 │
#   namespace <prefix>-coord   eth0 10.77.0.4/24 ──veth── port-coord  ┘
#
# Each host has lo up, its own address and `224.0.0.0/4 dev eth0`, exactly what a real machine
# on a LAN needs for LCM's udpm with ?ttl=1; it has no other interface, so every LCM message
# between two processes crosses two veths and the bridge. Everything is made with `ip -n` inside
# these namespaces: the default namespace's interfaces and routes are never touched. <prefix> is
# dlcmh-<PID>; emulated_hosts_down (installed as the EXIT trap) removes it all, and
# emulated_hosts_up first removes the namespaces of earlier runs whose shell is gone (ctest kills
# a timed-out test with SIGKILL, which no trap survives).
#
# Functions: emulated_hosts_up (exits 77 when it cannot build the network here),
# emulated_hosts_run NAME LOG COMMAND... (background, bounded by $emulated_hosts_budget seconds;
# sets $last_pid), emulated_hosts_delay HOST LOG DELAY_MS JITTER_MS SEED (NFQUEUE latency into
# HOST), emulated_hosts_rx HOST (eth0's rx_packets), emulated_hosts_down,
# emulated_hosts_study NAME SCENARIO [--set k=v]... (the whole distributed run, see below).

emulated_hosts_prefix=dlcmh-$$
emulated_hosts_names="plant agent0 agent1 coord"
emulated_hosts_budget=${emulated_hosts_budget:-240}
emulated_hosts_pids=""
emulated_hosts_agent_env=${emulated_hosts_agent_env:-}
emulated_hosts_compare=${emulated_hosts_compare:-1}

emulated_hosts_skip() {
  echo "SKIP: $*" >&2
  exit 77
}

emulated_hosts_down() {
  for pid in $emulated_hosts_pids; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in $emulated_hosts_pids; do wait "$pid" 2>/dev/null || true; done
  emulated_hosts_pids=""
  for host in switch $emulated_hosts_names; do
    ip netns del "$emulated_hosts_prefix-$host" 2>/dev/null || true
  done
}

emulated_hosts_up() {
  [ "$(id -u)" -eq 0 ] || emulated_hosts_skip "needs root (ip netns, veth, bridge)"
  command -v ip > /dev/null 2>&1 || emulated_hosts_skip "no 'ip' (apt-get install iproute2)"
  command -v timeout > /dev/null 2>&1 || emulated_hosts_skip "no 'timeout' (coreutils)"
  # Leftovers of runs that were killed before their trap could run.
  for stale in $(ip netns list 2>/dev/null | sed -n 's/^\(dlcmh-[0-9]*\)-switch.*/\1/p'); do
    pid=${stale#dlcmh-}
    if ! kill -0 "$pid" 2>/dev/null; then
      for host in switch $emulated_hosts_names; do ip netns del "$stale-$host" 2>/dev/null || true; done
    fi
  done
  trap emulated_hosts_down EXIT
  trap 'exit 130' INT TERM HUP
  switch=$emulated_hosts_prefix-switch
  ip netns add "$switch" 2>/dev/null || emulated_hosts_skip "cannot create network namespaces (ip netns add)"
  ip -n "$switch" link add br0 type bridge mcast_snooping 0 2>/dev/null ||
    emulated_hosts_skip "no Linux bridge in this kernel (ip link add type bridge)"
  ip -n "$switch" link set br0 up
  number=0
  for host in $emulated_hosts_names; do
    number=$((number + 1))
    ns=$emulated_hosts_prefix-$host
    ip netns add "$ns"
    ip -n "$switch" link add "port-$host" type veth peer name eth0 netns "$ns" 2>/dev/null ||
      emulated_hosts_skip "no veth pairs in this kernel (ip link add type veth)"
    ip -n "$switch" link set "port-$host" master br0 up
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "10.77.0.$number/24" dev eth0
    ip -n "$ns" link set eth0 up
    ip -n "$ns" route add 224.0.0.0/4 dev eth0
  done
  # Every host's link has a carrier (its veth peer is up on the bridge).
  for host in $emulated_hosts_names; do
    state=$(ip netns exec "$emulated_hosts_prefix-$host" cat /sys/class/net/eth0/operstate)
    [ "$state" = up ] || { echo "emulated hosts: $host's eth0 is $state, not up" >&2; exit 1; }
  done
}

# emulated_hosts_run HOST LOG COMMAND...: runs COMMAND on HOST in the background (stdout and
# stderr to LOG), killed after $emulated_hosts_budget seconds; its pid is $last_pid.
emulated_hosts_run() {
  host=$1
  log=$2
  shift 2
  : > "$log"  # emptied first: an earlier run's "ready" would pass for this one's
  timeout -k 5 "$emulated_hosts_budget" ip netns exec "$emulated_hosts_prefix-$host" "$@" > "$log" 2>&1 &
  last_pid=$!
  emulated_hosts_pids="$emulated_hosts_pids $last_pid"
}

# True while process PID runs (an exited child that sh has not waited for yet is a zombie).
emulated_hosts_alive() {
  [ -r "/proc/$1/stat" ] && ! grep -q '^[0-9]* ([^)]*) Z' "/proc/$1/stat" 2>/dev/null
}

# emulated_hosts_delay HOST LOG DELAY_MS JITTER_MS SEED: kernel latency into HOST. Starts
# tools/nfqueue_delay there (its pid is $last_pid, its output in LOG), waits until it has bound
# NFQUEUE queue 0, then queues every incoming LCM packet to it (iptables INPUT). Without the
# delayer the kernel would drop what the rule queues, so it must be ready first. Returns 1,
# having said why, when the delayer cannot bind or iptables has no NFQUEUE target.
emulated_hosts_delay() {
  emulated_hosts_run "$1" "$2" "$DLC_BIN/nfqueue_delay" --queue 0 --delay-ms "$3"     --jitter-ms "$4" --seed "$5"
  tries=0
  until grep -q ready "$2" 2>/dev/null; do
    tries=$((tries + 1))
    if [ $tries -gt 100 ] || ! emulated_hosts_alive "$last_pid"; then
      cat "$2" >&2
      echo "nfqueue_delay could not bind an NFQUEUE queue on $1 (kernel without nfnetlink_queue?)" >&2
      return 1
    fi
    sleep 0.05
  done
  ip netns exec "$emulated_hosts_prefix-$1" iptables -A INPUT -p udp -d 239.255.76.67     --dport 7667 -j NFQUEUE --queue-num 0 2>/dev/null ||
    { echo "iptables has no NFQUEUE target here" >&2; return 1; }
}

emulated_hosts_rx() {
  ip netns exec "$emulated_hosts_prefix-$1" cat /sys/class/net/eth0/statistics/rx_packets
}

# emulated_hosts_study NAME SCENARIO [--set k=v]...: what a user does on four machines: `dlc
# split` once (each process's own file; the agents' C_i B_i, which only the plant knows, are
# in their axis<i>.yaml), each file copied to its host, then plant_server, axis_agent 0 and 1
# and coordinator start there with --config and --lcm-url 'udpm://...?ttl=1'.
# Extra environment for the agents only: $emulated_hosts_agent_env (one NAME=VALUE, e.g.
# DLC_LCM_FAULTS=...). The sourcing script sets $here (this folder) and $out (its output folder).
# Checks: the coordinator ends with status 0 and the others end by themselves, with status 0;
# errors.csv equals `dlc simulate`'s to 1e-12 (unless $emulated_hosts_compare is 0: a realtime
# run with misses); each agent's eth0 received at least one packet per step and repetition (its
# AXIS<I>_OUTPUT messages crossed the bridge). The results are in $out/NAME/distributed.
emulated_hosts_study() {
  name=$1
  scenario=$2
  shift 2
  dir=$out/$name
  mkdir -p "$dir/logs"
  url='udpm://239.255.76.67:7667?ttl=1'

  simulate "$dir" "$scenario" "$@"
  run_logged "$dir/split.log" "$DLC_BIN/dlc" split "$scenario" "$@" --out "$dir/split"
  repetitions=$(($(wc -l < "$dir/simulate/errors.csv") - 1))
  repetitions=$((repetitions / 2))
  steps=$(awk -F, 'NR > 1 { n++ } END { print n }' "$dir/simulate/history.csv")
  steps=$((steps / (2 * repetitions) - 1))
  # One folder per host, holding only that host's file: nothing else of the study is there.
  for host in plant agent0 agent1 coord; do mkdir -p "$dir/host_$host"; done
  cp "$dir/split/plant.yaml" "$dir/host_plant/"
  cp "$dir/split/axis0.yaml" "$dir/host_agent0/"
  cp "$dir/split/axis1.yaml" "$dir/host_agent1/"
  cp "$dir/split/coordinator.yaml" "$dir/host_coord/"
  if grep -q '^plant:' "$dir/host_agent0/axis0.yaml" "$dir/host_agent1/axis1.yaml"; then
    echo "$name: an agent's file holds the plant" >&2; exit 1
  fi
  echo "$name: split into plant.yaml, axis0.yaml, axis1.yaml, coordinator.yaml; p = $steps"

  outer_pids=$emulated_hosts_pids  # e.g. a test's helpers, which outlive this run
  rx0_before=$(emulated_hosts_rx agent0)
  rx1_before=$(emulated_hosts_rx agent1)
  emulated_hosts_run plant "$dir/logs/plant_server.log" \
    "$DLC_BIN/plant_server" --config "$dir/host_plant/plant.yaml" --lcm-url "$url"
  plant_pid=$last_pid
  agent_pids=""
  for axis in 0 1; do
    mkdir -p "$dir/agent$axis/memory"
    emulated_hosts_run "agent$axis" "$dir/logs/axis_agent$axis.log" \
      env ${emulated_hosts_agent_env:+"$emulated_hosts_agent_env"} "$DLC_BIN/axis_agent" \
      --config "$dir/host_agent$axis/axis$axis.yaml" --lcm-url "$url" \
      --memory "$dir/agent$axis/memory"
    agent_pids="$agent_pids $last_pid"
  done
  emulated_hosts_run coord "$dir/logs/coordinator.log" \
    "$DLC_BIN/coordinator" --config "$dir/host_coord/coordinator.yaml" --lcm-url "$url" \
    --out "$dir/distributed"
  coordinator_pid=$last_pid

  status=0
  wait "$coordinator_pid" || status=$?
  [ $status -eq 0 ] ||
    { echo "$name: coordinator ended with status $status" >&2; tail -n 5 "$dir"/logs/*.log >&2; exit 1; }
  # The coordinator's STOP ends the others by themselves: give them 15 s.
  i=0
  for pid in $plant_pid $agent_pids; do
    while emulated_hosts_alive "$pid" && [ $i -lt 300 ]; do
      i=$((i + 1))
      sleep 0.05
    done
    ! emulated_hosts_alive "$pid" ||
      { echo "$name: plant_server or an axis_agent did not stop after the coordinator ended" >&2;
        tail -n 5 "$dir"/logs/*.log >&2; exit 1; }
    status=0
    wait "$pid" || status=$?
    [ $status -eq 0 ] ||
      { echo "$name: plant_server or an axis_agent ended with status $status" >&2;
        tail -n 5 "$dir"/logs/*.log >&2; exit 1; }
  done
  emulated_hosts_pids=$outer_pids

  rx0=$(($(emulated_hosts_rx agent0) - rx0_before))
  rx1=$(($(emulated_hosts_rx agent1) - rx1_before))
  echo "$name: packets received on eth0: agent0 $rx0, agent1 $rx1 (one output per step: >= $((repetitions * steps)))"
  for rx in $rx0 $rx1; do
    [ "$rx" -ge $((repetitions * steps)) ] ||
      { echo "$name: an agent's eth0 received only $rx packets: LCM did not cross the bridge" >&2; exit 1; }
  done
  grep -h 'LCM udpm' "$dir"/logs/*.log | head -n 4
  [ "$emulated_hosts_compare" = 1 ] || return 0
  "$here/compare_errors.sh" "$dir/simulate/errors.csv" "$dir/distributed/errors.csv"
  echo "$name: errors.csv over four emulated hosts equals dlc simulate's ($repetitions repetitions x 2 axes)"
}
