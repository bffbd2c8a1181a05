#!/usr/bin/env bash
# rig_emulated.sh IRBNAV SHIM [EMULATOR]: the whole rig on the bench (label hil-emulated; docs/live.md).
# `irbnav emulate` plays the courtyard walk as a GX3-35 on a pseudo-terminal and writes its truth;
# `irbnav send-fix` sends IRB-like fixes from that truth, 1-2 s late, stamped by a sender clock an hour off
# drifting 80 ppm, with forgeries, replays and malformed datagrams among them; `irbnav run` navigates live
# and records; `irbnav listen` receives the solution stream and measures it against the truth. Fails unless:
# run and listen succeed within the error bounds; every forged, replayed and malformed datagram was rejected
# and counted under its reason, and every signed fix accepted; the record replays bit for bit.
# The fix link and the stream use Unix sockets here (parallel runs never collide on a port; UDP is tested
# in datagram_socket_test.cpp). Prints the loop's figures (docs/live.md).
# EMULATOR (the aarch64 build: qemu-aarch64): every irbnav runs under it, the shim preloaded into the guest
# only, at 115200 baud: qemu-user does not implement TCSETS2 (ioctl 0x802c542a), which libserialport uses to
# set 921600 baud, so the fast line is tested on the build host only.
set -u
irbnav=$(realpath "$1") shim=$(realpath "$2") emulator=${3:-}
if [ -n "$emulator" ]; then
  cmd=("$emulator" "$irbnav")
  run_cmd=("$emulator" -E "LD_PRELOAD=$shim" "$irbnav")
  baud=115200
  echo "rig_emulated: the aarch64 build under $emulator, at $baud baud (qemu-user cannot set 921600: see above)"
else
  cmd=("$irbnav")
  run_cmd=(env "LD_PRELOAD=$shim" "$irbnav")
  baud=921600
