#!/usr/bin/env bash
# The Python bindings' check (CI phase after ctest; docs/python.md): a Release build (g++, or
# $ACUAV_PYTHON_CXX: CI uses clang++, which builds it faster) in build-python/ with only what the module and its tests need (the acuav_python module and the
# acuav CLI that the pytest suite compares with to the last bit; no C++ tests or examples), then
#   /usr/bin/python3 -m pytest tests/python -q
# the Python examples (outputs under build-python/examples-out/), and an import of the package
# that `cmake --install` puts into a temporary prefix. No sanitizers: an
# instrumented module does not import into python3. Prints its wall time.
#
#   bash scripts/test_python.sh [BUILD_DIR]     (default build-python)
#   ACUAV_CLI=build/acuav bash scripts/test_python.sh   (compare with an existing CLI)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-python}
py=/usr/bin/python3
[ -x "$py" ] || py=$(command -v python3)
start=$(date +%s)
jobs=$(nproc 2>/dev/null || echo 2)
gen=()
if command -v ninja > /dev/null; then gen=(-G Ninja); fi
if [ -f "$build/CMakeCache.txt" ] && ! grep -q "^CMAKE_GENERATOR:INTERNAL=${gen[1]:-Unix Makefiles}$" "$build/CMakeCache.txt"; then
  rm -rf "$build"  # configured earlier with another generator
fi
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
CXX=${ACUAV_PYTHON_CXX:-g++} cmake "${gen[@]}" -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DACUAV_WERROR=ON \
  -DACUAV_BUILD_PYTHON=ON -DACUAV_BUILD_TESTS=OFF -DACUAV_BUILD_EXAMPLES=OFF -DACUAV_BUILD_CLI=ON \
  -DPython3_EXECUTABLE="$py" "${launcher[@]}" > /dev/null
# ACUAV_CLI=/path/to/acuav: compare with that CLI instead of building one here (it must come from
# the same sources; the comparisons are exact).
targets=(acuav_python)
[ -n "${ACUAV_CLI:-}" ] || targets+=(acuav_cli)
cmake --build "$build" -j"$jobs" --target "${targets[@]}"
echo "acuav: built ${targets[*]} ($(( $(date +%s) - start )) s)"
export PYTHONPATH="$PWD/$build/python${PYTHONPATH:+:$PYTHONPATH}"
export ACUAV_CLI="${ACUAV_CLI:-$PWD/$build/acuav}"
"$py" -m pytest tests/python -q -p no:cacheprovider
out="$build/examples-out"
for ex in examples/python/*.py; do
  echo "acuav: running $ex"
  "$py" "$ex" --out "$out" > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
done
# `cmake --install` puts an importable package into the prefix's site directory.
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" --component python > /dev/null  # the package only (the CLI may not be built here)
site=$(sed -n 's/^ACUAV_PYTHON_INSTALL_DIR:STRING=//p' "$build/CMakeCache.txt")
(cd / && PYTHONPATH="$prefix/$site" "$py" -c "import acuav, sys; assert acuav.__file__.startswith(sys.argv[1]), acuav.__file__" "$prefix")
echo "acuav: installed package imports from $prefix/$site"
echo "acuav: Python bindings OK ($(( $(date +%s) - start )) s wall)"
