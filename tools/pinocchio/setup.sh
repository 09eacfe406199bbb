#!/usr/bin/env bash
# Installs Pinocchio's C++ library from PyPI (pin==4.1.0 pulls libpinocchio,
# coal, eigenpy, cmeel-boost) into a virtual environment under a build folder,
# for the oracle test, the peer benchmark and sim.engine: pinocchio (the library
# lindelta_sim_pinocchio, linked by the programs; the layers never link it).
#
#   tools/pinocchio/setup.sh BUILD_DIR
#
# On success prints the cmeel prefix (pass it as -DCMAKE_PREFIX_PATH) as the only
# line on stdout and exits 0; quick when already installed. On failure explains
# why on stderr, prints nothing on stdout and exits 1 (the oracle test then skips).
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../pypi-venv.sh"
version=4.1.0
build=${1:?usage: tools/pinocchio/setup.sh BUILD_DIR}
mkdir -p "$build" || exit 1
venv=$(cd "$build" && pwd)/pinocchio-venv
stamp=$venv/.lindelta-pin-$version

prefix() {
  "$venv/bin/python" - <<'PY'
import glob, os, sys, sysconfig
for root in {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}:
    p = os.path.join(root, "cmeel.prefix")
    if glob.glob(os.path.join(p, "lib", "cmake", "pinocchio", "pinocchioConfig.cmake")):
        print(p)
        sys.exit(0)
sys.exit(1)
PY
}

if [ -f "$stamp" ] && p=$(prefix); then echo "$p"; exit 0; fi

pypi_install pinocchio "$venv" "pin==$version" || exit 1
if ! p=$(prefix); then
  echo "pinocchio setup: pin installed but no cmeel.prefix/lib/cmake/pinocchio found in $venv" >&2
  exit 1
fi
touch "$stamp"
echo "$p"
