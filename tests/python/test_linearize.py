"""acuav.linearize: agreement with `acuav linearize` to the last bit, A and B against central
differences of acuav.reduced_dynamics, the modes against numpy's eigenvalues, bad input."""
import json

import numpy as np
import pytest

import acuav
from conftest import csv_arg, random_states, requires_cli, run_cli, run_cli_json

FREE = ["x", "y", "phi3p", "theta3", "theta4"]  # the coordinates that do not enter f at hover


def assert_equals_cli(lm, ref):
    assert lm.x_names == ref["x"] and lm.u_names == ref["u"]
    assert np.array_equal(lm.A, np.array(ref["A"]))
    assert np.array_equal(lm.B, np.array(ref["B"]))
    assert lm.controllable_rank == ref["controllable_rank"]
    assert lm.verdict == ref["verdict"]
    assert len(lm.modes) == len(ref["modes"])
    for m, r in zip(lm.modes, ref["modes"]):
        assert (m.re, m.im, m.wn, m.zeta) == (r["re"], r["im"], r["wn"], r["zeta"])
        assert (m.algebraic, m.geometric, m.stability) == (r["algebraic"], r["geometric"], r["stability"])
        assert (m.controllable, m.uncontrollable_directions) == (r["controllable"], r["uncontrollable_directions"])
        assert m.dominant == r["dominant"]


@requires_cli
def test_generic_state_equals_cli_bit_for_bit(model):
    q, qd, tau = random_states(1, seed=21)
    lm = acuav.linearize(model, q[0], qd[0], tau[0], remove=["theta3", "theta4"])
    ref = run_cli_json("linearize", "--state", csv_arg(np.concatenate([q[0], qd[0]])),
                       "--torques", csv_arg(tau[0]), "--remove", "theta3,theta4")
    assert len(lm.x_names) == 18 and lm.A.shape == (18, 18) and lm.B.shape == (18, 4)
    assert_equals_cli(lm, ref)


@requires_cli
def test_to_json_is_the_cli_text_and_reads_back_exactly(model):
    # References: the text `acuav linearize` prints for the same state (another front end), and
    # the 17-digit round trip (json.loads gives A and B to the last bit).
    q, qd, tau = random_states(1, seed=22)
    lm = acuav.linearize(model, q[0], qd[0], tau[0], remove=["theta3", "theta4"])
    text = lm.to_json()
    assert text == run_cli("linearize", "--state", csv_arg(np.concatenate([q[0], qd[0]])),
                           "--torques", csv_arg(tau[0]), "--remove", "theta3,theta4")
    assert_equals_cli(lm, json.loads(text))


@requires_cli
def test_hover_with_tilt_servo_and_loads_equals_cli(model, trim):
    q, qd = acuav.hover_state(trim)
    lm = acuav.linearize(model, q, qd, trim.tau, remove=",".join(FREE), tilt_servo=(2.0, 0.5))
    ref = run_cli_json("linearize", "--remove", ",".join(FREE), "--tilt-servo", "2,0.5")
    assert_equals_cli(lm, ref)
    assert lm.K.shape == (4, 15) and np.array_equal(lm.u0, trim.tau)  # u0 + K x0, x0 = hover
    loads = acuav.Loads(downwash=False, damping=False)
    t2 = acuav.hover_trim(model, loads=loads)
    q2, qd2 = acuav.hover_state(t2)
    lm2 = acuav.linearize(model, q2, qd2, t2.tau, loads=loads)
    assert_equals_cli(lm2, run_cli_json("linearize", "--no-downwash", "--no-damping"))
    assert lm2.K is None


def test_jacobians_against_central_differences(model):
    # Reference: central differences of acuav.reduced_dynamics (an independent path: the
    # double solve, no AutoDiff), step h_j = 1e-6 max(1, |x_j|), one batched call.
    q, qd, tau = random_states(1, seed=5)
    x, u = np.concatenate([q[0], qd[0]]), tau[0]
    lm = acuav.linearize(model, q[0], qd[0], u, modal=False)
    assert lm.modes == [] and lm.A.shape == (20, 20) and lm.x_names == list(acuav.STATE_NAMES)
    h = 1e-6 * np.maximum(1.0, np.abs(np.concatenate([x, u])))
    E = np.diag(h)
    X = np.vstack([np.tile(x, (24, 1)) + E[:, :20], np.tile(x, (24, 1)) - E[:, :20]])
    U = np.vstack([np.tile(u, (24, 1)) + E[:, 20:], np.tile(u, (24, 1)) - E[:, 20:]])
    qdd = acuav.reduced_dynamics(model, X[:, :10], X[:, 10:], U)
    f = np.hstack([X[:, 10:], qdd])  # x' = [qd; qdd]
    J = ((f[:24] - f[24:]) / (2 * h[:, None])).T  # (20, 24) = [A B]
    fd_A, fd_B = J[:, :20], J[:, 20:]
    scale = np.maximum(1.0, np.abs(np.hstack([fd_A, fd_B])).max(axis=1, keepdims=True))
    assert np.max(np.abs(lm.A - fd_A) / scale) < 1e-6
    assert np.max(np.abs(lm.B - fd_B) / scale) < 1e-6
    # The reactions: the same differences of forward_dynamics().R.
    R = acuav.forward_dynamics(model, X[:, :10], X[:, 10:], U).R
    JR = ((R[:24] - R[24:]) / (2 * h[:, None])).T
    sr = np.maximum(1.0, np.abs(JR).max(axis=1, keepdims=True))
    assert np.max(np.abs(np.hstack([lm.dR_dx, lm.dR_du]) - JR) / sr) < 1e-6
    assert np.array_equal(lm.xdot[10:], acuav.forward_dynamics(model, q[0], qd[0], u).qdd)


