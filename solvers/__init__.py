"""Numerics of the closure toolkit: one neutral conic program, many backends.

>>> import numpy as np, solvers
>>> prog = solvers.ConicProgram(q=[1.0, 1.0], A=-np.eye(2), b=[0.0, 0.0],
...                             cones=[solvers.NonNeg(2)])
>>> solvers.solve(prog).status
<Status.OPTIMAL: 'optimal'>

The program: `ConicProgram` with its cones `Zero`, `NonNeg` and `SOC`; its
answer: `Solution` and `Status`. The backends: `solve` and `prepare` (the
`Backend` and `PreparedSolver` behind them), `available_backends`,
`backends_for`, `default_backend`, `fallback_order`, `accepts`, `is_direct`
and `get_backend`. Failures: `SolverError`; malformed input: `InputError`
(a ValueError).

This package knows nothing about grasps; `closure` imports it, never the reverse.
"""

from .backend import Backend, PreparedPool, PreparedSolver
from .conic import SOC, ConicProgram, NonNeg, ProgramClass, Zero
from .errors import InputError, SolverError
from .options import COMMON as COMMON_OPTIONS
from .options import check_options
from .registry import (
    accepts,
    available_backends,
    backend_modules,
    backends_for,
    default_backend,
    fallback_order,
    get_backend,
    is_direct,
    prepare,
    solve,
)
from .solution import Solution, Status

__all__ = ["COMMON_OPTIONS", "check_options",
    "SOC",
    "Backend",
    "ConicProgram",
    "InputError",
    "NonNeg",
    "PreparedPool",
    "PreparedSolver",
    "ProgramClass",
    "Solution",
    "SolverError",
    "Status",
    "Zero",
    "accepts",
    "available_backends",
    "backend_modules",
    "backends_for",
    "default_backend",
    "fallback_order",
    "get_backend",
    "is_direct",
    "prepare",
    "solve",
]