fi
walk_s=${IRBNAV_RIG_WALK_S:-30}
dir=$(mktemp -d)
link="$dir/gx3"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "rig_emulated: FAILED: $*"; for f in "$dir"/*.log; do echo "--- $f"; cat "$f"; done; exit 1; }
count() { grep -oE "[0-9]+ $1" "$2" | head -1 | cut -d' ' -f1; }

(umask 077; echo 000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f > "$dir/fix.key")
"${cmd[@]}" emulate --link "$link" --baud "$baud" --motion courtyard --duration $((walk_s + 30)) \
  --truth-out "$dir/truth.csv" --origin-out "$dir/origin.txt" > "$dir/emulate.log" 2>&1 &
pids+=($!)
for _ in $(seq 200); do [ -s "$dir/origin.txt" ] && [ -L "$link" ] && break; sleep 0.05; done
[ -s "$dir/origin.txt" ] || fail "the emulator wrote no origin"
t0=$(cat "$dir/origin.txt")

# Fixes every second from 4 s, 1.5 ± 0.5 s late, IRB-like (0.1 m, 1°), all arriving before the run ends.
"${cmd[@]}" fixes --truth "$dir/truth.csv" --interval 1 --first 4 --latency 1.5 --jitter 0.5 --sigma-pos 0.1 \
  --sigma-att-deg 1 --seed 3 --out "$dir/all-fixes.csv" > "$dir/fixes.log" 2>&1 || fail "irbnav fixes failed"
awk -F, -v end=$((walk_s - 3)) '/^#/ || NR == 1 || $1 == "t_capture_s" || $2 < end' "$dir/all-fixes.csv" > "$dir/fixes.csv"

# The bounds: 0.6-0.7 m mean and 1.4-1.7 m p95 on an idle machine; 2.0 m p95 with every core saturated (fixes
# stamped later); a run whose fixes are lost or misapplied is off by tens of metres.
"${cmd[@]}" listen --from "unix:$dir/solution.sock" --duration $((walk_s + 4)) --truth "$dir/truth.csv" \
  --t0-mono-us "$t0" --settle-s 7 --max-p95-m 2.5 --max-error-m 3.5 --out "$dir/listened.csv" > "$dir/listen.log" 2>&1 &
listen_pid=$!
pids+=($listen_pid)
for _ in $(seq 100); do [ -S "$dir/solution.sock" ] && break; sleep 0.05; done

"${run_cmd[@]}" run --port "/dev/../../..$link" --baud "$baud" --rate 100 --key "$dir/fix.key" \
  --fix-listen "" --fix-socket "unix:$dir/fix.sock" --solution-to "unix:$dir/solution.sock" --solution-rate 20 \
  --method eskf-ped --duration "$walk_s" --record "$dir/rec" --quiet > "$dir/run.log" 2>&1 &
run_pid=$!
pids+=($run_pid)
for _ in $(seq 200); do [ -S "$dir/fix.sock" ] && break; sleep 0.05; done
[ -S "$dir/fix.sock" ] || fail "irbnav run did not open its fix socket"

"${cmd[@]}" send-fix --fixes "$dir/fixes.csv" --key "$dir/fix.key" --to "unix:$dir/fix.sock" --t0-mono-us "$t0" \
  --clock-offset-s 3600 --clock-skew-ppm 80 --forge-every 3 --replay-every 4 --malform-every 5 --quiet \
  > "$dir/send.log" 2>&1 || fail "irbnav send-fix failed"
wait "$run_pid" || fail "irbnav run failed"
wait "$listen_pid" || fail "irbnav listen failed or the error bounds were exceeded"
cat "$dir/send.log" "$dir/run.log" "$dir/listen.log"

# Every datagram accounted for, by reason.
signed=$(count signed "$dir/send.log") forged=$(count forged "$dir/send.log") replayed=$(count replayed "$dir/send.log")
cut=$(count cut "$dir/send.log") badver=$(count bad-version "$dir/send.log") flipped=$(count flipped "$dir/send.log")
[ "${forged:-0}" -ge 5 ] && [ "${replayed:-0}" -ge 4 ] || fail "too few attacks sent"
[ "$(count accepted "$dir/run.log")" = "$signed" ] || fail "not every signed fix was accepted ($signed signed)"
[ "$(count bad-tag "$dir/run.log")" = "$((forged + flipped))" ] || fail "forged + flipped != bad-tag"
[ "$(count replayed "$dir/run.log" | tail -1)" = "$replayed" ] || fail "replays not all rejected as replayed"
[ "${badver}" = 0 ] || [ "$(count bad-version "$dir/run.log")" = "$badver" ] || fail "bad versions not counted"
[ "${cut}" = 0 ] || [ "$(count bad-length "$dir/run.log")" = "$cut" ] || fail "cut datagrams not counted"
grep -q " 0 before the IMU" "$dir/run.log" || fail "fixes arrived before the IMU"
grep -q "fixes: $signed in the file, $signed applied" "$dir/run.log" || fail "not every accepted fix was applied"

# The record replays bit for bit.
(cd "$dir/rec" && "${cmd[@]}" replay --imu capture.irbcap --format mip --fixes fixes.csv --method eskf-ped \
  --out replayed.csv --quiet > ../replay.log 2>&1) || fail "the replay of the record failed"
cmp <(grep -v '^#' "$dir/rec/solution.csv") <(grep -v '^#' "$dir/rec/replayed.csv") \
  || fail "the record does not replay to the live solution"
rows=$(grep -vc '^#' "$dir/rec/solution.csv")

# The loop at 1 kHz: the device at 1,000 Hz, the loop ticking at 1 kHz, for 10 s; the emulator
# hangs up for 0.5 s in the middle (an unplug): the run must see it, reconnect, bring the device up again.
# A second emulator, started just before this run, so that its hang-up (timed from its own start) falls
# inside the run however long the first part took (a slow build, e.g. ASan, once put it before the run).
if [ "$baud" = 921600 ]; then
  kill "${pids[0]}" 2>/dev/null  # the first emulator's walk is no longer needed
  link1k="$dir/gx3-1k"
  "${cmd[@]}" emulate --link "$link1k" --baud "$baud" --motion courtyard --duration 30 \
    --hangup-at 5 --hangup-for 0.5 > "$dir/emulate1k.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 200); do [ -L "$link1k" ] && break; sleep 0.05; done
  [ -L "$link1k" ] || fail "the second emulator made no link"
  # The stream in its binary form this time, read by the listener.
  "${cmd[@]}" listen --from "unix:$dir/binary.sock" --duration 13 > "$dir/listen1k.log" 2>&1 &
  listen_pid=$!
  pids+=($listen_pid)
  for _ in $(seq 100); do [ -S "$dir/binary.sock" ] && break; sleep 0.05; done
  "${run_cmd[@]}" run --port "/dev/../../..$link1k" --baud "$baud" --rate 1000 --loop-hz 1000 --key "$dir/fix.key" \
    --fix-listen "" --method eskf-ped --duration 10 --solution-to "unix:$dir/binary.sock" --solution-format binary \
    --solution-rate 50 --quiet > "$dir/run1k.log" 2>&1 || fail "irbnav run at 1 kHz failed"
  wait "$listen_pid" || fail "no binary solution received"
  grep -E "samples:|loop at|CPU|is back" "$dir/run1k.log"
  cat "$dir/listen1k.log"
  nbin=$(sed -nE 's/.*\(([0-9]+) binary.*/\1/p' "$dir/listen1k.log")
  [ "${nbin:-0}" -ge 300 ] && grep -q " 0 malformed" "$dir/listen1k.log" || fail "the binary stream was not received whole"
  grep -q "is back" "$dir/run1k.log" || fail "the unplug was not seen and recovered"
  n1k=$(sed -nE 's/^  samples: ([0-9]+) .*/\1/p' "$dir/run1k.log")
  [ "${n1k:-0}" -ge 8000 ] || fail "only ${n1k:-0} samples in 10 s at 1 kHz with a 0.5 s unplug"
else
  echo "rig_emulated: the 1 kHz loop SKIPPED at $baud baud (1,000 AHRS packets a second need 921600)"
fi
echo "rig_emulated: ok: $signed fixes accepted; $forged forged, $replayed replayed, $((cut + badver + flipped)) malformed rejected; the record's $rows rows replay bit for bit"
