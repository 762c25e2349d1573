#!/bin/bash
# CTest campaign_slurm: a one-node Slurm cluster on localhost, started and stopped here.
# The 200-run campaign as an array job of scripts/campaign.sbatch (4 tasks) merges to the
# one-process summary byte for byte; then an array with task 1 killed mid-way: the merge
# refuses the missing runs, task 1 resubmitted alone runs only those and skips the rest,
# and the merge is again the one-process summary. Exit 77 (skipped) without root or the
# Debian packages slurm-wlm and munge. Usage: slurm_test.sh OBSCTL SOURCE_DIR [GAINS.json]
set -uo pipefail
OBSCTL=$1
SOURCE_DIR=$2
GAINS=${3:-}
here=$(dirname "$0")
for tool in munged slurmctld slurmd sbatch squeue scancel; do
  command -v "$tool" > /dev/null || { echo "skipped: $tool not found (scripts/install-deps.sh installs slurm-wlm and munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "skipped: the test's slurmd must run as root"; exit 77; }

WORK=$(mktemp -d /tmp/obsctl-slurm-test.XXXXXX)
source "$here/slurm_cluster.sh"
source "$here/campaign_common.sh"
cleanup() {
  slurm_cluster_stop "$WORK/cluster"
  rm -rf "$WORK"
}
trap cleanup EXIT

# Until no task of job $1 is queued or running (at most 5 minutes).
wait_job() {
  local i
  for i in $(seq 1 1500); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.2
  done
  squeue; fail "job $1 still there after 5 minutes"
}

submit() {  # submit RESULTS ARRAY: prints the job id
  sbatch --parsable --array="$2" --output="$WORK/slurm-%A_%a.out" --export="ALL,OBSCTL=$OBSCTL" \
    "$SOURCE_DIR/scripts/campaign.sbatch" "$CAMPAIGN" "$1" "$SHARDS" --gains "$GAINS"
}

start=$SECONDS
prepare_reference
echo "reference: $(( SECONDS - start )) s"
slurm_cluster_start "$WORK/cluster" || fail "the cluster did not start"
cd "$WORK" || exit 1
echo "cluster up: $(( SECONDS - start )) s"

job=$(submit "$WORK/slurm" 0-3) || fail "sbatch"
wait_job "$job"
for s in 0 1 2 3; do
  grep -q "shard $s of 4: 50 run, 0 skipped" "$WORK/slurm-${job}_$s.out" || { cat "$WORK/slurm-${job}_$s.out"; fail "task $s"; }
done
check_merged "$WORK/slurm"
echo "array merged: $(( SECONDS - start )) s"

# Task 1 stopped (SIGSTOP) at its first record, then killed; a try where it finished
# before the stop is repeated.
killed=
for attempt in 1 2 3; do
  dir=$WORK/killed-$attempt
  job=$(submit "$dir" 0-3) || fail "sbatch"
  for _ in $(seq 1 6000); do
    [ "$(records_of_shard "$dir" 1)" -ge 1 ] && break
    sleep 0.005
  done
  echo "attempt $attempt: task 1 had $(records_of_shard "$dir" 1) records when the stop was sent"
  # The batch step is obsctl itself (the script execs it).
  scancel --batch --signal=STOP "${job}_1" 2> /dev/null
  scancel --signal=KILL "${job}_1" 2> /dev/null
  wait_job "$job"
  have=$(records_of_shard "$dir" 1)
  if [ "$have" -ge 1 ] && [ "$have" -lt 50 ]; then killed=$dir; break; fi
  echo "attempt $attempt: task 1 had $have of its 50 records when it was killed; again"
done
[ -n "$killed" ] || fail "task 1 was never killed mid-way"
echo "task 1 killed after $have of its 50 runs"
for s in 0 2 3; do [ "$(records_of_shard "$killed" $s)" -eq 50 ] || fail "task $s did not finish"; done
ls "$killed/runs" | grep -v '^run-[0-9]*\.csv$' && echo "(a temporary file the kill left; the merge ignores it)"
out=$("$OBSCTL" campaign "$CAMPAIGN" --gains "$GAINS" --merge -o "$killed" 2>&1)
code=$?
[ $code -eq 2 ] || { echo "$out"; fail "the merge of an incomplete campaign exited $code, not 2"; }
echo "$out" | grep -q "$(( 50 - have )) of 200 runs have no record" || { echo "$out"; fail "the merge does not name the missing runs"; }
[ ! -e "$killed/summary.md" ] || fail "an incomplete merge wrote a summary"

job=$(submit "$killed" 1) || fail "sbatch"
wait_job "$job"
grep -q "shard 1 of 4: $(( 50 - have )) run, $have skipped" "$WORK/slurm-${job}_1.out" ||
  { cat "$WORK/slurm-${job}_1.out"; fail "the resubmitted task did not run exactly the missing runs"; }
check_merged "$killed"
echo "ok: resume ran $(( 50 - have )) runs, skipped $have, nothing counted twice"
