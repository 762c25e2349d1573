#!/bin/sh
# The fixed-point primitives (common/loop/obsctl_fixed.h: the AVR's inline assembly
# multiplies and the table sine) against their portable C, which the host reference runs:
# tests/common/avr/fixed_xcheck.c built with avr-gcc and run under simavr, and built on
# the host; the two outputs must be identical.
#
# usage: avr_fixed_check.sh SOURCE_DIR WORK_DIR [HOST_CC]
set -eu
src=$1
work=$2
host_cc=${3:-cc}
mkdir -p "$work"
srcs="$src/tests/common/avr/fixed_xcheck.c $src/common/loop/obsctl_fixed_sin.c"

# -O2 as the firmware: the assembly must hold under the register allocation it gets there.
avr-gcc -mmcu=atmega328p -O2 -std=c11 -Wall -Wextra -Wpedantic -Werror -I"$src/common" -I"$src/tests/common/avr" \
  -o "$work/fixed_xcheck.elf" $srcs
"$host_cc" -O2 -std=c11 -Wall -Wextra -Werror -I"$src/common" -I"$src/tests/common/avr" \
  -o "$work/fixed_xcheck_host" $srcs

"$work/fixed_xcheck_host" > "$work/host.txt"
simavr -m atmega328p -f 16000000 "$work/fixed_xcheck.elf" 2> "$work/avr.raw" > /dev/null
sed -e 's/\x1b\[[0-9;]*m//g' "$work/avr.raw" | sed -n '/^obsctl fixed xcheck\.$/,/^end\.$/p' \
  | sed -e 's/\.$//' > "$work/avr.txt"

if [ "$(wc -l < "$work/host.txt")" -lt 100 ]; then
  echo "host output too short" >&2
  exit 1
fi
if diff -u "$work/host.txt" "$work/avr.txt"; then
  echo "AVR and host agree ($(wc -l < "$work/host.txt") lines)"
else
  echo "AVR and host differ" >&2
  exit 1
fi
