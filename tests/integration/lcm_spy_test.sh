#!/bin/sh
# Usage: lcm_spy_test.sh [dlc]
# The real lcm-spy, with the project's lcmtypes.jar, runs under Xvfb and decodes every dlc
# channel that the C++ side (lcm_probe, through LcmBus) publishes. With `dlc`, lcm-spy is
# started by `dlc spy` instead, with neither CLASSPATH nor JDK_JAVA_OPTIONS set (dlc spy sets
# both), and the checker gets the classpath `dlc spy --print-classpath` names; then SIGTERM to
# dlc spy must end it (exit 130) and its lcm-spy within 5 s. Before that, `dlc spy` without
# java on PATH must fail in one line naming the Debian packages.
#
# Inside a private network namespace (ctest wraps this in scripts/in_netns):
#  1. Xvfb on a free display; lcm-spy on it with CLASSPATH=lcmtypes.jar:jchart2d.jar.
#  2. lcm-spy must report that it found the 7 dlc types, and its window must appear.
#  3. LcmJarCheck (lcm-spy's own LCMTypeDatabase + DataInput constructors, i.e. lcm-spy's
#     decoding path) must decode every channel of two axes to the right type with the values
#     lcm_probe sent, while lcm-spy watches the same traffic; and a second lcm-spy, started
#     inside the checker's JVM, must show in its own channel table every dlc channel with its
#     type and 0 undecodable messages.
#  4. A screenshot of the display (lcm-spy's channel table) is left in $DLC_TEST_OUT/lcm_spy.png.
# Exits 77 (skip) when Xvfb, a JDK, lcm-spy, jchart2d or the jar is missing.
set -eu
: "${DLC_BIN:?run through ctest, or set DLC_BIN, DLC_JAR, DLC_SOURCE_DIR}"
here=$(cd "$(dirname "$0")" && pwd)
probe="$DLC_BIN/lcm_probe"
lcm_jar=/usr/share/java/lcm.jar
jchart=/usr/share/java/jchart2d.jar
skip() { echo "lcm_spy_test: $1: skipping" >&2; exit 77; }
for tool in Xvfb java javac lcm-spy xwininfo; do
  command -v "$tool" >/dev/null 2>&1 || skip "'$tool' is not installed"
done
[ -f "$lcm_jar" ] || skip "$lcm_jar is missing (liblcm-java)"
[ -f "$jchart" ] || skip "$jchart is missing (libjchart2d-java)"
[ -n "${DLC_JAR:-}" ] && [ -f "$DLC_JAR" ] || skip "no lcmtypes.jar (build the target dlc_lcmtypes_jar; needs a JDK)"
[ -x "$probe" ] || { echo "lcm_spy_test: missing $probe: build the target lcm_probe" >&2; exit 1; }

via=${1:-lcm-spy}
if [ "$via" = dlc ]; then
  [ -x "$DLC_BIN/dlc" ] || { echo "lcm_spy_test: build dlc first" >&2; exit 1; }
  status=0
  nojava=$(PATH=/nonexistent "$DLC_BIN/dlc" spy 2>&1) || status=$?
  echo "without java: $nojava"
  [ "$status" -eq 1 ] && [ "$(echo "$nojava" | wc -l)" -eq 1 ] &&
    echo "$nojava" | grep -q "apt-get install default-jre liblcm-java libjchart2d-java" ||
    { echo "lcm_spy_test: dlc spy without java: exit $status, not one line naming the packages" >&2; exit 1; }
fi

