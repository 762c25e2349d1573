#!/bin/sh
# The whole fixed-point step on the chip and on the host, bit for bit: the robot spec at
# 5 kHz with firmware.arithmetic = "fixed" through obsctl synth, then
# tests/common/avr/fixed_step_xcheck.c and common/loop built with avr-gcc (run under
# simavr) and with the host compiler against that header; the outputs must be identical.
#
# usage: avr_fixed_step_check.sh SOURCE_DIR WORK_DIR OBSCTL [HOST_CC]
set -eu
src=$1
work=$2
obsctl=$3
host_cc=${4:-cc}
mkdir -p "$work/gen"
"$obsctl" synth "$src/specs/flexible_joint.toml" -o "$work/gen" --set firmware.rate_hz=5000 --set 'firmware.arithmetic="fixed"' \
  > "$work/synth.log"
grep -q '"arithmetic": "fixed"' "$work/gen/firmware.json"

srcs="$src/tests/common/avr/fixed_step_xcheck.c $src/common/loop/*.c"
incs="-I$work/gen -I$src/common -I$src/common/loop -I$src/tests/common/avr"
"$host_cc" -O2 -std=c11 -Wall -Wextra -Werror -ffp-contract=off $incs -o "$work/step_host" $srcs -lm
# An output the step computes and the formula for one computed when read must agree.
"$work/step_host" | grep -qx 'telemetry 0000' || { echo "the step's outputs and obsctl_fx_telemetry_y differ" >&2; exit 1; }
# Plain -O2, and the firmware's own flags (Makefile.avr's OPT_FLAGS): the products read
# memory from asm, so the step's ordering is worth checking under both optimisers.
for flags in "-O2" "-O2 -flto -mstrict-X"; do
  avr-gcc -mmcu=atmega328p $flags -std=c11 -Wall -Wextra -Werror $incs -o "$work/step.elf" $srcs
  echo "avr-gcc $flags:"
  sh "$(dirname "$0")/avr_diff.sh" "$work" "$work/step.elf" "$work/step_host" "obsctl fixed step xcheck" 50
done
