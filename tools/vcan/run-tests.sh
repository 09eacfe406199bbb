#!/usr/bin/env bash
# run-tests.sh BUILD_DIR [CTEST_ARGS...]
# Runs the tests labelled `vcan` (they need a real kernel CAN bus, vcan0):
#   ctest --test-dir BUILD_DIR -L vcan --output-on-failure [CTEST_ARGS...]
# - natively when this machine has vcan0 or can create it (modprobe vcan;
#   ip link add dev vcan0 type vcan; needs root or password-less sudo);
# - otherwise inside a Debian kernel booted under qemu (TCG) on this machine's
#   own files (tools/vcan/run-in-guest.sh), with BUILD_DIR writable there;
# - only if neither is possible: a loud "VCAN TESTS SKIPPED" and exit 0
#   (LINDELTA_VCAN_REQUIRE=1 makes that a failure).
# Exit status = ctest's. LINDELTA_VCAN_MODE=auto|native|vm forces a way;
# LINDELTA_VCAN_TEST_TIMEOUT (default 120 s) is ctest's per-test timeout.
# The guest's kernel and initramfs are cached in LINDELTA_VCAN_CACHE
# (default ~/.cache/lindelta-vcan); the guest's output is kept in
# BUILD_DIR/vcan-vm/output.log.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
[ $# -ge 1 ] || { echo "usage: tools/vcan/run-tests.sh BUILD_DIR [ctest args...]" >&2; exit 2; }
build=$1; shift
[ -f "$build/CTestTestfile.cmake" ] || { echo "run-tests.sh: $build is not a configured build folder with tests (no CTestTestfile.cmake)" >&2; exit 2; }
build=$(cd "$build" && pwd)
mode=${LINDELTA_VCAN_MODE:-auto}
# A hung test fails alone after --timeout (seconds of the guest's clock; a
# test's own TIMEOUT property wins) instead of the whole guest being killed
# at LINDELTA_VCAN_TIMEOUT with no summary.
ctest_cmd=(ctest --test-dir "$build" -L vcan --output-on-failure --no-tests=error
           --timeout "${LINDELTA_VCAN_TEST_TIMEOUT:-120}" "$@")

skip() {
  {
    echo
    echo "######################################################################"
    echo "#  VCAN TESTS SKIPPED: $1"
    echo "#  The tests labelled 'vcan' (real kernel CAN bus) did NOT run."
    echo "#  Neither a native vcan0 nor the qemu guest is available here."
    echo "#  See README, 'Tests on a real CAN bus'."
    echo "######################################################################"
    echo
  } >&2
  [ "${LINDELTA_VCAN_REQUIRE:-0}" = 1 ] && { echo "run-tests.sh: LINDELTA_VCAN_REQUIRE=1: failing" >&2; exit 1; }
  exit 0
}

# Nothing to run is an error, found here in a second rather than after a boot.
n=$(ctest --test-dir "$build" -L vcan -N "$@" 2>/dev/null | sed -n 's/^Total Tests: //p')
if [ -z "$n" ] || [ "$n" -eq 0 ]; then
  echo "run-tests.sh: no tests labelled vcan in $build (are the vcan test targets built?)" >&2
  exit 1
fi
echo "run-tests.sh: $n vcan test(s) in $build" >&2

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"
  elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then sudo -n "$@"
  else return 1; fi
}

# True when vcan0 is (now) there and up on this machine's own kernel.
native_vcan0() {
  command -v ip >/dev/null || return 1
  if [ ! -e /sys/class/net/vcan0 ]; then
    command -v modprobe >/dev/null && as_root modprobe vcan 2>/dev/null
    as_root ip link add dev vcan0 type vcan 2>/dev/null || return 1
  fi
  ip link show vcan0 2>/dev/null | grep -q '[<,]UP[,>]' || as_root ip link set up vcan0 2>/dev/null || return 1
  ip link show vcan0 2>/dev/null | grep -q '[<,]UP[,>]'
}

if [ "$mode" != vm ] && native_vcan0; then
  echo "run-tests.sh: vcan0 is up on this machine: running natively" >&2
  exec "${ctest_cmd[@]}"
fi
[ "$mode" = native ] && { echo "run-tests.sh: LINDELTA_VCAN_MODE=native but vcan0 cannot be created here" >&2; exit 1; }

echo "run-tests.sh: this kernel has no vcan0 (and cannot create one): running the tests in a qemu guest" >&2
command -v "${LINDELTA_VCAN_QEMU:-qemu-system-x86_64}" >/dev/null ||
  skip "no qemu-system-x86_64 (install qemu-system-x86; tools/setup.sh does)"
[ "$(uname -m)" = x86_64 ] || skip "no vcan0 and the qemu guest needs an x86_64 host (this is $(uname -m))"
cache=${LINDELTA_VCAN_CACHE:-${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/lindelta-vcan}
mkdir -p "$build/vcan-vm"
set +e
"$here/build-guest.sh" "$cache" > "$build/vcan-vm/guest" 2> "$build/vcan-vm/guest.log"
rc=$?
set -e
cat "$build/vcan-vm/guest.log" >&2
[ $rc -eq 3 ] && skip "$(tail -1 "$build/vcan-vm/guest.log")"
[ $rc -eq 0 ] || { echo "run-tests.sh: preparing the qemu guest failed (exit $rc)" >&2; exit 1; }

# One guest per build folder at a time: ctest's own files there are shared.
exec 9> "$build/vcan-vm/lock"
flock 9
set +e
mapfile -t guest < "$build/vcan-vm/guest"
# The guest gives the chroot fresh /tmp and /run: a source tree there (a CI
# clone, say) would vanish, and the tests read their scripts and config from it.
exports=()
source_dir=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build/CMakeCache.txt" 2>/dev/null)
case "$source_dir" in
  /tmp/*|/run/*) exports+=(--rw "$source_dir") ;;
esac
exports+=(--rw "$build")
"$here/run-in-guest.sh" --guest "${guest[0]}" "${guest[1]}" "${exports[@]}" --run-dir "$build/vcan-vm/run" \
  -- "${ctest_cmd[@]}"
rc=$?
set -e
cp "$build/vcan-vm/run/output.log" "$build/vcan-vm/output.log" 2>/dev/null || true
if [ $rc -eq 0 ]; then
  echo "run-tests.sh: vcan tests passed (in the qemu guest; log: $build/vcan-vm/output.log)" >&2
else
  echo "run-tests.sh: vcan tests FAILED (exit $rc, in the qemu guest; log: $build/vcan-vm/output.log)" >&2
fi
exit $rc
