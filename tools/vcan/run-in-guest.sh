#!/usr/bin/env bash
# run-in-guest.sh [--rw DIR]... [--run-dir DIR] [--timeout SECONDS] [--guest KERNEL INITRD]
#                 -- COMMAND [ARGS...]
# Runs COMMAND on this machine's own files, but under a Debian kernel in a
# qemu (TCG) guest that has a real vcan0 up: the host root is exported
# read-only over 9p and the command runs in `chroot` there, with a fresh /tmp,
# /run, /dev, /proc and /sys. Each --rw DIR is exported writable at its own
# path (e.g. the build folder, so ctest can write its logs). The command's
# output is shown live and kept in RUN_DIR/output.log; the exit status is the
# command's own (qemu's status does not carry it, the guest writes it to
# RUN_DIR/status). Guest time follows the guest's instruction count
# (-icount), so host load cannot make timeouts fire. Environment inside:
# PATH, LANG, LC_ALL, TZ and any GTEST_*, CTEST_*, LINDELTA_*, ASAN_OPTIONS,
# UBSAN_OPTIONS of the caller.
#
# Exit status: the command's; 3 = no guest can be had here (reason on
# stderr); 4 = the guest failed or timed out (default timeout 900 s,
# LINDELTA_VCAN_TIMEOUT). The kernel and initramfs are cached in
# LINDELTA_VCAN_CACHE (default ~/.cache/lindelta-vcan).
# Timing inside TCG is meaningless: only run things that test protocol
# behaviour, with lenient timeouts.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

rw_dirs=(); run_dir=""; timeout_s=${LINDELTA_VCAN_TIMEOUT:-900}; vmlinuz=""; initrd=""
while [ $# -gt 0 ]; do
  case $1 in
    --rw) rw_dirs+=("$(cd "$2" && pwd)"); shift 2 ;;
    --run-dir) run_dir=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --guest) vmlinuz=$2; initrd=$3; shift 3 ;;  # kernel + initramfs from build-guest.sh
    --) shift; break ;;
    *) echo "run-in-guest.sh: unknown option $1 (the command comes after --)" >&2; exit 2 ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: run-in-guest.sh [--rw DIR]... [--run-dir DIR] [--timeout S] -- COMMAND [ARGS...]" >&2; exit 2; }

qemu=${LINDELTA_VCAN_QEMU:-qemu-system-x86_64}
command -v "$qemu" >/dev/null || { echo "no $qemu (install the qemu-system-x86 package)" >&2; exit 3; }
[ "$(uname -m)" = x86_64 ] || { echo "the guest is an amd64 Debian kernel; this host is $(uname -m)" >&2; exit 3; }
cache=${LINDELTA_VCAN_CACHE:-${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/lindelta-vcan}

if [ -z "$vmlinuz" ]; then
  set +e
  guest=$("$here/build-guest.sh" "$cache")
  rc=$?
  set -e
  if [ $rc -ne 0 ]; then
    [ $rc -eq 3 ] && exit 3
    echo "run-in-guest.sh: preparing the guest failed (build-guest.sh exit $rc)" >&2; exit 4
  fi
  vmlinuz=$(sed -n 1p <<<"$guest"); initrd=$(sed -n 2p <<<"$guest")
fi

own_run_dir=0
if [ -z "$run_dir" ]; then run_dir=$(mktemp -d "${TMPDIR:-/tmp}/lindelta-vcan.XXXXXX"); own_run_dir=1; fi
mkdir -p "$run_dir"; run_dir=$(cd "$run_dir" && pwd)
rm -f "$run_dir"/{status,output.log,console.log,guest-error,mounts,cmd.sh}
cleanup() { [ $own_run_dir -eq 1 ] && rm -rf "$run_dir"; return 0; }
trap cleanup EXIT

# The command, as a bash script for the host's own bash inside the chroot.
{
  echo '#!/bin/bash'
  echo 'export HOME=/tmp TERM=dumb'
  printf 'export PATH=%q\n' "${PATH:-/usr/local/bin:/usr/bin:/bin:/usr/sbin:/sbin}"
  for v in $(compgen -e); do
    case $v in
      LANG|LC_ALL|TZ|GTEST_*|CTEST_*|LINDELTA_*|ASAN_OPTIONS|UBSAN_OPTIONS) printf 'export %s=%q\n' "$v" "${!v}" ;;
    esac
  done
  printf 'cd %q 2>/dev/null || cd /\n' "$PWD"
  # The guest starts as root; run as the caller, as a native run would.
  if [ "$(id -u)" -ne 0 ]; then
    printf 'exec setpriv --reuid=%d --regid=%d --clear-groups --' "$(id -u)" "$(id -g)"
  else
    printf 'exec'
  fi
  printf ' %q' "$@"; printf '\n'
} > "$run_dir/cmd.sh"

