#!/bin/bash
# Queues the Monte Carlo as a Slurm job array of SHARDS tasks and the merge
# behind it. Usage: ./submit.sh [SHARDS]  (default 8); settings through the
# environment (SPURDYN, RUNS, SAMPLES, SCENARIO, EXTRA_ARGS), see montecarlo.sbatch.
set -euo pipefail
cd "$(dirname "$0")"
shards="${1:-8}"
array=$(sbatch --parsable --export=ALL --array="1-${shards}" montecarlo.sbatch)
merge=$(sbatch --parsable --export=ALL --dependency="afterok:${array}" merge.sbatch)
echo "array job ${array} (${shards} shards), merge job ${merge}: results in ${RUNS:-runs}/merged"
