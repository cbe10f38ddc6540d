"""Metrics of the grasp wrench space hull.

Ferrari–Canny Q1 and Q∞, the hull volume, and certified bounds for exact cones
(docs/conventions.md, "Quality metrics").
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial import ConvexHull, QhullError

from ..cones import check_cone
from ..contacts import FRICTIONLESS, SOFT, ContactSet, cross3
from ..errors import MetricError
from ..tolerances import FLAT_TOL, ZERO_TOL
from .base import MAX_MINKOWSKI_POINTS, EpsilonBounds, MetricContext, Score


@dataclass(frozen=True)
class HullValue:
    """The hull of a grasp wrench space, as the hull metrics read it.

    `MetricContext.hull` caches one per norm, shared by epsilon, volume and
    task_resistance(method="hull").

    Attributes
    ----------
    q : float
        Inradius about the origin (Ferrari–Canny Q); 0 when not closed.
    volume : float
        Hull volume; 0 when not closed.
    equations : (F, d + 1) array or None
        Facets a_f·x + b_f ≤ 0 inside, ‖a_f‖ = 1.
    reason : str
        Why the value is 0 ("" when closed).
    options : str or None
        The qhull options that succeeded.
    points : int
        Number of points hulled.
    """

    q: float
    volume: float
    equations: np.ndarray | None
    reason: str
    options: str | None
    points: int


_SMALL_HULL = 1000  # up to this many points, try qhull without merging first (validated)


def convex_hull(points: np.ndarray) -> tuple[ConvexHull | None, str, str | None]:
    """A validated `scipy.spatial.ConvexHull` of (n, d) points, or (None, reason) when flat.

    Returns ``(hull, reason, options)``. Flat means fewer than d + 1 points
    or a relative thickness σ_min/σ_max of the centred points at most
    `FLAT_TOL` (the hull lies in a slab of half-width σ_min). Otherwise qhull
    is tried with, in order: "Q0" (no merging, the cheapest; only for up to
    1000 points, and accepted only when every point lies inside every facet
    up to 1e-9 and every facet has its neighbours), qhull's
    default merging, and "QJ" (joggled input). Every `QhullError` is caught;
    `MetricError` is raised only if all three fail on a full-dimensional set.
    """
    n, d = points.shape
    if n < d + 1:
        return None, f"{n} points cannot span a {d}-dimensional hull (needs {d + 1})", None
    sigma = np.linalg.svd(points - points.mean(axis=0), compute_uv=False)
    if not sigma[0] > 0 or sigma[d - 1] <= FLAT_TOL * sigma[0]:
        return None, "flat: the points lie in a hyperplane", None
    size = 1.0 + float(np.abs(points).max())
    ladder = ("Q0", "", "QJ") if n <= _SMALL_HULL else ("", "QJ")
    last = ""
    for options in ladder:
        try:
            h = ConvexHull(points, qhull_options=options or None)
        except QhullError as exc:
            last = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            continue
        except ValueError as exc:  # scipy's own checks (e.g. a flat input it detects)
            last = str(exc)
            continue
        if options == "Q0":
            eq = h.equations
            viol = _max_violation(points, eq)
            if eq.shape[0] == 0 or (h.neighbors < 0).any() or viol > 1e-9 * size:
                last = f"unmerged hull failed its check (violation {viol:.2e})"
                continue
        return h, "", options or "default"
    raise MetricError(f"qhull could not hull {n} points in {d}D (thickness "
                      f"{sigma[d - 1]:.3g}), even joggled: {last}")


def _max_violation(points, eq, block=4_000_000):
    """max over points and facets of a_f·p + b_f (> 0: a point outside a facet), in chunks."""
    d = points.shape[1]
    step = max(1, block // max(1, points.shape[0]))
    worst = -np.inf
    for i in range(0, eq.shape[0], step):
        e = eq[i:i + step]
        worst = max(worst, float((points @ e[:, :d].T + e[:, d]).max()))
    return worst


def _per_contact_points(W, owner, k):
    """Per contact, the (n_i, d_w) rows {0} ∪ its generators' wrenches."""
    d = W.shape[0]
    order = np.argsort(owner, kind="stable")
    counts = np.bincount(owner, minlength=k)
    groups = np.split(W[:, order].T, np.cumsum(counts)[:-1])
    return [np.vstack([np.zeros((1, d)), g]) for g in groups]


