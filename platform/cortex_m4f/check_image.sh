#!/usr/bin/env bash
# check_image.sh ELF FLASH_BUDGET_BYTES RAM_BUDGET_BYTES STACK_RESERVE_BYTES: prints the firmware image's
# size (flash = text + data, RAM = data + bss + the stack reserve) and fails if a heap symbol is linked
# (malloc, free, calloc, realloc, _sbrk and their reentrant forms, operator new/delete) or if a budget is
# exceeded. The self-test image measures the stack's peak against the same reserve.
set -u
elf=$1 flash_budget=$2 ram_budget=$3 stack_reserve=${4:-0}
nm_tool=${NM:-arm-none-eabi-nm}
size_tool=${SIZE:-arm-none-eabi-size}
[ -f "$elf" ] || { echo "check_image: $elf not found"; exit 2; }
read -r text data bss _ < <("$size_tool" -A -d "$elf" >/dev/null && "$size_tool" -B -d "$elf" | tail -n 1)
flash=$((text + data))
ram=$((data + bss + stack_reserve))
echo "image $(basename "$elf"): flash $flash bytes (text $text + data $data), RAM $ram bytes (data $data + bss $bss + stack reserve $stack_reserve)"
heap=$("$nm_tool" "$elf" | awk '{print $NF}' |
  grep -E '^(malloc|free|calloc|realloc|_sbrk|_sbrk_r|_malloc_r|_free_r|_calloc_r|_realloc_r|_Znw.*|_Zna.*|_Zdl.*|_Zda.*)$' | sort -u)
rc=0
if [ -n "$heap" ]; then
  echo "check_image: heap symbols linked into $(basename "$elf"):" $heap
  rc=1
fi
if [ "$flash" -gt "$flash_budget" ]; then echo "check_image: flash $flash > budget $flash_budget"; rc=1; fi
if [ "$ram" -gt "$ram_budget" ]; then echo "check_image: RAM $ram > budget $ram_budget"; rc=1; fi
[ "$rc" -eq 0 ] && echo "check_image: no heap symbols; within budgets (flash $flash_budget, RAM $ram_budget)"
exit $rc
