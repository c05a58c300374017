#!/bin/sh
# `dlc replay --keys` believes no record it cannot check, and a log that is not whole gives what
# it holds. One keyed lock-step run recorded by the real lcm-logger, its log then edited
# (lcm_log_edit.py, which says where each edit sits, independently of dlc):
#   flipped   a byte of max|e| flipped in every AXIS0_REPORT of rep 2: each named "bad tag"
#             with its event number and byte offset, and counted; rep 2 can then not be rebuilt,
#             so the replay is partial (exit 3) and holds rep 1 exactly as the run's first rows;
#             without keys the coordinator's own check refuses it, named and counted alike;
#   forged    an unsigned AXIS1_REPORT of rep 2 (max|e| 0) inserted before the real one: named
#             "unsigned"; the folder is the run's, byte for byte;
#   replayed  a PLANT_STATUS recorded twice, and in another log a DLC_REPETITION: the copy named
#             "replayed"; the folder is the run's;
#   cut       the log cut inside rep 3's first AXIS0_REPORT: exit 3, said to be cut short at
#             that event's byte, with reps 1 and 2 exactly as the run's first rows.
# And a log of two sessions (lcm-logger recording two launches): without --session the replay
# names both with their repetitions in one line (exit 1); --session picks each, rebuilt byte for
# byte.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
require_lcm_logger
command -v python3 >/dev/null 2>&1 || { echo "python3 is missing" >&2; exit 77; }
edit="$here/lcm_log_edit.py"
fresh_out
scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set repetitions=4
run_logged "$out/keys.log" "$DLC_BIN/dlc" keys --out "$out/keys" --axes 2
launch "$out" "$DLC_BIN/dlc" launch "$scenario" "$@" --keys "$out/keys" --lcm-log "$out/run.lcm"
config=$out/launch/config/coordinator.yaml

