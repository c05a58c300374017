#!/bin/sh
# scripts/api_docs can fail: run with its Doxyfile over a fixture header (api_docs_fixture/) with
# two undocumented public members, it exits 1 naming both and only them (not the documented
# members, not the private one). Without doxygen it exits 77 naming the package to install.
set -eu
root="$(cd "$(dirname "$0")/../.." && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# No doxygen on the PATH: exit 77 and the package's name.
mkdir "$work/bin"
ln -s "$(command -v dirname)" "$work/bin/dirname"
status=0
PATH="$work/bin" /bin/bash "$root/scripts/api_docs" --out "$work/none" > "$work/missing.txt" 2>&1 ||
  status=$?
cat "$work/missing.txt"
[ "$status" -eq 77 ] || { echo "without doxygen: expected exit 77, got $status" >&2; exit 1; }
grep -qF 'apt-get install doxygen' "$work/missing.txt" ||
  { echo "without doxygen: the package to install is not named" >&2; exit 1; }

command -v doxygen >/dev/null 2>&1 || { echo "doxygen is not installed: skipped"; exit 77; }
status=0
"$root/scripts/api_docs" --input "$root/tests/build/api_docs_fixture" --out "$work/out" \
  > "$work/out.txt" 2>&1 || status=$?
cat "$work/out.txt"
[ "$status" -eq 1 ] || { echo "expected exit 1 on undocumented members, got $status" >&2; exit 1; }
for name in 'undocumented_count() const (function) of class dlc::FixtureCounter' \
            'UndocumentedFreeFunction() (function) of namespace dlc'; do
  grep -F "$name" "$work/out.txt" | grep -qF 'is not documented' ||
    { echo "the undocumented member $name is not named" >&2; exit 1; }
done
for name in documented_count DocumentedFreeFunction count_; do
  if grep -F ': warning: ' "$work/out.txt" | grep -qw "$name"; then
    echo "$name is documented or private, yet named" >&2; exit 1
  fi
done
grep -qF 'api_docs: 2 warnings in the headers of tests/build/api_docs_fixture' "$work/out.txt" ||
  { echo "expected exactly 2 warnings" >&2; exit 1; }
echo "api_docs_fails_on_undocumented: ok"
