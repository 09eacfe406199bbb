#!/usr/bin/env bash
# Installs python-canopen and python-can from PyPI into a virtual environment
# under a build folder: the independent CANopen implementation the interop
# tests (tests/interop/) check lindelta's master and simulated drive against.
# lindelta itself never uses it.
#
#   tools/canopen/setup.sh BUILD_DIR
#
# Every package is pinned (their own dependencies too), so two machines test
# against the same code. On success prints the venv's python (for
# -DLINDELTA_CANOPEN_PYTHON) as the only line on stdout and exits 0; quick when
# already installed. On failure explains why on stderr, prints nothing on
# stdout and exits 1 (the interop tests then fail: tools/test.sh stops).
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../pypi-venv.sh"
packages=(canopen==2.4.1 python-can==4.6.1 wrapt==1.17.3 packaging==26.4 typing_extensions==4.16.0)
build=${1:?usage: tools/canopen/setup.sh BUILD_DIR}
mkdir -p "$build" || exit 1
venv=$(cd "$build" && pwd)/canopen-venv
stamp=$venv/.lindelta-canopen-$(printf '%s ' "${packages[@]}" | sha256sum | cut -c1-12)
python=$venv/bin/python

works() { "$python" -c 'import canopen, can' 2>/dev/null; }

if [ -f "$stamp" ] && works; then echo "$python"; exit 0; fi

pypi_install canopen "$venv" "${packages[@]}" || exit 1
if ! works; then
  echo "canopen setup: installed, but '$python -c \"import canopen, can\"' fails" >&2
  exit 1
fi
rm -f "$venv"/.lindelta-canopen-*
touch "$stamp"
echo "$python"
