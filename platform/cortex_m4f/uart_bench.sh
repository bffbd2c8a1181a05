#!/usr/bin/env bash
# uart_bench.sh QEMU IMAGE CAPTURE KEY_HEX: runs the UART bench image on the emulated MPS2 AN386 with CAPTURE (a
# GX3-35 MIP byte stream, silent for 2 s halfway: an unplug) behind UART0 and a fix-link line behind UART1 (fix_frames.py: signed frames and
# hostile ones, under the image's compiled-in key KEY_HEX, through a FIFO: qemu's pipe chardev) and UART2's
# solution records into a file, and prints what the image reports. Fails unless the image counts each fix-link
# verdict as fix_frames.py says it must, UART2 carried one solution record for each accepted fix, as sent
# (fix_frames.py --check-solutions), and UART2's last status record says what the image printed from it.
# Exit 77 (ctest: skipped) when the capture is absent (../shared/data beside the checkout), else the image's
# exit code (its failed checks) or 1.
set -u
qemu=$1 image=$2 capture=$3 key=$4
if [ ! -r "$capture" ]; then
  echo "uart_bench.sh: SKIPPED: $capture not found (the shared recordings are beside the checkout)"
  exit 77
fi
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
expected=$(/usr/bin/python3 "$here/fix_frames.py" "$key" "$tmp/frames.bin") || exit 1
# qemu's pipe chardev reads uart1.in and writes uart1.out. This shell holds both FIFOs open (read-write opens
# do not block), so the frames wait in uart1.in until qemu reads them and the line never hangs up.
mkfifo "$tmp/uart1.in" "$tmp/uart1.out"
exec 3<>"$tmp/uart1.in" 4<>"$tmp/uart1.out"
cat "$tmp/frames.bin" >&3
# The unplug: UART0's line goes silent for 2 s halfway through the capture, at a packet's end (so the capture's
# figures stay exact; a packet cut short is the MIP parser's timeout, tested on the host). The bytes go at
# 12 kB/s, twice the device's rate and under half what the paced bench takes (256 B a 10 ms tick), so no
# backlog in the pipe fills the silence.
/usr/bin/python3 - "$capture" <<'PY' |
import sys, time
d = open(sys.argv[1], "rb").read()
ends = [0]  # the packets' ends: 0x75 0x65, set, length L, L bytes, 2 of checksum
while ends[-1] + 4 <= len(d):
    ends.append(ends[-1] + 4 + d[ends[-1] + 3] + 2)
cut = next(e for e in ends if e >= len(d) // 2)
out = sys.stdout.buffer
t, start = time.monotonic(), 0
for e in ends[1:]:  # whole packets, about 1,200 B every 0.1 s: a packet's bytes never wait on the writer
    if e - start < 1200 and e != cut and e != ends[-1]:
        continue
    out.write(d[start:e])
    out.flush()
    start = e
    t += 0.1 + (2.0 if e == cut else 0.0)  # after the cut, 2 s of silence
    time.sleep(max(0.0, t - time.monotonic()))
PY
timeout 240 "$qemu" -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -chardev stdio,id=uart0 \
  -chardev pipe,id=uart1,path="$tmp/uart1" -chardev file,id=uart2,path="$tmp/uart2.bin" \
  -serial chardev:uart0 -serial chardev:uart1 -serial chardev:uart2 \
  -semihosting-config enable=on,target=native -kernel "$image" | tee "$tmp/out.txt"
rc=${PIPESTATUS[1]}
echo "expected $expected"
grep -qxF "$expected" "$tmp/out.txt" || { echo "uart_bench.sh: the fix link's counts differ from the line's"; exit 1; }
/usr/bin/python3 "$here/fix_frames.py" --check-solutions "$tmp/uart2.bin" | tee "$tmp/uart2.txt"
[ "${PIPESTATUS[0]}" = 0 ] || { echo "uart_bench.sh: UART2's solution records differ from the fixes accepted"; exit 1; }
# The last status record UART2 carried, decoded on the host, must say what the image printed from it.
status=$(sed -n 's/^status records: [0-9]*; the last: //p' "$tmp/uart2.txt")
grep -qxF "$status" "$tmp/out.txt" || { echo "uart_bench.sh: UART2's last status record differs from the image's"; exit 1; }
exit "$rc"
