#!/bin/sh
# dlc watch against real runs (dlc launch, keyed), inside this private network namespace:
# - line mode (its output a file): one line per repetition whose max|e| and rms are the run's
#   own (errors.csv, to the 4 digits shown), the channels the coordinator's key file checks
#   named; traced with strace through another run, not one datagram sent but LCM's self test;
# - on a terminal (tmux: send-keys starts it and stops it with C-c, capture-pane reads it): the
#   screen shows the session, the mode, the repetition, both axes' rows, the time left, and with
#   axis 0's key file axis 1's row marked unverified.
# Skips (77) without tmux or strace.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc dlc_watch plant_server axis_agent coordinator
fresh_out
for tool in tmux strace; do
  command -v $tool > /dev/null 2>&1 || { echo "needs $tool (apt-get install $tool)"; exit 77; }
done
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
run_logged "$out/keys.log" "$DLC_BIN/dlc" keys --out "$out/keys" --axes 2

# --- line mode ----------------------------------------------------------------------------
# watch_run NAME REPS WATCH_PREFIX...: dlc watch (behind WATCH_PREFIX, e.g. strace) with the
# coordinator's key file, in line mode, through a keyed dlc launch of REPS repetitions; waits
# for it to end by itself at the run's STOP.
watch_run() {
  name=$1 reps=$2
  shift 2
  : > "$out/$name.out"  # emptied first: an earlier run's lines would pass for this one's
  "$@" "$DLC_BIN/dlc" watch --repetitions "$reps" --keys "$out/keys/coordinator.key" \
    > "$out/$name.out" 2>&1 &
  watch=$!
  i=0
  until grep -q "^dlc watch: checked" "$out/$name.out" 2>/dev/null; do
    i=$((i + 1))
    [ $i -lt 200 ] || { echo "dlc watch did not start within 20 s" >&2; cat "$out/$name.out"; exit 1; }
    sleep 0.1
  done
  run_logged "$out/$name.launch.log" "$DLC_BIN/dlc" launch "$scenario" --set repetitions="$reps" \
    --keys "$out/keys" --no-plots --out "$out/$name"
  i=0
  while kill -0 $watch 2> /dev/null; do
    i=$((i + 1))
    [ $i -lt 100 ] || { echo "dlc watch did not end within 10 s of STOP" >&2; kill $watch; cat "$out/$name.out"; exit 1; }
    sleep 0.1
  done
  wait $watch || { echo "dlc watch exit $?" >&2; cat "$out/$name.out"; exit 1; }
}

watch_run lines 12
grep -q "checked: DLC_REPETITION, PLANT_STATUS, AXIS0_REPORT, AXIS1_REPORT; unverified: none" \
  "$out/lines.out" || { echo "the checked channels are not named:" >&2; cat "$out/lines.out"; exit 1; }
lines=$(grep -c '^rep [0-9]*/12 ' "$out/lines.out") || true
[ "$lines" -eq 12 ] || { echo "$lines repetition lines, expected 12:" >&2; cat "$out/lines.out"; exit 1; }
# Each axis's max|e| and rms as errors.csv has them, printed as dlc watch prints them (%.3e).
awk -F, 'NR > 1 { printf "rep %d axis%d max|e| %.3e rms %.3e\n", $1, $2, $3, $4 }' \
  "$out/lines/errors.csv" > "$out/expected.txt"
sed -n 's/^rep \([0-9]*\)\/12 /\1 /p' "$out/lines.out" |
  awk '{ rep = $1; for (i = 2; i <= NF; i++) if ($i ~ /^axis[0-9]+$/ && $(i+1) == "max|e|")
         printf "rep %d %s max|e| %s rms %s\n", rep, $i, $(i+2), substr($(i+4), 1, 9) }' \
  > "$out/shown.txt"
# A listener on UDP may miss a datagram (its line then says "no report heard"); what it shows
# must be the run's, and on loopback it hears nearly everything.
wrong=$(grep -cvxF -f "$out/expected.txt" "$out/shown.txt") || true
[ "$wrong" -eq 0 ] ||
  { echo "dlc watch shows numbers that are not the run's:" >&2; grep -vxF -f "$out/expected.txt" "$out/shown.txt" >&2; exit 1; }
shown=$(wc -l < "$out/shown.txt")
[ "$shown" -ge 20 ] ||
  { echo "dlc watch heard only $shown of 24 reports:" >&2; cat "$out/lines.out" >&2; exit 1; }
