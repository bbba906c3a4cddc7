"""Shared fixtures of the Python test suite (run: /usr/bin/python3 -m pytest tests/python -q with
PYTHONPATH=<build>/python; scripts/test_python.sh does both).

The references: the `acuav` CLI (the C++ library behind a different front end; it prints
17 significant digits, so its numbers read back to the same doubles), closed forms, and
independent formulations written here in numpy.
"""
import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

import acuav

REPO = pathlib.Path(__file__).resolve().parents[2]


def _find_cli():
    """$ACUAV_CLI, else the `acuav` program next to the build's python/ folder."""
    env = os.environ.get("ACUAV_CLI")
    if env:
        return env
    cand = pathlib.Path(acuav.__file__).resolve().parents[2] / "acuav"
    if cand.is_file() and os.access(cand, os.X_OK):
        return str(cand)
    return shutil.which("acuav")


CLI = _find_cli()
requires_cli = pytest.mark.skipif(CLI is None, reason="the acuav CLI was not built (set ACUAV_CLI)")


def run_cli(*args, stdin=None):
    """Runs the CLI; returns stdout. Fails the test on a non-zero exit."""
    p = subprocess.run([CLI, *map(str, args)], input=stdin, capture_output=True, text=True,
                       check=False)
    assert p.returncode == 0, p.stderr
    return p.stdout


def run_cli_json(*args):
    return json.loads(run_cli(*args))


def csv_arg(v):
    return ",".join(repr(float(x)) for x in np.asarray(v, dtype=float).ravel())


@pytest.fixture(scope="session")
def model():
    return acuav.Model()


@pytest.fixture(scope="session")
def trim(model):
    return acuav.hover_trim(model)


def random_states(n, seed=1):
    """n states around hover with tilts, rates and torques of the size a flight sees."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(-1, 1, (n, 10)) * [1, 1, 1, 0.5, 0.5, 3, 0.3, 3, 3, 3]
    qd = rng.uniform(-1, 1, (n, 10)) * [2, 2, 2, 1, 1, 1, 1, 1, 50, 50]
    qd[:, 8] += -628.0
    qd[:, 9] += 628.0
    tau = rng.uniform(-1, 1, (n, 4)) * [0.05, 0.05, 0.1, 0.1] + [0, 0, -0.61, 0.61]
    return q, qd, tau
