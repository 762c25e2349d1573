#!/bin/sh
# The highest rate the hardware-in-the-loop loop sustains with no missed step
# (docs/benchmarks.md, "Hardware in the loop"). For each rate: a copy of SPEC with
# [firmware] rate_hz set to it, obsctl synth, the HIL firmware (make -f Makefile.avr
# HIL=1), then `obsctl hil` for SECONDS, over simavr in this process (--link simavr:
# unpaced, the host answering in zero simulated time) or through `obsctl simavr --pty`
# (--link pty: paced to real time, the host a real process on a pseudo-terminal).
# Prints one line per rate: round trip min/median/max and missed deadlines each side.
#
#   bench/hil_rate.sh [--link simavr|pty] [--obsctl build/obsctl] [--spec FILE] [--seconds 5] RATE...
set -eu
link=simavr
obsctl=build/obsctl
spec=specs/flexible_joint.toml
seconds=5
while [ $# -gt 0 ]; do
  case "$1" in
    --link) link=$2; shift 2 ;;
    --obsctl) obsctl=$2; shift 2 ;;
    --spec) spec=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --*) echo "hil_rate.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: bench/hil_rate.sh [--link simavr|pty] [--obsctl B] [--spec F] [--seconds T] RATE..." >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

for rate in "$@"; do
  dir=$work/$rate
  mkdir -p "$dir"
  # The HIL chip runs the float loop's observer half whatever the spec's arithmetic.
  if ! make --no-print-directory -s -f "$root/Makefile.avr" HIL=1 OBSCTL="$obsctl" SPEC="$spec" \
       SET="firmware.rate_hz=$rate firmware.arithmetic=\"float\"" BUILD_DIR="$dir/fw" > "$dir/make.log" 2>&1; then
    echo "$rate Hz: firmware refused: $(grep -m1 -i error "$dir/make.log")"
    continue
  fi
  case "$link" in
    simavr) target="--simavr $dir/fw/obsctl_fw_hil.elf" ;;
    pty)
      "$obsctl" simavr "$dir/fw/obsctl_fw_hil.elf" --pty --seconds $((seconds * 2 + 10)) > "$dir/pty.log" 2>&1 &
      sim=$!
      for _ in 1 2 3 4 5 6 7 8 9 10; do grep -q '^pty: ' "$dir/pty.log" && break; sleep 0.5; done
      target="--port $(sed -n 's/^pty: //p' "$dir/pty.log")" ;;
    *) echo "hil_rate.sh: --link simavr or pty" >&2; exit 2 ;;
  esac
  # shellcheck disable=SC2086
  if "$obsctl" hil "$dir/fw/gen/spec.toml" --gains "$dir/fw/gen/gains.json" $target --seconds "$seconds" --allow-missed \
       > "$dir/hil.log" 2>&1; then :; fi
  [ "$link" = pty ] && { kill "$sim" 2>/dev/null || true; wait "$sim" 2>/dev/null || true; }
  echo "$rate Hz: $(grep 'round trip' "$dir/hil.log" | sed 's/.*: //'); $(grep 'missed deadlines' "$dir/hil.log" | sed 's/^ *//')"
  grep -q 'missed deadlines' "$dir/hil.log" || sed 's/^/    /' "$dir/hil.log"
  [ "$link" = pty ] && sed -n 's/^/    bridge: /p' "$dir/pty.log" | grep -v 'pty: ' || true
done
