#!/usr/bin/env bash
# docs/architecture.md shows the layering table of cmake/dlc_layers.txt (the one the build
# reads), row for row. With --write, it rewrites the docs' copy from the table.
# Usage: layers_table_is_documented.sh SOURCE_DIR [--write]
set -euo pipefail
src="$1" mode="${2:-}"
doc="$src/docs/architecture.md"
rows=$(sed 's/#.*//' "$src/cmake/dlc_layers.txt" | awk 'NF >= 4 {
  uses = ""; for (i = 4; i <= NF; i++) uses = uses (i > 4 ? ", " : "") ($i == "-" ? "—" : $i)
  printf "| %s | %s | `%s/` | %s |\n", $1, $2, $3, uses }')
begin='<!-- layers table: cmake/dlc_layers.txt (tests/build/layers_table_is_documented.sh) -->'
end='<!-- end of layers table -->'
grep -qF "$begin" "$doc" && grep -qF "$end" "$doc" ||
  { echo "FAIL: $doc has no layers table between '$begin' and '$end'"; exit 1; }
documented=$(awk -v b="$begin" -v e="$end" '$0 == e {inside = 0} inside && /^\| [a-z_]+ \|/ && !/^\| layer \|/ {print} $0 == b {inside = 1}' "$doc")
if [ "$mode" = "--write" ]; then
  python3 - "$doc" "$begin" "$end" "$rows" <<'PY'
import sys
doc, begin, end, rows = sys.argv[1:]
text = open(doc).read()
head, rest = text.split(begin + "\n", 1)
_, tail = rest.split(end, 1)
table = "| layer | kind | folder | uses (and what they use) |\n|---|---|---|---|\n"
open(doc, "w").write(head + begin + "\n" + table + rows + "\n" + end + tail)
PY
  echo "wrote the layers table into $doc"; exit 0
fi
if [ "$documented" != "$rows" ]; then
  echo "FAIL: docs/architecture.md's layers table differs from cmake/dlc_layers.txt:"
  diff <(echo "$rows") <(echo "$documented") || true
  echo "fix: tests/build/layers_table_is_documented.sh $src --write"
  exit 1
fi
echo "docs/architecture.md shows the $(echo "$rows" | wc -l) layers of cmake/dlc_layers.txt"
