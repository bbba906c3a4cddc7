#!/bin/bash
# The merge of a sharded `acuav sweep` (docs/cluster.md): joins $ACUAV_SWEEP_DIR/shard_1.csv
# ... shard_N.csv into $ACUAV_SWEEP_DIR/sweep.csv, the bytes of the unsharded sweep
# (`acuav sweep-merge` checks that no run is missing or doubled). Queue it after the array:
#   sbatch --dependency=afterok:ARRAY_JOB_ID --export=ALL sweep_merge.sbatch N
# With ACUAV_SWEEP_REPORT=1 it then writes the report ($ACUAV_SWEEP_DIR/report/report.md).
#SBATCH --job-name=acuav-sweep-merge
#SBATCH --output=slurm-%j.out
set -euo pipefail
: "${ACUAV:=acuav}"
: "${ACUAV_SWEEP_DIR:?ACUAV_SWEEP_DIR: the folder of the shard_K.csv}"
n=${1:?usage: sweep_merge.sbatch N (the number of shards)}
shards=()
for ((k = 1; k <= n; ++k)); do shards+=("$ACUAV_SWEEP_DIR/shard_$k.csv"); done
"$ACUAV" sweep-merge --out "$ACUAV_SWEEP_DIR/sweep.csv" "${shards[@]}"
if [ "${ACUAV_SWEEP_REPORT:-0}" = 1 ]; then
  "$ACUAV" sweep-report "$ACUAV_SWEEP_DIR/sweep.csv" --out-dir "$ACUAV_SWEEP_DIR/report"
fi
