#!/bin/bash
# CTest campaign_parallel: the 200-run campaign split into 4 shards by GNU parallel -j2
# (the line of docs/campaigns.md) merges to the one-process summary byte for byte; then a
# run with shard 1 killed mid-way: parallel's joblog marks it failed, the same line again
# (--resume-failed) reruns only that shard, which skips its records, and the merge is again
# the one-process summary. Exit 77 (skipped) without GNU parallel.
# Usage: parallel_test.sh OBSCTL SOURCE_DIR [GAINS.json]
set -uo pipefail
OBSCTL=$1
SOURCE_DIR=$2
GAINS=${3:-}
here=$(dirname "$0")
command -v parallel > /dev/null || { echo "skipped: GNU parallel not found (scripts/install-deps.sh installs it)"; exit 77; }

WORK=$(mktemp -d /tmp/obsctl-parallel-test.XXXXXX)
source "$here/campaign_common.sh"
runner=
cleanup() {
  [ -n "$runner" ] && kill "$runner" 2> /dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT

start=$SECONDS
prepare_reference
echo "reference: $(( SECONDS - start )) s"

# The docs' line, with this build's obsctl and the test's gains.
split() {  # split RESULTS
  parallel -j2 --joblog "$1.joblog" --resume-failed \
    "$OBSCTL" campaign "$CAMPAIGN" --gains "$GAINS" -o "$1" --index {} --count "$SHARDS" ::: 0 1 2 3
}

split "$WORK/par" > "$WORK/par.log" 2>&1 || { cat "$WORK/par.log"; fail "parallel"; }
for s in 0 1 2 3; do
  grep -q "shard $s of 4: 50 run, 0 skipped" "$WORK/par.log" || { cat "$WORK/par.log"; fail "shard $s"; }
done
check_merged "$WORK/par"
echo "split merged: $(( SECONDS - start )) s"

# Shard 1 killed at its first record (the process whose command line names this test's
# own results folder and shard): parallel records it as failed.
killed=
for attempt in 1 2 3; do
  dir=$WORK/killed-$attempt
  split "$dir" > "$dir.log" 2>&1 &
  runner=$!
  for _ in $(seq 1 6000); do
    [ "$(records_of_shard "$dir" 1)" -ge 1 ] && break
    sleep 0.005
  done
  victim=$(pgrep -f -- "-o $dir --index 1 --count $SHARDS" | head -1)
  [ -n "$victim" ] && kill -KILL "$victim"
  wait "$runner"
  runner=
  have=$(records_of_shard "$dir" 1)
  if [ -n "$victim" ] && [ "$have" -ge 1 ] && [ "$have" -lt 50 ]; then killed=$dir; break; fi
  echo "attempt $attempt: shard 1 had $have of its 50 records when it was killed; again"
done
[ -n "$killed" ] || fail "shard 1 was never killed mid-way"
echo "shard 1 killed after $have of its 50 runs"
"$OBSCTL" campaign "$CAMPAIGN" --gains "$GAINS" --merge -o "$killed" > /dev/null 2>&1
[ $? -eq 2 ] || fail "the merge of an incomplete campaign did not exit 2"

split "$killed" > "$killed.resume.log" 2>&1 || { cat "$killed.resume.log"; fail "the resumed parallel"; }
grep -q "shard 1 of 4: $(( 50 - have )) run, $have skipped" "$killed.resume.log" ||
  { cat "$killed.resume.log"; fail "the resumed shard did not run exactly the missing runs"; }
grep -q "shard [023] of 4" "$killed.resume.log" && { cat "$killed.resume.log"; fail "--resume-failed reran a shard that had finished"; }
check_merged "$killed"
echo "ok: resume ran $(( 50 - have )) runs, skipped $have, nothing counted twice"
