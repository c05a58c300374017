#!/usr/bin/env bash
# Installs the build into a fresh prefix and uses it as a stranger would: every file where the
# README says, a CMake project outside the tree (consumer/) that finds dlc with find_package and
# runs Example 1 (a = 5) in process through dlc::dlc_study, and the installed programs.
# Usage: install_and_use.sh SOURCE_DIR BINARY_DIR VERSION CMAKE CXX_COMPILER "LIBRARIES"
set -euo pipefail
src="$1" bin="$2" version="$3" cmake="$4" cxx="$5" libraries="$6"
work="$bin/package_test/install_and_use"
prefix="$work/prefix"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

echo "== cmake --install builds what it installs and is missing, before installing anything"
# The first install rule includes dlc_build_before_install.cmake (before any file is installed);
# that script builds the targets whose files are missing: here one, made missing in a copy.
# grep -m 1, not `| head -1`: under pipefail, grep killed by SIGPIPE would end the script silently.
rules=$(grep -m 1 -n 'include("[^"]*\(dlc_build_before_install\|cmake_install\)\.cmake")\|file(INSTALL' \
  "$bin/cmake_install.cmake")
case $rules in *dlc_build_before_install*) ;; *) fail "the first install rule is not the build: $rules" ;; esac
sed 's|"[^"]*libdlc_command_line\.a"|"'"$work"'/missing/libdlc_command_line.a"|' \
  "$bin/dlc_build_before_install.cmake" > "$work/build_missing.cmake"
"$cmake" -P "$work/build_missing.cmake" > "$work/build_missing.log" 2>&1 ||
  { cat "$work/build_missing.log"; fail "building a missing target failed"; }
grep -q "not built yet: dlc_command_line$" "$work/build_missing.log" ||
  { cat "$work/build_missing.log"; fail "the missing library was not built"; }

echo "== cmake --install $bin --prefix $prefix"
"$cmake" --install "$bin" --prefix "$prefix" > "$work/install.log" ||
  { cat "$work/install.log"; fail "cmake --install failed"; }

echo "== the installed files"
for program in dlc plant_server axis_agent coordinator; do
  [ -x "$prefix/bin/$program" ] || fail "bin/$program not installed"
done
if [ -x "$bin/bin/nfqueue_delay" ]; then
  [ -x "$prefix/libexec/dlc/nfqueue_delay" ] || fail "libexec/dlc/nfqueue_delay was built but not installed"
  [ ! -e "$prefix/bin/nfqueue_delay" ] || fail "bin/nfqueue_delay installed: a test tool must not land on the PATH"
fi
cmakedir=$(dirname "$(find "$prefix" -path '*/cmake/dlc/dlcConfig.cmake' -print -quit)")
[ -f "$cmakedir/dlcConfig.cmake" ] || fail "no lib/cmake/dlc/dlcConfig.cmake"
[ -f "$cmakedir/dlcConfigVersion.cmake" ] || fail "no lib/cmake/dlc/dlcConfigVersion.cmake"
[ -f "$cmakedir/dlcTargets.cmake" ] || fail "no lib/cmake/dlc/dlcTargets.cmake"
libdir=$(dirname "$cmakedir")
libdir=$(dirname "$libdir")
for library in $libraries; do
  [ -f "$libdir/lib$library.a" ] || fail "$libdir/lib$library.a not installed"
done
for header in $(cd "$src" && find dlc -name '*.h'); do
  cmp -s "$src/$header" "$prefix/include/$header" || fail "include/$header missing or different"
