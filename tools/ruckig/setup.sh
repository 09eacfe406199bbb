#!/usr/bin/env bash
# Installs Ruckig (Community version, MIT) from PyPI into a virtual environment
# under a build folder: the wheel carries the C++ headers, libruckig.a and a
# CMake config. lindelta's trajectory layer builds its jerk-limited profiles
# with it (CMakeLists.txt runs this script itself when no prefix is given).
#
#   tools/ruckig/setup.sh BUILD_DIR
#
# On success prints the install prefix (for -DLINDELTA_RUCKIG_PREFIX; note the
# wheel's lib64/) as the only line on stdout and exits 0; quick when already
# installed. On failure explains why on stderr, prints nothing on stdout and
# exits 1 (lindelta then cannot be configured).
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../pypi-venv.sh"
version=0.19.4
build=${1:?usage: tools/ruckig/setup.sh BUILD_DIR}
mkdir -p "$build" || exit 1
venv=$(cd "$build" && pwd)/ruckig-venv
stamp=$venv/.lindelta-ruckig-$version

prefix() {
  local p
  for p in "$venv"/lib/python3*/site-packages; do
    [ -f "$p/lib64/cmake/ruckig/ruckig-config.cmake" ] && [ -f "$p/lib64/libruckig.a" ] && { echo "$p"; return 0; }
  done
  return 1
}

if [ -f "$stamp" ] && p=$(prefix); then echo "$p"; exit 0; fi

pypi_install ruckig "$venv" "ruckig==$version" || exit 1
if ! p=$(prefix); then
  echo "ruckig setup: ruckig installed but no lib64/cmake/ruckig found in $venv" >&2
  exit 1
fi
touch "$stamp"
echo "$p"
