"""greenwater: a meshless Lagrangian solver for violent free-surface flows.

The method is Lagrangian Differencing Dynamics (LDD, Bašić 2019). This package exposes the
C++ core (``greenwater._core``) through a small, typed Python API.
"""

from greenwater._core import __version__
from greenwater import clouds, waves
from greenwater.backends import backends, build_info, num_threads, set_num_threads
from greenwater.operators import (
    LAPLACIANS,
    WEIGHTINGS,
    GreenwaterWarning,
    Operators,
    default_kernels,
    morton_order,
    weight,
)
from greenwater.poisson import SOLVERS, Boundary, PoissonProblem, PoissonSolution, SolverError
from greenwater.case import CaseError, load_case, validate_case
from greenwater.simulation import KINDS, Simulation

__all__ = [
    "__version__",
    "waves",
    "backends",
    "build_info",
    "num_threads",
    "set_num_threads",
    "Operators",
    "GreenwaterWarning",
    "LAPLACIANS",
    "WEIGHTINGS",
    "default_kernels",
    "morton_order",
    "weight",
    "PoissonProblem",
    "PoissonSolution",
    "Boundary",
    "SolverError",
    "SOLVERS",
    "clouds",
    "Simulation",
    "KINDS",
    "CaseError",
    "load_case",
    "validate_case",
]