def minkowski_points(groups: Sequence[np.ndarray], max_points: int) -> np.ndarray:
    """All sums v_1 + … + v_k, v_i a row of groups[i] (vertices of a Minkowski sum ⊂ these).

    The ∏_i len(groups[i]) points whose hull is the Q∞ wrench space; a
    ValueError when they are more than ``max_points``.
    """
    total = math.prod(len(g) for g in groups)
    if total > max_points:
        raise ValueError(
            f"norm='linf' needs the Minkowski sum of the per-contact hulls: "
            f"{' x '.join(str(len(g)) for g in groups)} = {total} candidate points, over the "
            f"limit of {max_points}; lower the number of edges m (cone=...) or use norm='l1'")
    d = groups[0].shape[1] if groups else 0
    S = np.zeros((1, d))
    for g in groups:
        S = (S[:, None, :] + g[None, :, :]).reshape(-1, d)
    return S


def wrench_space_hull(grasp: MetricContext, m: int, norm: str,
                      max_points: int | None) -> HullValue:
    """Q and volume of conv({0} ∪ edge wrenches) (l1) or of Σ_i conv({0} ∪ edges of i) (linf).

    Q = min_f (−b_f) over the facets a_f·x + b_f ≤ 0 (‖a_f‖ = 1); 0 when it is
    at most `ZERO_TOL` (the origin on the boundary) or the hull is flat.
    """
    basis, W = grasp.basis(m)
    d = W.shape[0]
    if norm == "l1":
        points = np.vstack([np.zeros((1, d)), W.T])
    else:
        limit = MAX_MINKOWSKI_POINTS[d] if max_points is None else int(max_points)
        groups = _per_contact_points(W, basis.owner, len(grasp.contacts))
        points = minkowski_points(groups, limit) if groups else np.zeros((1, d))
    hull, reason, options = convex_hull(points)
    if hull is None:
        return HullValue(0.0, 0.0, None, reason, None, len(points))
    eq = hull.equations
    q = float((-eq[:, d]).min())
    if not q > ZERO_TOL:
        return HullValue(0.0, 0.0, eq, "the origin is on the boundary of the wrench space",
                          options, len(points))
    return HullValue(q, float(hull.volume), eq, "", options, len(points))


def _check_norm(norm):
    if norm not in ("l1", "linf"):
        raise ValueError(f"norm must be 'l1' (Q1: sum of normal forces <= 1) or 'linf' "
                         f"(Q-infinity: each normal force <= 1), got {norm!r}")
    return norm


def _hull_details(h):
    return dict(reason=h.reason, qhull=h.options, points=h.points,
                facets=0 if h.equations is None else int(h.equations.shape[0]))


