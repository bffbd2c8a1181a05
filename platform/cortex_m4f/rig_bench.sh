#!/usr/bin/env bash
# rig_bench.sh [QEMU FIRMWARE IRBNAV SHIM KEY_HEX [SECONDS]]: the whole rig on the emulated board
# (docs/firmware.md, "The whole-rig bench"). The firmware image runs under qemu-system-arm (MPS2 AN386) with
# its three UARTs on host endpoints: `irbnav emulate` streams a GX3-35's MIP bytes of a simulated hand-held walk
# into UART0 (a pseudo-terminal, paced at 115200 baud), `irbnav send-fix` sends signed IRB-like fixes (0.3 m,
# 1°) every 1 s, 2 s late, into UART1 as COBS frames, with forged, replayed, malformed and implausible ones
# between them, and `irbnav listen` reads UART2's solution and status records and measures the live 2D error
# against the walk's truth. Fails unless listen's error is within its bounds, UART2 lost no record, and the
# firmware's last status record counts every fix sent: the good ones accepted, every hostile one refused
# under its reason; and the 2 s silence is one silence, the samples back after it.
# IRBNAV and SHIM are a host build's `irbnav` and its pseudo-terminal shim (test/hil/pty_modem_shim.c:
# libserialport refuses ptys, docs/decisions/0005-bench-tests-on-pseudo-terminals.md). Exit 77 (ctest:
# skipped) when they are absent (the host-release preset builds them), else 0 or 1. Without arguments, from
# the checkout: qemu-system-arm, the cortex-m4f and host-release builds, the firmware's compiled-in key, 40 s.
# RIG_BENCH_KEEP=DIR keeps the truth, the fixes, listen's CSV and every log there.
# RIG_BENCH_WALK="RECORDING MAT" streams a recorded Tyrex walk instead of the simulated one: the recording's
# folder and its motion capture (imported with `irbnav import-tyrex`; the emulator sends the phone's rate
# samples as the device's, and the truth is the motion capture's). Exit 77 when they are absent.
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
qemu=${1:-qemu-system-arm} image=${2:-$root/build/cortex-m4f/platform/cortex_m4f/irbnav_firmware.elf}
irbnav=${3:-$root/build/host-release/tools/irbnav/irbnav}
shim=${4:-$root/build/host-release/test/hil/irbnav_pty_modem_shim.so}
key=${5:-$(sed -n 's/^IRBNAV_M4_FIX_KEY_HEX:STRING=//p' "$root/build/cortex-m4f/CMakeCache.txt" 2>/dev/null)}
seconds=${6:-40}
# replay: IMAGE is the recording image (irbnav_firmware_recording.elf); listen also writes the inputs it
# records, and a host replay of them (the filter in float, as on the board) must give its solution within
# 1 mm at every corrected record (compare_replay.py).
mode=${7:-}
[ -n "$key" ] || { echo "rig_bench.sh: no key given and no cortex-m4f build to take it from"; exit 1; }
[ -r "$image" ] || { echo "rig_bench.sh: $image not found (build the cortex-m4f preset)"; exit 1; }
for f in "$irbnav" "$shim"; do
  if [ ! -e "$f" ]; then
    echo "rig_bench.sh: SKIPPED: $f not found (build the host-release preset first: scripts/test-all.sh does)"
    exit 77
  fi
