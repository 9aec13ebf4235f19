#!/bin/sh
# Issue 27, installed like real software: installs the build into a temporary prefix, runs
# the installed program on an installed preset (and on a user's scene) from another folder
# without a display, then builds the Debian package and checks its control fields, its
# contents, and that desktop-file-validate and appstreamcli validate accept what it ships.
# Usage: install_test.sh BUILD_DIR VERSION APP_ID CMAKE CPACK SOURCE_DIR WITH_GUI
set -eu
BUILD=$1 VERSION=$2 APP_ID=$3 CMAKE=$4 CPACK=$5 SRC=$6 WITH_GUI=$7

fail() { echo "FAIL: $*" >&2; exit 1; }
step() { echo "-- $*"; }
# Every run below is without a display: no X11, no Wayland, no platform chosen for Qt.
nodisplay() { env -u DISPLAY -u WAYLAND_DISPLAY -u XAUTHORITY -u QT_QPA_PLATFORM "$@"; }

missing=""
for tool in desktop-file-validate appstreamcli dpkg-deb dpkg-shlibdeps file man gzip; do
  command -v "$tool" >/dev/null 2>&1 || missing="$missing $tool"
done
# Not a skip: without these the package cannot be built or checked (resources/scripts/dal.sh
# installs them: desktop-file-utils, appstream, dpkg-dev, file, man-db).
[ -z "$missing" ] || fail "missing tools:$missing"

T=$(mktemp -d "${TMPDIR:-/tmp}/dal-install.XXXXXX")
trap 'rm -rf "$T"' EXIT
T=$(cd "$T" && pwd -P)  # the program reports its folders with symlinks resolved
P=$T/prefix
DATA=$P/share/dualarm-lab