@pytest.mark.parametrize("remove", [[], FREE], ids=["20 states", "15 states"])
def test_modes_are_the_eigenvalues_of_A(model, trim, remove):
    # Reference: numpy.linalg.eigvals (LAPACK), an independent eigen-solver, and numpy's
    # matrix_rank (an SVD); the conventions of modal.hpp (one entry per distinct eigenvalue, a
    # pair once with im > 0; zero modes at 0; zeta = -re/wn).
    q, qd = acuav.hover_state(trim)
    lm = acuav.linearize(model, q, qd, trim.tau, remove=remove)
    n = lm.A.shape[0]
    ev = np.linalg.eigvals(lm.A)
    # Every eigenvalue is accounted for: the counts sum to n, and each mode claims `algebraic` of
    # numpy's eigenvalues (and as many conjugates for a pair) within its cluster's radius: 1e-3
    # at zero (a Jordan block of size k at 0 splits by about (1e-16 ||A||)^(1/k)), 1e-6 relative
    # elsewhere. Each of numpy's eigenvalues is claimed once.
    assert sum(m.count for m in lm.modes) == n == len(ev)
    assert sum(lm.verdict.values()) == n
    claimed = np.zeros(n, dtype=int)
    for m in lm.modes:
        for lam in ([m.eigenvalue, np.conj(m.eigenvalue)] if m.im > 0 else [m.eigenvalue]):
            near = np.abs(ev - lam) <= (1e-3 if m.zero else 1e-6 * abs(lam))
            assert near.sum() == m.algebraic, (lam, ev[near])
            claimed += near
    assert np.all(claimed == 1)
    zero = [m for m in lm.modes if m.zero]
    assert len(zero) == 1
    rank = np.linalg.matrix_rank(lm.A, tol=1e-9 * max(1.0, np.abs(lm.A).max()))
    assert zero[0].geometric == n - rank
    for m in lm.modes:
        if m.zero:
            continue
        assert np.min(np.abs(ev - m.eigenvalue)) < 1e-8 * abs(m.eigenvalue)
        assert m.zeta == pytest.approx(-m.re / m.wn)
        v = m.vector
        assert np.allclose(lm.A @ v, m.eigenvalue * v, atol=1e-8 * m.wn)
    # The unstable mode: numpy's one eigenvalue with a positive real part (to 1e-10); near
    # +2.8 1/s, the independent model of the hover (docs/linearization.md).
    unstable = [m for m in lm.modes if m.stability == "unstable"]
    ref = ev[ev.real > 1e-6]
    assert len(unstable) == 1 and len(ref) == 1 and ref[0].imag == 0
    assert unstable[0].re == pytest.approx(ref[0].real, rel=1e-10)
    assert unstable[0].re == pytest.approx(2.8, abs=0.05)
    assert unstable[0].doubling_time == pytest.approx(np.log(2) / unstable[0].re)
    assert lm.verdict["unstable"] == 1


def test_linearize_bad_input(model, trim):
    q, qd = acuav.hover_state(trim)
    tau = trim.tau
    with pytest.raises(ValueError, match=r"q: expected shape \(10,\) \(one state"):
        acuav.linearize(model, np.tile(q, (2, 1)), np.tile(qd, (2, 1)), np.tile(tau, (2, 1)))
    with pytest.raises(ValueError, match=r"tau: expected shape \(4,\)"):
        acuav.linearize(model, q, qd, tau[:3])
    bad = qd.copy(); bad[3] = np.nan
    with pytest.raises(ValueError, match="state phi1p_dot is not finite"):
        acuav.linearize(model, q, bad, tau)
    with pytest.raises(ValueError, match="unknown state name 'nope'"):
        acuav.linearize(model, q, qd, tau, remove=["x", "nope"])
    with pytest.raises(ValueError, match="removed twice"):
        acuav.linearize(model, q, qd, tau, remove="x,x")
    with pytest.raises(ValueError, match="remove: empty name at position 2 in 'x,,y'"):
        acuav.linearize(model, q, qd, tau, remove="x,,y")
    with pytest.raises(ValueError, match="tilt_servo"):
        acuav.linearize(model, q, qd, tau, tilt_servo=(1.0,))
    with pytest.raises(ValueError, match="dominant_fraction"):
        acuav.linearize(model, q, qd, tau, dominant_fraction=-1)
    with pytest.raises(ValueError, match="dtype"):
        acuav.linearize(model, q.astype(complex), qd, tau)
    gimbal = q.copy(); gimbal[4] = np.pi / 2
    with pytest.raises(acuav.SingularConfigurationError):
        acuav.linearize(model, gimbal, qd, tau)
