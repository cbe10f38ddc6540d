"""Task-wrench metrics: task resistance and the least force for a load.

docs/conventions.md, "Quality metrics".
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

import solvers

from ..analysis import equilibrium
from ..certificates import check_unresisted
from ..contacts import ContactSet
from ..errors import CertificateError, MetricError
from ..programs import gauge_program, polar_program, polar_structure, polar_values, polar_weights
from ..rank import singular_values
from ..solving import POLAR_POOL, backend_order, solve_in_order, take
from ..tolerances import CERT_TOL, RESIDUAL_TOL, SLACK_TOL, ZERO_TOL
from ..validation import real_array
from .base import MetricContext, Score
from .hull import convex_hull


def _task_matrix(task_vertices, d_w):
    T = real_array(task_vertices, "task_vertices", f"an (n, {d_w}) array of wrenches")
    if T.ndim != 2 or T.shape[1] != d_w or T.shape[0] < 1:
        raise ValueError(f"task_vertices must be an (n, {d_w}) array of wrenches (force, torque "
                         f"about the center), got shape {T.shape}")
    if not np.isfinite(T).all():
        raise ValueError("task_vertices must be finite (no NaN or inf)")
    if not (np.abs(T) > 0).any():
        raise ValueError("task_vertices must contain a nonzero wrench")
    return T


def _gauge_answer(W, basis, v, sol):
    """t = 1/γ(v) re-checked in numpy, 0.0 with a checked infeasibility certificate, or None."""
    if sol.status.is_optimal and sol.x is not None:
        t, ok, _ = _check_gauges(W, basis, v[None, :], sol.x[None, :], None)
        return float(t[0]) if ok[0] else None
    if sol.status.is_infeasible and sol.y is not None:
        # Farkas: Aᵀy = 0, bᵀy < 0, y ∈ K* ⇒ u = y[:d_w] has Wᵀu ∈ K*, u·v < 0
        cert, _ = check_unresisted(W, basis, sol.y[: W.shape[0]], 0.0, CERT_TOL)
        if cert is not None and float(cert.wrench @ v) < -CERT_TOL:
            return 0.0
    return None


def _row_slacks(X, basis):
    """`cone_slacks` of every row of X (k, N), as a (k, number of cones) array."""
    n0 = basis.n_nonneg
    parts = [X[:, :n0]]
    if basis.soc_sizes:
        sizes = np.asarray(basis.soc_sizes)
        first = np.cumsum(sizes) - sizes
        rest = X[:, n0:]
        sq = np.add.reduceat(rest * rest, first, axis=1) - rest[:, first] ** 2
        parts.append(rest[:, first] - np.sqrt(np.maximum(sq, 0.0)))
    return np.concatenate(parts, axis=1)


def _support(W, basis, U):
    """h(u) = max {u·W x : x ∈ K, Σ normal forces ≤ 1} for the rows u of U (k, d_w).

    The support function of the Q1 wrench space: a generator column e gives
    w_e·u (normal component 1; a generator without a normal component and
    w_e·u > 0 makes h infinite), an SOC block (c, a) with ‖a‖ ≤ c gives
    g₀·u + ‖G_aᵀu‖; h is the largest of these and 0.
    """
    P = U @ W                                       # (k, N): w_e·u_j
    n0 = basis.n_nonneg
    h = np.zeros(U.shape[0])
    if n0:
        gen = P[:, :n0]
        gen = np.where(basis.normal[None, :n0] | (gen <= 0), gen, np.inf)
        h = np.maximum(h, gen.max(axis=1))
    if basis.soc_sizes:
        h = np.maximum(h, (-_row_slacks(-P, basis)[:, n0:]).max(axis=1))
    return h


def _check_gauges(W, basis, V, X, U):
    """Numpy check of the gauge programs' answers x_j for the rows v_j of V.

    x_j passes when W x_j = v_j to `RESIDUAL_TOL`·(1 + ‖v_j‖∞), its cone
    slacks are ≥ −`SLACK_TOL`·(1 + ‖v_j‖∞) and Σ normal(x_j) = γ_j > 0; then t_j = 1/γ_j.
    With dual answers u_j (rows of U, or None), the gauge's dual gives
    γ(v_j) ≥ u_j·v_j / h(u_j) for every u_j with h(u_j) > 0 (h: `_support`),
    so t_j ≤ h(u_j) / (u_j·v_j) =: t_j⁺ whatever the solver's accuracy.

    Returns (t, ok, t_upper); t_upper is inf where there is no useful dual bound.
    """
    scale = 1.0 + np.abs(V).max(axis=1)
    total = X @ basis.normal.astype(float)
    R = X @ W.T
    R -= V
    residual = np.sqrt(np.einsum("ij,ij->i", R, R))
    slacks = X if not basis.soc_sizes and basis.n_nonneg == X.shape[1] else _row_slacks(X, basis)
    slack = slacks.min(axis=1, initial=0.0)
    ok = (total > 0) & (residual <= RESIDUAL_TOL * scale) & (slack >= -SLACK_TOL * scale)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(ok, 1.0 / np.where(ok, total, 1.0), np.nan)
        upper = np.full(V.shape[0], np.inf)
        if U is not None:
            uv = np.einsum("ij,ij->i", U, V)
            h = _support(W, basis, U)
            good = (uv > 0) & np.isfinite(h)
            upper = np.where(good, h / np.where(good, uv, 1.0), np.inf)
    return t, ok, upper


def _symmetric(T):
    """Whether −v is a row of T, to 1e-12·max|T|, for every row v.

    Rows and negated rows are sorted lexicographically and compared in
    order; rows that are negatives only up to rounding may sort apart and
    then count as not symmetric (the caller falls back to a hull).
    """
    neg = -T
    a = T[np.lexsort(T.T[::-1])]
    b = neg[np.lexsort(neg.T[::-1])]
    return bool(np.abs(a - b).max() <= 1e-12 * np.abs(T).max())


def _origin_inside(T):
    """Whether the origin is strictly inside conv(rows of T) (then t·T ⊂ GWS forces closure).

    A centrally symmetric T (−v a row for every row v) of full rank has it
    without a hull: 0 is the midpoint of v and −v, and a supporting
    hyperplane a·x ≤ 0 through 0 would give a·x = 0 on all of T. Otherwise
    qhull decides.
    """
    k, d = T.shape
    if 2 * d <= k and _symmetric(T):
        sv = singular_values(T)
        if sv[-1] > 1e-9 * sv[0]:
            return True
    try:
        h, _, _ = convex_hull(T)
    except MetricError:
        return False
    return h is not None and bool((h.equations[:, -1] < -ZERO_TOL).all())


def task_resistance(contacts: ContactSet, task_vertices: ArrayLike, cone: str | int = "exact",
                    center: ArrayLike | None = None, scale: float | None = None,
                    solver: str | None = None, method: str = "lp") -> Score:
    """The largest t with t·T inside the Q1 grasp wrench space, T = conv(task_vertices).

    GWS = {W x : x ∈ K, Σ normal forces ≤ 1} is convex and contains 0, so
    t·T ⊂ GWS ⇔ t·v_j ∈ GWS for every vertex, and t* = min_j t_j with

        t_j = max {t : t·v_j ∈ GWS} = 1 / γ(v_j),
        γ(v) = min {Σ normal forces of x : W x = v, x ∈ K}

    (γ, the gauge of the GWS, is one LP for polyhedral cones and one SOCP for
    exact ones; γ(v) infeasible ⇒ t_j = 0). Each γ(v_j) is computed as the
    value of its dual, the polar program over the wrench directions u,

        γ(v) = max {v·u : h(u) ≤ 1},   h(u) = max {u·W x : x ∈ K, Σ normal ≤ 1}
             = max(0, max_generators w_e·u, max_SOC blocks g₀·u + ‖G_aᵀu‖)

    (`closure.programs.polar_program`: d_w variables, one row per column of W), whose
    programs for the different vertices differ only in q = −v_j: one
    prepared solver answers them all (DAQP for LPs when installed, which
    re-solves warm from the last active set; otherwise the default
    backend, Clarabel without iterative refinement first), and grasps of
    one structure share it. Each answer carries both bounds, re-checked in
    numpy together: the duals x_j of the rows are gauge weights, and pass
    when W x_j = v_j (to 1e-6·(1 + ‖v_j‖∞)) with cone slacks
    ≥ −1e-7·(1 + ‖v_j‖∞): t_j = 1/Σ_normal x_j is then reached by the
    forces x_j/Σ_normal x_j; the solution u_j bounds t_j from above,
    whatever the solver's accuracy, by weak duality: γ(v) ≥ u·v / h(u), so
    t* ≤ min_j h(u_j) / (u_j·v_j), reported in ``details["bounds"]``. An
    unbounded polar program gives t_j = 0 through its ray d (u = −d has
    Wᵀu ∈ K* and u·v_j < 0: an unresisted wrench). An answer that fails is
    re-solved with the backend's defaults, then on the gauge program

        minimize Σ_normal x   subject to   W x = v_j,   x ∈ K

    by the backends of the default order, an infeasible one counting
    through its Farkas certificate u (Wᵀu ∈ K*, u·v < 0).

    (One program for all vertices instead, max t subject to
    W x_j = t v_j, Σ_normal x_j ≤ 1, x_j ∈ K for every j, has the same
    value min_j t_j, but it is one large program where the per-vertex ones
    are small and share one prepared solver; benchmarks/README.md,
    metrics_speed, compares the two.)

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
    center, scale, solver : optional
        Torque reference c and scale ρ, and the backend of the polar programs.
    method : "lp" or "hull"

    Returns
    -------
    Score
        0.0 when the grasp is not closed (if the origin is inside T, t* > 0
        already implies closure; otherwise `force_closure` decides).
        ``details["per_vertex"]`` holds the t_j (inf for a zero task
        wrench); with ``method="lp"``, ``details["bounds"]`` is the
        interval (t*, t*⁺) with t*⁺ = min_j h(u_j)/(u_j·v_j) the dual
        bound above (inf for vertices settled on the gauge program).
        ``details["backend"]`` is the backend of the polar programs.
    """
    g = MetricContext(contacts, cone, center, scale, solver)
    return task_resistance_of(g, task_vertices, method)


def task_resistance_of(g: MetricContext, task_vertices: ArrayLike, method: str = "lp") -> Score:
    """`task_resistance` of a `MetricContext` (its closure test and hull shared)."""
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
        details = dict(method=method, backend="hull", per_vertex=t)
    else:
        t[nonzero], backend, upper = _gauge_values(g, V)
        details = dict(method=method, backend=backend, per_vertex=t,
                       bounds=(float(t.min()), float(upper.min(initial=np.inf))))
    value = float(t.min())
    if not value > ZERO_TOL:
        return g.score(0.0, "task_resistance", **details)
    if not _origin_inside(Ts) and not g.closed:
        return g.score(0.0, "task_resistance", closed=False, **details)
    return g.score(value, "task_resistance", **details)


def _polar_answers(W, basis, V, sols):
    """(t, t_upper) of the polar programs' answers for the rows of V; nan where one fails.

    Optimal answers are checked together (`_check_gauges`, the weights from
    the duals, the upper bound from u), and fail when the weights' t_j
    exceeds the dual bound t_j⁺ by more than 1e-6 relative (they cannot be
    both right); an unbounded one gives t_j = 0 when its ray d makes u = −d
    a unit unresisted wrench with u·v_j < −CERT_TOL.
    """
    k = V.shape[0]
    out = np.full(k, np.nan)
    upper = np.full(k, np.inf)
    good = [j for j, s in enumerate(sols)
            if s.status.is_optimal and s.x is not None and s.y is not None]
    if good:
        X = polar_weights([sols[j].y for j in good], basis)
        U = np.array([sols[j].x for j in good])
        t, ok, up = _check_gauges(W, basis, V[good], X, U)
        idx = np.asarray(good)[ok]
        out[idx] = t[ok]
        upper[idx] = up[ok]
    for j, sol in enumerate(sols):
        if sol.status.is_unbounded and sol.x is not None:
            cert, _ = check_unresisted(W, basis, -sol.x, 0.0, CERT_TOL)
            if cert is not None and float(cert.wrench @ V[j]) < -CERT_TOL:
                out[j] = upper[j] = 0.0
    crossed = out > upper * (1.0 + 1e-6)  # weights better than the dual allows: a wrong answer
    out[crossed] = np.nan
    upper[crossed] = np.inf
    return out, upper


def _polar_backend(kind, solver, entries):
    """The backend of the polar programs: the user's, else DAQP for LPs it takes.

    DAQP (a dual active-set method on dense data, re-solved warm from the
    last active set) solves these d_w-variable LPs exactly and, warm, with
    less work than an interior-point method (benchmarks/README.md,
    metrics_speed); SOCPs, and LPs whose A (`entries` numbers) is beyond
    what DAQP takes dense, go to the default backend.
    """
    if solver is not None:
        return solver
    if kind is solvers.ProgramClass.LP and solvers.accepts("daqp", kind, entries):
        return "daqp"
    return solvers.default_backend(kind)


def _gauge_values(g, V):
    """t_j = 1/γ(v_j) for the rows of V, on one prepared solver; (t, backend, t_upper).

    Every vertex's polar program (`polar_program`, only q = −v_j changes)
    is solved first, on a solver shared with the grasps of the same
    structure, and all answers are checked together (`_polar_answers`).
    A vertex whose answer fails is re-solved with the first backend's
    default settings, then on the gauge program itself by the backends of
    `closure.solving.backend_order`, the infeasible case settled by its Farkas certificate
    (`_gauge_answer`). The rows are scaled to ‖v‖∞ = 1 for the solves.
    """
    size = np.abs(V).max(axis=1)
    t, first, upper = _unit_gauge_values(g, V / size[:, None])
    return t / size, first, upper / size


def _unit_gauge_values(g, V):
    """`_gauge_values` for rows of V with ‖v‖∞ = 1 (t(αv) = t(v)/α scales the rest).

    Unit rows keep the checks' tolerances, 1e-6·(1 + ‖v‖∞), relative to the
    wrench, which a solver's absolute stopping rules would not meet on tiny
    task wrenches.
    """
    basis, W = g.basis(g.cone)
    d_w = W.shape[0]
    kind = solvers.ProgramClass.LP if basis.is_polyhedral else solvers.ProgramClass.SOCP
    first = _polar_backend(kind, g.solver, W.size)
    key = (first, polar_structure(W, basis))
    try:
        prepared, fresh = take(POLAR_POOL, key, lambda: polar_program(W, basis), first, {})
        sols = (prepared.solve_many(q=-V) if fresh
                else prepared.solve_many(q=-V, A=polar_values(W, basis)))
        POLAR_POOL.give(key, prepared)
        out, upper = _polar_answers(W, basis, V, sols)
    except solvers.SolverError:
        out, upper = np.full(V.shape[0], np.nan), np.full(V.shape[0], np.inf)
    missing = np.flatnonzero(np.isnan(out))
    if missing.size:
        polar = polar_program(W, basis)
        program = gauge_program(W, basis)
        order = [name for name in backend_order(program.kind, g.solver)
                 if program.kind in solvers.get_backend(name).classes]
        for j in missing:
            v = V[j]
            try:
                sol = solvers.solve(polar.with_data(q=-v), first)
                t, up = _polar_answers(W, basis, v[None, :], [sol])
                value, upper[j] = float(t[0]), float(up[0])
            except solvers.SolverError:
                value = np.nan
            if np.isnan(value):
                b = program.b.copy()
                b[:d_w] = v
                found, _ = solve_in_order(
                    program.with_data(b=b), tuple(order), {},
                    lambda sol, v=v: (_gauge_answer(W, basis, v, sol), "fails its check"))
                value = np.nan if found is None else found
                upper[j] = value if value == 0.0 else np.inf
            if np.isnan(value):
                raise CertificateError(f"no backend of {[first] + order} gave a checkable "
                                       f"answer for task wrench {j}")
            out[j] = value
    return out, first, upper


def min_force_for(contacts: ContactSet, wrench: ArrayLike, cone: str | int = "exact",
                  center: ArrayLike | None = None, scale: float | None = None,
                  solver: str | None = None) -> Score:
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
    cone, center, scale, solver : optional
        As for `closure.equilibrium`.

    Notes
    -----
    docs/conventions.md, "Equilibrium" and "Quality metrics".
    """
    g = MetricContext(contacts, cone, center, scale, solver)
    return min_force_for_of(g, wrench)


def min_force_for_of(g: MetricContext, wrench: ArrayLike) -> Score:
    """`min_force_for` of a `MetricContext` (its cone, reference and solver)."""
    res = equilibrium(g.contacts, wrench, g.cone, objective="max_normal", solver=g.solver,
                      center=g.center, scale=g.scale)
    if not res.feasible:
        return g.score(np.inf, "min_force_for", feasible=False, certificate=res.certificate,
                       backend=res.backend)
    return g.score(res.max_normal, "min_force_for", feasible=True, forces=res.forces,
                   backend=res.backend)
