#!/bin/sh
# The real processes (dlc launch: plant_server, two axis_agents, coordinator over udpm in this
# private network namespace) give the same errors.csv as the in-process `dlc simulate`, to 1e-12:
# Example 1 with a = 5 (51 repetitions) and Example 2, the nonlinear robot (4 repetitions).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
for program in dlc plant_server axis_agent coordinator; do
  [ -x "$DLC_BIN/$program" ] || { echo "build $program first (target dlc_integration)" >&2; exit 1; }
done
out=$DLC_TEST_OUT
rm -rf "$out"
mkdir -p "$out"

check() {
  name=$1
  shift
  "$DLC_BIN/dlc" simulate "$@" --out "$out/$name/simulate" > "$out/$name.simulate.log" 2>&1 ||
    { cat "$out/$name.simulate.log"; exit 1; }
  "$DLC_BIN/dlc" launch "$@" --out "$out/$name/launch" > "$out/$name.launch.log" 2>&1 ||
    { cat "$out/$name.launch.log"; exit 1; }
  "$here/compare_errors.sh" "$out/$name/simulate/errors.csv" "$out/$name/launch/errors.csv"
  echo "$name: lock-step errors.csv equals dlc simulate's ($(($(wc -l < "$out/$name/launch/errors.csv") - 1)) rows)"
}

check example1_a5 "$DLC_SOURCE_DIR/scenarios/example1.yaml" --set plant.coupling=5
check example2 "$DLC_SOURCE_DIR/scenarios/example2.yaml" --set repetitions=4 \
  --set "plots.repetitions=[1,2,4]"
