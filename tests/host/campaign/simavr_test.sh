#!/bin/bash
# CTest campaign_simavr: a small campaign on the firmware under simavr (backend = "simavr",
# tests/host/campaign/campaign_simavr.toml) run in one process, split into three shards
# and merged (byte for byte the one-process summary, table, plot data and PNGs), killed
# mid-way and resumed (only the runs without a record run again, the merge is again the
# same), replayed alone (the firmware's first sample is the drawn start, the record the
# shard's), and set beside the host's fixed-point backend on the same draws (the same
# verdicts, times to the band within the firmware's sampling): the start, the amplitude
# and the plant reach the firmware. Every results folder shares one folder of firmware
# builds (--builds), so the four plants are built once.
# Usage: simavr_test.sh OBSCTL SOURCE_DIR
set -uo pipefail
OBSCTL=$1
SOURCE_DIR=$2
CAMPAIGN=$SOURCE_DIR/tests/host/campaign/campaign_simavr.toml
RUNS=12
WORK=$(mktemp -d /tmp/obsctl-simavr-campaign.XXXXXX)
runner=
cleanup() {
  [ -n "$runner" ] && kill "$runner" 2> /dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
campaign() { "$OBSCTL" campaign "$CAMPAIGN" --gains "$WORK/gains/gains.json" --builds "$WORK/builds" "$@"; }
merge() {  # merge DIR: then DIR's outputs against the one-process ones
  campaign --merge -o "$1" > "$1.merge.log" 2>&1 || { cat "$1.merge.log"; fail "merge of $1"; }
  grep -q "merged $RUNS runs" "$1.merge.log" || { cat "$1.merge.log"; fail "merge of $1 did not merge $RUNS runs"; }
  [ "$1" = "$WORK/one" ] && return
  for f in summary.md results.csv convergence_stiffness.csv convergence_gamma.csv convergence_start.csv \
           convergence_mismatch.png convergence_start.png; do
    cmp "$WORK/one/$f" "$1/$f" || fail "$1/$f differs from the one-process $f"
  done
  echo "ok: $1 merged to the one-process summary byte for byte"
}

"$OBSCTL" synth "$SOURCE_DIR/specs/flexible_joint.toml" -o "$WORK/gains" > "$WORK/synth.log" 2>&1 || { cat "$WORK/synth.log"; fail "synth"; }

# One process: every run, four plants built.
campaign -o "$WORK/one" > "$WORK/one.log" 2>&1 || { cat "$WORK/one.log"; fail "one-process run"; }
cat "$WORK/one.log"
grep -q "12 run, 0 skipped" "$WORK/one.log" || fail "the one-process run did not run its 12 runs"
grep -q "firmware: 4 built, 0 found built" "$WORK/one.log" || fail "four plants should make four builds"
merge "$WORK/one"
grep -q "| backend | simavr" "$WORK/one/summary.md" || fail "the summary does not name the simavr backend"

# Three shards, one after the other: the builds are found, the merge is the same.
for i in 0 1 2; do
  campaign -o "$WORK/split" --index $i --count 3 > "$WORK/split-$i.log" 2>&1 || { cat "$WORK/split-$i.log"; fail "shard $i"; }
  grep -q "shard $i of 3: 4 run, 0 skipped" "$WORK/split-$i.log" || { cat "$WORK/split-$i.log"; fail "shard $i ran other runs"; }
  grep -q "firmware: 0 built" "$WORK/split-$i.log" || { cat "$WORK/split-$i.log"; fail "shard $i rebuilt a firmware"; }
done
merge "$WORK/split"

# Killed at its third record, then resumed: only what has no record runs.
killed=
for attempt in 1 2 3; do
  dir=$WORK/killed-$attempt
  # obsctl itself in the background (not through the function: its subshell would die alone).
  "$OBSCTL" campaign "$CAMPAIGN" --gains "$WORK/gains/gains.json" --builds "$WORK/builds" -o "$dir" > "$dir.log" 2>&1 &
  runner=$!
  for _ in $(seq 1 4000); do
    [ "$(ls "$dir/runs" 2> /dev/null | grep -c '^run-.*\.csv$')" -ge 3 ] && break
    sleep 0.005
  done
  kill -KILL "$runner" 2> /dev/null
  wait "$runner" 2> /dev/null
  runner=
  have=$(ls "$dir/runs" 2> /dev/null | grep -c '^run-.*\.csv$')
  if [ "$have" -ge 1 ] && [ "$have" -lt $RUNS ]; then killed=$dir; break; fi
  echo "attempt $attempt: $have of $RUNS records when killed; again"
done
[ -n "$killed" ] || fail "the campaign was never killed mid-way"
ls "$killed/runs" | grep -v '^run-[0-9]*\.csv$' && fail "the kill left something other than whole records in $killed/runs"
"$OBSCTL" campaign "$CAMPAIGN" --gains "$WORK/gains/gains.json" --merge -o "$killed" > "$killed.refused.log" 2>&1
[ $? -eq 2 ] || { cat "$killed.refused.log"; fail "the merge of an unfinished folder should exit 2"; }
campaign -o "$killed" > "$killed.resume.log" 2>&1 || { cat "$killed.resume.log"; fail "resume"; }
cat "$killed.resume.log"
grep -q "$(( RUNS - have )) run, $have skipped (record present)" "$killed.resume.log" || fail "the resume did not run exactly the $(( RUNS - have )) runs without a record"
merge "$killed"

# Run 5 alone: its record is the shard's, and the firmware started from the drawn start.
campaign --run 5 --csv "$WORK/run5.csv" > "$WORK/run5.log" 2>&1 || { cat "$WORK/run5.log"; fail "replay"; }
head -2 "$WORK/run5.log" | cmp - "$WORK/one/runs/run-00000005.csv" || fail "run 5 alone is not run 5's record"
tail -1 "$WORK/one/runs/run-00000005.csv" > "$WORK/run5.record"
awk -F, -v rec="$(cat "$WORK/run5.record")" 'BEGIN { n = split(rec, r, ",") }
  NR == 2 { for (i = 1; i <= 4; i++) {
              d = $(3 + i) - r[5 + i]; dh = $(7 + i) - r[9 + i]
              if (d * d > 1e-14 || dh * dh > 1e-14) { print "FAIL: state " i " starts at " $(3 + i) ", " $(7 + i) " not " r[5 + i] ", " r[9 + i]; bad = 1 }
            }
            exit bad }' "$WORK/run5.csv" || fail "the firmware did not start from the drawn start"
head -1 "$WORK/run5.csv" | grep -q '^seq,step,t,x1,x2,x3,x4,xhat1,xhat2,xhat3,xhat4,' || fail "the replay's CSV columns moved"
echo "ok: run 5 replays to its record, from its drawn start"

# The host's fixed-point backend on the same draws: the same verdicts, and the time to the
# band within 5 ms (the firmware streams every second step and its plant step is the
# header's fixed-point products, not the host's Euler step in double).
host=$WORK/host.toml
sed -e 's/^backend = "simavr"/backend = "fixed"/' -e "s|^spec = .*|spec = \"$SOURCE_DIR/specs/flexible_joint.toml\"|" "$CAMPAIGN" > "$host"
"$OBSCTL" campaign "$host" --gains "$WORK/gains/gains.json" -o "$WORK/host" > "$WORK/host.log" 2>&1 || { cat "$WORK/host.log"; fail "host run"; }
for i in $(seq 0 $(( RUNS - 1 ))); do
  f=$(printf 'run-%08d.csv' "$i")
  paste -d, <(tail -1 "$WORK/one/runs/$f") <(tail -1 "$WORK/host/runs/$f") | awk -F, -v run="$i" '{
    h = NF / 2  # both rows have the same columns
    # the inputs are columns 4..15 of a row of this campaign, converged 16, time_to_band 23
    for (k = 4; k <= 15; k++) if ($k != $(h + k)) { print "FAIL: run " run ": input column " k " differs"; exit 1 }
    if ($16 != $(h + 16)) { print "FAIL: run " run ": converged " $16 " on the firmware, " $(h + 16) " on the host"; exit 1 }
    if ($16 == 1) { d = $23 - $(h + 23); if (d < 0) d = -d; if (d > 0.005) { print "FAIL: run " run ": time to band " $23 " s on the firmware, " $(h + 23) " s on the host"; exit 1 } }
  }' || fail "the firmware and the host disagree on run $i"
done
echo "ok: the $RUNS firmware runs agree with the host's fixed-point backend on the same draws"
echo "campaign_simavr passed"
