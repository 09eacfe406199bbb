#!/usr/bin/env bash
# The whole test suite: set-up, build, unit + integration tests, the vcan tests
# on a real kernel CAN bus (natively or in a qemu guest), an ASan+UBSan run and
# the fuzz targets. Exit status is non-zero if any stage fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
"$root/tools/setup.sh"
jobs=$(nproc)
status=0

stage() { echo; echo "=== $* ==="; }

stage "build (Release)"
# Pinocchio (pip, cached in build/pinocchio-venv) for the oracle test and the peer
# benchmark; if it cannot be installed those tests report SKIPPED.
pin_prefix=$(tools/pinocchio/setup.sh build) || pin_prefix=""
# Ruckig (pip, build/ruckig-venv) is part of the library; TOPP-RA (pip,
# build/toppra-venv) is required by its comparison test, which fails without it.
ruckig_prefix=$(tools/ruckig/setup.sh build)
toppra_prefix=$(tools/toppra/setup.sh build) || toppra_prefix=""
motion_libs=(-DLINDELTA_RUCKIG_PREFIX="$ruckig_prefix" -DLINDELTA_TOPPRA_PREFIX="$toppra_prefix")
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DLINDELTA_PINOCCHIO_PREFIX="$pin_prefix" "${motion_libs[@]}" >/dev/null
cmake --build build -j"$jobs"

stage "tests (Release, host)"
ctest --test-dir build -LE 'vcan|fuzz' --output-on-failure -j"$jobs" || status=1

if [ -x tools/vcan/run-tests.sh ]; then
  stage "tests on a kernel vcan bus"
  tools/vcan/run-tests.sh build || status=1
fi

stage "build (AddressSanitizer + UndefinedBehaviorSanitizer)"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLINDELTA_SANITIZE=ON \
  -DLINDELTA_BUILD_BENCH=OFF "${motion_libs[@]}" >/dev/null
cmake --build build-asan -j"$jobs"
stage "tests (ASan + UBSan)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -LE 'vcan|fuzz|nosan' --output-on-failure -j"$jobs" || status=1

stage "fuzz targets (libFuzzer, clang)"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DLINDELTA_FUZZ=ON -DLINDELTA_BUILD_TESTS=OFF -DLINDELTA_BUILD_BENCH=OFF -DLINDELTA_BUILD_APPS=OFF \
  "${motion_libs[@]}" >/dev/null
cmake --build build-fuzz -j"$jobs"
ctest --test-dir build-fuzz -L fuzz --output-on-failure || status=1

echo
if [ "$status" -eq 0 ]; then echo "tools/test.sh: all stages passed"; else echo "tools/test.sh: FAILED"; fi
exit "$status"
