#!/usr/bin/env bash
# docs/architecture.md's "State machines" draws every stage of the agent (AgentEndpoint::Stage)
# and every phase of the coordinator (RepetitionCoordinator::Phase), each in its own subsection,
# in the diagrams' spelling (kAwaitingSession: AWAITING_SESSION): a stage added to the code and
# not to the one drawing of it fails here. docs/protocol.md's tables of transitions, which
# state_tables_test generates from the code's own tables (AgentEndpoint::After, the plant's and
# the coordinator's MayFollow), must name every enumerator of those enums too (the agent's
# Event included), so that the test's list of names cannot leave one out.
# Usage: state_machines_are_documented.sh SOURCE_DIR
set -euo pipefail
src="$1"
doc="$src/docs/architecture.md"
failed=0

# The enumerators of `enum class NAME { ... }` in HEADER, one a line, as in the diagrams.
enumerators() {
  awk -v name="$2" '$0 ~ "enum class " name " \\{" {inside = 1; next}
                    inside && /^ *\};/ {exit}
                    inside {if (match($0, /^ *k[A-Za-z]+/)) print substr($0, RSTART, RLENGTH)}' "$1" |
    sed 's/^ *k//; s/\([a-z]\)\([A-Z]\)/\1_\2/g' | tr '[:lower:]' '[:upper:]'
}

# The text of the subsection titled TITLE (up to the next heading).
subsection() {
  awk -v title="### $1" '$0 == title {inside = 1; next} inside && /^#/ {exit} inside {print}' "$doc"
}

check() {
  local header="$1" enum="$2" title="$3"
  local names text
  names=$(enumerators "$src/$header" "$enum")
  text=$(subsection "$title")
  [ -n "$names" ] || { echo "FAIL: no enum class $enum in $header"; failed=1; return; }
  [ -n "$text" ] || { echo "FAIL: $doc has no subsection '### $title'"; failed=1; return; }
  local missing=0
  for name in $names; do
    grep -qw "$name" <<<"$text" ||
      { echo "FAIL: $enum's $name ($header) is not drawn in '### $title' of $doc"; missing=1; }
  done
  if [ "$missing" = 0 ]; then
    echo "'### $title' draws every $enum: $(echo $names)"
  else
    failed=1
  fi
}

# The text of docs/protocol.md between "<!-- generated: NAME -->" and "<!-- end: NAME -->".
generated() {
  awk -v first="<!-- generated: $1 -->" -v last="<!-- end: $1 -->" \
    '$0 == first {inside = 1; next} $0 == last {exit} inside {print}' "$src/docs/protocol.md"
}

check_table() {
  local header="$1" enum="$2" table="$3"
  local names text missing=0
  names=$(enumerators "$src/$header" "$enum")
  text=$(generated "$table")
  [ -n "$text" ] || { echo "FAIL: docs/protocol.md has no generated table '$table'"; failed=1; return; }
  for name in $names; do
    grep -qw "$name" <<<"$text" ||
      { echo "FAIL: $enum's $name ($header) is not in docs/protocol.md's '$table'"; missing=1; }
  done
  if [ "$missing" = 0 ]; then
    echo "docs/protocol.md's '$table' names every $enum: $(echo $names)"
  else
    failed=1
  fi
}

check axis_agent/agent_endpoint.h Stage "The agent's state machine"
check coordinator/repetition_coordinator.h Phase "The coordinator's state machine"
check_table axis_agent/agent_endpoint.h Stage "agent transitions"
check_table axis_agent/agent_endpoint.h Event "agent transitions"
check_table plant_server/plant_endpoint.h Stage "plant transitions"
check_table coordinator/repetition_coordinator.h Phase "coordinator transitions"
exit $failed
