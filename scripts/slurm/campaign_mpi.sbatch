#!/bin/bash
# campaign_mpi.sbatch -- one MPI job: rank 0 hands the runs to the other ranks (docs/cluster.md).
#   sbatch --ntasks=P campaign_mpi.sbatch SPEC SCENARIO N SEED OUTDIR [titop campaign options]
# P - 1 ranks compute (rank 0 only dispatches and writes OUTDIR; it sleeps between messages).
# Submitting the same command again after a time-out resumes: the recorded runs are skipped.
#SBATCH --job-name=titop-campaign
#SBATCH --ntasks=65
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=titop-campaign-%j.log
set -euo pipefail
[ $# -ge 5 ] || { echo "usage: sbatch campaign_mpi.sbatch SPEC SCENARIO N SEED OUTDIR [options]" >&2; exit 2; }
spec=$1 scen=$2 n=$3 seed=$4 out=$5
shift 5
export OPENBLAS_NUM_THREADS=1   # one core per rank; bit-identical runs
srun "${TITOP:-titop}" campaign "$spec" --scenario "$scen" -n "$n" --seed "$seed" -o "$out" "$@"
