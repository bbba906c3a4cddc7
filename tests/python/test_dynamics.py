"""forward_dynamics, reduced_dynamics, hover_trim: agreement with the CLI to the last bit,
batch == loop over rows, any memory layout, closed forms."""
import numpy as np
import pytest

import acuav
from conftest import csv_arg, random_states, requires_cli, run_cli, run_cli_json


@requires_cli
def test_single_state_equals_cli_bit_for_bit(model):
    q, qd, tau = random_states(3, seed=7)
    for i in range(3):
        res = acuav.forward_dynamics(model, q[i], qd[i], tau[i])
        ref = run_cli_json("dynamics", "--q", csv_arg(q[i]), "--qd", csv_arg(qd[i]),
                           "--torques", csv_arg(tau[i]))
        assert np.array_equal(res.qdd, np.array(ref["qdd"]))
        assert np.array_equal(res.R, np.array(ref["R"]))


@requires_cli
def test_batch_equals_cli_batch_bit_for_bit(model):
    q, qd, tau = random_states(50, seed=3)
    lines = "\n".join(" ".join(repr(float(v)) for v in row) for row in np.hstack([q, qd, tau]))
    ref = np.loadtxt(run_cli("dynamics", "--batch", stdin=lines + "\n").splitlines())
    res = acuav.forward_dynamics(model, q, qd, tau)
    assert res.qdd.shape == (50, 10) and res.R.shape == (50, 20)
    assert np.array_equal(res.qdd, ref[:, :10])
    assert np.array_equal(res.R, ref[:, 10:])


@requires_cli
def test_loads_and_params_agree_with_cli(tmp_path):
    q, qd, tau = random_states(1, seed=11)
    p = tmp_path / "p.json"
    p.write_text('{"m1": 0.61, "Kd": 0.3, "cDrag": 0.9}')
    model = acuav.Model(m1=0.61, Kd=0.3, cDrag=0.9)
    res = acuav.forward_dynamics(model, q[0], qd[0], tau[0],
                                 loads=acuav.Loads(downwash=False, drag_moment=False))
    ref = run_cli_json("dynamics", "--params", p, "--no-downwash", "--no-drag-moment",
                       "--q", csv_arg(q[0]), "--qd", csv_arg(qd[0]), "--torques", csv_arg(tau[0]))
    assert np.array_equal(res.qdd, ref["qdd"]) and np.array_equal(res.R, ref["R"])


@requires_cli
def test_hover_trim_equals_cli(model):
    t = acuav.hover_trim(model)
    ref = run_cli_json("trim")
    assert (t.omega3, t.omega4, t.T233, t.T243) == (ref["omega3"], ref["omega4"], ref["T233"], ref["T243"])


def test_hover_trim_is_an_equilibrium(model, trim):
    # Reference: the definition of the trim, qdd = 0 at hover (Section 6.2).
    q, qd = acuav.hover_state(trim)
    assert np.array_equal(q, np.zeros(10))
    assert qd[8] == trim.omega3 < 0 and qd[9] == trim.omega4 == -trim.omega3
    assert np.array_equal(trim.tau, [0, 0, trim.T233, trim.T243])
    qdd = acuav.forward_dynamics(model, q, qd, trim.tau).qdd
    assert np.max(np.abs(qdd)) < 1e-12
    with pytest.raises(ValueError, match="lift is switched off"):
        acuav.hover_trim(model, loads=acuav.Loads(lift=False))


def test_free_fall_closed_form(model):
    # Reference: with every load off, no torque and at rest, the vehicle falls with -g.
    res = acuav.forward_dynamics(model, np.zeros(10), np.zeros(10), np.zeros(4),
                                 loads=acuav.Loads.none())
    assert res.qdd == pytest.approx([0, 0, -model.g, 0, 0, 0, 0, 0, 0, 0], abs=1e-12)
    # Reaction of the base on the upper assembly: carries its weight only, F1c3 = 0 in free fall.
    assert np.max(np.abs(res.R)) < 1e-12


