#!/usr/bin/env python3
"""Plot an `acuav simulate` trajectory CSV as PNG figures, in the layout of the thesis'
open-loop figures (Section 6.2):

  inputs.png        Fig. 6.2  input torques T1c3, Tc22 (joint, one panel each) and T233, T243
  positions_1.png   Fig. 6.3  first set of position states:  x, y, z
  positions_2.png   Fig. 6.4  second set of position states: phi1', phi2', phi3', phi2, phi3
  velocities_1.png  Fig. 6.5  first set of velocity states:  x_dot, y_dot, z_dot
  velocities_2.png  Fig. 6.6  second set of velocity states: phi1'_dot ... phi3_dot
  velocities_3.png  Fig. 6.7  third set of velocity states:  theta3_dot, theta4_dot
  reactions.png     (only when the CSV has the --reactions columns)
  stewart.png       leg lengths s1..s3 and leg forces f1..f3 (only with the --stewart columns)

Usage:  /usr/bin/python3 scripts/plot_trajectory.py traj.csv [--out-dir DIR] [--title TEXT]

Needs matplotlib and numpy (Debian: python3-matplotlib, for /usr/bin/python3).
"""
import argparse
import csv
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # pragma: no cover - depends on the machine
    sys.exit(
        "plot_trajectory.py: %s. Install python3-matplotlib (Debian) and run this script with "
        "/usr/bin/python3; a pyenv python3 first on PATH usually lacks matplotlib." % e
    )

# (column, label for the legend, unit)
LABELS = {
    "x": ("$x$", "m"), "y": ("$y$", "m"), "z": ("$z$", "m"),
    "phi1p": (r"$\phi_1'$ (roll of B1)", "rad"),
    "phi2p": (r"$\phi_2'$ (pitch of B1)", "rad"),
    "phi3p": (r"$\phi_3'$ (yaw of B1)", "rad"),
    "phi2": (r"$\phi_2$ (tilt of B2)", "rad"),
    "phi3": (r"$\phi_3$ (azimuth of B2)", "rad"),
    "x_dot": (r"$\dot x$", "m/s"), "y_dot": (r"$\dot y$", "m/s"), "z_dot": (r"$\dot z$", "m/s"),
    "phi1p_dot": (r"$\dot\phi_1'$", "rad/s"), "phi2p_dot": (r"$\dot\phi_2'$", "rad/s"),
    "phi3p_dot": (r"$\dot\phi_3'$", "rad/s"), "phi2_dot": (r"$\dot\phi_2$", "rad/s"),
    "phi3_dot": (r"$\dot\phi_3$", "rad/s"),
    "theta3_dot": (r"$\dot\theta_3$ (lower rotor B3)", "rad/s"),
    "theta4_dot": (r"$\dot\theta_4$ (upper rotor B4)", "rad/s"),
    "T1c3": (r"$T_{1c3}$ (B1 on Bc, about $u_3^{(1)}$)", "N m"),
    "Tc22": (r"$T_{c22}$ (Bc on B2, about $u_2^{(2)}$)", "N m"),
    "T233": (r"$T_{233}$ (B2 on lower rotor B3)", "N m"),
    "T243": (r"$T_{243}$ (B2 on upper rotor B4)", "N m"),
}

FIGURES = [
    # file name, title, one list of columns per subplot
    ("inputs.png", "Input torques (cf. thesis Fig. 6.2)", [["T1c3"], ["Tc22"], ["T233", "T243"]]),
    ("positions_1.png", "First set of position states (cf. Fig. 6.3)", [["x"], ["y"], ["z"]]),
    ("positions_2.png", "Second set of position states (cf. Fig. 6.4)",
     [["phi1p"], ["phi2p"], ["phi3p"], ["phi2"], ["phi3"]]),
    ("velocities_1.png", "First set of velocity states (cf. Fig. 6.5)", [["x_dot"], ["y_dot"], ["z_dot"]]),
    ("velocities_2.png", "Second set of velocity states (cf. Fig. 6.6)",
     [["phi1p_dot"], ["phi2p_dot"], ["phi3p_dot"], ["phi2_dot"], ["phi3_dot"]]),
    ("velocities_3.png", "Third set of velocity states (cf. Fig. 6.7)", [["theta3_dot"], ["theta4_dot"]]),
]

REACTIONS = ["F1c1", "F1c2", "F1c3", "Fc21", "Fc22", "Fc23", "F231", "F232", "F233", "F241",
             "F242", "F243", "M1c1", "M1c2", "Mc21", "Mc23", "M231", "M232", "M241", "M242"]


