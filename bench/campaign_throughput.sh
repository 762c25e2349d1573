#!/bin/sh
# Runs per second of one `obsctl campaign` process (docs/benchmarks.md, "obsctl
# campaign"): the robot's design, RUNS runs of SECONDS simulated seconds each, starts in
# [-1, 1]^4, stiffness and gamma mismatch, every scenario, for each backend given. Prints
# per backend the process's wall and CPU (user + sys, its compiler children included) and
# runs/s per core from the CPU time, once with the loop's compile and once without (the
# same shard again after deleting its records: the compile is the only other cost).
#
#   bench/campaign_throughput.sh [--obsctl build/obsctl] [--runs 400] [--seconds 10] BACKEND...
set -eu
obsctl=build/obsctl
runs=400
seconds=10
while [ $# -gt 0 ]; do
  case "$1" in
    --obsctl) obsctl=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --*) echo "campaign_throughput.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || set -- double float fixed
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$obsctl" synth "$root/specs/flexible_joint.toml" -o "$work/gains" > /dev/null
for backend in "$@"; do
  cat > "$work/c-$backend.toml" <<CAMPAIGN
spec = "$root/specs/flexible_joint.toml"
runs = $runs
seed = 1
seconds = $seconds
backend = "$backend"
[x0]
box = [[-1, 1], [-1, 1], [-1, 1], [-1, 1]]
[[mismatch]]
name = "stiffness"
entries = ["A[2,1]", "A[2,3]", "A[4,3]"]
uniform = [-0.3, 0.3]
[[mismatch]]
parameter = "gamma"
uniform = [-0.5, 0.5]
[noise]
scenarios = ["clean", "sine140", "sine240", "sweep"]
CAMPAIGN
  # A single run first: the compile alone (and, for fixed, the formats' sizing).
  /usr/bin/time -f "%e %U %S" -o "$work/t0" "$obsctl" campaign "$work/c-$backend.toml" --gains "$work/gains/gains.json" \
    --run 0 > /dev/null
  /usr/bin/time -f "%e %U %S" -o "$work/t1" "$obsctl" campaign "$work/c-$backend.toml" --gains "$work/gains/gains.json" \
    -o "$work/r-$backend" > /dev/null
  awk -v b="$backend" -v n="$runs" -v s="$seconds" '
    NR == FNR { w0 = $1; c0 = $2 + $3; next }
    { w = $1; c = $2 + $3
      printf "%-6s %d runs of %g s: wall %.2f s, cpu %.2f s (%.1f runs/s per core); one run with the compile: wall %.2f s, cpu %.2f s; without it %.1f runs/s per core\n",
             b, n, s, w, c, n / c, w0, c0, (c > c0 ? n / (c - c0) : 0) }' "$work/t0" "$work/t1"
done
