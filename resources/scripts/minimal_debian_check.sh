#!/bin/sh
# Checks that the README's set-up works on a minimal Debian 12 (issue 28): builds a
# debootstrap --variant=minbase bookworm root, clones this repository's committed HEAD into
# it (nothing uncommitted, nothing installed beforehand: dal.sh has to install everything),
# runs `sh resources/scripts/dal.sh test` inside it as root with a clean environment, then
# `sh resources/scripts/dal.sh gui` under Xvfb and checks that the program stays up.
#
#   DAL_MINIMAL_DEBIAN=1 sh resources/scripts/minimal_debian_check.sh
#
# Slow (the whole test command from nothing, ~25 min on 2 cores, more on a shared machine),
# needs root, debootstrap and deb.debian.org. Not part of the test command.
# Environment:
#   DAL_MINROOT        the root to build (default /var/tmp/dal-minroot; removed and made
#                      anew unless DAL_MINROOT_REUSE=1)
#   DAL_MINROOT_REUSE  1: keep an existing root made by this script (its packages stay
#                      installed, so the install is then no longer checked); the clone is
#                      always made anew
#   DAL_MINROOT_CLEAN  1: unmount and remove the root at the end (default: keep it)
#   DAL_MIRROR         Debian mirror (default http://deb.debian.org/debian)
#   DAL_GUI_SECONDS    how long the GUI must stay up (default 60)
#   DAL_LOG_DIR        where the stage logs go (default /tmp)
#   DAL_SKIP_ASAN, DAL_SKIP_FUZZ, DAL_FUZZ_SECONDS are passed to dal.sh test (quick runs;
#   the real check is the full command).
set -eu

if [ "${DAL_MINIMAL_DEBIAN:-0}" != 1 ]; then
  echo "minimal_debian_check.sh: not run. It builds a minimal Debian 12 root and runs the" >&2
  echo "whole set-up and test command inside it (~25 min or more, as root). To run it:" >&2
  echo "  DAL_MINIMAL_DEBIAN=1 sh resources/scripts/minimal_debian_check.sh" >&2
  exit 2
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "minimal_debian_check.sh: needs root (debootstrap, mount, chroot)" >&2
  exit 2
fi
if ! command -v debootstrap >/dev/null 2>&1; then
  echo "minimal_debian_check.sh: debootstrap is missing: apt-get install -y debootstrap" >&2
  exit 2
fi

REPO=$(cd "$(dirname "$0")/../.." && pwd)
ROOT=$(realpath -m "${DAL_MINROOT:-/var/tmp/dal-minroot}")
MIRROR=${DAL_MIRROR:-http://deb.debian.org/debian}
GUI_SECONDS=${DAL_GUI_SECONDS:-60}
case "$GUI_SECONDS" in ""|*[!0-9]*) echo "DAL_GUI_SECONDS must be a number" >&2; exit 2 ;; esac
LOG_DIR=${DAL_LOG_DIR:-/tmp}
STAMP=$(date +%Y%m%d-%H%M%S)
LOG_PREFIX=$LOG_DIR/minimal_debian_$STAMP
MARKER=.dal-minroot   # written into every root this script makes; nothing else is removed

