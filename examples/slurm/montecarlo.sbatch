#!/bin/bash
# One shard of a Monte Carlo over manufacturing scatter per array task.
# Submit through submit.sh (which also queues the merge), or alone:
#   sbatch --array=1-8 montecarlo.sbatch
#SBATCH --job-name=spurdyn-mc
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

: "${SPURDYN:=spurdyn}"              # the binary (cargo install --path crates/cli)
: "${RUNS:=runs}"                    # where the shards and the merge go
: "${SAMPLES:=64}"                   # gear sets in the whole batch
: "${SCENARIO:=paper-baseline}"

out="$RUNS/shard-${SLURM_ARRAY_TASK_ID}"
# A requeued task (preemption, node failure) continues where it stopped.
resume=()
if [ -f "$out/batch.json" ]; then resume=(--resume); fi

# Every task runs the same command with its own --shard: the split is
# deterministic, so the merged result equals one unsharded run byte for byte.
# shellcheck disable=SC2086  # EXTRA_ARGS is a list of options on purpose
"$SPURDYN" montecarlo --scenario "$SCENARIO" --samples "$SAMPLES" --seed0 1 \
    --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet ${EXTRA_ARGS:---integrator fast} \
    --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
    --out "$out" "${resume[@]}"
