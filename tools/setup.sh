#!/usr/bin/env bash
# Installs what lindelta needs on a fresh Debian 12 machine; quick when all is there.
set -euo pipefail
pkgs=(build-essential cmake ninja-build pkg-config
      libeigen3-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
      liburdfdom-dev liburdfdom-tools libyaml-cpp-dev libcli11-dev libfmt-dev
      libboost-dev nlohmann-json3-dev python3-websockets chromium chromium-driver python3-selenium
      clang libclang-rt-14-dev
      qemu-system-x86 busybox-static cpio xz-utils can-utils iproute2 kmod rt-tests
      python3 python3-venv python3-pip python3-matplotlib python3-numpy python3-scipy)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
