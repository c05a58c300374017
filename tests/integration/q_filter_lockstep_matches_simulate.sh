#!/bin/sh
# Q-filters over real processes: each axis_agent applies its own axes.<i>.q_filter (axis 0 a
# Butterworth low-pass, axis 1 FIR taps) through the code dlc simulate uses, so lock-step over
# processes (dlc launch: plant_server, two agents, coordinator over udpm in this private network
# namespace) gives simulate's errors.csv byte for byte; and the filters do change the results.
# dlc launch refuses, as simulate does, a run that does not meet learning.require.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out

scenario="$DLC_SOURCE_DIR/scenarios/example1.yaml"
filters="--set axes.0.q_filter.order=2 --set axes.0.q_filter.cutoff=0.3 --set axes.1.q_filter.taps=[0.25,0.5,0.25]"
# shellcheck disable=SC2086  # the --set options are words
simulate "$out/filtered" "$scenario" --set repetitions=12 $filters
# shellcheck disable=SC2086
launch "$out/filtered" "$DLC_BIN/dlc" launch "$scenario" --set repetitions=12 $filters
cmp "$out/filtered/simulate/errors.csv" "$out/filtered/launch/errors.csv" ||
  { echo "the Q-filtered launch's errors.csv differs from simulate's" >&2; exit 1; }
simulate "$out/plain" "$scenario" --set repetitions=12
if cmp -s "$out/plain/simulate/errors.csv" "$out/filtered/simulate/errors.csv"; then
  echo "the Q-filters changed nothing" >&2
  exit 1
fi
# Example 1's σ_max(Q(I - LP)) is 8.5 with these filters: not monotonic.
# shellcheck disable=SC2086
expect_exit launch_require 2 "learning.require: monotonic, but σ_max(Q(I - LP)) = " \
  "$DLC_BIN/dlc" launch "$scenario" $filters --set learning.require=monotonic --out "$out/refused"
[ ! -e "$out/refused/errors.csv" ] || { echo "the refused launch ran" >&2; exit 1; }
echo "Q-filtered lock-step errors.csv equals dlc simulate's byte for byte ($(($(wc -l < "$out/filtered/launch/errors.csv") - 1)) rows), and differs from the unfiltered run"
