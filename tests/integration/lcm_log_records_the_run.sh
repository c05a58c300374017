#!/bin/sh
# `dlc launch --lcm-log` records the run with the real lcm-logger: reading the log with LCM's own
# reader (lcm_log_reader), every event decodes as its channel's type, all share one session, the
# plant's published outputs and the agents' inputs equal the coordinator's history.csv exactly,
# and each repetition has its START and END, with a STOP at the end. It runs with --no-plots
# (the log, not the plots, is under test): the coordinator then writes the CSVs and no PNG.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator lcm_log_reader
require_lcm_logger
fresh_out

repetitions=3
"$DLC_BIN/dlc" launch "$DLC_SOURCE_DIR/scenarios/example1.yaml" --set plant.coupling=5 \
  --set repetitions=$repetitions --lcm-log "$out/run.lcm" --out "$out/launch" --no-plots \
  > "$out/launch.log" 2>&1 || { cat "$out/launch.log"; exit 1; }
for drawn in "$out/launch"/*.svg "$out/launch"/*.png; do
  [ ! -e "$drawn" ] || { echo "dlc launch --no-plots left $drawn" >&2; exit 1; }
done
grep -q "LCM log of every channel in $out/run.lcm" "$out/launch.log" ||
  { cat "$out/launch.log"; echo "dlc launch did not say where the LCM log is" >&2; exit 1; }
"$DLC_BIN/lcm_log_reader" "$out/run.lcm" "$out/launch/history.csv" 2 $repetitions
