"""Task-wrench metrics: task resistance and the least force for a load."""

from __future__ import annotations


import numpy as np
import scipy.sparse as sp

import solvers
from solvers import ConicProgram, Zero

from ..analysis import CERT_TOL, CertificateError, _backend_order, equilibrium
from ..certificates import check_unresisted, cone_slacks
from ..programs import cone_list
from .base import ZERO_TOL, MetricError, Score, _Grasp
from .hull import convex_hull


def _task_matrix(task_vertices, d_w):
    try:
        T = np.array(task_vertices, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"task_vertices must be an (n, {d_w}) array of wrenches") from None
    if T.ndim != 2 or T.shape[1] != d_w or T.shape[0] < 1:
        raise ValueError(f"task_vertices must be an (n, {d_w}) array of wrenches (force, torque "
                         f"about the center), got shape {T.shape}")
    if not np.isfinite(T).all():
        raise ValueError("task_vertices must be finite (no NaN or inf)")
    if not (np.abs(T) > 0).any():
        raise ValueError("task_vertices must contain a nonzero wrench")
    return T


def _gauge_program(W, basis):
    """min Σ_normal x  subject to  W x = v,  x ∈ K   (v set through b: rows 0..d_w−1).

    A = [W; −I] in CSC, b = (v, 0), cones Zero(d_w) × K. Its value γ(v) is
    the gauge of the Q1 wrench space at v, so v/γ(v) is on its boundary.
    """
    d_w, N = W.shape
    data = np.empty((N, d_w + 1))
    data[:, :d_w] = W.T
    data[:, d_w] = -1.0
    rows = np.empty((N, d_w + 1), dtype=np.int32)
    rows[:, :d_w] = np.arange(d_w, dtype=np.int32)
    rows[:, d_w] = d_w + np.arange(N, dtype=np.int32)
    indptr = np.arange(0, (N + 1) * (d_w + 1), d_w + 1, dtype=np.int32)
    A = sp.csc_matrix((data.ravel(), rows.ravel(), indptr), shape=(d_w + N, N))
    q = basis.normal.astype(float)
    cones = [Zero(d_w)] + cone_list(basis)
    return ConicProgram._trusted(q, A, np.zeros(d_w + N), cones)


def _gauge_answer(W, basis, v, sol):
    """t = 1/γ(v) re-checked in numpy, 0.0 with a checked infeasibility certificate, or None."""
    scale = 1.0 + float(np.abs(v).max())
    if sol.status.is_optimal and sol.x is not None:
        x = sol.x
        total = float(x[basis.normal].sum())
        residual = float(np.linalg.norm(W @ x - v))
        slack = float(cone_slacks(x, basis).min(initial=0.0))
        if total > 0 and residual <= 1e-6 * scale and slack >= -1e-7 * scale:
            return 1.0 / total
        return None
    if sol.status.is_infeasible and sol.y is not None:
        # Farkas: Aᵀy = 0, bᵀy < 0, y ∈ K* ⇒ u = y[:d_w] has Wᵀu ∈ K*, u·v < 0
        cert, _ = check_unresisted(W, basis, sol.y[: W.shape[0]], 0.0, CERT_TOL)
        if cert is not None and float(cert.wrench @ v) < 0:
            return 0.0
    return None


def _origin_inside(T):
    """Whether the origin is strictly inside conv(rows of T) (then t·T ⊂ GWS forces closure)."""
    try:
        h, _, _ = convex_hull(T)
    except MetricError:
        return False
    return h is not None and bool((h.equations[:, -1] < -ZERO_TOL).all())


def task_resistance(contacts, task_vertices, cone="exact", center=None, scale=None,
                    solver=None, method="lp") -> Score:
    """The largest t with t·T inside the Q1 grasp wrench space, T = conv(task_vertices).

    GWS = {W x : x ∈ K, Σ normal forces ≤ 1} is convex and contains 0, so
    t·T ⊂ GWS ⇔ t·v_j ∈ GWS for every vertex, and t* = min_j t_j with

        t_j = max {t : t·v_j ∈ GWS} = 1 / γ(v_j),
        γ(v) = min {Σ normal forces of x : W x = v, x ∈ K}

    (γ, the gauge of the GWS, is one LP for polyhedral cones and one SOCP for
    exact ones; γ(v) infeasible ⇒ t_j = 0). The programs differ only in b,
    so one `solvers.prepare`d solver is re-used. Each optimal x is
    re-checked in numpy (W x = v, x ∈ K), each infeasible answer through its
    Farkas certificate u (Wᵀu ∈ K*, u·v < 0).

    ``method="hull"`` (polyhedral cones) uses the polar instead, with no
    program: with the facets a_f·x ≤ β_f of the epsilon hull,
    γ(v) = max_f a_f·v / β_f, so t* = min_j min_{f: a_f·v_j > 0} β_f / (a_f·v_j).

    With T the cross-polytope conv(±e_i) in the scaled coordinates (in
    physical units ±e_i for forces and ±ρ e_i for torques), t* is a
    frame-free variant of Q1: t·T ⊂ GWS ⇔ t‖a_f‖∞ ≤ β_f for every facet, so
    t* = min_f β_f / ‖a_f‖∞, and ‖a‖∞ ≤ ‖a‖₂ = 1 ≤ √d_w ‖a‖∞ gives
    Q1 ≤ t* ≤ √d_w · Q1 (the cross-polytope of radius r lies in the ball of
    radius r and contains the ball of radius r/√d_w).

    Parameters
    ----------
    task_vertices : (n, d_w) array
        Task wrenches in physical units: (force, torque about c); the torque
        rows are divided by ρ here as in `closure.equilibrium`, so t* does
        not depend on ρ.
    cone : "exact" or int m
    method : "lp" or "hull"

    Returns
    -------
    Score
        0.0 when the grasp is not closed (if the origin is inside T, t* > 0
        already implies closure; otherwise `force_closure` decides).
        ``details["per_vertex"]`` holds the t_j.
    """
    g = _Grasp(contacts, cone, center, scale, solver)
    return _task_resistance(g, task_vertices, method)


