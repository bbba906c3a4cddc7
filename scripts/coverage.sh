#!/usr/bin/env bash
# Line and branch coverage of include/acuav and src/ by the test suite (gcovr; docs/testing.md).
#
#   scripts/coverage.sh            # build-coverage/, g++ --coverage -O0, all tests but the soak
#
# Not part of CI: the -O0 build of every test file and the run take long (docs/testing.md has
# the measured time). Like the CI's sanitizer build, the test files share one precompiled header
# and the explicit instantiations of tests/test_pch.cpp, and the CLI is one unity source. Environment: ACUAV_COVERAGE_DIR (default build-coverage), JOBS (default 2),
# ACUAV_COVERAGE_HTML=1 also writes build-coverage/coverage/index.html.
# Exit status: that of ctest (the numbers are printed either way), 1 on a build failure.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${ACUAV_COVERAGE_DIR:-build-coverage}
JOBS=${JOBS:-2}

ACUAV_EXTRA_PACKAGES="gcovr ${ACUAV_EXTRA_PACKAGES:-}" bash scripts/install_deps.sh

generator=()
if command -v ninja >/dev/null; then generator=(-G Ninja); fi
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

start=$(date +%s)
cmake -S . -B "$BUILD" "${generator[@]}" "${launcher[@]}" \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=g++ \
  -DCMAKE_CXX_FLAGS_DEBUG="-O0 -g --coverage" -DCMAKE_EXE_LINKER_FLAGS="--coverage" \
  -DACUAV_BUILD_TESTS=ON -DACUAV_BUILD_CLI=ON -DACUAV_BUILD_EXAMPLES=ON -DACUAV_BUILD_BENCHMARKS=OFF \
  -DACUAV_TEST_PCH=ON -DCMAKE_UNITY_BUILD=ON
cmake --build "$BUILD" -j "$JOBS"
built=$(date +%s)

find "$BUILD" -name '*.gcda' -delete
status=0
ctest --test-dir "$BUILD" -j "$JOBS" -LE soak --output-on-failure || status=$?
ran=$(date +%s)

# One pass over the gcov data into a JSON tracefile, then one summary per tree. Branches that
# only exception unwinding or the compiler's own bookkeeping can take are left out
# (--exclude-throw-branches, --exclude-unreachable-branches).
json="$BUILD/coverage.json"
gcovr --root . --object-directory "$BUILD" --filter 'include/acuav/' --filter 'src/' \
  --exclude-throw-branches --exclude-unreachable-branches --json "$json" -j "$JOBS"
for tree in include/acuav src; do
  echo "== coverage of $tree/"
  gcovr --root . --add-tracefile "$json" --filter "$tree/" --print-summary --txt "$BUILD/coverage_${tree//\//_}.txt" \
    | tail -n 3
done
if [ "${ACUAV_COVERAGE_HTML:-0}" = 1 ]; then
  mkdir -p "$BUILD/coverage"
  gcovr --root . --add-tracefile "$json" --html-details "$BUILD/coverage/index.html"
fi
echo "per-file tables: $BUILD/coverage_include_acuav.txt, $BUILD/coverage_src.txt"
echo "time: build $((built - start)) s, tests $((ran - built)) s, report $(($(date +%s) - ran)) s"
exit "$status"
