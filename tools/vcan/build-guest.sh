#!/usr/bin/env bash
# build-guest.sh CACHE_DIR
# Prepares what the vcan guest boots: the Debian kernel (vmlinuz, and its
# uncompressed vmlinux, which qemu boots faster) and an
# initramfs holding busybox-static, the virtio/9p/CAN modules and
# guest-init.sh as /init. Everything is cached in CACHE_DIR, so a second call
# only checks and prints. On success prints two lines: the kernel path and the
# initramfs path.
# Exit status: 0 ok; 3 = this machine cannot provide a guest (no kernel package
# to be had, busybox-static missing...), reason on stderr; anything else = a bug.
#
# Kernel choice: the version `apt-cache depends linux-image-amd64` names (the
# package lists are fetched first if empty). LINDELTA_VCAN_KERNEL_DEB=/path.deb
# uses a given linux-image .deb instead. If apt cannot name or fetch one, the
# newest kernel already in the cache is used.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cache=${1:?usage: build-guest.sh CACHE_DIR}
mkdir -p "$cache"
cache=$(cd "$cache" && pwd)

say() { echo "vcan-guest: $*" >&2; }
cannot() { echo "$*" >&2; exit 3; }

# Modules the guest needs beyond the built-in kernel; their dependencies are
# resolved from each .ko's own modinfo "depends=" field.
wanted_modules=(virtio_pci 9pnet_virtio 9p can_raw vcan)
# Bumped when what an unpacked kernel folder holds changes: older ones are redone.
format=3

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"
  elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then sudo -n "$@"
  else return 1; fi
}

kernel_package_name() {
  apt-cache depends linux-image-amd64 2>/dev/null |
    awk '$1 == "Depends:" && $2 ~ /^linux-image-[0-9].*-amd64$/ { print $2; exit }'
}

is_complete() { [ "$(cat "$1/complete" 2>/dev/null)" = "$format" ]; }

newest_cached_kernel() {
  local d best=""
  for d in "$cache"/linux-image-*/; do
    is_complete "$d" && best=$(printf '%s\n%s\n' "$best" "$(basename "$d")" | sort -V | tail -1)
  done
  printf '%s' "$best" | tr -d '\n'
}

# Unpacks a linux-image .deb into $cache/$name: vmlinuz, the modules the guest
# loads (flat, in load order) and modules.load.
unpack_kernel() {
  local deb=$1 name=$2 dest="$cache/$2" work
  work=$(mktemp -d "$cache/unpack.XXXXXX")
  unpack_kernel_into "$deb" "$name" "$dest" "$work" || { rm -rf "$work"; return 1; }
  rm -rf "$work"
}