out="${DLC_TEST_OUT:-$(mktemp -d)}"
mkdir -p "$out"
work=$(mktemp -d)
url="udpm://239.255.76.67:7667?ttl=0"
pids=
cleanup() {
  for pid in $pids; do kill "$pid" 2>/dev/null || true; done
  for pid in $pids; do wait "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT INT TERM

# wait_for WHAT COMMAND...: retries COMMAND every 0.1 s, at most 30 s.
wait_for() {
  what=$1
  shift
  i=0
  until "$@" >/dev/null 2>&1; do
    i=$((i + 1))
    if [ "$i" -ge 300 ]; then
      echo "lcm_spy_test: gave up waiting for $what" >&2
      return 1
    fi
    sleep 0.1
  done
}

# 1. A display. The namespace has its own abstract sockets, but /tmp/.X11-unix is shared:
#    pick a display number no one uses.
display=
for n in $(seq 90 140); do
  if [ ! -e "/tmp/.X$n-lock" ] && [ ! -e "/tmp/.X11-unix/X$n" ]; then display=":$n"; break; fi
done
[ -n "$display" ] || skip "no free X display number"
Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp >"$work/xvfb.log" 2>&1 &
pids="$pids $!"
export DISPLAY="$display"
wait_for "Xvfb on $display" xwininfo -root || { cat "$work/xvfb.log" >&2; exit 1; }

# 2. lcm-spy, exactly as a user starts it.
if [ "$via" = dlc ]; then
  unset CLASSPATH JDK_JAVA_OPTIONS
  checker_cp="$("$DLC_BIN/dlc" spy --print-classpath):$work"
  "$DLC_BIN/dlc" spy --lcm-url="$url" >"$work/spy.log" 2>&1 &
else
  export CLASSPATH="$DLC_JAR:$jchart"
  export JDK_JAVA_OPTIONS="-XX:+IgnoreUnrecognizedVMOptions"  # lcm-spy's script passes -Xincgc
  checker_cp="$lcm_jar:$jchart:$DLC_JAR:$work"
  lcm-spy --lcm-url="$url" >"$work/spy.log" 2>&1 &
fi
spy=$!
pids="$pids $spy"
wait_for "lcm-spy to load the dlc types" grep -q "Found .* LCM types" "$work/spy.log" ||
  { cat "$work/spy.log" >&2; exit 1; }
found=$(sed -n 's/.*Found \([0-9]*\) LCM types.*/\1/p' "$work/spy.log" | head -1)
types=$(jar tf "$DLC_JAR" 2>/dev/null | grep -c 'dlc/[a-z_]*_t\.class' || true)
echo "lcm-spy found $found LCM types; lcmtypes.jar holds $types"
if [ "$found" -lt 7 ]; then
  echo "lcm_spy_test: lcm-spy found only $found LCM types: is lcmtypes.jar on CLASSPATH?" >&2
  cat "$work/spy.log" >&2
  exit 1
fi
wait_for "lcm-spy's window" sh -c 'xwininfo -root -tree | grep -q "\"LCM Spy\""' ||
  { cat "$work/spy.log" >&2; exit 1; }
echo "lcm-spy window is up on $display"

# 3. The checker, then the traffic.
javac -nowarn -cp "$lcm_jar" -d "$work" "$here/LcmJarCheck.java"
CLASSPATH=${checker_cp%:"$work"} java -cp "$checker_cp" LcmJarCheck "$url" 2 60 "$out/lcm_spy.png" >"$work/check.log" 2>&1 &
checker=$!
wait_for "the checker to subscribe" grep -q ready "$work/check.log" || { cat "$work/check.log" >&2; exit 1; }
"$probe" publish --url "$url" --axes 2 --rounds 400 --interval-ms 10 &
publisher=$!
pids="$pids $publisher"
status=0
wait "$checker" || status=$?
cat "$work/check.log"
kill -0 "$spy" 2>/dev/null || { echo "lcm_spy_test: lcm-spy died:" >&2; cat "$work/spy.log" >&2; exit 1; }
if grep -q -i "exception" "$work/spy.log"; then
  echo "lcm_spy_test: lcm-spy reported an exception:" >&2
  cat "$work/spy.log" >&2
  exit 1
fi
[ "$status" -eq 0 ] || exit "$status"
echo "lcm-spy ran; every dlc channel decoded; screenshot: $out/lcm_spy.png"
if [ "$via" = dlc ]; then
  java_pid=$(pgrep -P "$spy" | head -1)
  [ -n "$java_pid" ] || { echo "lcm_spy_test: dlc spy has no lcm-spy child" >&2; exit 1; }
  kill -TERM "$spy"
  i=0
  while kill -0 "$spy" 2>/dev/null && [ "$i" -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
  kill -0 "$spy" 2>/dev/null && { echo "lcm_spy_test: dlc spy did not end on SIGTERM" >&2; exit 1; }
  status=0
  wait "$spy" || status=$?
  [ "$status" -eq 130 ] || { cat "$work/spy.log" >&2; echo "lcm_spy_test: dlc spy exited $status on SIGTERM, not 130" >&2; exit 1; }
  kill -0 "$java_pid" 2>/dev/null && { echo "lcm_spy_test: lcm-spy (pid $java_pid) outlived dlc spy" >&2; exit 1; }
  grep "dlc spy:" "$work/spy.log"
  echo "dlc spy ended on SIGTERM (exit 130), and its lcm-spy with it"
fi
