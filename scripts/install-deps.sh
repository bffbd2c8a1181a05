#!/usr/bin/env bash
# Installs, from Debian 12's own packages, everything irbnav needs to build and test on every preset:
# host (Eigen, libserialport, libusb, CppUTest, Google Benchmark, clang + libFuzzer for host-fuzz), aarch64-linux (cross g++, qemu-user,
# arm64 multiarch libraries) and cortex-m4f (arm-none-eabi gcc + newlib, qemu-system-arm).
# Idempotent: packages already installed are not fetched again; a second run does nothing and takes ~1 s.
# Needs root (or sudo). See docs/presets.md for why each package is here.
set -euo pipefail

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

host_pkgs=(cmake ninja-build pkg-config g++ git libeigen3-dev libserialport-dev libusb-1.0-0-dev
           cpputest libbenchmark-dev libcli11-dev libfmt-dev nlohmann-json3-dev clang-tidy clang libclang-rt-14-dev
           umockdev nettle-dev valgrind)
cross_pkgs=(g++-aarch64-linux-gnu qemu-user gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib
            qemu-system-arm)
arm64_pkgs=(libcpputest-dev:arm64 libserialport-dev:arm64 libusb-1.0-0-dev:arm64 libbenchmark-dev:arm64
            libfmt-dev:arm64 nettle-dev:arm64 libc6:arm64 libstdc++6:arm64)

missing() {
  local out=()
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then out+=("$p"); fi
  done
  echo "${out[@]:-}"
}

need_arch=0
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "install-deps: adding the arm64 architecture for the aarch64 cross tests' libraries"
  $SUDO dpkg --add-architecture arm64
  need_arch=1
fi

todo=$(missing "${host_pkgs[@]}" "${cross_pkgs[@]}" "${arm64_pkgs[@]}")
if [ -z "$todo" ]; then
  echo "install-deps: every package is already installed"
  exit 0
fi
echo "install-deps: installing: $todo"
if [ "$need_arch" = 1 ] || [ -n "$todo" ]; then
  $SUDO apt-get update -qq
fi
# --no-install-recommends: qemu-system-arm would otherwise pull in a GUI stack (toolchain.md §1).
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $todo
left=$(missing "${host_pkgs[@]}" "${cross_pkgs[@]}" "${arm64_pkgs[@]}")
if [ -n "$left" ]; then
  echo "install-deps: still missing after apt-get: $left" >&2
  exit 1
fi
echo "install-deps: done"
