#!/bin/sh
# An agent's --memory folder records the session it learned in (docs/protocol.md §7.5): a fresh
# run (a new session) given the folder of another run is refused, whatever that run learned.
# Batch keeps the report of n - 2 beside that of n - 1 for a coordinator resumed from a journal a
# power cut shortened, so a memory of exactly 2 repetitions fits a fresh START(1) by its count
# alone, and used to be taken. Real processes over udpm in this private namespace:
#  - first: 2 batch repetitions, agents with --memory, no --session (each adopts the
#    coordinator's); every process ends 0.
#  - second: the same processes, a new coordinator (a new session), the same --memory: every
#    process ends within 3 s, the agents and the coordinator naming both sessions and the fix;
#    not a byte of the memory folders changed (the lock files, which hold their holder's PID
#    for people to read, aside).
#  - pinned: every process given --session: the agents refuse as they start, before any message,
#    and keep refusing until the coordinator, started after them, hears it.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
scenario="$DLC_SOURCE_DIR/scenarios/example1.yaml"
run_logged "$out/split.log" "$DLC_BIN/dlc" split "$scenario" --set repetitions=2 \
  --set protocol.mode=batch --set protocol.time_scale=0 --out "$out/split"

# run NAME [--session S]: the four processes started by hand, agents with --memory
# $out/memory<i>, each listening before the next starts: the plant, the agents, then the
# coordinator; without --session the agents refuse its first START, with it they refused as
# they started and refuse again to its first message (with the coordinator started before them
# only the agents listening when the first refusal ends the run would hear it: one started just
# after would wait its peer timeout). Waits for all; records
# each one's exit status in $out/NAME/<process>.status, the milliseconds from that last start to
# the end of all ($elapsed) and the coordinator's session ($session).
run() {
  name=$1
  shift
  dir="$out/$name"
  mkdir -p "$dir"
  rm -f "$dir"/*.log  # an earlier run's lines would pass for this one's while the new ones open
  "$DLC_BIN/plant_server" --config "$out/split/plant.yaml" "$@" > "$dir/plant.log" 2>&1 &
  plant=$!
  listening "$dir/plant.log" "^plant_server: example1,"
  for axis in 0 1; do
    "$DLC_BIN/axis_agent" --config "$out/split/axis$axis.yaml" "$@" --memory "$out/memory$axis" \
      > "$dir/axis$axis.log" 2>&1 &
    eval "agent$axis=\$!"
  done
  for axis in 0 1; do listening "$dir/axis$axis.log" "^axis_agent $axis: example1,"; done
  start=$(now_ms)
  start_coordinator "$@"
  record_exits "$dir"
  elapsed=$(( $(now_ms) - start ))
  echo "$name: all four ended ${elapsed} ms after the last started"
}

# start_coordinator [--session S]: run's coordinator, listening; sets $coordinator, $session.
start_coordinator() {
  "$DLC_BIN/coordinator" --config "$out/split/coordinator.yaml" "$@" --out "$dir/results" \
    --no-plots > "$dir/coordinator.log" 2>&1 &
  coordinator=$!
  listening "$dir/coordinator.log" "^coordinator: .*, session [0-9]*,"
  session=$(sed -n 's/^coordinator: .*, session \([0-9]*\),.*/\1/p' "$dir/coordinator.log")
}

# expect NAME PROCESS STATUS TEXT: PROCESS of run NAME exited STATUS and its log says TEXT.
expect() {
  log="$out/$1/$2.log"
  status=$(cat "$out/$1/$2.status")
  [ "$status" -eq "$3" ] && grep -qF -- "$4" "$log" ||
    { echo "$1: $2 should exit $3 saying '$4'; exit $status:" >&2; cat "$log" >&2; exit 1; }
  echo "  $2: exit $status, $(grep -F -- "$4" "$log" | tail -n 1)"
}

# The memory folders' bytes: every file but the lock files.
memory_bytes() {
  (cd "$out" && find memory0 memory1 -type f ! -name '*.lock' | sort | xargs sha256sum)
}

within_3s() {
  [ "$elapsed" -lt 3000 ] || { echo "$1 took $elapsed ms: waited for a timeout" >&2; exit 1; }
}

# refused NAME S: run NAME (session S) refused the memory of session $first: each agent names its
# folder and both sessions, the coordinator both sessions and the fix; nothing blames a peer's
# silence; not a byte of the memory changed.
refused() {
  name=$1 session=$2
  within_3s "$name"
  for axis in 0 1; do
    expect "$name" "axis$axis" 1 "the run is session $session but this agent's memory $out/memory$axis was written in session $first (2 repetitions learned): it is another run's memory; give a fresh --memory folder (or delete $out/memory$axis), or continue that run (dlc launch --resume, or every process with --session $first)"
  done
  expect "$name" coordinator 1 "its --memory folder has learned 2 repetitions: it is another run's memory (session $first, this run is session $session); give that agent a fresh --memory folder, or continue that run (dlc launch --resume, or every process with --session $first)"
  expect "$name" plant 1 "refused"
  ! grep -q "no reply\|is plant_server running\|is axis_agent" "$out/$name"/*.log ||
    { echo "$name: a process still blames a peer's silence" >&2; exit 1; }
  memory_bytes > "$out/$name.memory"
  cmp -s "$out/first.memory" "$out/$name.memory" ||
    { echo "$name: the memory folders changed:" >&2; diff "$out/first.memory" "$out/$name.memory" >&2; exit 1; }
  echo "  memory: every byte as the first run left it"
}

run first
for process in plant axis0 axis1 coordinator; do expect first "$process" 0 ""; done
# The session the first run learned in, as its agents say at the end.
first=$(sed -n 's/^axis_agent 0: session \([0-9]*\), repetitions learned 2,.*/\1/p' "$out/first/axis0.log")
[ -n "$first" ] || { echo "first: axis_agent 0 did not learn 2 repetitions:" >&2; cat "$out/first/axis0.log" >&2; exit 1; }
grep -qF "axis_agent 1: session $first, repetitions learned 2," "$out/first/axis1.log" ||
  { cat "$out/first/axis1.log" >&2; exit 1; }
memory_bytes > "$out/first.memory"
[ "$(wc -l < "$out/first.memory")" -ge 2 ] || { cat "$out/first.memory" >&2; exit 1; }

run second
[ "$session" != "$first" ] || { echo "second: the coordinator chose the first run's session" >&2; exit 1; }
refused second "$session"

pinned=4242
[ "$pinned" != "$first" ]
run pinned --session "$pinned"
[ "$session" = "$pinned" ]
refused pinned "$pinned"
echo "another run's memory: refused naming both sessions, nothing in it touched"
