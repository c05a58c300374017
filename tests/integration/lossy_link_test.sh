#!/bin/sh
# scripts/lossy_link really loses (and duplicates) LCM datagrams, and only where it is told to.
# Runs inside a private network namespace (the CMake test wraps it in scripts/in_netns).
# 400 rounds go out on every channel; the counts that arrive are compared with binomial bounds
# (8 standard deviations: a false failure is practically impossible, a broken rule is caught).
set -eu
: "${DLC_BIN:?run through ctest, or set DLC_BIN to the build's bin folder}"
probe="$DLC_BIN/lcm_probe"
lossy="${DLC_SOURCE_DIR:?}/scripts/lossy_link"
[ -x "$probe" ] || { echo "missing $probe: build the target lcm_probe" >&2; exit 1; }
command -v iptables >/dev/null 2>&1 || { echo "iptables not installed: skipping" >&2; exit 77; }
out="${DLC_TEST_OUT:-$(mktemp -d)}"
mkdir -p "$out"
rounds=400
# The kernel's count of UDP datagrams dropped for a full receive buffer, in this namespace.
rcvbuf_errors() { awk '$1 == "Udp:" && $2 ~ /^[0-9]/ { print $6 }' /proc/net/snmp; }

# run_case NAME LOSSY_ARGS...: counts per channel into $out/NAME.txt
run_case() {
  name=$1
  shift
  before=$(rcvbuf_errors)
  "$lossy" "$@" -- sh -c '
    # A counts file of an earlier run says "ready" too: gone before the counter starts, so
    # that the rounds go out only once this counter listens.
    rm -f "$2"
    "$1" count --axes 2 --timeout-s 60 > "$2" &
    counter=$!
    i=0
    until grep -q ready "$2" 2>/dev/null; do
      i=$((i + 1)); [ "$i" -lt 500 ] || { echo "counter never became ready" >&2; exit 1; }
      sleep 0.01
    done
    "$1" publish --axes 2 --rounds "$3" --interval-ms 1 || exit 1  # fails on a send failure
    wait "$counter"' sh "$probe" "$out/$name.txt" "$rounds"
  echo $(( $(rcvbuf_errors) - before )) > "$out/$name.overflows"
  # lossy_link rules stay in this namespace; flush them for the next case.
  iptables -F INPUT
  iptables -t mangle -F POSTROUTING
}
count_of() { awk -v c="$2" '$1 == c { print $2 }' "$out/$1.txt"; }
# expect_between CASE CHANNEL LOW HIGH
failures=0
expect_between() {
  n=$(count_of "$1" "$2")
  if [ -z "$n" ] || [ "$n" -lt "$3" ] || [ "$n" -gt "$4" ]; then
    echo "FAIL $1: $2 received ${n:-nothing}, expected $3..$4 (the kernel dropped $(cat "$out/$1.overflows") datagrams for a full receive buffer; all counts: $(tr '\n' ' ' < "$out/$1.txt"))" >&2
    failures=$((failures + 1))
  else
    echo "ok   $1: $2 received $n (expected $3..$4)"
  fi
}

# No faults: every round arrives on every channel, exactly once.
run_case clean
for ch in DLC_REPETITION PLANT_STATUS AXIS0_OUTPUT AXIS1_INPUT AXIS1_REPORT; do
  expect_between clean "$ch" "$rounds" "$rounds"
done

# Drop 30% of all datagrams: mean 280, sd 9.2 -> 8 sd = 74.
run_case drop --drop 0.3
for ch in PLANT_STATUS AXIS0_OUTPUT AXIS1_INPUT; do
  expect_between drop "$ch" 206 354
done

# Drop all of AXIS1_INPUT and nothing else.
run_case one_channel --drop 1 --channel AXIS1_INPUT
expect_between one_channel AXIS1_INPUT 0 0
for ch in AXIS0_INPUT AXIS1_OUTPUT AXIS1_REPORT PLANT_STATUS; do
  expect_between one_channel "$ch" "$rounds" "$rounds"
done

# Duplicate 50% of AXIS0_OUTPUT: mean 600, sd 10 -> 8 sd = 80.
run_case duplicate --duplicate 0.5 --channel AXIS0_OUTPUT
expect_between duplicate AXIS0_OUTPUT 520 680
expect_between duplicate AXIS1_OUTPUT "$rounds" "$rounds"

[ "$failures" -eq 0 ] || exit 1
echo "lossy_link: drops and duplicates as asked"
