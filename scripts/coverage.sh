#!/usr/bin/env bash
# Line and branch coverage of include/acuav and src/ by the test suite (gcovr; docs/testing.md).
#
#   scripts/coverage.sh            # build-coverage/, g++ --coverage -O0, all tests but the soak
#   scripts/coverage.sh --no-build # reuse build-coverage/ as it is (after building only the
#                                  # targets you changed): delete the .gcda, run ctest, report
#
# Not part of CI: the -O0 build of every test file and the run take long (docs/testing.md has
# the measured time). Like the CI's sanitizer build, the test files share one precompiled header
# and the explicit instantiations of tests/test_pch.cpp, and the CLI is one unity source. Environment: ACUAV_COVERAGE_DIR (default build-coverage), JOBS (default 2),
# ACUAV_COVERAGE_HTML=1 also writes build-coverage/coverage/index.html.
# Exit status: that of ctest (the numbers are printed either way), 1 on a build failure, 2 on
# an unknown option.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${ACUAV_COVERAGE_DIR:-build-coverage}
JOBS=${JOBS:-2}
build=1
for arg in "$@"; do
  case "$arg" in
    --no-build) build=0 ;;
    *) echo "coverage.sh: unknown option '$arg' (expected --no-build)" >&2; exit 2 ;;
  esac
done
if [ "$build" = 0 ] && [ ! -f "$BUILD/CTestTestfile.cmake" ]; then
  echo "coverage.sh: --no-build, but '$BUILD' is not a configured build; run without it first" >&2
  exit 1
fi

ACUAV_EXTRA_PACKAGES="gcovr ${ACUAV_EXTRA_PACKAGES:-}" bash scripts/install_deps.sh

generator=()
if command -v ninja >/dev/null; then generator=(-G Ninja); fi
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

start=$(date +%s)
if [ "$build" = 1 ]; then
  cmake -S . -B "$BUILD" "${generator[@]}" "${launcher[@]}" \
    -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=g++ \
    -DCMAKE_CXX_FLAGS_DEBUG="-O0 -g --coverage" -DCMAKE_EXE_LINKER_FLAGS="--coverage" \
    -DACUAV_BUILD_TESTS=ON -DACUAV_BUILD_CLI=ON -DACUAV_BUILD_EXAMPLES=ON -DACUAV_BUILD_BENCHMARKS=OFF \
    -DACUAV_TEST_PCH=ON -DCMAKE_UNITY_BUILD=ON
  cmake --build "$BUILD" -j "$JOBS"
fi
built=$(date +%s)

find "$BUILD" -name '*.gcda' -delete
status=0
ctest --test-dir "$BUILD" -j "$JOBS" -LE soak --output-on-failure || status=$?
ran=$(date +%s)

# One pass over the gcov data into a JSON tracefile, then one summary per tree. Branches that
# only exception unwinding or the compiler's own bookkeeping can take are left out
# (--exclude-throw-branches, --exclude-unreachable-branches). gcov prints negative branch
# counts ("taken -2") for a few lines that several threads of one process ran at once (the
# counters are not updated atomically; -fprofile-update=atomic would slow the -O0 run further);
# --gcov-ignore-parse-errors keeps the rest of such a file instead of stopping, and gcovr 5.2
# hangs on that error with -j otherwise.
json="$BUILD/coverage.json"
gcovr --root . --object-directory "$BUILD" --filter 'include/acuav/' --filter 'src/' \
  --exclude-throw-branches --exclude-unreachable-branches --gcov-ignore-parse-errors --json "$json" -j "$JOBS"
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
