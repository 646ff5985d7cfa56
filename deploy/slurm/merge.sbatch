#!/usr/bin/env bash
# The merge job: submit with --dependency=afterok:ARRAY_JOB_ID so it runs once every task
# succeeded. Writes into OUT_DIR exactly what the unsharded run writes; if a shard is missing it
# exits 2 and names it (resubmit that task alone: sbatch --array=K ...).
#
#   sbatch --dependency=afterok:$JOB deploy/slurm/merge.sbatch SHARD_DIR OUT_DIR
#SBATCH --job-name=ascent-merge
#SBATCH --output=ascent-merge-%j.log
set -euo pipefail
ASCENT=${ASCENT:-ascent}
exec "$ASCENT" merge "$1" --out "$2"
