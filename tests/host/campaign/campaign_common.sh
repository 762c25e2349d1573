# Shared by the engine tests of obsctl campaign (slurm_test.sh, parallel_test.sh): the
# campaign, its gains, the one-process reference and the checks. Sourced; needs OBSCTL,
# SOURCE_DIR and WORK set.
CAMPAIGN=$SOURCE_DIR/tests/host/campaign/campaign_200.toml
RUNS=200
SHARDS=4

fail() { echo "FAIL: $*"; exit 1; }

# The design's gains, then the campaign in one process, merged: what every split must give.
# GAINS, when set, is the design's gains.json already.
prepare_reference() {
  if [ -z "${GAINS:-}" ]; then
    "$OBSCTL" synth "$SOURCE_DIR/specs/flexible_joint.toml" -o "$WORK/gains" > "$WORK/synth.log" 2>&1 ||
      { cat "$WORK/synth.log"; fail "synth"; }
    GAINS=$WORK/gains/gains.json
  fi
  "$OBSCTL" campaign "$CAMPAIGN" --gains "$GAINS" -o "$WORK/one" > "$WORK/one.log" 2>&1 || { cat "$WORK/one.log"; fail "one-process run"; }
  "$OBSCTL" campaign "$CAMPAIGN" --gains "$GAINS" --merge -o "$WORK/one" > "$WORK/one-merge.log" 2>&1 ||
    { cat "$WORK/one-merge.log"; fail "one-process merge"; }
}

# Records of shard s (of SHARDS) present in results folder dir: one listing, so a poll is fast.
records_of_shard() {
  local begin=$(( RUNS * $2 / SHARDS )) end=$(( RUNS * ($2 + 1) / SHARDS ))
  ls "$1/runs" 2>/dev/null | awk -v b="$begin" -v e="$end" \
    '/^run-[0-9]+\.csv$/ { i = substr($0, 5, 8) + 0; if (i >= b && i < e) n++ } END { print n + 0 }'
}

# Merges dir and checks it against the one-process result byte for byte: the summary, the
# table of every record, the plot data and the PNGs.
check_merged() {
  local dir=$1 f
  "$OBSCTL" campaign "$CAMPAIGN" --gains "$GAINS" --merge -o "$dir" > "$dir.merge.log" 2>&1 || { cat "$dir.merge.log"; fail "merge of $dir"; }
  grep -q "merged $RUNS runs" "$dir.merge.log" || { cat "$dir.merge.log"; fail "merge of $dir did not merge $RUNS runs"; }
  [ "$(ls "$dir/runs" | grep -c '^run-[0-9]*\.csv$')" -eq "$RUNS" ] || fail "$dir/runs does not hold exactly $RUNS records"
  for f in summary.md results.csv convergence_stiffness.csv convergence_gamma.csv convergence_start.csv \
           convergence_mismatch.png convergence_start.png; do
    cmp "$WORK/one/$f" "$dir/$f" || fail "$dir/$f differs from the one-process $f"
  done
  echo "ok: $dir merged to the one-process summary byte for byte"
}
