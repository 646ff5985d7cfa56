#!/usr/bin/env bash
# One task of a job array: shard SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT.
#
#   sbatch --array=0-(N-1) deploy/slurm/array.sbatch COMMAND PROBLEM.json SHARD_DIR [ARGS...]
#
# COMMAND is `montecarlo` (or any batch command taking --shard); ARGS are passed on (--samples,
# --seed, --set ...). Each task writes SHARD_DIR/shard-KKKKK-of-NNNNN.json (zero-padded) atomically: a task killed
# half-way leaves no file, and re-running one task replaces only its own file.
#SBATCH --job-name=ascent-shard
#SBATCH --cpus-per-task=2
#SBATCH --output=ascent-shard-%A_%a.log
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=0-(N-1) ...}"
: "${SLURM_ARRAY_TASK_COUNT:?submit as a job array}"
ASCENT=${ASCENT:-ascent}
command=$1 problem=$2 shards=$3
shift 3
exec "$ASCENT" "$command" "$problem" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --out "$shards" "$@"
