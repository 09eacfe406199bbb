#!/usr/bin/env bash
# Installs the already-built lindelta into a scratch prefix, then builds and
# runs a consumer project against it (find_package) and against the source
# tree (add_subdirectory).
set -euo pipefail
build=$1 source=$2 work=$3
# Runs a built consumer: its exit status and its output both decide (ctest sees this script's status).
run_consumer() {
  local out rc=0
  out=$("$1") || rc=$?
  echo "$out"
  [ "$rc" -eq 0 ] || { echo "FAIL: $1 exited with status $rc"; exit 1; }
  grep -Eq '^tau = [-0-9.]+ [-0-9.]+ [-0-9.]+$' <<<"$out" || { echo "FAIL: $1 printed no torque line"; exit 1; }
}
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# Our warning flags are for our own targets: the package must not carry them.
if grep -q lindelta_warnings "$work"/prefix/lib*/cmake/lindelta/*.cmake; then
  echo "lindelta_warnings is exported by the installed package"; exit 1
fi
cmake -S "$source/tests/consumer/project" -B "$work/installed" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/installed" >/dev/null
run_consumer "$work/installed/consumer"
# The subdirectory build uses the Ruckig this build already found (no second pip install).
ruckig=$(sed -n 's/^LINDELTA_RUCKIG_PREFIX:PATH=//p' "$build/CMakeCache.txt")
[ -n "$ruckig" ] || ruckig=$(ls -d "$build"/ruckig-venv/lib/python3*/site-packages 2>/dev/null | head -n 1)
cmake -S "$source/tests/consumer/project" -B "$work/subdir" -G Ninja -DLINDELTA_SOURCE="$source" \
  -DLINDELTA_BUILD_TESTS=OFF -DLINDELTA_BUILD_BENCH=OFF -DLINDELTA_BUILD_APPS=OFF \
  -DLINDELTA_RUCKIG_PREFIX="$ruckig" -DLINDELTA_AUTO_SETUP=OFF >/dev/null
cmake --build "$work/subdir" --target consumer >/dev/null
run_consumer "$work/subdir/consumer"
