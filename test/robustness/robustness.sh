#!/usr/bin/env bash
# robustness.sh DIR CASE TOOL... -- IRBNAV...: one case of the robustness suite (docs/formats.md, "Plausibility
# limits"; docs/navigator.md, "Integrity"). `setup` writes the hostile inputs into DIR (a simulated walk and what
# a careless or hostile user makes of it); every other case runs irbnav on one of them and passes when the exit
# code and the message are the expected ones and every file it wrote is clean: UTF-8 text, no control byte, no
# non-finite number (TOOL check). TOOL and IRBNAV may be prefixed by an emulator (qemu-aarch64). A case that
# needs ../shared/data exits 77 (skipped) when it is absent.
set -u
dir=$1 case=$2
shift 2
tool=()
while [ "$#" -gt 0 ] && [ "$1" != "--" ]; do tool+=("$1"); shift; done
shift
irbnav=("$@")
shared=$(cd "$(dirname "$0")/../.." && pwd)/../shared/data
w=$dir/w60
out=$dir/$case
fail() { echo "robustness.sh $case: FAILED: $*"; exit 1; }

# expect RC REGEX CMD...: the exit code and the combined output (in $out.log) must match.
expect() {
  local want=$1 regex=$2
  shift 2
  "$@" > "$out.log" 2>&1
  local rc=$?
  [ "$rc" -eq "$want" ] || { cat "$out.log"; fail "exit code $rc, expected $want: $*"; }
  grep -qE -- "$regex" "$out.log" || { cat "$out.log"; fail "output does not match /$regex/: $*"; }
}
# clean FILE...: every output is text without a control byte or a non-finite number (the log included).
clean() { "${tool[@]}" check "$@" "$out.log" || fail "an output is not clean text"; }
need_shared() { [ -e "$shared/$1" ] || { echo "SKIPPED: $shared/$1 not found (../shared/data is absent)"; exit 77; }; }
replay() { "${irbnav[@]}" replay --quiet "$@"; }

