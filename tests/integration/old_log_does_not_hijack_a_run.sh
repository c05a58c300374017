#!/bin/sh
# An old signed log played into a new run changes nothing (the freshness rule,
# dlc/transport/authenticating_bus.h). Run A (keyed, Example 1, a = 5) is recorded with the real
# lcm-logger. Run B, with the same key set, is started by hand WITHOUT --session (the plant and
# the agents adopt the first session they hear); A's DLC_REPETITION is played with the real
# lcm-logplayer, over and over, from before B's coordinator comes up (so a START of A is the
# first thing they hear) until B has ended. B's errors.csv equals `dlc simulate`'s, and the plant and both agents
# count A's messages as `outside the clock window`.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
for tool in lcm-logger lcm-logplayer; do
  command -v $tool >/dev/null 2>&1 || { echo "$tool is not installed (apt-get install liblcm-bin)" >&2; exit 77; }
done
fresh_out
mkdir -p "$out/logs"
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
# C_i B_i of Example 1 given to every process alike (dlc launch computes it).
set -- --set plant.coupling=5 --set repetitions=12 \
  --set axes.0.input_influence=0.099 --set axes.1.input_influence=0.077
simulate "$out" "$scenario" "$@"
"$DLC_BIN/dlc" keys --out "$out/keys" --axes 2 > "$out/keys.log"

pids=""
stop_all() {
  touch "$out/stop_replay"
  for pid in $pids; do kill "$pid" 2>/dev/null || true; done
}
trap stop_all EXIT

# Run A, recorded.
a_started=$(date +%s)
lcm-logger -f "$out/A.lcm" > "$out/logs/logger.log" 2>&1 &
logger=$!
pids=$logger
sleep 0.3
"$DLC_BIN/dlc" launch "$scenario" "$@" --keys "$out/keys" --out "$out/A" --no-plots \
  > "$out/A.log" 2>&1 || { cat "$out/A.log"; exit 1; }
sleep 0.3
kill -INT $logger
wait $logger 2>/dev/null || true
[ -s "$out/A.lcm" ] || { echo "lcm-logger recorded nothing" >&2; exit 1; }

# The replay must be older than the clock window (10 s) to be refused: wait until it is.
while [ $(($(date +%s) - a_started)) -lt 12 ]; do sleep 0.2; done

# lcm-logplayer plays A's DLC_REPETITION again and again (at A's pace) until told to stop.
replay_until_stopped() {
  while [ ! -e "$out/stop_replay" ]; do
    lcm-logplayer -e '^DLC_REPETITION$' "$out/A.lcm" >> "$out/logs/logplayer.log" 2>&1
    echo "replayed A.lcm" >> "$out/logs/passes.log"
  done
}
# Run B by hand, no --session.
"$DLC_BIN/plant_server" --scenario "$scenario" "$@" --keys "$out/keys/plant.key" \
  > "$out/logs/plant.log" 2>&1 &
plant=$!
"$DLC_BIN/axis_agent" --scenario "$scenario" "$@" --axis 0 --keys "$out/keys/axis0.key" \
  --memory "$out/memory" > "$out/logs/agent0.log" 2>&1 &
agent0=$!
"$DLC_BIN/axis_agent" --scenario "$scenario" "$@" --axis 1 --keys "$out/keys/axis1.key" \
  --memory "$out/memory" > "$out/logs/agent1.log" 2>&1 &
agent1=$!
pids="$plant $agent0 $agent1"
sleep 0.5
# Before B's coordinator (A's START is the first a receiver hears), and on during B.
replay_until_stopped &
replayer=$!
pids="$pids $replayer"
sleep 1.5
"$DLC_BIN/coordinator" --scenario "$scenario" "$@" --keys "$out/keys/coordinator.key" \
  --out "$out/B" --no-plots > "$out/logs/coordinator.log" 2>&1 &
coordinator=$!
pids="$pids $coordinator"
status=0
for pid in $coordinator $plant $agent0 $agent1; do
  wait "$pid" || status=$?
done
touch "$out/stop_replay"
wait $replayer  # at most one more pass
trap - EXIT
[ $status -eq 0 ] || { tail -n 5 "$out"/logs/*.log; echo "run B failed" >&2; exit 1; }

"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/B/errors.csv"
played=$(grep -c . "$out/logs/passes.log" || true)
for log in plant agent0 agent1; do
  line=$(grep -o 'unauthenticated [0-9]* (.*)' "$out/logs/$log.log" | tail -n 1)
  echo "$log: $line"
  refused=$(echo "$line" | sed -n 's/.*[(, ]\([0-9]*\) outside the clock window.*/\1/p')
  if [ -z "$refused" ] || [ "$refused" -eq 0 ]; then
    echo "$log counted no replayed message outside the clock window: the replay did not reach it" >&2
    exit 1
  fi
done
echo "an old log played before and during run B: refused, results unchanged ($played passes of lcm-logplayer)"
