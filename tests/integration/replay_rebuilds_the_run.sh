#!/bin/sh
# Usage: replay_rebuilds_the_run.sh lockstep|realtime|batch
# `dlc replay` of a run's LCM log rebuilds its folder: a keyed run (dlc keys, dlc launch --keys)
# recorded by the real lcm-logger (dlc launch --lcm-log) in protocol MODE, then
# `dlc replay LOG --keys` into a new folder: errors.csv, history.csv, plant_stats.csv and every
# plot equal, byte for byte (cmp), the coordinator's own; every record's tag was checked (the
# replay says so, refusing none); and the replay published nothing (it ran without LCM).
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
require_lcm_logger
mode=${1:?usage: $0 lockstep|realtime|batch}
fresh_out
set -- "$DLC_SOURCE_DIR/scenarios/example1.yaml" --set plant.coupling=5 --set repetitions=4
case $mode in
  lockstep) ;;
  realtime) set -- "$@" --set protocol.mode=realtime --set protocol.time_scale=0.25 ;;
  batch) set -- "$@" --set protocol.mode=batch --set protocol.time_scale=0 ;;
  *) echo "usage: $0 lockstep|realtime|batch" >&2; exit 2 ;;
esac
run_logged "$out/keys.log" "$DLC_BIN/dlc" keys --out "$out/keys" --axes 2
launch "$out" "$DLC_BIN/dlc" launch "$@" --keys "$out/keys" --lcm-log "$out/run.lcm"

# The replay runs in a network namespace of its own with no route at all: had it opened LCM
# to publish, it could not have.
run_logged "$out/replay.log" unshare -n "$DLC_BIN/dlc" replay "$out/run.lcm" \
  --config "$out/launch/config/coordinator.yaml" --keys "$out/keys" --out "$out/replay"
grep -q "0 refused and left out" "$out/replay.log" ||
  { cat "$out/replay.log"; echo "the replay of an untouched log refused something" >&2; exit 1; }
grep -q "unauthenticated 0 (none)" "$out/replay.log" ||
  { cat "$out/replay.log"; echo "the replay did not check the records' tags" >&2; exit 1; }
compared=0
for file in errors.csv history.csv plant_stats.csv $(cd "$out/launch" && ls ./*.svg); do
  cmp "$out/launch/$file" "$out/replay/$file" ||
    { echo "$mode: dlc replay's $file differs from the coordinator's" >&2; exit 1; }
  compared=$((compared + 1))
done
[ "$compared" -ge 5 ] || { echo "$mode: only $compared files compared" >&2; exit 1; }
echo "$mode: dlc replay rebuilt $compared files byte for byte: $(ls "$out/replay" | tr '\n' ' ')"
