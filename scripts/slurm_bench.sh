#!/usr/bin/env bash
# Runs a suite on a Slurm cluster in shards (docs/harness.md "Sharding on a cluster").
#
#   jobid=$(sbatch --parsable --array=1-8 scripts/slurm_bench.sh full)   # 8 shards
#   sbatch --dependency=afterany:$jobid scripts/slurm_bench.sh full      # merge them
#
# As an array task (--array=1-N, ids from 1): runs shard
# $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT of SUITE into runs/SUITE.shards/<id>
# (run folders in runs/SUITE, shared by the shards), with as many runs at a time as
# the task has CPUs and no figures. Without an array: merges every
# runs/SUITE.shards/*/ into results/SUITE with the tables and figures. Submit from
# the repository root (or set BEAMCONTACT to the program); the program must be
# built (scripts/build.sh). The exit code is the program's: 1 if a run did not
# converge (its reason is in the task's output and in the tables).
#SBATCH --job-name=beamcontact-bench
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=slurm-%x-%A_%a.out
set -euo pipefail
suite="${1:?usage: sbatch [--array=1-N] scripts/slurm_bench.sh SUITE}"
cd "${SLURM_SUBMIT_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
program="${BEAMCONTACT:-build/bin/beamcontact}"
shards="runs/$suite.shards"
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  if [ "${SLURM_ARRAY_TASK_MIN:-1}" != 1 ] || [ "${SLURM_ARRAY_TASK_MAX:-$SLURM_ARRAY_TASK_COUNT}" != "$SLURM_ARRAY_TASK_COUNT" ]; then
    echo "slurm_bench.sh: submit with --array=1-N (task ids 1..N)" >&2
    exit 2
  fi
  exec "$program" bench "$suite" --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
    --out "$shards/$SLURM_ARRAY_TASK_ID" --runs "runs/$suite" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --no-figures
fi
shopt -s nullglob
folders=("$shards"/*/)
if [ ${#folders[@]} -eq 0 ]; then
  echo "slurm_bench.sh: no shard folders in $shards: run the array first" >&2
  exit 2
fi
exec "$program" merge "results/$suite" "${folders[@]}"
