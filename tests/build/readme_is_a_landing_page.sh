#!/bin/sh
# readme_is_a_landing_page.sh SOURCE_DIR: the README stays a landing page (at most 200 lines;
# the rest lives in docs/), its first code block is the two commands (the main job and the
# tests), and .ci/run runs the test command it names.
set -eu
readme=$1/README.md
lines=$(wc -l < "$readme")
[ "$lines" -le 200 ] ||
  { echo "README.md has $lines lines (at most 200): move the detail to a page in docs/" >&2; exit 1; }
first_block=$(awk '/^```/{n++; next} n==1' "$readme")
[ "$(echo "$first_block" | wc -l)" -eq 2 ] ||
  { echo "README.md's first code block is not two commands:" >&2; echo "$first_block" >&2; exit 1; }
echo "$first_block" | grep -q '^scripts/demo ' || { echo "README.md's first command is not scripts/demo" >&2; exit 1; }
echo "$first_block" | grep -q '^scripts/test ' || { echo "README.md's second command is not scripts/test" >&2; exit 1; }
grep -q 'exec scripts/test' "$1/.ci/run" || { echo ".ci/run does not run scripts/test" >&2; exit 1; }
echo "README.md: $lines lines, starting with scripts/demo and scripts/test"
