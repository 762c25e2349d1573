#!/bin/sh
# A rate the step cannot sustain is refused at build time, with the measured budget in
# the message, and no firmware is left behind: the float step (~12,000 cycles) at 5 kHz,
# whose 3,200-cycle tick leaves it 2,560.
#
# usage: rate_refused.sh SOURCE_DIR OBSCTL WORK_DIR
set -u
src=$1
obsctl=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
if make --no-print-directory -f "$src/Makefile.avr" OBSCTL="$obsctl" BUILD_DIR="$work/build" \
     SPEC="$src/specs/flexible_joint.toml" SET='firmware.rate_hz=5000 firmware.arithmetic="float"' > "$work/make.log" 2>&1; then
  echo "the float step's build at 5 kHz succeeded; it must be refused"
  exit 1
fi
cat "$work/make.log" | grep -v '^avr-gcc' | tail -3
grep -q 'error: firmware.rate_hz = 5000 is more than this step can sustain (3200-cycle tick at 16000000 Hz)' "$work/make.log" \
  || { echo "no budget message"; exit 1; }
grep -q ' of the 2560 cycles (80 %) the step may use' "$work/make.log" || { echo "no 80 % budget in the message"; exit 1; }
grep -q 'measured [0-9][0-9]* (worst bare step' "$work/make.log" || { echo "no measured figure in the message"; exit 1; }
if [ -e "$work/build/obsctl_fw.elf" ] || [ -e "$work/build/obsctl_fw.hex" ]; then
  echo "a refused build left a firmware behind"
  exit 1
fi
echo "refused as it should be"
