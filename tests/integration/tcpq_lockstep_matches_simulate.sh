#!/bin/sh
# tcpq:// works from the event loop: LCM's TCP relay (java lcm.lcm.TCPService from liblcm-java,
# LCM 1.3.1 ships no C server) runs in this private network namespace, and dlc launch over
# tcpq://127.0.0.1:PORT (plant_server, two agents, coordinator, each a TCP client) gives the
# same errors.csv as `dlc simulate`, to 1e-12, for Example 1 (a = 5) and a 4-axis chain. Then the
# relay is stopped in the middle of a run: the processes end with the line that says so.
# Skips (77) without java or LCM's jar.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out

jar=${DLC_LCM_JAR:-/usr/share/java/lcm.jar}
command -v java > /dev/null 2>&1 && [ -r "$jar" ] ||
  { echo "tcpq: needs java and $jar (apt-get install default-jre-headless liblcm-java)"; exit 77; }
port=7700
url="tcpq://127.0.0.1:$port"

server=
start_relay() {
  java -cp "$jar" lcm.lcm.TCPService "$port" > "$out/relay.log" 2>&1 &
  server=$!
  tries=0
  until ss -ltn | grep -q ":$port "; do
    tries=$((tries + 1))
    [ "$tries" -le 200 ] || { echo "the tcpq relay did not listen on $port within 20 s" >&2; cat "$out/relay.log"; exit 1; }
    kill -0 "$server" 2> /dev/null || { echo "the tcpq relay exited:" >&2; cat "$out/relay.log"; exit 1; }
    sleep 0.1
  done
}
stop_relay() {
  [ -z "$server" ] || { kill "$server" 2> /dev/null || true; wait "$server" 2> /dev/null || true; }
  server=
}
trap stop_relay EXIT

check() {
  name=$1
  shift
  simulate "$out/$name" "$@" --no-plots
  launch "$out/$name" "$DLC_BIN/dlc" launch "$@" --no-plots --lcm-url "$url"
  expect_same_errors "$out/$name"
  echo "$name: over $url errors.csv equals dlc simulate's ($(($(wc -l < "$out/$name/launch/errors.csv") - 1)) rows)"
}

start_relay
check example1_a5 "$DLC_SOURCE_DIR/scenarios/example1.yaml" --set plant.coupling=5 --set repetitions=10
run_logged "$out/chain4.generate.log" "$DLC_BIN/dlc" scenario chain --axes 4 --repetitions 5 \
  --out "$out/chain4.yaml"
check chain4 "$out/chain4.yaml"

# The relay goes away mid-run: no process waits forever on a closed connection.
status=0
( sleep 1; kill "$server" ) &
timeout 60 "$DLC_BIN/dlc" launch "$DLC_SOURCE_DIR/scenarios/example1.yaml" --set repetitions=100000 \
  --no-plots --lcm-url "$url" --out "$out/relay_stops" > "$out/relay_stops.log" 2>&1 || status=$?
wait
server=
[ "$status" -ne 0 ] && [ "$status" -ne 124 ] ||
  { echo "relay stopped: dlc launch exit $status, expected a failure before the timeout" >&2; cat "$out/relay_stops.log"; exit 1; }
grep -q "lost its connection (the tcpq server stopped?)" "$out/relay_stops.log" ||
  { echo "relay stopped: no process said the connection was lost:" >&2; cat "$out/relay_stops.log"; exit 1; }
echo "relay stopped: dlc launch exit $status, $(grep -m1 -o 'LCM at .*lost its connection[^;]*' "$out/relay_stops.log")"
