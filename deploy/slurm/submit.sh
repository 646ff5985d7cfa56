#!/usr/bin/env bash
# Submit an N-task array of a batch command and its merge job; prints both job ids.
#
#   deploy/slurm/submit.sh N COMMAND PROBLEM.json WORK_DIR [ARGS...]
#
# Shards go to WORK_DIR/shards, the merged outputs to WORK_DIR/merged.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
n=$1 command=$2 problem=$3 work=$4
shift 4
mkdir -p "$work/shards"
array=$(sbatch --parsable --array=0-$((n - 1)) --chdir="$work" \
    "$here/array.sbatch" "$command" "$(realpath "$problem")" "$work/shards" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --dependency=afterok:"$array" --chdir="$work" \
    "$here/merge.sbatch" "$work/shards" "$work/merged")
echo "array $array merge ${merge%%;*}"
