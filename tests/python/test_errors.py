"""The exceptions of acuav from Python: one class per C++ type (its dynamic type, not a base),
a hierarchy that mirrors C++ (docs/python.md, "Errors"; include/acuav/errors.hpp), the C++ reason
as `reason`, CVODE's flag on CvodeError, and a divergence raised as an IntegrationError.

References: the documented hierarchy and reasons; CVODE's flag CV_TOO_MUCH_WORK (-1) for a run
over max_steps; for a divergence the direct call of the same dynamics at the same state, whose
acceleration is not finite, and the state that the failed step leaves finite."""
import numpy as np
import pytest

import acuav

#: A torque that overflows qdd at any finite state: |Tc22| / J of the platform > DBL_MAX.
OVERFLOWING_TORQUE = 1e306
HOVER_QD = np.array([0, 0, 0, 0, 0, 0, 0, 0, -627.79, 627.79], dtype=float)


def test_hierarchy_mirrors_cpp():
    # Identity: the table of docs/python.md.
    assert issubclass(acuav.Error, RuntimeError)
    assert issubclass(acuav.InvalidInputError, acuav.Error)
    assert issubclass(acuav.InvalidInputError, ValueError)
    assert issubclass(acuav.InvalidParameterError, acuav.InvalidInputError)
    assert issubclass(acuav.InvalidParameterError, ValueError)
    assert issubclass(acuav.SingularConfigurationError, acuav.Error)
    assert issubclass(acuav.SingularConfigurationError, ArithmeticError)
    assert issubclass(acuav.IntegrationError, acuav.Error)
    assert issubclass(acuav.IntegrationError, RuntimeError)
    for cls in (acuav.NonFiniteStateError, acuav.StepBudgetError, acuav.CvodeError):
        assert issubclass(cls, acuav.IntegrationError)
    assert issubclass(acuav.ForwardKinematicsError, acuav.Error)
    assert issubclass(acuav.ForwardKinematicsError, ValueError)
    assert issubclass(acuav.IoError, acuav.Error) and issubclass(acuav.IoError, OSError)
    for cls in (acuav.Error, acuav.InvalidInputError, acuav.InvalidParameterError,
                acuav.SingularConfigurationError, acuav.IntegrationError,
                acuav.NonFiniteStateError, acuav.StepBudgetError, acuav.CvodeError,
                acuav.ForwardKinematicsError, acuav.IoError):
        assert cls.__module__ == "acuav" and cls.__doc__
        assert cls.__name__ in acuav.__all__


def test_each_failure_is_its_own_class_with_its_reason(model):
    with pytest.raises(acuav.InvalidParameterError) as e:
        acuav.Model(m1=-1.0)
    assert type(e.value) is acuav.InvalidParameterError and e.value.reason == "invalid_parameter"
    q = np.zeros(10)
    q[4] = np.pi / 2  # gimbal lock: cos(phi2') = 0, Eq. (2.9)
    with pytest.raises(acuav.SingularConfigurationError) as e:
        acuav.forward_dynamics(model, q, HOVER_QD, np.zeros(4))
    assert e.value.reason == "gimbal_lock"
    with pytest.raises(acuav.SingularConfigurationError) as e:  # a direct call: no integration
        acuav.forward_dynamics(model, np.zeros(10), HOVER_QD, [0, OVERFLOWING_TORQUE, 0, 0])
    assert e.value.reason == "non_finite_result"
    assert not isinstance(e.value, acuav.IntegrationError)
    with pytest.raises(acuav.ForwardKinematicsError) as e:
        acuav.stewart.forward_kinematics([1.0, 1.0, 1.0])  # longer than any leg reaches
    assert e.value.reason == "infeasible"
    bad = np.zeros((2, 5, 4))
    bad[1, 3, 2] = np.nan  # the C++ check of Q, with the trajectory and the time in front
    with pytest.raises(acuav.InvalidInputError, match=r"rollout trajectory 1: Q\[2\] \(T233\)") as e:
        acuav.rollout(model, np.zeros((2, 10)), np.zeros((2, 10)), bad, 1e-3)
    assert type(e.value) is acuav.InvalidInputError and e.value.reason == "invalid_input"


def test_cvode_error_keeps_its_flag():
    # A run limited to one step per output interval: CVODE's CV_TOO_MUCH_WORK (-1). The
    # message keeps the context that simulate() puts in front, and the class its dynamic type.
    with pytest.raises(acuav.CvodeError, match="simulate 'free': CVODE failed with CV_TOO_MUCH_WORK") as e:
        acuav.simulate("free", **{"integrator.max_steps": 1, "time.t_end": 0.1})
    assert e.value.flag == -1
    assert e.value.flag_name == "CV_TOO_MUCH_WORK"
    assert e.value.reason == "solver_failure"
    assert 0.0 < e.value.time < 0.1


@pytest.mark.skipif(not hasattr(acuav, "Simulator"),
                    reason="built without acuav::Simulator (integration/simulator.hpp)")
@pytest.mark.parametrize("integrator", ["rk4", "cvode-bdf"])
def test_diverging_simulator_step_raises_integration_error(model, integrator):
    q0 = np.zeros(10)
    tau = np.array([0.0, OVERFLOWING_TORQUE, 0.0, 0.0])
    # The reference: the dynamics at this state and torque have no finite acceleration.
    with pytest.raises(acuav.SingularConfigurationError):
        acuav.forward_dynamics(model, q0, HOVER_QD, tau)
    sim = acuav.Simulator(model, q0, HOVER_QD, integrator=integrator)
    with pytest.raises(acuav.IntegrationError) as e:
        sim.step(tau, 0.01)
    assert isinstance(e.value, acuav.NonFiniteStateError)
    assert e.value.reason == "non_finite_state"
    assert e.value.component_name.endswith("_ddot")
    assert sim.t == 0.0 and np.all(np.isfinite(sim.x)) and np.array_equal(sim.qd, HOVER_QD)

