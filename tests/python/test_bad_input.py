"""Bad input: wrong shapes, dtypes and NaN raise ValueError naming the array (and the row);
wrong types TypeError; singular states SingularConfigurationError. Nothing returns a NaN."""
import numpy as np
import pytest

import acuav

Z10, Z4 = np.zeros(10), np.zeros(4)


@pytest.mark.parametrize("q, qd, tau, match", [
    (np.zeros(9), Z10, Z4, r"q: expected shape \(10,\) or \(N, 10\), got \(9,\)"),
    (Z10, np.zeros((10, 1)), Z4, r"qd: expected shape .* got \(10, 1\)"),
    (Z10, Z10, np.zeros(5), r"tau: expected shape \(4,\)"),
    (np.zeros((3, 10)), np.zeros((3, 10)), Z4, r"q, qd, tau: expected shapes"),
    (np.zeros((3, 10)), np.zeros((2, 10)), np.zeros((3, 4)), r"q, qd, tau: expected shapes"),
    (np.zeros((2, 2, 10)), Z10, Z4, r"q: expected shape"),
    (np.float64(0.0), Z10, Z4, r"q: expected shape .* got \(\)"),
    (Z10.astype(complex), Z10, Z4, "q: expected an array of real numbers, got dtype complex128"),
    (Z10.astype(bool), Z10, Z4, "q: expected an array of real numbers, got dtype bool"),
    (Z10, ["a"] * 10, Z4, "qd: expected an array of real numbers, got dtype <U1"),
    (Z10, Z10, [0, 0, None, 0], "tau: expected an array of real numbers, got dtype object"),
    (Z10, Z10, [[0, 0], [0]], "tau: expected an array of real numbers"),
    (None, Z10, Z4, "q: expected an array of real numbers"),
])
def test_wrong_shapes_and_dtypes(model, q, qd, tau, match):
    for f in (acuav.forward_dynamics, acuav.reduced_dynamics):
        with pytest.raises(ValueError, match=match):
            f(model, q, qd, tau)


@pytest.mark.parametrize("name, index", [("q", 3), ("qd", 9), ("tau", 2)])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_input_names_the_element(model, name, index, bad):
    args = {"q": np.zeros(10), "qd": np.zeros(10), "tau": np.zeros(4)}
    args[name][index] = bad
    lib = {"q": "q", "qd": "qd", "tau": "Q"}[name]  # the library calls the torques Q
    with pytest.raises(ValueError, match=rf"{lib}\[{index}\] \(\w+\): expected a finite number"):
        acuav.forward_dynamics(model, args["q"], args["qd"], args["tau"])


def test_nan_in_a_batch_names_the_row(model):
    q = np.zeros((5, 10))
    q[3, 4] = np.nan
    with pytest.raises(ValueError, match=r"row 3: q\[4\] \(phi2p\): expected a finite number, got nan"):
        acuav.forward_dynamics(model, q, np.zeros((5, 10)), np.zeros((5, 4)))
    with pytest.raises(ValueError, match=r"row 3: q\[4\]"):
        acuav.reduced_dynamics(model, q, np.zeros((5, 10)), np.zeros((5, 4)))


def test_gimbal_lock_is_singular_configuration_error(model):
    q = np.zeros((4, 10))
    q[2, 4] = np.pi / 2
    with pytest.raises(acuav.SingularConfigurationError, match="row 2: singular configuration: gimbal lock") as e:
        acuav.forward_dynamics(model, q, np.zeros((4, 10)), np.zeros((4, 4)))
    assert isinstance(e.value, ArithmeticError)


def test_wrong_object_types(model):
    with pytest.raises(TypeError, match="model: expected acuav.Model, got dict"):
        acuav.forward_dynamics({}, Z10, Z10, Z4)
    with pytest.raises(TypeError, match="loads: expected acuav.Loads or None, got bool"):
        acuav.forward_dynamics(model, Z10, Z10, Z4, loads=True)


def test_error_classes():
    assert issubclass(acuav.InvalidParameterError, ValueError)
    assert issubclass(acuav.SingularConfigurationError, ArithmeticError)
    assert issubclass(acuav.IntegrationError, RuntimeError)
    assert issubclass(acuav.ForwardKinematicsError, ValueError)
    for cls in (acuav.InvalidParameterError, acuav.SingularConfigurationError, acuav.IntegrationError):
        assert cls.__module__ == "acuav" and cls.__doc__
