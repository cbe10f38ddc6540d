"""What a backend returns: `Solution` and its `Status`."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np


class Status(str, enum.Enum):
    """Termination status, common to every backend.

    The ``*_INACCURATE`` members are the solver's "almost" answers (Clarabel's
    AlmostSolved, SCS's solved_inaccurate, OSQP's ..._inaccurate).
    """

    OPTIMAL = "optimal"
    OPTIMAL_INACCURATE = "optimal_inaccurate"
    INFEASIBLE = "infeasible"
    INFEASIBLE_INACCURATE = "infeasible_inaccurate"
    UNBOUNDED = "unbounded"
    UNBOUNDED_INACCURATE = "unbounded_inaccurate"
    ITERATION_LIMIT = "iteration_limit"
    TIME_LIMIT = "time_limit"
    NUMERICAL_ERROR = "numerical_error"
    INTERRUPTED = "interrupted"
    UNKNOWN = "unknown"

    def __str__(self) -> str:
        return self.value

    @property
    def is_optimal(self) -> bool:
        """True for OPTIMAL and OPTIMAL_INACCURATE."""
        return self in (Status.OPTIMAL, Status.OPTIMAL_INACCURATE)

    @property
    def is_infeasible(self) -> bool:
        """True for INFEASIBLE and INFEASIBLE_INACCURATE."""
        return self in (Status.INFEASIBLE, Status.INFEASIBLE_INACCURATE)

    @property
    def is_unbounded(self) -> bool:
        """True for UNBOUNDED and UNBOUNDED_INACCURATE."""
        return self in (Status.UNBOUNDED, Status.UNBOUNDED_INACCURATE)


@dataclass(frozen=True, repr=False)
class Solution:
    """The answer of one backend to one `ConicProgram` (frozen: built once, timings included).

    Attributes
    ----------
    status : Status
    x : (n,) array or None
        Primal solution; for UNBOUNDED, a primal ray where the backend gives one.
    y : (m,) array or None
        Duals of A's rows in Clarabel's convention for every backend:
        y ∈ K*, P x + q + Aᵀ y = 0, sᵀ y = 0 (y ≥ 0 on NonNeg rows, free on
        Zero rows). For INFEASIBLE, a Farkas certificate where the backend
        gives one (Aᵀ y = 0, bᵀ y < 0, y ∈ K*). None for MILP and for
        backends without duals.
    objective : float
        ½ xᵀ P x + qᵀ x at x (nan when there is no x).
    backend : str
    build_time : float
        Seconds spent translating the program into the solver's input.
    solve_time : float
        Wall seconds inside the solver's own calls (setup and solve).
    iterations : int or None
    extras : dict
        Raw solver output (status text, the solver's own timings, gaps ...).
    """

    status: Status
    x: np.ndarray | None
    y: np.ndarray | None
    objective: float
    backend: str
    build_time: float = 0.0
    solve_time: float = 0.0
    iterations: int | None = None
    extras: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when the status is OPTIMAL or OPTIMAL_INACCURATE."""
        return self.status.is_optimal

    def __repr__(self) -> str:
        return (
            f"Solution({self.status}, objective={self.objective:.6g}, backend={self.backend!r}, "
            f"build={self.build_time * 1e6:.0f}µs, solve={self.solve_time * 1e6:.0f}µs, "
            f"iterations={self.iterations})"
        )
