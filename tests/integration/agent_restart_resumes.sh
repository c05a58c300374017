#!/bin/sh
# Usage: agent_restart_resumes.sh [lockstep|batch] [DROP]
# SIGKILL an axis agent in the middle of a run (twice, at different repetitions) and start it
# again with the same --memory folder: it resumes from its saved memory, and errors.csv equals
# `dlc simulate`'s to 1e-12.
#   lockstep (default): the plant runs any repetition the agent could not record again.
#   batch: protocol.mode batch, the tables played on the plant's clock at a quarter of real
#     time (0.25 s a repetition, so that a kill lands while one plays); the restarted agent
#     sends its table again and gets its history again.
# DROP > 0: every LCM datagram is also lost with probability DROP (scripts/lossy_link, this
# namespace only), and the firewall must really have dropped some.
# Example 1, a = 5, T = 0.004 (p = 250) so that a repetition takes long enough to be cut.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
mode=${1:-lockstep}
drop=${2:-0}
case $mode in lockstep | batch) ;; *) echo "usage: $0 [lockstep|batch] [DROP]" >&2; exit 2 ;; esac
if [ "$drop" != 0 ] && [ -z "${DLC_UNDER_LOSSY_LINK:-}" ]; then
  DLC_UNDER_LOSSY_LINK=1 exec "$DLC_SOURCE_DIR/scripts/lossy_link" --drop "$drop" -- "$0" "$@"
fi
fresh_out
mkdir -p "$out/logs" "$out/memory"
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
# C_i B_i of Example 1 (C_i, B_i = 1), given to every process alike (dlc launch computes it).
set -- --set plant.coupling=5 --set sample_time=0.004 --set repetitions=30 \
  --set "plots.repetitions=[1,30]" \
  --set axes.0.input_influence=0.099 --set axes.1.input_influence=0.077
[ "$mode" = lockstep ] || set -- "$@" --set protocol.mode=batch --set protocol.time_scale=0.25

simulate "$out" "$scenario" "$@"

"$DLC_BIN/plant_server" --scenario "$scenario" "$@" > "$out/logs/plant.log" 2>&1 &
plant=$!
"$DLC_BIN/axis_agent" --scenario "$scenario" "$@" --axis 0 --memory "$out/memory" \
  > "$out/logs/agent0.log" 2>&1 &
agent0=$!
"$DLC_BIN/axis_agent" --scenario "$scenario" "$@" --axis 1 --memory "$out/memory" \
  > "$out/logs/agent1.log" 2>&1 &
agent1=$!
"$DLC_BIN/coordinator" --scenario "$scenario" "$@" --out "$out/distributed" \
  > "$out/logs/coordinator.log" 2>&1 &
coordinator=$!
trap 'kill $plant $agent0 $agent1 $coordinator 2>/dev/null || true' EXIT

kills=0
for at in 5 17; do
  wait_for_rep $at
  sleep 0.02  # into the next repetition
  kill -KILL $agent1
  wait $agent1 2>/dev/null || true
  kills=$((kills + 1))
  echo "killed axis_agent 1 after $(progress) repetitions"
  sleep 0.3
  "$DLC_BIN/axis_agent" --scenario "$scenario" "$@" --axis 1 --memory "$out/memory" \
    >> "$out/logs/agent1.log" 2>&1 &
  agent1=$!
done

finish_run

# Each restart resumed from memory: its first line names a repetition after the first.
resumed=$(grep -c 'next repetition [1-9][0-9]*' "$out/logs/agent1.log")
grep 'axis_agent 1: example1' "$out/logs/agent1.log"
if grep -q 'next repetition 1,' "$out/logs/agent1.log" && [ "$(grep -c 'next repetition 1,' "$out/logs/agent1.log")" -gt 1 ]; then
  echo "a restarted agent began from repetition 1: it did not resume from its memory" >&2
  exit 1
fi
[ "$resumed" -eq $((kills + 1)) ] || { echo "expected $((kills + 1)) agent starts, saw $resumed" >&2; exit 1; }
grep -h 'restart' "$out/logs/plant.log" "$out/logs/agent1.log" | tail -n 3
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/distributed/errors.csv"
if [ "$drop" != 0 ]; then
  dropped=$(iptables -L INPUT -v -x -n | awk '/statistic/ { n += $1 } END { print n + 0 }')
  echo "the firewall dropped $dropped LCM datagrams"
  [ "$dropped" -gt 0 ] || { echo "nothing was dropped: did scripts/lossy_link apply?" >&2; exit 1; }
fi
cat "$out/distributed/plant_stats.csv"
echo "$mode: agent killed $kills times and restarted: results unchanged"
