#!/bin/sh
# An agent's newest memory slot damaged (here cut in half, as a torn write leaves it): the
# restarted axis_agent says at start, in one line, which slot file it passed over and why, and
# how much the other slot had learned (agent_endpoint_test checks the failure that names it
# when the run is beyond that).
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc axis_agent
fresh_out
scenario="$DLC_SOURCE_DIR/scenarios/example1.yaml"
launch "$out" "$DLC_BIN/dlc" launch "$scenario" --set repetitions=3 --set "plots.repetitions=[1]"
# Repetitions 1, 2, 3 went to slots a, b, a: a holds the newest.
slot=$out/launch/memory/axis0.learned.a
[ -s "$slot" ] || { echo "no $slot after the run" >&2; ls -l "$out/launch/memory" >&2; exit 1; }
truncate -s $(($(wc -c < "$slot") / 2)) "$slot"
expect_exit damaged_slot nonzero \
  "axis_agent 0: $slot is damaged (truncated: missing the final 'end' line): resuming from the other memory slot, 2 repetitions learned" \
  "$DLC_BIN/axis_agent" --scenario "$scenario" --axis 0 --set axes.0.input_influence=0.099 \
  --memory "$out/launch/memory" --peer-timeout 1
grep -q 'next repetition 3' "$out/damaged_slot.log" ||
  { echo "the agent did not resume from repetition 2's memory" >&2; cat "$out/damaged_slot.log" >&2; exit 1; }
