#!/usr/bin/env python3
"""Batched direct dynamics from Python: the accelerations and reactions of 10 000 states in one
call (C++ loop, GIL released), a check against the single-state call, and a small sweep of
the tilt phi2 at hover that prints how the reactions at the universal joint grow.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/batch_dynamics.py [--out DIR]

With --out DIR it also writes DIR/batch_dynamics.csv (phi2, F1c1, F1c3, Mc21).
"""
import argparse
import pathlib
import time

import numpy as np

import acuav


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=pathlib.Path, help="output folder for a CSV of the sweep")
    args = ap.parse_args()

    model = acuav.Model()  # Table 6.1
    trim = acuav.hover_trim(model)
    q0, qd0 = acuav.hover_state(trim)
    print(f"hover trim: omega3 = {trim.omega3:.3f} rad/s, omega4 = {trim.omega4:.3f} rad/s, "
          f"T233 = {trim.T233:.5f} N m, T243 = {trim.T243:.5f} N m")

    # 10 000 random states around hover.
    n = 10_000
    rng = np.random.default_rng(0)
    q = q0 + rng.normal(0, 0.05, (n, 10))
    qd = qd0 + rng.normal(0, 0.1, (n, 10))
    tau = trim.tau + rng.normal(0, 0.01, (n, 4))
    t0 = time.perf_counter()
    res = acuav.forward_dynamics(model, q, qd, tau)
    dt = time.perf_counter() - t0
    print(f"forward_dynamics of {n} states: qdd {res.qdd.shape}, R {res.R.shape} in {dt * 1e3:.1f} ms "
          f"({dt / n * 1e9:.0f} ns per state)")
    one = acuav.forward_dynamics(model, q[123], qd[123], tau[123])
    assert np.array_equal(one.qdd, res.qdd[123]) and np.array_equal(one.R, res.R[123])

    # Sweep the platform tilt phi2 at hover: a batch of 7 states.
    phi2 = np.linspace(0.0, 0.3, 7)
    qs = np.tile(q0, (len(phi2), 1))
    qs[:, acuav.COORDINATE_NAMES.index("phi2")] = phi2
    sweep = acuav.forward_dynamics(model, qs, np.tile(qd0, (len(phi2), 1)), np.tile(trim.tau, (len(phi2), 1)))
    cols = [acuav.REACTION_NAMES.index(k) for k in ("F1c1", "F1c3", "Mc21")]
    print("phi2 [rad]   F1c1 [N]      F1c3 [N]      Mc21 [N m]")
    for p, row in zip(phi2, sweep.R[:, cols]):
        print(f"{p:9.3f} {row[0]:13.6f} {row[1]:13.6f} {row[2]:11.5f}")
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        path = args.out / "batch_dynamics.csv"
        np.savetxt(path, np.column_stack([phi2, sweep.R[:, cols]]), delimiter=",",
                   header="phi2,F1c1,F1c3,Mc21", comments="", fmt="%.17g")
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
