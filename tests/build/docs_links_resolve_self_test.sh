#!/bin/sh
# docs_links_resolve.py can fail: on a made-up tree it finds a missing file and a missing anchor,
# names both with their line, and accepts the good links (a heading with punctuation, a figure).
set -eu
checker="$(cd "$(dirname "$0")" && pwd)/docs_links_resolve.py"
tree=$(mktemp -d)
trap 'rm -rf "$tree"' EXIT
mkdir -p "$tree/docs/figures"
: > "$tree/docs/figures/plot.png"
cat > "$tree/README.md" <<'MD'
# Title

## Protocol modes: lock-step, real time, batch

See [the modes](#protocol-modes-lock-step-real-time-batch), [a figure](docs/figures/plot.png),
[the page](docs/page.md#a-section) and [the web](https://example.org/x).

```sh
echo "[not a link](nowhere.md)"
```
[gone](docs/missing.md)
MD
cat > "$tree/docs/page.md" <<'MD'
# Page
## A section
[back](../README.md#no-such-heading)
MD
status=0
python3 "$checker" "$tree" > "$tree/out.txt" || status=$?
cat "$tree/out.txt"
[ "$status" -eq 1 ] || { echo "expected exit 1, got $status" >&2; exit 1; }
grep -qF 'README.md:11: docs/missing.md (no such file)' "$tree/out.txt" ||
  { echo "the missing file is not named" >&2; exit 1; }
grep -qF 'docs/page.md:3: ../README.md#no-such-heading (no heading with anchor #no-such-heading)' \
  "$tree/out.txt" || { echo "the missing anchor is not named" >&2; exit 1; }
grep -qF '2 pages, 2 broken links' "$tree/out.txt" ||
  { echo "a good link was called broken" >&2; exit 1; }
echo "docs_links_resolve_self_test: ok"
