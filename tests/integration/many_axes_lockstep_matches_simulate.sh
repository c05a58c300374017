#!/bin/sh
# dlc launch with many agents: a chain of N subsystems from `dlc scenario chain` runs as
# plant_server, N axis_agents and the coordinator (lock-step, in this private network namespace)
# and gives the same errors.csv as the in-process `dlc simulate`, to 1e-12: N = 16 over udpm
# (every process hears every datagram) and N = 8 over mpudpm (one port per channel).
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out

check() {
  name=$1 axes=$2 url=$3
  repetitions=5
  run_logged "$out/$name.generate.log" "$DLC_BIN/dlc" scenario chain --axes "$axes" \
    --repetitions "$repetitions" --out "$out/$name.yaml"
  simulate "$out/$name" "$out/$name.yaml" --no-plots
  launch "$out/$name" "$DLC_BIN/dlc" launch "$out/$name.yaml" --no-plots --lcm-url "$url"
  expect_same_errors "$out/$name"
  # Every axis reported every repetition: N agents ran, not fewer.
  axes_seen=$(tail -n +2 "$out/$name/launch/errors.csv" | cut -d, -f2 | sort -u | wc -l)
  rows=$(($(wc -l < "$out/$name/launch/errors.csv") - 1))
  [ "$axes_seen" -eq "$axes" ] && [ "$rows" -eq $((axes * repetitions)) ] ||
    { echo "$name: $axes_seen axes and $rows rows in errors.csv, expected $axes and $((axes * repetitions))" >&2; exit 1; }
  agents=$(ls "$out/$name/launch/logs" | grep -c '^axis_agent[0-9]*\.log$')
  [ "$agents" -eq "$axes" ] || { echo "$name: $agents agent logs, expected $axes" >&2; exit 1; }
  echo "$name: $axes agents over $url: errors.csv equals dlc simulate's ($rows rows)"
}

check chain16_udpm 16 'udpm://239.255.76.67:7667?ttl=0'
check chain8_mpudpm 8 'mpudpm://239.255.76.67:7667?ttl=0'
