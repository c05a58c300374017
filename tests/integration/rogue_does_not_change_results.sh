#!/bin/sh
# A rogue process floods every channel during a lock-step run (Example 1, a = 5): a foreign
# session's START/END/STOP, other axes' outputs, inputs and reports, the real session's
# out-of-range repetitions and steps, undecodable bytes, and well-formed messages with forged
# array counts (2^28, INT32_MAX, 10^8) or 4 KiB appended on every channel. The run's errors.csv still equals
# `dlc simulate`'s to 1e-12, and the endpoints show they saw and ignored the rogue.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator rogue_publisher
fresh_out
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml

simulate "$out" "$scenario" --set plant.coupling=5

"$DLC_BIN/rogue_publisher" --axes 2 --steps 50 2> "$out/rogue.log" &
rogue=$!
trap 'kill $rogue 2>/dev/null || true' EXIT
launch "$out" "$DLC_BIN/dlc" launch "$scenario" --set plant.coupling=5
kill -TERM $rogue
wait $rogue || { echo "the rogue never saw the run:"; cat "$out/rogue.log"; exit 1; }
trap - EXIT
cat "$out/rogue.log"

expect_same_errors "$out"
# Every endpoint heard the rogue: each log's summary counts foreign-session messages.
for log in plant_server axis_agent0 axis_agent1 coordinator; do
  foreign=$(sed -n 's/.*(foreign session \([0-9]*\),.*/\1/p' "$out/launch/logs/$log.log" | tail -n 1)
  echo "$log: $(grep -o 'ignored [0-9]* (.*)' "$out/launch/logs/$log.log" | tail -n 1)"
  if [ -z "$foreign" ] || [ "$foreign" -eq 0 ]; then
    echo "$log ignored no foreign-session message: the rogue did not reach it" >&2
    exit 1
  fi
  # ... and refused its forged array counts and padded messages before decoding them.
  undecodable=$(sed -n 's/.*undecodable \([0-9]*\).*/\1/p' "$out/launch/logs/$log.log" | tail -n 1)
  echo "$log: undecodable $undecodable"
  if [ -z "$undecodable" ] || [ "$undecodable" -eq 0 ]; then
    echo "$log refused no oversized message: the rogue's forged counts did not reach it" >&2
    exit 1
  fi
done
echo "rogue: results unchanged"
