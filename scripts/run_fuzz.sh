#!/usr/bin/env bash
# Builds the libFuzzer target tests/fuzz/fuzz_loaders.cpp with clang++ (-fsanitize=fuzzer,
# address,undefined) and runs it in two bounded phases:
#  1. the seed corpus (tests/fuzz/corpus, examples/scenarios), inputs up to 4 kB, `runs` runs or
#     `max_total_time` seconds;
#  2. deep texts of 100 000 nested arrays and objects (200-700 kB, made here, too large for the
#     repository and for phase 1's -max_len), mutated with inputs up to 1 MB, `deep_runs` runs or
#     `deep_time` seconds: the nesting limit of json_reader.hpp (kMaxJsonDepth) under ASan.
# Usage: scripts/run_fuzz.sh [runs (default 200000)] [max_total_time s (default 600)]
#                            [deep_runs (default 300)] [deep_time s (default 60)]
set -euo pipefail
cd "$(dirname "$0")/.."
ACUAV_EXTRA_PACKAGES="clang libclang-rt-14-dev" bash scripts/install_deps.sh
runs=${1:-200000}
max_time=${2:-600}
deep_runs=${3:-300}
deep_time=${4:-60}
out=build/fuzz
mkdir -p "$out/corpus" "$out/deep"
cp tests/fuzz/corpus/* "$out/corpus/"
cp examples/scenarios/*.json "$out/corpus/" 2>/dev/null || true
python3 - "$out/deep" <<'PY'
import sys
n, d = 100000, sys.argv[1]
arrays = "[" * n + "]" * n
seeds = {
    "params_arrays.json": '{"m1": ' + arrays + '}',
    "scenario_arrays.json": '{"time": {"t_end": ' + arrays + ', "dt_out": 0.01}}',
    "objects.json": '{"a": ' * n + "1" + "}" * n,
    "closed_loop_arrays.json": '{"time": {"t_end": 1, "dt_out": 0.01}, "controller": {"gains": ' + arrays + '}}',
}
for name, text in seeds.items():
    open(f"{d}/{name}", "w").write(text)
PY
clang++ -std=c++17 -O1 -gline-tables-only -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I include -isystem /usr/include/eigen3 tests/fuzz/fuzz_loaders.cpp -o "$out/fuzz_loaders"
cd "$out"
./fuzz_loaders -runs="$runs" -max_total_time="$max_time" -max_len=4096 -timeout=10 \
  -print_final_stats=1 corpus 2>&1 | tail -n 25
echo "--- deep inputs (up to 1 MB) ---"
./fuzz_loaders -runs="$deep_runs" -max_total_time="$deep_time" -max_len=1048576 -timeout=10 \
  -print_final_stats=1 deep 2>&1 | tail -n 25