def read_csv(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        sys.exit("plot_trajectory.py: cannot read '%s': %s" % (path, e.strerror))
    if not rows:
        sys.exit("plot_trajectory.py: %s is empty" % path)
    header = rows[0]
    for line, r in enumerate(rows[1:], start=2):
        if r and len(r) != len(header):
            sys.exit("plot_trajectory.py: %s line %d: %d fields, expected %d" % (path, line, len(r), len(header)))
    try:
        data = np.array([[float(v) for v in r] for r in rows[1:] if r], dtype=float)
    except ValueError as e:
        sys.exit("plot_trajectory.py: %s: %s" % (path, e))
    if data.size == 0:
        sys.exit("plot_trajectory.py: %s has a header but no rows" % path)
    if data.ndim == 1:
        data = data.reshape(1, -1)
    return {name: data[:, i] for i, name in enumerate(header)}


def plot_group(cols, fname, title, panels, out_dir, suptitle):
    t = cols["t"]
    missing = [c for p in panels for c in p if c not in cols]
    if missing:
        sys.exit("plot_trajectory.py: the CSV lacks the columns %s" % ", ".join(missing))
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(8, 1.9 * len(panels) + 1.0),
                             squeeze=False)
    for ax, panel in zip(axes[:, 0], panels):
        unit = LABELS[panel[0]][1]
        for c in panel:
            ax.plot(t, cols[c], label=LABELS[c][0], linewidth=1.4)
        ax.set_ylabel("[%s]" % unit)
        ax.grid(True, alpha=0.35)
        ax.legend(loc="best", fontsize=9)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useOffset=False)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(title + ("\n" + suptitle if suptitle else ""), fontsize=11)
    fig.tight_layout()
    path = os.path.join(out_dir, fname)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_reactions(cols, out_dir, suptitle):
    t = cols["t"]
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 7))
    for ax in axes:
        ax.set_prop_cycle(color=plt.cm.tab20.colors)
    for name in REACTIONS[:12]:
        axes[0].plot(t, cols[name], label=name, linewidth=1.0)
    for name in REACTIONS[12:]:
        axes[1].plot(t, cols[name], label=name, linewidth=1.0)
    axes[0].set_ylabel("forces [N]")
    axes[1].set_ylabel("moments [N m]")
    axes[1].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.35)
        ax.legend(loc="upper left", fontsize=7, ncol=4)
    fig.suptitle("Reactions R, Eq. (3.85)" + ("\n" + suptitle if suptitle else ""), fontsize=11)
    fig.tight_layout()
    path = os.path.join(out_dir, "reactions.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


STEWART_LENGTHS = ["s1", "s2", "s3"]
STEWART_FORCES = ["f1", "f2", "f3"]


def plot_stewart(cols, out_dir, suptitle):
    """Actuator sizing: leg strokes (length minus the initial length) and leg forces."""
    t = cols["t"]
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 8))
    for k, name in enumerate(STEWART_LENGTHS):
        axes[0].plot(t, cols[name], label="%s (leg %d)" % (name, k + 1), linewidth=1.2)
        axes[1].plot(t, 1e3 * (cols[name] - cols[name][0]), label="%s - %s(t0)" % (name, name), linewidth=1.2)
    for k, name in enumerate(STEWART_FORCES):
        axes[2].plot(t, cols[name], label="%s (leg %d)" % (name, k + 1), linewidth=1.2)
    axes[0].set_ylabel("leg length [m]")
    axes[1].set_ylabel("stroke [mm]")
    axes[2].set_ylabel("leg force [N]\n(+: pushes the platform)")
    axes[2].set_xlabel("t [s]")
    peak = max(float(np.max(np.abs(cols[n]))) for n in STEWART_FORCES)
    stroke = max(float(np.max(cols[n]) - np.min(cols[n])) for n in STEWART_LENGTHS)
    for ax in axes:
        ax.grid(True, alpha=0.35)
        ax.legend(loc="upper left", fontsize=8, ncol=3)
    fig.suptitle("Stewart legs (Eqs. 5.36-5.52): stroke range %.3g mm, peak |f| %.3g N" % (1e3 * stroke, peak)
                 + ("\n" + suptitle if suptitle else ""), fontsize=11)
    fig.tight_layout()
    path = os.path.join(out_dir, "stewart.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", help="trajectory CSV written by `acuav simulate`")
    ap.add_argument("--out-dir", default=".", help="directory for the PNG files (created)")
    ap.add_argument("--title", default="", help="second title line of every figure")
    args = ap.parse_args(argv)
    cols = read_csv(args.csv)
    if "t" not in cols:
        sys.exit("plot_trajectory.py: %s has no column 't'" % args.csv)
    os.makedirs(args.out_dir, exist_ok=True)
    written = [plot_group(cols, f, title, panels, args.out_dir, args.title) for f, title, panels in FIGURES]
    if all(r in cols for r in REACTIONS):
        written.append(plot_reactions(cols, args.out_dir, args.title))
    if all(c in cols for c in STEWART_LENGTHS + STEWART_FORCES):
        written.append(plot_stewart(cols, args.out_dir, args.title))
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (OSError, ValueError, KeyError) as e:  # one line, no traceback
        sys.exit("plot_trajectory.py: error: %s" % e)