done
outside=$(cd "$prefix/include" && find . -mindepth 1 -maxdepth 1 ! -name dlc)
[ -z "$outside" ] || fail "include/ holds more than dlc/: $outside"
for lcm in "$src"/lcmtypes/*.lcm; do
  name=$(basename "$lcm" .lcm)
  [ -f "$prefix/include/dlc/$name.hpp" ] || fail "include/dlc/$name.hpp (generated) not installed"
  cmp -s "$lcm" "$prefix/share/dlc/lcmtypes/$name.lcm" || fail "share/dlc/lcmtypes/$name.lcm"
done
if [ -f "$bin/lcmtypes.jar" ]; then
  cmp -s "$bin/lcmtypes.jar" "$prefix/share/java/dlc-lcmtypes.jar" ||
    fail "share/java/dlc-lcmtypes.jar missing or different from build/lcmtypes.jar"
fi
# Every file under scenarios/, the model files of scenarios/models/ included.
while IFS= read -r scenario; do
  relative=${scenario#"$src"/scenarios/}
  cmp -s "$scenario" "$prefix/share/dlc/scenarios/$relative" ||
    fail "share/dlc/scenarios/$relative missing or different"
done < <(find "$src/scenarios" -type f)
for doc in docs/paper-spec.md LICENSE CITATION.cff; do
  cmp -s "$src/$doc" "$prefix/share/doc/dlc/$(basename "$doc")" ||
    fail "share/doc/dlc/$(basename "$doc") missing or different"
done
for page in "$src"/docs/*.md; do
  cmp -s "$page" "$prefix/share/doc/dlc/docs/$(basename "$page")" ||
    fail "share/doc/dlc/docs/$(basename "$page") missing or different"
done
if grep -rqs -e "$bin" -e "$src" "$cmakedir"; then
  grep -rn -e "$bin" -e "$src" "$cmakedir" >&2
  fail "the installed CMake package names the build or source tree"
fi

echo "== a project outside dlc: find_package(dlc), dlc::dlc_study"
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
"$cmake" -S "$src/tests/package/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" "${launcher[@]}" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "-DDLC_EXPECTED_TARGETS=${libraries// /;}" \
  > "$work/consumer_configure.log" 2>&1 ||
  { cat "$work/consumer_configure.log"; fail "the consumer project does not configure"; }
found=$(sed -n 's/^dlc_DIR:PATH=//p' "$work/consumer/CMakeCache.txt")
[ "$found" = "$cmakedir" ] || fail "find_package(dlc) found $found, not $cmakedir"
"$cmake" --build "$work/consumer" -j2 > "$work/consumer_build.log" 2>&1 ||
  { cat "$work/consumer_build.log"; fail "the consumer project does not build"; }
"$work/consumer/dlc_consumer" "$prefix/share/dlc/scenarios/example1.yaml" ||
  fail "the consumer's Example 1 (a = 5) run"

echo "== the installed programs"
for program in dlc plant_server axis_agent coordinator; do
  out=$("$prefix/bin/$program" --version 2>&1) || fail "installed $program --version failed: $out"
  [ "$out" = "$program $version" ] || fail "$program --version says '$out', not '$program $version'"
done
echo "--version: $version for every installed program"
[ -x "$prefix/libexec/dlc/dlc_watch" ] || fail "libexec/dlc/dlc_watch not installed"
[ ! -e "$prefix/bin/dlc_watch" ] || fail "bin/dlc_watch installed: dlc watch runs it, users do not"
out=$("$prefix/bin/dlc" watch --version 2>&1) || fail "installed dlc watch --version failed: $out"
[ "$out" = "dlc watch $version" ] || fail "dlc watch --version says '$out', not 'dlc watch $version'"
echo "dlc watch runs the installed libexec/dlc/dlc_watch"
"$prefix/bin/dlc" --help > "$work/dlc_help.txt" 2>&1 || fail "installed dlc --help failed"
grep -q simulate "$work/dlc_help.txt" || fail "installed dlc --help does not list simulate"
for program in plant_server axis_agent coordinator; do
  "$prefix/bin/$program" --help > /dev/null 2>&1 || fail "installed $program --help failed"
done
(cd "$work" && "$prefix/bin/dlc" simulate "$prefix/share/dlc/scenarios/example1.yaml" \
   --out "$work/out" > "$work/simulate.log" 2>&1) ||
  { cat "$work/simulate.log"; fail "installed dlc simulate failed"; }
[ -f "$work/out/errors.csv" ] || fail "no errors.csv"
[ -f "$work/out/history.csv" ] || fail "no history.csv"
rows=$(tail -n +2 "$work/out/errors.csv" | grep -c .)
[ "$rows" -eq 102 ] || fail "errors.csv has $rows data rows, expected 2*51"
head -1 "$work/out/errors.csv" | grep -qx 'rep,axis,max_abs_error,rms_error,misses' ||
  fail "errors.csv header: $(head -1 "$work/out/errors.csv")"
echo "installed dlc, its CMake package and its scenarios work from $prefix"
