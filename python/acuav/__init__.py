"""acuav: multibody dynamics of an articulated coaxial-rotor UAV, from Python.

A thin layer over the C++ library (header-only, include/acuav/): numpy arrays in and out, SI
units, radians. See docs/python.md.

    import acuav
    model = acuav.Model()                       # Table 6.1
    trim = acuav.hover_trim(model)
    q, qd = acuav.hover_state(trim)
    res = acuav.forward_dynamics(model, q, qd, trim.tau)   # res.qdd (10,), res.R (20,)

Order of q (10): x y z phi1p phi2p phi3p phi2 phi3 theta3 theta4 (Eq. 2.5); qd the same
rates; tau (4): T1c3 Tc22 T233 T243 [N m]; R (20): the reactions of Eq. (3.85).
Batches: q, qd (N, 10) and tau (N, 4) give qdd (N, 10), R (N, 20), computed in C++ with the
GIL released. rollout() integrates many trajectories in C++ threads. linearize() gives the
exact A, B and the modes at a state; simulate() runs a scenario as `acuav simulate` does, and
sweep() runs it over a grid and Monte-Carlo samples as `acuav sweep` does.
"""
import sys as _sys

import numpy as _np

from ._core import (
    PARAMETER_NAMES,
    CvodeError,
    DynamicsResult,
    Error,
    ForwardKinematicsError,
    HoverTrim,
    IntegrationError,
    InvalidInputError,
    InvalidParameterError,
    IoError,
    LinearModel,
    Loads,
    Mode,
    Model,
    NonFiniteStateError,
    SingularConfigurationError,
    StepBudgetError,
    UncontrollableDirection,
    __version__,
    _simulate,
    _simulate_batch,
    _sweep,
    forward_dynamics,
    hover_state,
    hover_trim,
    linearize,
    reduced_dynamics,
    rollout,
    stewart,
)

try:  # built when the library has acuav::Simulator (integration/simulator.hpp, with CVODE)
    from ._core import Simulator
except ImportError:  # pragma: no cover
    pass

_sys.modules[__name__ + ".stewart"] = stewart  # `import acuav.stewart` works too
_HAVE_SIMULATOR = "Simulator" in globals()
for _cls in (*([Simulator] if _HAVE_SIMULATOR else []), CvodeError, DynamicsResult, Error,
             ForwardKinematicsError, HoverTrim, IntegrationError, InvalidInputError,
             InvalidParameterError, IoError, LinearModel, Loads, Mode, Model, NonFiniteStateError,
             SingularConfigurationError, StepBudgetError, UncontrollableDirection):
    _cls.__module__ = __name__  # acuav.Model, not acuav._core.Model, in messages and help()
del _cls

#: Names of q (10), Eq. (2.5).
COORDINATE_NAMES = ("x", "y", "z", "phi1p", "phi2p", "phi3p", "phi2", "phi3", "theta3", "theta4")
#: Names of tau (4), Eq. (3.84).
TORQUE_NAMES = ("T1c3", "Tc22", "T233", "T243")
#: Names of R (20), Eq. (3.85).
REACTION_NAMES = ("F1c1", "F1c2", "F1c3", "Fc21", "Fc22", "Fc23", "F231", "F232", "F233",
                  "F241", "F242", "F243", "M1c1", "M1c2", "Mc21", "Mc23", "M231", "M232",
                  "M241", "M242")
#: Names of a state x = [q, qd] (20): the columns of rollout() and of the CSV files.
STATE_NAMES = COORDINATE_NAMES + tuple(n + "_dot" for n in COORDINATE_NAMES)



