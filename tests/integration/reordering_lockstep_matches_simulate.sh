#!/bin/sh
# Lock-step over a network that also delays and reorders: every process's LcmNode injects
# receive faults from $DLC_LCM_FAULTS (seeded; see transport/fault_plan.h): 15% of messages lost,
# 10% duplicated, 30% held back up to 4 ms, so later messages overtake them. The run's
# errors.csv must equal `dlc simulate`'s to 1e-12, and the faults must really have happened
# (the plant retransmitted far more than a clean run does).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
for program in dlc plant_server axis_agent coordinator; do
  [ -x "$DLC_BIN/$program" ] || { echo "build $program first (target dlc_integration)" >&2; exit 1; }
done
out=$DLC_TEST_OUT
rm -rf "$out"
mkdir -p "$out"
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set repetitions=10 --set "plots.repetitions=[1,10]"

"$DLC_BIN/dlc" simulate "$scenario" "$@" --out "$out/simulate" > "$out/simulate.log" 2>&1
status=0
DLC_LCM_FAULTS="drop=0.15,duplicate=0.1,delay=0.3,max_delay_ms=4,seed=20261213" \
  "$DLC_BIN/dlc" launch "$scenario" "$@" --out "$out/launch" > "$out/launch.log" 2>&1 || status=$?
[ $status -ne 77 ] || { cat "$out/launch.log"; exit 77; }
[ $status -eq 0 ] || { cat "$out/launch.log"; tail -n 3 "$out"/launch/logs/*.log; exit 1; }
grep -h 'retransmissions' "$out/launch/logs/plant_server.log"
retransmissions=$(sed -n 's/.*retransmissions \([0-9]*\),.*/\1/p' "$out/launch/logs/plant_server.log")
# A clean run retransmits a handful of times at start-up; these faults cause hundreds.
[ "${retransmissions:-0}" -gt 50 ] ||
  { echo "only ${retransmissions:-0} retransmissions: did DLC_LCM_FAULTS reach the processes?" >&2; exit 1; }
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/launch/errors.csv"
echo "delayed, reordered, lost and duplicated messages: results unchanged"
