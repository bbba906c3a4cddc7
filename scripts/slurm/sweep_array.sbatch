#!/bin/bash
# One task of a sharded `acuav sweep` (docs/cluster.md): task K of an array 1-N runs
#   acuav sweep SWEEP_ARGS... --shard K/N --jobs C --out $ACUAV_SWEEP_DIR/shard_K.csv
# where C is the task's CPUs (--cpus-per-task, default 1). Submit it with submit_sweep.sh, which
# also queues the merge; by hand:
#   ACUAV=/path/to/acuav ACUAV_SWEEP_DIR=/shared/out \
#     sbatch --array=1-8 --cpus-per-task=2 --export=ALL sweep_array.sbatch --scenario mission \
#       --sample 'params.m1*=uniform(0.9,1.1)' --runs 10000 --seed 1
#SBATCH --job-name=acuav-sweep
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
: "${ACUAV:=acuav}"
: "${ACUAV_SWEEP_DIR:?ACUAV_SWEEP_DIR: the folder (seen by every node) for shard_K.csv}"
: "${SLURM_ARRAY_TASK_ID:?not a task of a job array: submit with sbatch --array=1-N}"
# --shard K/N needs the array to be exactly 1-N (no step, no gaps): check, not guess.
n=${SLURM_ARRAY_TASK_COUNT:?}
if [ "${SLURM_ARRAY_TASK_MIN:-}" != 1 ] || [ "${SLURM_ARRAY_TASK_MAX:-}" != "$n" ]; then
  echo "sweep_array.sbatch: expected --array=1-N, got tasks ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?} ($n tasks)" >&2
  exit 2
fi
k=$SLURM_ARRAY_TASK_ID
exec "$ACUAV" sweep "$@" --shard "$k/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet \
  --out "$ACUAV_SWEEP_DIR/shard_$k.csv"
