#!/usr/bin/env bash
# Makes the Debian package with `cpack -G DEB` (into a fresh folder, from the build dir), checks
# its control fields (every shared library the programs need is from a package named in
# Depends, found with readelf/ldd and dpkg -S; no plotting program), unpacks it with
# dpkg-deb -x and runs the unpacked usr/bin/dlc simulate on the unpacked Example 1.
# Exit 77 (ctest SKIP) only when dpkg-deb is absent.
# Usage: deb_unpacks_and_runs.sh SOURCE_DIR BINARY_DIR VERSION CPACK
set -euo pipefail
src="$1" bin="$2" version="$3" cpack="$4"
command -v dpkg-deb > /dev/null || { echo "SKIP: no dpkg-deb here"; exit 77; }
work="$bin/package_test/deb_unpacks_and_runs"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

echo "== cpack -G DEB"
(cd "$bin" && "$cpack" -G DEB -B "$work/cpack") > "$work/cpack.log" 2>&1 ||
  { cat "$work/cpack.log"; fail "cpack -G DEB failed"; }
arch=$(dpkg --print-architecture 2>/dev/null || echo amd64)
deb="$work/cpack/dlc_${version}_${arch}.deb"
[ -f "$deb" ] || { ls "$work/cpack" >&2; fail "no $(basename "$deb")"; }
echo "made $(basename "$deb") ($(du -h "$deb" | cut -f1))"

echo "== control fields"
dpkg-deb -I "$deb" > "$work/info.txt"
field() { sed -n "s/^ $1: //p" "$work/info.txt"; }
[ "$(field Package)" = dlc ] || fail "Package: $(field Package)"
[ "$(field Version)" = "$version" ] || fail "Version: $(field Version), expected $version"
[ "$(field Architecture)" = "$arch" ] || fail "Architecture: $(field Architecture)"
[ -n "$(field Maintainer)" ] || fail "no Maintainer"
[ -n "$(field Description)" ] || fail "no Description"
depends=$(field Depends)
[ -n "$depends" ] || fail "no Depends line"
echo "Depends: $depends"
# The package names of Depends, alternatives included, without versions.
names=" $(tr ',|' '\n\n' <<< "$depends" | sed 's/(.*)//; s/ //g' | grep . | tr '\n' ' ')"
# The plots are drawn in-process: no plotting program is a dependency.
grep -q ' gnuplot' <<< "$names" && fail "Depends names gnuplot, which dlc no longer runs"
grep -q 'librsvg2-bin' <<< "$(field Recommends)" ||
  fail "Recommends names no librsvg2-bin (rsvg-convert, for plots.format: png)"

echo "== unpack"
root="$work/root"
dpkg-deb -x "$deb" "$root"
dpkg-deb -c "$deb" | awk '{print $NF}' | grep -v '^\./$' | grep -v '^\./usr/' &&
  fail "files outside /usr (listed above)"
# Nothing outside dlc's own folders of the standard prefixes but the four programs and the
# libdlc_*.a libraries (whose names are dlc's): no include/core/, no bin/nfqueue_delay.
dpkg-deb -c "$deb" | awk '{print $NF}' | grep -v '/$' | grep -v -E \
  -e '^\./usr/bin/(dlc|plant_server|axis_agent|coordinator)$' \
  -e '^\./usr/lib/([^/]+/)?libdlc_[a-z_]+\.a$' \
  -e '^\./usr/(include|share|share/doc|libexec)/dlc/' -e '^\./usr/lib/([^/]+/)?cmake/dlc/' \
  -e '^\./usr/share/java/dlc-lcmtypes\.jar$' &&
  fail "files outside dlc's folders (listed above)"
for path in usr/bin/dlc usr/bin/plant_server usr/bin/axis_agent usr/bin/coordinator \
            usr/share/dlc/scenarios/example1.yaml usr/share/doc/dlc/paper-spec.md \
            usr/share/doc/dlc/LICENSE usr/share/doc/dlc/CITATION.cff \
            usr/include/dlc/study/study.h usr/include/dlc/repetition_t.hpp \
            usr/share/dlc/lcmtypes/repetition_t.lcm; do
  [ -e "$root/$path" ] || fail "/$path not in the package"
done
find "$root/usr" -path '*/cmake/dlc/dlcConfig.cmake' | grep -q . || fail "no dlcConfig.cmake"
find "$root/usr" -name 'libdlc_study.a' | grep -q . || fail "no libdlc_study.a"
if [ -f "$bin/lcmtypes.jar" ]; then
  [ -f "$root/usr/share/java/dlc-lcmtypes.jar" ] || fail "no /usr/share/java/dlc-lcmtypes.jar"
  # dlc spy finds the jar installed beside it (with java and LCM's jars on this host).
  if command -v java > /dev/null && [ -f /usr/share/java/lcm.jar ] && [ -f /usr/share/java/jchart2d.jar ]; then
    classpath=$("$root/usr/bin/dlc" spy --print-classpath) || fail "unpacked dlc spy --print-classpath failed"
    [ "${classpath##*:}" = "$root/usr/share/java/dlc-lcmtypes.jar" ] ||
      fail "unpacked dlc spy's classpath $classpath does not end with the package's jar"
    echo "dlc spy's classpath: $classpath"
  fi
fi

echo "== every shared library the programs need comes from a package in Depends"
checked=0
for program in "$root"/usr/bin/*; do
  readelf -d "$program" | grep -q NEEDED || continue
  while read -r soname path; do
    [ -n "$path" ] && [ -e "$path" ] || fail "$(basename "$program"): $soname not found (ldd)"
    package=""
    for candidate in "$path" "$(readlink -f "$path")" "${path#/usr}" "/usr${path}"; do
      package=$(dpkg -S "$candidate" 2>/dev/null | head -1 | cut -d: -f1) && [ -n "$package" ] && break
    done
    [ -n "$package" ] || fail "$(basename "$program"): $path belongs to no Debian package"
    grep -q " $package " <<< "$names " ||
      fail "$(basename "$program") needs $soname from $package, which Depends does not name"
    checked=$((checked + 1))
  done < <(readelf -d "$program" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | while read -r so; do
             echo "$so $(ldd "$program" | awk -v so="$so" '$1 == so {print $3}')"
           done)
done
[ "$checked" -gt 0 ] || fail "no NEEDED entry checked: the check looks at the wrong thing"
echo "checked $checked NEEDED entries"

echo "== the unpacked dlc simulate"
out="$work/out"
"$root/usr/bin/dlc" simulate "$root/usr/share/dlc/scenarios/example1.yaml" --out "$out" \
  > "$work/simulate.log" 2>&1 || { cat "$work/simulate.log"; fail "unpacked dlc simulate failed"; }
[ -f "$out/errors.csv" ] || fail "no errors.csv"
rows=$(tail -n +2 "$out/errors.csv" | grep -c .)
[ "$rows" -eq 102 ] || fail "errors.csv has $rows data rows, expected 2*51"
echo "the package unpacks and its dlc runs"
