#!/bin/sh
# scripts/latency_study at its smallest: Example 1 (3 repetitions) in lock-step over emulated
# hosts at 0 and 1 ms of kernel latency (tools/nfqueue_delay on every host). Its
# latency_study.csv must have both rows, status ok, 3 repetitions, and final max|e| equal to
# `dlc simulate`'s last repetition (lock-step results do not depend on the network); each
# host's delayer must have held at least one packet per step and repetition of the 1 ms run,
# and the script must leave none of its namespaces behind.
# Needs root (the script makes its own namespaces; registered NO_NETNS), nfqueue_delay and
# iptables; otherwise exits 77 (SKIP).
set -eu
# shellcheck source=SCRIPTDIR/common.sh disable=SC1091
. "$(dirname "$0")/common.sh"
: "${out:=}"  # (set by fresh_out)
require_programs dlc plant_server axis_agent coordinator
skip() {
  echo "SKIP: $*" >&2
  exit 77
}
[ "$(id -u)" -eq 0 ] || skip "needs root (network namespaces, iptables)"
[ -x "$DLC_BIN/nfqueue_delay" ] ||
  skip "$DLC_BIN/nfqueue_delay not built (apt-get install libnetfilter-queue-dev, reconfigure)"
command -v iptables > /dev/null 2>&1 || skip "no iptables"
fresh_out
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
repetitions=3

simulate "$out" "$scenario" --set repetitions=$repetitions --no-plots
steps=$(awk -F, 'NR > 1 { n++ } END { print n }' "$out/simulate/history.csv")
steps=$((steps / (2 * repetitions) - 1))

status=0
DLC_BIN=$DLC_BIN "$DLC_SOURCE_DIR/scripts/latency_study" "$scenario" --out "$out/study" \
  --modes lockstep --latencies-ms 0,1 --loss 0 --set repetitions=$repetitions --budget-s 120 \
  > "$out/study.log" 2>&1 &
study_pid=$!
wait "$study_pid" || status=$?
cat "$out/study.log"
csv=$out/study/latency_study.csv
if grep -q 'cannot build the emulated hosts' "$out/study.log" ||
  grep -q 'could not bind NFQUEUE\|no NFQUEUE target' "$csv" 2>/dev/null; then
  skip "no emulated hosts or no NFQUEUE here"
fi
[ "$status" -eq 0 ] || { echo "latency_study ended with status $status" >&2; exit 1; }

leftover=$(ip netns list | grep "^dlcmh-$study_pid-" || true)
[ -z "$leftover" ] || { echo "latency_study left namespaces behind: $leftover" >&2; exit 1; }

header=mode,latency_ms,jitter_ms,loss_percent,repetitions,final_max_abs_error_axis0,final_max_abs_error_axis1,misses,retransmissions,wall_time_s,status
[ "$(head -n 1 "$csv")" = "$header" ] ||
  { echo "unexpected header in $csv: $(head -n 1 "$csv")" >&2; exit 1; }
# simulate's last repetition, axis 0 and 1, against each row's final max|e| (to 1e-12).
awk -F, -v reps=$repetitions '
  FNR == 1 { file++; next }
  file == 1 && $1 == reps { final[$2] = $3; next }
  file == 2 {
    rows++
    want = (rows == 1) ? 0 : 1
    if ($1 != "lockstep" || $2 != want || $4 != 0 || $5 != reps || $NF != "\"ok\"") {
      print "row " rows ": expected lockstep, " want " ms, 0 %, " reps " repetitions, ok: " $0 > "/dev/stderr"
      bad = 1
    }
    for (a = 0; a <= 1; a++) {
      d = $(6 + a) - final[a]; if (d < 0) d = -d
      if ($(6 + a) == "" || !(d <= 1e-12)) {
        print "row " rows " axis " a ": final max|e| " $(6 + a) ", dlc simulate " final[a] > "/dev/stderr"
        bad = 1
      }
    }
  }
  END {
    if (rows != 2) { print "expected 2 rows, got " rows > "/dev/stderr"; bad = 1 }
    exit bad
  }' "$out/simulate/errors.csv" "$csv"
echo "latency_study.csv: both rows ok, final max|e| equal to dlc simulate's"

md_rows=$(grep -c '^| lockstep |' "$out/study/latency_study.md")
[ "$md_rows" -eq 2 ] || { echo "latency_study.md has $md_rows rows, expected 2" >&2; exit 1; }
for host in plant agent0 agent1 coord; do
  log=$out/study/runs/lockstep_1ms_0pct/logs/nfqueue_delay.$host.log
  delayed=$(sed -n 's/.*delayed \([0-9]*\) packets.*/\1/p' "$log" 2>/dev/null)
  [ "${delayed:-0}" -ge $((repetitions * steps)) ] ||
    { echo "$host: only ${delayed:-0} packets held 1 ms (expected >= $((repetitions * steps)))" >&2; exit 1; }
  echo "$host: $delayed packets held 1 ms"
done
if command -v gnuplot > /dev/null 2>&1; then
  for png in final_error_vs_latency.png lockstep_error_histories.png; do
    [ -s "$out/study/$png" ] || { echo "no $png" >&2; exit 1; }
  done
fi
echo "latency_study: lock-step at 0 and 1 ms equals dlc simulate"
