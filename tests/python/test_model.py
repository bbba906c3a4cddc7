"""acuav.Model and acuav.Loads: Table 6.1, overrides by the parameter-file names, from_json,
to_dict, errors naming the key."""
import json
import math
import pickle

import pytest

import acuav


def test_default_is_table_6_1():
    # Reference: Table 6.1 of the thesis (masses, inertias, lengths as printed there).
    m = acuav.Model()
    table = {"m1": 0.5243, "m2": 0.2567, "m3": 0.0221, "m4": 0.0221, "J11": 0.0016,
             "J13": 0.0031, "J21": 6.1739e-4, "J23": 6.7377e-4, "J33": 3.4093e-5,
             "b0": 0.11, "l0": 0.12, "d0": 0.075, "h0": 0.11, "g": 9.81}
    for k, v in table.items():
        assert getattr(m, k) == v, k
    assert m.total_mass == pytest.approx(0.5243 + 0.2567 + 2 * 0.0221, rel=1e-15)
    # omega_switch is the upper root of pM2 w^2 + pM1 w = pM2h w^2 + pM1h w + pM0h.
    a, b, c = m.pM2h - m.pM2, m.pM1h - m.pM1, m.pM0h
    w = max((-b + math.sqrt(b * b - 4 * a * c)) / (2 * a), (-b - math.sqrt(b * b - 4 * a * c)) / (2 * a))
    assert m.omega_switch == pytest.approx(w, rel=1e-12)


def test_overrides_use_the_parameter_file_names():
    m = acuav.Model(m1=0.6, phi3pp=math.pi / 3, Kd=0)
    assert (m.m1, m.phi3pp, m.Kd) == (0.6, math.pi / 3, 0.0)
    assert m.m2 == acuav.Model().m2
    # omega_switch is derived here, so to_dict() leaves it out; given, it is there.
    assert set(acuav.PARAMETER_NAMES) - {"omega_switch"} == set(m.to_dict())
    assert set(acuav.PARAMETER_NAMES) == set(acuav.Model(omega_switch=900.0).to_dict())
    assert "m1=0.6" in repr(m)


def test_omega_switch_recomputed_from_the_fits_unless_given():
    m = acuav.Model(pM0h=7.0)
    assert m.omega_switch != acuav.Model().omega_switch
    # Reference: the crossing condition itself at the recomputed speed.
    w = m.omega_switch
    assert m.pM2 * w * w + m.pM1 * w == pytest.approx(m.pM2h * w * w + m.pM1h * w + m.pM0h, rel=1e-9)
    assert acuav.Model(omega_switch=900.0).omega_switch == 900.0


def test_derived_omega_switch_stays_derived_when_a_model_is_built_from_another_ones_fields():
    # Reference: the closed-form upper root of (pM2h - pM2) w^2 + (pM1h - pM1) w + pM0h = 0
    # (Eq. 3.53) with the new pM1, typed here.
    m = acuav.Model()
    x = 7e-5
    a, b, c = 1.508e-5 - 1.44e-6, -0.02154 - x, 7.674
    w = (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)
    built = acuav.Model(**{**m.to_dict(), "pM1": x})
    assert built.omega_switch == pytest.approx(w, rel=1e-12)
    assert built == acuav.Model(pM1=x)
    assert "omega_switch" not in repr(built)
    # A given value stays given.
    given = acuav.Model(omega_switch=900.0)
    assert acuav.Model(**{**given.to_dict(), "pM1": x}).omega_switch == 900.0


def test_to_dict_round_trip_and_pickle():
    m = acuav.Model(m1=0.55, c2=0.01)
    assert acuav.Model(**m.to_dict()) == m
    assert pickle.loads(pickle.dumps(m)) == m
    assert acuav.Model() != m


def test_from_json_equals_the_overrides(tmp_path):
    p = tmp_path / "p.json"
    p.write_text(json.dumps({"m1": 0.6, "Kd": 0.5}))
    with pytest.warns(UserWarning, match="triangle inequality"):
        m = acuav.Model.from_json(p)  # keeps the Table 6.1 rotor inertia: erratum 5 warnings
        assert acuav.Model.from_json(str(p)) == m
    assert m == acuav.Model(m1=0.6, Kd=0.5)


