#!/bin/sh
# Lock-step over a network that also delays and reorders: every process's bus (a FaultyBus around its LcmBus) injects
# receive faults from $DLC_LCM_FAULTS (seeded; see dlc/transport/fault_plan.h): 15% of messages lost,
# 10% duplicated, 30% held back up to 4 ms, so later messages overtake them. The run's
# errors.csv must equal `dlc simulate`'s to 1e-12, and the faults must really have happened
# (the plant retransmitted far more than a clean run does).
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set repetitions=10 --set "plots.repetitions=[1,10]"

simulate "$out" "$scenario" "$@"
launch "$out" env DLC_LCM_FAULTS="drop=0.15,duplicate=0.1,delay=0.3,max_delay_ms=4,seed=20261213" \
  "$DLC_BIN/dlc" launch "$scenario" "$@"
retransmissions=$(plant_retransmissions "$out")
# A clean run retransmits a handful of times at start-up; these faults cause hundreds.
[ "${retransmissions:-0}" -gt 50 ] ||
  { echo "only ${retransmissions:-0} retransmissions: did DLC_LCM_FAULTS reach the processes?" >&2; exit 1; }
expect_same_errors "$out"
echo "delayed, reordered, lost and duplicated messages: results unchanged"
