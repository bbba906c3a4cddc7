#!/bin/bash
# The Slurm test of docs/cluster.md: starts a real single-node Slurm (Debian's slurm-wlm and
# munge) on localhost from a temporary folder, runs a Monte-Carlo sweep as a 4-task job array
# plus the merge job (scripts/slurm/submit_sweep.sh, --dependency=afterok), and checks that the
# merged sweep.csv has the bytes of the same sweep run on this machine in one process.
#
#   bash scripts/test_slurm.sh BUILD_DIR      (BUILD_DIR/acuav is the program under test)
#
# Needs root (munged, slurmctld and slurmd run as root, SlurmUser=root) and the commands
# munged, slurmctld, slurmd, sbatch, sinfo. The daemons listen on 127.0.0.1 only, on the ports
# ACUAV_SLURM_PORT (default 16817: slurmctld) and +1 (slurmd), use their own munge socket, and
# are stopped by their pid files however the script ends. No cgroups: proctrack/linuxproc and
# task/none. ACUAV_SLURM_LOGS=DIR keeps the daemons' logs, the job outputs and slurm.conf there.
# Prints its wall time; exit 0 on success, 1 when a check fails, 2 for bad usage.
set -euo pipefail
start=$(date +%s%N)
# Seconds since $1 (a date +%s%N), with one decimal.
since() { local d=$((($(date +%s%N) - $1) / 100000000)); echo "$((d / 10)).$((d % 10))"; }
here=$(cd "$(dirname "$0")" && pwd)
build=${1:?usage: bash scripts/test_slurm.sh BUILD_DIR}
acuav=$(cd "$build" && pwd)/acuav
[ -x "$acuav" ] || { echo "test_slurm.sh: no program $acuav (build the acuav_cli target)" >&2; exit 2; }
[ "$(id -u)" = 0 ] || { echo "test_slurm.sh: must run as root (the Slurm daemons run as root)" >&2; exit 2; }
for c in munged slurmctld slurmd sbatch sinfo squeue; do
  command -v "$c" > /dev/null || { echo "test_slurm.sh: '$c' not found (apt-get install slurm-wlm munge)" >&2; exit 2; }
done
port=${ACUAV_SLURM_PORT:-16817}
runs=${ACUAV_SLURM_RUNS:-200}
node=$(hostname -s)
tmp=$(mktemp -d /tmp/acuav_slurm.XXXXXX)
chmod 700 "$tmp"
mkdir -p "$tmp"/{munge,state,spool,log,out}

# The sweep under test: a $runs-run closed-loop Monte Carlo of the mission (the computed-torque
# controller with its nominal model, the plant's base mass and yaw inertia +-10 %, its lift fit
# +-20 %, a 1 mm x offset), cut to its first ACUAV_SLURM_T_END = 0.02 s (2 output intervals of
# the controller): under CI's ASan build a run costs 0.10 s of CPU at 0.02 s and 0.19 s at
# 0.1 s, most of it the set-up (loading, hover trim), so 2 x $runs runs cost ~40 s of CPU.
t_end=${ACUAV_SLURM_T_END:-0.02}
sweep_args=(--scenario mission --t-end "$t_end" --sample 'params.m1*=uniform(0.9,1.1)'
  --sample 'params.J13*=uniform(0.9,1.1)' --sample 'params.pF2*=uniform(0.8,1.2)'
  --sample 'initial.q.x+=uniform(-0.001,0.001)' --runs "$runs" --seed 2026)
if [ -n "${ACUAV_SLURM_SWEEP:-}" ]; then
  read -r -a sweep_args <<< "$ACUAV_SLURM_SWEEP"  # override (whitespace-separated, no quoting)
fi