def test_batch_equals_loop_over_rows(model):
    q, qd, tau = random_states(200, seed=5)
    res = acuav.forward_dynamics(model, q, qd, tau)
    red = acuav.reduced_dynamics(model, q, qd, tau)
    for i in range(len(q)):
        one = acuav.forward_dynamics(model, q[i], qd[i], tau[i])
        assert np.array_equal(res.qdd[i], one.qdd) and np.array_equal(res.R[i], one.R)
        assert np.array_equal(red[i], acuav.reduced_dynamics(model, q[i], qd[i], tau[i]))


def test_reduced_agrees_with_forward_to_rounding(model):
    # Reference: two solves of the same equations (Kane's reduced form vs the structured solve).
    q, qd, tau = random_states(100, seed=9)
    a = acuav.reduced_dynamics(model, q, qd, tau)
    b = acuav.forward_dynamics(model, q, qd, tau).qdd
    assert np.allclose(a, b, rtol=1e-9, atol=1e-9)


def test_non_contiguous_and_fortran_arrays(model):
    q, qd, tau = random_states(40, seed=13)
    ref = acuav.forward_dynamics(model, q, qd, tau)
    qf, qdf, tf = np.asfortranarray(q), np.asfortranarray(qd), np.asfortranarray(tau)
    assert not qf.flags.c_contiguous
    res = acuav.forward_dynamics(model, qf, qdf, tf)
    assert np.array_equal(res.qdd, ref.qdd) and np.array_equal(res.R, ref.R)
    # Every other row of a bigger array, and a column slice of a wider one (strided views).
    big_q = np.zeros((80, 10)); big_q[::2] = q
    wide_qd = np.zeros((40, 25)); wide_qd[:, 3:13] = qd
    wide_t = np.zeros((40, 8)); wide_t[:, 1::2] = tau
    res = acuav.forward_dynamics(model, big_q[::2], wide_qd[:, 3:13], wide_t[:, 1::2])
    assert np.array_equal(res.qdd, ref.qdd) and np.array_equal(res.R, ref.R)
    # Reversed rows, a list, integer and float32 input.
    rev = acuav.forward_dynamics(model, q[::-1], qd[::-1], tau[::-1])
    assert np.array_equal(rev.qdd, ref.qdd[::-1])
    one = acuav.forward_dynamics(model, list(q[0]), tuple(qd[0]), list(tau[0]))
    assert np.array_equal(one.qdd, ref.qdd[0])
    ints = acuav.forward_dynamics(model, np.zeros(10, dtype=np.int32), np.zeros(10, dtype=np.int64),
                                  np.zeros(4, dtype=np.uint8))
    assert np.array_equal(ints.qdd, acuav.forward_dynamics(model, np.zeros(10), np.zeros(10), np.zeros(4)).qdd)
    q32 = q[0].astype(np.float32)
    assert np.array_equal(acuav.forward_dynamics(model, q32, qd[0], tau[0]).qdd,
                          acuav.forward_dynamics(model, q32.astype(float), qd[0], tau[0]).qdd)


def test_results_are_new_arrays(model, trim):
    q, qd = acuav.hover_state(trim)
    res = acuav.forward_dynamics(model, q, qd, trim.tau)
    qdd, R = res
    assert qdd is res.qdd and R is res.R
    assert res.qdd.flags.writeable and res.qdd.dtype == np.float64
    assert acuav.forward_dynamics(model, np.zeros((0, 10)), np.zeros((0, 10)), np.zeros((0, 4))).R.shape == (0, 20)


def test_docstrings_give_shapes_units_and_the_order_of_q():
    doc = acuav.forward_dynamics.__doc__
    for s in ("(N, 10)", "(N, 4)", "x y z", "phi1p phi2p phi3p", "theta3 theta4", "T1c3 Tc22 T233 T243",
              "[m]", "[rad]", "[N m]", "GIL"):
        assert s in doc, s
