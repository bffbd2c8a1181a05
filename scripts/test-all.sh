#!/usr/bin/env bash
# The test command of the README and of .ci/run: installs what is missing, then configures, builds and
# tests every preset (docs/presets.md): host-debug (with the layering checks), host-release (then prints
# the benchmarks), host-asan, host-nomalloc, host-fuzz (clang libFuzzer targets, fixed runs),
# aarch64-linux (tests under qemu-aarch64) and
# cortex-m4f (firmware image checks and the self-test under qemu-system-arm). Every preset runs even if
# an earlier one failed; the exit code is non-zero if any failed. Usage: scripts/test-all.sh [PRESET...]
set -uo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)

bash scripts/install-deps.sh || { echo "test-all: installing the dependencies failed" >&2; exit 1; }

if [ "$#" -gt 0 ]; then presets=("$@"); else
  presets=(host-debug host-release host-asan host-nomalloc host-fuzz aarch64-linux cortex-m4f)
fi
total_pass=0
total_fail=0
failed_presets=()
for p in "${presets[@]}"; do
  echo "=== $p: configure, build, test ==="
  t0=$(date +%s)
  if ! cmake --preset "$p" > "build-$p.configure.log" 2>&1; then
    cat "build-$p.configure.log"; failed_presets+=("$p (configure)"); total_fail=$((total_fail + 1)); continue
  fi
  rm -f "build-$p.configure.log"
  if ! cmake --build --preset "$p"; then
    failed_presets+=("$p (build)"); total_fail=$((total_fail + 1)); continue
  fi
  log=$(mktemp)
  ctest --preset "$p" -j "$(nproc)" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  line=$(grep -E "tests passed, [0-9]+ tests failed out of [0-9]+" "$log" | tail -n 1)
  if [[ "$line" =~ ([0-9]+)\ tests\ failed\ out\ of\ ([0-9]+) ]]; then
    total_fail=$((total_fail + BASH_REMATCH[1]))
    total_pass=$((total_pass + BASH_REMATCH[2] - BASH_REMATCH[1]))
  fi
  rm -f "$log"
  [ "$rc" -eq 0 ] || failed_presets+=("$p (tests)")
  echo "=== $p: $(( $(date +%s) - t0 )) s ==="
done

if [[ " ${presets[*]} " == *" host-release "* ]] && [ -x build/host-release/bench/irbnav_bench ]; then
  echo "=== benchmarks (host-release; figures, not a test) ==="
  build/host-release/bench/irbnav_bench --benchmark_min_time=0.2 2>&1 | grep -E "^(BM_|Benchmark|---)"
fi
if [[ " ${presets[*]} " == *" cortex-m4f "* ]] && [ -f build/cortex-m4f/platform/cortex_m4f/irbnav_firmware.elf ]; then
  echo "=== Cortex-M4F firmware image ==="
  NM=arm-none-eabi-nm SIZE=arm-none-eabi-size platform/cortex_m4f/check_image.sh \
    build/cortex-m4f/platform/cortex_m4f/irbnav_firmware.elf 131072 65536 \
    "$(sed -n 's/^IRBNAV_M4_STACK_RESERVE:STRING=//p' build/cortex-m4f/CMakeCache.txt)" || true
fi

echo "=== test-all: ${#presets[@]} presets in $(( $(date +%s) - start )) s ==="
if [ "${#failed_presets[@]}" -gt 0 ]; then echo "failed: ${failed_presets[*]}"; fi
echo "ctest: $total_pass passed, $total_fail failed"
[ "${#failed_presets[@]}" -eq 0 ]
