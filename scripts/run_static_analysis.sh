#!/usr/bin/env bash
# clang-tidy (checks in .clang-tidy) and cppcheck on include/ and src/. Needs a configured build
# directory with compile_commands.json (CMAKE_EXPORT_COMPILE_COMMANDS=ON), default build/.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
jobs=$(nproc 2>/dev/null || echo 2)
# clang-tidy on every CLI source (they include every public header of the library).
ls src/cli/*.cpp | xargs -P "$jobs" -n 1 clang-tidy -p "$build" --quiet --extra-arg=-std=c++17
# cppcheck on the headers and sources.
cppcheck --std=c++17 --enable=warning,performance,portability --inline-suppr --quiet \
  --error-exitcode=1 --suppress=missingIncludeSystem -I include include src
echo "acuav: static analysis clean"
