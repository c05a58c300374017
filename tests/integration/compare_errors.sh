#!/bin/sh
# compare_errors.sh EXPECTED.csv ACTUAL.csv [TOLERANCE]: exits 0 when both errors.csv files have
# the same rows (rep, axis) and every number agrees to TOLERANCE (absolute, default 1e-12).
set -eu
expected=$1
actual=$2
tolerance=${3:-1e-12}
if [ ! -s "$expected" ] || [ ! -s "$actual" ]; then
  echo "compare_errors: missing $expected or $actual" >&2
  exit 1
fi
if [ "$(wc -l < "$expected")" != "$(wc -l < "$actual")" ]; then
  echo "compare_errors: $expected has $(wc -l < "$expected") lines, $actual $(wc -l < "$actual")" >&2
  exit 1
fi
paste -d, "$expected" "$actual" | awk -F, -v tol="$tolerance" '
  NR == 1 { if ($0 != "rep,axis,max_abs_error,rms_error,rep,axis,max_abs_error,rms_error") {
              print "compare_errors: unexpected header: " $0 > "/dev/stderr"; exit 1 }
            next }
  { if ($1 != $5 || $2 != $6) { print "compare_errors: row " NR ": rep/axis differ" > "/dev/stderr"; exit 1 }
    for (c = 3; c <= 4; ++c) { d = $c - $(c + 4); if (d < 0) d = -d;
      if (d > tol) { printf "compare_errors: rep %s axis %s: %s vs %s (|diff| %g > %g)\n", $1, $2, $c, $(c + 4), d, tol > "/dev/stderr"; exit 1 } }
    rows++ }
  END { if (rows == 0) { print "compare_errors: no rows" > "/dev/stderr"; exit 1 } }'