def epsilon(contacts: ContactSet, norm: str = "l1", cone: str | int = 8,
            center: ArrayLike | None = None, scale: float | None = None,
            max_points: int | None = None) -> Score:
    """Ferrari–Canny epsilon: the largest origin-centred ball in the grasp wrench space.

    With the cone edges e_ij of contact i (normal component 1) and their
    wrenches w_ij = (e_ij, (p_i − c) × e_ij / ρ):

    - ``norm="l1"`` (Q1): GWS = conv({0} ∪ {w_ij}), the wrenches of forces
      with Σ_i (normal force i) ≤ 1;
    - ``norm="linf"`` (Q∞): GWS = Σ_i conv({0} ∪ {w_ij}_j) (Minkowski sum),
      each normal force ≤ 1.

    From qhull's facets a_f·x + b_f ≤ 0 (‖a_f‖ = 1) of the GWS,
    Q = min_f (−b_f) when the origin is strictly inside, else 0 (Ferrari and
    Canny; docs/conventions.md, "Quality metrics").

    Parameters
    ----------
    contacts : ContactSet
    norm : "l1" or "linf"
    cone : int m ≥ 3
        Edges of the inscribed polyhedral cones (in the plane the cone is
        always its two exact edges, so cone="exact" is accepted there). In
        3D, cone="exact" is a ValueError: use `epsilon_bounds`.
    center, scale : optional
        Torque reference c and scale ρ (default: `closure.wrenches.reference`).
    max_points : int, optional
        Limit on the Minkowski-sum points of Q∞ (default `MAX_MINKOWSKI_POINTS`).

    Returns
    -------
    Score
        0.0 for a grasp that is not closed, including flat or nearly flat
        wrench spaces (fewer than d_w + 1 points, rank-deficient, relative
        thickness ≤ `FLAT_TOL`); never a qhull error.

    Notes
    -----
    Q∞ hulls the ∏_i (n_i + 1) sums of one point {0} ∪ edges per contact: 9⁴ =
    6561 points for 4 hard contacts with 8 edges in 3D; a ValueError says so
    beyond `max_points`.
    """
    norm = _check_norm(norm)
    g = MetricContext(contacts, cone, center, scale)
    return epsilon_of(g, norm, max_points)


def epsilon_of(g: MetricContext, norm: str, max_points: int | None = None) -> Score:
    """`epsilon` of a `MetricContext` (its hull shared with volume)."""
    h = g.hull(norm, max_points)
    name = "epsilon" if norm == "l1" else "epsilon_linf"
    return g.score(h.q, name, norm=norm, **_hull_details(h))


def volume(contacts: ContactSet, cone: str | int = 8, center: ArrayLike | None = None,
           scale: float | None = None) -> Score:
    """Volume of the Q1 grasp wrench space conv({0} ∪ {w_ij}).

    The hull of `epsilon` with norm="l1", in the scaled coordinates
    (f, τ/ρ): the volume scales as ρ^−(d_w − d) (ρ⁻¹ in the plane, ρ⁻³ in
    space). 0.0 when the grasp is not closed or the hull is flat.
    docs/conventions.md, "Quality metrics".
    """
    g = MetricContext(contacts, cone, center, scale)
    return volume_of(g)


def volume_of(g: MetricContext) -> Score:
    """`volume` of a `MetricContext` (its hull shared with epsilon)."""
    h = g.hull("l1", who="volume")
    return g.score(h.volume, "volume", **_hull_details(h))


def _support_exact(contacts, U, c, rho, norm):
    """Support function h(u) = max over the exact-cone GWS of u·w, for rows u of U.

    For contact i with r = p_i − c, u·w(f) = f·g with g = u_f + (u_τ × r)/ρ
    (u_τ·(r × f) = f·(u_τ × r)); over f = n + μt, t ⊥ n, ‖t‖ ≤ 1 (normal
    force 1) the maximum is h_i = g·n + μ‖g − (g·n)n‖. Then h = max(0, max_i h_i)
    (l1) or Σ_i max(0, h_i) (linf). Any unit u bounds the inradius: Q ≤ h(u).
    """
    r = contacts.points - c
    n = contacts.normals
    mu = np.where(contacts.model_codes == FRICTIONLESS, 0.0, contacts.friction)
    F, k = U.shape[0], r.shape[0]
    uf = U[:, None, :3]
    ut = np.broadcast_to(U[:, None, 3:], (F, k, 3)).reshape(-1, 3)
    g = uf + (cross3(ut, np.broadcast_to(r, (F, k, 3)).reshape(-1, 3)) / rho).reshape(F, k, 3)
    gn = np.einsum("fkj,kj->fk", g, n)
    tang = np.linalg.norm(g - gn[:, :, None] * n[None, :, :], axis=2)
    h = np.maximum(gn + mu[None, :] * tang, 0.0)
    return h.max(axis=1) if norm == "l1" else h.sum(axis=1)


