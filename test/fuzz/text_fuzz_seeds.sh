#!/usr/bin/env bash
# text_fuzz_seeds.sh SHARED_DATA_DIR CORPUS_DIR: the seed corpus of irbnav_text_fuzz (text_fuzz.cpp). Each seed
# is one byte naming the reader, then a file's content: small valid files of each of irbnav's own formats,
# and the first 4 KiB of the shared data's recordings (phone apps, Tyrex sensor files, motion capture CSV and
# MAT, the MIP capture) when ../shared/data is there (said when it is not).
set -euo pipefail
data=$1
out=$2
mkdir -p "$out"
n=0
seed() {  # reader-byte, then the content on stdin
  n=$((n + 1))
  { printf "\\x$(printf %02x "$1")"; head -c 4096; } > "$out/seed-$n"
}
seed 0 <<'CSV'
# fixes
t_capture_s,t_arrival_s,e_m,n_m,u_m,qw,qx,qy,qz,sigma_pos_m,sigma_att_rad
0.000000,2.000000,0.0,0.008415,1.3,0.994191561,0.009151800,0.107051415,0.006275352,0.3,0.017
1.000000,3.000000,1.5,0.2,1.3,,,,,0.3,
CSV
seed 1 <<'CSV'
t_s,e_m,n_m,u_m,qw,qx,qy,qz
0.000000,0.0,0.0,1.3,1,0,0,0
0.010000,0.01,0.0,1.3,0.9999,0.01,0,0
CSV
seed 2 <<'CSV'
t_s,e_m,n_m,u_m,qw,qx,qy,qz,ve_mps,vn_mps,vu_mps,fix_age_s,status
0.000000,,,,,,,,,,,,initialising
0.010000,0.1,0.2,1.3,1.000000000,0.000000000,0.000000000,0.000000000,1.0,0.0,0.0,0.010000,tracking
CSV
seed 2 <<'CSV'
t_s,e_m,n_m,u_m,qw,qx,qy,qz,ve_mps,vn_mps,vu_mps,fix_age_s,r95_m,status
0.000000,,,,,,,,,,,,,initialising
0.010000,0.1,0.2,1.3,1.000000000,0.000000000,0.000000000,0.000000000,1.0,0.0,0.0,0.010000,0.8125,tracking
CSV
seed 3 <<'CSV'
t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps
0.000000,0.1,0.2,9.8,0.01,0.02,0.03
0.010000,0.1,0.2,9.8,0.01,0.02,0.03
CSV
seed 9 <<'CSV'
t_s,x_mm,y_mm,z_mm,r0,r1,r2,r3,r4,r5,r6,r7,r8
0.0000,1000,2000,1300,1,0,0,0,1,0,0,0,1
0.0100,1001,2000,1300,1,0,0,0,1,0,0,0,1
CSV
seed 11 <<'CSV'
t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps
0.000000,0.1,0.2,9.8,0.01,0.02,0.03
CSV
if [ -n "$data" ] && [ -d "$data" ]; then
  pf=$data/phone-formats
  for f in "$pf"/androsensor/*.csv; do [ -f "$f" ] && seed 4 < "$f"; done
  for f in "$pf"/sensorlog/*.csv; do [ -f "$f" ] && seed 5 < "$f"; done
  for f in "$pf"/sensorlogger*/*.csv; do [ -f "$f" ] && seed 6 < "$f"; done
  for f in "$pf"/phyphox/*.csv; do [ -f "$f" ] && seed 7 < "$f"; done
  for f in "$pf"/*/*.csv; do [ -f "$f" ] && seed 3 < "$f"; done
  walk=$(ls -d "$data"/tyrex/ios/* 2>/dev/null | head -n 1)
  if [ -n "$walk" ]; then
    { head -c 2048 "$walk/accelerometer.txt"; head -c 2048 "$walk/gyroscope.txt"; } | seed 8
  fi
  csv=$(ls "$data"/tyrex/qualisys-csv/* 2>/dev/null | head -n 1)
  [ -n "$csv" ] && seed 9 < "$csv"
  mat=$(ls "$data"/tyrex/qualisys/*.mat 2>/dev/null | head -n 1)
  if [ -n "$mat" ]; then seed 10 < "$mat"; seed 9 < "$mat"; fi
  [ -f "$data/microstrain/mip_data.bin" ] && seed 3 < "$data/microstrain/mip_data.bin"
else
  echo "text_fuzz_seeds: no shared data at '${data}': seeds of irbnav's own formats only"
fi
echo "text_fuzz_seeds: $n seeds in $out"
