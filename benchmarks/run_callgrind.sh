#!/usr/bin/env bash
# Instruction counts per call of each path (docs/performance.md), with valgrind's callgrind:
# two runs of acuav_callgrind_driver PATH N with N1 and N2 calls, (Ir(N2) - Ir(N1)) / (N2 - N1),
# so that start-up, model loading and the agreement check cancel.
#   usage: benchmarks/run_callgrind.sh BUILD_DIR [PATH...]
# The cvode5/cvode10 paths (cvode10:adams-exact, ...) count one complete CVODE run of the
# open-loop scenario; benchmarks/callgrind_breakdown.sh splits such a run by component.
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR [PATH...]}
shift
driver="$build/benchmarks/acuav_callgrind_driver"
[[ -x "$driver" ]] || { echo "no $driver (configure with -DACUAV_BUILD_BENCHMARKS=ON)" >&2; exit 1; }
paths=("$@")
[[ ${#paths[@]} -gt 0 ]] || paths=(forward dense reduced kinematics loads autodiff rk4 mujoco cvode5 cvode10)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ir() {  # total instructions of one run
  valgrind --tool=callgrind --callgrind-out-file="$tmp/out" "$driver" "$1" "$2" >/dev/null 2>"$tmp/log" || return 1
  local n
  n=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/log")
  [[ -n $n ]] && echo "$n"  # empty (status 1) when the driver failed
}
printf '%-24s %14s\n' path "Ir per call"
for p in "${paths[@]}"; do
  case $p in cvode*|mission|altitude-yaw) n1=1; n2=2 ;; controller|closed-loop-rhs) n1=100; n2=200 ;; autodiff|rk4) n1=20; n2=40 ;; forward|dense) n1=200; n2=400 ;; *) n1=1000; n2=2000 ;; esac
  a=$(ir "$p" "$n1") || { echo "$p: driver failed" >&2; continue; }
  b=$(ir "$p" "$n2") || { echo "$p: driver failed" >&2; continue; }
  printf '%-24s %14d\n' "$p" $(( (b - a) / (n2 - n1) ))
done