unpack_kernel_into() {
  local deb=$1 name=$2 dest=$3 work=$4
  dpkg -x "$deb" "$work/root" || { echo "dpkg -x $deb failed" >&2; return 1; }
  local vmlinuz moddir
  vmlinuz=$(ls "$work"/root/boot/vmlinuz-* 2>/dev/null | head -1)
  moddir=$(ls -d "$work"/root/lib/modules/*/kernel 2>/dev/null | head -1)
  [ -n "$vmlinuz" ] && [ -n "$moddir" ] || { echo "$deb holds no kernel or no modules" >&2; return 1; }

  # name (with - and _ made equal) -> path of the .ko
  declare -A path_of=()
  local f n
  while IFS= read -r f; do
    n=$(basename "$f" .ko); path_of[${n//-/_}]=$f
  done < <(find "$moddir" -name '*.ko')

  declare -A loaded=()
  local order=()
  add_module() {
    local m=${1//-/_} dep deps
    [ -n "${loaded[$m]:-}" ] && return 0
    [ -n "${path_of[$m]:-}" ] || { echo "module $m is not in $deb" >&2; return 1; }
    loaded[$m]=1
    deps=$(tr '\0' '\n' < "${path_of[$m]}" | sed -n 's/^depends=//p' | head -1)
    for dep in ${deps//,/ }; do add_module "$dep" || return 1; done
    order+=("$m")
  }
  local m
  for m in "${wanted_modules[@]}"; do add_module "$m" || return 1; done

  rm -rf "$dest.new"; mkdir -p "$dest.new/modules"
  cp "$vmlinuz" "$dest.new/vmlinuz"
  # Unpacking bzImage's xz payload takes TCG ~6 s per boot; qemu boots the
  # uncompressed ELF directly (PVH entry), so keep that too where possible.
  local off
  if grep -q '^CONFIG_PVH=y' "$work"/root/boot/config-* 2>/dev/null && command -v xz >/dev/null &&
     off=$(LC_ALL=C grep -obUaP '\xfd7zXZ\x00' "$vmlinuz" | head -1 | cut -d: -f1) && [ -n "$off" ] &&
     xz -dc --single-stream < <(tail -c +$((off + 1)) "$vmlinuz") > "$dest.new/vmlinux" 2>/dev/null &&
     [ "$(head -c 4 "$dest.new/vmlinux" | od -An -tx1 | tr -d ' ')" = 7f454c46 ]; then :
  else
    rm -f "$dest.new/vmlinux"; say "no uncompressed kernel (needs xz and CONFIG_PVH): booting the slower bzImage"
  fi
  for m in "${order[@]}"; do
    cp "${path_of[$m]}" "$dest.new/modules/$m.ko"
    echo "$m.ko" >> "$dest.new/modules.load"
  done
  basename "$deb" > "$dest.new/package"
  echo "$format" > "$dest.new/complete"
  rm -rf "$dest"; mv "$dest.new" "$dest"
  say "kernel $(basename "$vmlinuz"), modules: ${order[*]}"
}

prepare_kernel() {
  local name deb dl
  if [ -n "${LINDELTA_VCAN_KERNEL_DEB:-}" ]; then
    [ -f "$LINDELTA_VCAN_KERNEL_DEB" ] || cannot "LINDELTA_VCAN_KERNEL_DEB=$LINDELTA_VCAN_KERNEL_DEB does not exist"
    name=$(dpkg-deb -f "$LINDELTA_VCAN_KERNEL_DEB" Package) || cannot "cannot read $LINDELTA_VCAN_KERNEL_DEB"
    is_complete "$cache/$name" || unpack_kernel "$LINDELTA_VCAN_KERNEL_DEB" "$name" || exit 1
    kernel_dir="$cache/$name"; return
  fi

  name=""
  if command -v apt-cache >/dev/null; then
    name=$(kernel_package_name || true)
    if [ -z "$name" ] && command -v apt-get >/dev/null; then
      say "apt knows no linux-image-amd64 yet: running apt-get update"
      as_root apt-get update -qq >&2 || say "apt-get update failed (not root, or no network?)"
      name=$(kernel_package_name || true)
    fi
  fi
  if [ -n "$name" ] && is_complete "$cache/$name"; then kernel_dir="$cache/$name"; return; fi

  if [ -n "$name" ]; then
    dl=$(mktemp -d "$cache/download.XXXXXX")
    say "downloading $name (apt-get download, about 70 MB)"
    if (cd "$dl" && apt-get download -q "$name" >&2 2>"$dl/apt.log") &&
       deb=$(ls "$dl"/*.deb 2>/dev/null | head -1) && [ -n "$deb" ]; then
      unpack_kernel "$deb" "$name" || { rm -rf "$dl"; exit 1; }
      rm -rf "$dl"
      kernel_dir="$cache/$name"
      # Older kernels are no longer wanted: keep the cache to one.
      local d
      for d in "$cache"/linux-image-*/; do
        [ "$(basename "$d")" = "$name" ] || rm -rf "$d"
      done
      return
    fi
    say "apt-get download $name failed: $(grep -v '^W:' "$dl/apt.log" 2>/dev/null | tail -2 | tr '\n' ' ')"
    rm -rf "$dl"
  fi

  local old; old=$(newest_cached_kernel)
  if [ -n "$old" ]; then
    say "using the cached $old instead"
    kernel_dir="$cache/$old"; return
  fi
  if [ -z "$name" ]; then
    cannot "apt cannot name a Debian kernel package (apt-cache depends linux-image-amd64 gives none; not Debian, or no package lists and no network)"
  fi
  cannot "the Debian kernel package $name could not be downloaded (apt-get download failed: no network or no mirror?)"
}

# The initramfs depends on the kernel's modules, busybox and guest-init.sh:
# its file name carries a hash of all three, so any change rebuilds it.
prepare_initrd() {
  local busybox=${LINDELTA_VCAN_BUSYBOX:-/bin/busybox}
  [ -x "$busybox" ] || cannot "no $busybox (install the busybox-static package)"
  if ! LC_ALL=C file -b "$busybox" 2>/dev/null | grep -q 'statically linked' &&
     ldd "$busybox" >/dev/null 2>&1; then
    cannot "$busybox is dynamically linked (install the busybox-static package)"
  fi
  command -v cpio >/dev/null || cannot "no cpio (install the cpio package)"
  local key
  key=$(cat "$here/guest-init.sh" "$busybox" "$kernel_dir/modules.load" "$kernel_dir"/modules/*.ko |
        sha256sum | cut -c1-16)
  initrd="$kernel_dir/initrd-$key.cpio.gz"
  [ -f "$initrd" ] && return

  local root; root=$(mktemp -d "$cache/initrd.XXXXXX")
  mkdir -p "$root"/{bin,dev,proc,sys,mnt,run-dir,tmp,lib/modules}
  cp "$busybox" "$root/bin/busybox"
  local applet
  for applet in $("$busybox" --list); do
    [ "$applet" = busybox ] || ln -s busybox "$root/bin/$applet"
  done
  cp "$kernel_dir"/modules/*.ko "$root/lib/modules/"
  cp "$kernel_dir/modules.load" "$root/modules.load"
  cp "$here/guest-init.sh" "$root/init"; chmod 755 "$root/init"
  (cd "$root" && find . | LC_ALL=C sort | cpio -o -H newc --quiet -R 0:0 | gzip -6) > "$initrd.new"
  rm -rf "$root"
  rm -f "$kernel_dir"/initrd-*.cpio.gz
  mv "$initrd.new" "$initrd"
  say "built $(basename "$initrd") ($(du -h "$initrd" | cut -f1))"
}

# One preparer at a time per cache (two build dirs may run tests at once).
exec 9> "$cache/.lock"
flock 9
kernel_dir=""; initrd=""
prepare_kernel
prepare_initrd
if [ -f "$kernel_dir/vmlinux" ]; then echo "$kernel_dir/vmlinux"; else echo "$kernel_dir/vmlinuz"; fi
echo "$initrd"
