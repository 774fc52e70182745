#!/usr/bin/env bash
# The merge of a study's N shards (run after the array job, see submit.sh):
# OUTDIR/<study>.0-of-N.json … into OUTDIR/<study>.json (and its CSV).
#
#   sbatch --dependency=afterok:ARRAY_JOB scripts/slurm/merge.sbatch STUDY N OUTDIR
#SBATCH --job-name=optimize-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%j.out
set -euo pipefail
study=${1:?usage: merge.sbatch STUDY N OUTDIR}
n=${2:?usage: merge.sbatch STUDY N OUTDIR}
outdir=${3:?usage: merge.sbatch STUDY N OUTDIR}
stem=$(basename "$study" .json)
shards=()
for ((i = 0; i < n; i++)); do shards+=("$outdir/$stem.$i-of-$n.json"); done
exec "${OPTIMIZE:-optimize}" merge "${shards[@]}" --out "$outdir/$stem.json"
