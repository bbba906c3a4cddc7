"""Type stub of the acuav package (the compiled part is acuav._core). See docs/python.md.

Units SI (m, kg, s, N, N m), angles in rad. Order of q (10), Eq. (2.5):
x y z phi1p phi2p phi3p phi2 phi3 theta3 theta4; qd: their rates; tau (4), Eq. (3.84):
T1c3 Tc22 T233 T243 [N m]; R (20), Eq. (3.85): F1c1 F1c2 F1c3 Fc21 Fc22 Fc23 F231 F232 F233
F241 F242 F243 [N] M1c1 M1c2 Mc21 Mc23 M231 M232 M241 M242 [N m].
"""
from os import PathLike
from typing import Any, Iterable, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import stewart as stewart

ArrayLike = npt.ArrayLike
NDArray = npt.NDArray[np.float64]
_Path = Union[str, bytes, PathLike]

__version__: str
PARAMETER_NAMES: Tuple[str, ...]
COORDINATE_NAMES: Tuple[str, ...]
TORQUE_NAMES: Tuple[str, ...]
REACTION_NAMES: Tuple[str, ...]
STATE_NAMES: Tuple[str, ...]

class Error(RuntimeError):
    """The base of every acuav exception; reason: snake case of acuav::ErrorReason."""
    reason: str
class InvalidInputError(Error, ValueError): ...
class InvalidParameterError(InvalidInputError): ...
class SingularConfigurationError(Error, ArithmeticError): ...
class IntegrationError(Error):
    time: float
class NonFiniteStateError(IntegrationError):
    component: int
    component_name: str
class StepBudgetError(IntegrationError):
    budget: int
class CvodeError(IntegrationError):
    flag: int
    flag_name: str
class ForwardKinematicsError(Error, ValueError): ...
class IoError(Error, OSError): ...

class Model:
    """Table 6.1; Model(**overrides) by the parameter-file names (docs/cli.md). Immutable:
    replace(**changes) builds a changed copy, checked again."""
    def __init__(self, *, loads: Loads | None = None, **overrides: float) -> None: ...
    @staticmethod
    def from_json(path: _Path) -> Model: ...
    def to_dict(self) -> dict[str, float]: ...
    def replace(self, *, loads: Loads | None = None, **changes: float) -> Model: ...
    def validate(self) -> list[str]: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def loads(self) -> Loads: ...
    m1: float; m2: float; m3: float; m4: float
    J11: float; J12: float; J13: float; J21: float; J22: float; J23: float
    J31: float; J32: float; J33: float; J41: float; J42: float; J43: float
    c1: float; c2: float; b0: float; l0: float; d0: float; h0: float; h1: float
    h_hub: float; r_shaft: float; tp: float; hf: float; lf: float; CD: float; g: float
    pF1: float; pF2: float; pM1: float; pM2: float; pM0h: float; pM1h: float; pM2h: float
    Kd: float; cDrag: float; omega_switch: float; gamma: float; phi3pp: float

class Loads:
    lift: bool
    drag_moment: bool
    downwash: bool
    damping: bool
    translational_drag: bool
    def __init__(self, *, lift: bool = True, drag_moment: bool = True, downwash: bool = True,
                 damping: bool = True, translational_drag: bool = True) -> None: ...
    @staticmethod
    def none() -> Loads: ...

class DynamicsResult:
    """qdd: (10,) or (N, 10) [m/s^2, rad/s^2]; R: (20,) or (N, 20) [N, N m]."""
    @property
    def qdd(self) -> NDArray: ...
    @property
    def R(self) -> NDArray: ...
    def __iter__(self) -> Iterator[NDArray]: ...

def forward_dynamics(model: Model, q: ArrayLike, qd: ArrayLike, tau: ArrayLike,
                     loads: Optional[Loads] = None) -> DynamicsResult:
    """Direct dynamics, Eq. (3.86). q, qd: (10,) or (N, 10); tau: (4,) or (N, 4) [N m].
    Returns .qdd (10,)/(N, 10) and .R (20,)/(N, 20). Batches run in C++ with the GIL released."""
def reduced_dynamics(model: Model, q: ArrayLike, qd: ArrayLike, tau: ArrayLike,
                     loads: Optional[Loads] = None) -> NDArray:
    """qdd (10,) or (N, 10) from Kane's reduced form (the integrators' right-hand side)."""

