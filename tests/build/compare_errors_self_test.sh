#!/bin/sh
# compare_errors_self_test.sh SOURCE_DIR: tests/integration/compare_errors.sh, which every
# "equals simulate" integration test relies on, must pass an identical file and fail a NaN row,
# an inf row, a non-numeric field, a missing row and a real difference (NaN is the case awk's
# `d > tol` misses).
set -eu
compare=$1/tests/integration/compare_errors.sh
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
header=rep,axis,max_abs_error,rms_error,misses
printf '%s\n1,0,0.5,0.25,0\n1,1,0.125,0.0625,3\n2,0,0.01,0.005,0\n2,1,0.001,1e-4,0\n' "$header" > "$dir/good.csv"
failures=0
expect() {  # expect pass|fail NAME CSV: compare good.csv with CSV
  if "$compare" "$dir/good.csv" "$3" 2> "$dir/err"; then result=pass; else result=fail; fi
  if [ "$result" = "$1" ]; then
    echo "ok: $2 -> $result $(cat "$dir/err")"
  else
    echo "FAILED: $2 should $1, did $result $(cat "$dir/err")" >&2
    failures=$((failures + 1))
  fi
}
variant() {  # variant NAME SED: good.csv edited by SED
  sed "$2" "$dir/good.csv" > "$dir/$1.csv"
  echo "$dir/$1.csv"
}
cp "$dir/good.csv" "$dir/same.csv"
expect pass "an identical file" "$dir/same.csv"
expect pass "a difference below the tolerance" "$(variant tiny 's/^1,1,0.125,/1,1,0.1250000000000001,/')"
expect fail "a NaN row" "$(variant nan 's/^2,0,0.01,0.005,0$/2,0,nan,nan,0/')"
expect fail "a -nan field" "$(variant negnan 's/^2,0,0.01,/2,0,-nan,/')"
expect fail "an inf row" "$(variant inf 's/^2,1,0.001,1e-4,0$/2,1,inf,inf,0/')"
expect fail "an overflowing number" "$(variant huge 's/^2,1,0.001,/2,1,1e999,/')"
expect fail "a non-numeric field" "$(variant text 's/^1,0,0.5,/1,0,abc,/')"
expect fail "an empty field" "$(variant empty 's/^1,0,0.5,/1,0,,/')"
expect fail "a missing row" "$(variant missing '/^2,0,/d')"
expect fail "a real difference" "$(variant diff 's/^1,0,0.5,/1,0,0.6,/')"
expect fail "other misses" "$(variant misses 's/^1,1,0.125,0.0625,3$/1,1,0.125,0.0625,2/')"
expect fail "non-numeric misses" "$(variant misses_text 's/^1,1,0.125,0.0625,3$/1,1,0.125,0.0625,x/')"
expect fail "the old header" "$(variant header 's/^rep,axis,max_abs_error,rms_error,misses$/rep,axis,max_abs_error,rms_error/')"
# NaN on both sides is no agreement either.
sed 's/^2,0,0.01,0.005,0$/2,0,nan,nan,0/' "$dir/good.csv" > "$dir/nan_expected.csv"
if "$compare" "$dir/nan_expected.csv" "$dir/nan.csv" 2> /dev/null; then
  echo "FAILED: NaN in both files should fail" >&2
  failures=$((failures + 1))
else
  echo "ok: NaN in both files -> fail"
fi
[ "$failures" -eq 0 ]
