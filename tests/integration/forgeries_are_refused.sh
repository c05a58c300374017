#!/bin/sh
# An attacker on the LAN who reads the traffic (tests/integration/forger.cc) forges a STOP
# from rep 3, ENDs, inputs racing the agents' with the nonces it saw, restart floods, inputs for
# the next step, converged-looking reports and DONEs, and replays every genuine datagram.
#   1. Without keys (documenting the effect): the run does not complete as simulate's.
#   2. With a key set (dlc keys, dlc launch --keys): an unsigned forger and one holding axis 0's
#      key (attacking everything but axis 0's own channels) change nothing: errors.csv and
#      history.csv equal simulate's, and each process's last line counts what it refused.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator forger
fresh_out
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set repetitions=12
simulate "$out" "$scenario" "$@"

stop_forgers() {
  for pid in $forgers; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in $forgers; do wait "$pid" 2>/dev/null || true; done
}

# 1. No keys: the forged STOP and inputs are obeyed.
forgers=""
"$DLC_BIN/forger" --axes 2 2> "$out/forger_nokeys.log" &
forgers=$!
trap stop_forgers EXIT
status=0
# Bounded: a forged DONE or report now and then keeps a coordinator waiting on a dead plant.
timeout -s INT 30 "$DLC_BIN/dlc" launch "$scenario" "$@" --out "$out/nokeys" > "$out/nokeys.log" 2>&1 ||
  status=$?
stop_forgers
trap - EXIT
cat "$out/forger_nokeys.log"
[ $status -ne 77 ] || exit 77
rows=$( [ -f "$out/nokeys/errors.csv" ] && tail -n +2 "$out/nokeys/errors.csv" | wc -l || echo 0)
if [ $status -eq 0 ] && "$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/nokeys/errors.csv" \
    > /dev/null 2>&1; then
  echo "without keys the forgeries changed nothing: this test no longer shows their effect" >&2
  exit 1
fi
echo "without keys: dlc launch exit $status (124: still running after 30 s), $rows rows of errors.csv (simulate: $(tail -n +2 "$out/simulate/errors.csv" | wc -l))"

# 2. With keys.
"$DLC_BIN/dlc" keys --out "$out/keys" --axes 2 > "$out/keys.log"
"$DLC_BIN/forger" --axes 2 2> "$out/forger_unsigned.log" &
forgers=$!
"$DLC_BIN/forger" --axes 2 --keys "$out/keys/axis0.key" --spare-axis 0 2> "$out/forger_axis0.log" &
forgers="$forgers $!"
trap stop_forgers EXIT
launch "$out" "$DLC_BIN/dlc" launch "$scenario" "$@" --keys "$out/keys"
stop_forgers
trap - EXIT
cat "$out/forger_unsigned.log" "$out/forger_axis0.log"
expect_same_errors "$out"
cmp "$out/simulate/history.csv" "$out/launch/history.csv"
logs=$out/launch/logs
for log in plant_server axis_agent0 axis_agent1 coordinator; do
  line=$(grep -o 'unauthenticated [0-9]* (.*)' "$logs/$log.log" | tail -n 1)
  echo "$log: $line"
  count=$(echo "$line" | sed -n 's/unauthenticated \([0-9]*\).*/\1/p')
  if [ -z "$count" ] || [ "$count" -eq 0 ]; then
    echo "$log refused no forgery: the forgers did not reach it" >&2
    exit 1
  fi
  # Every process heard the unsigned forger, and the replays.
  for reason in unsigned replayed; do
    echo "$line" | grep -q "$reason" || { echo "$log counted no '$reason' message" >&2; exit 1; }
  done
done
# Axis 0's key cannot write what the plant hears from axis 1, nor anything the coordinator hears.
for log in plant_server coordinator axis_agent1; do
  grep 'unauthenticated' "$logs/$log.log" | tail -n 1 | grep -Eq 'wrong writer|bad tag' ||
    { echo "$log counted no wrong-writer or bad-tag forgery from axis 0's key" >&2; exit 1; }
done
echo "forgeries: refused, results unchanged"
