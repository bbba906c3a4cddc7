#!/usr/bin/env python3
"""Compare the metrics of two closed-loop runs (the metrics JSON of `acuav simulate`).

Usage: compare_metrics.py GOLDEN.json NEW.json [--rtol 1e-6]

Every entry of "metrics" must agree to rtol relative, |new - old| <= rtol * |old|; a metric that
is below 1e-12 in magnitude in both runs (a zero at rounding level, e.g. x_rms of a scenario
without x motion) is compared absolutely against 1e-12 instead. The step and RHS counts must be
equal. Exit status 0 when all agree, 1 otherwise; one line per metric that differs.
"""
import argparse
import json
import sys


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("golden")
    ap.add_argument("new")
    ap.add_argument("--rtol", type=float, default=1e-6)
    a = ap.parse_args()
    with open(a.golden) as f:
        old = json.load(f)["metrics"]
    with open(a.new) as f:
        new = json.load(f)["metrics"]
    bad = 0
    worst = 0.0
    for k, v in old.items():
        if k not in new:
            print(f"{k}: missing in {a.new}")
            bad += 1
            continue
        w = new[k]
        if k in ("steps", "rhs_evals"):
            ok = v == w
            rel = 0.0 if ok else float("inf")
        elif abs(v) < 1e-12 and abs(w) < 1e-12:
            rel = 0.0
            ok = True
        else:
            rel = abs(w - v) / abs(v) if v != 0 else float("inf")
            ok = rel <= a.rtol
        worst = max(worst, rel)
        if not ok:
            print(f"{k}: {v!r} -> {w!r} (rel. {rel:.3g})")
            bad += 1
    print(f"{a.new}: {len(old) - bad}/{len(old)} metrics agree (worst rel. {worst:.3g}, rtol {a.rtol:g})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
