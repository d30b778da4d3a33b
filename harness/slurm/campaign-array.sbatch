#!/bin/bash
# A fault campaign as a Slurm job array: array task I of N runs shard I/N of the campaign.
#
#   sbatch --array=0-15 harness/slurm/campaign-array.sbatch SPEC.json OUTDIR
#   harness campaign merge OUTDIR/shard-*.csv --output table.parquet   (or table.csv)
#
# The array must be 0..N-1 with no gaps (the shard count is SLURM_ARRAY_TASK_COUNT). Each task
# writes OUTDIR/shard-I.csv and its .provenance.json; a task that is killed resumes from its
# .partial journal when it runs again. HARNESS names the binary (default: harness on PATH).
#SBATCH --job-name=harness-campaign
#SBATCH --cpus-per-task=1
#SBATCH --output=harness-campaign-%A_%a.log
set -euo pipefail
if [ $# -ne 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
    echo "usage: sbatch --array=0-<N-1> $0 SPEC.json OUTDIR" >&2
    exit 2
fi
spec=$1
out=$2
mkdir -p "$out"
exec "${HARNESS:-harness}" campaign "$spec" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --output "$out/shard-$SLURM_ARRAY_TASK_ID.csv"
