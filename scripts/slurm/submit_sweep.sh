#!/bin/bash
# Runs `acuav sweep` on a Slurm cluster as a job array of N shards plus a merge job that starts
# when every shard has succeeded (--dependency=afterok); docs/cluster.md.
#
#   scripts/slurm/submit_sweep.sh [options] N OUT_DIR SWEEP_ARGS...
#     N          number of array tasks (shards), 1 ... 10000
#     OUT_DIR    folder seen by every node: shard_K.csv, sweep.csv, slurm-*.out (created)
#     SWEEP_ARGS the arguments of `acuav sweep` without --shard, --jobs, --out
#   options (before N):
#     --acuav PATH        the acuav program (default: `command -v acuav`), made absolute
#     --cpus C            CPUs per task, passed to `acuav sweep --jobs` (default 1)
#     --report            also write OUT_DIR/report/ (acuav sweep-report) in the merge job
#     --wait              return when the merge job has ended, with its exit status
#     --sbatch-arg ARG    one more sbatch option for both jobs (repeatable), e.g. --partition=x
#
# Prints "array JOBID" and "merge JOBID". Example (a 10000-run Monte Carlo on 8 tasks):
#   scripts/slurm/submit_sweep.sh --cpus 2 --report 8 /scratch/mc --scenario mission \
#     --sample 'params.m1*=uniform(0.9,1.1)' --runs 10000 --seed 1
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
acuav=$(command -v acuav || true)
cpus=1 report=0 wait=0 extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --acuav) acuav=${2:?--acuav PATH}; shift 2 ;;
    --cpus) cpus=${2:?--cpus C}; shift 2 ;;
    --report) report=1; shift ;;
    --wait) wait=1; shift ;;
    --sbatch-arg) extra+=("${2:?--sbatch-arg ARG}"); shift 2 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    --*) echo "submit_sweep.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -ge 2 ] || { echo "submit_sweep.sh: expected N OUT_DIR SWEEP_ARGS... (see --help)" >&2; exit 2; }
n=$1 out=$2
shift 2
[[ "$n" =~ ^[1-9][0-9]{0,4}$ ]] && [ "$n" -le 10000 ] || { echo "submit_sweep.sh: N: expected 1 ... 10000, got '$n'" >&2; exit 2; }
[[ "$cpus" =~ ^[1-9][0-9]{0,3}$ ]] || { echo "submit_sweep.sh: --cpus: expected a whole number >= 1, got '$cpus'" >&2; exit 2; }
[ -n "$acuav" ] && [ -x "$acuav" ] || { echo "submit_sweep.sh: no acuav program (give --acuav PATH), got '$acuav'" >&2; exit 2; }
acuav=$(cd "$(dirname "$acuav")" && pwd)/$(basename "$acuav")
mkdir -p "$out"
out=$(cd "$out" && pwd)
export ACUAV="$acuav" ACUAV_SWEEP_DIR="$out" ACUAV_SWEEP_REPORT="$report"
array=$(sbatch --parsable --export=ALL --chdir="$out" --array="1-$n" --cpus-per-task="$cpus" "${extra[@]}" \
  "$here/sweep_array.sbatch" "$@")
array=${array%%;*}  # --parsable prints "jobid[;cluster]"
echo "array $array"
wait_flag=()
[ "$wait" = 1 ] && wait_flag=(--wait)
# With --wait, sbatch prints the id at once and returns when the job ends, with its exit status
# (a merge cancelled because a shard failed: non-zero too).
status=0
merge=$(sbatch --parsable --export=ALL --chdir="$out" --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  "${wait_flag[@]}" "${extra[@]}" "$here/sweep_merge.sbatch" "$n") || status=$?
echo "merge ${merge%%;*}"
exit "$status"
