#!/usr/bin/env bash
# The README's main job as a new user runs it: a fresh `git clone` of this checkout's HEAD into a
# temporary folder, then the main-job command exactly as README.md writes it (the first ```sh
# block of its "Set-up" section), run from the clone's root. Then checks what it wrote:
#   - the output folder it printed holds open_loop.csv with the trajectory columns and at least
#     100 finite rows, and the six PNG figures of scripts/plot_trajectory.py plus reactions.png
#     (the job simulates with --reactions), each a PNG file;
#   - replay.html exists and loads in headless chromium with window.acuavReplay.ready and no
#     console error, page error or failed request (web/replay/check_page.mjs).
# Prints the job's wall time.
#
#   bash scripts/test_main_job.sh [WORK_DIR]     (default: a new folder under ${TMPDIR:-/tmp})
#
# Needs git, node, /usr/bin/chromium (scripts/run_tests.sh installs it); the job installs the rest.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-$(mktemp -d "${TMPDIR:-/tmp}/acuav-main-job.XXXXXX")}"
die() { echo "test_main_job.sh: error: $*" >&2; exit 1; }
say() { echo "test_main_job.sh: $*" >&2; }

# The command, from the README: the first line of the first ```sh block after "## Set-up".
CMD="$(awk '/^## Set-up/ {s = 1} s && /^```sh/ {getline; print; exit}' "$ROOT/README.md")"
[[ -n "$CMD" ]] || die "no main-job command found in README.md (the first \`\`\`sh block of '## Set-up')"
say "README main job: $CMD"

rm -rf "$WORK/acuav"
mkdir -p "$WORK"
git clone --quiet "$ROOT" "$WORK/acuav"
say "fresh clone of $(git -C "$WORK/acuav" rev-parse --short HEAD) in $WORK/acuav"
start=$(date +%s.%N)
(cd "$WORK/acuav" && bash -c "$CMD") >"$WORK/main_job.stdout" 2>"$WORK/main_job.stderr" ||
  { tail -40 "$WORK/main_job.stderr" >&2; die "the main job failed (log: $WORK/main_job.stderr)"; }
seconds=$(echo "$(date +%s.%N) - $start" | bc)
OUT="$(tail -1 "$WORK/main_job.stdout")"
[[ -d "$OUT" ]] || die "the main job's last line of stdout is not its output folder: '$OUT'"
say "main job: $(printf '%.0f' "$seconds") s wall, output in $OUT"

# The CSV: its header has the trajectory columns; every row is finite.
CSV="$OUT/open_loop.csv"
[[ -s "$CSV" ]] || die "no $CSV"
/usr/bin/python3 - "$CSV" <<'EOF' || die "bad CSV $CSV"
import csv, math, sys
with open(sys.argv[1], newline="") as f:
    rows = list(csv.reader(f))
header, data = rows[0], rows[1:]
need = "t x y z phi1p phi2p phi3p phi2 phi3 theta3 theta4 T1c3 Tc22 T233 T243".split()
missing = [c for c in need if c not in header]
assert not missing, f"missing columns {missing}"
assert len(data) >= 100, f"{len(data)} rows"
for i, r in enumerate(data):
    assert len(r) == len(header), f"row {i + 2}: {len(r)} fields, expected {len(header)}"
    assert all(math.isfinite(float(v)) for v in r), f"row {i + 2} is not finite"
print(f"test_main_job.sh: {sys.argv[1]}: {len(data)} rows x {len(header)} columns, all finite", file=sys.stderr)
EOF

for png in inputs positions_1 positions_2 velocities_1 velocities_2 velocities_3 reactions; do
  f="$OUT/$png.png"
  [[ -s "$f" ]] || die "no figure $f"
  [[ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" == 89504e470d0a1a0a ]] || die "$f is not a PNG file"
done
say "seven PNG figures present"

PAGE="$OUT/replay.html"
[[ -s "$PAGE" ]] || die "no $PAGE (the main job's log: $WORK/main_job.stderr)"
MODULES="$WORK/acuav/build/web/replay/node_modules"
[[ -d "$MODULES/puppeteer-core" ]] || die "no puppeteer-core in $MODULES (npm ci of the build)"
ACUAV_NODE_MODULES="$MODULES" node "$ROOT/web/replay/check_page.mjs" "$PAGE" >"$WORK/check_page.json" ||
  die "the replay page did not load cleanly: $PAGE"
say "replay.html loads: $(cat "$WORK/check_page.json")"
say "main job passed in $(printf '%.0f' "$seconds") s"
