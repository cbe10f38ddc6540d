"""Grasp quality metrics, on the conventions of docs/conventions.md ("Quality metrics").

Every metric takes the contacts, a cone (``"exact"`` or a number of edges m),
and the torque reference c and scale ρ of `closure.wrenches.reference`, and
returns a `Score`: the value, the metric's name and the c, ρ and cone it used
(``float(score)`` is the value). Wrenches are (f, (p − c) × f / ρ) and every
cone generator has normal component 1, so "sum of normal forces ≤ 1" is the
normalisation of Ferrari and Canny [1].

A metric of a grasp that is not closed is 0.0, never an error. "Closed" is
decided by the hull itself for the hull metrics (the origin strictly inside,
by more than `ZERO_TOL`) and by `closure.force_closure` with the same cone
for the others. The one exception is `min_force_for`, a cost rather than a
quality (smaller is better): it is the true minimum for any grasp that can
resist the load and ``inf`` for one that cannot, since 0 would read as "no
force needed".

Metrics (Roa and Suárez [2] review them all):

- `epsilon`: Ferrari–Canny Q1 (``norm="l1"``) and Q∞ (``norm="linf"``), the
  radius of the largest origin-centred ball in the grasp wrench space, from
  the facets of a qhull hull; `epsilon_bounds` brackets the value of the exact
  (circular) friction cones between an inscribed and a circumscribed m-edge
  cone.
- `volume` of the Q1 wrench space.
- `min_singular_value` and `isotropy` (σ_min / σ_max) of the grasp map G.
- `margin`: the value s* of the force-closure margin program (for polyhedral
  cones the min-weight metric of FRoGGeR [4]); it does not depend on c or ρ.
- `task_resistance`: the largest t with t·T inside the Q1 wrench space, T the
  convex hull of given task wrenches; an LP (polyhedral) or SOCP (exact) per
  vertex of T.
- `min_force_for`: the smallest largest normal force that resists a wrench.
- `evaluate`: several metrics of one grasp as a ``dict[str, float]``, sharing
  the hull and the closure test between them (what `closure.batch` calls).

Invariance. Every metric is invariant under a rigid motion of the whole grasp
(points, normals and c moved together; task wrenches rotated with it) except
one convention: in 3D, the m edges of a polyhedral cone sit at angles 2πj/m
in each contact's tangent frame (`ContactSet.tangent_frame`), which does not
rotate with the grasp. So with friction in 3D the polyhedral values (epsilon,
volume, margin and task_resistance with cone=m) move a little under rotations
(epsilon stays inside the interval of `epsilon_bounds`, since every placement
of the m edges is an inscribed polygon); exact cones, frictionless contacts
and the plane are exactly invariant.

References
----------
[1] C. Ferrari and J. Canny, "Planning optimal grasps", ICRA 1992.
[2] M. A. Roa and R. Suárez, "Grasp quality measures: review and performance",
    Autonomous Robots 38, 2015.
[3] J. Mahler et al., "Dex-Net 1.0", ICRA 2016 (its Q1 implementation:
    qhull, then the minimum-norm point of every facet).
[4] A. H. Li, P. Culbertson, J. W. Burdick and A. D. Ames, "FRoGGeR: Fast Robust
    Grasp Generation via the Min-Weight Metric", IROS 2023.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

from numpy.typing import ArrayLike

from ..errors import MetricError
from ..tolerances import FLAT_TOL, ZERO_TOL
from .base import (
    DEFAULT_METRICS,
    MAX_MINKOWSKI_POINTS,
    METRICS,
    EpsilonBounds,
    MetricContext,
    Score,
)
from .grasp_map import (
    isotropy,
    isotropy_of,
    margin,
    margin_of,
    min_singular_value,
    min_singular_value_of,
)
from .hull import (
    convex_hull,
    epsilon,
    epsilon_bounds,
    epsilon_of,
    minkowski_points,
    volume,
    volume_of,
)
from .task import min_force_for, min_force_for_of, task_resistance, task_resistance_of

if TYPE_CHECKING:
    from ..contacts import ContactSet


def metric_names(metrics: str | Iterable[str] | None, task_vertices: ArrayLike | None = None,
                 wrench: ArrayLike | None = None) -> list[str]:
    """The metric names `evaluate` computes for these arguments, checked.

    None gives `DEFAULT_METRICS`, plus "task_resistance" when task_vertices
    is given and "min_force_for" when wrench is given; a ValueError names an
    unknown metric or a metric whose input is missing.
    """
    if metrics is None:
        names = list(DEFAULT_METRICS)
        if task_vertices is not None:
            names.append("task_resistance")
        if wrench is not None:
            names.append("min_force_for")
    else:
        if isinstance(metrics, str):
            metrics = (metrics,)
        try:
            names = list(metrics)
        except TypeError:
            raise ValueError(f"metrics must be a sequence of metric names, got "
                             f"{type(metrics).__name__}") from None
    unknown = [n for n in names if not isinstance(n, str) or n not in METRICS]
    if unknown:
        raise ValueError(f"metrics: unknown metric name(s) {unknown}; known: {', '.join(METRICS)}")
    if "task_resistance" in names and task_vertices is None:
        raise ValueError("task_vertices must be given for the task_resistance metric")
    if "min_force_for" in names and wrench is None:
        raise ValueError("wrench must be given for the min_force_for metric")
    return list(dict.fromkeys(names))


_DISPATCH = {
    "epsilon": lambda g, tv, w: epsilon_of(g, "l1"),
    "epsilon_linf": lambda g, tv, w: epsilon_of(g, "linf"),
    "volume": lambda g, tv, w: volume_of(g),
    "min_singular_value": lambda g, tv, w: min_singular_value_of(g),
    "isotropy": lambda g, tv, w: isotropy_of(g),
    "margin": lambda g, tv, w: margin_of(g),
    "task_resistance": lambda g, tv, w: task_resistance_of(g, tv),
    "min_force_for": lambda g, tv, w: min_force_for_of(g, w),
}


def evaluate(contacts: ContactSet, metrics: str | Iterable[str] | None = None,
             cone: str | int = 8, center: ArrayLike | None = None, scale: float | None = None,
             task_vertices: ArrayLike | None = None, wrench: ArrayLike | None = None,
             solver: str | None = None) -> dict[str, float]:
    """Several metrics of one grasp, as ``{name: float}`` in the order asked.

    A pure function of its (picklable) arguments, for `closure.batch` and
    process pools. The metrics share one cone, one reference (c, ρ), one
    hull and one `force_closure` test, so the values equal those of the
    individual functions called with the same arguments (docs/conventions.md,
    "Quality metrics").

    Parameters
    ----------
    contacts : ContactSet
    metrics : sequence of str, optional
        Names from `METRICS`: "epsilon", "epsilon_linf", "volume",
        "min_singular_value", "isotropy", "margin", "task_resistance",
        "min_force_for". None: `DEFAULT_METRICS`, plus "task_resistance" when
        task_vertices is given and "min_force_for" when wrench is given.
    cone : "exact" or int m
        For every metric (epsilon and volume need an int m in 3D).
    center, scale : optional
        Torque reference c and scale ρ.
    task_vertices : (n, d_w) array, optional
        The task polytope of task_resistance (physical units).
    wrench : (d_w,) array, optional
        The load of min_force_for (physical units).
    solver : str, optional
        Backend for the LP/SOCP metrics.

    Returns
    -------
    dict of str to float
        Each metric's `Score.value`, keyed by its name.

    Raises
    ------
    ValueError
        Unknown metric names (listing the known ones), a metric whose input
        is missing, bad contacts, cone, center, scale or inputs.
    """
    names = metric_names(metrics, task_vertices, wrench)
    g = MetricContext(contacts, cone, center, scale, solver)
    return {name: float(_DISPATCH[name](g, task_vertices, wrench).value) for name in names}


__all__ = ["metric_names", "Score", "EpsilonBounds", "MetricError", "MetricContext", "METRICS",
           "DEFAULT_METRICS", "ZERO_TOL", "FLAT_TOL", "MAX_MINKOWSKI_POINTS", "epsilon",
           "epsilon_bounds", "volume",
           "min_singular_value", "isotropy", "margin", "task_resistance", "min_force_for",
           "evaluate", "convex_hull", "minkowski_points"]
