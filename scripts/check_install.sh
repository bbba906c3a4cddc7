#!/usr/bin/env bash
# Installs acuav from build/ into a temporary prefix, then configures, builds and runs the
# separate consumer project tests/consumer against it (find_package(acuav CONFIG REQUIRED)).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
prefix=$(mktemp -d)
trap 'rm -rf "$prefix" "$prefix-build"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
# A sanitizer build installs an instrumented libacuav_compiled.a: the consumer then links with
# the same compiler and sanitizers (CI: clang++, ASan + UBSan), or it could not link it.
consumer_env=()
if grep -q '^ACUAV_SANITIZE:BOOL=ON$' "$build/CMakeCache.txt" 2>/dev/null; then
  consumer_env=(env CXX="$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")"
                CXXFLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer" LDFLAGS="-fsanitize=address,undefined")
fi
"${consumer_env[@]}" cmake -S tests/consumer -B "$prefix-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$prefix-build" -j"$(nproc 2>/dev/null || echo 2)" > /dev/null
"$prefix-build/consumer"
"$prefix-build/consumer_compiled"
if [ -x "$prefix-build/consumer_cvode" ]; then "$prefix-build/consumer_cvode"; fi
echo "acuav: find_package consumer OK (prefix $prefix)"
