"""acuav.rollout: RK4 written out in numpy over reduced_dynamics (the integrators' right-hand
side) gives the same bits; jobs does not change the result; errors."""
import numpy as np
import pytest

import acuav
from conftest import random_states


def numpy_rk4(model, q0, qd0, tau, dt):
    """Classical RK4 in the operation order of acuav::Rk4Integrator::step."""
    x = np.concatenate([q0, qd0])
    out = []
    f = lambda x, u: np.concatenate([x[10:], acuav.reduced_dynamics(model, x[:10], x[10:], u)])
    for u in tau:
        h2 = 0.5 * dt
        k1 = f(x, u)
        k2 = f(x + h2 * k1, u)
        k3 = f(x + h2 * k2, u)
        k4 = f(x + dt * k3, u)
        x = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        out.append(x)
    return np.array(out)


def test_rollout_equals_rk4_in_numpy_bit_for_bit(model, trim):
    q, qd, _ = random_states(3, seed=21)
    q[:, 3:6] *= 0.2
    rng = np.random.default_rng(4)
    tau = trim.tau + rng.normal(0, 0.01, (3, 40, 4))
    x = acuav.rollout(model, q, qd, tau, 2e-3)
    assert x.shape == (3, 40, 20)
    for b in range(3):
        assert np.array_equal(x[b], numpy_rk4(model, q[b], qd[b], tau[b], 2e-3))


def test_hover_is_held(model, trim):
    # Reference: the trim is an equilibrium (Section 6.2); RK4 keeps it to rounding for 1 s.
    q, qd = acuav.hover_state(trim)
    x = acuav.rollout(model, q[None], qd[None], np.tile(trim.tau, (1, 1000, 1)), 1e-3)
    assert np.max(np.abs(x[0, -1, :8])) < 1e-9
    assert x[0, -1, 18:] == pytest.approx([trim.omega3, trim.omega4], rel=1e-12)


def test_jobs_do_not_change_the_result(model, trim):
    q, qd, _ = random_states(7, seed=2)
    q[:, 3:6] *= 0.2
    tau = np.tile(trim.tau, (7, 25, 1))
    a = acuav.rollout(model, q, qd, tau, 1e-3, jobs=1)
    for jobs in (2, 3, 0, 16):
        assert np.array_equal(acuav.rollout(model, q, qd, tau, 1e-3, jobs=jobs), a)
    # Fortran-ordered and strided input.
    assert np.array_equal(acuav.rollout(model, np.asfortranarray(q), qd, np.asfortranarray(tau), 1e-3), a)
    big = np.zeros((7, 50, 4)); big[:, ::2] = tau
    assert np.array_equal(acuav.rollout(model, q, qd, big[:, ::2], 1e-3), a)


def test_rollout_bad_input(model):
    q, qd = np.zeros((2, 10)), np.zeros((2, 10))
    tau = np.zeros((2, 5, 4))
    with pytest.raises(ValueError, match=r"q0: expected shape \(B, 10\), got \(10,\)"):
        acuav.rollout(model, np.zeros(10), qd, tau, 1e-3)
    with pytest.raises(ValueError, match=r"qd0: expected shape \(2, 10\)"):
        acuav.rollout(model, q, np.zeros((3, 10)), tau, 1e-3)
    with pytest.raises(ValueError, match=r"tau: expected shape \(2, T, 4\), got \(2, 5\)"):
        acuav.rollout(model, q, qd, np.zeros((2, 5)), 1e-3)
    for dt in (0.0, -1e-3, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="dt: expected a positive finite step"):
            acuav.rollout(model, q, qd, tau, dt)
    with pytest.raises(ValueError, match='integrator: expected "rk4"'):
        acuav.rollout(model, q, qd, tau, 1e-3, integrator="euler")
    with pytest.raises(ValueError, match="jobs"):
        acuav.rollout(model, q, qd, tau, 1e-3, jobs=-1)
    bad = tau.copy(); bad[1, 3, 2] = np.nan
    with pytest.raises(ValueError, match=r"rollout trajectory 1: Q\[2\] \(T233\): expected a finite number.*at t = 0.003"):
        acuav.rollout(model, q, qd, bad, 1e-3, jobs=2)
    q_nan = q.copy(); q_nan[0, 0] = np.nan
    with pytest.raises(acuav.IntegrationError, match="rollout trajectory 0: non-finite state"):
        acuav.rollout(model, q_nan, qd, tau, 1e-3)


def test_divergence_is_integration_error(model):
    # Huge joint torques with a large step blow the state up: the run stops with an error
    # naming the trajectory and the time, instead of returning NaN.
    q, qd = np.zeros((2, 10)), np.zeros((2, 10))
    tau = np.zeros((2, 2000, 4)); tau[1, :, 0] = 1e6
    with pytest.raises(acuav.IntegrationError, match="rollout trajectory 1: ") as e:
        acuav.rollout(model, q, qd, tau, 0.05, jobs=2)
    assert isinstance(e.value, acuav.NonFiniteStateError) and e.value.reason == "non_finite_state"
    assert "nan" not in str(e.value).split(":")[0]
