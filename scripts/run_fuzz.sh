#!/usr/bin/env bash
# Builds the libFuzzer target tests/fuzz/fuzz_loaders.cpp with clang++ (-fsanitize=fuzzer,
# address,undefined) and runs it on a copy of the seed corpus for a bounded number of runs.
# Usage: scripts/run_fuzz.sh [runs (default 200000)] [max_total_time seconds (default 600)]
set -euo pipefail
cd "$(dirname "$0")/.."
ACUAV_EXTRA_PACKAGES="clang libclang-rt-14-dev" bash scripts/install_deps.sh
runs=${1:-200000}
max_time=${2:-600}
out=build/fuzz
mkdir -p "$out/corpus"
cp tests/fuzz/corpus/* "$out/corpus/"
cp examples/scenarios/*.json "$out/corpus/" 2>/dev/null || true
clang++ -std=c++17 -O1 -gline-tables-only -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I include -isystem /usr/include/eigen3 tests/fuzz/fuzz_loaders.cpp -o "$out/fuzz_loaders"
cd "$out"
./fuzz_loaders -runs="$runs" -max_total_time="$max_time" -max_len=4096 -timeout=10 \
  -print_final_stats=1 corpus 2>&1 | tail -n 25
