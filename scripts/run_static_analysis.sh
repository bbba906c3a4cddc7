#!/usr/bin/env bash
# clang-tidy (checks in .clang-tidy) and cppcheck on include/ and src/.
#
#   bash scripts/run_static_analysis.sh          CI: every .clang-tidy check except the clang
#                                                static analyzer (clang-analyzer-*), which alone
#                                                costs about as much as all the others together
#   bash scripts/run_static_analysis.sh --full   every check of .clang-tidy, the analyzer included
#
# clang-tidy runs on every src/cli/*.cpp; together they include every public header, and the
# header filter of .clang-tidy reports what lies in include/acuav and src/cli. The compile
# commands come from a Release configuration in build-tidy/ (configured only, nothing is built),
# so the code is analysed as it ships (-O3 -DNDEBUG).
set -euo pipefail
cd "$(dirname "$0")/.."
checks=()
case "${1:-}" in
  "") checks=(--checks=-clang-analyzer-*) ;;
  --full) ;;
  *) echo "run_static_analysis.sh: unknown option '$1' (expected --full or nothing)" >&2; exit 2 ;;
esac
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build-tidy -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DACUAV_BUILD_TESTS=OFF -DACUAV_BUILD_EXAMPLES=OFF > /dev/null
ls src/cli/*.cpp | xargs -P "$jobs" -n 1 clang-tidy -p build-tidy --quiet --extra-arg=-std=c++17 "${checks[@]}"
cppcheck --std=c++17 --enable=warning,performance,portability --inline-suppr --quiet \
  --error-exitcode=1 --suppress=missingIncludeSystem -I include include src
echo "acuav: static analysis clean${checks[*]:+ (${checks[*]})}"
