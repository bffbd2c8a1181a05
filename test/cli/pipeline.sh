#!/usr/bin/env bash
# pipeline.sh IRBNAV...: the user's whole path through the command line on a simulated walk, with every exit
# code and the key lines checked: sim -> fixes (from the truth) -> replay (MIP capture and CSV) -> eval (text,
# JSON, SVG) -> table; then the errors a user meets (a malformed fixes file, an option that needs what the
# input lacks) with their messages. IRBNAV may be prefixed by an emulator (qemu-aarch64).
set -u
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "pipeline.sh: $*"; exit 1; }
expect() {  # expect RC REGEX ARGS...
  local want=$1 re=$2; shift 2
  local out rc
  out=$("$@" 2>&1); rc=$?
  [ "$rc" -eq "$want" ] || { printf '%s\n' "$out"; fail "exit $rc, expected $want: ${*: -6}"; }
  printf '%s\n' "$out" | grep -qE -- "$re" || { printf '%s\n' "$out"; fail "output does not match /$re/"; }
}
irbnav=("$@")
expect 0 "fixes.csv: 61 fixes" "${irbnav[@]}" sim --out "$dir/w" --duration 60 --sensor galaxy-s5 --seed 3
for f in truth.csv imu.csv imu.bin fixes.csv; do [ -s "$dir/w/$f" ] || fail "sim did not write $f"; done
expect 0 "31 fixes over 60.000 s" "${irbnav[@]}" fixes --truth "$dir/w/truth.csv" --interval 2 --latency 1.5 \
  --jitter 0.5 --sigma-pos 0.3 --sigma-att-deg 1 --seed 7 --out "$dir/f2.csv"
# A service that misjudges its noise: the stated sigma is scaled, and it must stay a plausible one.
expect 0 "31 fixes over 60.000 s" "${irbnav[@]}" fixes --truth "$dir/w/truth.csv" --interval 2 --latency 1.5 \
  --sigma-pos 0.3 --stated-scale 2 --seed 7 --out "$dir/f2s.csv"
grep -q "stated sigma 2 x the noise's" "$dir/f2s.csv" || fail "fixes --stated-scale not said in the file"
awk -F, '!/^#/ && NR > 2 && $10 != 0.6 { bad = 1 } END { exit bad }' "$dir/f2s.csv" || fail "a stated sigma not 0.6 m"
expect 1 "states a position sigma of 0.0002 m, outside 0.001 to 1000 m" "${irbnav[@]}" fixes \
  --truth "$dir/w/truth.csv" --interval 2 --latency 0 --sigma-pos 0.002 --stated-scale 0.1 --out "$dir/f2x.csv"
[ ! -e "$dir/f2x.csv" ] || fail "fixes wrote a file with an implausible stated sigma"
expect 0 "fixes: 31 in the file, [0-9]+ applied, 0 rejected" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" \
  --fixes "$dir/f2.csv" --out "$dir/t.csv" --quiet
expect 0 "decoded: 6001 IMU samples, 6001 device attitudes" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" \
  --fixes "$dir/w/fixes.csv" --drift device --out "$dir/td.csv"
expect 0 "^2D +[0-9.]+ +[0-9.]+ +[0-9.]+" "${irbnav[@]}" eval --truth "$dir/w/truth.csv" --traj "$dir/t.csv" \
  --after 5 --plot "$dir/p.svg" --fixes "$dir/f2.csv"
grep -q "<svg" "$dir/p.svg" || fail "eval --plot wrote no SVG"
expect 0 '"horizontal": \{' "${irbnav[@]}" eval --truth "$dir/w/truth.csv" --traj "$dir/t.csv" --json
# The error by fix age: fixes every 2 s give two 1 s bins; a TUM trajectory has no fix age to bin.
expect 0 "^1 - 2 +[0-9]+ +[0-9.]+ +[0-9.]+" "${irbnav[@]}" eval --truth "$dir/w/truth.csv" --traj "$dir/t.csv" \
  --after 5 --by-fix-age 1
