#!/usr/bin/env bash
# devices.sh IRBNAV: `irbnav devices` against a fake USB bus (umockdev: a hand-written device file, no recording, no root;
# testbed test/usb/devices.umockdev, hand-written, no hardware). The bus holds a GX3-35 (199b:3d65, the only
# public GX3-35 lsusb report, docs/mip-protocol.md §7) whose cdc_acm interface has ttyACM0, and an STMicroelectronics VCP
# (0483:5740) whose product string cannot be read here (umockdev has no control transfers without a
# recorded script), so it cannot be shown to be a "Lord Inertial Sensor" and must not be listed.
set -u
irbnav=$1
here=$(cd "$(dirname "$0")" && pwd)
command -v umockdev-run >/dev/null || { echo "SKIPPED: umockdev-run not installed (scripts/install-deps.sh)"; exit 77; }
out=$(umockdev-run -d "$here/devices.umockdev" -- "$irbnav" devices 2>&1)
rc=$?
echo "$out"
[ "$rc" -eq 0 ] || { echo "devices.sh: exit code $rc"; exit 1; }
echo "$out" | grep -qE "^199b:3d65  bus 001 address 005 .* port /dev/ttyACM0" || { echo "devices.sh: the GX3-35 or its tty is missing"; exit 1; }
echo "$out" | grep -q "strings not readable" || { echo "devices.sh: unreadable strings not reported"; exit 1; }
if echo "$out" | grep -q "0483:5740"; then echo "devices.sh: an unidentified ST VCP was listed"; exit 1; fi
echo "devices.sh: ok"