class SimulationResult:
    """The result of simulate(): the rows `acuav simulate` writes, as numpy arrays.

    Attributes:
      name (str): the scenario's name; source (str): its file (or the dict's name).
      closed_loop (bool): the scenario has a controller.
      t (ndarray (rows,)): the output times t0, t0 + dt_out, ..., t_end (or the event's time) [s].
      columns (dict str -> ndarray (rows,)): every CSV column by its header name, in CSV order:
        t, the 20 states x ... theta4_dot (acuav.STATE_NAMES) [m, rad, m/s, rad/s], the torques
        T1c3 Tc22 T233 T243 [N m]; closed loop then the controller's columns x_ref ...
        condition (docs/control.md); with reactions=True the 20 reactions F1c1 ... M242 [N, N m].
        Read-only views into one array.
      column_names (list of str): the CSV header.
      stats (dict): the integrator's counters (steps, rhs_evals, rhs_evals_jacobian,
        error_test_failures, jacobian_evals, nonlinear_iterations, nonlinear_conv_failures,
        root_evals, restarts, last_step [s], t_reached [s], wall_seconds [s]).
      metrics (dict str -> float or None): closed loop, the metrics of metrics.json (tracking
        errors, maxima, ...; docs/control.md), sampled every metrics_dt of the integration;
        None for an open loop.
      targets (list of dict or None): closed loop, one {"metric", "max", "value", "passed"} per
        target of the scenario; passed (bool or None): all targets met.
      event (dict or None): {"name", "t"} when an event of the scenario ended the run early.
    """

    def __init__(self, raw):
        data = raw.pop("data")
        data.flags.writeable = False
        self._data = data
        self.column_names = list(raw.pop("column_names"))
        self.columns = {n: data[:, i] for i, n in enumerate(self.column_names)}
        self.t = self.columns["t"]
        for k, v in raw.items():
            setattr(self, k, v)
        self.passed = None if self.targets is None else all(t["passed"] for t in self.targets)

    def to_numpy(self):
        """All columns as one new array (rows, len(column_names)), in the order of column_names."""
        return self._data.copy()

    def __len__(self):
        return self._data.shape[0]

    def __repr__(self):
        return (f"acuav.SimulationResult({self.name!r}, {self._data.shape[0]} rows x "
                f"{self._data.shape[1]} columns, t = {self.t[0]:g} .. {self.t[-1]:g} s"
                + (", closed loop" if self.closed_loop else "") + ")")


def simulate(scenario, *, reactions=False, base_dir=None, **overrides):
    """simulate(scenario, *, reactions=False, base_dir=None, **overrides) -> SimulationResult

    Runs a scenario the way `acuav simulate --scenario SCENARIO [--set PATH=VALUE ...]
    [--reactions]` does, with the same loader, runner and column code: the numbers are bit for
    bit those of its CSV (docs/python.md).

    scenario: a NAME (hover, open-loop, free, altitude-yaw, xy, mission; looked up as the CLI
      does: $ACUAV_SCENARIO_PATH, then examples/scenarios of the source tree), a FILE path
      (str or os.PathLike), or a dict in the JSON schema of docs/scenarios.md (relative
      "params" files are then resolved against base_dir, default the working directory).
    overrides: PATH=VALUE changes of the document before it is read, the paths of `--set`
      (docs/scenarios.md): pass dotted paths with a dict, e.g.
      simulate("mission", **{"params.m1": 0.65, "integrator.method": "rk4"}), or spell "." as
      "__": simulate("hover", time__t_end=1.0). A value is a number, a bool or a str.
    reactions: append the 20 reactions F1c1 ... M242 (Eq. 3.85) to the columns.

    The run happens in C++ with the GIL released. Raises ValueError for an unknown scenario, a
    bad field (the message names it) or a bad override; acuav.IntegrationError (a divergence:
    acuav.NonFiniteStateError; acuav.CvodeError, acuav.StepBudgetError) or
    acuav.SingularConfigurationError when the run fails part-way (nothing is returned then).
    """
    return SimulationResult(_simulate(scenario, dict(overrides), bool(reactions), base_dir))


def simulate_batch(scenarios, *, jobs=0, reactions=False, base_dir=None, **overrides):
    """simulate_batch(scenarios, *, jobs=0, reactions=False, base_dir=None, **overrides)
    -> list of SimulationResult

    simulate() of many scenarios at once, run in `jobs` C++ threads (0: one per core) with the
    GIL released; the results are in the order of `scenarios` and equal, bit for bit, those of
    simulate() one by one (apart from stats["wall_seconds"]). Each item is a scenario as for
    simulate(), or a pair (scenario, {PATH: value}) with its own overrides on top of the common
    **overrides. All scenarios are read (and checked) before any runs; a failed run raises its
    error after all have run, naming the item ("scenarios[3] ('mission'): ...").
    """
    return [SimulationResult(r)
            for r in _simulate_batch(list(scenarios), int(jobs), dict(overrides), bool(reactions),
                                     base_dir)]