def _task_resistance(g, task_vertices, method="lp"):
    if method not in ("lp", "hull"):
        raise ValueError(f"method must be 'lp' or 'hull', got {method!r}")
    d = g.contacts.dim
    T = _task_matrix(task_vertices, g.d_w)
    Ts = T.copy()
    Ts[:, d:] /= g.scale
    nonzero = np.abs(Ts).max(axis=1) > 0
    V = Ts[nonzero]
    t = np.full(T.shape[0], np.inf)
    if method == "hull":
        h = g.hull("l1", who="task_resistance(method='hull')")
        if h.q == 0.0:
            return g.score(0.0, "task_resistance", method="hull", reason=h.reason,
                           per_vertex=np.zeros(T.shape[0]))
        a, beta = h.equations[:, :-1], -h.equations[:, -1]
        proj = V @ a.T
        with np.errstate(divide="ignore"):
            ratio = np.where(proj > 0, beta[None, :] / np.where(proj > 0, proj, 1.0), np.inf)
        t[nonzero] = ratio.min(axis=1)
        backend = "hull"
    else:
        t[nonzero], backend = _gauge_values(g, V)
    value = float(t.min())
    details = dict(method=method, backend=backend, per_vertex=t)
    if not value > ZERO_TOL:
        return g.score(0.0, "task_resistance", **details)
    if not _origin_inside(Ts) and not g.closed:
        return g.score(0.0, "task_resistance", closed=False, **details)
    return g.score(value, "task_resistance", **details)


def _gauge_values(g, V):
    """t_j = 1/γ(v_j) for the rows of V, on one prepared solver."""
    basis, W = g.basis(g.cone)
    d_w = W.shape[0]
    program = _gauge_program(W, basis)
    order = _backend_order(program.kind, g.solver)
    prepared = solvers.prepare(program, order[0])
    out = np.empty(V.shape[0])
    b = program.b.copy()
    for j, v in enumerate(V):
        b[:d_w] = v
        value = _gauge_answer(W, basis, v, prepared.solve(b=b.copy()))
        if value is None:
            for name in order[1:]:
                value = _gauge_answer(W, basis, v, solvers.solve(program.with_data(b=b), name))
                if value is not None:
                    break
        if value is None:
            raise CertificateError(f"no backend of {list(order)} gave a checkable answer for "
                                   f"task wrench {j}")
        out[j] = value
    return out, order[0]


def min_force_for(contacts, wrench, cone="exact", center=None, scale=None, solver=None) -> Score:
    """The smallest largest normal force with which the contacts resist a wrench.

    min_x max_i (normal force of contact i) subject to W x + w = 0, x ∈ K:
    `equilibrium(contacts, wrench, objective="max_normal").max_normal` (an
    LP for polyhedral cones, an SOCP for exact ones), with its forces
    re-checked in numpy.

    Unlike the other metrics this one is a cost (smaller is better) and is
    not set to 0 for grasps that are not closed: a load that a non-closed
    grasp can resist (gravity on a fixture, say) has a well-defined minimum
    force, and 0 would read as "free". A load that cannot be resisted gives
    ``inf`` (with the equilibrium's unresisted-wrench certificate in
    ``details``).

    Parameters
    ----------
    wrench : (d_w,) array
        External wrench in physical units (force, torque about c); gravity
        m·g at the centre of mass is (m g, 0) with center = the centre of
        mass. Independent of ρ.
    """
    g = _Grasp(contacts, cone, center, scale, solver)
    return _min_force_for(g, wrench)


def _min_force_for(g, wrench):
    res = equilibrium(g.contacts, wrench, g.cone, objective="max_normal", solver=g.solver,
                      center=g.center, scale=g.scale)
    if not res.feasible:
        return g.score(np.inf, "min_force_for", feasible=False, certificate=res.certificate,
                       backend=res.backend)
    return g.score(res.max_normal, "min_force_for", feasible=True, forces=res.forces,
                   backend=res.backend)


# ====================================================================== evaluate
