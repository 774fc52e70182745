#!/usr/bin/env bash
# One shard of a study per array task: task I of an array 0..N-1 runs
# `optimize STUDY --shard I/N` into OUTDIR/<study>.I-of-N.json.
#
#   sbatch --array=0-$((N-1)) scripts/slurm/array.sbatch STUDY N OUTDIR
#
# N is passed, not read from the array, so that rerunning one failed task
# (`sbatch --array=2 ... STUDY N OUTDIR`) computes the same piece.
# OPTIMIZE names the binary (default: `optimize` on PATH, as
# `cargo install --path crates/optimize` puts it); OPTIMIZE_THREADS the
# worker threads (default: the CPUs Slurm gave the task).
#SBATCH --job-name=optimize-shard
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
study=${1:?usage: array.sbatch STUDY N OUTDIR}
n=${2:?usage: array.sbatch STUDY N OUTDIR}
outdir=${3:?usage: array.sbatch STUDY N OUTDIR}
i=${SLURM_ARRAY_TASK_ID:?not in a Slurm array job}
stem=$(basename "$study" .json)
threads=${OPTIMIZE_THREADS:-${SLURM_CPUS_PER_TASK:-1}}
exec "${OPTIMIZE:-optimize}" "$study" --quiet --threads "$threads" \
  --shard "$i/$n" --out "$outdir/$stem.$i-of-$n.json"
