#!/usr/bin/env bash
# Browser tests of `acuav replay` (web/replay/test/replay.test.mjs, docs/replay.md): writes one CSV
# of every kind `acuav simulate` writes (open and closed loop, with and without --reactions and
# --stewart, a run ended by an event), turns each into a page with BUILD_DIR/acuav, and checks the
# pages in headless chromium (Debian's /usr/bin/chromium) driven by puppeteer-core.
#
#   bash scripts/test_browser.sh BUILD_DIR
#
# Needs: BUILD_DIR/acuav and the page template BUILD_DIR/replay/replay_template.html (CMake builds
# both when node and npm are found), node, npm, chromium. Runs `npm ci` in BUILD_DIR/web/replay if
# the build has not. Output (CSVs, pages, screenshots, measurements.json) in
# BUILD_DIR/replay-test/. Exit status non-zero on any failure; prints its wall time.
set -euo pipefail
start=$(date +%s)
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:?usage: scripts/test_browser.sh BUILD_DIR}"
BUILD="$(cd "$BUILD" && pwd)"
die() { echo "test_browser.sh: $*" >&2; exit 1; }

ACUAV="$BUILD/acuav"
[ -x "$ACUAV" ] || die "no $ACUAV (build the acuav_cli target)"
[ -f "$BUILD/replay/replay_template.html" ] ||
  die "no $BUILD/replay/replay_template.html (configure with node and npm on PATH; building acuav_cli builds it)"
command -v node >/dev/null || die "node not found"
CHROMIUM="${ACUAV_CHROMIUM:-/usr/bin/chromium}"
[ -x "$CHROMIUM" ] || die "no chromium at $CHROMIUM (apt-get install chromium)"

NPM_DIR="$BUILD/web/replay"
if [ ! -f "$NPM_DIR/node_modules/.package-lock.json" ] ||
   ! cmp -s "$ROOT/web/replay/package-lock.json" "$NPM_DIR/package-lock.json"; then
  command -v npm >/dev/null || die "npm not found"
  mkdir -p "$NPM_DIR"
  cp "$ROOT/web/replay/package.json" "$ROOT/web/replay/package-lock.json" "$NPM_DIR/"
  npm ci --no-audit --no-fund --loglevel=error --prefix "$NPM_DIR" >&2
fi

OUT="$BUILD/replay-test"
rm -rf "$OUT"
mkdir -p "$OUT"
cd "$OUT"
# phi3'' = pi/3 makes the hover pose regular for the legs (docs/stewart.md).
echo '{"phi3pp": 1.0471975511965976}' > stewart.json
sim() {  # sim NAME ARGS...: one CSV and its page
  local name="$1"; shift
  "$ACUAV" simulate --quiet "$@" --out "$name.csv" > "$name.simulate.log" 2>&1 ||
    { cat "$name.simulate.log" >&2; die "acuav simulate $* failed"; }
  local params=()
  for a in "$@"; do [ "$a" = stewart.json ] && params=(--params stewart.json); done
  "$ACUAV" replay "$name.csv" --out "$name.html" "${params[@]}" --title "acuav replay test: $name" \
    2> "$name.replay.log" || { cat "$name.replay.log" >&2; die "acuav replay $name.csv failed"; }
}
sim hover --scenario hover
sim open_loop_reactions --scenario open-loop --reactions
sim hover_stewart --scenario hover --reactions --stewart --params stewart.json --t-end 2
sim free_event --scenario free
sim mission --scenario mission --metrics mission.metrics.json
sim mission_stewart --scenario mission --reactions --stewart --params stewart.json \
  --metrics mission_stewart.metrics.json
ls -l ./*.html | awk '{print "test_browser.sh: " $5 " bytes " $NF}' >&2

ACUAV_REPLAY_TEST_DIR="$OUT" ACUAV_NODE_MODULES="$NPM_DIR/node_modules" ACUAV_CHROMIUM="$CHROMIUM" \
  node --test --test-concurrency=1 "$ROOT/web/replay/test/"
echo "test_browser.sh: browser tests passed in $(( $(date +%s) - start )) s (artefacts: $OUT)"
