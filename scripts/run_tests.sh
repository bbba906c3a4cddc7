#!/usr/bin/env bash
# The test command of README.md: installs missing Debian packages, configures a Release build in
# build/, builds everything and runs the whole test suite through CTest.
#
#   bash scripts/run_tests.sh          the test suite (Release)
#   bash scripts/run_tests.sh --all    what CI runs: the above, then the whole suite again under
#                                      ASan + UBSan, a bounded libFuzzer run of the loaders,
#                                      clang-tidy and cppcheck on include/ and src/, -Werror, and a
#                                      find_package consumer built against an installed prefix.
set -euo pipefail
cd "$(dirname "$0")/.."
all=0
[ "${1:-}" = "--all" ] && all=1
if [ "$all" = 1 ]; then
  export ACUAV_EXTRA_PACKAGES="clang clang-tidy cppcheck libclang-rt-14-dev"
fi
bash scripts/install_deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)
werror=OFF
[ "$all" = 1 ] && werror=ON
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DACUAV_WERROR=$werror -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"
echo "acuav: Release suite passed ($(( $(date +%s) - start )) s)"
[ "$all" = 1 ] || exit 0

# Sanitizers: the whole suite again under AddressSanitizer + UBSan (-O1, so it compiles fast).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DACUAV_SANITIZE=ON -DACUAV_WERROR=ON
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"
echo "acuav: sanitizer suite passed ($(( $(date +%s) - start )) s)"

# Packaging: install into a prefix and build the separate consumer project against it.
bash scripts/check_install.sh build

# Fuzzing the parameter and scenario loaders, bounded.
bash scripts/run_fuzz.sh "${ACUAV_FUZZ_RUNS:-30000}" 120

# Static analysis of the project's own code.
bash scripts/run_static_analysis.sh build
echo "acuav: all CI checks passed ($(( $(date +%s) - start )) s)"
