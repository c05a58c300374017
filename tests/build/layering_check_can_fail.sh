#!/usr/bin/env bash
# The layering check can fail, at both of its stages (cmake/dlc_layers.cmake):
#   configure  a library linking a layer above its own stops the configuration, naming both
#              layers; the same two libraries the other way round configure;
#   compile    a file of the common layer including a scenario header does not compile (its
#              target sees no such header); the same target including a common header does.
# Usage: layering_check_can_fail.sh SOURCE_DIR BINARY_DIR
set -uo pipefail
src="$1" bin="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
fail() { echo "FAIL: $*"; status=1; }

if cmake -S "$src/tests/build/layering" -B "$work/up" -DDLC_SOURCE_DIR="$src" \
     -DDLC_FIXTURE_ARROW=up > "$work/up.log" 2>&1; then
  fail "a common library linking a scenario library configured"; cat "$work/up.log"
elif ! grep -q "fixture_common (layer common) links fixture_scenario of layer scenario" "$work/up.log"; then
  fail "the upward link was refused without naming it:"; cat "$work/up.log"
else
  echo "configure: the upward link is refused: $(grep -m 1 'links fixture_scenario' "$work/up.log" | sed 's/^ *//')"
fi
cmake -S "$src/tests/build/layering" -B "$work/down" -DDLC_SOURCE_DIR="$src" \
  -DDLC_FIXTURE_ARROW=down > "$work/down.log" 2>&1 ||
  { fail "the downward link did not configure"; cat "$work/down.log"; }

if cmake --build "$bin" --target layering_fixture_upward_include > "$work/upward.log" 2>&1; then
  fail "an include of dlc/scenario/ from the common layer compiled"
elif ! grep -q "dlc/scenario/scenario.h: No such file" "$work/upward.log"; then
  fail "the upward include failed for another reason:"; tail -20 "$work/upward.log"
else
  echo "compile: the upward include fails: $(grep -m 1 'No such file' "$work/upward.log")"
fi
cmake --build "$bin" --target layering_fixture_allowed_include > "$work/allowed.log" 2>&1 ||
  { fail "the control (an include of its own layer) did not compile"; tail -20 "$work/allowed.log"; }
[ "$status" -eq 0 ] && echo "the layering check fails where it must and only there"
exit "$status"
