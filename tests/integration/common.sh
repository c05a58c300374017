# Sourced (sh) by the integration tests that run dlc's programs; sets $here (this folder).
# shellcheck shell=sh
#
#   require_programs PROGRAM...  exits 1, naming the target to build, unless each PROGRAM is
#                                built in $DLC_BIN
#   fresh_out                    $out = $DLC_TEST_OUT, emptied
#   run_logged LOG COMMAND...    COMMAND with its output in LOG; shows LOG and exits 1 if it fails
#   simulate DIR SCENARIO [--set k=v]...
#                                `dlc simulate` into DIR/simulate (log DIR/simulate.log)
#   launch DIR COMMAND...        COMMAND is `$DLC_BIN/dlc launch SCENARIO [--set k=v]...`,
#                                perhaps behind a wrapper that passes its arguments on
#                                (scripts/lossy_link ... --, env NAME=VALUE); runs it with
#                                `--out DIR/launch` appended (log DIR/launch.log). Exits 77 (skip)
#                                when it does, else 1 showing the logs when it fails.
#   expect_same_errors DIR       DIR/launch/errors.csv equals DIR/simulate/errors.csv to 1e-12
#   plant_retransmissions DIR    how often that launch's plant_server sent an output again
#   expect_exit NAME STATUS TEXT COMMAND...
#                                COMMAND (log $out/NAME.log) must end within 20 s with STATUS
#                                (`nonzero`: any failure but the timeout's) and say TEXT
# Every DIR is created when needed.

here=$(cd "$(dirname "$0")" && pwd)

require_programs() {
  for program in "$@"; do
    [ -x "$DLC_BIN/$program" ] || { echo "build $program first (target dlc_integration)" >&2; exit 1; }
  done
}

# require_lcm_logger: skips (exit 77) unless the real lcm-logger can record a whole run here:
# installed, and at the real-time priority dlc launch --lcm-log gives it (lcm-logger 1.3.1 queues
# at most 30 messages per subscription and drops the rest when it is starved of CPU; without the
# privilege, e.g. in a user namespace, a complete log is not promised: skip, don't guess).
require_lcm_logger() {
  command -v lcm-logger >/dev/null 2>&1 ||
    { echo "lcm-logger is not installed (apt-get install liblcm-bin)" >&2; exit 77; }
  chrt -f 1 true 2>/dev/null ||
    { echo "cannot raise lcm-logger's priority here (needs root): skipped" >&2; exit 77; }
}

# expect_last_line NAME PROCESS STATUS TEXT: PROCESS of run NAME exited STATUS
# ($out/NAME/PROCESS.status, as record_exits writes it) and the last line of its log
# ($out/NAME/PROCESS.log) says TEXT; else fails showing the log.
expect_last_line() {
  log="$out/$1/$2.log"
  status=$(cat "$out/$1/$2.status")
  [ "$status" -eq "$3" ] && tail -n 1 "$log" | grep -qF -- "$4" ||
    { echo "$1: $2 should exit $3 saying '$4'; exit $status:" >&2; cat "$log" >&2; exit 1; }
  echo "  $2: exit $status, $(tail -n 1 "$log")"
}

fresh_out() {
  out=$DLC_TEST_OUT
  rm -rf "$out"
  mkdir -p "$out"
}

run_logged() {
  log=$1
  shift
  "$@" > "$log" 2>&1 || { cat "$log"; exit 1; }
}

expect_exit() {
  name=$1 want=$2 text=$3
  shift 3
  status=0
  timeout 20 "$@" > "$out/$name.log" 2>&1 || status=$?
  if [ "$want" = nonzero ]; then
    [ "$status" -ne 0 ] && [ "$status" -ne 124 ]
  else
    [ "$status" -eq "$want" ]
  fi || { echo "$name: expected exit $want within 20 s, got $status" >&2; cat "$out/$name.log" >&2; exit 1; }
  grep -qF -- "$text" "$out/$name.log" ||
    { echo "$name: the error does not say '$text':" >&2; cat "$out/$name.log" >&2; exit 1; }
  echo "$name: exit $status, $(grep -F -- "$text" "$out/$name.log" | head -n 1)"
}

simulate() {
  dir=$1
  shift
  mkdir -p "$dir"
  run_logged "$dir/simulate.log" "$DLC_BIN/dlc" simulate "$@" --out "$dir/simulate"
}

