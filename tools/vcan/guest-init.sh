#!/bin/sh
# /init of the lindelta vcan guest (busybox sh, runs as PID 1 in the initramfs).
# Loads the modules listed in /modules.load, mounts the host's root read-only
# (9p tag "hostroot") at /mnt, the run folder (tag "run") at /run-dir and every
# writable export listed in /run-dir/mounts ("TAG ABSOLUTE_PATH" lines) at the
# same path under /mnt, creates vcan0, then runs /run-dir/cmd.sh with the host's
# own bash inside `chroot /mnt`. Its exit status goes to /run-dir/status and to
# the console; the guest then powers off. Nothing here may exit: PID 1 exiting
# is a kernel panic, which hides the reason.
PATH=/bin
export PATH

fail() {
  echo "LINDELTA-GUEST-ERROR: $*"
  [ -d /run-dir/. ] && echo "guest set-up failed: $*" > /run-dir/guest-error 2>/dev/null
  sync
  poweroff -f
  sleep 60
}

p9="trans=virtio,version=9p2000.L,msize=262144"

mount -t proc proc /proc || fail "mount /proc"
mount -t sysfs sys /sys || fail "mount /sys"
mount -t devtmpfs dev /dev || fail "mount /dev"

while read -r mod; do
  [ -n "$mod" ] || continue
  insmod "/lib/modules/$mod" || fail "insmod $mod"
done < /modules.load

mkdir -p /mnt /run-dir
mount -t 9p -o "$p9,ro,cache=loose" hostroot /mnt || fail "mount the host root (9p tag hostroot)"
mount -t 9p -o "$p9,cache=none" run /run-dir || fail "mount the run folder (9p tag run)"
rm -f /run-dir/status /run-dir/guest-error

# A fresh system view inside the chroot; the host's own /proc, /tmp... are not wanted.
mount -t proc proc /mnt/proc || fail "mount /mnt/proc"
mount -t sysfs sys /mnt/sys || fail "mount /mnt/sys"
mount -t devtmpfs dev /mnt/dev || fail "mount /mnt/dev"
mkdir -p /mnt/dev/pts /mnt/dev/shm
mount -t devpts devpts /mnt/dev/pts || fail "mount /mnt/dev/pts"
mount -t tmpfs shm /mnt/dev/shm || fail "mount /mnt/dev/shm"
mount -t tmpfs tmp /mnt/tmp -o mode=1777 || fail "mount /mnt/tmp"
mount -t tmpfs run /mnt/run -o mode=755 || fail "mount /mnt/run"

# Writable exports (the build folder) at their host paths; mkdir only helps for
# paths under the fresh tmpfs folders, elsewhere the folder exists already.
if [ -f /run-dir/mounts ]; then
  while read -r tag path; do
    [ -n "$tag" ] || continue
    mkdir -p "/mnt$path" 2>/dev/null
    mount -t 9p -o "$p9,cache=mmap" "$tag" "/mnt$path" || fail "mount writable export $tag at $path"
  done < /run-dir/mounts
fi

hostname lindelta-vcan
ip link set lo up || fail "ip link set lo up"
ip link add dev vcan0 type vcan || fail "ip link add dev vcan0 type vcan"
ip link set up vcan0 || fail "ip link set up vcan0"

[ -f /run-dir/cmd.sh ] || fail "no cmd.sh in the run folder"
mkdir -p /mnt/tmp/.lindelta-vcan
cp /run-dir/cmd.sh /mnt/tmp/.lindelta-vcan/cmd.sh || fail "copy cmd.sh"
[ -x /mnt/bin/bash ] || fail "the host root has no /bin/bash"

echo "LINDELTA-GUEST-READY: vcan0 is up, running the command"
# The status file is written inside the subshell, so the pipe into tee does not hide it.
( chroot /mnt /bin/bash /tmp/.lindelta-vcan/cmd.sh < /dev/null
  echo $? > /run-dir/status ) 2>&1 | tee /run-dir/output.log
echo "LINDELTA-GUEST-STATUS: $(cat /run-dir/status 2>/dev/null || echo none)"

sync
if [ -f /run-dir/mounts ]; then
  while read -r tag path; do
    [ -n "$tag" ] && umount "/mnt$path" 2>/dev/null
  done < /run-dir/mounts
fi
umount /run-dir 2>/dev/null
poweroff -f
sleep 60
