#!/bin/sh
# Lock-step over a lossy link: every LCM datagram is duplicated with probability 0.1 and each
# copy dropped with probability 0.1 (iptables statistic, scripts/lossy_link, this namespace
# only). The run is slower (retransmissions) but its errors.csv equals `dlc simulate`'s to 1e-12.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set repetitions=20 --set "plots.repetitions=[1,20]"

simulate "$out" "$scenario" "$@"
launch "$out" "$DLC_SOURCE_DIR/scripts/lossy_link" --drop 0.1 --duplicate 0.1 -- \
  "$DLC_BIN/dlc" launch "$scenario" "$@"
retransmissions=$(plant_retransmissions "$out")
[ "${retransmissions:-0}" -gt 0 ] || { echo "no retransmission: were packets lost at all?" >&2; exit 1; }
expect_same_errors "$out"
echo "lossy link: results unchanged"
