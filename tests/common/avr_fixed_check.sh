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

sh "$(dirname "$0")/avr_diff.sh" "$work" "$work/fixed_xcheck.elf" "$work/fixed_xcheck_host" "obsctl fixed xcheck" 100