# replay NAME LOG STATUS [ARGS...]: dlc replay LOG --keys into $out/NAME, which must exit STATUS;
# --keys is the key set's folder, or $keys.
replay() {
  name=$1 log=$2 want=$3
  shift 3
  status=0
  timeout 60 "$DLC_BIN/dlc" replay "$log" --config "$config" --keys "${keys:-$out/keys}" \
    --out "$out/$name" "$@" > "$out/$name.log" 2>&1 || status=$?
  [ "$status" -eq "$want" ] ||
    { cat "$out/$name.log"; echo "$name: dlc replay exited $status, not $want" >&2; exit 1; }
}
# names NAME REASON EDITS: every "CHANNEL NUMBER OFFSET" line of EDITS is named in NAME's log
# as refused for REASON, and the replay counts exactly that many refused.
names() {
  name=$1 reason=$2 edits=$3
  count=0
  while read -r channel number offset; do
    grep -qF "event $number at byte $offset on $channel: refused ($reason), left out" \
      "$out/$name.log" ||
      { cat "$out/$name.log"; echo "$name: event $number at byte $offset ($channel) not named" >&2; exit 1; }
    count=$((count + 1))
  done <<END
$edits
END
  grep -q " $count refused and left out" "$out/$name.log" ||
    { cat "$out/$name.log"; echo "$name: not $count refused" >&2; exit 1; }
  echo "$name: $count named and refused ($reason)"
}
same_folder() {
  for file in errors.csv history.csv plant_stats.csv $(cd "$out/launch" && ls ./*.svg); do
    cmp "$out/launch/$file" "$out/$1/$file" || { echo "$1: $file differs from the run's" >&2; exit 1; }
  done
}
# first_rows NAME REPS: NAME's CSVs are the run's rows of repetitions 1..REPS, exactly.
first_rows() {
  for csv in errors.csv history.csv; do
    awk -F, -v n="$2" 'NR == 1 || $1 <= n' "$out/launch/$csv" > "$out/$1.expected.$csv"
    cmp "$out/$1.expected.$csv" "$out/$1/$csv" ||
      { echo "$1: $csv is not the run's first $2 repetitions" >&2; exit 1; }
  done
}

edits=$(python3 "$edit" flip "$out/run.lcm" "$out/flipped.lcm" AXIS0_REPORT 2)
replay flipped "$out/flipped.lcm" 3
names flipped "bad tag" "$edits"
first_rows flipped 1
grep -q "partial results: .* ends in repetition 2" "$out/flipped.log" ||
  { cat "$out/flipped.log"; echo "flipped: not said to be partial" >&2; exit 1; }

# Without keys the coordinator's own check (a report's max|e| must be its samples') refuses it
# when the flip changes max|e| by more than its margin (1e-10 relative: a bit of its second byte;
# the last bit is within it, and errors.csv holds the coordinator's own norms anyway).
edits=$(python3 "$edit" flip "$out/run.lcm" "$out/unkeyed.lcm" AXIS0_REPORT 2 1)
status=0
timeout 60 "$DLC_BIN/dlc" replay "$out/unkeyed.lcm" --config "$config" --out "$out/unkeyed" \
  > "$out/unkeyed.log" 2>&1 || status=$?
[ "$status" -eq 3 ] || { cat "$out/unkeyed.log"; echo "unkeyed: exit $status, not 3" >&2; exit 1; }
names unkeyed "its figures are not those of its own samples or its inputs not those the plant applied" "$edits"
first_rows unkeyed 1

edits=$(python3 "$edit" forge "$out/run.lcm" "$out/forged.lcm" AXIS1_REPORT 2)
replay forged "$out/forged.lcm" 0
names forged "unsigned" "$edits"
same_folder forged

edits=$(python3 "$edit" duplicate "$out/run.lcm" "$out/replayed.lcm" PLANT_STATUS 3)
keys=$out/keys/coordinator.key replay replayed "$out/replayed.lcm" 0  # the file, not the folder
names replayed "replayed" "$edits"
same_folder replayed

edits=$(python3 "$edit" duplicate "$out/run.lcm" "$out/repeated.lcm" DLC_REPETITION 2)
replay repeated "$out/repeated.lcm" 0
names repeated "replayed" "$edits"
same_folder repeated

edits=$(python3 "$edit" cut "$out/run.lcm" "$out/cut.lcm" AXIS0_REPORT 3)
replay cut "$out/cut.lcm" 3
first_rows cut 2
offset=$(echo "$edits" | cut -d' ' -f3)
grep -q "partial results: $out/cut.lcm is cut short (no whole event after byte $offset of" \
  "$out/cut.log" || { cat "$out/cut.log"; echo "cut: not said to be cut short at $offset" >&2; exit 1; }
echo "cut: partial, cut short at byte $offset, repetitions 1 and 2 rebuilt"

# Two sessions in one log: lcm-logger records two launches (without keys) one after the other.
chrt -f 1 lcm-logger --force "$out/two.lcm" > "$out/logger.log" 2>&1 &
logger=$!
trap 'kill "$logger" 2>/dev/null || true' EXIT
sleep 1  # subscribed (dlc launch --lcm-log waits for its socket; a second is ample here)
for run in first second; do
  launch "$out/$run" "$DLC_BIN/dlc" launch "$scenario" "$@" --set repetitions=2
done
kill -INT "$logger"
wait "$logger"
trap - EXIT
status=0
"$DLC_BIN/dlc" replay "$out/two.lcm" --config "$out/first/launch/config/coordinator.yaml" \
  --out "$out/two" > "$out/two.log" 2>&1 || status=$?
cat "$out/two.log"
[ "$status" -eq 1 ] && [ "$(wc -l < "$out/two.log")" -eq 1 ] ||
  { echo "two sessions: expected one line and exit 1, got exit $status" >&2; exit 1; }
for run in first second; do
  session=$(sed -n 's/^coordinator: .*, session \([0-9]*\), .*/\1/p' "$out/$run/launch/logs/coordinator.log" | head -1)
  grep -q "session $session (2 repetitions)" "$out/two.log" ||
    { echo "two sessions: $run's session $session is not named" >&2; exit 1; }
  run_logged "$out/$run.replay.log" "$DLC_BIN/dlc" replay "$out/two.lcm" --session "$session" \
    --config "$out/$run/launch/config/coordinator.yaml" --out "$out/$run/replay"
  for file in errors.csv history.csv plant_stats.csv $(cd "$out/$run/launch" && ls ./*.svg); do
    cmp "$out/$run/launch/$file" "$out/$run/replay/$file" ||
      { echo "two sessions: $run's $file differs" >&2; exit 1; }
  done
  echo "two sessions: --session $session rebuilt the $run run byte for byte"
done
