#!/bin/sh
# Usage: write_failure_resumes.sh journal|memory [lockstep|batch]
# A durable write that fails mid-run, then every process started again once it can write: the
# run completes, errors.csv equals `dlc simulate`'s to 1e-12 and history.csv byte for byte.
#   journal: the coordinator's journal made unwritable (chattr +i, as a full disk refuses the
#     append) after repetition 5. The coordinator appends a repetition only once every agent
#     has learned it, and after the next START (docs/protocol.md §5.4), so it dies with the
#     agents one repetition ahead of its journal (lock-step: END waits for the record), or two
#     (batch: they learn the next from its history without the coordinator); the others are
#     SIGKILLed. Restarted, it resumes at that repetition and the agents answer its re-run with
#     what they applied (the startup lines show the window: the agents' next repetition is one
#     or two beyond the coordinator's).
#   memory: axis 1's --memory slot files made unwritable likewise: the agent dies at its next
#     write (outputs or learned memory), the others give up (--peer-timeout 2) or are killed.
# Needs chattr on the build folder's file system (exit 77, skip, without it).
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
what=${1:-}
mode=${2:-lockstep}
usage="usage: $0 journal|memory [lockstep|batch]"
case $what in journal | memory) ;; *) echo "$usage" >&2; exit 2 ;; esac
case $mode in lockstep | batch) ;; *) echo "$usage" >&2; exit 2 ;; esac
fresh_out
mkdir -p "$out/logs" "$out/memory" "$out/distributed"
probe=$out/chattr_probe
touch "$probe"
chattr +i "$probe" 2>/dev/null || { rm -f "$probe"; echo "chattr +i unsupported here: skip"; exit 77; }
chattr -i "$probe"
rm -f "$probe"

scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set sample_time=0.004 --set repetitions=12 \
  --set "plots.repetitions=[1,12]" \
  --set axes.0.input_influence=0.099 --set axes.1.input_influence=0.077
[ "$mode" = lockstep ] || set -- "$@" --set protocol.mode=batch --set protocol.time_scale=0.25
simulate "$out" "$scenario" "$@"
set -- "$@" --session 747474 --peer-timeout 2

journal=$out/distributed/coordinator.journal
frozen=""
thaw() { [ -z "$frozen" ] || chattr -i $frozen 2>/dev/null || true; frozen=""; }
pids=""
start_all() {
  "$DLC_BIN/plant_server" --scenario "$scenario" "$@" >> "$out/logs/plant.log" 2>&1 &
  plant=$!
  "$DLC_BIN/axis_agent" --scenario "$scenario" "$@" --axis 0 --memory "$out/memory" \
    >> "$out/logs/agent0.log" 2>&1 &
  agent0=$!
  "$DLC_BIN/axis_agent" --scenario "$scenario" "$@" --axis 1 --memory "$out/memory" \
    >> "$out/logs/agent1.log" 2>&1 &
  agent1=$!
  "$DLC_BIN/coordinator" --scenario "$scenario" "$@" --out "$out/distributed" --no-plots \
    >> "$out/logs/coordinator.log" 2>&1 &
  coordinator=$!
  pids="$plant $agent0 $agent1 $coordinator"
}
trap 'kill $pids 2>/dev/null || true; thaw' EXIT

start_all "$@"
wait_for_rep 5
if [ "$what" = journal ]; then frozen=$journal; else frozen=$(ls "$out"/memory/axis1.*.[ab]); fi
# shellcheck disable=SC2086 # one word per file
chattr +i $frozen
victim=$coordinator
[ "$what" = journal ] || victim=$agent1
status=0
i=0
while kill -0 "$victim" 2>/dev/null; do
  i=$((i + 1))
  [ $i -lt 400 ] || { echo "the $what write never failed" >&2; exit 1; }
  sleep 0.05
done
wait "$victim" || status=$?
[ $status -ne 0 ] || { echo "the $what writer exited 0 on a failed write" >&2; exit 1; }
failed_log=$out/logs/coordinator.log
[ "$what" = journal ] || failed_log=$out/logs/agent1.log
grep -E 'Operation not permitted|cannot open' "$failed_log" | tail -n 1
# shellcheck disable=SC2086
kill -KILL $pids 2>/dev/null || true
for pid in $pids; do wait "$pid" 2>/dev/null || true; done
recorded=$(progress)
echo "$what write failed after $recorded recorded repetitions; every process is down"
thaw

start_all "$@"
finish_run

resumed=$(sed -n 's/^coordinator: resuming from .*: \([0-9]*\) of [0-9]* repetitions recorded$/\1/p' \
  "$out/logs/coordinator.log")
echo "coordinator resumed from $resumed recorded repetitions"
[ "$resumed" = "$recorded" ] || { echo "expected a resume from $recorded, saw '$resumed'" >&2; exit 1; }
if [ "$what" = journal ]; then
  # The window of issue 15: every agent restarted one repetition beyond the journal, or in
  # batch two (it learned the repetition started before the journal had the one before).
  ahead=1
  for a in 0 1; do
    next=$(grep 'next repetition' "$out/logs/agent$a.log" | tail -n 1 | sed -n 's/.*next repetition \([0-9]*\).*/\1/p')
    if [ "$next" -eq $((recorded + 2)) ]; then
      :
    elif [ "$mode" = batch ] && [ "$next" -eq $((recorded + 3)) ]; then
      ahead=2
    else
      echo "agent $a restarted at repetition $next, expected $((recorded + 2))" \
        "$([ "$mode" = batch ] && echo "or $((recorded + 3))")" >&2
      exit 1
    fi
  done
  echo "the agents restarted up to $ahead repetition(s) beyond the journal (at $((recorded + 1)))"
fi
"$here/compare_errors.sh" "$out/simulate/errors.csv" "$out/distributed/errors.csv"
cmp "$out/simulate/history.csv" "$out/distributed/history.csv"
echo "history.csv: byte-identical to dlc simulate's"
echo "$mode: a failed $what write, every process restarted: results unchanged"
