#!/bin/sh
# `dlc watch` against running launches (real processes over LCM udpm):
#   1. line mode (stdout a file), with the coordinator's key (everything checked): one line per
#      repetition, each axis's max|e| and rms those of the run's errors.csv (to the 4 digits it
#      prints), nothing marked unverified, nothing rejected;
#   2. on a terminal (tmux: the pane's screen read with capture-pane), with the plant's key
#      (which checks DLC_REPETITION and PLANT_STATUS, not the reports): the screen, drawn in
#      place (one header, not a scroll of them), shows the repetition, both axes' max|e| of the
#      last repetition as in errors.csv, marked unverified, and the plant's line; Ctrl-C sent
#      with send-keys ends it;
#   3. it publishes nothing: lcm-logger records while it watches with no run: the log holds no
#      message but LCM's own LCM_SELF_TEST (LCM's udpm start-up check, not dlc's).
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc dlc_watch plant_server axis_agent coordinator
command -v tmux >/dev/null 2>&1 || { echo "tmux is not installed (apt-get install tmux)" >&2; exit 77; }
command -v lcm-logger >/dev/null 2>&1 || { echo "lcm-logger is not installed" >&2; exit 77; }
fresh_out
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
run_logged "$out/keys.log" "$DLC_BIN/dlc" keys --out "$out/keys" --axes 2
watcher=
tmux_socket="dlc_watch_test_$$"
cleanup() {
  [ -z "$watcher" ] || kill "$watcher" 2>/dev/null || true
  tmux -L "$tmux_socket" kill-server 2>/dev/null || true
}
trap cleanup EXIT
# sci COLUMN REP AXIS: errors.csv's COLUMN (3 max|e|, 4 rms) as dlc watch prints it.
sci() { awk -F, -v c="$1" -v r="$2" -v a="$3" '$1 == r && $2 == a { printf "%.3e", $c }' "$4"; }

# 1. Line mode.
reps=5
"$DLC_BIN/dlc" watch --keys "$out/keys/coordinator.key" --repetitions $reps > "$out/lines.txt" 2> "$out/lines.err" &
watcher=$!
sleep 0.5
launch "$out/lines" "$DLC_BIN/dlc" launch "$scenario" --set plant.coupling=5 --set repetitions=$reps \
  --keys "$out/keys"
sleep 0.5
kill -INT "$watcher"
wait "$watcher" || { cat "$out/lines.err"; echo "dlc watch did not end cleanly on SIGINT" >&2; exit 1; }
watcher=
cat "$out/lines.txt"
[ "$(grep -c '^rep ' "$out/lines.txt")" -eq $reps ] ||
  { echo "line mode: not one line per repetition" >&2; exit 1; }
errors=$out/lines/launch/errors.csv
for rep in $(seq 1 $reps); do
  line=$(grep "^rep $rep/$reps " "$out/lines.txt")
  for axis in 0 1; do
    want="axis$axis max|e| $(sci 3 "$rep" $axis "$errors") rms $(sci 4 "$rep" $axis "$errors")"
    echo "$line" | grep -qF "$want" || { echo "line mode: rep $rep lacks '$want'" >&2; exit 1; }
  done
done
grep -q "unverified" "$out/lines.txt" && { echo "line mode: the coordinator's key left something unverified" >&2; exit 1; }
grep -q "rejected none" "$out/lines.txt" || { echo "line mode: rejected messages in a clean run" >&2; exit 1; }
echo "line mode: $reps lines, every max|e| and rms as errors.csv's"

# 2. On a terminal (tmux), a slower run (realtime at half speed) so that the screen is seen live.
reps=6
tmux -L "$tmux_socket" new-session -d -s watch -x 160 -y 30 \
  "'$DLC_BIN/dlc' watch --keys '$out/keys/plant.key' --repetitions $reps; sleep 30"
launch "$out/screen" "$DLC_BIN/dlc" launch "$scenario" --set plant.coupling=5 --set repetitions=$reps \
  --set protocol.mode=realtime --set protocol.time_scale=0.5 --keys "$out/keys"
errors=$out/screen/launch/errors.csv
want0="axis0  rep $reps  max|e| $(sci 3 $reps 0 "$errors")"
want1="axis1  rep $reps  max|e| $(sci 3 $reps 1 "$errors")"
i=0
until tmux -L "$tmux_socket" capture-pane -p -t watch > "$out/screen.txt" &&
      grep -qF "$want0" "$out/screen.txt" && grep -qF "$want1" "$out/screen.txt" &&
      grep -q "rep $reps/$reps stopped" "$out/screen.txt"; do
  i=$((i + 1))
  [ $i -lt 50 ] || { cat "$out/screen.txt"; echo "screen: no '$want0' / '$want1' / rep $reps" >&2; exit 1; }
  sleep 0.1
done
cat "$out/screen.txt"
[ "$(grep -c '^session ' "$out/screen.txt")" -eq 1 ] || { echo "screen: not redrawn in place" >&2; exit 1; }
grep -q "^axis0 .*(unverified)" "$out/screen.txt" && grep -q "^axis1 .*(unverified)" "$out/screen.txt" ||
  { echo "screen: the reports, which the plant's key cannot check, are not marked unverified" >&2; exit 1; }
grep -q "^plant  misses " "$out/screen.txt" || { echo "screen: no plant line" >&2; exit 1; }
tmux -L "$tmux_socket" send-keys -t watch C-c
i=0
until ! tmux -L "$tmux_socket" list-panes -t watch -F '#{pane_current_command}' 2>/dev/null | grep -q dlc_watch; do
  i=$((i + 1))
  [ $i -lt 50 ] || { echo "screen: Ctrl-C did not end dlc watch" >&2; exit 1; }
  sleep 0.1
done
tmux -L "$tmux_socket" kill-server 2>/dev/null || true
echo "screen: drawn in place with both axes and rep $reps/$reps; Ctrl-C ended it"

# 3. It publishes nothing.
chrt -f 1 lcm-logger --force "$out/idle.lcm" > "$out/logger.log" 2>&1 &
logger=$!
sleep 1
"$DLC_BIN/dlc" watch > /dev/null 2>&1 &
watcher=$!
sleep 1.5
kill -INT "$watcher"
wait "$watcher" || true
watcher=
kill -INT "$logger"
wait "$logger" || true
events=$(python3 "$here/lcm_log_edit.py" list "$out/idle.lcm" | awk '{print $1}' | sort | uniq -c | tr -s ' ')
echo "recorded while dlc watch ran alone:${events:- nothing}"
python3 "$here/lcm_log_edit.py" list "$out/idle.lcm" | awk '$1 != "LCM_SELF_TEST"' | grep . &&
  { echo "dlc watch published the messages above" >&2; exit 1; }
echo "dlc watch published nothing"
