"""acuav.stewart: the Stewart mechanism of Chapter 5 (lengths m, angles rad, forces N)."""
from typing import Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import Model

NDArray = npt.NDArray[np.float64]

class Geometry:
    b0: float
    d0: float
    l0: float
    gamma: float
    phi3pp: float
    def __init__(self, *, b0: float = 0.11, d0: float = 0.075, l0: float = 0.12,
                 gamma: float = 2.0943951023931953, phi3pp: float = 0.0) -> None: ...
    @staticmethod
    def from_model(model: Model) -> Geometry: ...
    @property
    def length_range(self) -> Tuple[float, float]: ...

_Geom = Optional[Union[Geometry, Model]]

class Legs:
    phi2: float
    phi3: float
    s: NDArray        # (3,) leg lengths [m]
    mu: NDArray       # (3, 3) unit vectors, one leg per column
    lambda_: NDArray  # (3, 3) leg vectors [m]
    m: NDArray
    n: NDArray
    H: NDArray
    C12: NDArray
    cond: float

class ForwardResult:
    phi2: float
    phi3: float
    iterations: int
    residual: float

def legs(phi2: float, phi3: float, geometry: _Geom = None) -> Legs: ...
def forces(phi2: float, phi3: float, M1c: npt.ArrayLike, geometry: _Geom = None,
           max_condition: float = 1e6) -> NDArray: ...
def forward_kinematics(lengths: npt.ArrayLike, geometry: _Geom = None,
                       initial: Tuple[float, float] = (0.0, 0.0),
                       feasibility_tolerance: float = 1e-9,
                       max_iterations: int = 50) -> ForwardResult: ...