ok=0
dump_logs() {
  for f in "$tmp"/log/*.log "$tmp"/out/slurm-*.out; do
    [ -f "$f" ] || continue
    echo "---- $f (last 30 lines)"
    tail -n 30 "$f"
  done
}
stop_daemons() {
  # By their pid files only (never by name: other Slurm or munge instances may be running).
  for p in slurmd slurmctld; do
    if [ -f "$tmp/$p.pid" ]; then kill "$(cat "$tmp/$p.pid")" 2> /dev/null || true; fi
  done
  for p in slurmd slurmctld; do
    for _ in $(seq 50); do
      [ -f "$tmp/$p.pid" ] && kill -0 "$(cat "$tmp/$p.pid")" 2> /dev/null || break
      sleep 0.1
    done
  done
  if [ -f "$tmp/munged.pid" ]; then kill "$(cat "$tmp/munged.pid")" 2> /dev/null || true; fi
}
finish() {
  local rc=$?
  [ "$ok" = 1 ] || dump_logs >&2
  stop_daemons
  if [ -n "${ACUAV_SLURM_LOGS:-}" ]; then mkdir -p "$ACUAV_SLURM_LOGS" && cp -r "$tmp/log" "$tmp/out" "$tmp/slurm.conf" "$ACUAV_SLURM_LOGS/"; fi
  rm -rf "$tmp"
  echo "test_slurm.sh: $( [ "$ok" = 1 ] && echo passed || echo FAILED ) in $(since "$start") s wall"
  exit "$rc"
}
trap finish EXIT
fail() { echo "test_slurm.sh: $*" >&2; exit 1; }

# 1. munge, on a socket of its own (the key of the munge package: /etc/munge/munge.key).
key=/etc/munge/munge.key
[ -r "$key" ] || fail "no munge key $key (the munge package creates it; or run mungekey)"
munged --force --socket="$tmp/munge/munge.socket.2" --key-file="$key" --pid-file="$tmp/munged.pid" \
  --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/munged.seed" \
  || fail "munged did not start"

# 2. slurm.conf: one node with every CPU of this machine, one partition, no cgroups.
cpus=$(nproc)
cat > "$tmp/slurm.conf" <<EOF
ClusterName=acuavtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket.2
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
SchedulerParameters=sched_interval=1
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=acuav Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$tmp/slurm.conf"

# 3. The daemons (they fork; -c: a clean controller state).
slurmctld -c || fail "slurmctld did not start"
slurmd || fail "slurmd did not start"
for _ in $(seq 100); do
  state=$(sinfo -h -n "$node" -o %T 2> /dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || fail "the node did not come up (sinfo state '${state:-none}' after 20 s)"
echo "test_slurm.sh: Slurm up ($(sinfo -V), node $node, $cpus CPUs) after $(since "$start") s"

# 4. The reference: the same sweep in one process on this machine.
t0=$(date +%s%N)
"$acuav" sweep "${sweep_args[@]}" --jobs "$cpus" --quiet --out "$tmp/single.csv" \
  || fail "the single-machine sweep failed"
echo "test_slurm.sh: the single-machine sweep ($runs runs, --jobs $cpus) took $(since "$t0") s"

# 5. The 4-task array and the merge job, waited for.
t0=$(date +%s%N)
timeout 600 bash "$here/slurm/submit_sweep.sh" --acuav "$acuav" --wait 4 "$tmp/out" "${sweep_args[@]}" \
  || fail "the Slurm jobs failed (submit_sweep.sh exit $?)"
echo "test_slurm.sh: array of 4 + merge done in $(since "$t0") s"

# 6. The checks: four shards ran, as four array tasks; the merge equals the single run.
for k in 1 2 3 4; do [ -s "$tmp/out/shard_$k.csv" ] || fail "shard_$k.csv missing or empty"; done
[ "$(ls "$tmp"/out/slurm-*_*.out | wc -l)" = 4 ] || fail "expected the logs of 4 array tasks in $tmp/out"
cmp "$tmp/single.csv" "$tmp/out/sweep.csv" || fail "the merged output differs from the single-machine run"
rows=$(($(wc -l < "$tmp/out/sweep.csv") - 2))
if [ -z "${ACUAV_SLURM_SWEEP:-}" ]; then
  [ "$rows" = "$runs" ] || fail "expected $runs rows in sweep.csv, got $rows"
  sed -n 2p "$tmp/out/sweep.csv" | grep -q ',all_passed$' || fail "sweep.csv has no closed-loop columns"
fi
echo "test_slurm.sh: merged sweep.csv ($rows runs) equals the single-machine run byte for byte"
ok=1