done
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
  if [ -n "${RIG_BENCH_KEEP:-}" ]; then mkdir -p "$RIG_BENCH_KEEP" && cp -r "$tmp"/*.txt "$tmp"/*.csv "$tmp"/inputs "$RIG_BENCH_KEEP"/ 2>/dev/null; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "rig_bench.sh: $*"; for f in "$tmp"/*.txt; do echo "--- $f"; cat "$f"; done; exit 1; }
umask 077
printf '%s\n' "$key" > "$tmp/key"

# UART0: the emulated GX3-35, streaming from power-on (the firmware only listens), its truth written first;
# halfway, its line goes silent for 2 s (an unplug, as the firmware sees it).
source_args=(--motion walk)
max_p95_m=3 max_error_m=5
if [ -n "${RIG_BENCH_WALK:-}" ]; then
  read -r walk_dir walk_mat <<< "$RIG_BENCH_WALK"
  if [ ! -d "$walk_dir" ] || [ ! -r "$walk_mat" ]; then
    echo "rig_bench.sh: SKIPPED: the walk $RIG_BENCH_WALK not found (../shared/data is absent)"
    exit 77
  fi
  "$irbnav" import-tyrex "$walk_dir" "$walk_mat" --out "$tmp/walk" > "$tmp/import.txt" 2>&1 ||
    fail "irbnav import-tyrex failed"
  source_args=(--imu "$tmp/walk/imu.csv" --truth "$tmp/walk/truth.csv")
  # A phone's IMU coasts worse than the simulated walk's through the 2 s unplug and the last 5 s, which have
  # no fix (the sender stops 3 s before the end): docs/firmware.md, "The whole-rig bench".
  max_p95_m=5 max_error_m=8
fi
half=$((seconds / 2))
"$irbnav" emulate --link "$tmp/gx3" "${source_args[@]}" --duration $((seconds + 20)) --truth-out "$tmp/truth.csv" \
  --origin-out "$tmp/origin" --stall-at "$half" --stall-for 2 > "$tmp/emulate.txt" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -s "$tmp/origin" ] && [ -e "$tmp/gx3" ] && break; sleep 0.1; done
[ -s "$tmp/origin" ] || fail "irbnav emulate did not start"
t0=$(cat "$tmp/origin")
"$irbnav" fixes --truth "$tmp/truth.csv" --interval 1 --latency 2 --sigma-pos 0.3 --sigma-att-deg 1 --first 1 \
  --out "$tmp/all_fixes.csv" > /dev/null || fail "irbnav fixes failed"
# The fixes that arrive within the run, 3 s before its end (the last ones' frames then reach the image).
awk -F, -v end=$((seconds - 3)) '/^#/ || $0 ~ /^t/ || $2 + 0 <= end' "$tmp/all_fixes.csv" > "$tmp/fixes.csv"

# UART1 and UART2 on pseudo-terminals qemu makes (it names them on standard error).
"$qemu" -M mps2-an386 -cpu cortex-m4 -display none -monitor none \
  -chardev serial,id=uart0,path="$tmp/gx3" -chardev pty,id=uart1 -chardev pty,id=uart2 \
  -serial chardev:uart0 -serial chardev:uart1 -serial chardev:uart2 -kernel "$image" < /dev/null \
  > "$tmp/qemu.txt" 2>&1 &
pids+=($!)
pty() { sed -n "s/^char device redirected to \(\/dev\/[^ ]*\) (label $1)\$/\1/p" "$tmp/qemu.txt"; }
for _ in $(seq 100); do [ -n "$(pty uart2)" ] && break; sleep 0.1; done
uart1=$(pty uart1) uart2=$(pty uart2)
[ -n "$uart1" ] && [ -n "$uart2" ] || fail "qemu did not make its pseudo-terminals"
# libserialport opens a pty through a symlink named from /dev/ (the decision record above).
ln -s "$uart1" "$tmp/uart1" && ln -s "$uart2" "$tmp/uart2" || fail "cannot link the pseudo-terminals"

# The bounds: 0.8-0.9 m mean, 1.8-2.0 m p95, 2.8-3.1 m at worst on an idle machine (plain eskf in float, the
# firmware's filter); holding the last fix errs by the walk's 1 m/s times the fix's age (2-3 s); a lost or
# misapplied fix is off by more.
LD_PRELOAD=$shim "$irbnav" listen --from "serial:/dev/../../..$tmp/uart2" --truth "$tmp/truth.csv" --t0-mono-us "$t0" \
  --duration "$seconds" --settle-s 10 --max-p95-m "$max_p95_m" --max-error-m "$max_error_m" --out "$tmp/solution.csv" \
  ${mode:+--inputs-out "$tmp/inputs"} > "$tmp/listen.txt" 2>&1 &
listen=$!
LD_PRELOAD=$shim "$irbnav" send-fix --fixes "$tmp/fixes.csv" --key "$tmp/key" --to "serial:/dev/../../..$tmp/uart1" \
  --t0-mono-us "$t0" --forge-every 7 --replay-every 9 --malform-every 11 --implausible-every 13 --quiet \
  > "$tmp/send_fix.txt" 2>&1 || fail "irbnav send-fix failed"
wait "$listen"
rc=$?
cat "$tmp/send_fix.txt" "$tmp/listen.txt"
[ "$rc" = 0 ] || fail "irbnav listen: exit $rc"
grep -q " 0 lost, 0 out of order, 0 malformed" "$tmp/listen.txt" || fail "UART2 lost or spoilt records"
# The firmware's own account, from its last status record: every fix sent judged, the unplug seen and over.
count() { grep -oE "[0-9]+ $1" "${2:--}" | head -1 | cut -d' ' -f1; }
signed=$(count signed "$tmp/send_fix.txt")
hostile=0
for what in forged replayed implausible cut bad-version flipped; do
  hostile=$((hostile + $(count "$what" "$tmp/send_fix.txt")))
done
status=$(grep "the last status record" "$tmp/listen.txt")
[ "$(count accepted <<< "$status")" = "$signed" ] || fail "the firmware accepted other than the $signed signed fixes"
[ "$(count refused <<< "$status")" = "$hostile" ] || fail "the firmware refused other than the $hostile hostile fixes"
[ "$(count applied <<< "$status")" = "$signed" ] || fail "the filter applied other than the $signed fixes"
sent() { count "$1" "$tmp/send_fix.txt"; }
reason() { count "$1" <<< "${status#*refused by reason:}"; }
[ "$(reason "bad tag")" = $(($(sent forged) + $(sent flipped))) ] || fail "forged + flipped != bad tag"
[ "$(reason replayed)" = "$(sent replayed)" ] || fail "the replays were not all refused as replayed"
[ "$(reason "bad length")" = "$(sent cut)" ] || fail "the cut frames were not all refused as bad length"
[ "$(reason "bad format")" = "$(sent bad-version)" ] || fail "the bad versions were not all refused as bad format"
[ "$(reason implausible)" = "$(sent implausible)" ] || fail "the implausible fixes were not all refused so"
[ "$(count "IMU silences" <<< "$status")" = 1 ] || fail "the 2 s unplug was not one silence"
longest=$(sed -n 's/.*the longest \([0-9]*\) ms.*/\1/p' <<< "$status")
[ "${longest:-0}" -ge 1500 ] || fail "the unplug's silence lasted ${longest:-?} ms, not about 2 s"
samples=$(count samples <<< "$status")
[ "$samples" -ge $(((seconds - 6) * 100)) ] || fail "$samples samples: the stream did not come back after the unplug"
if [ "$mode" = replay ]; then
  "$irbnav" replay --imu "$tmp/inputs/imu.csv" --format csv --fixes "$tmp/inputs/fixes.csv" --method eskf \
    --scalar float --out "$tmp/replay.csv" > "$tmp/replay.txt" 2>&1 || fail "irbnav replay of the inputs failed"
  /usr/bin/python3 "$(dirname "$0")/compare_replay.py" "$tmp/solution.csv" "$tmp/replay.csv" "$tmp/inputs/imu.csv" 1 \
    > "$tmp/compare.txt" 2>&1
  compared=$?
  cat "$tmp/compare.txt"
  [ "$compared" = 0 ] || fail "the firmware's solution differs from the host replay of its inputs"
fi
echo "rig_bench.sh: the rig navigated $samples samples, accepted $signed fixes and refused $hostile hostile ones, came back from a ${longest} ms unplug"
exit 0