launch() {
  dir=$1
  shift
  mkdir -p "$dir"
  status=0
  "$@" --out "$dir/launch" > "$dir/launch.log" 2>&1 || status=$?
  [ $status -ne 77 ] || { cat "$dir/launch.log"; exit 77; }
  [ $status -eq 0 ] || { cat "$dir/launch.log"; tail -n 3 "$dir"/launch/logs/*.log; exit 1; }
}

# simulate_and_launch DIR ARGS...: the same run twice, `dlc simulate ARGS` into DIR/simulate and
# `dlc launch ARGS` (lock-step over processes) into DIR/launch.
simulate_and_launch() {
  dir=$1
  shift
  simulate "$dir" "$@"
  launch "$dir" "$DLC_BIN/dlc" launch "$@"
}

# launch_that_fails SCENARIO ARGS...: dlc launch SCENARIO ARGS --out $out/launch (60 s at most)
# must exit 1 (77 is passed on as SKIP); sets $elapsed, the seconds it took. On another exit it
# prints dlc launch's and every process's log.
launch_that_fails() {
  started=$(date +%s)
  status=0
  timeout 60 "$DLC_BIN/dlc" launch "$@" --out "$out/launch" > "$out/launch.log" 2>&1 ||
    status=$?
  [ $status -ne 77 ] || { cat "$out/launch.log"; exit 77; }
  elapsed=$(($(date +%s) - started))
  [ $status -eq 1 ] ||
    { echo "dlc launch exit $status, expected 1" >&2; cat "$out/launch.log" "$out"/launch/logs/*.log >&2; exit 1; }
}

expect_same_errors() {
  "$here/compare_errors.sh" "$1/simulate/errors.csv" "$1/launch/errors.csv"
}

# For a run started by hand with the coordinator's log in $out/logs/coordinator.log and its pid
# in $coordinator: progress prints how many repetitions it has logged; wait_for_rep N waits
# until N are (at most 60 s), failing at once if the coordinator died.
# 0 until the coordinator's log exists (the shell opens it when the process starts, which can
# be after the first call here): an empty count made `[ -lt ]` fail and the wait end at once.
progress() {
  logged=$(grep -c '^rep' "$out/logs/coordinator.log" 2>/dev/null) || true
  echo "${logged:-0}"
}
wait_for_rep() {
  i=0
  while [ "$(progress)" -lt "$1" ]; do
    i=$((i + 1))
    [ $i -lt 1200 ] || { echo "no progress past $(progress) repetitions" >&2; exit 1; }
    kill -0 $coordinator 2>/dev/null || { cat "$out/logs/coordinator.log"; exit 1; }
    sleep 0.05
  done
}

# start_keyed_run KEYS RUN ARGS...: plant_server, axis_agent 0 and 1 and the coordinator of
# $scenario started by hand (ARGS to each), each with its own file of the key set KEYS
# ($plant_keys, when set, the plant's instead), the coordinator's --out $out/RUN, logs in
# $out/logs; sets $plant $agent0 $agent1 $coordinator.
start_keyed_run() {
  key_dir=$1 run_dir=$out/$2
  shift 2
  "$DLC_BIN/plant_server" --scenario "$scenario" "$@" --keys "${plant_keys:-$key_dir}/plant.key" \
    > "$out/logs/plant.log" 2>&1 &
  plant=$!
  "$DLC_BIN/axis_agent" --scenario "$scenario" "$@" --axis 0 --keys "$key_dir/axis0.key" \
    > "$out/logs/agent0.log" 2>&1 &
  agent0=$!
  "$DLC_BIN/axis_agent" --scenario "$scenario" "$@" --axis 1 --keys "$key_dir/axis1.key" \
    > "$out/logs/agent1.log" 2>&1 &
  agent1=$!
  "$DLC_BIN/coordinator" --scenario "$scenario" "$@" --keys "$key_dir/coordinator.key" \
    --out "$run_dir" --no-plots > "$out/logs/coordinator.log" 2>&1 &
  coordinator=$!
}

# finish_run: the end of a run started by hand ($plant $agent0 $agent1 $coordinator, as
# start_keyed_run sets them): the coordinator's exit decides, the others then end themselves.
# Clears the EXIT trap; when the coordinator failed, shows each log's last lines and exits 1.
finish_run() {
  local status=0
  wait "$coordinator" || status=$?
  for pid in "$plant" "$agent0" "$agent1"; do wait "$pid" || true; done
  trap - EXIT
  [ $status -eq 0 ] || { tail -n 5 "$out"/logs/*.log; exit 1; }
}

# now_ms: the time in milliseconds (for how long processes took to end).
now_ms() { date +%s%3N; }

# listening LOG PATTERN: waits (at most 5 s) for a line of LOG matching PATTERN (a program's
# first line, which it prints once subscribed: a process that is to hear a message sent once,
# such as a refusal or an ABORT, must listen before that message is sent); fails showing LOG.
listening() {
  tries=0
  until grep -q "$2" "$1" 2>/dev/null; do
    tries=$((tries + 1))
    [ "$tries" -le 100 ] || { echo "$1: not started" >&2; cat "$1" >&2; exit 1; }
    sleep 0.05
  done
}

# record_exits DIR: waits for the four processes started by hand ($plant $agent0 $agent1
# $coordinator) and writes each one's exit status to DIR/plant.status, DIR/axis0.status,
# DIR/axis1.status and DIR/coordinator.status.
record_exits() {
  for process in plant:$plant axis0:$agent0 axis1:$agent1 coordinator:$coordinator; do
    status=0
    wait "${process#*:}" || status=$?
    echo "$status" > "$1/${process%%:*}.status"
  done
}

# wait_for_launch LOG PATTERN: waits (at most 60 s) until `dlc launch` ($launch), writing LOG,
# has printed a line matching PATTERN (e.g. '^rep  *5/40'); fails showing LOG if it ends first.
wait_for_launch() {
  i=0
  until grep -q "$2" "$1" 2>/dev/null; do
    i=$((i + 1))
    [ $i -lt 600 ] || { echo "no progress within 60 s" >&2; cat "$1" >&2; kill $launch; exit 1; }
    kill -0 $launch 2>/dev/null || { echo "dlc launch ended early" >&2; cat "$1" >&2; exit 1; }
    sleep 0.1
  done
}

plant_retransmissions() {
  log=$1/launch/logs/plant_server.log
  grep -h 'retransmissions' "$log" >&2
  sed -n 's/.*retransmissions \([0-9]*\),.*/\1/p' "$log"
}
