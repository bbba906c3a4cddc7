"""acuav.stewart: agreement with `acuav stewart` to the last bit, closed forms, errors."""
import math

import numpy as np
import pytest

import acuav
from acuav import stewart
from conftest import csv_arg, requires_cli, run_cli_json


@requires_cli
@pytest.mark.parametrize("phi2, phi3", [(0.1, 0.2), (0.25, -1.3), (-0.05, 2.9)])
def test_legs_and_forces_equal_cli(phi2, phi3):
    M = np.array([0.02, -0.01, 0.005])
    ref = run_cli_json("stewart", "--tilt", csv_arg([phi2, phi3]), "--moment", csv_arg(M))
    L = stewart.legs(phi2, phi3)
    assert np.array_equal(L.s, ref["s"])
    assert np.array_equal(L.mu.T, ref["mu"])  # the CLI lists mu_k by leg; Legs.mu by column
    assert L.cond == ref["cond"]
    assert np.array_equal(stewart.forces(phi2, phi3, M), ref["f"])


@requires_cli
def test_forward_kinematics_equals_cli(tmp_path):
    p = tmp_path / "p.json"
    p.write_text('{"phi3pp": 1.0471975511965976}')
    model = acuav.Model(phi3pp=math.pi / 3)
    s = stewart.legs(0.15, 0.7, geometry=model).s
    ref = run_cli_json("stewart", "--params", p, "--lengths", csv_arg(s))
    r = stewart.forward_kinematics(s, geometry=model)
    assert (r.phi2, r.phi3, r.iterations) == (ref["phi2"], ref["phi3"], ref["iterations"])


def test_neutral_pose_closed_form():
    # Reference: at zero tilt every leg has the length sqrt(l0^2 + (b0 - d0)^2) (D_k, E_k on the
    # same ray, Eqs. 5.36-5.39) and points along (-(b0 - d0) m_k + l0 u3) / s.
    g = stewart.Geometry()
    L = stewart.legs(0.0, 0.0, geometry=g)
    s = math.hypot(g.l0, g.b0 - g.d0)
    assert L.s == pytest.approx([s] * 3, rel=1e-15)
    assert L.mu[:, 0] == pytest.approx([-(g.b0 - g.d0) / s, 0, g.l0 / s], rel=1e-14)
    assert g.length_range[0] < s < g.length_range[1]


def test_forward_inverts_inverse_kinematics():
    g = stewart.Geometry(phi3pp=math.pi / 3)
    # Gauss-Newton is local: far tilts need a start on their branch.
    for phi2, phi3, start in [(0.1, 0.3, (0, 0)), (0.05, 1.5, (0, 0)), (0.2, -2.0, (0.15, -1.8))]:
        r = stewart.forward_kinematics(stewart.legs(phi2, phi3, g).s, geometry=g, initial=start)
        assert (r.phi2, r.phi3) == pytest.approx((phi2, phi3), abs=1e-12)


def test_forces_solve_the_moment_balance():
    # Reference: Eq. (5.52), H f d0 = M1c.
    g = stewart.Geometry(phi3pp=math.pi / 3)
    M = np.array([0.03, 0.01, -0.02])
    L = stewart.legs(0.2, 0.4, g)
    f = stewart.forces(0.2, 0.4, M, geometry=g)
    assert L.H @ f * g.d0 == pytest.approx(M, abs=1e-15)


def test_errors():
    with pytest.raises(acuav.InvalidParameterError, match="parameter 'd0'"):
        stewart.Geometry(d0=-1)
    with pytest.raises(ValueError, match="phi2"):
        stewart.legs(float("nan"), 0.0)
    with pytest.raises(acuav.SingularConfigurationError, match="singular pose"):
        stewart.forces(0.0, 0.0, [0.01, 0, 0])  # phi3'' = 0: the neutral pose is singular
    with pytest.raises(acuav.ForwardKinematicsError, match="infeasible"):
        stewart.forward_kinematics([1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match=r"lengths: expected shape \(3,\)"):
        stewart.forward_kinematics([0.1, 0.1])
    with pytest.raises(TypeError, match="geometry"):
        stewart.legs(0.1, 0.1, geometry="thesis")
