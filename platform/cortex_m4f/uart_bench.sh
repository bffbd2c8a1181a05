#!/usr/bin/env bash
# uart_bench.sh QEMU IMAGE CAPTURE: runs the UART bench image on the emulated MPS2 AN386 with CAPTURE (a GX3-35
# MIP byte stream) behind UART0, and prints what the image reports. Exit 77 (ctest: skipped) when the capture
# is absent (../shared/data beside the checkout), else the image's exit code (its failed checks).
set -u
qemu=$1 image=$2 capture=$3
if [ ! -r "$capture" ]; then
  echo "uart_bench.sh: SKIPPED: $capture not found (the shared recordings are beside the checkout)"
  exit 77
fi
exec timeout 240 "$qemu" -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -chardev stdio,id=uart0 \
  -serial chardev:uart0 -semihosting-config enable=on,target=native -kernel "$image" < "$capture"
