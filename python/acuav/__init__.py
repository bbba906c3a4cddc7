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
GIL released. rollout() integrates many trajectories in C++ threads.
"""
import sys as _sys

from ._core import (
    PARAMETER_NAMES,
    DynamicsResult,
    ForwardKinematicsError,
    HoverTrim,
    IntegrationError,
    InvalidParameterError,
    Loads,
    Model,
    SingularConfigurationError,
    __version__,
    forward_dynamics,
    hover_state,
    hover_trim,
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
for _cls in (*([Simulator] if _HAVE_SIMULATOR else []), DynamicsResult, ForwardKinematicsError,
             HoverTrim, IntegrationError, InvalidParameterError, Loads, Model,
             SingularConfigurationError):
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

__all__ = [
    "COORDINATE_NAMES", "DynamicsResult", "ForwardKinematicsError", "HoverTrim",
    "IntegrationError", "InvalidParameterError", "Loads", "Model", "PARAMETER_NAMES",
    "REACTION_NAMES", "STATE_NAMES", "SingularConfigurationError", "TORQUE_NAMES",
    "forward_dynamics", "hover_state", "hover_trim", "reduced_dynamics", "rollout", "stewart",
]
if _HAVE_SIMULATOR:
    __all__.append("Simulator")
