#!/usr/bin/env bash
# Proves scripts/check-layering.sh can fail: on a copy of the real tree it must pass, then each planted
# violation (one at a time, on a fresh copy) must make it fail and name the planted file and line.
set -u
src=$(cd "$(dirname "$0")/../.." && pwd)
checker="$src/scripts/check-layering.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fresh() {
  rm -rf "$work/tree" && mkdir -p "$work/tree"
  (cd "$src" && cp -r CMakeLists.txt hal core drivers platform tools test "$work/tree/")
}

fresh
if ! out=$("$checker" "$work/tree"); then
  echo "FAIL: the unmodified tree does not pass:"; echo "$out"; exit 1
fi

passed=0
failed=0
plant() {  # file, line to append, expected message fragment
  fresh
  printf '%s\n' "$2" >> "$work/tree/$1"
  local n
  n=$(wc -l < "$work/tree/$1")
  if out=$("$checker" "$work/tree"); then
    echo "FAIL: planted '$2' in $1 was not detected"; failed=$((failed + 1)); return
  fi
  if ! grep -q "$1:$n: .*$3" <<<"$out"; then
    echo "FAIL: planted '$2' in $1: report does not name $1:$n with '$3':"; echo "$out"
    failed=$((failed + 1)); return
  fi
  echo "ok: $1 <- $2"
  passed=$((passed + 1))
}

plant core/include/irbnav/core/types.hpp '#include <libserialport.h>' 'not allowed in core/'
plant core/src/strapdown.cpp '#include <iostream>' 'not allowed in core/'
plant core/src/gravity.cpp '#include <unistd.h>' 'not allowed in core/'
plant core/src/gravity.cpp '#include "irbnav/hal/byte_stream.hpp"' 'not allowed in core/'
plant core/src/gravity.cpp '#include "irbnav/hal/clock.hpp"' 'not allowed in core/'
plant core/src/gravity.cpp '#include "irbnav/drivers/gx3/tick_unwrapper.hpp"' 'not allowed in core/'
plant hal/include/irbnav/hal/time.hpp '#include <Eigen/Core>' 'not allowed in hal/'
plant hal/include/irbnav/hal/time.hpp '#include <sys/time.h>' 'not allowed in hal/'
plant drivers/gx3/src/tick_unwrapper.cpp '#include "irbnav/core/types.hpp"' 'not allowed in drivers/'
plant drivers/gx3/src/tick_unwrapper.cpp '#include <Eigen/Core>' 'not allowed in drivers/'
plant drivers/gx3/src/tick_unwrapper.cpp '#include <termios.h>' 'not allowed in drivers/'
plant platform/posix/src/clock.cpp '#include "irbnav/core/strapdown.hpp"' 'must not depend on the core'
plant tools/irbnav/main.cpp '#include <libusb.h>' 'belong in platform/'
plant tools/irbnav/main.cpp '#include <unistd.h>' 'belong in platform/'
plant test/CMakeLists.txt 'include_directories(/usr/include)' 'global include_directories'
plant core/src/gravity.cpp '// the gravity model of iss''ue 12' 'a comment names an issue'  # split: this file is checked too
plant test/CMakeLists.txt '# see iss''ue #3' 'a comment names an issue'
plant drivers/gx3/src/tick_unwrapper.cpp '// the wrap (../sha''red/docs/mip-gx3-35.md §6)' 'outside the repository'

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
