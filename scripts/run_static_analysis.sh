#!/usr/bin/env bash
# clang-tidy (checks in .clang-tidy) and cppcheck on include/ and src/.
#
#   bash scripts/run_static_analysis.sh          CI: every .clang-tidy check except the clang
#                                                static analyzer (clang-analyzer-*), which alone
#                                                costs about as much as all the others together
#   bash scripts/run_static_analysis.sh --full   every check of .clang-tidy, the analyzer included
#
# clang-tidy reads all of src/cli/*.cpp as ONE translation unit: CMake's unity source of the
# acuav_cli target (a Release configuration in build-tidy/ with -DCMAKE_UNITY_BUILD=ON,
# configured only, nothing is built, so the code is analysed as it ships: -O3 -DNDEBUG).
# Together the CLI sources include every public header, and the header filter of .clang-tidy
# reports what lies in include/acuav and src/cli. The time goes into running the checks over the
# AST of Eigen and the acuav headers, which every CLI source includes, so one unity TU does the
# work of six; the checks are split into groups that run in parallel on that one TU.
set -euo pipefail
cd "$(dirname "$0")/.."
case "${1:-}" in
  "") full=0 ;;
  --full) full=1 ;;
  *) echo "run_static_analysis.sh: unknown option '$1' (expected --full or nothing)" >&2; exit 2 ;;
esac
cmake -S . -B build-tidy -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=0 \
  -DACUAV_BUILD_TESTS=OFF -DACUAV_BUILD_EXAMPLES=OFF > /dev/null
unity=(build-tidy/src/CMakeFiles/acuav_cli.dir/Unity/unity_*_cxx.cxx)
[ -f "${unity[0]}" ] || { echo "run_static_analysis.sh: no unity source in build-tidy/" >&2; exit 1; }
# Each group adds its exclusions to the checks of .clang-tidy; together they cover all of them,
# except bugprone-suspicious-include, which would report the unity source's own #include lines.
groups=("-bugprone-*,-clang-analyzer-*" "-performance-*,-modernize-*,-readability-*,-misc-*,-clang-analyzer-*,-bugprone-suspicious-include")
[ "$full" = 1 ] && groups+=("-bugprone-*,-performance-*,-modernize-*,-readability-*,-misc-*")
# The CLI links acuav_runner and acuav::compiled, whose functions (the run of scenario/run.hpp;
# the controller's evaluation, linearize() and the modal analysis: ACUAV_COMPILED_BODY in fwd.hpp)
# its sources then only declare. -UACUAV_COMPILED_RUNNER and -DACUAV_COMPILED_SOURCE give
# clang-tidy their definitions, so that they are analysed with the CLI.
# cppcheck runs beside the clang-tidy groups (three processes on CI's two cores: the shorter
# group leaves a core free for it).
pids=()
for g in "${groups[@]}"; do
  clang-tidy -p build-tidy --quiet --extra-arg=-std=c++17 --extra-arg=-UACUAV_COMPILED_RUNNER --extra-arg=-DACUAV_COMPILED_SOURCE \
    "--checks=$g" "${unity[@]}" &
  pids+=($!)
done
cppcheck --std=c++17 --enable=warning,performance,portability --inline-suppr --quiet \
  --error-exitcode=1 --suppress=missingIncludeSystem -I include include src &
cppcheck_pid=$!
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
[ "$status" = 0 ] || echo "acuav: clang-tidy reported findings (above)" >&2
wait "$cppcheck_pid" || { echo "acuav: cppcheck reported findings (above)" >&2; status=1; }
[ "$status" = 0 ] || exit 1
echo "acuav: static analysis clean ($([ "$full" = 1 ] && echo "all checks" || echo "without clang-analyzer-*"))"
