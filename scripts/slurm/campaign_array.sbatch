#!/bin/bash
# campaign_array.sbatch -- one slice of a campaign per array task (docs/cluster.md).
#   sbatch --array=1-M campaign_array.sbatch SPEC SCENARIO N SEED OUTDIR [titop campaign options]
# Task K runs the runs k with k mod M = K - 1 into OUTDIR/shard_K on the task's cores (forked
# workers); campaign_merge.sbatch joins the slices. A task resubmitted resumes its slice.
#SBATCH --job-name=titop-campaign-array
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=titop-campaign-%A_%a.log
set -euo pipefail
[ $# -ge 5 ] || { echo "usage: sbatch --array=1-M campaign_array.sbatch SPEC SCENARIO N SEED OUTDIR [options]" >&2; exit 2; }
spec=$1 scen=$2 n=$3 seed=$4 out=$5
shift 5
: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=1-M}" "${SLURM_ARRAY_TASK_COUNT:?submit with sbatch --array=1-M}"
export OPENBLAS_NUM_THREADS=1
mkdir -p "$out"
"${TITOP:-titop}" campaign "$spec" --scenario "$scen" -n "$n" --seed "$seed" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" -j "${SLURM_CPUS_PER_TASK:-1}" \
  -o "$out/shard_$SLURM_ARRAY_TASK_ID" --no-report "$@"
