#!/usr/bin/env bash
# cli_emulated.sh IRBNAV SHIM [CAPTURE]: the bench workflow of docs/decisions/0005 through the command line (label
# hil-emulated): `irbnav emulate` on a pty, then `irbnav info`, `irbnav capture` at 500 Hz for 4 s with the
# emulator hanging up once, and `irbnav decode` of the capture. Fails on any non-zero exit, a missing reconnect,
# a checksum failure or a wrong device. Then: an emulated GX3-45 must be refused by `irbnav info`, and with
# CAPTURE (the real mip_data.bin, when ../shared/data is there) the emulator must stream that capture's values.
set -u
irbnav=$1 shim=$2 capture=${3:-}
dir=$(mktemp -d)
link="$dir/gx3"
emu_pid=
cleanup() { [ -n "$emu_pid" ] && kill "$emu_pid" 2>/dev/null; wait 2>/dev/null; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "cli_emulated: $*"; for f in "$dir"/*.log; do echo "--- $f"; cat "$f"; done; exit 1; }

# emulate LOG ARGS...: an emulator on $link, waited for.
emulate() {
  local log=$1; shift
  rm -f "$link"
  "$irbnav" emulate --link "$link" --baud 921600 "$@" > "$dir/$log.log" 2>&1 &
  emu_pid=$!
  for _ in $(seq 100); do [ -L "$link" ] && break; sleep 0.05; done
  [ -L "$link" ] || fail "the emulator did not create $link"
}
stop_emulator() { kill "$emu_pid"; wait "$emu_pid" 2>/dev/null; emu_pid=; }
port="/dev/../../..$link"

emulate emulate --duration 10
LD_PRELOAD=$shim "$irbnav" info --port "$port" --baud 921600 > "$dir/info.log" 2>&1 || fail "irbnav info failed"
grep -q "model number 6225-4220" "$dir/info.log" || fail "irbnav info did not identify the GX3-35"
stop_emulator

# A fresh emulator for the capture, so its hang-up (timed from its own start) falls inside the capture
# however slow the build is.
emulate emulate_hangup --duration 20 --hangup-at 1.5 --hangup-for 0.5

LD_PRELOAD=$shim "$irbnav" capture --port "$port" --baud 921600 --rate 500 --duration 4 --out "$dir/c.irbcap" \
  > "$dir/capture.log" 2>&1 || fail "irbnav capture failed"
grep -q "is back" "$dir/capture.log" || fail "the hang-up was not detected and recovered"

"$irbnav" decode "$dir/c.irbcap" > "$dir/decode.log" 2>&1 || fail "irbnav decode failed"
grep -q " 0 checksum failures" "$dir/decode.log" || fail "checksum failures in the capture"
grep -qE "link events" "$dir/decode.log" || fail "the capture holds no link events"
n=$(sed -nE 's/^decode: ([0-9]+) AHRS.*/\1/p' "$dir/decode.log")
[ "${n:-0}" -ge 1200 ] || fail "only ${n:-0} AHRS packets in 4 s at 500 Hz with a 0.5 s hang-up"
cat "$dir/decode.log"
stop_emulator

# A device that is not a GX3-35 is refused with a clear message.
emulate emulate45 --duration 10 --model-number 6228-4220
LD_PRELOAD=$shim "$irbnav" info --port "$port" --baud 921600 > "$dir/info45.log" 2>&1 && fail "a GX3-45 was accepted"
grep -q "is not a 3DM-GX3-35" "$dir/info45.log" || fail "no clear message for a GX3-45"
stop_emulator

if [ -n "$capture" ] && [ -f "$capture" ]; then
  emulate emulate_cap --duration 10 --capture "$capture"
  LD_PRELOAD=$shim "$irbnav" capture --port "$port" --baud 921600 --rate 100 --duration 1 --out "$dir/cap.irbcap" \
    > "$dir/capture_cap.log" 2>&1 || fail "capture from the capture-fed emulator failed"
  "$irbnav" decode "$dir/cap.irbcap" --csv "$dir/cap.csv" > "$dir/decode_cap.log" 2>&1 || fail "decode failed"
  # mip_data.bin's unit lies still, z down: accel z ≈ −0.9856 g ≈ −9.67 m/s² (§5.1); the synthetic walk is +z up.
  rows=$(awk -F, 'NR > 1 && $6 != "" && $6 < -9.5 && $6 > -9.8' "$dir/cap.csv" | wc -l)
  [ "$rows" -ge 50 ] || fail "the emulator did not stream the capture's values ($rows rows with its accel z)"
else
  echo "cli_emulated: capture-fed emulation SKIPPED (../shared/data is absent)"
fi
echo "cli_emulated: ok ($n AHRS packets)"
