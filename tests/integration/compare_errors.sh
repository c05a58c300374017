#!/bin/sh
# compare_errors.sh EXPECTED.csv ACTUAL.csv [TOLERANCE]: exits 0 when both errors.csv files have
# the same rows (rep, axis), every error agrees to TOLERANCE (absolute, default 1e-12) and the
# misses are equal.
# A field that is not a finite decimal number (nan, inf, empty, text, 1e999) is a mismatch even
# when both files have it: awk's `d > tol` is false for NaN, which would let a NaN row "equal"
# anything. tests/build/compare_errors_self_test.sh checks this.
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
  # A plain decimal number whose value is finite (mawk reads "nan", "inf" and 1e999 as numbers).
  function finite(s, v) {
    if (s !~ /^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$/) return 0
    v = s + 0
    return v < 1e308 && v > -1e308
  }
  NR == 1 { if ($0 != "rep,axis,max_abs_error,rms_error,misses,rep,axis,max_abs_error,rms_error,misses") {
              print "compare_errors: unexpected header: " $0 > "/dev/stderr"; failed = 1; exit 1 }
            next }
  NF != 10 { print "compare_errors: row " NR ": " NF " fields, expected 5 in each file" > "/dev/stderr"; failed = 1; exit 1 }
  { if ($1 != $6 || $2 != $7) { print "compare_errors: row " NR ": rep/axis differ" > "/dev/stderr"; failed = 1; exit 1 }
    for (c = 3; c <= 9; ++c) { if (c == 5 || c == 6 || c == 7) continue
      if (!finite($c)) { printf "compare_errors: row %d (rep %s axis %s): field \"%s\" is not a finite number\n", NR, $1, $2, $c > "/dev/stderr"; failed = 1; exit 1 } }
    for (c = 3; c <= 4; ++c) { d = $c - $(c + 5); if (d < 0) d = -d;
      if (!(d <= tol)) { printf "compare_errors: rep %s axis %s: %s vs %s (|diff| %g > %g)\n", $1, $2, $c, $(c + 5), d, tol > "/dev/stderr"; failed = 1; exit 1 } }
    # Misses: whole numbers, equal (a held input is an event, not a measurement).
    if ($5 !~ /^[0-9]+$/ || $10 !~ /^[0-9]+$/ || $5 != $10) {
      printf "compare_errors: rep %s axis %s: misses %s vs %s\n", $1, $2, $5, $10 > "/dev/stderr"; failed = 1; exit 1 }
    rows++ }
  END { if (failed) exit 1  # an exit above still runs END
        if (rows == 0) { print "compare_errors: no rows" > "/dev/stderr"; failed = 1; exit 1 } }'