class HoverTrim:
    omega3: float
    omega4: float
    T233: float
    T243: float
    residual: float
    iterations: int
    @property
    def tau(self) -> NDArray: ...

def hover_trim(model: Model, loads: Optional[Loads] = None) -> HoverTrim: ...
def hover_state(trim: HoverTrim) -> Tuple[NDArray, NDArray]:
    """(q, qd), each (10,): at rest at the origin with the trim's rotor speeds."""

def rollout(model: Model, q0: ArrayLike, qd0: ArrayLike, tau: ArrayLike, dt: float, *,
            integrator: str = "rk4", jobs: int = 1, loads: Optional[Loads] = None) -> NDArray:
    """q0, qd0: (B, 10); tau: (B, T, 4) held over each step of dt [s]. Returns (B, T, 20):
    x = [q, qd] after each step, in `jobs` C++ threads with the GIL released."""

class Simulator:
    """A plant stepped by the caller (acuav::Simulator; present when the library has it).
    step(tau (4,), dt) holds tau over [t, t + dt]; .t, .q (10,), .qd (10,), .x (20,),
    .reactions (20,), .qdd (10,), .tau (4,), .stats."""
    def __init__(self, model: Model, q0: ArrayLike, qd0: ArrayLike, integrator: str = "cvode-bdf", *,
                 loads: Optional[Loads] = None, t0: float = 0.0, rk4_step: float = 1e-3,
                 rtol: float = 1e-8, atol: float = 1e-10, max_step: float = 0.0) -> None: ...
    def step(self, tau: ArrayLike, dt: float) -> None: ...
    def set_state(self, q: ArrayLike, qd: ArrayLike) -> None: ...
    @property
    def t(self) -> float: ...
    @property
    def q(self) -> NDArray: ...
    @property
    def qd(self) -> NDArray: ...
    @property
    def x(self) -> NDArray: ...
    @property
    def tau(self) -> NDArray: ...
    @property
    def reactions(self) -> NDArray: ...
    @property
    def qdd(self) -> NDArray: ...
    @property
    def stats(self) -> dict[str, float]: ...

class Mode:
    """One distinct eigenvalue of A: a real one, or a complex pair listed once with im > 0."""
    re: float             # [1/s]
    im: float             # [1/s], >= 0
    wn: float             # |lambda| [rad/s]
    zeta: float           # -re / wn (1 for a zero mode)
    time_constant: float  # -1/re for re < 0 [s], else 0
    doubling_time: float  # ln 2 / re for re > 0 [s], else 0
    period: float         # 2 pi / im for im > 0 [s], else 0
    zero: bool            # a free coordinate (re = im = wn = 0)
    algebraic: int        # algebraic multiplicity (of each of a pair)
    geometric: int        # n - rank(A - lambda I)
    dominant: List[str]   # names of the largest rows of the eigenspace
    pbh_sigma: float
    uncontrollable_directions: int  # PBH: n - rank([A - lambda I, B])
    controllable: bool    # PBH: uncontrollable_directions == 0
    @property
    def count(self) -> int: ...           # 2 x algebraic for a pair, else algebraic
    @property
    def stability(self) -> str: ...       # 'unstable', 'marginal' or 'stable'
    @property
    def vector(self) -> npt.NDArray[np.complex128]: ...   # (n,), order of LinearModel.x_names
    @property
    def eigenspace(self) -> npt.NDArray[np.complex128]: ...  # (n, geometric), orthonormal
    @property
    def eigenvalue(self) -> complex: ...

class UncontrollableDirection:
    re: float
    im: float
    dominant: List[str]
    @property
    def w(self) -> npt.NDArray[np.complex128]: ...

