#!/bin/sh
# A rate the step cannot sustain is refused at build time, with the measured budget in
# the message, and no firmware is left behind. 20 kHz is an 800-cycle tick (640 for the
# step and its interrupts): no step of the robot fits that, fast or float.
#
# usage: rate_refused.sh SOURCE_DIR OBSCTL WORK_DIR
set -u
src=$1
obsctl=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
sed 's/^rate_hz = .*/rate_hz = 20000/' "$src/specs/flexible_joint.toml" > "$work/spec.toml"
grep -q '^rate_hz = 20000' "$work/spec.toml" || { echo "could not set rate_hz in the spec copy"; exit 1; }
if make --no-print-directory -f "$src/Makefile.avr" OBSCTL="$obsctl" BUILD_DIR="$work/build" \
     SPEC="$work/spec.toml" > "$work/make.log" 2>&1; then
  echo "the build at 20 kHz succeeded; it must be refused"
  exit 1
fi
cat "$work/make.log" | grep -v '^avr-gcc' | tail -3
grep -q 'error: firmware.rate_hz = 20000 is more than this step can sustain: the step and its interrupts may use 640 cycles (80 % of the 800-cycle tick' "$work/make.log" \
  || { echo "no budget message"; exit 1; }
grep -q 'measured [0-9][0-9]* (worst bare step' "$work/make.log" || { echo "no measured figure in the message"; exit 1; }
if [ -e "$work/build/obsctl_fw.elf" ] || [ -e "$work/build/obsctl_fw.hex" ]; then
  echo "a refused build left a firmware behind"
  exit 1
fi
echo "refused as it should be"
