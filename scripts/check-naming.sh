#!/usr/bin/env bash
# check-naming.sh BUILD_DIR: runs clang-tidy's readability-identifier-naming (rules in .clang-tidy, from
# docs/conventions.md) over every first-party translation unit of hal/, core/, drivers/, platform/ and
# tools/ in BUILD_DIR's compile_commands.json (tests are left out: CppUTest's macros generate names).
# Exit 1 on any naming violation.
set -u
build=${1:?usage: check-naming.sh BUILD_DIR}
root=$(cd "$(dirname "$0")/.." && pwd)
db="$build/compile_commands.json"
[ -f "$db" ] || { echo "check-naming: $db not found (configure the preset first)"; exit 2; }
command -v clang-tidy >/dev/null || { echo "check-naming: clang-tidy not installed (scripts/install-deps.sh)"; exit 2; }
files=$(grep -oE '"file": *"[^"]+"' "$db" | sed -E 's/.*"file": *"([^"]+)"/\1/' |
        grep -E "^$root/(hal|core|drivers|platform|tools)/" | grep -E '\.(cpp|c)$' | sort -u)
n=$(echo "$files" | wc -l)
out=$(echo "$files" | xargs -P "$(nproc)" -n 4 clang-tidy -p "$build" --quiet 2>&1)
if echo "$out" | grep -qE "(warning|error):.*readability-identifier-naming"; then
  echo "$out" | grep -E "(warning|error):.*readability-identifier-naming" | sort -u
  echo "check-naming: violations in the $n files checked"
  exit 1
fi
echo "check-naming: ok ($n files)"
