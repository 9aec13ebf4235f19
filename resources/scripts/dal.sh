#!/bin/sh
# DualArmLab set-up: installs what is missing (apt-get), builds, then opens the GUI or
# runs every test, or builds the Debian package.
# Usage:  sh resources/scripts/dal.sh gui [SCENE]  |  sh resources/scripts/dal.sh test  |  sh resources/scripts/dal.sh package
# Environment: DAL_SKIP_ASAN=1 / DAL_SKIP_FUZZ=1 skip those stages of `test`;
# DAL_FUZZ_SECONDS (default 60) per fuzz target.
set -eu
cd "$(dirname "$0")/../.."

PACKAGES="build-essential cmake ninja-build pkg-config \
  qt6-base-dev qt6-base-dev-tools qt6-qpa-plugins libqt6opengl6-dev libqt6openglwidgets6 \
  qt6-charts-dev qt6-svg-dev libgl-dev libgl1-mesa-dri libglx-mesa0 fonts-dejavu-core \
  libeigen3-dev libbox2d-dev nlohmann-json3-dev libyaml-cpp-dev liborocos-kdl-dev \
  liburdfdom-dev libkdl-parser-dev libassimp-dev zlib1g-dev libgif-dev \
  libbenchmark-dev xvfb xauth clang-14 libfuzzer-14-dev libclang-rt-14-dev \
  dpkg-dev file desktop-file-utils appstream man-db"

install_missing() {
  missing=""
  for p in $PACKAGES; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
  done
  [ -z "$missing" ] && return 0
  echo "Installing:$missing"
  if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends $missing
}

build_release() {
  cmake --preset release
  cmake --build --preset release -j "$(nproc)"
}

case "${1:-}" in
  gui)
    install_missing
    build_release
    shift
    exec ./build/release/app/dualarm-lab "$@"
    ;;
  test)
    install_missing
    build_release
    ctest --preset release
    # Root reads any file, so the unreadable-file cases skip above; run them as nobody when
    # that user can reach the tree by its absolute paths, as the tests do (not, say, under
    # a private /root), with a temporary directory of its own.
    if [ "$(id -u)" -eq 0 ] && command -v runuser >/dev/null && id nobody >/dev/null 2>&1 &&
       runuser -u nobody -- test -r "$PWD/tests/data/scene_good.json" &&
       runuser -u nobody -- test -x "$PWD/build/release/tests/core_test_bad_input"; then
      runuser -u nobody -- env TMPDIR=/tmp "$PWD/build/release/tests/core_test_bad_input" \
        catalogue:scene_no_permission catalogue:robot_no_permission catalogue:traj_no_permission
      runuser -u nobody -- env TMPDIR=/tmp "$PWD/build/release/tests/core_test_scene_io" unreadableFile
    fi
    if [ "${DAL_SKIP_ASAN:-0}" != 1 ]; then
      # One clang build serves both: the unit and scene tests under AddressSanitizer +
      # UndefinedBehaviorSanitizer, and the libFuzzer targets of the file importers.
      cmake --preset asan
      cmake --build --preset asan -j "$(nproc)"
      ctest --preset asan
      if [ "${DAL_SKIP_FUZZ:-0}" != 1 ]; then
        DAL_FUZZ_GUI=OFF bash tests/fuzz/run_fuzz.sh "${DAL_FUZZ_SECONDS:-60}" build/asan
      fi
    fi
    echo "All tests passed."
    ;;
  package)
    # cpack -G DEB: Depends from dpkg-shlibdeps (dpkg-dev, file); cmake/Install.cmake.
    install_missing
    cmake --preset release
    cmake --build --preset release -j "$(nproc)" --target dualarm-lab dal_man
    (cd build/release && cpack -G DEB)
    ls -l build/release/dualarm-lab_*.deb
    ;;
  *)
    echo "usage: sh resources/scripts/dal.sh gui [SCENE] | test | package" >&2
    exit 2
    ;;
esac
