#!/bin/sh
# scripts/syscall_count counts what a lock-step sample of Example 1 sends: under strace -f of a
# real dlc launch (two axes, mpudpm, p = 50), the plant makes about two sendmsg a sample (its two
# outputs) and each agent about one (its input), and the bytes it counts add up: as many
# payload bytes encoded as the datagrams carry, no more, and at least the four messages' 578.
set -eu
. "$(dirname "$0")/common.sh"
require_programs dlc plant_server axis_agent coordinator
command -v strace > /dev/null || { echo "SKIP: no strace (scripts/install_deps)"; exit 77; }
fresh_out

# The per-sample count of `call` in the main thread of `program` (its line's first part).
count() {
  grep "^$1 " "$out/counts.txt" | sed 's/|.*//' | tr ',' '\n' |
    awk -v call="$2" '{ for (i = 1; i < NF; i++) if ($i == call) print $(i + 1) }' | head -1
}
within() {  # value low high: low <= value <= high
  awk -v v="$1" -v lo="$2" -v hi="$3" 'BEGIN { exit !(v != "" && v >= lo && v <= hi) }'
}
# The counts are a difference of two runs (3 repetitions less 2), which a run whose start-up
# waited longer, or whose plant resent an output, skews by a few calls either way (a plant at
# 1.86 sendmsg a sample under a loaded ctest -j2, an agent at 0.98): each count must lie within
# half a call a sample of what it should be. A send too many or too few in the code is a whole
# call a sample (51 over the difference), beyond that in every run; measured up to three times.
check() {
  plant=$(count plant_server sendmsg)
  within "$plant" 1.5 2.5 || { echo "plant_server: $plant sendmsg a sample, expected about 2" >&2; return 1; }
  for axis in 0 1; do
    agent=$(count "axis_agent $axis" sendmsg)
    within "$agent" 0.5 1.5 || { echo "axis_agent $axis: $agent sendmsg a sample, expected about 1" >&2; return 1; }
  done
  bytes=$(grep '^bytes copied per sample' "$out/counts.txt")
  sent=$(echo "$bytes" | sed 's/.*sent \([0-9]*\).*/\1/')
  encoded=$(echo "$bytes" | sed 's/.*encoded \([0-9]*\).*/\1/')
  [ "$encoded" -ge 578 ] && [ "$encoded" -lt "$sent" ] ||
    { echo "bytes: encoded $encoded, sent $sent: expected 578 <= encoded < sent" >&2; return 1; }
}
attempt=1
while :; do
  DLC_BUILD_DIR="$DLC_BINARY_DIR" "$DLC_SOURCE_DIR/scripts/syscall_count" --steps 50 \
    > "$out/counts.txt" 2>&1 || { cat "$out/counts.txt" >&2; exit 1; }
  cat "$out/counts.txt"
  if check; then break; fi
  [ $attempt -lt 3 ] || exit 1
  attempt=$((attempt + 1))
  echo "syscall_count: measuring again (attempt $attempt of 3)"
done
echo "syscall_count: plant $plant and agents about 1 sendmsg a sample, $encoded bytes encoded of $sent sent"
