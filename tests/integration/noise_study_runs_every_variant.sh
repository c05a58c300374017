#!/bin/sh
# scripts/noise_study at 150 repetitions (enough for the noise-free run to fall below the
# lowest noisy floor; a few seconds): every variant runs, identified too (its agents find C_iB_i
# through the noise with the script's probe); each run's folder holds errors.csv of 150
# repetitions, its plots and analysis.txt, and no history.csv; the table's rows hold finite
# numbers, equal to the mean of the last 50 repetitions of errors.csv computed here; the
# noise-free floor is below every noisy run's; the Q-filter and norm-optimal keys change the
# result (a key dlc ignored would leave no_filter's errors.csv); the identification's lines,
# its estimates against the model's and the default probe's outcome are in the notes; and
# `dlc plot` drew the comparison per axis.
set -eu
# shellcheck source=SCRIPTDIR/common.sh disable=SC1091
. "$(dirname "$0")/common.sh"
: "${out:=}"  # (set by fresh_out)
require_programs dlc
fresh_out
reps=150
study=$out/study
run_logged "$out/study.log" env DLC_BIN="$DLC_BIN" "$DLC_SOURCE_DIR/scripts/noise_study" \
  --out "$study" --repetitions $reps
cat "$out/study.log"
table=$study/noise_study.md
fail() {
  echo "noise_study_runs_every_variant: $*" >&2
  cat "$table" >&2
  exit 1
}
[ -s "$table" ] || fail "no $table"

# The row of `run` in the floors table (the first table: its rows start "| [run](" or "| run |").
row_of() { grep -E "^\| (\[$1\]\(|$1 \|)" "$table" | head -n 1; }
# Field n (1-based, after the leading '|') of a row.
field() { echo "$1" | awk -F' [|] ' -v n="$2" '{ gsub(/^\| /, ""); split($0, f, / [|] /); print f[n] }'; }
is_finite() { awk -v x="$1" 'BEGIN { exit !(x ~ /^[-+]?[0-9.]+(e[-+]?[0-9]+)?$/ && x + 0 == x + 0) }'; }
# The mean of errors.csv's column c (3 max|e|, 4 rms) of `axis` over its last 50 repetitions.
last50() {
  awk -F, -v axis="$2" -v c="$3" -v reps=$reps \
    'NR > 1 && $2 == axis && $1 > reps - 50 { s += $c; ++n } END { printf "%.3g", s / n }' "$1"
}

available=""
for run in noise_free no_filter q_filter norm_optimal identified; do
  row=$(row_of "$run")
  [ -n "$row" ] || fail "no row for $run"
  if echo "$row" | grep -q 'not available'; then fail "$run is not available: $row"; fi
  dir=$study/$run
  for file in errors.csv error_per_repetition.svg error_history_axis0.svg error_history_axis1.svg \
    analysis.txt; do
    [ -s "$dir/$file" ] || fail "$run: no $file"
  done
  [ ! -e "$dir/history.csv" ] || fail "$run: history.csv left in the folder"
  lines=$(wc -l < "$dir/errors.csv")
  [ "$lines" -eq $((2 * reps + 1)) ] || fail "$run: errors.csv has $lines lines, not $((2 * reps + 1))"
  column=3  # the table's max|e| r, max|e| θ, rms r, rms θ: errors.csv's axis and column
  for source in "0 3" "1 3" "0 4" "1 4"; do
    axis=${source% *} csv_column=${source#* }
    value=$(field "$row" $column)
    want=$(last50 "$dir/errors.csv" "$axis" "$csv_column")
    is_finite "$value" || fail "$run: '$value' in column $column is not a finite number"
    [ "$value" = "$want" ] || fail "$run: column $column is $value, errors.csv's last 50 give $want"
    column=$((column + 1))
  done
  [ "$(field "$row" 7)" = $reps ] || fail "$run: $(field "$row" 7) repetitions, not $reps"
  field "$row" 8 | grep -qE '^ρ [0-9.e+-]+, σ_max [0-9.e+-]+' || fail "$run: no ρ, σ_max: $row"
  available="$available $run"
done

# The noise-free floor is below every noisy run's, column by column.
free=$(row_of noise_free)
for run in $available; do
  [ "$run" = noise_free ] && continue
  row=$(row_of "$run")
  for column in 3 4 5 6; do
    awk -v a="$(field "$free" $column)" -v b="$(field "$row" $column)" 'BEGIN { exit !(a < b) }' ||
      fail "noise_free's column $column $(field "$free" $column) is not below $run's $(field "$row" $column)"
  done
done
# The identification: dlc's own lines, each estimate against the model's, the default probe.
grep -q '^    dlc simulate: axis 0: identified C_0B_0 = ' "$table" || fail "no identification line of axis 0"
grep -q '^    dlc simulate: axis 1: identified C_1B_1 = ' "$table" || fail "no identification line of axis 1"
[ "$(grep -c '^- axis [01]: identified .*, modelled .*: off by ' "$table")" -eq 2 ] ||
  fail "no comparison of the estimates with the modelled C_iB_i"
grep -q '^identified with the default probe \(runs\|fails\): ' "$table" ||
  fail "no line on the default probe"
# The filter and the law took effect.
for run in q_filter norm_optimal; do
  if cmp -s "$study/no_filter/errors.csv" "$study/$run/errors.csv"; then
    fail "$run's errors.csv equals no_filter's: its keys changed nothing"
  fi
done
# The comparison: one figure per axis, a line per available run.
for axis in 0 1; do
  plot=$study/compare/error_per_repetition_axis$axis.svg
  [ -s "$plot" ] || fail "no $plot"
  for run in $available; do
    grep -q ">$run<" "$plot" || fail "$plot has no line named $run"
  done
done
echo "noise_study_runs_every_variant: ok (available:$available)"