@pytest.mark.parametrize("kw, match", [
    ({"m1": -1.0}, "parameter 'm1': expected a positive value, got -1"),
    ({"m1": 0.0}, "parameter 'm1'"),
    ({"J31": 1e-6}, "parameter 'J32'"),                  # rotors must be axisymmetric
    ({"g": -9.81}, "parameter 'g': expected a non-negative value"),
    ({"m2": float("nan")}, "parameter 'm2': expected a finite number, got nan"),
    ({"b0": float("inf")}, "parameter 'b0'"),
    ({"m1": "0.5"}, "parameter 'm1': expected a number, got str"),
    ({"m1": True}, "parameter 'm1': expected a number, got boolean"),
    ({"m1": [0.5]}, "parameter 'm1': expected a number, got list"),
    ({"m1": 10 ** 400}, "parameter 'm1'"),
    ({"omega_swich": 1.0}, "unknown parameter 'omega_swich'; did you mean 'omega_switch'"),
])
def test_bad_value_raises_value_error_naming_the_key(kw, match):
    with pytest.raises(acuav.InvalidParameterError, match=match.replace("(", r"\(")) as e:
        acuav.Model(**kw)
    assert isinstance(e.value, ValueError)


def test_from_json_errors_name_the_file_and_key(tmp_path):
    with pytest.raises(acuav.InvalidParameterError, match="cannot open parameter file"):
        acuav.Model.from_json(tmp_path / "missing.json")
    p = tmp_path / "bad.json"
    p.write_text('{"m1": -2}')
    with pytest.raises(ValueError, match="bad.json.*parameter 'm1'"):
        acuav.Model.from_json(p)


def test_model_is_read_only():
    m = acuav.Model()
    with pytest.raises(AttributeError):
        m.m1 = 1.0


def test_loads():
    assert acuav.Loads() == acuav.Loads(lift=True, drag_moment=True, downwash=True, damping=True,
                                        translational_drag=True)
    n = acuav.Loads.none()
    assert not (n.lift or n.drag_moment or n.downwash or n.damping or n.translational_drag)
    assert acuav.Loads(lift=False).lift is False and acuav.Loads(lift=False).damping is True
    assert "lift=False" in repr(acuav.Loads(lift=False))
    with pytest.raises(TypeError):
        acuav.Loads(True)  # keyword-only


def test_replace_builds_a_checked_copy_and_derives_omega_switch_again():
    # Reference: the closed-form upper root of (pM2h - pM2) w^2 + (pM1h - pM1) w + pM0h = 0
    # (Eq. 3.53) with the new pM1, typed here; the original model is unchanged (identity).
    m = acuav.Model()
    x = 7e-5
    a, b, c = 1.508e-5 - 1.44e-6, -0.02154 - x, 7.674
    w = (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)
    changed = m.replace(pM1=x)
    assert changed.omega_switch == pytest.approx(w, rel=1e-12)
    assert changed == acuav.Model(pM1=x)
    assert m == acuav.Model() and m.pM1 == 6.779e-5
    assert acuav.Model(omega_switch=900.0).replace(pM1=x).omega_switch == 900.0
    with pytest.raises(ValueError, match="parameter 'J22'"):
        m.replace(J22=-1.0)


def test_loads_are_part_of_the_model():
    # Identity: forward_dynamics with the model's own loads equals forward_dynamics with the
    # same loads given as loads=, and a model with other loads is another model.
    off = acuav.Loads.none()
    m = acuav.Model()
    bare = m.replace(loads=off)
    assert bare.loads == off and m.loads == acuav.Loads()
    assert bare != m and bare == acuav.Model(loads=off)
    assert pickle.loads(pickle.dumps(bare)) == bare
    assert "loads=acuav.Loads(lift=False" in repr(bare)
    q = [0.1, -0.2, 0.3, 0.05, -0.04, 0.3, 0.06, 0.7, 1.0, 2.0]
    qd = [0.1, 0.2, -0.1, 0.02, 0.03, -0.05, 0.1, -0.2, -620.0, 630.0]
    tau = [0.01, -0.02, -0.6, 0.6]
    own = acuav.forward_dynamics(bare, q, qd, tau).qdd
    given = acuav.forward_dynamics(m, q, qd, tau, loads=off).qdd
    assert list(own) == list(given)
    assert list(own) != list(acuav.forward_dynamics(m, q, qd, tau).qdd)
