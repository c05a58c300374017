#!/bin/sh
# A process that cannot take part in the run it hears refuses it, and every other process ends
# at once naming it (issue 16), instead of each waiting --peer-timeout and blaming another:
# real processes over udpm in this private namespace, files of `dlc split`, --peer-timeout 10.
#  - A second run of the separate-machines recipe with the first run's --memory folders: the
#    agents refuse (their memory has learned 51 repetitions), the plant and the coordinator end
#    within 3 s naming the agent; before: 10 s and 20 s, "no reply on AXIS0_INPUT" and
#    "no reply on PLANT_STATUS to START(1) ... is plant_server running".
#  - A plant of a lockstep split with the agents and the coordinator of a realtime one: the
#    plant refuses within 3 s naming both modes, the coordinator names the plant, the agents
#    name the coordinator's abort; before: all four after 10 s, blaming each other.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out
scenario="$DLC_SOURCE_DIR/scenarios/example1.yaml"
run_logged "$out/split_lockstep.log" "$DLC_BIN/dlc" split "$scenario" --out "$out/lockstep"
run_logged "$out/split_realtime.log" "$DLC_BIN/dlc" split "$scenario" \
  --set protocol.mode=realtime --set protocol.time_scale=0.1 --out "$out/realtime"

# run NAME PLANT_SPLIT AGENT_SPLIT COORDINATOR_SPLIT: the four processes of the recipe started
# by hand, agents with --memory $out/memory<i>, each listening before the next starts (the
# plant, the agents, the coordinator last): without --session one started after the refusal
# ended the run would hear only refusals and ABORTs, which open no session, and wait its peer
# timeout. Waits for all and records each one's exit status and last line in
# $out/NAME/<process>.{status,log} and the milliseconds from the coordinator's start to the end
# of all.
run() {
  name=$1 plant_split=$2 agent_split=$3 coordinator_split=$4
  dir="$out/$name"
  mkdir -p "$dir"
  "$DLC_BIN/plant_server" --config "$out/$plant_split/plant.yaml" > "$dir/plant.log" 2>&1 &
  plant=$!
  listening "$dir/plant.log" "^plant_server: example1,"
  "$DLC_BIN/axis_agent" --config "$out/$agent_split/axis0.yaml" --memory "$out/memory0" \
    > "$dir/axis0.log" 2>&1 &
  agent0=$!
  "$DLC_BIN/axis_agent" --config "$out/$agent_split/axis1.yaml" --memory "$out/memory1" \
    > "$dir/axis1.log" 2>&1 &
  agent1=$!
  for axis in 0 1; do listening "$dir/axis$axis.log" "^axis_agent $axis: example1,"; done
  start=$(now_ms)
  "$DLC_BIN/coordinator" --config "$out/$coordinator_split/coordinator.yaml" \
    --out "$dir/results" --no-plots > "$dir/coordinator.log" 2>&1 &
  coordinator=$!
  record_exits "$dir"
  elapsed=$(( $(now_ms) - start ))
  echo "$name: all four ended ${elapsed} ms after the coordinator started"
}

# The two peer timeouts the processes would have waited: the run must end well before.
within_3s() {
  [ "$elapsed" -lt 3000 ] || { echo "$1 took $elapsed ms: waited for a timeout" >&2; exit 1; }
}

run first lockstep lockstep lockstep
for process in plant axis0 axis1 coordinator; do expect_last_line first "$process" 0 ""; done

run second lockstep lockstep lockstep
within_3s second
# Each agent refuses on its own memory, unless the other's refusal ended the run first: on a
# loaded machine one agent can start late and hear the coordinator's abort before any START.
# At least one must be the refuser.
memory_line="it is another run's memory; give a fresh --memory folder"
abort_line="the coordinator ended the run at repetition 1: another process refused it"
refusers=0
for agent in axis0 axis1; do
  if tail -n 1 "$out/second/$agent.log" | grep -qF -- "$memory_line"; then
    expect_last_line second "$agent" 1 "$memory_line"; refusers=$((refusers + 1))
  else
    expect_last_line second "$agent" 1 "$abort_line"
  fi
done
[ "$refusers" -ge 1 ] || { echo "second: no agent refused its memory" >&2; exit 1; }
expect_last_line second coordinator 1 "refused the run at repetition 1 and quit: its --memory folder has learned 51 repetitions: it is another run's memory"
grep -q "refused the run\|ended the run at repetition 1" "$out/second/plant.log" ||
  { cat "$out/second/plant.log" >&2; exit 1; }
expect_last_line second plant 1 "refused"
grep -q "no reply\|is plant_server running\|is axis_agent" "$out"/second/*.log &&
  { echo "second: a process still blames a peer's silence" >&2; exit 1; }

rm -rf "$out/memory0" "$out/memory1"
run modes lockstep realtime realtime
within_3s modes
expect_last_line modes plant 1 "the coordinator runs p = 50 samples of T = 0.02 s in realtime mode, this plant p = 50 of T = 0.02 s in lockstep mode"
expect_last_line modes coordinator 1 "plant_server refused the run at repetition 1 and quit: its file is of another split"
expect_last_line modes axis0 1 "the coordinator ended the run at repetition 1: another process refused it"
expect_last_line modes axis1 1 "the coordinator ended the run at repetition 1: another process refused it"
echo "refusals: every process ends at once naming the one that refused"
