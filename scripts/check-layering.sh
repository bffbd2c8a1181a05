#!/usr/bin/env bash
# check-layering.sh [ROOT]: enforces the dependency rules of docs/architecture.md on the source tree.
# Every #include of every layer must be on that layer's allowlist; platform code must not reach into the
# core; only platform/ may name the serial and USB vendor headers; no CMakeLists.txt may set global
# include directories or link libraries; no comment names an issue or a document outside the repository.
# Prints file:line: what and why for each violation; exit 1 if any.
set -u
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root" || { echo "check-layering: cannot enter $root" >&2; exit 2; }

std_common='cstdint|cstddef|array|span|type_traits|limits|utility|cstring|initializer_list|atomic|new'
os_headers='unistd\.h|sys/.*|termios\.h|fcntl\.h|pthread\.h|pty\.h|poll\.h|signal\.h|dlfcn\.h|windows\.h|libudev\.h|time\.h|errno\.h'
vendor_headers='libserialport\.h|libusb\.h|libusb-1\.0/libusb\.h'
hal_types='irbnav/hal/(time|status|imu_sample|absolute_fix|attitude_sample|plausibility)\.hpp'

violations=0
fail() { echo "$1: $2"; violations=$((violations + 1)); }

# includes FILES... -> lines "FILE<TAB>LINE<TAB>HEADER", one grep over all the files (one per file made
# the planted-violation test, which runs this script 16 times, take 90 s).
includes() {
  [ "$#" -gt 0 ] || return 0
  grep -nHE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"][^>"]+[>"]' "$@" 2>/dev/null |
    sed -E 's/^([^:]+):([0-9]+):[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]([^>"]+)[>"].*/\1\t\2\t\3/'
}

sources() { find "$@" -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' -o -name '*.c' \) 2>/dev/null | sort; }

check_allow() {  # layer, allowed-regex, files...
  local layer=$1 allowed=$2; shift 2
  local f line hdr
  while IFS=$'\t' read -r f line hdr; do
    [ -n "$hdr" ] || continue
    if ! [[ "$hdr" =~ ^($allowed)$ ]]; then
      fail "$f:$line" "#include <$hdr> is not allowed in $layer (see docs/architecture.md)"
    fi
  done < <(sources "$@" | { mapfile -t list; includes "${list[@]}"; })
}

check_deny() {  # layer, denied-regex, reason, files...
  local layer=$1 denied=$2 reason=$3; shift 3
  local f line hdr
  while IFS=$'\t' read -r f line hdr; do
    [ -n "$hdr" ] || continue
    if [[ "$hdr" =~ ^($denied)$ ]]; then fail "$f:$line" "#include <$hdr> in $layer: $reason"; fi
  done < <(sources "$@" | { mapfile -t list; includes "${list[@]}"; })
}

# hal: contracts only. No Eigen, no OS, nothing above it.
check_allow "hal/" "$std_common|cmath|irbnav/hal/[a-z0-9_]+\.hpp" hal
# core: Eigen, the hal *types* (not the device interfaces, not the clock), the core itself, a few std
# headers that never allocate or do I/O, and generated constant tables (`name.inc`, beside the source that
# includes them: the wavelet filters of scripts/wavelet_oracle.py).
check_allow "core/" "$std_common|cmath|algorithm|Eigen/[A-Za-z]+|irbnav/core/[a-z0-9_/]+\.hpp|[a-z0-9_]+\.inc|$hal_types" core
# drivers: the hal and drivers only: no Eigen, no core, no OS.
check_allow "drivers/" "$std_common|cmath|algorithm|string_view|charconv|irbnav/hal/[a-z0-9_]+\.hpp|irbnav/drivers/[a-z0-9_/]+\.hpp" drivers
# platform: no core (the board's composition root, platform/cortex_m4f/app, is the one exception).
plat_dirs=$(find platform -mindepth 1 -maxdepth 1 -type d 2>/dev/null | sort)
for d in $plat_dirs; do
  if [ "$d" = platform/cortex_m4f ]; then
    board=$(find "$d" -mindepth 1 -maxdepth 1 -not -name app 2>/dev/null)
    [ -n "$board" ] && check_deny "$d" 'irbnav/core/.*' "platform code must not depend on the core" $board
  else
    check_deny "$d" 'irbnav/core/.*' "platform code must not depend on the core" "$d"
  fi
done
# Vendor and OS headers appear only in platform/.
check_deny "tools/" "$vendor_headers|$os_headers" "OS and vendor headers belong in platform/" tools
check_deny "test/" "$vendor_headers" "the serial and USB libraries are reached through platform/ only" test

# No global include directories or link libraries in any CMake file.
while IFS= read -r f; do
  while IFS=: read -r line _; do
    fail "$f:$line" "global include_directories()/link_libraries(): use target_* with PRIVATE/PUBLIC"
  done < <(grep -nE '^[[:space:]]*(include_directories|link_libraries)[[:space:]]*\(' "$f")
done < <(find . -name CMakeLists.txt -not -path './build/*' -not -path './.git/*' | sort)

# Comments cite docs/, never an issue (closed and gone) nor a document outside the repository (the shared
# notes: their facts are written into docs/); docs/conventions.md.
comment_files() {
  find hal core drivers platform tools test bench cmake -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' \
    -o -name '*.c' -o -name '*.sh' -o -name '*.cmake' -o -name CMakeLists.txt \) 2>/dev/null | sort
}
comment_grep() {  # regex: comment lines matching it, as FILE:LINE:TEXT
  comment_files | { mapfile -t list; [ "${#list[@]}" -gt 0 ] && grep -nHE "(//|#|/\*|^[[:space:]]*\*).*$1" "${list[@]}"; }
}
while IFS=: read -r f line _; do
  fail "$f:$line" "a comment names an issue: cite docs/ instead (docs/conventions.md)"
done < <(comment_grep '\b[Ii]ssues? #?[0-9]')
while IFS=: read -r f line _; do
  fail "$f:$line" "a comment cites a document outside the repository: write its facts into docs/ and cite that"
done < <(comment_grep '\.\./shared/docs/')

if [ "$violations" -gt 0 ]; then
  echo "check-layering: $violations violation(s)"
  exit 1
fi
echo "check-layering: ok ($(sources hal core drivers platform tools | wc -l) files)"
