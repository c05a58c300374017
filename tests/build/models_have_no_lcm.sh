#!/usr/bin/env bash
# The model layers (kind "model" in cmake/dlc_layers.txt, the one table) build without LCM: no
# source of theirs is compiled with LCM's generated-types include path or -fno-strict-aliasing
# (compile_commands.json), and `dlc` (simulate, analyze, launch) links no LCM library and holds
# no LCM symbol. cmake/dlc_layers.cmake checks the targets' links at configure time.
# Usage: models_have_no_lcm.sh SOURCE_DIR BINARY_DIR
set -euo pipefail
src="$1" bin="$2"
commands="$bin/compile_commands.json"
[ -f "$commands" ] || { echo "no $commands (CMAKE_EXPORT_COMPILE_COMMANDS)"; exit 1; }
cd "$src"
folders=$(sed 's/#.*//' cmake/dlc_layers.txt | awk '$2 == "model" { print $3 }')
[ -n "$folders" ] || { echo "FAIL: no model layer in cmake/dlc_layers.txt"; exit 1; }
models=()
for folder in $folders; do
  while IFS= read -r source; do models+=("$source"); done < <(find "$folder" -name '*.cc' | sort)
done
status=0
python3 - "$commands" "$src" "${models[@]}" <<'PY' || status=1
import json, sys
commands, src, models = sys.argv[1], sys.argv[2], sys.argv[3:]
lines = {entry["file"]: entry["command"] for entry in json.load(open(commands))}
failed = False
for model in models:
    line = lines.get(src + "/" + model)
    if line is None:
        print(f"FAIL: {model} is not compiled (expected in a model target)"); failed = True; continue
    for forbidden in ("lcmtypes_gen", "-fno-strict-aliasing", "include/lcm"):
        if forbidden in line:
            print(f"FAIL: {model} is compiled with '{forbidden}': a model must not see LCM")
            failed = True
print(f"checked the compile lines of {len(models)} model sources")
sys.exit(1 if failed else 0)
PY
dlc="$bin/bin/dlc"
if readelf -d "$dlc" | grep -q 'NEEDED.*liblcm'; then
  echo "FAIL: $dlc links liblcm"; status=1
fi
symbols=$(nm -C "$dlc" | grep -c -E 'lcm_|LcmBus|lcm::' || true)
if [ "$symbols" -ne 0 ]; then
  echo "FAIL: $dlc holds $symbols LCM symbols"; status=1
fi
# The check itself must be able to fail: the LCM processes do link it.
readelf -d "$bin/bin/plant_server" | grep -q 'NEEDED.*liblcm' ||
  { echo "FAIL: plant_server does not link liblcm: this check looks at the wrong thing"; status=1; }
[ "$status" -eq 0 ] && echo "models and dlc are free of LCM"
exit "$status"
