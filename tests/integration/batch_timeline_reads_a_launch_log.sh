#!/bin/sh
# scripts/batch_timeline reads the LCM log of a real batch run (`dlc launch --lcm-log`, the real
# lcm-logger): it finds every repetition whole (START, the plant's DONE, both axes' histories and
# reports, the next START), and each step it prints lies within the whole repetition, as the
# protocol orders them (a step read at a wrong offset would find no repetition, or steps beyond it).
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
require_lcm_logger
fresh_out

repetitions=12 skip=2
"$DLC_BIN/dlc" launch "$DLC_SOURCE_DIR/scenarios/example1.yaml" --set plant.coupling=5 \
  --set repetitions=$repetitions --set protocol.mode=batch --set protocol.time_scale=0 \
  --lcm-log "$out/run.lcm" --out "$out/launch" --no-plots > "$out/launch.log" 2>&1 ||
  { cat "$out/launch.log"; exit 1; }
"$DLC_SOURCE_DIR/scripts/batch_timeline" "$out/run.lcm" --skip $skip > "$out/timeline.txt"
cat "$out/timeline.txt"
# Repetitions skip + 1 .. repetitions - 1 (the last has no next START).
grep -q ": $((repetitions - skip - 1)) repetitions ($skip left out at the start)" "$out/timeline.txt" ||
  { echo "batch_timeline did not find repetitions $((skip + 1))..$((repetitions - 1)) whole" >&2; exit 1; }
[ "$(grep -c ' ms$' "$out/timeline.txt")" -eq 7 ] ||
  { echo "expected 7 steps (START -> DONE, 2 histories, 2 reports, next START, whole)" >&2; exit 1; }
whole=$(awk '/START -> START/ { print $(NF - 1) }' "$out/timeline.txt")
awk -v whole="$whole" '/ ms$/ && !/START -> START/ {
    if ($(NF - 1) < 0 || $(NF - 1) > whole) { print "step out of its repetition: " $0; bad = 1 }
  } END { exit bad }' "$out/timeline.txt" >&2
echo "batch_timeline: every repetition whole, every step within it"
