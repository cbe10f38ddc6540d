"""Frozen results of the analyses, with the conventions that made them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from solvers import Solution

from .certificates import Certificate


@dataclass(frozen=True, repr=False)
class ClosureResult:
    """Answer of `force_closure` / `form_closure`.

    Attributes
    ----------
    closed : bool
        Force closure (first-order form closure for frictionless contacts).
    margin : float
        The program's value s*: the largest uniform weight every cone axis
        carries in an internal force with unit total normal force. −inf when
        no internal force with unit normal total exists; NaN when rank W < d_w
        (decided by the SVD, no program solved). Closed ⇔ margin > tol and
        rank = d_w.
    forces : (k, d) array or None
        The internal contact forces of the certificate (closed), per contact.
    torsion : (k,) array or None
        Their torsional moments about the normals (soft contacts; else 0).
    certificate : Certificate
        Re-checked evidence: internal force, or an unresisted wrench u in the
        scaled coordinates (f, τ/ρ) of `wrench_matrix` with this center and scale.
    solution : solvers.Solution or None
        The solver's answer (None on the solver-free null-space path).
    rank : int
        Rank of the wrench matrix; d_w is needed.
    wrench_dim : int
        d_w, the number of rows of W (for a chain: the generalized-force
        rows kept).
    cone : 'exact' or int
        The friction cone model used.
    center : array, scale : float
        Torque reference c and scale ρ of the wrenches.
    backend : str
        The backend that answered, or "rank" / "nullspace" when no solver
        was needed.
    tol : float
        The margin threshold of the decision.

    Notes
    -----
    docs/conventions.md, "Force closure" and "Certificates". ``bool(result)``
    is `closed`.
    """

    closed: bool
    margin: float
    forces: np.ndarray | None
    torsion: np.ndarray | None
    certificate: Certificate
    solution: Solution | None
    rank: int
    wrench_dim: int
    cone: object
    center: np.ndarray
    scale: float
    backend: str
    tol: float

    def __bool__(self) -> bool:
        return bool(self.closed)

    def __repr__(self) -> str:
        return (f"ClosureResult(closed={self.closed}, margin={self.margin:.4g}, "
                f"rank={self.rank}/{self.wrench_dim}, cone={self.cone!r}, "
                f"backend={self.backend!r})")


@dataclass(frozen=True, repr=False)
class EquilibriumResult:
    """Answer of `equilibrium`.

    Attributes
    ----------
    feasible : bool
        Whether contact forces in the cones balance the external wrench.
    forces : (k, d) array or None
        Contact forces with Σ wrench(fᵢ) + w_ext = 0 (feasible).
    torsion : (k,) array or None
        Torsional moments of the forces about the normals (soft contacts;
        else 0).
    max_normal : float
        The largest normal force of `forces` (nan when infeasible).
    objective : str
        "feasible", "max_normal" or "sum_squares".
    residual : float
        ‖Σ wrench(fᵢ) + w_ext‖₂ recomputed in numpy.
    certificate : Certificate or None
        When infeasible: a unit u with Wᵢᵀu ∈ Kᵢ* and uᵀw_ext > 0, proving
        that no forces in the cones balance w_ext. u is in the units of the
        load as passed (force, torque about `center`), not the scaled ones.
    solution : solvers.Solution
        The solver's answer.
    cone, center, scale, backend : conventions used
        Friction cone model, torque reference c and scale ρ, and the
        backend that answered.

    Notes
    -----
    docs/conventions.md, "Equilibrium". ``bool(result)`` is `feasible`.
    """

    feasible: bool
    forces: np.ndarray | None
    torsion: np.ndarray | None
    max_normal: float
    objective: str
    residual: float
    certificate: Certificate | None
    solution: Solution | None
    cone: object
    center: np.ndarray
    scale: float
    backend: str

    def __bool__(self) -> bool:
        return bool(self.feasible)

    def __repr__(self) -> str:
        return (f"EquilibriumResult(feasible={self.feasible}, max_normal={self.max_normal:.4g}, "
                f"objective={self.objective!r}, residual={self.residual:.2e}, "
                f"backend={self.backend!r})")
