"""Metrics of the grasp map and of the margin program (docs/conventions.md, "Quality metrics")."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..contacts import ContactSet
from ..wrenches import wrench_matrix
from .base import MetricContext, Score


def _singular_values(g):
    def make():
        G = wrench_matrix(g.contacts, "exact", g.center, g.scale).matrix
        s = np.linalg.svd(G, compute_uv=False) if G.shape[1] else np.zeros(0)
        return np.concatenate([s, np.zeros(max(0, g.d_w - s.size))])[: g.d_w]
    return g.cached("sigma", make)


def min_singular_value(contacts: ContactSet, cone: str | int = "exact",
                       center: ArrayLike | None = None, scale: float | None = None,
                       solver: str | None = None) -> Score:
    """σ_min(G), the smallest singular value of the grasp map.

    G = `wrench_matrix(contacts, "exact")`: the wrenches of the unit basis
    forces (n, u, v) of each contact (n alone when frictionless, plus the unit
    moment about n for soft). It measures the smallest wrench produced by a
    unit contact-force vector. 0.0 when the grasp is not closed with `cone`
    (`force_closure`); depends on c and ρ. docs/conventions.md, "Generators
    and normalisation" has the matrix; Roa and Suárez review the metric.
    """
    g = MetricContext(contacts, cone, center, scale, solver)
    return min_singular_value_of(g)


def min_singular_value_of(g: MetricContext) -> Score:
    """`min_singular_value` of a `MetricContext` (its closure test and SVD shared)."""
    if not g.closed:
        return g.score(0.0, "min_singular_value", closed=False)
    s = _singular_values(g)
    return g.score(s[-1], "min_singular_value", closed=True, sigma_max=float(s[0]))


def isotropy(contacts: ContactSet, cone: str | int = "exact", center: ArrayLike | None = None,
             scale: float | None = None, solver: str | None = None) -> Score:
    """σ_min(G) / σ_max(G), the grasp isotropy index; 1 is isotropic.

    0.0 when the grasp is not closed with `cone`; depends on c and ρ.
    """
    g = MetricContext(contacts, cone, center, scale, solver)
    return isotropy_of(g)


def isotropy_of(g: MetricContext) -> Score:
    """`isotropy` of a `MetricContext` (its closure test and SVD shared)."""
    if not g.closed:
        return g.score(0.0, "isotropy", closed=False)
    s = _singular_values(g)
    return g.score(s[-1] / s[0] if s[0] > 0 else 0.0, "isotropy", closed=True)


def margin(contacts: ContactSet, cone: str | int = "exact", center: ArrayLike | None = None,
           scale: float | None = None, solver: str | None = None) -> Score:
    """The force-closure margin s* of the margin program (`force_closure(...).margin`).

    maximise s subject to W x = 0, Σ normal forces = 1, x − s·e ∈ K: the
    largest weight every cone axis can carry in an internal force of unit
    total normal force. An LP for polyhedral cones (the min-weight metric of
    FRoGGeR, Li et al. 2023), an SOCP for exact ones. Independent of c and ρ
    (W x = 0 is). 0.0 when not closed. docs/conventions.md, "Force closure".
    """
    g = MetricContext(contacts, cone, center, scale, solver)
    return margin_of(g)


def margin_of(g: MetricContext) -> Score:
    """`margin` of a `MetricContext`: its one `force_closure` answer, read as a score."""
    res = g.closure()
    return g.score(res.margin if res.closed else 0.0, "margin", closed=bool(res.closed),
                   backend=res.backend)
