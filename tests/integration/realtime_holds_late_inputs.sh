#!/bin/sh
# protocol.mode realtime over four emulated hosts (emulated_hosts.sh), Example 1 (a = 5, T = 20
# ms, the plant's clock at real speed):
#  1. No injected latency (round trips ~0.1 ms against a 20 ms period): zero misses, and
#     errors.csv equals `dlc simulate`'s (= lock-step's) to 1e-12.
#  2. 25 ms one-way latency in the kernel (tools/nfqueue_delay on the plant's and both agents'
#     hosts), more than T: the run still completes; inputs miss their deadline and are counted
#     (errors.csv's misses, plant_stats.csv), and history.csv holds the held inputs: every row
#     with held = 1 has the previous sample's u, and the held rows of each repetition and axis
#     are as many as errors.csv's misses.
# Needs root (registered NO_NETNS); part 2 needs nfqueue_delay and iptables' NFQUEUE. Otherwise
# exits 77 (SKIP).
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
[ -x "$DLC_BIN/nfqueue_delay" ] ||
  { echo "SKIP: $DLC_BIN/nfqueue_delay not built (apt-get install libnetfilter-queue-dev, reconfigure)" >&2; exit 77; }
command -v iptables > /dev/null 2>&1 || { echo "SKIP: no iptables" >&2; exit 77; }
. "$here/emulated_hosts.sh"
emulated_hosts_up
fresh_out
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set repetitions=5 --set "plots.repetitions=[1,5]" \
  --set protocol.mode=realtime --set protocol.time_scale=1

misses_of() {  # misses_of DIR: the misses column's sum
  awk -F, 'NR == 1 { for (c = 1; c <= NF; ++c) if ($c == "misses") col = c; next }
           { n += $col } END { print n + 0 }' "$1/errors.csv"
}

# 1. No latency.
emulated_hosts_study realtime_no_latency "$scenario" "$@"
misses=$(misses_of "$out/realtime_no_latency/distributed")
[ "$misses" -eq 0 ] || { echo "realtime without latency missed $misses inputs" >&2; exit 1; }
log=$out/realtime_no_latency/logs/coordinator.log
! grep -q "missed their deadline\|missed$" "$log" ||
  { echo "realtime without misses warned of misses:" >&2; grep "missed" "$log" >&2; exit 1; }
echo "realtime_no_latency: 0 misses; $(grep 'plant clock' "$log")"

# 2. 25 ms one-way into the plant and into each agent.
for host in plant agent0 agent1; do
  emulated_hosts_delay "$host" "$out/nfqueue_delay.$host.log" 25 0 7 ||
    { echo "SKIP: no kernel latency here" >&2; exit 77; }
done
emulated_hosts_compare=0
emulated_hosts_study realtime_25ms "$scenario" "$@"
result=$out/realtime_25ms/distributed
misses=$(misses_of "$result")
cat "$result/plant_stats.csv"
[ "$misses" -gt 0 ] || { echo "25 ms one-way against T = 20 ms and no input missed?" >&2; exit 1; }
plant_misses=$(awk -F, 'NR == 1 { for (c = 1; c <= NF; ++c) if ($c == "misses") col = c; next }
                        { print $col }' "$result/plant_stats.csv")
[ "$plant_misses" -eq "$misses" ] ||
  { echo "errors.csv counts $misses misses, the plant $plant_misses" >&2; exit 1; }
# history.csv: rep,axis,k,t,y_desired,y,error,u,held. Every held row repeats the previous u;
# per (rep, axis) the held rows are errors.csv's misses.
awk -F, -v errors="$result/errors.csv" '
  BEGIN { while ((getline line < errors) > 0) { split(line, f, ","); if (f[1] != "rep") want[f[1] "," f[2]] = f[5] } }
  NR == 1 { if ($0 != "rep,axis,k,t,y_desired,y,error,u,held") { print "history.csv header: " $0 > "/dev/stderr"; bad = 1; exit 1 } next }
  $9 == 1 { key = $1 "," $2
            if ($3 == 0 || prev_key != key || $8 != prev_u) {
              printf "rep %s axis %s k %s: held, but u %s is not the previous u %s\n", $1, $2, $3, $8, prev_u > "/dev/stderr"; bad = 1 }
            held[key]++ }
  { prev_key = $1 "," $2; prev_u = $8 }
  END { if (bad) exit 1
        for (key in want) if (held[key] + 0 != want[key] + 0) {
          printf "rep,axis %s: %d held rows, errors.csv says %d misses\n", key, held[key], want[key] > "/dev/stderr"; exit 1 }
        n = 0; for (key in held) n += held[key]; print "history.csv: " n " held inputs, each the previous sample'"'"'s u" }' \
  "$result/history.csv"
# Held inputs change the learning: the errors are not simulate's.
if "$here/compare_errors.sh" "$out/realtime_25ms/simulate/errors.csv" "$result/errors.csv" 2> /dev/null; then
  echo "with $misses misses the errors still equal simulate's: were inputs really held?" >&2
  exit 1
fi
# The coordinator says so as the run goes: once a warning, and the progress lines count them.
log=$out/realtime_25ms/logs/coordinator.log
warnings=$(grep -c "^coordinator: warning: repetition [0-9]*: [0-9]* inputs missed their deadline" "$log" || true)
[ "$warnings" -eq 1 ] || { echo "$warnings warnings of missed inputs, not 1:" >&2; cat "$log" >&2; exit 1; }
shown=$(awk '/^rep / { n = split($0, parts, ", "); for (i = 2; i <= n; ++i) { split(parts[i], w, " "); s += w[1] } }
             END { print s + 0 }' "$log")
[ "$shown" -eq "$misses" ] ||
  { echo "the progress lines count $shown missed inputs, errors.csv $misses" >&2; grep "^rep " "$log" >&2; exit 1; }
echo "realtime_25ms: $(grep "warning: repetition" "$log")"
echo "realtime_25ms: $misses inputs missed and held; $(grep 'plant clock' "$log")"
