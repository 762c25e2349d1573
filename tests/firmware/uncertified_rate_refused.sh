#!/bin/sh
# A rate the gains' sampled-data certificate does not cover is refused at build time, with
# the certified range named, and no firmware is left behind: Table I's design at
# gamma = 333300 (||L|| ~ 1e8) at the default 1 kHz. Its continuous certificate is proven
# with a relative margin of about 4e-13, below the spec's verify_margin of 1e-9 (synth
# then writes nothing at all); the copy asks for 1e-13, so that synth writes the design
# and the rate rule is what refuses it.
#
# usage: uncertified_rate_refused.sh SOURCE_DIR OBSCTL WORK_DIR
set -u
src=$1
obsctl=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
if make --no-print-directory -f "$src/Makefile.avr" OBSCTL="$obsctl" BUILD_DIR="$work/build" \
     SPEC="$src/specs/table1.toml" SET='parameters.gamma=333300 design.verify_margin=1e-13' > "$work/make.log" 2>&1; then
  echo "the gamma = 333300 build at 1 kHz succeeded; it must be refused"
  exit 1
fi
grep -v '^avr-gcc' "$work/make.log" | tail -3
grep -q 'error: firmware.rate_hz = 1000 Hz is outside the range these gains are certified for: \(certified rates are every rate >= [0-9.e+]* Hz\|no rate up to [0-9.e+]* Hz is certified\)' "$work/make.log" \
  || { echo "no certified range in the message"; exit 1; }
if [ -e "$work/build/obsctl_fw.elf" ] || [ -e "$work/build/obsctl_fw.hex" ] || [ -e "$work/build/rate_certified.txt" ]; then
  echo "a refused build left a firmware or a pass behind"
  exit 1
fi
echo "refused as it should be"
