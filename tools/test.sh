#!/usr/bin/env bash
# The whole test suite: set-up, build, unit + integration tests, the vcan tests
# on a real kernel CAN bus (natively or in a qemu guest), an ASan+UBSan run and
# the fuzz targets. Exit status is non-zero if any stage fails.
#
# Nothing here can pass by not running: Pinocchio (the oracle) and TOPP-RA
# (and python-canopen) failing to install fail the suite, so does a vcan guest that cannot boot
# (LINDELTA_VCAN_REQUIRE=1), a skipped test in any stage, and any compiler
# warning (-DLINDELTA_WERROR=ON).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
# Each stage's wall time, printed as it ends and summed up at the end (the
# suite's budget is 15 minutes: these say where it goes).
t_suite=$SECONDS t_stage=$SECONDS name_stage="set-up (Debian packages, the PyPI wheels)" times=()
stage_done() {
  times+=("$(printf '%5d s  %s' $((SECONDS - t_stage)) "$name_stage")")
  echo "tools/test.sh: ${times[-1]}"
}
stage() {
  stage_done
  t_stage=$SECONDS name_stage="$*"
  echo; echo "=== $* ==="
}
"$root/tools/setup.sh"
jobs=$(nproc)
status=0
export LINDELTA_VCAN_REQUIRE=1  # no vcan bus and no guest: a failure, not a skip
export LINDELTA_NO_SKIP=1       # tests that could skip (e.g. the tmpfs mount) fail instead
strict=(-DLINDELTA_WERROR=ON)


# Runs a test command, showing its output; fails if it fails or if any test
# in it was skipped (ctest lists those as "(Skipped)").
no_skips() {
  local log rc=0
  log=$(mktemp)
  "$@" 2>&1 | tee "$log" || rc=1
  if grep -q '(Skipped)' "$log"; then
    echo "tools/test.sh: a skipped test is a failure here:"
    grep '(Skipped)' "$log"
    rc=1
  fi
  rm -f "$log"
  return "$rc"
}

# Pinocchio (pip, cached in build/pinocchio-venv) for the oracle test and the peer
# benchmark: required.
pin_prefix=$(tools/pinocchio/setup.sh build) || { echo "tools/test.sh: Pinocchio could not be installed: the oracle test is required"; exit 1; }
# Ruckig (pip, build/ruckig-venv) is part of the library; TOPP-RA (pip,
# build/toppra-venv) is required by its comparison test, which fails without it.
ruckig_prefix=$(tools/ruckig/setup.sh build)
toppra_prefix=$(tools/toppra/setup.sh build) || { echo "tools/test.sh: TOPP-RA could not be installed: its comparison test is required"; exit 1; }
motion_libs=(-DLINDELTA_RUCKIG_PREFIX="$ruckig_prefix" -DLINDELTA_TOPPRA_PREFIX="$toppra_prefix")
# python-canopen (pip, build/canopen-venv): the independent CANopen stack the
# interop tests (vcan stage) check the master and the simulated drive against: required.
canopen_python=$(tools/canopen/setup.sh build) || { echo "tools/test.sh: python-canopen could not be installed: the interop tests are required"; exit 1; }
motion_libs+=(-DLINDELTA_CANOPEN_PYTHON="$canopen_python")
stage "build (Release)"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DLINDELTA_PINOCCHIO_PREFIX="$pin_prefix" "${motion_libs[@]}" "${strict[@]}" >/dev/null
cmake --build build -j"$jobs"

stage "tests (Release, host)"
no_skips ctest --test-dir build -LE 'vcan|fuzz' --output-on-failure -j"$jobs" || status=1

# The vcan guest runs beside the sanitizer build: it has one vCPU (a core of
# its own) and keeps its own clock (qemu -icount), so host load slows it down
# but cannot make its timeouts fire; its output is shown once both are done.
stage "tests on a kernel vcan bus (in the background) and the sanitizer build"
vcan_log=$(mktemp)
no_skips tools/vcan/run-tests.sh build > "$vcan_log" 2>&1 &
vcan_pid=$!

echo "=== build (AddressSanitizer + UndefinedBehaviorSanitizer) ==="
# -O1 -g1, as the sanitizers' own docs advise: half the build time of -O2 -g
# here (7.5 vs 13.5 min on 2 cores), stack traces still with file:line.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DLINDELTA_SANITIZE=ON -DLINDELTA_BUILD_BENCH=OFF "${motion_libs[@]}" "${strict[@]}" >/dev/null
cmake --build build-asan -j"$jobs" || { echo "tools/test.sh: the sanitizer build failed"; wait "$vcan_pid"; cat "$vcan_log"; exit 1; }
stage "tests on a kernel vcan bus (the rest of it, then its output)"
wait "$vcan_pid" || status=1
cat "$vcan_log"
rm -f "$vcan_log"

stage "tests (ASan + UBSan)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  no_skips ctest --test-dir build-asan -LE 'vcan|fuzz|nosan' --output-on-failure -j"$jobs" || status=1

stage "fuzz targets (libFuzzer, clang)"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DLINDELTA_FUZZ=ON -DLINDELTA_BUILD_TESTS=OFF -DLINDELTA_BUILD_BENCH=OFF -DLINDELTA_BUILD_APPS=OFF \
  "${motion_libs[@]}" >/dev/null
cmake --build build-fuzz -j"$jobs" --target lindelta_fuzzers
no_skips ctest --test-dir build-fuzz -L fuzz --output-on-failure --no-tests=error -j"$jobs" || status=1

stage_done
echo
echo "tools/test.sh: stage times (wall)"
printf '  %s\n' "${times[@]}"
printf '  %5d s  in all\n' $((SECONDS - t_suite))
if [ "$status" -eq 0 ]; then echo "tools/test.sh: all stages passed"; else echo "tools/test.sh: FAILED"; fi
exit "$status"
