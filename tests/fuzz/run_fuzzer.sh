#!/bin/sh
# One bounded, reproducible libFuzzer run (CTest fuzz_NAME): RUNS inputs from seed 1,
# starting from the seed corpus and an empty scratch corpus (new inputs go there, not into
# the repository). A crash, a leak, a sanitizer report or an input slower than the timeout
# fails the test and leaves the input in WORK/artifacts/ (docs/fuzzing.md: how to turn it
# into a regression input).
#   run_fuzzer.sh FUZZER WORK RUNS MAX_LEN SEED_DIR...
set -eu
fuzzer=$1
work=$2
runs=$3
max_len=$4
shift 4
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
exec "$fuzzer" -seed=1 -runs="$runs" -max_len="$max_len" -timeout=30 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$work/corpus" "$@"