# The root is removed and mounted on, so refuse anything that is not a plain directory of
# its own: not /, not a top-level directory, not in the repository, no blanks in the name.
case "$ROOT" in
  */*/*) ;;
  *) echo "DAL_MINROOT=$ROOT: choose a directory at least two levels deep" >&2; exit 2 ;;
esac
case "$ROOT" in
  *[[:space:]]*) echo "DAL_MINROOT must not contain blanks" >&2; exit 2 ;;
  "$REPO"|"$REPO"/*) echo "DAL_MINROOT must be outside the repository" >&2; exit 2 ;;
esac

# Prints every mount point at or below the root (deepest last in /proc/mounts order).
mounts_under_root() {
  awk -v r="$ROOT" '$2 == r || index($2, r "/") == 1 { print $2 }' /proc/mounts
}

# Ends whatever still runs inside the root (started by this script: Xvfb, the GUI), then
# unmounts in reverse order. Runs on every exit, also after a failure or Ctrl+C.
cleanup() {
  set +e
  for p in /proc/[0-9]*; do
    if [ "$(readlink "$p/root" 2>/dev/null)" = "$ROOT" ]; then kill -9 "${p#/proc/}" 2>/dev/null; fi
  done
  for m in $(mounts_under_root | sort -r); do
    umount "$m" 2>/dev/null || umount -l "$m" || echo "could not unmount $m" >&2
  done
  if [ -n "$(mounts_under_root)" ]; then
    echo "still mounted under $ROOT:" >&2; mounts_under_root >&2
  elif [ "${DAL_MINROOT_CLEAN:-0}" = 1 ] && [ -e "$ROOT/$MARKER" ]; then
    rm -rf "$ROOT"
    echo "removed $ROOT"
  fi
}

if [ -n "$(mounts_under_root)" ]; then
  echo "something is mounted under $ROOT (an earlier run?); unmount it first:" >&2
  mounts_under_root >&2
  exit 2
fi
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

echo "== minimal Debian 12 check of $REPO ($(git -C "$REPO" log -1 --format='%h %s'))"
echo "== root $ROOT, logs ${LOG_PREFIX}_*.log"

# 1. The root: debootstrap minbase, as a fresh `docker run debian:12` or a minimal install.
if [ "${DAL_MINROOT_REUSE:-0}" = 1 ] && [ -e "$ROOT/$MARKER" ] && [ -x "$ROOT/usr/bin/apt-get" ]; then
  echo "== reusing $ROOT (DAL_MINROOT_REUSE=1)"
else
  if [ -e "$ROOT" ]; then
    if [ ! -e "$ROOT/$MARKER" ]; then
      echo "$ROOT exists and was not made by this script; remove it or choose DAL_MINROOT" >&2
      exit 2
    fi
    rm -rf "$ROOT"
  fi
  mkdir -p "$ROOT"
  touch "$ROOT/$MARKER"
  echo "== debootstrap --variant=minbase bookworm (log: ${LOG_PREFIX}_debootstrap.log)"
  if ! debootstrap --variant=minbase bookworm "$ROOT" "$MIRROR" >"${LOG_PREFIX}_debootstrap.log" 2>&1; then
    tail -n 20 "${LOG_PREFIX}_debootstrap.log" >&2
    echo "FAIL: debootstrap" >&2
    exit 1
  fi
  # The sources of an installed Debian 12 (updates and security through the same mirror).
  cat >"$ROOT/etc/apt/sources.list" <<EOF
deb $MIRROR bookworm main
deb $MIRROR bookworm-updates main
deb ${MIRROR%/debian}/debian-security bookworm-security main
EOF
  # As in Debian's container images: packages installed in a chroot start no services.
  printf '#!/bin/sh\nexit 101\n' >"$ROOT/usr/sbin/policy-rc.d"
  chmod 755 "$ROOT/usr/sbin/policy-rc.d"
fi
cp /etc/resolv.conf "$ROOT/etc/resolv.conf"

# 2. The sources: the committed HEAD only, cloned on the host (no git needed in the root).
rm -rf "$ROOT/src"
git clone --quiet --no-local "$REPO" "$ROOT/src"
echo "== cloned $(git -C "$ROOT/src" log -1 --format='%H') into $ROOT/src"

mount -t proc proc "$ROOT/proc"
mount -t sysfs sysfs "$ROOT/sys"
mount --bind /dev "$ROOT/dev"
mount --bind /dev/pts "$ROOT/dev/pts"

# Runs a command line inside the root as root with a clean environment. PASS_ENV is a
# list of VAR=number words, split on purpose.
# shellcheck disable=SC2086
in_root() {
  chroot "$ROOT" /usr/bin/env -i \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    HOME=/root LANG=C.UTF-8 TERM=dumb $PASS_ENV /bin/sh -c "$1"
}
PASS_ENV=""
for v in DAL_SKIP_ASAN DAL_SKIP_FUZZ DAL_FUZZ_SECONDS; do
  val=""; eval "val=\${$v:-}"
  case "$val" in
    "") ;;
    *[!0-9]*) echo "$v must be a number" >&2; exit 2 ;;
    *) PASS_ENV="$PASS_ENV $v=$val" ;;
  esac
done
[ -n "$PASS_ENV" ] && echo "== passed to dal.sh test:$PASS_ENV (a quick run, not the full check)"

# 3. The README's test command, timed. Output to the terminal and to the stage log.
TEST_LOG=${LOG_PREFIX}_test.log
echo "== cd /src && sh resources/scripts/dal.sh test (log: $TEST_LOG)"
start=$(date +%s)
{
  rc=0
  in_root 'cd /src && sh resources/scripts/dal.sh test' 2>&1 || rc=$?
  echo "$rc" >"$TEST_LOG.rc"
} | tee "$TEST_LOG"
test_rc=$(cat "$TEST_LOG.rc"); rm -f "$TEST_LOG.rc"
test_minutes=$(awk -v s="$start" -v e="$(date +%s)" 'BEGIN { printf "%.1f", (e - s) / 60 }')

# 4. The GUI command under Xvfb. dal.sh checks the build (done by the test stage) and then
# execs the program, so its pid becomes dualarm-lab, which must then stay up GUI_SECONDS.
GUI_LOG=${LOG_PREFIX}_gui.log
echo "== xvfb-run -a sh resources/scripts/dal.sh gui, up for ${GUI_SECONDS} s? (log: $GUI_LOG)"
cat >"$ROOT/tmp/dal_gui_check.sh" <<'GUI'
# Runs under xvfb-run in /src; $1 = seconds the program must stay up.
alive() { [ -r "/proc/$1/stat" ] && ! sed 's/^.*) //' "/proc/$1/stat" | grep -q '^Z'; }
sh resources/scripts/dal.sh gui &
pid=$!
waited=0
while [ "$(cat "/proc/$pid/comm" 2>/dev/null)" != dualarm-lab ]; do
  if ! alive "$pid"; then
    wait "$pid"; echo "GUI: dal.sh gui ended (exit $?) before the program started"; exit 1
  fi
  waited=$((waited + 1))
  if [ "$waited" -gt 1200 ]; then echo "GUI: no program after 600 s"; kill "$pid"; exit 1; fi
  sleep 0.5
done
echo "GUI: dualarm-lab started"
sleep "$1"
if ! alive "$pid"; then
  wait "$pid"; echo "GUI: dualarm-lab ended (exit $?) within $1 s"; exit 1
fi
if command -v xdotool >/dev/null; then
  if xdotool search --name DualArmLab >/dev/null; then echo "GUI: a DualArmLab window is shown"
  else echo "GUI: no DualArmLab window"; kill "$pid"; exit 1; fi
fi
echo "GUI: dualarm-lab still running after $1 s"
kill "$pid"; wait "$pid"
exit 0
GUI
if [ "$test_rc" -ne 0 ] && [ ! -x "$ROOT/src/build/release/app/dualarm-lab" ]; then
  echo "GUI: no program was built; skipped" | tee "$GUI_LOG"
  gui_rc=1
else
  gui_rc=0
  in_root "cd /src && timeout $((GUI_SECONDS + 900)) xvfb-run -a -s '-screen 0 1280x800x24' \
    sh /tmp/dal_gui_check.sh $GUI_SECONDS" >"$GUI_LOG" 2>&1 || gui_rc=$?
  grep '^GUI:' "$GUI_LOG" || true
fi

# 5. Summary: the stage lines of the test log, then PASS/FAIL.
echo "== summary ($(git -C "$ROOT/src" log -1 --format='%h'), minimal Debian 12 root)"
grep -E 'tests passed|tests failed|^Installing:|^target |^fuzz_|All tests passed' "$TEST_LOG" | cut -c1-200 || true
echo "dal.sh test: exit $test_rc after $test_minutes min"
[ "$gui_rc" -eq 0 ] && echo "dal.sh gui: reached the window (up for $GUI_SECONDS s)" ||
  echo "dal.sh gui: FAIL (exit $gui_rc, see $GUI_LOG)"
if [ "$test_rc" -eq 0 ] && [ "$gui_rc" -eq 0 ]; then
  echo "PASS (test command $test_minutes min)"
else
  echo "FAIL (test command $test_minutes min)"
  exit 1
fi