class LinearModel:
    """x' = A x + B u about (x0, u0) with n kept states (the order of x_names)."""
    @property
    def A(self) -> NDArray: ...       # (n, n)
    @property
    def B(self) -> NDArray: ...       # (n, 4)
    @property
    def dR_dx(self) -> NDArray: ...   # (20, n)
    @property
    def dR_du(self) -> NDArray: ...   # (20, 4)
    @property
    def K(self) -> Optional[NDArray]: ...  # (4, n) of tilt_servo, else None
    x_names: List[str]
    u_names: List[str]
    r_names: List[str]
    kept: List[int]                   # indices into the full 20 states
    @property
    def x0(self) -> NDArray: ...      # (20,)
    @property
    def u0(self) -> NDArray: ...      # (4,)
    @property
    def xdot(self) -> NDArray: ...    # f(x0, u0), (20,)
    @property
    def modes(self) -> List[Mode]: ...
    @property
    def verdict(self) -> dict[str, int]: ...  # {'unstable', 'marginal', 'stable'}, with multiplicity
    @property
    def controllable_rank(self) -> int: ...
    @property
    def uncontrollable(self) -> List[UncontrollableDirection]: ...
    def to_json(self) -> str: ...     # the JSON text of `acuav linearize`

def linearize(model: Model, q: ArrayLike, qd: ArrayLike, tau: ArrayLike,
              loads: Optional[Loads] = None, remove: Union[None, str, Sequence[str]] = None,
              tilt_servo: Optional[Tuple[float, float]] = None, modal: bool = True,
              dominant_fraction: float = 0.3, max_dominant: int = 4, zero_tolerance: float = 1e-7,
              cluster_tolerance: float = 1e-4, geometric_tolerance: float = 1e-9,
              pbh_tolerance: float = 1e-9, rank_tolerance: float = 1e-9) -> LinearModel:
    """Exact A = df/dx, B = df/du (AutoDiff), dR/dx, dR/du and the modes at one state:
    q, qd (10,), tau (4,) [N m]; x = [q, qd] in the order of STATE_NAMES. remove: state names
    dropped; tilt_servo: (KP, KD) closes T1c3 = tau0 - KP phi3 - KD phi3', Tc22 likewise with
    phi2. The numbers of `acuav linearize`."""

_Scenario = Union[str, PathLike, Mapping[str, Any]]

class SimulationResult:
    """The rows `acuav simulate` writes: columns (dict CSV name -> (rows,)), t (rows,) [s]."""
    name: str
    source: str
    closed_loop: bool
    t: NDArray
    columns: dict[str, NDArray]
    column_names: List[str]
    stats: dict[str, float]
    metrics: Optional[dict[str, float]]
    targets: Optional[List[dict[str, Any]]]
    passed: Optional[bool]
    event: Optional[dict[str, Any]]
    t_final: float
    metrics_dt: float
    def to_numpy(self) -> NDArray: ...   # (rows, len(column_names))
    def __len__(self) -> int: ...

def simulate(scenario: _Scenario, *, reactions: bool = False, base_dir: Optional[_Path] = None,
             **overrides: Union[float, int, bool, str]) -> SimulationResult:
    """Runs a scenario NAME, FILE or dict (docs/scenarios.md) like `acuav simulate`; overrides
    are `--set` paths (dotted via a dict, or "__" for "."), bit for bit the CLI's CSV."""
def simulate_batch(scenarios: Iterable[Union[_Scenario, Tuple[_Scenario, Mapping[str, Any]]]], *,
                   jobs: int = 0, reactions: bool = False, base_dir: Optional[_Path] = None,
                   **overrides: Union[float, int, bool, str]) -> List[SimulationResult]:
    """simulate() of many scenarios in `jobs` C++ threads (GIL released), results in order."""

class SweepResult:
    """The rows `acuav sweep` writes: columns (dict CSV name -> (runs,)), in the CLI's order."""
    columns: dict[str, npt.NDArray[Any]]
    column_names: List[str]
    numeric_names: List[str]
    first_line: str
    closed_loop: bool
    targets: List[str]
    def to_numpy(self) -> NDArray: ...   # (runs, len(numeric_names))
    def __len__(self) -> int: ...

def sweep(scenario: _Scenario, *, vary: Optional[Mapping[str, Union[str, Sequence[float]]]] = None,
          sample: Optional[Mapping[str, str]] = None, runs: Optional[int] = None,
          seed: Optional[int] = None, jobs: int = 0, t_end: Optional[float] = None,
          base_dir: Optional[_Path] = None,
          **overrides: Union[float, int, bool, str]) -> SweepResult:
    """Runs a scenario over the grid of vary ({PATH: values or SPEC}) and the samples of sample
    ({PATH: DIST}, runs, seed) like `acuav sweep`; the rows bit for bit the CLI's."""
