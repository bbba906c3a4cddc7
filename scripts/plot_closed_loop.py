#!/usr/bin/env python3
"""Plots a closed-loop run like the thesis' Figs. 6.8-6.13: reference vs actual of z, z_dot,
yaw, yaw rate, x and x_dot (and y, y_dot), plus the tracking errors, the tilts and the torques.

Input: the CSV of examples/closed_loop (or of `acuav simulate` with the controller's columns):
  t, x y z phi1p phi2p phi3p phi2 phi3 theta3 theta4, x_dot ... theta4_dot, T1c3 Tc22 T233 T243,
  x_ref x_dot_ref x_ddot_ref y_ref y_dot_ref y_ddot_ref z_ref z_dot_ref z_ddot_ref z_dddot_ref
  yaw_ref yaw_dot_ref yaw_ddot_ref phi2_ref phi3_ref ax_cmd ay_cmd azimuth_weight condition
(SI units, radians; the plots show angles in degrees).

Usage:  /usr/bin/python3 scripts/plot_closed_loop.py traj.csv [--out-dir DIR] [--prefix P]
                                                       [--title TEXT] [--figures]

Output (in --out-dir, default: next to the CSV):
  <prefix>_tracking.png  the six panels of Figs. 6.8-6.13 (+ y, y_dot): reference dashed
  <prefix>_errors.png    tracking errors, base roll/pitch, platform tilt/azimuth, torques,
                         rotor speeds
  with --figures also one PNG per thesis figure: <prefix>_fig6_8_z.png ... _fig6_13_xdot.png

Needs matplotlib (Debian: /usr/bin/python3 with python3-matplotlib).
"""
import argparse
import csv
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:  # pragma: no cover
    sys.exit("plot_closed_loop.py: matplotlib is missing; run it with /usr/bin/python3 "
             "(Debian's python3-matplotlib)")

DEG = 180.0 / math.pi
MIN_SPAN = {"m": 0.02, "m/s": 0.02, "deg": 2.0, "deg/s": 2.0}

# (key, actual column, reference column, label, unit, scale, thesis figure)
TRACKING = [
    ("z", "z", "z_ref", "altitude z", "m", 1.0, "6_8"),
    ("zdot", "z_dot", "z_dot_ref", "vertical velocity dz/dt", "m/s", 1.0, "6_9"),
    ("yaw", "phi3p", "yaw_ref", "yaw phi3'", "deg", DEG, "6_10"),
    ("yawdot", "phi3p_dot", "yaw_dot_ref", "yaw rate d(phi3')/dt", "deg/s", DEG, "6_11"),
    ("x", "x", "x_ref", "x", "m", 1.0, "6_12"),
    ("xdot", "x_dot", "x_dot_ref", "x velocity dx/dt", "m/s", 1.0, "6_13"),
    ("y", "y", "y_ref", "y", "m", 1.0, None),
    ("ydot", "y_dot", "y_dot_ref", "y velocity dy/dt", "m/s", 1.0, None),
]


