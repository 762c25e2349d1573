#!/bin/sh
# A rate the gains' sampled-data certificate does not cover is refused at build time, with
# the certified range named, and no firmware is left behind: Table I's design at
# gamma = 333300 (||L|| ~ 1e8) at the default 1 kHz. Its continuous certificate is proven
# with a relative margin of about 4e-13, below the spec's verify_margin of 1e-9 (synth
# then writes nothing at all); the copy asks for 1e-13, so that synth writes the design
# and the rate rule is what refuses it.
#
# usage: uncertified_rate_refused.sh SOURCE_DIR OBSCTL WORK_DIR
. "$(dirname "$0")/refused_build.sh"
build_must_fail "$src/specs/table1.toml" 'parameters.gamma=333300 design.verify_margin=1e-13' \
  "the gamma = 333300 build at 1 kHz"
grep -q 'error: firmware.rate_hz = 1000 Hz is outside the range these gains are certified for: \(certified rates are every rate >= [0-9.e+]* Hz\|no rate up to [0-9.e+]* Hz is certified\)' "$work/make.log" \
  || { echo "no certified range in the message"; exit 1; }
nothing_left obsctl_fw.elf obsctl_fw.hex rate_certified.txt
