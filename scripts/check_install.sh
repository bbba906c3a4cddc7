#!/usr/bin/env bash
# Installs acuav from build/ into a temporary prefix, then configures, builds and runs the
# separate consumer project tests/consumer against it (find_package(acuav CONFIG REQUIRED)).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
prefix=$(mktemp -d)
trap 'rm -rf "$prefix" "$prefix-build"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
cmake -S tests/consumer -B "$prefix-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$prefix-build" -j"$(nproc 2>/dev/null || echo 2)" > /dev/null
"$prefix-build/consumer"
"$prefix-build/consumer_compiled"
if [ -x "$prefix-build/consumer_cvode" ]; then "$prefix-build/consumer_cvode"; fi
echo "acuav: find_package consumer OK (prefix $prefix)"
