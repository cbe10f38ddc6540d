"""Force closure, first-order form closure and equilibrium.

Each answer comes from a convex program on the `solvers` layer (or, for a
polyhedral basis of exactly d_w + 1 generators, from the null space of the
wrench matrix) and carries a certificate re-checked in numpy
(`closure.certificates`) before it is returned. A backend whose answer fails
the check is replaced by another; when none passes, `CertificateError` says
why. A closed answer's margin s must also be backed by its internal force:
s may exceed the smallest interior slack of that force (with unit normal
total) by at most `MARGIN_CHECK`·(1 + |s|).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy.linalg.lapack import dgesdd as _gesdd
from scipy.linalg.lapack import dsyev as _syev

import solvers

from .certificates import Certificate, check_internal_force, check_unresisted, cone_slacks
from . import kernels
from .cones import check_cone, cone_basis, hard_basis_of
from .contacts import ContactSet
from .programs import (equilibrium_program, margin_program, margin_structure, margin_values,
                       separating_program)
from .results import ClosureResult, EquilibriumResult
from .wrenches import basis_wrenches, reference

#: relative threshold on singular values below which W is rank deficient
RANK_TOL = 1e-9
#: allowed dual-cone violation of a unit unresisted-wrench direction
CERT_TOL = 1e-6
#: a margin s may exceed the smallest interior slack of its own internal force
#: (unit normal total), the margin that force reaches, by at most this × (1 + |s|):
#: honest answers stay below 2e-5 (OSQP; Clarabel 1e-8, simplex 1e-16)
MARGIN_CHECK = 1e-4


class CertificateError(RuntimeError):
    """No backend produced an answer whose certificate passes the numpy check."""


def _setup(contacts, cone, center, scale):
    """(cone, basis, W, c, ρ) of a grasp."""
    return _setup_with_values(contacts, cone, center, scale)[:5]


def _setup_with_values(contacts, cone, center, scale):
    """`_setup`, then (margin nonzeros, λ_min, λ_max of W Wᵀ) or None.

    All-hard spatial grasps go through the compiled `kernels.hard_grasp_of`
    (when numba is there and the path is on), which gives the last three as
    well; every other grasp through numpy.
    """
    if not isinstance(contacts, ContactSet):
        raise ValueError(f"contacts must be a ContactSet, got {type(contacts).__name__}")
    cone = check_cone(cone)
    if contacts.all_hard and kernels.enabled():
        given = (None, None)
        if (center is not None or scale is not None or contacts.center is not None
                or contacts.scale is not None):
            given = reference(contacts, center, scale)
        out = kernels.hard_grasp_of(contacts, 0 if cone == "exact" else cone, *given)
        if out is not None:
            c, rho, columns, W, values, low, high = out
            return cone, hard_basis_of(columns, len(contacts), cone), W, c, rho, (values, low, high)
    c, rho = reference(contacts, center, scale)
    basis = cone_basis(contacts, cone)
    W = basis_wrenches(contacts, basis, c, rho)
    return cone, basis, W, c, rho, None


def _check_tol(tol):
    tol = float(tol)
    if not math.isfinite(tol) or tol < 0:
        raise ValueError(f"tol must be a finite number >= 0, got {tol!r}")
    return tol


def contact_forces(contacts, basis, weights):
    """Per-contact forces (k, d) and torsional moments (k,) from basis weights."""
    k, d = len(contacts), contacts.dim
    r = basis.block
    if r:
        return (weights.reshape(k, 1, r) @ basis.forces.reshape(k, r, d)).reshape(k, d), np.zeros(k)
    weighted = weights[:, None] * basis.forces
    r = basis.size // k if k else 0
    if (r and basis.size == r * k and not basis.moments.any()
            and (basis.owner.reshape(k, r) == np.arange(k)[:, None]).all()):
        return weighted.reshape(k, r, d).sum(axis=1), np.zeros(k)
    forces = np.stack([np.bincount(basis.owner, weighted[:, i], minlength=k) for i in range(d)],
                      axis=1)
    torsion = np.bincount(basis.owner, weights * basis.moments, minlength=k)
    return forces, torsion


def _singular_values(W):
    """Singular values of W, descending (LAPACK's gesdd without numpy's wrapper)."""
    A = W if W.flags.f_contiguous else W.T
    _, sigma, _, info = _gesdd(A, compute_uv=0)
    return sigma if info == 0 else np.linalg.svd(W, compute_uv=False)


#: λ_min(W Wᵀ) / λ_max above which the Gram matrix decides full rank
GRAM_SCREEN = 1e-6


def _rank(W):
    """(rank, σ_min, rank tolerance) of W, σ_min the d_w-th singular value.

    Well-conditioned W (λ_min(W Wᵀ) > 1e-6 λ_max, i.e. σ_min > 1e-3 σ_max)
    are decided from the eigenvalues of the d_w × d_w Gram matrix: their
    error is O(N ε λ_max), so σ_min = √λ_min is then accurate to ~1e-8
    relative. Every other W gets a full SVD.
    """
    d_w, N = W.shape
    if N >= d_w:
        lam, _, info = _syev(W @ W.T, compute_v=0)
        if info == 0:
            screened = _gram_rank(lam[0], lam[-1], d_w)
            if screened is not None:
                return screened
    sigma = _singular_values(W) if N else np.zeros(0)
    if sigma.size < d_w:
        sigma = np.concatenate([sigma, np.zeros(d_w - sigma.size)])
    top = sigma[0] if sigma.size else 0.0
    rank = int((sigma > RANK_TOL * max(1.0, top)).sum())
    return rank, float(sigma[d_w - 1]), RANK_TOL * max(1.0, top)


def _gram_rank(low, high, d_w):
    """`_rank` from the extreme eigenvalues of W Wᵀ when they decide it, else None."""
    if low > GRAM_SCREEN * high > 0:
        return d_w, math.sqrt(low), RANK_TOL * max(1.0, math.sqrt(high))
    return None


@lru_cache(maxsize=256)
def _backend_order(kind, solver):
    """The requested (or default) backend, then up to two direct ones to retry with."""
    first = solver if solver is not None else solvers.default_backend(kind)
    order = [first]
    for name in solvers.registry.DEFAULT_ORDER[kind]:
        if len(order) >= 3:
            break
        if name == first or name not in solvers.registry.DIRECT_BACKENDS:
            continue
        try:
            if kind in solvers.get_backend(name).classes:
                order.append(name)
        except solvers.SolverError:
            continue
    return tuple(order)


def force_closure(contacts, cone="exact", solver=None, tol=1e-7, center=None, scale=None,
                  **options) -> ClosureResult:
    """Decide force closure of a grasp (Murray, Li and Sastry, Prop. 5.2).

    Solves DESIGN.md's margin program: maximise s subject to W x = 0,
    Σ normal forces = 1, x − s·e ∈ K; closed ⇔ s* > tol and rank W = d_w.
    Exact 3D friction cones make it an SOCP, polyhedral cones (cone=m) and
    frictionless contacts an LP; in the plane the cone is always the exact
    pair of edges n ± μt.

    Parameters
    ----------
    contacts : ContactSet
    cone : "exact" or int m ≥ 3
    solver : str, optional
        A backend name (`solvers.available_backends()`); None picks the default.
    tol : float
        Margin threshold.
    center, scale : optional
        Torque reference point and scale (see `closure.wrenches`); the
        answer does not depend on them.
    **options
        Passed to the solver (``tol`` there is named ``solver_tol``).

    Returns
    -------
    ClosureResult
        With a re-checked certificate. A grasp with rank W < d_w, or with a
        polyhedral basis of exactly d_w + 1 generators, is decided from the
        SVD / null space of W without a solver (backend "rank"/"nullspace").
    """
    tol = _check_tol(tol)
    if solver is not None:
        solvers.get_backend(solver)
    cone, basis, W, c, rho, known = _setup_with_values(contacts, cone, center, scale)
    return closure_of_matrix(contacts, basis, W, c, rho, cone, solver, tol, options, known)


def closure_of_matrix(contacts, basis, W, c, rho, cone, solver, tol, options, known=None):
    """Force closure from a cone basis and its (d_w, N) matrix of (generalized) wrenches.

    The decision, program and certificates of `force_closure`, for any W
    whose columns are the basis's generators (a rigid body's wrenches, a
    chain's generalized forces). `known`, when given, is (margin program
    nonzeros, λ_min, λ_max of W Wᵀ) already computed for this W.
    """
    d_w, N = W.shape
    values = None
    ranked = None
    if known is not None:
        values, low, high = known
        if N >= d_w:
            ranked = _gram_rank(low, high, d_w)
    rank, sigma_min, rank_tol = ranked or _rank(W)
    common = dict(rank=rank, wrench_dim=d_w, cone=cone, center=c, scale=rho, tol=tol)
    if rank < d_w:
        u = np.linalg.svd(W)[0][:, -1] if N else np.eye(d_w)[0]
        cert, why = check_unresisted(W, basis, u, 0.0, CERT_TOL)
        if cert is None:  # pragma: no cover - a left null vector always passes
            raise CertificateError(f"rank-deficient grasp but its null direction fails: {why}")
        return ClosureResult(False, float("nan"), None, None, cert, None, backend="rank", **common)
    if basis.is_polyhedral and N == d_w + 1:
        return _nullspace_closure(contacts, basis, W, sigma_min, rank_tol, common)
    if "solver_tol" in options:
        options["tol"] = options.pop("solver_tol")
    kind = solvers.ProgramClass.LP if basis.is_polyhedral else solvers.ProgramClass.SOCP
    order = _backend_order(kind, solver)
    reasons = []
    try:
        sol = _pooled_margin(W, basis, order[0], options, values)
    except solvers.SolverError as exc:
        sol, reasons = None, [f"{order[0]} (reused solver): {exc}"]
    if sol is not None:
        result, why = _interpret_margin(contacts, basis, W, sol, sigma_min, rank_tol, common,
                                        options)
        if result is not None:
            return result
        reasons.append(f"{order[0]} (reused solver): {why}")
    program = margin_program(W, basis)
    for name in order:
        sol = solvers.solve(program, name, **options)
        result, why = _interpret_margin(contacts, basis, W, sol, sigma_min, rank_tol, common,
                                        options)
        if result is not None:
            return result
        reasons.append(f"{name}: {why}")
    raise CertificateError("no backend gave a checkable force-closure answer: " + "; ".join(reasons))


#: Settings of the pooled solvers, per backend. The margin program's columns
#: are normalised (unit normal forces, torques over ρ), so equilibration is
#: off, which also makes a reused solver's answer the same, to the last bit,
#: as a fresh one's with these settings whatever grasp it was made for;
#: presolve is off so that Clarabel accepts data updates; iterative
#: refinement is off, which costs no accuracy on these programs (measured on
#: 6000 random grasps against a solve at 1e-11) and detects infeasibility
#: more reliably. Tolerances are Clarabel's defaults (or the user's).
REUSE_SETTINGS = {"clarabel": {"presolve_enable": False, "equilibrate_enable": False,
                               "iterative_refinement_enable": False}}
#: larger margin programs get a fresh solver every time
REUSE_MAX_COLUMNS = 1000
_POOL = solvers.PreparedPool(size=16, per_key=2)


def _pooled_margin(W, basis, name, options, values=None):
    """The margin program solved by a pooled solver of its structure, or None.

    Grasps with the same `margin_structure` (same dimension, cone models
    and contact count) share one prepared solver per thread, given only
    the new nonzeros of A, which saves Clarabel's setup and symbolic
    factorisation. None when `name` has no `REUSE_SETTINGS`, the program
    is large, or the options cannot be part of a key.
    """
    settings = REUSE_SETTINGS.get(name)
    if settings is None or W.shape[1] > REUSE_MAX_COLUMNS:
        return None
    given = ()
    if options:
        try:
            given = tuple(sorted(options.items()))
            hash(given)
        except TypeError:
            return None
        settings = {**settings, **options}
    key = (name, margin_structure(W, basis), given)
    prepared = _POOL.take(key)
    if prepared is None:
        prepared = solvers.prepare(margin_program(W, basis), name, **settings)
        sol = prepared.solve()
    else:
        sol = prepared.solve(A=margin_values(W, basis) if values is None else values)
    _POOL.give(key, prepared)
    return sol


def _interpret_margin(contacts, basis, W, sol, sigma_min, rank_tol, common, options):
    d_w, N = W.shape
    tol = common["tol"]
    if sol.status.is_optimal and sol.x is not None:
        s = float(sol.x[N])
        if s > tol:
            cert, why = check_internal_force(W, basis, sol.x[:N], sigma_min, rank_tol)
            if cert is None:
                return None, f"margin {s:.3g} but certificate fails: {why}"
            if s - cert.slack > MARGIN_CHECK * (1.0 + abs(s)):
                return None, (f"margin {s:.6g} above the {cert.slack:.6g} its internal force "
                              f"reaches")
            forces, torsion = contact_forces(contacts, basis, cert.weights)
            return ClosureResult(True, s, forces, torsion, cert, sol, backend=sol.backend,
                                 **common), ""
        margin = s
    elif sol.status.is_infeasible:
        margin = -np.inf
    else:
        return None, f"solver status {sol.status}"
    u = sol.y[:d_w] if sol.y is not None else None
    cert, why = check_unresisted(W, basis, u, sigma_min, CERT_TOL)
    if cert is None and margin > 0:
        cert, why2 = _below_tol(W, basis, sol.x[:N], sigma_min, rank_tol)
        why = f"{why}; {why2}"
    if cert is None:
        cert, why2 = _separating_direction(W, basis, sigma_min, sol.backend, options, tol)
        if cert is None:
            return None, f"margin {margin:.3g} but no unresisted wrench: {why}; {why2}"
    return ClosureResult(False, margin, None, None, cert, sol, backend=sol.backend, **common), ""


def _below_tol(W, basis, weights, sigma_min, rank_tol):
    """The certificate of a margin in (0, tol]: not closed by the tolerance's choice.

    A grasp whose margin is positive but at most tol has no unresisted
    wrench; its evidence is the internal force itself, checked as for a
    closed grasp, under the kind "margin_below_tol".
    """
    cert, why = check_internal_force(W, basis, weights, sigma_min, rank_tol)
    if cert is None:
        return None, why
    return Certificate("margin_below_tol", cert.weights, None, cert.residual, cert.slack,
                       cert.sigma_min), ""


def _separating_direction(W, basis, sigma_min, backend, options, tol):
    program = separating_program(W, basis)
    try:
        sol = solvers.solve(program, backend if program.kind in
                            solvers.get_backend(backend).classes else None, **options)
    except solvers.SolverError as exc:
        return None, f"separating program failed: {exc}"
    if not sol.ok or sol.x is None:
        return None, f"separating program status {sol.status}"
    return check_unresisted(W, basis, sol.x, sigma_min, CERT_TOL)


def _nullspace_closure(contacts, basis, W, sigma_min, rank_tol, common):
    """d_w + 1 generators of full rank: one null vector v decides closure.

    Closed ⇔ v has one strict sign; then λ = v / Σv is the only internal
    force with unit normal total and the margin is min λ. Otherwise, with
    i = argmin λ, j = argmax λ, z = λⱼ eᵢ − λᵢ eⱼ is orthogonal to v, hence in
    the range of Wᵀ, and nonnegative when λᵢ ≤ 0: u solving Wᵀu = z is an
    unresisted direction. When 0 < λᵢ ≤ tol the grasp is closed with a
    margin below tol: reported not closed, with the internal force as a
    "margin_below_tol" certificate.
    """
    tol = common["tol"]
    v = np.linalg.svd(W)[2][-1]
    total = v.sum()
    lam = v / total if abs(total) > 1e-12 else v
    margin = float(lam.min()) if abs(total) > 1e-12 else -np.inf
    if margin > tol:
        cert, why = check_internal_force(W, basis, lam, sigma_min, rank_tol)
        if cert is None:
            raise CertificateError(f"null-space internal force fails its check: {why}")
        forces, torsion = contact_forces(contacts, basis, cert.weights)
        return ClosureResult(True, margin, forces, torsion, cert, None, backend="nullspace",
                             **common)
    i, j = int(np.argmin(lam)), int(np.argmax(lam))
    z = np.zeros_like(lam)
    z[i], z[j] = lam[j], -lam[i]
    u = np.linalg.lstsq(W.T, z, rcond=None)[0]
    cert, why = check_unresisted(W, basis, u, sigma_min, CERT_TOL)
    if cert is None and margin > 0:
        cert, why2 = _below_tol(W, basis, lam, sigma_min, rank_tol)
        why = f"{why}; {why2}"
    if cert is None:
        raise CertificateError(f"null-space certificate fails its check: {why}")
    return ClosureResult(False, margin, None, None, cert, None, backend="nullspace", **common)


def form_closure(contacts, solver=None, tol=1e-7, center=None, scale=None, **options):
    """First-order form closure: frictionless force closure on the same points and normals.

    The friction and model of `contacts` are ignored (Mason: frictionless
    force closure ≡ first-order form closure).
    """
    if not isinstance(contacts, ContactSet):
        raise ValueError(f"contacts must be a ContactSet, got {type(contacts).__name__}")
    return force_closure(contacts.frictionless(), cone="exact", solver=solver, tol=tol,
                         center=center, scale=scale, **options)


_OBJECTIVES = ("feasible", "max_normal", "sum_squares")


def equilibrium(contacts, wrench, cone="exact", objective="feasible", solver=None, center=None,
                scale=None, **options) -> EquilibriumResult:
    """Contact forces in the cones that balance an external wrench.

    Finds fᵢ ∈ Kᵢ with Σ wrench(fᵢ) + w_ext = 0, and among them, by
    `objective`: any ("feasible", LP/SOCP), the one minimising the largest
    normal force ("max_normal", LP/SOCP) or Σ‖fᵢ‖² ("sum_squares", QP or QP
    with SOC constraints).

    Parameters
    ----------
    wrench : (d_w,) array
        External wrench (force, torque about `center`) in physical units:
        (fx, fy, τz) in the plane, (f, τ) in space. Gravity m·g acting at
        the centre of mass is (m g, 0) with center = the centre of mass.
    center : array, optional
        Point the torque of `wrench` is taken about (default: the mean of
        the contact points). The torque scale ρ does not change the forces.

    Returns
    -------
    EquilibriumResult
        Forces re-checked in numpy, or, when no forces exist, a certificate
        u (Wᵢᵀu ∈ Kᵢ*, uᵀw > 0).
    """
    if objective not in _OBJECTIVES:
        raise ValueError(f"objective must be one of {_OBJECTIVES}, got {objective!r}")
    cone, basis, W, c, rho = _setup(contacts, cone, center, scale)
    d_w, N = W.shape
    w = np.asarray(wrench, dtype=float)
    if w.shape != (d_w,) or not np.isfinite(w).all():
        raise ValueError(f"wrench must be a finite array of shape ({d_w},), got {np.shape(wrench)}")
    w_scaled = w.copy()
    w_scaled[contacts.dim:] /= rho
    program = equilibrium_program(W, basis, w_scaled, objective, len(contacts))
    reasons = []
    for name in _backend_order(program.kind, solver):
        sol = solvers.solve(program, name, **options)
        result, why = _interpret_equilibrium(contacts, basis, W, w_scaled, sol, objective,
                                             (cone, c, rho))
        if result is not None:
            return result
        reasons.append(f"{name}: {why}")
    raise CertificateError("no backend gave a checkable equilibrium answer: " + "; ".join(reasons))


def _physical(cert, dim, rho):
    """The certificate direction in the units of the user's load (torque not scaled).

    A scaled wrench is D w with D = diag(1, 1/ρ) on the torque rows, so
    ûᵀ(D w) = (D û)ᵀ w: the physical direction is D û, renormalised.
    """
    u = cert.wrench.copy()
    u[dim:] /= rho
    u /= np.linalg.norm(u)
    return Certificate(cert.kind, None, u, cert.residual, cert.slack, cert.sigma_min)


def _interpret_equilibrium(contacts, basis, W, w, sol, objective, conventions):
    cone, c, rho = conventions
    d_w, N = W.shape
    scale = 1.0 + float(np.abs(w).max(initial=0.0))
    if sol.status.is_optimal and sol.x is not None:
        x = sol.x[:N]
        residual = float(np.linalg.norm(W @ x + w))
        slack = float(cone_slacks(x, basis).min(initial=0.0))
        if residual > 1e-6 * scale or slack < -1e-7 * scale:
            return None, f"forces fail the check (residual={residual:.2e}, cone slack={slack:.2e})"
        forces, torsion = contact_forces(contacts, basis, x)
        normal = np.einsum("ij,ij->i", forces, contacts.normals)
        return EquilibriumResult(True, forces, torsion, float(normal.max(initial=0.0)), objective,
                                 residual, None, sol, cone, c, rho, sol.backend), ""
    if sol.status.is_infeasible and sol.y is not None:
        u = sol.y[:d_w]
        norm = np.linalg.norm(u)
        if norm > 0 and float(u @ w) / norm > 1e-9:
            cert, why = check_unresisted(W, basis, u, 0.0, CERT_TOL)
            if cert is not None:
                cert = _physical(cert, contacts.dim, rho)
                return EquilibriumResult(False, None, None, float("nan"), objective, float("nan"),
                                         cert, sol, cone, c, rho, sol.backend), ""
            return None, f"infeasible but the certificate fails: {why}"
        return None, "infeasible but the certificate has no positive load component"
    return None, f"solver status {sol.status}"


__all__ = ["force_closure", "form_closure", "equilibrium", "CertificateError", "contact_forces",
           "closure_of_matrix",
           "Certificate"]
