#!/usr/bin/env python3
"""Benchmarks of the Python bindings against the C++ loops they wrap (docs/performance.md).

    cmake --build build --target acuav_python acuav_python_reference
    PYTHONPATH=build/python /usr/bin/python3 benchmarks/bench_python.py [--build build] [--quick]
        [--only dynamics|rollout|step]

Targets, each a ratio from one run of this script (medians of repeated runs):
  1. forward_dynamics of 100 000 states in one batched call <= 1.3 x the C++ loop over the same
     states (benchmarks/python_reference.cpp, same workspace and output layout);
  2. rollout of 1000 trajectories x 1000 RK4 steps: jobs=2 >= 1.8 x faster than jobs=1;
  3. Simulator.step (RK4) <= 3 us of overhead over the C++ step (when acuav.Simulator exists).
Prints one line per measurement and a JSON summary on the last line (with the 1-minute load
average before and after: the thread scaling needs two free cores).
"""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import acuav


def states(n, seed=1):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-1, 1, (n, 10)) * [1, 1, 1, 0.5, 0.5, 3, 0.3, 3, 3, 3]
    qd = rng.uniform(-1, 1, (n, 10)) * [2, 2, 2, 1, 1, 1, 1, 1, 50, 50] + np.r_[np.zeros(8), -628, 628]
    tau = rng.uniform(-1, 1, (n, 4)) * [0.05, 0.05, 0.1, 0.1] + [0, 0, -0.61, 0.61]
    return q, qd, tau


def median_time(f, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default="build", help="build directory with python_reference")
    ap.add_argument("--quick", action="store_true", help="smaller sizes (a smoke run, no verdicts)")
    ap.add_argument("--only", choices=("dynamics", "rollout", "step"),
                    help="one measurement only (rollout needs no python_reference)")
    args = ap.parse_args()
    ref = pathlib.Path(args.build) / "python_reference"
    if args.only != "rollout" and not ref.exists():
        sys.exit(f"bench_python: {ref} not found; build the target acuav_python_reference")
    model = acuav.Model()
    summary = {"cores": os.cpu_count(), "load_average_1min": os.getloadavg()[0]}
    n = 10_000 if args.quick else 100_000
    reps = 3 if args.quick else 7
    if args.only in (None, "dynamics"):
        bench_dynamics(model, ref, n, reps, summary)
    if args.only in (None, "rollout"):
        bench_rollout(model, args.quick, summary)
    if args.only in (None, "step"):
        bench_step(model, ref, args.quick, reps, summary)
    summary["load_average_1min_after"] = os.getloadavg()[0]
    print(json.dumps(summary))


def bench_dynamics(model, ref, n, reps, summary):
    """1. Batched forward dynamics vs the C++ loop."""
    q, qd, tau = states(n)
    with tempfile.NamedTemporaryFile(suffix=".bin") as f:
        np.hstack([q, qd, tau]).astype("<f8").tofile(f.name)
        out = subprocess.run([str(ref), "dynamics", f.name, str(reps)], check=True,
                             capture_output=True, text=True).stdout.split()
    t_cpp = float(out[0])
    res = acuav.forward_dynamics(model, q, qd, tau)
    assert float(out[2]) == res.R[-1, -1], "the C++ loop and the binding disagree"
    t_py = median_time(lambda: acuav.forward_dynamics(model, q, qd, tau), reps)
    ratio = t_py / t_cpp
    print(f"forward_dynamics batch of {n}: Python {t_py * 1e3:.1f} ms, C++ loop {t_cpp * 1e3:.1f} ms, "
          f"ratio {ratio:.3f} (target <= 1.3); {t_py / n * 1e9:.0f} ns per state")
    summary.update(fd_batch_n=n, fd_python_s=t_py, fd_cpp_s=t_cpp, fd_ratio=ratio)


def bench_rollout(model, quick, summary):
    """2. rollout thread scaling."""
    B, T = (200, 200) if quick else (1000, 1000)
    trim = acuav.hover_trim(model)
    q0 = np.zeros((B, 10))
    qd0 = np.zeros((B, 10))
    qd0[:, 8], qd0[:, 9] = trim.omega3, trim.omega4
    rng = np.random.default_rng(3)
    u = trim.tau + rng.normal(0, 1e-3, (B, T, 4))
    r_reps = 3
    t1 = median_time(lambda: acuav.rollout(model, q0, qd0, u, 1e-3, jobs=1), r_reps)
    t2 = median_time(lambda: acuav.rollout(model, q0, qd0, u, 1e-3, jobs=2), r_reps)
    steps = B * T
    print(f"rollout {B} x {T} RK4 steps: jobs=1 {t1:.2f} s ({t1 / steps * 1e9:.0f} ns/step), "
          f"jobs=2 {t2:.2f} s, scaling {t1 / t2:.2f}x (target >= 1.8)")
    summary.update(rollout_B=B, rollout_T=T, rollout_jobs1_s=t1, rollout_jobs2_s=t2,
                   rollout_scaling=t1 / t2)


def bench_step(model, ref, quick, reps, summary):
    """3. Simulator.step overhead (needs acuav.Simulator)."""
    trim = acuav.hover_trim(model)
    steps = 20_000 if quick else 200_000
    t_step_cpp = float(subprocess.run([str(ref), "rk4-step", str(steps), str(reps)], check=True,
                                      capture_output=True, text=True).stdout)
    summary["rk4_step_cpp_s"] = t_step_cpp
    if hasattr(acuav, "Simulator"):
        q, qd = acuav.hover_state(trim)
        tau_h = trim.tau

        def run():
            sim = acuav.Simulator(model, q, qd, integrator="rk4")
            step = sim.step
            for _ in range(steps):
                step(tau_h, 1e-3)

        t_sim = median_time(run, reps) / steps
        print(f"Simulator.step (RK4, 1 ms): {t_sim * 1e6:.2f} us, C++ step {t_step_cpp * 1e6:.2f} us, "
              f"overhead {(t_sim - t_step_cpp) * 1e6:.2f} us (target <= 3)")
        summary.update(sim_step_s=t_sim, sim_overhead_s=t_sim - t_step_cpp)
    else:
        print(f"C++ RK4 step {t_step_cpp * 1e6:.2f} us; acuav.Simulator not available: no overhead figure")


if __name__ == "__main__":
    main()
