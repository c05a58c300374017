#!/bin/sh
# Lock-step over a lossy link: every LCM datagram is duplicated with probability 0.1 and each
# copy dropped with probability 0.1 (iptables statistic, scripts/lossy_link, this namespace
# only). The run is slower (retransmissions) but its errors.csv equals `dlc simulate`'s to 1e-12.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
for program in dlc plant_server axis_agent coordinator; do
  [ -x "$DLC_BIN/$program" ] || { echo "build $program first (target dlc_integration)" >&2; exit 1; }
done
out=$DLC_TEST_OUT
rm -rf "$out"
mkdir -p "$out"
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set repetitions=20 --set "plots.repetitions=[1,20]"

"$DLC_BIN/dlc" simulate "$scenario" "$@" --out "$out/simulate" > "$out/simulate.log" 2>&1
status=0
"$DLC_SOURCE_DIR/scripts/lossy_link" --drop 0.1 --duplicate 0.1 -- \
  "$DLC_BIN/dlc" launch "$scenario" "$@" --out "$out/launch" > "$out/launch.log" 2>&1 || status=$?
[ $status -ne 77 ] || { cat "$out/launch.log"; exit 77; }
[ $status -eq 0 ] || { cat "$out/launch.log"; tail -n 3 "$out"/launch/logs/*.log; exit 1; }
grep -h 'retransmissions' "$out/launch/logs/plant_server.log"
retransmissions=$(sed -n 's/.*retransmissions \([0-9]*\),.*/\1/p' "$out/launch/logs/plant_server.log")
[ "${retransmissions:-0}" -gt 0 ] || { echo "no retransmission: were packets lost at all?" >&2; exit 1; }
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/launch/errors.csv"
echo "lossy link: results unchanged"
