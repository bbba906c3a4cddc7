#!/usr/bin/env bash
# The main job: the open-loop simulation of the thesis' Section 6.2 (Figs. 6.2-6.7), from a
# fresh Debian 12 machine to CSV + PNG figures.
#
#   scripts/run_main_job.sh [OUTPUT_DIR]
#
#  1. installs the missing Debian packages (apt-get, as root or through sudo):
#     libeigen3-dev libsundials-dev nlohmann-json3-dev libcli11-dev catch2 python3-matplotlib
#     cmake g++ ninja-build
#  2. configures a Release build in build/ and builds the `acuav` program, with the page template
#     of `acuav replay` when node and npm are on PATH (part of the program's target),
#  3. runs `acuav simulate --scenario open-loop` (examples/scenarios/open_loop.json, Table 6.1
#     parameters, all loads) with the reactions, writing open_loop.csv,
#  4. plots it with scripts/plot_trajectory.py (inputs, two sets of position states, three sets
#     of velocity states, reactions),
#  5. writes replay.html, the 3D replay of the run (`acuav replay`, docs/replay.md), prints its
#     path; without node and npm at configure time there is no page template, and this step is
#     skipped with a warning; any other failure of it fails the job,
#  6. prints the output folder. Default: output/open_loop-YYYYmmdd-HHMMSS/ in the repository.
#
# Environment: ACUAV_BUILD_DIR (default <repo>/build), ACUAV_JOBS (default: nproc),
# ACUAV_NO_INSTALL=1 skips step 1.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${ACUAV_BUILD_DIR:-$ROOT/build}"
JOBS="${ACUAV_JOBS:-$(nproc 2>/dev/null || echo 2)}"
OUT="${1:-$ROOT/output/open_loop-$(date +%Y%m%d-%H%M%S)}"

say() { printf 'run_main_job: %s\n' "$*" >&2; }
die() { printf 'run_main_job: error: %s\n' "$*" >&2; exit 1; }

# ---- 1. packages -------------------------------------------------------------------------
PACKAGES=(libeigen3-dev libsundials-dev nlohmann-json3-dev libcli11-dev catch2 python3-matplotlib cmake g++ ninja-build)
if [[ "${ACUAV_NO_INSTALL:-0}" != 1 ]]; then
  missing=()
  if command -v dpkg-query >/dev/null 2>&1; then
    for p in "${PACKAGES[@]}"; do
      if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
        missing+=("$p")
      fi
    done
  else
    say "dpkg-query not found (not Debian?): assuming the dependencies are installed"
  fi
  if ((${#missing[@]})); then
    say "installing: ${missing[*]}"
    if [[ "$(id -u)" == 0 ]]; then
      SUDO=()
    elif command -v sudo >/dev/null 2>&1; then
      SUDO=(sudo)
    else
      die "missing packages (${missing[*]}) and neither root nor sudo; install them and rerun"
    fi
    "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
    "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
  else
    say "all packages present"
  fi
fi

# ---- 2. build ----------------------------------------------------------------------------
# Ninja compiles the program's sources beside the libraries it links (Make waits for each library
# target first); a build folder configured earlier keeps its generator.
GENERATOR=()
if [[ ! -f "$BUILD/CMakeCache.txt" ]] && command -v ninja >/dev/null 2>&1; then
  GENERATOR=(-G Ninja)
fi
say "configuring a Release build in $BUILD"
cmake -S "$ROOT" -B "$BUILD" "${GENERATOR[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
say "building the acuav program and its replay page template (-j$JOBS)"
cmake --build "$BUILD" -j"$JOBS" --target acuav_cli >&2
ACUAV="$BUILD/acuav"
[[ -x "$ACUAV" ]] || die "the build did not produce $ACUAV"
"$ACUAV" --version | sed 's/^/  /' >&2

# ---- 3. simulate -------------------------------------------------------------------------
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
CSV="$OUT/open_loop.csv"
SCENARIO="$ROOT/examples/scenarios/open_loop.json"
say "simulating $SCENARIO"
if ! "$ACUAV" simulate --scenario "$SCENARIO" --reactions --out "$CSV" 2>"$OUT/simulate.log"; then
  cat "$OUT/simulate.log" >&2
  die "the simulation failed (log: $OUT/simulate.log)"
fi
cat "$OUT/simulate.log" >&2
cp "$SCENARIO" "$OUT/"
{
  echo "acuav open-loop job, $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "version: $("$ACUAV" --version 2>/dev/null || echo unknown)"
  echo "commit:  $(git -C "$ROOT" rev-parse HEAD 2>/dev/null || echo unknown)$(git -C "$ROOT" diff --quiet 2>/dev/null || echo ' (with local changes)')"
  echo "command: $ACUAV simulate --scenario $SCENARIO --reactions --out $CSV"
  echo "parameters: Table 6.1 (the scenario's \"params\": \"thesis\"), all loads on"
} >"$OUT/PROVENANCE.txt"

# ---- 4. plot -----------------------------------------------------------------------------
PY=""
for cand in /usr/bin/python3 python3; do
  if command -v "$cand" >/dev/null 2>&1 && "$cand" -c 'import matplotlib, numpy' >/dev/null 2>&1; then
    PY="$cand"
    break
  fi
done
[[ -n "$PY" ]] || die "no python3 with matplotlib and numpy (install python3-matplotlib; the CSV is in $OUT)"
say "plotting with $PY"
"$PY" "$ROOT/scripts/plot_trajectory.py" "$CSV" --out-dir "$OUT" \
  --title "open-loop scenario (Table 6.1, all loads): T1c3, Tc22 ramps from hover" >/dev/null

# ---- 5. replay page ------------------------------------------------------------------------
REPLAY="$OUT/replay.html"
if "$ACUAV" replay "$CSV" --out "$REPLAY" \
     --title "acuav open-loop scenario (Table 6.1, all loads)" 2>"$OUT/replay.log"; then
  say "replay page: $REPLAY (open it in a browser; no network needed)"
elif [[ "$("$ACUAV" --version)" == *"replay page template: not available"* ]]; then
  # Configured without node and npm: the CSV and the plots are the job's result, the page is not.
  say "warning: no replay page: $(tail -1 "$OUT/replay.log")"
  say "warning: install node and npm, delete $BUILD/CMakeCache.txt and rerun to get it"
else
  cat "$OUT/replay.log" >&2
  die "the replay page failed (log: $OUT/replay.log)"
fi

# ---- 6. report ---------------------------------------------------------------------------
say "wrote $(ls "$OUT" | wc -l) files:"
ls -1 "$OUT" | sed 's/^/  /' >&2
echo "$OUT"
