#!/usr/bin/env bash
# Installs TOPP-RA's C++ library from PyPI (cmeel-toppra) into a virtual
# environment under a build folder: the independent time-optimal scaling the
# tests compare lindelta's with, and the peer in the motion benchmark. lindelta
# itself never links it.
#
#   tools/toppra/setup.sh BUILD_DIR
#
# The wheel's library is built with none of its optional back-ends (Pinocchio,
# qpOASES, GLPK; it uses its own Seidel LP solver) and needs only libstdc++,
# so its Python dependencies (pin, cmeel-boost, ...) are not installed.
# On success prints the cmeel prefix (for -DLINDELTA_TOPPRA_PREFIX) as the only
# line on stdout and exits 0; quick when already installed. On failure explains
# why on stderr, prints nothing on stdout and exits 1 (the TOPP-RA tests then fail).
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../pypi-venv.sh"
version=0.6.8
build=${1:?usage: tools/toppra/setup.sh BUILD_DIR}
mkdir -p "$build" || exit 1
venv=$(cd "$build" && pwd)/toppra-venv
stamp=$venv/.lindelta-toppra-$version

prefix() {
  local p
  for p in "$venv"/lib/python3*/site-packages/cmeel.prefix; do
    [ -f "$p/lib/cmake/toppra/toppraConfig.cmake" ] && [ -f "$p/lib/libtoppra.so" ] && { echo "$p"; return 0; }
  done
  return 1
}

if [ -f "$stamp" ] && p=$(prefix); then echo "$p"; exit 0; fi

pypi_install toppra "$venv" --no-deps "cmeel-toppra==$version" || exit 1
if ! p=$(prefix); then
  echo "toppra setup: cmeel-toppra installed but no cmeel.prefix/lib/cmake/toppra found in $venv" >&2
  exit 1
fi
touch "$stamp"
echo "$p"
