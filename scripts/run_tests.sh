#!/usr/bin/env bash
# The test command of README.md, and what CI runs (.ci/run). From a fresh Debian 12 machine:
#
#  1. installs the missing Debian packages (apt-get; as root, or through sudo),
#  2. the whole test suite under AddressSanitizer + UBSan: clang++ -O1, -Werror, in build-asan/
#     (clang compiles this Eigen-heavy code about 3x faster than g++ with the sanitizers; the
#     test files share one precompiled header, -DACUAV_TEST_PCH=ON; Ninja; the CLI as one unity
#     source), plus the example programs; then the replay page (`acuav replay`) in headless
#     chromium (scripts/test_browser.sh build-asan: npm packages of web/replay, puppeteer-core);
#     then the Python bindings (scripts/test_python.sh: a clang++ Release build without sanitizers
#     in build-python/, pytest, the Python examples, compared with the sanitizer build's CLI);
#     then the README's main-job command in a fresh `git clone` (scripts/test_main_job.sh: the CSV,
#     the figures, replay.html loaded in headless chromium);
#     then a Monte Carlo on a real single-node Slurm (scripts/test_slurm.sh: a 4-task job array + the merge job = the single-machine run),
#  3. `cmake --install` into a prefix, then the separate find_package consumer (tests/consumer,
#     a g++ Release build) configured, built and run against that prefix,
#  4. a bounded libFuzzer run of the parameter and scenario loaders (ACUAV_FUZZ_RUNS, default
#     20000),
#  5. clang-tidy (.clang-tidy, without its clang-analyzer-* checks to stay within CI's 20 minutes;
#     `scripts/run_static_analysis.sh --full` runs them too) and cppcheck on include/ and src/.
#
#   bash scripts/run_tests.sh             all of the above (CI)
#   bash scripts/run_tests.sh --release   only the whole suite in a g++ Release build (build/,
#                                         -O3 -Werror): the quick local check, no sanitizers
#
# Each phase prints its wall time; the script stops at the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=ci
case "${1:-}" in
  "") ;;
  --release) mode=release ;;
  -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
  *) echo "run_tests.sh: unknown option '$1' (expected --release or nothing)" >&2; exit 2 ;;
esac
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)
phase() { echo "acuav: $1 ($(( $(date +%s) - start )) s since the start)"; }

if [ "$mode" = release ]; then
  bash scripts/install_deps.sh
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DACUAV_WERROR=ON
  cmake --build build -j"$jobs"
  ctest --test-dir build --output-on-failure -j"$jobs"
  phase "Release suite passed"
  exit 0
fi

# 1. Packages, with the compilers and analysers of the checks below.
ACUAV_EXTRA_PACKAGES="clang clang-tidy cppcheck libclang-rt-14-dev ninja-build chromium slurm-wlm munge valgrind" \
  bash scripts/install_deps.sh
phase "packages present"

# 2. The whole suite under ASan + UBSan (every report is fatal: halt_on_error, abort_on_error).
#    Build time is most of CI's time on 2 cores, hence: Ninja (one job pool for all
#    targets), the shared precompiled header and explicit instantiations of the test files
#    (ACUAV_TEST_PCH), the CLI sources compiled as one unity translation unit (they
#    instantiate the same integrators), and the scenario runner, the controller, linearize()
#    and the modal analysis in compiled libraries (acuav_runner, acuav::compiled), so that
#    each is compiled once (docs/performance.md, "The CI's sanitizer build").
if [ -f build-asan/CMakeCache.txt ] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' build-asan/CMakeCache.txt; then
  rm -rf build-asan  # configured earlier with another generator
fi
CC=clang CXX=clang++ cmake -G Ninja -S . -B build-asan -DCMAKE_BUILD_TYPE=None \
  "-DCMAKE_CXX_FLAGS=-O1 -gline-tables-only" -DACUAV_SANITIZE=ON -DACUAV_WERROR=ON -DACUAV_TEST_PCH=ON \
  -DCMAKE_UNITY_BUILD=ON > /dev/null
cmake --build build-asan -j"$jobs"
phase "sanitizer build done"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"
phase "whole suite passed under ASan + UBSan"
bash scripts/test_browser.sh build-asan
phase "replay page passed its browser tests (headless chromium)"
# clang++ builds the module in about 60 % of g++'s time (measured 160 s against 268 s, same suite).
ACUAV_PYTHON_CXX=clang++ ACUAV_CLI="$PWD/build-asan/acuav" bash scripts/test_python.sh
phase "Python bindings passed (clang++ Release in build-python/, pytest, examples)"
bash scripts/test_main_job.sh  # README's main-job command in a fresh clone: CSV, PNGs, replay.html
phase "README main job passed in a fresh clone (CSV, figures, replay page)"
bash scripts/test_slurm.sh build-asan  # a real single-node Slurm: 4-task array + merge = one process (docs/cluster.md)
phase "Slurm job array + merge equal the single-machine sweep"

# 3. Install into a prefix; the find_package consumer against it.
build-asan/acuav --version
bash scripts/check_install.sh build-asan
phase "find_package consumer OK"

# 4. Fuzzing the loaders, bounded.
bash scripts/run_fuzz.sh "${ACUAV_FUZZ_RUNS:-20000}" 120
phase "fuzzing done"

# 5. Static analysis of the project's own code (clang-tidy without the clang static analyzer,
#    which `bash scripts/run_static_analysis.sh --full` adds; cppcheck).
bash scripts/run_static_analysis.sh
phase "all CI checks passed"