# One vCPU by default: on a 2-core host multi-threaded TCG with -smp 2 ran the
# smoke tests about twice as slowly (LINDELTA_VCAN_SMP=2 to try it anyway).
smp=${LINDELTA_VCAN_SMP:-1}
# -cpu max: the host's binaries may use instructions the default qemu64 lacks.
qemu_args=(-accel tcg -cpu max -smp "$smp" -m "${LINDELTA_VCAN_MEM:-2048}"
  -kernel "$vmlinuz" -initrd "$initrd"
  -append "console=ttyS0 quiet loglevel=3 panic=-1"
  -display none -serial stdio -monitor none -no-reboot -net none
  -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap
  -virtfs "local,path=$run_dir,mount_tag=run,security_model=none,multidevs=remap")
# Guest time from the instruction count (-icount), not the host clock: a
# loaded host then slows the guest down without making its timeouts fire.
# Each guest instruction counts 1 ns (shift=0): a busy loop here saw 8.7 s of
# guest time for ~50 s of host time. Idle time still passes in real time
# (sleep=on), so a wait on 9p I/O never jumps the clock to a timeout.
# Measured here (load 6-7 on 2 cores, the vcan tests 3x each per boot): 1
# boot in 3 had failures without it, 0 in 9 with it; it costs ~25% more host
# time on busy work. LINDELTA_VCAN_ICOUNT=off turns it off. With -smp 2 it
# hung the boot here (no console output in 10 min): off for more than 1 vCPU.
if [ "$smp" -gt 1 ]; then icount=off; else icount=${LINDELTA_VCAN_ICOUNT:-shift=0,sleep=on}; fi
[ "$icount" = off ] || qemu_args+=(-icount "$icount" -rtc clock=vm)
i=0
for d in "${rw_dirs[@]}"; do
  qemu_args+=(-virtfs "local,path=$d,mount_tag=rw$i,security_model=none,multidevs=remap")
  echo "rw$i $d" >> "$run_dir/mounts"
  i=$((i + 1))
done

echo "run-in-guest: booting $(basename "$(dirname "$vmlinuz")") under qemu TCG (timeout ${timeout_s}s)" >&2
start=$(date +%s)
set +e
# The console (serial) is shown live without its CRs and kept in console.log
# (sed -u: unbuffered, so progress shows as it happens).
# --foreground keeps qemu in our process group, so killing this script (or
# the group: CI cancel, Ctrl-C) takes the guest with it.
timeout --foreground -k 10 "$timeout_s" "$qemu" "${qemu_args[@]}" < /dev/null 2>"$run_dir/qemu.stderr" |
  sed -u 's/\r//g' | tee "$run_dir/console.log"
qemu_rc=${PIPESTATUS[0]}
set -e
echo "run-in-guest: guest finished after $(( $(date +%s) - start ))s" >&2

if [ -s "$run_dir/status" ]; then
  status=$(tr -dc '0-9' < "$run_dir/status")
  [ -n "$status" ] && exit "$status"
fi
# No status file: say why as precisely as possible.
if [ "$qemu_rc" -eq 124 ] || [ "$qemu_rc" -eq 137 ]; then
  echo "run-in-guest.sh: ERROR: the guest run was killed after the ${timeout_s}s timeout (LINDELTA_VCAN_TIMEOUT)" >&2
elif [ -s "$run_dir/guest-error" ]; then
  echo "run-in-guest.sh: ERROR: $(cat "$run_dir/guest-error")" >&2
elif grep -q 'LINDELTA-GUEST-ERROR' "$run_dir/console.log"; then
  echo "run-in-guest.sh: ERROR: $(grep 'LINDELTA-GUEST-ERROR' "$run_dir/console.log" | tail -1)" >&2
elif grep -q 'LINDELTA-GUEST-STATUS: [0-9]' "$run_dir/console.log"; then
  exit "$(sed -n 's/.*LINDELTA-GUEST-STATUS: \([0-9]*\).*/\1/p' "$run_dir/console.log" | tail -1)"
else
  echo "run-in-guest.sh: ERROR: the guest ended (qemu exit $qemu_rc) without reporting the command's status" >&2
  [ -s "$run_dir/qemu.stderr" ] && sed 's/^/  qemu: /' "$run_dir/qemu.stderr" >&2
fi
exit 4