class SweepResult:
    """The result of sweep(): the rows `acuav sweep` writes, one per run, as numpy arrays.

    Attributes:
      columns (dict str -> ndarray (runs,)): every column by its CSV header name, in the CLI's
        order (docs/cli.md, "acuav sweep"): run (int64), one column per vary / sample path (the
        value used), closed loop plant:NAME and controller:NAME, status and reason (str), t_final,
        x y z phi1p phi2p phi3p, max_abs_phi1p max_abs_phi2p max_abs_phi2 [m, rad, s], steps and
        rhs_evals (int64); closed loop the metrics x_rms ... (float64, NaN where the CLI's field
        is empty), pass:<metric> per target and all_passed (int64, 0 or 1).
      column_names (list of str): the CSV header.
      numeric_names (list of str): the columns of to_numpy() (all but status and reason).
      first_line (str): the CLI's first line '# acuav-sweep/1 runs=N ...' of this sweep.
      closed_loop (bool); targets (list of str): the scenario's target metrics.
    """

    def __init__(self, raw):
        self.column_names = list(raw["column_names"])
        text = set(raw["text_columns"])
        self.columns = {}
        for name, values in zip(self.column_names, raw["columns"]):
            a = _np.array(values, dtype=str) if name in text else values
            a.flags.writeable = False
            self.columns[name] = a
        self.numeric_names = [n for n in self.column_names if n not in text]
        self.first_line = raw["first_line"]
        self.closed_loop = bool(raw["closed_loop"])
        self.targets = list(raw["targets"])

    def to_numpy(self):
        """The numeric columns as one new float64 array (runs, len(numeric_names)), in the order
        of numeric_names (whole numbers exactly, empty metrics NaN)."""
        if not self.numeric_names:
            return _np.empty((len(self), 0))
        return _np.column_stack([self.columns[n].astype(_np.float64) for n in self.numeric_names])

    def __len__(self):
        return len(self.columns["run"])

    def __repr__(self):
        return (f"acuav.SweepResult({len(self)} runs x {len(self.column_names)} columns"
                + (", closed loop" if self.closed_loop else "") + ")")


def sweep(scenario, *, vary=None, sample=None, runs=None, seed=None, jobs=0, t_end=None,
          base_dir=None, **overrides):
    """sweep(scenario, *, vary=None, sample=None, runs=None, seed=None, jobs=0, t_end=None,
    base_dir=None, **overrides) -> SweepResult

    Runs a scenario over a parameter grid and/or Monte-Carlo samples the way
    `acuav sweep --scenario SCENARIO [--vary PATH=SPEC ...] [--sample PATH=DIST ... --runs N
    [--seed S]] [--t-end T]` does, with the library's plan and row code: the rows equal that
    CSV's bit for bit, for every jobs (docs/python.md, docs/cli.md "acuav sweep").

    scenario: a NAME, a FILE path or a dict, as for simulate() (with base_dir).
    vary: {PATH: values}, one grid axis per entry in order, the first varying slowest
      (run = i1 n2 n3 ... + i2 n3 ... + ...): values is a list of numbers or a SPEC str as
      --vary takes it ("a:b:n", "v1,v2,..."). PATH is a path of --vary (params.NAME the plant
      only, controller.params.NAME the controller's model, model.NAME both, time.t_end,
      controller.gains.altitude.kp, ...); a PATH ending in "*" multiplies the scenario's value
      by each value ({"params.m1*": [0.9, 1, 1.1]} is --vary 'params.m1*=0.9,1,1.1'), one
      ending in "+" adds it.
    sample: {PATH: DIST}, DIST a str as --sample takes it: normal(mu,sigma), uniform(a,b),
      lognormal(mu,sigma), truncnormal(mu,sigma,a,b); "PATH*" and "PATH+" as for vary
      ({"params.m1*": "uniform(0.9,1.1)"} is --sample 'params.m1*=uniform(0.9,1.1)').
    runs: the samples per grid point (--runs; required with sample); seed: the sampler's seed
      0 ... 2**64 - 1 (--seed, default 0). With vary, run = g runs + s.
    jobs: C++ threads (0: one per core), the GIL released; the result does not depend on it.
    t_end: the end time of every run (--t-end), else the scenario's.
    overrides: PATH=VALUE changes of the document before the sweep, as for simulate().

    Raises ValueError for a bad scenario, path, SPEC, DIST, runs or seed (the message names it),
    and for a run whose values make a bad scenario ("sweep run 3 (params.m1 = -1): ...").
    A run that fails part-way (CVODE error, gimbal lock, divergence) is a row with status
    "failed", not an exception.
    """
    return SweepResult(_sweep(scenario, vary, sample, runs, seed, int(jobs), t_end,
                              dict(overrides), base_dir))


__all__ = [
    "COORDINATE_NAMES", "CvodeError", "DynamicsResult", "Error", "ForwardKinematicsError",
    "HoverTrim", "IntegrationError", "InvalidInputError", "InvalidParameterError", "IoError",
    "LinearModel", "Loads", "Mode", "Model", "NonFiniteStateError", "PARAMETER_NAMES",
    "REACTION_NAMES", "STATE_NAMES", "SimulationResult", "SingularConfigurationError",
    "StepBudgetError", "SweepResult", "TORQUE_NAMES", "UncontrollableDirection", "forward_dynamics",
    "hover_state", "hover_trim", "linearize", "reduced_dynamics", "rollout", "simulate",
    "simulate_batch", "stewart", "sweep",
]
if _HAVE_SIMULATOR:
    __all__.append("Simulator")
