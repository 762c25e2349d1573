#!/bin/sh
# Instructions executed by `obsctl synth SPEC`, counted by callgrind (deterministic, unlike
# CPU time on a shared machine): the obsctl process itself, and CSDP in each solver child.
# A forked child's callgrind file starts from the parent's count at the fork, so a child is
# counted by CSDP's own entry point, easy_sdp (inclusive), not by its file's total.
#
#   bench/synth_instructions.sh [OBSCTL [SPEC]]   run callgrind (default build/obsctl specs/flexible_joint.toml)
#   bench/synth_instructions.sh --files DIR       count the cg.PID files of an earlier run of
#                                                 valgrind --tool=callgrind --callgrind-out-file=DIR/cg.%p obsctl synth ...
#
# Prints one line per process and the sum; docs/benchmarks.md, "Instructions".
set -eu
work=""
if [ "${1:-}" = "--files" ]; then
  dir=$2
else
  obsctl=${1:-build/obsctl}
  spec=${2:-specs/flexible_joint.toml}
  command -v valgrind >/dev/null || { echo "synth_instructions.sh: valgrind is not installed" >&2; exit 2; }
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  dir=$work
  valgrind --tool=callgrind --callgrind-out-file="$dir/cg.%p" "$obsctl" synth "$spec" -o "$dir/out" >"$dir/log" 2>&1 ||
    { echo "synth_instructions.sh: obsctl synth failed under valgrind:" >&2; tail -5 "$dir/log" >&2; exit 1; }
fi
# The parent has the lowest pid of the run (its children are forked after it).
total=0
first=1
for pid in $(ls "$dir" | sed -n 's/^cg\.\([0-9]*\)$/\1/p' | sort -n); do
  f=$dir/cg.$pid
  if [ "$first" = 1 ]; then
    first=0
    n=$(sed -n 's/^totals: //p' "$f")
    echo "obsctl process: $n"
  else
    n=$(callgrind_annotate --inclusive=yes "$f" 2>/dev/null | sed -n 's/^ *\([0-9,]*\) .*:easy_sdp .*/\1/p' | head -1 | tr -d ,)
    echo "solver child $pid: ${n:-0} (easy_sdp)"
  fi
  total=$((total + ${n:-0}))
done
echo "total: $total"
