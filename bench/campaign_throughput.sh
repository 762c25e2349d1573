#!/bin/sh
# Runs per second of one `obsctl campaign` process (docs/benchmarks.md, "obsctl
# campaign"): the robot's design, RUNS runs of SECONDS simulated seconds each, starts in
# [-1, 1]^4, stiffness and gamma mismatch, every scenario, for each backend given. Prints
# per backend the process's wall and CPU (user + sys, its compiler children included) and
# runs/s per core from the CPU time, once with the loop's compile and once without (the
# same shard again after deleting its records: the compile is the only other cost).
# Backend simavr (the firmware under simavr) draws each mismatch at two levels, so four
# plants and four firmware builds: it prints the first pass (the builds and the runs) and a
# second over the same builds after deleting the records (the runs alone), and from the two
# the CPU of one build. Its runs are fewer (--simavr-runs, default 20).
#
#   bench/campaign_throughput.sh [--obsctl build/obsctl] [--runs 400] [--simavr-runs 20] [--seconds 10] BACKEND...
set -eu
obsctl=build/obsctl
runs=400
simavr_runs=20
seconds=10
while [ $# -gt 0 ]; do
  case "$1" in
    --obsctl) obsctl=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --simavr-runs) simavr_runs=$2; shift 2 ;;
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
  n=$runs
  levels=0
  if [ "$backend" = simavr ]; then n=$simavr_runs; levels=2; fi
  cat > "$work/c-$backend.toml" <<CAMPAIGN
spec = "$root/specs/flexible_joint.toml"
runs = $n
seed = 1
seconds = $seconds
backend = "$backend"
[x0]
box = [[-1, 1], [-1, 1], [-1, 1], [-1, 1]]
[[mismatch]]
name = "stiffness"
entries = ["A[2,1]", "A[2,3]", "A[4,3]"]
uniform = [-0.3, 0.3]
levels = $levels
[[mismatch]]
parameter = "gamma"
uniform = [-0.5, 0.5]
levels = $levels
[noise]
scenarios = ["clean", "sine140", "sine240", "sweep"]
CAMPAIGN
  if [ "$backend" = simavr ]; then
    # One build: run 0 alone with no firmware built, then again over its build.
    for pass in cold warm; do
      /usr/bin/time -f "%e %U %S" -o "$work/t-$pass" "$obsctl" campaign "$work/c-$backend.toml" --gains "$work/gains/gains.json" \
        --run 0 --builds "$work/b0" > /dev/null
    done
    # The runs: every plant built first (untimed), then the shard timed over those builds.
    "$obsctl" campaign "$work/c-$backend.toml" --gains "$work/gains/gains.json" -o "$work/r-$backend" > "$work/log1"
    rm -r "$work/r-$backend/runs"
    /usr/bin/time -f "%e %U %S" -o "$work/t2" "$obsctl" campaign "$work/c-$backend.toml" --gains "$work/gains/gains.json" \
      -o "$work/r-$backend" > "$work/log2"
    builds=$(sed -n 's/^campaign: firmware: \([0-9]*\) built.*/\1/p' "$work/log1")
    cat "$work/t-cold" "$work/t-warm" "$work/t2" | awk -v n="$n" -v s="$seconds" -v k="$builds" '
      NR == 1 { cold = $2 + $3 } NR == 2 { warm = $2 + $3 }
      NR == 3 { w = $1; c = $2 + $3
        printf "simavr %d runs of %g s over %d built plants: wall %.2f s, cpu %.2f s (%.2f runs/s per core, %.3f cpu-s a run); one firmware build %.2f cpu-s (one run alone: %.2f cpu-s with its build, %.2f over it)\n",
               n, s, k, w, c, n / c, c / n, cold - warm, cold, warm }'
    continue
  fi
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
