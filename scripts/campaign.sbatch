#!/bin/bash
# An obsctl campaign as a Slurm array job, one shard per array task (docs/campaigns.md):
#   sbatch --array=0-3 scripts/campaign.sbatch CAMPAIGN.toml RESULTS 4 [obsctl campaign options]
# Array indices run 0..count-1; each task runs its block of the runs, skipping those that
# already have a record, so resubmitting a killed task (--array=2) finishes its block.
# OBSCTL names the obsctl executable (default: the one on PATH).
#SBATCH --job-name=obsctl-campaign
#SBATCH --cpus-per-task=1
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
campaign=$1 results=$2 shards=$3
shift 3
exec "${OBSCTL:-obsctl}" campaign "$campaign" -o "$results" --count "$shards" "$@"
