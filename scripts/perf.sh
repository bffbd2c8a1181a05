#!/usr/bin/env bash
# perf.sh [--quick]: prints the speed figures of docs/navigator.md ("Speed"), from the project's own programs.
#  1. Instructions, counted by callgrind (deterministic: the same on any idle or busy x86-64 machine with the
#     same compiler), of each hot path run once by build/host-release/bench/irbnav_instruction_counts:
#     the GX3-35 receive path and its framing alone per packet (the real capture, 256-byte chunks), a strapdown
#     step, and the error-state filter's predict per sample (float and double; eskf-ped's sources in float).
#  2. `irbnav replay` of one simulated hour as a user runs it (a 100 Hz GX3-35 capture from `irbnav sim`, IRB-like
#     fixes every 1 s, 2 s late, 0.3 m and 1 deg), wall time of the whole process, median of 5 runs, for
#     --method dabove and eskf-ped, writing the trajectory file and without output; as real-time factors.
#     --quick: one run each instead of five. Time depends on the machine and its load: run it idle.
# Needs valgrind (scripts/install-deps.sh installs it) and ../shared/data for the capture.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=5
[ "${1:-}" = "--quick" ] && runs=1
command -v valgrind > /dev/null || { echo "perf.sh: valgrind not found (bash scripts/install-deps.sh)" >&2; exit 1; }
cmake --preset host-release > /dev/null
cmake --build --preset host-release --target irbnav irbnav_instruction_counts > /dev/null
counts=build/host-release/bench/irbnav_instruction_counts
irbnav=build/host-release/tools/irbnav/irbnav
out=build/perf
mkdir -p "$out"

echo "instructions (valgrind --tool=callgrind, $(valgrind --version), $(c++ --version | head -1)):"
for c in mip framing strapdown-double strapdown-float predict-double predict-float predict-ped-float; do
  printed=$(valgrind --tool=callgrind --collect-atstart=no "--toggle-collect=*measure*" \
    --callgrind-out-file="$out/callgrind.$c" "$counts" "$c" 2> "$out/valgrind.$c.log")
  units=$(echo "$printed" | awk '{ print $2 }')
  unit=$(echo "$printed" | awk '{ print $3 }')
  ir=$(awk '/^summary:/ { print $2 }' "$out/callgrind.$c")
  [ -n "$ir" ] && [ -n "$units" ] && [ "$units" -gt 0 ] || { echo "perf.sh: no count for $c ($out/valgrind.$c.log)" >&2; exit 1; }
  awk -v c="$c" -v ir="$ir" -v n="$units" -v u="$unit" 'BEGIN { printf "  %-18s %8.0f instr/%s  (%d %ss, %d instructions)\n", c, ir / n, u, n, u, ir }'
done

echo "irbnav replay of one simulated hour, wall time of the process, median of $runs:"
if [ ! -s "$out/hour/imu.bin" ]; then
  "$irbnav" sim --out "$out/hour" --duration 3600 --seed 1 > /dev/null
fi
[ -s "$out/hour/fixes-1s-2s.csv" ] || "$irbnav" fixes --truth "$out/hour/truth.csv" --interval 1 --latency 2 \
  --sigma-pos 0.3 --sigma-att-deg 1 --seed 1 --out "$out/hour/fixes-1s-2s.csv" > /dev/null
span_s=$(awk -F, '!/^#/ && NR > 1 && $1 ~ /^[-0-9]/ { if (first == "") first = $1; last = $1 } END { print last - first }' \
  "$out/hour/truth.csv")
for method in dabove eskf-ped; do
  for output in file none; do
    times=()
    for ((i = 0; i < runs; ++i)); do
      args=(replay --imu "$out/hour/imu.bin" --fixes "$out/hour/fixes-1s-2s.csv" --method "$method" --quiet)
      [ "$output" = file ] && args+=(--out "$out/hour/traj-$method.csv")
      t0=$(date +%s.%N)
      "$irbnav" "${args[@]}" > "$out/replay-$method-$output.log"
      t1=$(date +%s.%N)
      times+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.4f", b - a }')")
    done
    median=$(printf '%s\n' "${times[@]}" | sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
    awk -v m="$method" -v o="$output" -v t="$median" -v s="$span_s" \
      'BEGIN { printf "  %-9s %-22s %7.3f s  %7.0f x real time\n", m, (o == "file" ? "writing the trajectory" : "no output"), t, s / t }'
  done
done
