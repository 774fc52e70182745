#!/usr/bin/env bash
# Runs a study on a Slurm cluster in N shards: an array job of N tasks (one
# shard each, array.sbatch) and a merge job that starts when every task has
# ended well (--dependency=afterok, merge.sbatch). Prints the two job ids.
#
#   scripts/slurm/submit.sh STUDY N OUTDIR [SBATCH OPTION...]
#
# The options go to both sbatch calls (--partition, --time, --account, …;
# SBATCH_* variables work too). The result is OUTDIR/<study>.json. If a task
# fails, the merge job waits for ever (DependencyNeverSatisfied): cancel it,
# rerun that task alone and merge, as printed below.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
study=${1:?usage: submit.sh STUDY N OUTDIR [SBATCH OPTION...]}
n=${2:?usage: submit.sh STUDY N OUTDIR [SBATCH OPTION...]}
outdir=${3:?usage: submit.sh STUDY N OUTDIR [SBATCH OPTION...]}
shift 3
[[ $n =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: N must be a whole number >= 1, got $n" >&2; exit 2; }
[[ -f $study ]] || { echo "submit.sh: no study file $study" >&2; exit 2; }
[[ -d $outdir ]] || { echo "submit.sh: no directory $outdir (create it first)" >&2; exit 2; }
study=$(cd "$(dirname "$study")" && pwd)/$(basename "$study")
outdir=$(cd "$outdir" && pwd)
array=$(sbatch --parsable --array="0-$((n - 1))" --chdir="$outdir" "$@" \
  "$here/array.sbatch" "$study" "$n" "$outdir")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --chdir="$outdir" "$@" \
  "$here/merge.sbatch" "$study" "$n" "$outdir")
merge=${merge%%;*}
echo "array job $array ($n shards), merge job $merge -> $outdir/$(basename "$study" .json).json"
echo "if task I fails: scancel $merge; sbatch --array=I $here/array.sbatch $study $n $outdir;"
echo "  then: sbatch $here/merge.sbatch $study $n $outdir (or run optimize merge by hand)"