def read_csv(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        sys.exit(f"plot_closed_loop.py: cannot read '{path}': {e.strerror}")
    if len(rows) < 2:
        sys.exit(f"plot_closed_loop.py: '{path}' has no data rows")
    head = rows[0]
    cols = {name: [] for name in head}
    for line, r in enumerate(rows[1:], start=2):
        if len(r) != len(head):
            sys.exit(f"plot_closed_loop.py: '{path}' line {line}: {len(r)} fields, expected {len(head)}")
        for name, v in zip(head, r):
            try:
                cols[name].append(float(v))
            except ValueError:
                sys.exit(f"plot_closed_loop.py: '{path}' line {line}, column '{name}': expected a number, got '{v}'")
    required = ["t", "x", "z", "phi3p", "x_ref", "z_ref", "yaw_ref"]
    missing = [c for c in required if c not in cols]
    if missing:
        sys.exit(f"plot_closed_loop.py: '{path}' lacks the columns {missing}; "
                 "is it a closed-loop CSV (examples/closed_loop)?")
    return cols


def panel(ax, c, actual, ref, label, unit, scale):
    t = c["t"]
    ax.plot(t, [v * scale for v in c[actual]], color="C0", lw=1.6, label="actual")
    if ref in c:
        ax.plot(t, [v * scale for v in c[ref]], color="C3", lw=1.2, ls="--", label="reference")
    # A flat signal is shown flat: at least MIN_SPAN of the unit, so that integration noise of
    # 1e-9 is not magnified to fill the panel (the errors figure shows the small details).
    lo, hi = ax.get_ylim()
    span = MIN_SPAN.get(unit, 0.0)
    if hi - lo < span:
        mid = 0.5 * (lo + hi)
        ax.set_ylim(mid - span / 2, mid + span / 2)
    ax.set_title(label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"[{unit}]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv", help="closed-loop CSV (acuav simulate --out traj.csv, or examples/closed_loop "
                               "--out DIR: DIR/trajectory.csv)")
    p.add_argument("--out-dir", help="directory for the PNG files (created; default: the CSV's directory)")
    p.add_argument("--prefix", default=None, help="file name prefix (default: the CSV's directory name)")
    p.add_argument("--title", default=None, help="figure title (default: the prefix)")
    p.add_argument("--figures", action="store_true", help="also write one PNG per thesis figure")
    a = p.parse_args()

    c = read_csv(a.csv)
    out = a.out_dir or os.path.dirname(os.path.abspath(a.csv))
    os.makedirs(out, exist_ok=True)
    prefix = a.prefix or os.path.basename(os.path.dirname(os.path.abspath(a.csv))) or "closed_loop"
    title = a.title or prefix
    written = []

    # 1. Tracking, Figs. 6.8-6.13 (+ y).
    fig, axes = plt.subplots(2, 4, figsize=(17, 7.5))
    for ax, (key, act, ref, label, unit, scale, figno) in zip(axes.T.flat, TRACKING):
        panel(ax, c, act, ref, label + (f"  (Fig. {figno.replace('_', '.')})" if figno else ""), unit, scale)
    fig.suptitle(f"{title}: reference (dashed) vs actual")
    fig.tight_layout()
    path = os.path.join(out, f"{prefix}_tracking.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)

    # 2. Errors, attitudes, torques, rotor speeds.
    t = c["t"]
    fig, axes = plt.subplots(2, 3, figsize=(16, 8))
    ax = axes[0, 0]
    for name, lab in (("x", "x"), ("y", "y"), ("z", "z")):
        ax.plot(t, [1e3 * (r - v) for r, v in zip(c[name + "_ref"], c[name])], label=f"{lab}* - {lab}")
    ax.set_title("position errors")
    ax.set_ylabel("[mm]")
    ax = axes[0, 1]
    ax.plot(t, [DEG * wrap(r - v) for r, v in zip(c["yaw_ref"], c["phi3p"])], color="C4", label="yaw* - yaw")
    ax.set_title("yaw error")
    ax.set_ylabel("[deg]")
    ax = axes[0, 2]
    for name, lab in (("phi1p", "roll phi1'"), ("phi2p", "pitch phi2'"), ("phi2", "tilt phi2"),
                      ("phi3", "azimuth phi3")):
        ax.plot(t, [DEG * v for v in c[name]], label=lab)
    if "phi2_ref" in c:
        ax.plot(t, [DEG * v for v in c["phi2_ref"]], ls="--", color="C2", lw=1, label="phi2*")
    ax.set_title("base attitude (passive) and platform tilt")
    ax.set_ylabel("[deg]")
    ax = axes[1, 0]
    for name in ("T1c3", "Tc22"):
        ax.plot(t, c[name], label=name)
    ax.plot(t, [u + v for u, v in zip(c["T233"], c["T243"])], label="T233 + T243", ls="--")
    ax.set_title("joint torques and the rotor-torque sum (yaw channels)")
    ax.set_ylabel("[N m]")
    ax = axes[1, 1]
    for name in ("T233", "T243"):
        ax.plot(t, c[name], label=name)
    ax.set_title("rotor torques")
    ax.set_ylabel("[N m]")
    ax = axes[1, 2]
    ax.plot(t, [-v for v in c["theta3_dot"]], label="-omega3 (lower)")
    ax.plot(t, c["theta4_dot"], label="omega4 (upper)")
    ax.set_title("rotor speeds")
    ax.set_ylabel("[rad/s]")
    for ax in axes.flat:
        ax.set_xlabel("t [s]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    fig.suptitle(f"{title}: errors, attitudes, torques")
    fig.tight_layout()
    path = os.path.join(out, f"{prefix}_errors.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)

    # 3. One PNG per thesis figure.
    if a.figures:
        for key, act, ref, label, unit, scale, figno in TRACKING:
            if not figno:
                continue
            fig, ax = plt.subplots(figsize=(6.4, 4.2))
            panel(ax, c, act, ref, f"Fig. {figno.replace('_', '.')}: {label}", unit, scale)
            fig.tight_layout()
            path = os.path.join(out, f"{prefix}_fig{figno}_{key}.png")
            fig.savefig(path, dpi=110)
            plt.close(fig)
            written.append(path)

    for w in written:
        print(w)


if __name__ == "__main__":
    try:
        main()
    except (OSError, ValueError, KeyError) as e:  # one line, no traceback
        sys.exit(f"plot_closed_loop.py: error: {e}")
