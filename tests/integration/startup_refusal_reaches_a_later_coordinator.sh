#!/bin/sh
# An agent given --session whose --memory folder is another session's refuses the run as it
# starts (docs/protocol.md §7.5, §7.6). People start the processes by hand in any order
# (docs/deployment.md): a coordinator started after that refusal must still hear it and end at
# once naming the agent, not wait out its peer timeout and blame the agent's silence. Real
# processes over udpm in this private namespace, files of `dlc split`, --peer-timeout 10:
#  - first: 2 repetitions in session 1111, agents with --memory; every process ends 0.
#  - later: session 2222 with those folders; the agents first (each prints its refusal), then
#    the plant, then the coordinator: all four end within 6 s of the coordinator's start, the
#    coordinator naming the agent's refusal and both sessions, the agents their refusal; nothing
#    blames a peer's silence. (Before: the agents exited at once, unheard, and the plant and the
#    coordinator waited their 10 s, then blamed each other and the agents.)
#  - listening: session 3333, the plant, agent 1 (a fresh folder) and the coordinator running
#    the run, then agent 0 with session 1111's folder: its refusal as it starts ends all four at
#    once, as before.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
scenario="$DLC_SOURCE_DIR/scenarios/example1.yaml"
run_logged "$out/split.log" "$DLC_BIN/dlc" split "$scenario" --set repetitions=2 --out "$out/split"
timeout=10
bound_ms=6000

# start_plant / start_agent AXIS MEMORY / start_coordinator: one process of run $dir, session
# $session, with its log in $dir; each sets its pid ($plant, $agent<AXIS>, $coordinator).
start_plant() {
  "$DLC_BIN/plant_server" --config "$out/split/plant.yaml" --session "$session" \
    --peer-timeout $timeout > "$dir/plant.log" 2>&1 &
  plant=$!
}
start_agent() {
  "$DLC_BIN/axis_agent" --config "$out/split/axis$1.yaml" --session "$session" \
    --peer-timeout $timeout --memory "$2" > "$dir/axis$1.log" 2>&1 &
  eval "agent$1=\$!"
}
start_coordinator() {
  "$DLC_BIN/coordinator" --config "$out/split/coordinator.yaml" --session "$session" \
    --peer-timeout $timeout --out "$dir/results" --no-plots > "$dir/coordinator.log" 2>&1 &
  coordinator=$!
}
# run NAME SESSION: $dir = $out/NAME, created; $session = SESSION.
run() {
  dir="$out/$1" session=$2
  mkdir -p "$dir"
}

# ended_at_once NAME: all four of run NAME ended within $bound_ms of $start, and no log blames
# a peer's silence.
ended_at_once() {
  elapsed=$(( $(now_ms) - start ))
  echo "$1: all four ended ${elapsed} ms after the last one started (peer timeout ${timeout} s)"
  [ "$elapsed" -lt $bound_ms ] ||
    { echo "$1: took $elapsed ms: waited for a timeout" >&2; tail -n 2 "$out/$1"/*.log >&2; exit 1; }
  ! grep -q "no reply\|no report\|no START\|is plant_server running\|is axis_agent\|is the coordinator running" \
    "$out/$1"/*.log || { echo "$1: a process blames a peer's silence" >&2; tail -n 2 "$out/$1"/*.log >&2; exit 1; }
}
# refusal AXIS RUN MEMORY: agent AXIS's line refusing run session RUN with session MEMORY's folder.
refusal() {
  echo "the run is session $2 but this agent's memory $out/memory$1 was written in session $3 (2 repetitions learned): it is another run's memory; give a fresh --memory folder (or delete $out/memory$1), or continue that run (dlc launch --resume, or every process with --session $3)"
}
# named RUN MEMORY: the coordinator's line for an agent's refusal (either agent).
named() {
  echo "refused the run at repetition 1 and quit: its --memory folder has learned 2 repetitions: it is another run's memory (session $2, this run is session $1); give that agent a fresh --memory folder, or continue that run (dlc launch --resume, or every process with --session $2)"
}

run first 1111
start_plant
start_agent 0 "$out/memory0"
start_agent 1 "$out/memory1"
start_coordinator
record_exits "$dir"
for process in plant axis0 axis1 coordinator; do expect_last_line first "$process" 0 ""; done

run later 2222
for axis in 0 1; do
  start_agent $axis "$out/memory$axis"
  listening "$dir/axis$axis.log" "it is another run's memory"
done
start_plant
listening "$dir/plant.log" "^plant_server: example1,"
start=$(now_ms)
start_coordinator
record_exits "$dir"
ended_at_once later
expect_last_line later coordinator 1 "$(named 2222 1111)"
for axis in 0 1; do expect_last_line later "axis$axis" 1 "axis_agent $axis: error: $(refusal $axis 2222 1111)"; done
expect_last_line later plant 1 "refused"

run listening 3333
start_plant
listening "$dir/plant.log" "^plant_server: example1,"
start_agent 1 "$out/fresh1"
listening "$dir/axis1.log" "^axis_agent 1: example1,"
start_coordinator
listening "$dir/coordinator.log" "^coordinator: .*, session $session,"
start=$(now_ms)
start_agent 0 "$out/memory0"
record_exits "$dir"
ended_at_once listening
expect_last_line listening coordinator 1 "axis_agent 0 $(named 3333 1111)"
expect_last_line listening axis0 1 "axis_agent 0: error: $(refusal 0 3333 1111)"
expect_last_line listening axis1 1 "the coordinator ended the run at repetition 1: another process refused it"
expect_last_line listening plant 1 "refused"
echo "a refusal as an agent starts: heard by the coordinator started after it, and by one listening"
