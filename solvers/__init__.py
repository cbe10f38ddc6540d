"""Numerics of the closure toolkit: one neutral conic program, many backends.

>>> import numpy as np, solvers
>>> prog = solvers.ConicProgram(q=[1.0, 1.0], A=-np.eye(2), b=[0.0, 0.0],
...                             cones=[solvers.NonNeg(2)])
>>> solvers.solve(prog).status
<Status.OPTIMAL: 'optimal'>

This package knows nothing about grasps; `closure` imports it, never the reverse.
"""

from .backend import Backend, PreparedPool, PreparedSolver
from .errors import SolverError
from .program import SOC, ConicProgram, NonNeg, ProgramClass, Zero
from .registry import (available_backends, backends_for, default_backend, get_backend,
                       prepare, solve)
from .solution import Solution, Status

__all__ = [
    "ConicProgram", "Zero", "NonNeg", "SOC", "ProgramClass",
    "Solution", "Status", "SolverError",
    "solve", "prepare", "available_backends", "backends_for", "default_backend", "get_backend",
    "Backend", "PreparedSolver", "PreparedPool",
]
