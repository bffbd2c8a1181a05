#!/usr/bin/env bash
# run_recording.sh IRBNAV...: `irbnav run` with a recording as its IMU source (the phone stand-in, released
# in real time), then with the live phone link (`send-imu` streaming the walk as a phone would), on a
# simulated walk, fixes from `irbnav send-fix` over a Unix socket; the run must apply
# them, stop at --duration with its summary, and its record (imu.csv, fixes.csv) must replay through
# `irbnav replay` to the live solution, byte for byte. Then SIGTERM stops a run cleanly, its record closed.
# IRBNAV may be prefixed by an emulator (qemu-aarch64).
set -u
dir=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$dir"' EXIT
fail() { echo "run_recording.sh: FAILED: $*"; for f in "$dir"/*.log; do echo "--- $f"; cat "$f"; done; exit 1; }

(umask 077; echo 00112233445566778899aabbccddeeff > "$dir/fix.key")
"$@" sim --duration 20 --out "$dir/walk" > "$dir/sim.log" 2>&1 || fail "irbnav sim failed"
# Fixes from 2 s, every second, 1 s late: all arrive within the 8 s run.
"$@" fixes --truth "$dir/walk/truth.csv" --interval 1 --first 2 --latency 1 --out "$dir/all.csv" > /dev/null 2>&1 \
  || fail "irbnav fixes failed"
awk -F, '/^#/ || $1 == "t_capture_s" || $2 < 7' "$dir/all.csv" > "$dir/fixes.csv"

"$@" run --imu "$dir/walk/imu.csv" --key "$dir/fix.key" --fix-listen "" --fix-socket "unix:$dir/fix.sock" \
  --method eskf --duration 8 --record "$dir/rec" --record-max-rejected 2 --quiet > "$dir/run.log" 2>&1 &
run_pid=$!
pids+=($run_pid)
for _ in $(seq 200); do [ -S "$dir/fix.sock" ] && break; sleep 0.05; done
[ -S "$dir/fix.sock" ] || fail "irbnav run did not open its fix socket"
# With attacks: authentic fixes at 1e300 m (the fix link's plausibility) and forgeries, more than the record keeps.
"$@" send-fix --fixes "$dir/fixes.csv" --key "$dir/fix.key" --to "unix:$dir/fix.sock" --start-at-s 0 --quiet \
  --implausible-every 2 --forge-every 2 > "$dir/send.log" 2>&1 || fail "irbnav send-fix failed"
wait "$run_pid" || fail "irbnav run failed"
grep -qE "fix link: [0-9]+ datagrams: .*[1-9][0-9]* implausible" "$dir/run.log" || fail "the implausible fixes were not counted"
grep -qE "record: [1-9][0-9]* rejected datagrams beyond the first 2 counted, not recorded" "$dir/run.log" \
  || fail "the record's bound on rejected datagrams is not reported"
[ "$(grep -vc -e '^#' -e ',accepted,' -e '^t_rx_mono_s' "$dir/rec/datagrams.csv")" -eq 2 ] \
  || fail "the record kept other than 2 rejected datagrams"
grep -qiE "(^|,)-?(nan|inf)(,|$)" "$dir/rec/solution.csv" "$dir/rec/fixes.csv" && fail "a non-finite number in the record"
grep -q "paced in real time" "$dir/run.log" || fail "the run does not say where its samples came from"
applied=$(sed -nE 's/^  fixes: [0-9]+ in the file, ([0-9]+) applied.*/\1/p' "$dir/run.log")
[ "${applied:-0}" -ge 3 ] || fail "only ${applied:-0} fixes applied"
(cd "$dir/rec" && "$@" replay --imu imu.csv --format csv --fixes fixes.csv --method eskf --out replayed.csv --quiet \
  > ../replay.log 2>&1) || fail "the replay of the record failed"
cmp <(grep -v '^#' "$dir/rec/solution.csv") <(grep -v '^#' "$dir/rec/replayed.csv") \
  || fail "the record does not replay to the live solution"
rows=$(grep -vc '^#' "$dir/rec/solution.csv")
[ "$rows" -ge 700 ] || fail "only $rows solution rows in 8 s at 100 Hz"

# The live phone link: the walk streamed as a phone would (irbnav IMU CSV lines over a socket, a corrupt line
# every 50 samples, the stream cut every 37 bytes across lines as a TCP relay would), navigated as it arrives
# with stream lags taken off; the corrupt lines counted and skipped; the record bit for bit.
"$@" run --phone-listen "unix:$dir/phone.sock" --key "$dir/fix.key" --fix-listen "" --fix-socket "unix:$dir/fix2.sock" \
  --accel-lag-ms 15 --gyro-lag-ms 20 --method eskf --duration 6 --record "$dir/rec3" --quiet > "$dir/run3.log" 2>&1 &
run_pid=$!
pids+=($run_pid)
for _ in $(seq 200); do [ -S "$dir/phone.sock" ] && [ -S "$dir/fix2.sock" ] && break; sleep 0.05; done
[ -S "$dir/phone.sock" ] || fail "irbnav run did not open its phone socket"
"$@" send-imu --imu "$dir/walk/imu.csv" --to "unix:$dir/phone.sock" --corrupt-every 50 --chunk-bytes 37 --quiet > "$dir/send-imu.log" 2>&1 &
imu_pid=$!
pids+=($imu_pid)
"$@" send-fix --fixes "$dir/fixes.csv" --key "$dir/fix.key" --to "unix:$dir/fix2.sock" --start-at-s 0 --quiet \
  > "$dir/send2.log" 2>&1 || fail "irbnav send-fix failed"
wait "$run_pid" || fail "irbnav run on the phone stream failed"
kill "$imu_pid" 2>/dev/null
grep -q "the phone stream on unix:" "$dir/run3.log" || fail "the run does not say where its samples came from"
grep -q "stream lags taken off: accelerometer 15.0 ms, gyroscope 20.0 ms" "$dir/run3.log" \
  || fail "the run does not say which stream lags it took off"
n3=$(sed -nE 's/^  phone stream: .* ([0-9]+) IMU samples;.*/\1/p' "$dir/run3.log")
bad3=$(sed -nE 's/.* ([0-9]+) bad numbers.*/\1/p' "$dir/run3.log")
[ "${n3:-0}" -ge 400 ] || fail "only ${n3:-0} samples from the phone stream in 6 s"
[ "${bad3:-0}" -ge 5 ] || fail "the corrupt lines were not counted (${bad3:-0})"
(cd "$dir/rec3" && "$@" replay --imu imu.csv --format csv --fixes fixes.csv --method eskf --out replayed.csv --quiet \
  > ../replay3.log 2>&1) || fail "the replay of the phone stream's record failed"
cmp <(grep -v '^#' "$dir/rec3/solution.csv") <(grep -v '^#' "$dir/rec3/replayed.csv") \
  || fail "the phone stream's record does not replay to the live solution"

# SIGTERM: a clean stop, the summary printed, the record complete and replayable.
"$@" run --imu "$dir/walk/imu.csv" --key "$dir/fix.key" --fix-listen "" --record "$dir/rec2" --quiet \
  > "$dir/run2.log" 2>&1 &
run_pid=$!
pids+=($run_pid)
sleep 3
kill -TERM "$run_pid"
wait "$run_pid" || fail "irbnav run did not stop cleanly on SIGTERM"
grep -q "stopped by the user" "$dir/run2.log" || fail "no summary after SIGTERM"
grep -q "^replay: " "$dir/rec2/session.txt" || fail "the record has no session.txt after SIGTERM"
echo "run_recording.sh: ok: $applied fixes applied, the record's $rows rows replay bit for bit; the phone stream's $n3 samples too ($bad3 corrupt lines skipped); SIGTERM stops cleanly"
