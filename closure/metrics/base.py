"""Shared pieces of the metrics: `Score`, `EpsilonBounds`, the per-grasp `MetricContext`."""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ..analysis import force_closure
from ..cones import check_cone, cone_basis
from ..contacts import ContactSet
from ..errors import MetricError
from ..solving import check_solver
from ..tolerances import FLAT_TOL, ZERO_TOL
from ..wrenches import basis_wrenches, reference

if TYPE_CHECKING:
    from ..cones import ConeBasis
    from ..results import ClosureResult
    from .hull import HullValue


#: largest Minkowski-sum point set epsilon(norm="linf") hulls, per wrench dimension
#: (qhull's time grows steeply with the point count in 6D: benchmarks/README.md)
MAX_MINKOWSKI_POINTS = {3: 200_000, 6: 20_000}

#: every metric name `evaluate` knows
METRICS = ("epsilon", "epsilon_linf", "volume", "min_singular_value", "isotropy", "margin",
           "task_resistance", "min_force_for")
#: what `evaluate` computes when metrics=None (plus task_resistance and
#: min_force_for when task_vertices or wrench is given)
DEFAULT_METRICS = ("epsilon", "volume", "min_singular_value", "isotropy", "margin")


@dataclass(frozen=True, eq=False, repr=False)
class Score:
    """One metric's value with the conventions that made it.

    Attributes
    ----------
    value : float
        The metric; 0.0 for a grasp that is not closed (``inf`` for
        `min_force_for` of a load that cannot be resisted).
    metric : str
        Its name ("epsilon", "epsilon_linf", "volume", ...).
    center : (d,) array
        Torque reference point c of the wrenches.
    scale : float
        Torque scale ρ: wrenches are (f, (p − c) × f / ρ).
    cone : 'exact' or int
        The friction cone model used.
    details : dict
        Metric-specific extras (qhull options, facet count, backend,
        per-vertex values ...).

    Notes
    -----
    docs/conventions.md, "Quality metrics". ``float(score)`` is `value`.
    """

    value: float
    metric: str
    center: np.ndarray
    scale: float
    cone: object
    details: dict = field(default_factory=dict)

    def __float__(self) -> float:
        return float(self.value)

    def __repr__(self) -> str:
        c = np.array2string(np.asarray(self.center), precision=4, separator=", ")
        return (f"Score({self.metric}={self.value:.6g}, center={c}, scale={self.scale:.4g}, "
                f"cone={self.cone!r})")


@dataclass(frozen=True, eq=False, repr=False)
class EpsilonBounds:
    """A certified interval lo ≤ Q_exact ≤ hi for the epsilon metric of exact cones.

    Attributes
    ----------
    lo, hi : float
        Q with the inscribed and with the circumscribed m-edge cones (hi
        tightened by the exact support function; see `epsilon_bounds`).
    m : int
        The number of edges of both polyhedral cones.
    norm : str
        "l1" (Q1) or "linf" (Q∞).
    center, scale : conventions used
        Torque reference c and scale ρ.
    details : dict
        Both upper bounds and the qhull options of both hulls.

    Notes
    -----
    docs/conventions.md, "Quality metrics". ``value in bounds`` tests
    lo ≤ value ≤ hi.
    """

    lo: float
    hi: float
    m: int
    norm: str
    center: np.ndarray
    scale: float
    details: dict = field(default_factory=dict)

    @property
    def width(self) -> float:
        """hi − lo, which shrinks as O(μ/m²) when m grows."""
        return self.hi - self.lo

    def __contains__(self, value: float) -> bool:
        """Whether lo ≤ value ≤ hi."""
        return self.lo <= float(value) <= self.hi

    def __repr__(self) -> str:
        return (f"EpsilonBounds({self.norm}, m={self.m}: [{self.lo:.6g}, {self.hi:.6g}], "
                f"width={self.width:.3g})")


class MetricContext:
    """One grasp with one cone and one reference; caches what several metrics share.

    `closure.metrics.evaluate` builds one and hands it to the ``*_of``
    functions of each metric (`epsilon_of`, `margin_of`, ...), so the hull,
    the grasp map's singular values and the closure test are computed once.
    The reference (c, ρ) is fixed on construction (`closure.wrenches.reference`).
    """

    def __init__(self, contacts: ContactSet, cone: str | int, center: ArrayLike | None = None,
                 scale: float | None = None, solver: str | None = None) -> None:
        if not isinstance(contacts, ContactSet):
            raise ValueError(f"contacts must be a ContactSet, got {type(contacts).__name__}")
        self.contacts = contacts
        self.cone = check_cone(cone)
        self.center, self.scale = reference(contacts, center, scale)
        check_solver(solver)
        self.solver = solver
        self._cache = {}

    @property
    def d_w(self) -> int:
        """The wrench dimension: 3 in the plane, 6 in space."""
        return self.contacts.wrench_dim

    def cached(self, key: Hashable, make: Callable[[], Any]) -> Any:
        """The value stored under ``key``, made by ``make()`` the first time."""
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    def basis(self, cone: str | int) -> tuple[ConeBasis, np.ndarray]:
        """(ConeBasis, (d_w, N) wrench matrix) of a cone model, about this (c, ρ)."""
        def make():
            b = cone_basis(self.contacts, cone)
            return b, basis_wrenches(self.contacts, b, self.center, self.scale)
        return self.cached(("basis", cone), make)

    def edges_cone(self, who: str) -> int:
        """The int m whose edges give the hull metrics.

        'exact' is accepted only in the plane (where any m gives the same two
        edges); in 3D it is a ValueError naming ``who``, since the hull of an
        exact cone has infinitely many generators.
        """
        if self.cone != "exact":
            return self.cone
        if self.contacts.dim == 2:
            return 3  # any m: a planar cone is exactly its two edges n ± μt
        raise ValueError(
            f"cone must be a number of edges m for {who} in 3D (the hull of an exact friction "
            "cone has infinitely many generators); use epsilon_bounds(contacts, m) for a "
            "certified interval around the exact-cone value")

    def hull(self, norm: str, max_points: int | None = None, who: str = "epsilon"
             ) -> HullValue:
        """`HullValue` of the Q1 ("l1") or Q∞ ("linf") wrench space (computed once per norm).

        docs/conventions.md, "Quality metrics"; ``max_points`` limits the Q∞
        point set, ``who`` names the metric in errors.
        """
        m = self.edges_cone(who)
        from .hull import wrench_space_hull

        return self.cached(("hull", norm, m, max_points),
                           lambda: wrench_space_hull(self, m, norm, max_points))

    def closure(self) -> ClosureResult:
        """`force_closure` with this grasp's cone and reference (computed once)."""
        return self.cached("closure", lambda: force_closure(
            self.contacts, self.cone, solver=self.solver, center=self.center, scale=self.scale))

    @property
    def closed(self) -> bool:
        """Whether `closure` says the grasp is force closed."""
        return bool(self.closure().closed)

    def score(self, value: float, metric: str, **details: object) -> Score:
        """A `Score` of this grasp's conventions."""
        return Score(float(value), metric, self.center, self.scale, self.cone, details)


__all__ = ["Score", "EpsilonBounds", "MetricContext", "METRICS", "DEFAULT_METRICS",
           "MAX_MINKOWSKI_POINTS", "MetricError", "ZERO_TOL", "FLAT_TOL"]