case "$case" in
  setup)
    rm -rf "$dir" && mkdir -p "$dir" || fail "cannot create $dir"
    "${irbnav[@]}" sim --sensor galaxy-s5 --duration 60 --out "$w" > "$dir/sim.log" 2>&1 || fail "irbnav sim failed"
    awk -F, 'BEGIN{OFS=","} NR==3004{$3="1e300"}1' "$w/imu.csv" > "$dir/spike.csv"
    awk -F, 'BEGIN{OFS=","} NR==4003{$2="1e6"}1' "$w/imu.csv" > "$dir/spike_1e6.csv"
    awk -F, 'BEGIN{OFS=","} NR==10{$4="1e300"}1' "$w/fixes.csv" > "$dir/fix_far.csv"
    awk -F, 'BEGIN{OFS=","} NR==10{$10="1e160"}1' "$w/fixes.csv" > "$dir/fix_sigma.csv"
    awk -F, 'BEGIN{OFS=","} NR==10{$10="1e20"}1' "$w/fixes.csv" > "$dir/fix_sigma_float.csv"
    awk -F, 'BEGIN{OFS=","} NR==10{$6=$6*1.004}1' "$w/fixes.csv" > "$dir/fix_q_near.csv"
    awk -F, 'BEGIN{OFS=","} NR==10{$6=$6*1.02}1' "$w/fixes.csv" > "$dir/fix_q_off.csv"
    awk -F, 'BEGIN{OFS=","} NR==500{$0=$0",0.5"}1' "$w/imu.csv" > "$dir/extra_field.csv"
    awk -F, 'BEGIN{OFS=","} NR==2000{$4=20*9.80665}1' "$w/imu.csv" > "$dir/accel_20g.csv"
    tr '\n' '\r' < "$w/imu.csv" > "$dir/cr_only.csv"
    { printf 't_s'; head -c 3000000 /dev/zero | tr '\0' ','; echo; } > "$dir/wide.csv"
    head -c 5000 /dev/urandom > "$dir/junk.bin"
    { head -n 3 "$w/imu.csv"; printf '0.5,\033[31mred\033]0;title\007,0,9.8,0,0,0\n'; } > "$dir/escape.csv"
    (umask 077; printf '%0130d\n' 0 > "$dir/key130")
    "${tool[@]}" mip-beyond-range "$dir/beyond.bin" || fail "robustness_tool mip-beyond-range failed"
    "${tool[@]}" mip-tick-jump "$dir/tick_jump.bin" || fail "robustness_tool mip-tick-jump failed"
    "${tool[@]}" irbcap-time "$dir/t_max.irbcap" 9223372036854775807 || fail "robustness_tool irbcap-time failed"
    "${tool[@]}" irbcap-time "$dir/t_min.irbcap" -9223372036854775808 || fail "robustness_tool irbcap-time failed"
    "${irbnav[@]}" fixes --truth "$w/truth.csv" --interval 0.5 --latency 0 --out "$dir/mip_fixes.csv" > /dev/null 2>&1 \
      || fail "irbnav fixes failed"
    ;;
  imu_spike_skipped)  # §1.1: a 1e300 accelerometer value once wrote 710 rows of stack bytes
    expect 0 "implausible readings skipped: 1 accelerometer beyond" replay --imu "$dir/spike.csv" --fixes "$w/fixes.csv" --out "$out.csv"
    clean "$out.csv"
    ;;
  imu_spike_eskf)  # §1.2: one row of 1e6 m/s² once gave 58 km of error, still "tracking"
    expect 0 "implausible readings skipped: 1 accelerometer beyond" replay --imu "$dir/spike_1e6.csv" --fixes "$w/fixes.csv" --method eskf --out "$out.csv"
    replay --imu "$w/imu.csv" --fixes "$w/fixes.csv" --method eskf --out "$out.healthy.csv" > /dev/null 2>&1 || fail "replay failed"
    "${irbnav[@]}" eval --truth "$w/truth.csv" --traj "$out.csv" > "$out.eval" 2>&1 || fail "eval failed"
    "${irbnav[@]}" eval --truth "$w/truth.csv" --traj "$out.healthy.csv" > "$out.healthy.eval" 2>&1 || fail "eval failed"
    # The 2D mean error with the spike skipped is the walk's without it (within 5 cm), not kilometres.
    spiked=$(awk '$1 == "2D" { print $2 }' "$out.eval")
    healthy=$(awk '$1 == "2D" { print $2 }' "$out.healthy.eval")
    awk -v a="$spiked" -v b="$healthy" 'BEGIN { exit !(a != "" && a <= b + 0.05) }' \
      || { cat "$out.eval" "$out.healthy.eval"; fail "the spike still throws the estimate off ($spiked m against $healthy m)"; }
    clean "$out.csv" "$out.eval"
    ;;
  fix_far)  # §1.1: a fix at 1e300 m
    expect 1 "fix_far.csv:[0-9]+: column 4 'n_m': expected a position within ±100000 m of the origin" replay --imu "$w/imu.csv" --fixes "$dir/fix_far.csv" --out "$out.csv"
    clean
    ;;
  fix_sigma_huge)  # §1.2: a sigma of 1e160 once gave -nan rows marked tracking
    expect 1 "fix_sigma.csv:[0-9]+: column 10 'sigma_pos_m': expected a position sigma of 0 \(not given\) or 0.001-1000 m" replay --imu "$w/imu.csv" --fixes "$dir/fix_sigma.csv" --method eskf
    clean
    ;;
  fix_sigma_float)  # §1.2: 1e20 in float
    expect 1 "column 10 'sigma_pos_m': expected a position sigma" replay --imu "$w/imu.csv" --fixes "$dir/fix_sigma_float.csv" --method eskf --scalar float
    clean
    ;;
  fix_quaternion)  # §1.7: one quaternion tolerance (1e-2) everywhere: 4e-3 off is renormalised, 2e-2 refused
    expect 0 "fixes: 61 in the file" replay --imu "$w/imu.csv" --fixes "$dir/fix_q_near.csv"
    expect 1 "fix_q_off.csv:10: column 6 'qw': expected a unit quaternion \(w,x,y,z\) within 0.01 of norm 1" replay --imu "$w/imu.csv" --fixes "$dir/fix_q_off.csv"
    clean
    ;;
  mip_beyond_range)  # §1.1: MIP packets with valid checksums and ±3e38 g
    expect 0 "2 accelerometer and 1 gyro readings beyond the sensor's range" replay --imu "$dir/beyond.bin" --format mip --fixes "$dir/mip_fixes.csv" --out "$out.csv"
    expect 0 "197 AHRS, 0 GPS, 0 reply packets accepted; 3 rejected \(.*3 beyond the sensor's range\)" "${irbnav[@]}" decode "$dir/beyond.bin" --csv "$out.decode.csv"
    clean "$out.csv" "$out.decode.csv"
    ;;
  key_130_digits)  # §1.3: a 130-digit key once wrote past the key's bytes
    expect 1 "key130: longer than 128 hex digits" "${irbnav[@]}" run --port /dev/null --fix-listen 127.0.0.1:0 --key "$dir/key130"
    clean
    ;;
  decode_pipe)  # §1.4: decode <(cat f) once lost its first 4,096 bytes
    need_shared microstrain/mip_data.bin
    expect 0 "8384 packets, 0 checksum failures" "${irbnav[@]}" decode <(cat "$shared/microstrain/mip_data.bin")
    clean
    ;;
  replay_pipe)  # §1.4: every reader reads once: the same rows from pipes as from the files
    replay --imu "$w/imu.csv" --fixes "$w/fixes.csv" --out "$out.file.csv" > /dev/null 2>&1 || fail "replay of the files failed"
    expect 0 "samples: 6001 over 60.000 s" replay --imu <(cat "$w/imu.csv") --fixes <(cat "$w/fixes.csv") --out "$out.csv"
    cmp <(grep -v '^#' "$out.file.csv") <(grep -v '^#' "$out.csv") || fail "a pipe gives other rows than the file"
    expect 0 "samples: " replay --imu <(cat "$w/imu.bin") --fixes "$w/fixes.csv"
    clean "$out.csv"
    ;;
  write_full)  # §1.5: failed writes were reported as success
    need_shared microstrain/mip_data.bin
    mip=$shared/microstrain/mip_data.bin
    expect 1 "/dev/full: writing failed \(disk full or output closed\): No space left on device" "${irbnav[@]}" decode "$mip" --csv /dev/full
    expect 1 "/dev/full: writing failed .*No space left on device" "${irbnav[@]}" decode "$mip" --gps-csv /dev/full
    for args in "decode $mip" "eval --truth $w/truth.csv --traj $dir/traj.csv" "eval --json --truth $w/truth.csv --traj $dir/traj.csv" \
                "table --truth $w/truth.csv --imu $w/imu.csv --intervals 2" "noise --imu $w/imu.csv"; do
      replay --imu "$w/imu.csv" --fixes "$w/fixes.csv" --out "$dir/traj.csv" > /dev/null 2>&1
      # shellcheck disable=SC2086
      "${irbnav[@]}" $args > /dev/full 2> "$out.log"
      rc=$?
      [ "$rc" -eq 1 ] || { cat "$out.log"; fail "'$args > /dev/full' exited $rc, expected 1"; }
      grep -q "No space left on device" "$out.log" || { cat "$out.log"; fail "'$args > /dev/full' does not say why"; }
    done
    clean
    ;;
  stdout_data_only)  # §1.5: --out - keeps standard output for the data (the summary once followed the CSV)
    replay --imu "$w/imu.csv" --fixes "$w/fixes.csv" --out - 2> "$out.summary" | "${irbnav[@]}" eval --truth "$w/truth.csv" --traj /dev/stdin > "$out.log" 2>&1 \
      || { cat "$out.log"; fail "replay --out - | eval --traj /dev/stdin failed"; }
    grep -q "samples: 6001" "$out.summary" || fail "the summary is not on standard error"
    grep -qE "^2D " "$out.log" || fail "eval printed no 2D line"
    # Every output that may be '-': standard output then holds that data alone.
    replay --imu "$w/imu.csv" --fixes "$w/fixes.csv" --out "$out.csv" > /dev/null 2>&1 || fail "replay failed"
    "${irbnav[@]}" eval --truth "$w/truth.csv" --traj "$out.csv" --plot - 2> /dev/null > "$out.svg" || fail "eval --plot - failed"
    head -c 4 "$out.svg" | grep -q "<svg" || fail "eval --plot - wrote more than the plot"
    "${irbnav[@]}" table --truth "$w/truth.csv" --imu "$w/imu.csv" --intervals 2 --csv - 2> /dev/null > "$out.table.csv" \
      || fail "table --csv - failed"
    head -n 1 "$out.table.csv" | grep -q "^case,interval_s," || fail "table --csv - wrote more than the CSV"
    "${irbnav[@]}" phone "$w/imu.csv" --csv - 2> /dev/null | head -n 1 | grep -q "^t_s,ax_mps2" || fail "phone --csv - wrote more than the samples"
    clean "$out.summary" "$out.svg" "$out.table.csv"
    ;;
  broken_pipe)  # §1.5: 'replay --out - | head -1' died by SIGPIPE without a word
    replay --imu "$w/imu.csv" --fixes "$w/fixes.csv" --out - 2> "$out.log" | head -n 1 > /dev/null
    rc=${PIPESTATUS[0]}
    [ "$rc" -eq 1 ] || { cat "$out.log"; fail "exit code $rc, expected 1"; }
    grep -q "standard output: writing failed (disk full or output closed): Broken pipe" "$out.log" || { cat "$out.log"; fail "no message"; }
    clean
    ;;
  irbcap_extreme_times)  # §1.6: record times at the int64 limits once wrapped
    expect 1 "offset [0-9]+: record time 9223372036854775807 µs \(expected within ±2\^52 µs\)" "${irbnav[@]}" decode "$dir/t_max.irbcap" --csv "$out.max.csv"
    expect 1 "record time -9223372036854775808 µs \(expected within ±2\^52 µs\)" "${irbnav[@]}" decode "$dir/t_min.irbcap" --csv "$out.min.csv"
    [ "$(grep -vc '^t_meas_us' "$out.max.csv")" -eq 5 ] || fail "not the 5 packets before the corrupt record"
    clean "$out.max.csv" "$out.min.csv"
    ;;
  mip_tick_jump)  # §1.6: a tick jump of 2^31 once gave "-34349.748 s spanned" and a negative real-time factor
    expect 0 "device time: 1\.990 s spanned" "${irbnav[@]}" decode "$dir/tick_jump.bin" --csv "$out.decode.csv"
    grep -q "1 steps back (re-anchored)" "$out.log" || fail "the step back is not counted"
    expect 0 "samples: 200 over 1\.990 s .*" replay --imu "$dir/tick_jump.bin" --format mip --fixes "$dir/mip_fixes.csv" --out "$out.csv"
    grep -qE "real-time factor [0-9]+" "$out.log" || fail "no positive real-time factor"
    clean "$out.csv" "$out.decode.csv"
    ;;
  imu_not_a_file)  # §1.7: a directory and /dev/null were "no such file"; phone on a directory "the file is empty"
    expect 1 ": is a directory \(expected a file\)" replay --imu "$dir" --fixes "$w/fixes.csv"
    expect 1 "/dev/null: the file is empty \(expected a header line\)" replay --imu /dev/null --fixes "$w/fixes.csv"
    expect 1 ": is a directory \(expected a file\)" "${irbnav[@]}" phone "$dir"
    expect 1 ": is a directory \(expected a file\)" replay --imu "$w/imu.csv" --fixes "$dir"
    clean
    ;;
  imu_fifo)  # §1.7: a FIFO was "no such file"
    rm -f "$out.fifo" && mkfifo "$out.fifo" || fail "mkfifo failed"
    cat "$w/imu.csv" > "$out.fifo" &
    expect 0 "merged: 6001 IMU samples" replay --imu "$out.fifo" --fixes "$w/fixes.csv"
    wait
    clean
    ;;
  cr_line_ends)  # §1.7: CR-only line ends were "no header line"
    expect 0 "merged: 6001 IMU samples" replay --imu "$dir/cr_only.csv" --fixes "$w/fixes.csv" --out "$out.csv"
    clean "$out.csv"
    ;;
  wide_line)  # §1.7: a line of millions of columns was "160 fields"
    expect 1 "wide.csv:1: a line of more than 65536 bytes" replay --imu "$dir/wide.csv" --fixes "$w/fixes.csv"
    clean
    ;;
  mip_junk)  # §1.7: junk read as MIP said "the IMU input holds no sample" without naming the file
    expect 1 "junk.bin: no IMU sample in it, read as mip \(expected MIP packets starting 75 65" replay --imu "$dir/junk.bin" --format mip --fixes "$w/fixes.csv"
    clean
    ;;
  escape_in_message)  # §1.7: messages echoed terminal escape sequences from input files
    expect 1 "escape.csv:4: column 2 'ax_mps2': expected a number, found '\\\\x1b\[31mred\\\\x1b\]0;title\\\\x07'" replay --imu "$dir/escape.csv" --fixes "$w/fixes.csv"
    clean
    ;;
  extra_field)  # §1.7: an IMU row with an extra field was accepted and not counted
    expect 1 "extra_field.csv:500: 8 fields, expected at most 7 \(the header's columns\)" replay --imu "$dir/extra_field.csv" --fixes "$w/fixes.csv"
    clean
    ;;
  limits_options)  # §2: the working area and the range margin are the user's to widen, the defaults documented
    expect 1 "fixes.csv:[0-9]+: column [34] '[en]_m': expected a position within ±5 m of the origin" replay --imu "$w/imu.csv" --fixes "$w/fixes.csv" --working-area-km 0.005
    expect 0 "implausible readings skipped: 1 accelerometer beyond ±194.2 m/s²" replay --imu "$dir/accel_20g.csv" --fixes "$w/fixes.csv"
    expect 0 "implausible readings skipped: 0 accelerometer beyond ±211.8 m/s²" replay --imu "$dir/accel_20g.csv" --fixes "$w/fixes.csv" --range-margin 1.2
    clean
    ;;
  *) fail "no such case (see robustness.sh)" ;;
esac
echo "robustness.sh $case: ok"
