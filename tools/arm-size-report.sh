#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# usage: arm-size-report.sh SHARED_LIBRARY COST_ELF
# Code size of shared/ on the Cortex-M4: the library as a whole (arm-none-eabi-size), and
# per function, read from the cost image where each computation is linked exactly once.
set -euo pipefail
lib=$1 elf=$2
echo "== shared/ library (arm-none-eabi-size, bytes)"
arm-none-eabi-size -t "$lib" | sed 's/^/  /'
echo "== per function in the Cortex-M4 image (bytes of code or table)"
arm-none-eabi-nm -S --size-sort -C "$elf" |
  awk 'function hex2dec(h,   i, d, v) { v = 0; h = tolower(h);
         for (i = 1; i <= length(h); ++i) { d = index("0123456789abcdef", substr(h, i, 1)) - 1; v = v * 16 + d }
         return v }
       $4 ~ /^headkit::(fx|probe)::/ || $4 ~ /kSinQ31|kAtanBam|^__aeabi_u?ldivmod|^__udivmoddi4/ {
         size = hex2dec($2); name = $4; for (i = 5; i <= NF; ++i) name = name " " $i;
         gsub(/\(anonymous namespace\)::/, "", name); sub(/\(.*/, "", name);
         printf "  %6d  %s\n", size, name;
         if (name !~ /_float$/ && name !~ /probe::baseline/) total += size }
       END { printf "  %6d  total: the fixed-point code, its tables and the 64-bit division it calls\n", total }'
