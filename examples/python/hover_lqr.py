#!/usr/bin/env python3
"""An LQR at hover, designed in Python on acuav's exact linearization and flown on the full
nonlinear model with acuav.Simulator.

 1. Hover trim (acuav.hover_trim, hover_state) and the exact A, B there (acuav.linearize).
 2. The design model: the 20 states less those that take no part in the loop:
    - y, theta3, theta4: they do not enter f (their columns of A are zero), and the rotor angles
      carry two conserved (uncontrollable) combinations (docs/linearization.md);
    - y_dot, phi1p, phi1p_dot: the lateral/roll block, uncontrollable at hover (at phi3 = 0
      neither tilt torque acts about x; the roll mode is stable, -92 1/s).
    The rest, 14 states with x, z and the heading kept so that the position is held, is
    controllable (checked: controllable_rank == 14).
 3. K from scipy.linalg.solve_continuous_are (Bryson's rule weights), u = u0 - K (x - x0).
 4. Flight with acuav.Simulator (RK4, 1 ms steps, the controller at 200 Hz) on the full
    nonlinear model for 6 s from a small offset: x +5 cm, z -5 cm, platform tilt phi2
    0.02 rad. The script checks that the vehicle comes back to hover (within 5 mm, at rest,
    tilts below 0.1 rad on the way; exit status 1 otherwise) and saves a plot. (An offset in
    heading as well turns the x motion partly into y, which this linear design cannot steer:
    y is the uncontrollable lateral block above.)

    PYTHONPATH=build/python /usr/bin/python3 examples/python/hover_lqr.py [--out DIR]

Writes DIR/hover_lqr.png (default DIR: build/examples-out).
"""
import argparse
import pathlib
import sys

import numpy as np
import scipy.linalg

import acuav

REMOVE = ["y", "theta3", "theta4", "y_dot", "phi1p", "phi1p_dot"]
# Bryson's rule: the largest acceptable deviation of each kept state and input.
MAX_DEV = {"x": 0.05, "z": 0.05, "phi2p": 0.1, "phi3p": 0.1, "phi2": 0.1, "phi3": 0.1,
           "x_dot": 0.5, "z_dot": 0.5, "phi2p_dot": 2.0, "phi3p_dot": 1.0, "phi2_dot": 2.0,
           "phi3_dot": 2.0, "theta3_dot": 30.0, "theta4_dot": 30.0}
MAX_TAU = [0.05, 0.05, 0.2, 0.2]  # T1c3 Tc22 T233 T243 [N m]


def design(model, trim):
    q0, qd0 = acuav.hover_state(trim)
    lm = acuav.linearize(model, q0, qd0, trim.tau, remove=REMOVE)
    n = len(lm.x_names)
    assert lm.controllable_rank == n, (lm.controllable_rank, n, lm.uncontrollable)
    assert np.max(np.abs(lm.xdot[10:])) < 1e-10  # a trim: qdd(x0, u0) = 0
    Q = np.diag([1.0 / MAX_DEV[s] ** 2 for s in lm.x_names])
    R = np.diag([1.0 / m ** 2 for m in MAX_TAU])
    P = scipy.linalg.solve_continuous_are(lm.A, lm.B, Q, R)
    K = np.linalg.solve(R, lm.B.T @ P)
    poles = np.linalg.eigvals(lm.A - lm.B @ K)
    assert np.all(poles.real < 0), poles
    return lm, K, poles


def fly(model, trim, lm, K, t_end=6.0, dt=0.005):
    q0, qd0 = acuav.hover_state(trim)
    x0 = np.concatenate([q0, qd0])
    q = q0.copy()
    idx = {n: i for i, n in enumerate(acuav.COORDINATE_NAMES)}
    q[idx["x"]], q[idx["z"]], q[idx["phi2"]] = 0.05, -0.05, 0.02
    sim = acuav.Simulator(model, q, qd0, integrator="rk4", rk4_step=1e-3)
    kept = np.array(lm.kept)
    log_t, log_x, log_u = [], [], []
    for _ in range(int(round(t_end / dt))):
        x = sim.x
        u = lm.u0 - K @ (x[kept] - x0[kept])
        log_t.append(sim.t); log_x.append(x); log_u.append(u)
        sim.step(u, dt)
    return np.array(log_t), np.array(log_x), np.array(log_u)


def plot(t, x, u, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = acuav.STATE_NAMES
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for s in ("x", "y", "z"):
        ax[0].plot(t, 1e3 * x[:, names.index(s)], label=s)
    ax[0].set_ylabel("position [mm]")
    for s in ("phi1p", "phi2p", "phi3p", "phi2", "phi3"):
        ax[1].plot(t, x[:, names.index(s)], label=s)
    ax[1].set_ylabel("angle [rad]")
    for j, s in enumerate(acuav.TORQUE_NAMES):
        ax[2].plot(t, u[:, j] - u[-1, j], label=s + " - final")
    ax[2].set_ylabel("torque change [N m]")
    ax[2].set_xlabel("t [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(loc="upper right", fontsize=8)
    fig.suptitle("LQR at hover on acuav's exact linearization (RK4, 200 Hz control)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=pathlib.Path,
                    default=pathlib.Path(__file__).resolve().parents[2] / "build" / "examples-out",
                    help="output folder for hover_lqr.png (default: build/examples-out)")
    args = ap.parse_args()
    model = acuav.Model()
    trim = acuav.hover_trim(model)
    lm, K, poles = design(model, trim)
    print(f"design model: {len(lm.x_names)} states ({', '.join(lm.x_names)})")
    print("closed-loop poles [1/s]:", ", ".join(f"{p.real:.3g}{p.imag:+.3g}j" for p in
                                                sorted(poles, key=lambda p: p.real)))
    t, x, u = fly(model, trim, lm, K)
    names = acuav.STATE_NAMES
    end = x[-1]
    pos = np.abs(end[[names.index(s) for s in ("x", "y", "z")]])
    ang = np.abs(x[:, [names.index(s) for s in ("phi1p", "phi2p", "phi2", "phi3")]]).max()
    print(f"after {t[-1] + (t[1] - t[0]):.2f} s: |x|, |y|, |z| = {pos[0]*1e3:.3f}, {pos[1]*1e3:.3f}, "
          f"{pos[2]*1e3:.3f} mm; heading {end[names.index('phi3p')]:.2e} rad; "
          f"largest tilt on the way {ang:.4f} rad")
    ok = pos.max() < 5e-3 and abs(end[names.index("phi3p")]) < 5e-3 and ang < 0.1 \
        and np.abs(end[10:18]).max() < 1e-2
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "hover_lqr.png"
    plot(t, x, u, path)
    print(f"wrote {path}")
    if not ok:
        print("hover_lqr: the LQR did not bring the vehicle back to hover", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