expect 0 '"by_fix_age": \[' "${irbnav[@]}" eval --truth "$dir/w/truth.csv" --traj "$dir/t.csv" --json --by-fix-age 1
# The TUM form (t x y z qx qy qz qw) that evo and the SLAM tools read: eval gives the same figures on both
# forms of one trajectory, and of the reference too; the plot's title names the walk's folder.
expect 0 "trajectory: $dir/t.tum" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" --fixes "$dir/f2.csv" \
  --out "$dir/t.tum" --quiet
grep -q "^# t x y z qx qy qz qw" "$dir/t.tum" || fail "replay --out .tum wrote no TUM header"
awk '!/^#/ && NF != 8 { bad = 1 } END { exit bad }' "$dir/t.tum" || fail "a TUM row without 8 fields"
awk -F, '!/^#/ && NR > 1 && $2 != "" { printf "%s %s %s %s %s %s %s %s\n", $1, $2, $3, $4, $6, $7, $8, $5 }' \
  "$dir/w/truth.csv" | tail -n +2 > "$dir/truth.tum"
csv_2d=$("${irbnav[@]}" eval --truth "$dir/w/truth.csv" --traj "$dir/t.csv" --after 5 | grep "^2D ")
tum_2d=$("${irbnav[@]}" eval --truth "$dir/truth.tum" --traj "$dir/t.tum" --after 5 --plot "$dir/pt.svg" | grep "^2D ")
[ -n "$csv_2d" ] && [ "$csv_2d" = "$tum_2d" ] || fail "eval on the TUM forms: '$tum_2d', on the CSV: '$csv_2d'"
grep -q ">w: t.csv against the reference<" "$dir/p.svg" || fail "the plot's title does not name the walk"
expect 0 "by fix age: no used row has a fix age" "${irbnav[@]}" eval --truth "$dir/truth.tum" --traj "$dir/t.tum" \
  --by-fix-age 1
expect 0 "^# t x y z" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" --fixes "$dir/f2.csv" --out - --out-format tum --quiet
expect 1 "t.csv:[0-9]+: 1 fields, expected 8 .*comma-separated line" "${irbnav[@]}" eval --truth "$dir/w/truth.csv" --traj "$dir/t.csv" \
  --traj-format tum
expect 2 "--out-format: kitti not in" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" --fixes "$dir/f2.csv" \
  --out "$dir/k.txt" --out-format kitti
# The filter's rows carry the 95 % radius, and eval measures what it covers; the paper's method has none.
expect 0 "fixes: 31 in the file" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" --fixes "$dir/f2.csv" --method eskf \
  --out "$dir/te.csv" --quiet
awk -F, '$14 == "tracking" && !($13 > 0) { bad = 1 } END { exit bad }' "$dir/te.csv" || fail "an eskf row without r95_m"
expect 0 "2D error within the 95 % radius \(r95_m\): [0-9.]+ % of [0-9]+ rows" "${irbnav[@]}" eval \
  --truth "$dir/w/truth.csv" --traj "$dir/te.csv" --after 5
# eskf-ped detects the carrying mode and says what it saw; a mode's constraints are checked as they are read.
expect 0 "carrying mode detected \(the constraints by mode\): steady [0-9.]+ %, at the ear [0-9.]+ %, swinging [0-9.]+ %" \
  "${irbnav[@]}" replay --imu "$dir/w/imu.bin" --fixes "$dir/f2.csv" --method eskf-ped --out "$dir/tp.csv" \
  --ped-steady direction-sigma=0.5
expect 2 "'speed=1': expected standstill-std=V, speed-sigma=V or direction-sigma=V" "${irbnav[@]}" replay \
  --imu "$dir/w/imu.bin" --fixes "$dir/f2.csv" --method eskf-ped --ped-swinging speed=1
