#!/bin/sh
# A rate the step cannot sustain is refused at build time, with the measured budget in
# the message, and no firmware is left behind: the float step (~12,000 cycles) at 5 kHz,
# whose 3,200-cycle tick leaves it 2,560.
#
# usage: rate_refused.sh SOURCE_DIR OBSCTL WORK_DIR
. "$(dirname "$0")/refused_build.sh"
build_must_fail "$src/specs/flexible_joint.toml" 'firmware.rate_hz=5000 firmware.arithmetic="float"' \
  "the float step's build at 5 kHz"
grep -q 'error: firmware.rate_hz = 5000 is more than this step can sustain (3200-cycle tick at 16000000 Hz)' "$work/make.log" \
  || { echo "no budget message"; exit 1; }
grep -q ' of the 2560 cycles (80 %) the step may use' "$work/make.log" || { echo "no 80 % budget in the message"; exit 1; }
grep -q 'measured [0-9][0-9]* (worst bare step' "$work/make.log" || { echo "no measured figure in the message"; exit 1; }
nothing_left obsctl_fw.elf obsctl_fw.hex