step "cmake --install into $P"
"$CMAKE" --install "$BUILD" --prefix "$P" >"$T/install.log" 2>&1 || { cat "$T/install.log"; fail "cmake --install"; }
EXE=$P/bin/dualarm-lab
[ -x "$EXE" ] || fail "no executable $EXE"
for kind in scenes:json robots:json lessons:md; do
  d=${kind%%:*} ext=${kind#*:}
  case $d in scenes) from=$SRC/scenes ;; *) from=$SRC/resources/$d ;; esac
  want=$(ls "$from"/*."$ext" | wc -l)
  got=$(ls "$DATA/$d"/*."$ext" 2>/dev/null | wc -l)
  [ "$want" -gt 0 ] && [ "$got" -eq "$want" ] || fail "$DATA/$d: $got .$ext files, the source has $want"
done
[ -f "$DATA/docs/scene_schema.md" ] || fail "no $DATA/docs/scene_schema.md"
gzip -t "$P/share/man/man1/dualarm-lab.1.gz" || fail "man page not gzipped"
# man --warnings reports roff mistakes on stderr (the check lintian makes).
warn=$(LC_ALL=C.UTF-8 MANROFFSEQ='' MANWIDTH=80 man --warnings -E UTF-8 -l -Tutf8 -Z \
       "$P/share/man/man1/dualarm-lab.1.gz" 2>&1 >/dev/null) || fail "man cannot render the page"
[ -z "$warn" ] || fail "man page warnings: $warn"

step "an unwritable prefix is refused with the path named"
if "$CMAKE" --install "$BUILD" --prefix /proc/dal-no-such-prefix >"$T/bad.log" 2>&1; then
  fail "cmake --install into /proc succeeded"
fi
grep -q "/proc/dal-no-such-prefix" "$T/bad.log" || { cat "$T/bad.log"; fail "the error does not name the prefix"; }

mkdir "$T/elsewhere"
cd "$T/elsewhere"

step "--version and --help without a display"
out=$(nodisplay "$EXE" --version) || fail "--version exited $?"
[ "$(echo "$out" | head -n 1)" = "dualarm-lab $VERSION" ] || fail "--version printed: $out"
for d in scenes robots lessons; do
  echo "$out" | grep -qx "$d: *$DATA/$d" || fail "--version does not find the installed $d: $out"
done
help=$(nodisplay "$EXE" --help) || fail "--help exited $?"
opts="--headless --sweep --export --replay"
[ "$WITH_GUI" = ON ] && opts="$opts --screenshot --presentation --comparison --split --frames --size"
for o in $opts; do
  echo "$help" | grep -q -- "$o" || fail "--help does not list $o"
done

step "an installed preset, headless, from another folder"
scene=$DATA/scenes/baxter_planar_box.json  # its arms are robot ids, read from the installed robots/
grep -q '"robot": "baxter_left_planar"' "$scene" || fail "$scene no longer names a robot id"
nodisplay "$EXE" --headless "$scene" --quiet --out run >"$T/run.log" 2>&1 || { cat "$T/run.log"; fail "headless run"; }
[ "$(wc -l <run/trajectory.csv)" -gt 100 ] || fail "run/trajectory.csv has too few rows"
[ -s run/summary.json ] || fail "no run/summary.json"

step "the environment comes first"
mkdir "$T/empty"
if nodisplay env DAL_ROBOTS_DIR="$T/empty" "$EXE" --headless "$scene" --quiet >"$T/env.log" 2>&1; then
  fail "DAL_ROBOTS_DIR=$T/empty was not used"
fi
grep -q "known in $T/empty: none" "$T/env.log" || { cat "$T/env.log"; fail "unexpected error"; }
if nodisplay env DAL_ROBOTS_DIR="$T/nowhere" "$EXE" --headless "$scene" --quiet >"$T/env.log" 2>&1; then
  fail "DAL_ROBOTS_DIR=$T/nowhere was not used"
fi
grep -q "robots directory $T/nowhere does not exist" "$T/env.log" || { cat "$T/env.log"; fail "unclear error"; }

step "a user's scene in its own folder, robot files beside it"
mkdir -p "$T/user/arms"
cp "$DATA/robots/baxter_left_planar.json" "$DATA/robots/baxter_right_planar.json" "$T/user/arms/"
sed -e 's|"robot": *"\(baxter_[a-z]*_planar\)"|"robot": "arms/\1.json"|' "$scene" >"$T/user/box.json"
grep -q '"robot": "arms/baxter_left_planar.json"' "$T/user/box.json" || fail "could not make the user scene"
# The robots directory points nowhere: the arms can only come from the scene's folder.
nodisplay env DAL_ROBOTS_DIR="$T/nowhere" "$EXE" --headless ../user/box.json --quiet --out user_run \
  >"$T/user.log" 2>&1 || { cat "$T/user.log"; fail "user scene"; }
[ -s user_run/trajectory.csv ] || fail "no user_run/trajectory.csv"

step "cpack -G DEB"
(cd "$T" && "$CPACK" -G DEB --config "$BUILD/CPackConfig.cmake" -B "$T/pkg") >"$T/cpack.log" 2>&1 ||
  { cat "$T/cpack.log"; fail "cpack"; }
set -- "$T"/pkg/dualarm-lab_*.deb
[ $# -eq 1 ] && [ -f "$1" ] || fail "expected one dualarm-lab_*.deb in $T/pkg, got: $*"
DEB=$1
arch=$(dpkg --print-architecture)
[ "$(basename "$DEB")" = "dualarm-lab_${VERSION}_$arch.deb" ] || fail "package file name $(basename "$DEB")"
echo "   $(basename "$DEB"): $(wc -c <"$DEB") bytes"

field() { dpkg-deb -f "$DEB" "$1"; }
[ "$(field Package)" = dualarm-lab ] || fail "Package: $(field Package)"
[ "$(field Version)" = "$VERSION" ] || fail "Version: $(field Version)"
[ "$(field Architecture)" = "$arch" ] || fail "Architecture: $(field Architecture)"
[ "$(field Section)" = science ] || fail "Section: $(field Section)"
echo "$(field Maintainer)" | grep -q '^[^<]* <[^>]*@[^>]*>$' || fail "Maintainer: $(field Maintainer)"
[ -n "$(field Description)" ] || fail "no Description"
# Depends comes from dpkg-shlibdeps: the libraries the program links, with versions.
deps=$(field Depends)
libs="libc6 libstdc++6 libqt6core6 libqt6gui6 libqt6svg6 libyaml-cpp0.7 libassimp5 libgif7"
[ "$WITH_GUI" = ON ] && libs="$libs libqt6widgets6 libqt6opengl6 libqt6charts6"
for lib in $libs; do
  echo "$deps" | grep -q "\(^\|, \)$lib\( (>= [^)]*)\)\?\(,\|$\)" || fail "Depends lacks $lib: $deps"
done
echo "   Depends: $deps"

R=$T/root
dpkg-deb -x "$DEB" "$R"
desktop=$R/usr/share/applications/$APP_ID.desktop
meta=$R/usr/share/metainfo/$APP_ID.metainfo.xml
icon=$R/usr/share/icons/hicolor/scalable/apps/$APP_ID.svg
for f in "$R/usr/bin/dualarm-lab" "$desktop" "$meta" "$icon" "$R/usr/share/man/man1/dualarm-lab.1.gz" \
         "$R/usr/share/dualarm-lab/scenes/sandbox.json" "$R/usr/share/dualarm-lab/docs/scene_schema.md"; do
  [ -f "$f" ] || fail "the package lacks ${f#"$R"}"
done
file -b "$R/usr/bin/dualarm-lab" | grep -q "ELF.*, stripped" || fail "usr/bin/dualarm-lab: $(file -b "$R/usr/bin/dualarm-lab")"
grep -q "<svg" "$icon" || fail "$icon is not an SVG"

step "desktop-file-validate, appstreamcli validate"
# Any report fails, hints too: a menu entry should be clean.
v=$(desktop-file-validate "$desktop" 2>&1) || fail "desktop-file-validate: $v"
[ -z "$v" ] || fail "desktop-file-validate: $v"
appstreamcli validate --no-net "$meta" >"$T/as.log" 2>&1 || { cat "$T/as.log"; fail "appstreamcli validate"; }
# The three name each other: the menu entry runs the shipped program with the shipped icon,
# and the metainfo launches that entry.
grep -qx "Exec=dualarm-lab %f" "$desktop" || fail "Exec= of $desktop"
grep -qx "Icon=$APP_ID" "$desktop" || fail "Icon= of $desktop"
grep -q "<launchable type=\"desktop-id\">$APP_ID.desktop</launchable>" "$meta" || fail "launchable of $meta"
grep -q "<id>$APP_ID</id>" "$meta" || fail "id of $meta"

step "the packaged program finds the packaged data"
out=$(nodisplay "$R/usr/bin/dualarm-lab" --version) || fail "packaged --version exited $?"
echo "$out" | grep -qx "scenes: *$R/usr/share/dualarm-lab/scenes" || fail "packaged --version: $out"
echo "install test passed"