for bad in 1e300 nan -0.5 1e-30; do
  expect 2 "'direction-sigma=$bad': the value must be 0 \(off\) or a number from 0.001 to 10" "${irbnav[@]}" replay \
    --imu "$dir/w/imu.bin" --fixes "$dir/f2.csv" --method eskf-ped --ped-at-ear "direction-sigma=$bad"
done
# A reference row beyond any working area is refused where it is read (file, line, column).
printf 't_s,e_m,n_m,u_m,qw,qx,qy,qz\n0,0,0,1,1,0,0,0\n0.1,0,0,1e300,1,0,0,0\n' > "$dir/far.csv"
expect 1 "far.csv:3: column 4 'u_m': position beyond ±20000 km" "${irbnav[@]}" steps --imu "$dir/w/imu.csv" \
  --truth "$dir/far.csv"
expect 1 "far.csv:3: column 4 'u_m': position beyond" "${irbnav[@]}" eval --truth "$dir/far.csv" \
  --traj "$dir/tp.csv"
# And a trajectory's rows (a position of 1e300 m squared would make every statistic infinite).
awk -F, 'BEGIN { OFS = "," } !/^#/ && $2 != "" && !done && NR > 100 { $2 = "1e300"; done = 1 } { print }' \
  "$dir/te.csv" > "$dir/tfar.csv"
expect 1 "tfar.csv:[0-9]+: column 2 'e_m': position beyond ±20000 km" "${irbnav[@]}" eval --truth "$dir/w/truth.csv" \
  --traj "$dir/tfar.csv"
awk -F, 'BEGIN { OFS = "," } !/^#/ && $2 != "" && !done && NR > 100 { $10 = "-2e4"; done = 1 } { print }' \
  "$dir/te.csv" > "$dir/tfast.csv"
expect 1 "tfast.csv:[0-9]+: column 10 'vn_mps': velocity beyond" "${irbnav[@]}" eval --truth "$dir/w/truth.csv" \
  --traj "$dir/tfast.csv"
# A NaN is no number in any option (CLI11's range check compares, and a NaN compares false with everything).
for opt in --ped-speed-sigma --ped-learning-max-sigma --ped-gyro-inflation --working-area-km --noise-scale; do
  expect 2 "$opt: Value nan is not a number" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" --fixes "$dir/f2.csv" \
    --method eskf-ped "$opt" nan
done
expect 2 "--interval: Value NaN is not a number" "${irbnav[@]}" fixes --truth "$dir/w/truth.csv" --interval NaN \
  --latency 1 --out "$dir/fn.csv"
expect 2 "--ped-learning-max-sigma: Value 0 not in range" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" \
  --fixes "$dir/f2.csv" --method eskf-ped --ped-learning-max-sigma 0
# The fixes' lever arm: the trajectory is that point's, its header says so; each value checked as it is read.
expect 0 "fixes: 31 in the file" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" --fixes "$dir/f2.csv" --method eskf \
  --out "$dir/tl.csv" --quiet --lever-arm-m 0.05,-0.08,0.01
grep -q "^# position: the fixes' reference point, 0.0500,-0.0800,0.0100 m from the IMU" "$dir/tl.csv" ||
  fail "the lever arm's trajectory does not say which point it is"
cmp -s <(grep -v '^#' "$dir/te.csv") <(grep -v '^#' "$dir/tl.csv") && fail "the lever arm moved nothing"
for bad in nan 1e300 2.5; do
  expect 2 "'$bad': expected a number of metres within -2 to 2" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" \
    --fixes "$dir/f2.csv" --method eskf --lever-arm-m "0,$bad,0"
done
expect 2 "At Most 3 required but received 4" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" --fixes "$dir/f2.csv" \
  --method eskf --lever-arm-m 0,0,0,0
expect 2 "--lever-arm-m applies to --method eskf or eskf-ped" "${irbnav[@]}" replay --imu "$dir/w/imu.bin" \
  --fixes "$dir/f2.csv" --lever-arm-m 0,0,0.1
