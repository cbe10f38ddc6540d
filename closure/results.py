"""Frozen results of the analyses, with the conventions that made them."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from solvers import Solution

from .certificates import Certificate
from .contacts import ContactSet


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
        The solver's answer to the program of the load divided by
        `load_scale` (its largest entry in scaled units), so that the solve
        and its checks do not depend on the size of the load: the forces
        are `load_scale` times the solution's.
    cone, center, scale, backend : conventions used
        Friction cone model, torque reference c and scale ρ, and the
        backend that answered.
    load_scale : float
        ‖w‖∞ of the load in scaled units (torques over ρ); 1 for a zero load.
    joint_torques : (a,) array or None
        `chain_equilibrium` only: the torques of the actuated joints, in
        physical units, in the order of the actuated joints.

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
    load_scale: float = 1.0
    joint_torques: np.ndarray | None = None

    def __bool__(self) -> bool:
        return bool(self.feasible)

    def __repr__(self) -> str:
        return (f"EquilibriumResult(feasible={self.feasible}, max_normal={self.max_normal:.4g}, "
                f"objective={self.objective!r}, residual={self.residual:.2e}, "
                f"backend={self.backend!r})")


@dataclass(frozen=True, repr=False)
class Existence:
    """Answer of `exists_closure`: does any closure grasp exist on the candidates?

    Attributes
    ----------
    exists : bool
        Whether all candidates together are force closed.
    result : ClosureResult
        Force closure of all candidates together; when no grasp exists its
        certificate is the wrench no candidate can resist (e.g. a torque
        about the axis of a frictionless surface of revolution).
    candidates : ContactSet
        The candidates tested (a shape's sample).

    Notes
    -----
    docs/conventions.md, "Existence and synthesis". ``bool(existence)`` is
    `exists`.
    """

    exists: bool
    result: ClosureResult
    candidates: ContactSet

    @property
    def certificate(self) -> Certificate:
        """The certificate of `result`: an internal force, or the wrench no candidate resists."""
        return self.result.certificate

    def __bool__(self) -> bool:
        return bool(self.exists)

    def __repr__(self) -> str:
        return (f"Existence(exists={self.exists}, candidates={len(self.candidates)}, "
                f"margin={self.result.margin:.3g}, backend={self.result.backend!r})")


@dataclass(frozen=True, repr=False)
class Synthesis:
    """A closing subset of the candidates.

    Attributes
    ----------
    indices : (f,) int array
        The chosen candidates (empty when no closure grasp exists).
    contacts : ContactSet
        ``candidates[indices]``.
    result : ClosureResult
        `force_closure` of the chosen fingers (with the requested cone); when
        none were chosen (no grasp exists, or none within the MILP's
        max_fingers, margin or time limit), of all the candidates, whose
        certificate then tells whether any grasp exists at all.
    method : str
        "greedy", "sparse" or "milp".
    solves : int
        Programs solved: the support LPs and closure tests of greedy, the
        reweighted LPs and closure tests of sparse, the one MILP of milp.
    rounds : int
        Reweighting rounds of sparse (0 for the other methods).
    nodes : int or None
        Branch-and-bound nodes of milp, where the backend reports them.
    optimal : bool
        True only for ``milp`` when the solver proved the minimum.

    Notes
    -----
    docs/conventions.md, "Existence and synthesis". ``len(synthesis)`` is the
    number of fingers chosen.
    """

    indices: np.ndarray
    contacts: ContactSet
    result: ClosureResult
    method: str
    solves: int
    rounds: int
    nodes: int | None
    optimal: bool

    @property
    def found(self) -> bool:
        """True when fingers were chosen and they close the object."""
        return bool(self.indices.size) and bool(self.result.closed)

    @property
    def iterations(self) -> int:
        """Deprecated: `solves` (greedy), `rounds` (sparse) or `nodes` (milp)."""
        warnings.warn("Synthesis.iterations is deprecated: use solves, rounds or nodes",
                      DeprecationWarning, stacklevel=2)
        if self.method == "sparse":
            return self.rounds
        if self.method == "milp":
            return int(self.nodes or 0)
        return self.solves

    def __len__(self) -> int:
        return int(self.indices.size)

    def __repr__(self) -> str:
        return (f"Synthesis({self.method}: {self.indices.size} fingers, "
                f"closed={self.result.closed}, optimal={self.optimal}, solves={self.solves})")
