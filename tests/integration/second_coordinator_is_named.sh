#!/bin/sh
# Usage: second_coordinator_is_named.sh [sessions|same-session]
# A second coordinator with the same key set and another --out, started while a keyed run by
# hand is under way, changes nothing in it, and every process names it:
#   sessions (no --session, as by hand): "two coordinators are writing DLC_REPETITION: session
#     X and session Y"; each process keeps to its session, the second coordinator gives up.
#   same-session (every process, the second coordinator too, given --session 737373): "two
#     writers with the coordinator's key are writing DLC_REPETITION in session 737373"; the
#     plant and the agents keep following the coordinator they followed first.
# The first run completes with errors.csv equal to `dlc simulate`'s, and no receiver counts a
# message as `replayed`. Before, every receiver counted the first coordinator's messages as
# `replayed` and the run died with no line naming the cause.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
case ${1:-sessions} in
  sessions) session="" ;;
  same-session) session=737373 ;;
  *) echo "usage: $0 [sessions|same-session]" >&2; exit 2 ;;
esac
fresh_out
mkdir -p "$out/logs"
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set sample_time=0.004 --set repetitions=40 \
  --set axes.0.input_influence=0.099 --set axes.1.input_influence=0.077
simulate "$out" "$scenario" "$@"
[ -z "$session" ] || set -- "$@" --session $session
"$DLC_BIN/dlc" keys --out "$out/keys" --axes 2 > "$out/keys.log"
keys=$out/keys

start_keyed_run "$keys" first "$@"
trap 'kill $plant $agent0 $agent1 $coordinator ${second:-} 2>/dev/null || true' EXIT
wait_for_rep 3

# The operator's mistake: the same command with another --out.
status2=0
timeout 30 "$DLC_BIN/coordinator" --scenario "$scenario" "$@" --keys "$keys/coordinator.key" \
  --out "$out/second" --no-plots --peer-timeout 2 > "$out/logs/second.log" 2>&1 &
second=$!
status=0
for pid in $coordinator $plant $agent0 $agent1; do
  wait "$pid" || status=$?
done
wait $second || status2=$?
trap - EXIT
[ $status -eq 0 ] || { tail -n 5 "$out"/logs/*.log; echo "the first run was stopped" >&2; exit 1; }
if [ -z "$session" ]; then
  [ $status2 -ne 0 ] && [ $status2 -ne 124 ] ||
    { cat "$out/logs/second.log"; echo "the second coordinator exited $status2" >&2; exit 1; }
fi
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/first/errors.csv"

if [ -z "$session" ]; then
  first_session=$(sed -n 's/^coordinator: .*, session \([0-9]*\),.*/\1/p' "$out/logs/coordinator.log" | head -n 1)
  second_session=$(sed -n 's/^coordinator: .*, session \([0-9]*\),.*/\1/p' "$out/logs/second.log" | head -n 1)
  [ -n "$first_session" ] && [ -n "$second_session" ] ||
    { echo "the coordinators did not say their sessions" >&2; exit 1; }
  notice='two coordinators are writing DLC_REPETITION'
  names="session $first_session|session $second_session"
else
  notice="two writers with the coordinator's key are writing DLC_REPETITION in session $session"
  names="in session $session"
fi
for log in plant agent0 agent1 coordinator second; do
  line=$(grep -F "$notice" "$out/logs/$log.log" | head -n 1)
  echo "$log: $line"
  [ -n "$line" ] || { cat "$out/logs/$log.log"; echo "$log did not name the second coordinator" >&2; exit 1; }
  echo "$names" | tr '|' '\n' | while read -r name; do
    echo "$line" | grep -qF "$name" || { echo "$log's line does not name $name" >&2; exit 1; }
  done
done
# Each keyed receiver accepted both coordinators' messages in their own order: none is a replay.
for log in plant agent0 agent1; do
  if grep unauthenticated "$out/logs/$log.log" | grep -q replayed; then
    echo "$log counted replayed messages" >&2
    exit 1
  fi
done
echo "second coordinator (${1:-sessions}): named by every process, the first run unchanged"