expect 2 "irbnav run: --lever-arm-m applies to --method eskf or eskf-ped" "${irbnav[@]}" run --imu "$dir/w/imu.csv" \
  --key /no/such.key --method dabove --lever-arm-m 0,0,0.1
grep -v '^#' "$dir/t.csv" | awk -F, 'NR > 1 && $13 != "" { bad = 1 } END { exit bad }' || fail "a dabove row with r95_m"
expect 0 "method hold" "${irbnav[@]}" replay --imu "$dir/w/imu.csv" --fixes "$dir/w/fixes.csv" --method hold \
  --out "$dir/th.csv"
expect 0 "### table-4" "${irbnav[@]}" table --imu "$dir/w/imu.bin" --truth "$dir/w/truth.csv" --intervals 1,5 \
  --csv "$dir/tab.csv"
grep -q "^table-4,1,2D," "$dir/tab.csv" || fail "table --csv lacks the table-4 rows"
expect 0 "6001 samples, db4 level 7" "${irbnav[@]}" denoise --imu "$dir/w/imu.bin" --out "$dir/dn.csv"
expect 0 "fixes: 61 in the file" "${irbnav[@]}" replay --imu "$dir/dn.csv" --fixes "$dir/w/fixes.csv"
expect 0 "\| gx \| .* °/√h \|" "${irbnav[@]}" noise --imu "$dir/w/imu.bin" --plot "$dir/n.svg" --csv "$dir/n.csv"
grep -q "^gz,0.01," "$dir/n.csv" || fail "noise --csv lacks the gz rows"
# Errors: what was wrong, where, and a non-zero exit.
printf '# bad\nt_capture_s,t_arrival_s,e_m,n_m,u_m,qw,qx,qy,qz,sigma_pos_m,sigma_att_rad\n1,2,0,zero,0,,,,,,\n' > "$dir/bad.csv"
expect 1 "bad.csv:3: column 4 'n_m': expected a finite number, found 'zero'" "${irbnav[@]}" replay \
  --imu "$dir/w/imu.csv" --fixes "$dir/bad.csv"
expect 1 "--drift device needs the device's attitude" "${irbnav[@]}" replay --imu "$dir/w/imu.csv" \
  --fixes "$dir/w/fixes.csv" --drift device
expect 0 "denoise db4:7" "${irbnav[@]}" replay --imu "$dir/w/imu.csv" --fixes "$dir/w/fixes.csv" --denoise db4:7 \
  --out "$dir/tdn.csv"
head -3 "$dir/tdn.csv" | grep -q "denoise db4:7" || fail "the denoised trajectory does not say it was denoised"
expect 2 "expected none or dbN:L" "${irbnav[@]}" replay --imu "$dir/w/imu.csv" --fixes "$dir/w/fixes.csv" \
  --denoise db9:7
expect 2 "--fixes is required" "${irbnav[@]}" replay --imu "$dir/w/imu.csv"
expect 1 "/no/such.bin: cannot open: No such file or directory" "${irbnav[@]}" replay --imu /no/such.bin --fixes "$dir/w/fixes.csv"
head -4 "$dir/w/imu.csv" > "$dir/short.csv"
expect 1 "samples: too few for an Allan deviation" "${irbnav[@]}" noise --imu "$dir/short.csv"
expect 2 "--rule fixed needs --fixed-threshold > 0" "${irbnav[@]}" denoise --imu "$dir/w/imu.csv" --rule fixed \
  --out "$dir/x.csv"
expect 1 "denoising needs at least 16 samples" "${irbnav[@]}" denoise --imu "$dir/short.csv" --out "$dir/x.csv"
head -c 5000 "$dir/w/imu.bin" > "$dir/cut.bin"
expect 0 "samples: 86 over" "${irbnav[@]}" replay --imu "$dir/cut.bin" --fixes "$dir/w/fixes.csv"
expect 1 "writing failed" "${irbnav[@]}" replay --imu "$dir/w/imu.csv" --fixes "$dir/w/fixes.csv" --out /dev/full
echo "pipeline.sh: ok"
