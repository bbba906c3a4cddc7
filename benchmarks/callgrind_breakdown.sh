#!/usr/bin/env bash
# Where one CVODE run of the open-loop scenario spends its instructions (docs/performance.md):
# one callgrind run of acuav_callgrind_driver PATH 1, split by callgrind_breakdown.py into the
# RHS, the Jacobians, SUNDIALS' dense LU, its N_Vector operations and CVODE's own logic.
#   usage: benchmarks/callgrind_breakdown.sh BUILD_DIR [PATH...]   (default: cvode5 cvode10)
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR [PATH...]}
shift
driver="$build/benchmarks/acuav_callgrind_driver"
[[ -x "$driver" ]] || { echo "no $driver (configure with -DACUAV_BUILD_BENCHMARKS=ON)" >&2; exit 1; }
paths=("$@")
[[ ${#paths[@]} -gt 0 ]] || paths=(cvode5 cvode10)
here=$(cd "$(dirname "$0")" && pwd)
py=/usr/bin/python3
[[ -x $py ]] || py=python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for p in "${paths[@]}"; do
  valgrind --tool=callgrind --callgrind-out-file="$tmp/out" "$driver" "$p" 1 >"$tmp/stdout" 2>"$tmp/log" ||
    { echo "$p: driver failed" >&2; cat "$tmp/log" >&2; continue; }
  callgrind_annotate --tree=caller --inclusive=yes --threshold=100 "$tmp/out" >"$tmp/tree" 2>/dev/null
  steps=$(sed -n 's/.*: steps \([0-9]*\),.*/\1/p' "$tmp/stdout")
  echo "== $(grep ': steps' "$tmp/stdout")"
  "$py" "$here/callgrind_breakdown.py" "$tmp/tree" "${steps:-0}"
done