grep -q "stopped after repetition 12" "$out/lines.out" ||
  { echo "the run's end is not said:" >&2; tail -n 3 "$out/lines.out"; exit 1; }
echo "line mode: 12 repetition lines, $shown of 24 reports heard, each equal to errors.csv;" \
  "every channel checked with coordinator.key"

# --- it sends nothing ----------------------------------------------------------------------
# Every send syscall of dlc watch (and of dlc_watch, which it runs), traced through a run.
watch_run traced 4 strace -f -qq --seccomp-bpf -e trace=sendto,sendmsg,sendmmsg -s 96 \
  -o "$out/watch.strace"
sends=$(grep -c 'send' "$out/watch.strace") || true
foreign=$(grep 'send' "$out/watch.strace" | grep -vc 'LCM_SELF_TEST') || true
[ "$foreign" -eq 0 ] ||
  { echo "dlc watch sent $foreign datagrams besides LCM's self test:" >&2; grep send "$out/watch.strace" | grep -v LCM_SELF_TEST | head -n 5 >&2; exit 1; }
# It listened through the whole traced run: it heard the run start and its STOP (a listener on
# UDP, slowed by the tracer, may miss a repetition's datagrams; line mode above counts those).
{ grep -q '^rep [0-9]*/4 ' "$out/traced.out" && grep -q "stopped after repetition 4" "$out/traced.out"; } ||
  { echo "traced, dlc watch did not follow the run:" >&2; cat "$out/traced.out" >&2; exit 1; }
echo "traced through a run: $sends datagrams sent (LCM's own self test), none of dlc's"

# --- on a terminal ---------------------------------------------------------------------
tmux_() { tmux -L "dlc_watch_$$" -f /dev/null "$@"; }
stop_all() {
  [ -z "${launch:-}" ] || kill -INT "$launch" 2> /dev/null || true
  tmux_ kill-server 2> /dev/null || true
}
trap stop_all EXIT
tmux_ new-session -d -s watch -x 150 -y 30 sh
tmux_ send-keys -t watch "$DLC_BIN/dlc watch --repetitions 400 --keys $out/keys/axis0.key" Enter
: > "$out/screen_launch.log"  # emptied first, as above
"$DLC_BIN/dlc" launch "$scenario" --set repetitions=400 --keys "$out/keys" --no-plots \
  --out "$out/screen_run" > "$out/screen_launch.log" 2>&1 &
launch=$!
wait_for_launch "$out/screen_launch.log" '^rep  *8/400'
session=$(sed -n 's/.*session \([0-9]*\),.*/\1/p' "$out/screen_run/logs/coordinator.log" | head -n 1)
screen_has() { grep -q -- "$1" "$out/screen.txt"; }
i=0
while :; do
  tmux_ capture-pane -p -t watch > "$out/screen.txt"
  if screen_has "session $session  lockstep  p = 50  T = 0.02 s  repetition [0-9]*/400 (" &&
     screen_has "time left: about" && grep -Eq '^0 +[0-9]+ +[0-9.]+e[-+][0-9]+ ' "$out/screen.txt" &&
     grep -Eq '^1 +[0-9]+ +[0-9.]+e[-+][0-9]+ .*\[unverified\]' "$out/screen.txt"; then
    break
  fi
  i=$((i + 1))
  [ $i -lt 100 ] || { echo "the screen does not show the run within 10 s:" >&2; cat "$out/screen.txt" >&2; exit 1; }
  sleep 0.1
done
grep -Eq '^0 .*\[unverified\]' "$out/screen.txt" &&
  { echo "axis 0's row is checked with axis0.key yet marked unverified:" >&2; cat "$out/screen.txt" >&2; exit 1; }
tmux_ send-keys -t watch C-c
i=0
until [ "$(tmux_ display-message -p -t watch '#{pane_current_command}')" = sh ]; do
  i=$((i + 1))
  [ $i -lt 100 ] || { echo "C-c did not end dlc watch within 10 s" >&2; exit 1; }
  sleep 0.1
done
kill -INT "$launch"
wait "$launch" 2> /dev/null || true
launch=
echo "terminal: $(grep -m1 'repetition' "$out/screen.txt" | sed 's/  */ /g');" \
  "both axes shown, axis 1 unverified with axis0.key; C-c ended it"
