#!/bin/bash
# Joins the shards of montecarlo.sbatch once all array tasks succeeded
# (submit.sh queues it with --dependency=afterok on the array).
#SBATCH --job-name=spurdyn-merge
#SBATCH --output=slurm-merge-%j.out
set -euo pipefail

: "${SPURDYN:=spurdyn}"
: "${RUNS:=runs}"

"$SPURDYN" merge "$RUNS"/shard-* --out "$RUNS/merged"
