#!/bin/sh
# The common tail of the AVR-vs-host cross-checks: runs HOST_BIN and, under simavr, ELF;
# keeps simavr's echo of the lines from "TITLE." to "end." (decoloured, the final '.'
# dropped) and diffs them against the host's, which must have at least MIN_LINES lines.
#
# usage: avr_diff.sh WORK_DIR ELF HOST_BIN TITLE MIN_LINES
set -eu
work=$1
elf=$2
host_bin=$3
title=$4
min_lines=$5
"$host_bin" > "$work/host.txt"
# simavr echoes UART lines to stderr, coloured and ending in '.'; it exits when the
# program sleeps with interrupts off.
simavr -m atmega328p -f 16000000 "$elf" 2> "$work/avr.raw" > /dev/null
sed -e 's/\x1b\[[0-9;]*m//g' "$work/avr.raw" | sed -n "/^$title\\.\$/,/^end\\.\$/p" \
  | sed -e 's/\.$//' > "$work/avr.txt"
if [ "$(wc -l < "$work/host.txt")" -lt "$min_lines" ]; then
  echo "host output too short" >&2
  exit 1
fi
if diff -u "$work/host.txt" "$work/avr.txt"; then
  echo "AVR and host agree ($(wc -l < "$work/host.txt") lines)"
else
  echo "AVR and host differ" >&2
  exit 1
fi
