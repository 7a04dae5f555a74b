#!/bin/bash
# campaign_merge.sbatch -- join the slices of campaign_array.sbatch (docs/cluster.md):
#   jid=$(sbatch --parsable --array=1-M campaign_array.sbatch SPEC SCENARIO N SEED OUTDIR)
#   sbatch --dependency=afterok:$jid campaign_merge.sbatch OUTDIR
# writes OUTDIR/merged: the table, the summary and the report of the whole campaign.
#SBATCH --job-name=titop-campaign-merge
#SBATCH --ntasks=1
#SBATCH --time=00:30:00
#SBATCH --output=titop-campaign-merge-%j.log
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: sbatch campaign_merge.sbatch OUTDIR" >&2; exit 2; }
"${TITOP:-titop}" campaign merge -o "$1/merged" "$1"/shard_*
