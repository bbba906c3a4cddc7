#!/bin/bash
# The robustness study of docs/robustness.md: the closed-loop mission with the PLANT's masses
# and inertias within +-10 %, its aerodynamic coefficients within +-20 % and an initial offset of
# up to 1 mm per axis and 1 deg per base angle (all uniform, independent), while the
# controller keeps the nominal model (controller.params stays Table 6.1). Then the report.
#
#   bash scripts/robustness_study.sh ACUAV OUT_DIR [RUNS [JOBS]]    (defaults: 1000 runs, 2 jobs)
#
# Writes OUT_DIR/sweep.csv and OUT_DIR/report/ (report.md, report.json, PNGs). Extra arguments
# for `acuav sweep` can come in ACUAV_STUDY_ARGS (e.g. "--shard 1/4" or "--t-end 3"), another
# scenario file in ACUAV_STUDY_SCENARIO (default: examples/scenarios/mission.json at rtol 1e-6).
# Kd (passive roll/pitch damping, Eq. 4.23) is a mechanical, not an aerodynamic, coefficient
# and stays nominal; so do the lengths and offsets.
set -euo pipefail
acuav=${1:?usage: robustness_study.sh ACUAV OUT_DIR [RUNS [JOBS]]}
out=${2:?usage: robustness_study.sh ACUAV OUT_DIR [RUNS [JOBS]]}
runs=${3:-1000}
jobs=${4:-2}
mkdir -p "$out"
# The mission at rtol 1e-6, atol 1e-8 (the file: 1e-8, 1e-10): at 1e-8 some perturbed runs
# creep (55 000 BDF steps, 1.1 million RHS evaluations in [5, 9] s, 100 times the others;
# docs/robustness.md); at 1e-6 they take 3000-4000 steps, and the final point of the runs
# checked moves by < 2e-7 m against a 1e-2 m target.
here=$(cd "$(dirname "$0")" && pwd)
scenario=${ACUAV_STUDY_SCENARIO:-$out/mission.json}
if [ -z "${ACUAV_STUDY_SCENARIO:-}" ]; then
  sed 's/"rtol": 1e-8, "atol": 1e-10/"rtol": 1e-6, "atol": 1e-8/' "$here/../examples/scenarios/mission.json" > "$scenario"
  grep -q '"rtol": 1e-6, "atol": 1e-8' "$scenario" || { echo "robustness_study.sh: mission.json has changed; update the sed" >&2; exit 1; }
fi
args=(--scenario "$scenario" --runs "$runs" --seed 2026)
# The rotors' transverse inertias J31 = J32 and J41 = J42 stay nominal: the model needs each
# pair equal (axisymmetric rotors) and the draws are independent.
for p in m1 m2 m3 m4 J11 J12 J13 J21 J22 J23 J33 J43; do
  args+=(--sample "params.$p*=uniform(0.9,1.1)")         # masses and inertias +-10 %
done
# Fin drag (Eq. 3.33), lift fit (3.48), the low-speed rotor drag-torque fit (3.53: the rotors
# hover at 628 rad/s, below the hand-over to the high-speed fit at 1046 rad/s), translational
# drag (4.24). The high-speed fit pM0h pM1h pM2h stays nominal: +-20 % on its coefficients
# drawn independently makes the two fits miss each other (no omega_switch: the model refuses).
for p in CD pF1 pF2 pM1 pM2 cDrag; do
  args+=(--sample "params.$p*=uniform(0.8,1.2)")         # aerodynamic coefficients +-20 %
done
for c in x y z; do
  args+=(--sample "initial.q.$c+=uniform(-0.001,0.001)") # +-1 mm
done
for c in phi1p phi2p phi3p; do
  args+=(--sample "initial.q.$c+=uniform(-0.017453292519943295,0.017453292519943295)")  # +-1 deg
done
# shellcheck disable=SC2086
"$acuav" sweep "${args[@]}" --jobs "$jobs" ${ACUAV_STUDY_ARGS:-} --out "$out/sweep.csv"
# The report of the targets' metrics and the cost (all 45 metrics x 24 parameters: 2.5 min of
# plotting); ACUAV_REPORT_ARGS replaces the selection (e.g. "" for every metric).
report_args=${ACUAV_REPORT_ARGS---metric point_final --metric yaw_final_deg --metric z_max --metric steps}
# shellcheck disable=SC2086
"$acuav" sweep-report "$out/sweep.csv" --out-dir "$out/report" $report_args
