#!/bin/sh
# A noisy, disturbed, loaded and saturating plant (plant.noise, plant.load,
# limits.saturate_input) over real processes (dlc launch: plant_server, two axis_agents and
# the coordinator over udpm in this private network namespace) gives errors.csv and history.csv
# byte for byte equal to `dlc simulate`'s with the same seed: in lock-step (no history: each
# agent clips its own record with its file's limit) and in batch (the histories carry the input
# the plant applied). The applied inputs stay within the limits, and another seed gives other
# errors. Example 1 with a = 5, 30 repetitions.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
fresh_out

scenario=$DLC_SOURCE_DIR/scenarios/example1.yaml
set -- --set plant.coupling=5 --set repetitions=30 --set "plots.repetitions=[1,30]" \
  --set plant.noise.seed=2026 --set "plant.noise.output_std=[0.004,0.002]" \
  --set plant.noise.disturbance_std=0.05 --set "plant.load.offset=[0.1,-0.1]" \
  --set plant.load.amplitude=0.3 --set plant.load.frequency=2 \
  --set "limits.saturate_input=[1.1,0.8]"

check() {
  name=$1
  shift
  simulate "$out/$name" "$scenario" "$@"
  launch "$out/$name" "$DLC_BIN/dlc" launch "$scenario" "$@"
  for csv in errors.csv history.csv; do
    cmp "$out/$name/simulate/$csv" "$out/$name/launch/$csv" ||
      { echo "$name: $csv differs from dlc simulate's" >&2; exit 1; }
  done
  echo "$name: errors.csv and history.csv byte-identical to dlc simulate's"
}

check lockstep "$@"
check batch "$@" --set protocol.mode=batch --set protocol.time_scale=0

# The inputs applied (history.csv's u column, by axis) never exceed the axis's limit, and the
# limit was reached: the run saturated.
awk -F, -v limits="1.1 0.8" '
  NR == 1 { for (c = 1; c <= NF; ++c) col[$c] = c; split(limits, limit, " "); next }
  $col["u"] != "" {
    axis = $col["axis"] + 1; u = $col["u"] < 0 ? -$col["u"] : $col["u"]
    if (u > limit[axis]) { print "axis " $col["axis"] " applied |u| " u " > " limit[axis]; bad = 1 }
    if (u == limit[axis]) ++at[axis]
  }
  END { if (bad) exit 1; if (!at[1] || !at[2]) { print "never saturated"; exit 1 }
        print "applied inputs within the limits; at the limit " at[1] " and " at[2] " times" }
' "$out/lockstep/launch/history.csv"

simulate "$out/other_seed" "$scenario" "$@" --set plant.noise.seed=2027
if cmp -s "$out/lockstep/simulate/errors.csv" "$out/other_seed/simulate/errors.csv"; then
  echo "seeds 2026 and 2027 gave the same errors" >&2
  exit 1
fi
echo "another seed gives other errors"
