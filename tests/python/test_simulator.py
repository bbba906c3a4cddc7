"""acuav.Simulator: stepping from Python (the interface of a Python controller)."""
import numpy as np
import pytest

import acuav

pytestmark = pytest.mark.skipif(not hasattr(acuav, "Simulator"),
                                reason="built without acuav::Simulator (integration/simulator.hpp)")


def hover_controller(trim):
    """A cascade written in Python around the trim: altitude by the collective rotor speed
    (each rotor's speed by its motor torque), the platform tilt phi2 as the x-y attitude
    (its reference from the position error, corrected by the base pitch), phi3 held at 0."""
    w0, T0 = trim.omega4, trim.T243

    def control(q, qd):
        w = w0 + 128.0 * (0.0 - q[2]) + 90.0 * (0.0 - qd[2])
        T243 = T0 + 1e-3 * (w - qd[9])
        T233 = -T0 + 1e-3 * (-w - qd[8])
        phi2_ref = -(0.2 * q[0] + 0.3 * qd[0]) - q[4]
        Tc22 = -0.5 * (q[6] - phi2_ref) - 0.05 * qd[6]
        T1c3 = -0.5 * q[7] - 0.05 * qd[7]
        return np.array([T1c3, Tc22, T233, T243])

    return control


@pytest.mark.parametrize("integrator", ["rk4", "cvode-bdf"])
def test_python_controller_holds_hover_for_10_s(model, trim, integrator):
    # Reference: the hover trim is the equilibrium (Section 6.2); from a 5 cm drop and a
    # 0.02 rad platform tilt the loop must come back and stay within a few mm for 10 s.
    q, qd = acuav.hover_state(trim)
    q = q.copy()
    q[2], q[6] = -0.05, 0.02
    sim = acuav.Simulator(model, q, qd, integrator=integrator)
    control = hover_controller(trim)
    worst_angle = 0.0
    for _ in range(1000):  # 100 Hz for 10 s
        sim.step(control(sim.q, sim.qd), 0.01)
        worst_angle = max(worst_angle, np.max(np.abs(sim.q[3:8])))
    assert sim.t == pytest.approx(10.0, abs=1e-9)
    assert np.max(np.abs(sim.q[:3])) < 2e-3       # back at the origin [m]
    assert np.max(np.abs(sim.qd[:8])) < 2e-3      # at rest
    assert worst_angle < 0.03                     # no attitude excursion on the way [rad]
    assert sim.qd[9] == pytest.approx(trim.omega4, rel=1e-3)


def test_rk4_simulator_equals_rollout(model, trim):
    # Reference: the same RK4 steps through acuav.rollout (Rk4Integrator::step, 1 ms).
    q, qd = acuav.hover_state(trim)
    q = q.copy(); q[6] = 0.05
    tau = trim.tau + [0.0, 0.002, 0.0, 0.0]
    sim = acuav.Simulator(model, q, qd, integrator="rk4", rk4_step=1e-3)
    for _ in range(100):
        sim.step(tau, 1e-3)
    ref = acuav.rollout(model, q[None], qd[None], np.tile(tau, (1, 100, 1)), 1e-3)[0, -1]
    # The Simulator's step lands on t + dt (its last substep is t_end - t, which differs from
    # dt by rounding), so the two agree to rounding, not bit for bit.
    assert np.allclose(sim.x, ref, rtol=1e-12, atol=1e-13)
    assert np.array_equal(sim.x, np.concatenate([sim.q, sim.qd]))
    res = acuav.forward_dynamics(model, sim.q, sim.qd, tau)
    assert np.array_equal(sim.reactions, res.R) and np.array_equal(sim.qdd, res.qdd)
    assert np.array_equal(sim.tau, tau)


def test_simulator_bad_input(model, trim):
    q, qd = acuav.hover_state(trim)
    with pytest.raises(ValueError, match=r"q0: expected shape \(10,\)"):
        acuav.Simulator(model, q[:5], qd)
    with pytest.raises(ValueError, match="integrator"):
        acuav.Simulator(model, q, qd, integrator="euler")
    sim = acuav.Simulator(model, q, qd, integrator="rk4")
    with pytest.raises(ValueError, match=r"tau: expected shape \(4,\)"):
        sim.step([0, 0, 0], 0.01)
    with pytest.raises(ValueError, match="dt"):
        sim.step(trim.tau, -0.01)
    with pytest.raises(ValueError, match=r"Q\[2\]"):
        sim.step([0, 0, np.nan, 0], 0.01)
    assert sim.t == 0.0 and np.array_equal(sim.q, q)  # unchanged by the failed calls
    qq = q.copy(); qq[4] = np.pi / 2
    with pytest.raises(acuav.SingularConfigurationError):
        acuav.Simulator(model, qq, qd, integrator="rk4").step(trim.tau, 0.01)


def test_default_integrator_is_the_scenario_default(model, trim, tmp_path):
    # Identity: the Simulator's default integrator is the one a scenario file without an
    # "integrator" block runs (the C++ IntegratorOptions default, cvode-bdf), and the names are
    # those of the one table (integration/options.hpp).
    q, qd = acuav.hover_state(trim)
    assert "integrator=cvode-bdf" in repr(acuav.Simulator(model, q, qd))
    for name in ("cvode-bdf", "cvode-adams", "rk4"):
        assert f"integrator={name}" in repr(acuav.Simulator(model, q, qd, integrator=name))
    with pytest.raises(ValueError, match="cvode-bdf|cvode-adams|rk4"):
        acuav.Simulator(model, q, qd, integrator="dq")
