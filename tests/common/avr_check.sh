#!/bin/sh
# Builds the protocol sources with avr-gcc (warnings are errors), prints their
# code size, then runs tests/common/avr/xcheck.c under simavr and on the host
# and diffs the two outputs: CRC (avr-libc's inline asm vs the host loop, for
# every (crc, byte) pair), frame bytes and parse results must be identical.
#
# usage: avr_check.sh SOURCE_DIR WORK_DIR [HOST_CC]
set -eu
src=$1
work=$2
host_cc=${3:-cc}
proto=$src/common/protocol
mkdir -p "$work"

for f in "$proto"/*.c; do
  o=$work/$(basename "$f" .c).o
  avr-gcc -mmcu=atmega328p -Os -std=c11 -Wall -Wextra -Wpedantic -Wshadow -Werror -c "$f" -o "$o"
done
avr-size "$work"/obsctl_*.o

enc=$src/tests/common/protocol
avr-gcc -mmcu=atmega328p -Os -std=c11 -Wall -Wextra -Werror -I"$src/common" -I"$enc" \
  -o "$work/xcheck.elf" "$src/tests/common/avr/xcheck.c" "$proto"/*.c "$enc"/*.c
"$host_cc" -O2 -std=c11 -Wall -Wextra -Werror -I"$src/common" -I"$enc" \
  -o "$work/xcheck_host" "$src/tests/common/avr/xcheck.c" "$proto"/*.c "$enc"/*.c

sh "$(dirname "$0")/avr_diff.sh" "$work" "$work/xcheck.elf" "$work/xcheck_host" "obsctl xcheck" 1