def epsilon_bounds(contacts: ContactSet, m: int, norm: str = "l1",
                   center: ArrayLike | None = None, scale: float | None = None,
                   max_points: int | None = None) -> EpsilonBounds:
    """A certified interval [lo, hi] around the epsilon metric of exact friction cones.

    lo is epsilon with the inscribed m-edge cones n + μ(cos θ_j u + sin θ_j v),
    hi with the circumscribed ones n + (μ / cos(π/m))(cos θ_j u + sin θ_j v)
    (the inscribed m-gon of radius μ / cos(π/m) has apothem μ, so it contains
    the disk of radius μ). All generators keep normal component 1, so for
    every contact inscribed ⊂ exact ⊂ circumscribed at unit normal force, the
    wrench spaces are nested the same way (conv and Minkowski sums keep
    inclusion), and so are their inradii: lo ≤ Q_exact ≤ hi. When m doubles
    the inscribed polygons grow and the circumscribed ones shrink, so the
    interval narrows (its width is O(μ/m²)).

    hi is then tightened with the exact support function h(u) (see
    `_support_exact`) at the facet normals a_f of both hulls: Q_exact ≤ h(a_f)
    for every unit a_f, so hi = min(Q_circumscribed, min_f h(a_f)) is still an
    upper bound. ``details`` holds both.

    Parameters
    ----------
    contacts : ContactSet
        Frictionless and hard contacts (the elliptic soft cone has no m-edge
        inscribed cone here: soft contacts are a ValueError).
    m : int ≥ 3
    norm : "l1" or "linf"
    center, scale, max_points
        As for `epsilon`.

    Returns
    -------
    EpsilonBounds
        In the plane the cone is exact, so lo = hi = epsilon.
    """
    norm = _check_norm(norm)
    if isinstance(m, str):
        raise ValueError(f"m must be a number of edges >= 3, got {m!r}")
    try:
        m = check_cone(m)
    except ValueError as exc:
        raise ValueError(f"m: {exc}".replace("m: cone must", "m must")) from None
    g = MetricContext(contacts, m, center, scale)
    model = contacts.model_codes
    if ((model == SOFT) & ((contacts.friction > 0) | (contacts.torsion > 0))).any():
        raise ValueError("contacts: epsilon_bounds supports frictionless and hard contacts; "
                         "the elliptic cone of a soft contact has no inscribed m-edge cone here")
    lo_h = g.hull(norm, max_points)
    base = dict(norm=norm, lo_qhull=lo_h.options, lo_reason=lo_h.reason)
    if contacts.dim == 2:
        return EpsilonBounds(lo_h.q, lo_h.q, m, norm, g.center, g.scale,
                             dict(base, hi_circumscribed=lo_h.q, hi_support=lo_h.q))
    wider = contacts.with_friction(contacts.friction / math.cos(math.pi / m),
                                   model=contacts.models, torsion=contacts.torsion)
    g_hi = MetricContext(wider, m, g.center, g.scale)
    hi_h = g_hi.hull(norm, max_points)
    hi = hi_circ = hi_h.q
    normals = [h.equations[:, :-1] for h in (lo_h, hi_h) if h.equations is not None]
    hi_support = None
    if normals and hi_circ > 0:
        U = np.vstack(normals)
        hi_support = float(_support_exact(contacts, U, g.center, g.scale, norm).min())
        hi = min(hi_circ, max(hi_support, lo_h.q))
    return EpsilonBounds(lo_h.q, hi, m, norm, g.center, g.scale,
                         dict(base, hi_circumscribed=hi_circ, hi_support=hi_support,
                              hi_qhull=hi_h.options))
