#!/usr/bin/env bash
# tools/build.sh [BUILD_DIR] [cmake args...]: set up, configure and build.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
build=${1:-$root/build}; shift || true
# Ruckig (the library's jerk-limited profiles) and TOPP-RA (the tests' peer)
# from PyPI into the build folder; a TOPP-RA that cannot be installed fails its test.
ruckig_prefix=$("$root/tools/ruckig/setup.sh" "$build")
toppra_prefix=$("$root/tools/toppra/setup.sh" "$build") || toppra_prefix=""
# Pinocchio (the oracle, the peer benchmark and sim.engine: pinocchio) likewise.
pin_prefix=$("$root/tools/pinocchio/setup.sh" "$build") || pin_prefix=""
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DLINDELTA_RUCKIG_PREFIX="$ruckig_prefix" -DLINDELTA_TOPPRA_PREFIX="$toppra_prefix" \
  -DLINDELTA_PINOCCHIO_PREFIX="$pin_prefix" "$@" >/dev/null
cmake --build "$build" -j"$(nproc)"
