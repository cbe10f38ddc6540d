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

import numpy as np
from numpy.typing import ArrayLike

import solvers

from .certificates import Certificate, check_balance, check_internal_force, check_unresisted
from .cones import ConeBasis, check_cone
from .contacts import ContactSet
from .errors import CertificateError
from .grasp_arrays import GraspArrays
from .programs import (
    equilibrium_program,
    margin_program,
    margin_structure,
    margin_values,
    separating_program,
)
from .programs.equilibrium import OBJECTIVES
from .rank import wrench_rank
from .results import ClosureResult, EquilibriumResult
from .solving import (
    FAST_SETTINGS,
    MARGIN_POOL,
    REUSE_MAX_COLUMNS,
    backend_order,
    check_solver,
    options_key,
    solve_in_order,
    take,
)
from .tolerances import CERT_TOL, MARGIN_CHECK
from .validation import real_array, real_number
from .wrenches import grasp_arrays


def setup(contacts: ContactSet, cone: str | int, center: ArrayLike | None = None,
          scale: float | None = None) -> tuple[str | int, GraspArrays]:
    """(cone, `GraspArrays`) of a grasp: the cone checked, the arrays of `grasp_arrays`.

    The one entry of every rigid-body question: a ValueError for contacts
    that are not a `ContactSet`, a bad cone, center or scale.
    """
    if not isinstance(contacts, ContactSet):
        raise ValueError(f"contacts must be a ContactSet, got {type(contacts).__name__}")
    cone = check_cone(cone)
    return cone, grasp_arrays(contacts, cone, center, scale)


def check_tol(tol: float) -> float:
    """The margin threshold as a float; ValueError unless a finite number >= 0."""
    return real_number(tol, "tol", 0.0)


def solver_options(options: dict) -> dict:
    """The options of a closure call as the solver gets them: ``solver_tol`` is its ``tol``.

    (``tol`` of `force_closure` is the margin threshold, so the solver's own
    tolerance travels as ``solver_tol``.)
    """
    if "solver_tol" not in options:
        return options
    if options["solver_tol"] is not None:
        real_number(options["solver_tol"], "solver_tol", 0.0)
    out = dict(options)
    out["tol"] = out.pop("solver_tol")
    return out


def contact_forces(contacts: ContactSet, basis: ConeBasis, weights: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Per-contact forces (k, d) and torsional moments (k,) from basis weights.

    fᵢ = Σ_j x_j f_j and τᵢ = Σ_j x_j τ_j over the columns j of contact i.
    """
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


def force_closure(contacts: ContactSet, cone: str | int = "exact", solver: str | None = None,
                  tol: float = 1e-7, center: ArrayLike | None = None,
                  scale: float | None = None, **options: object) -> ClosureResult:
    """Decide force closure of a grasp (Murray, Li and Sastry, Prop. 5.2).

    Solves the margin program (`closure.programs.margin_program`;
    docs/conventions.md, "Force closure"): maximise s subject to W x = 0,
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
    tol = check_tol(tol)
    check_solver(solver, solver_options(options))
    cone, g = setup(contacts, cone, center, scale)
    return closure_of_matrix(contacts, g.basis, g.W, g.center, g.scale, cone, solver, tol, options,
                             g.gram)


def closure_of_matrix(contacts: ContactSet, basis: ConeBasis, W: np.ndarray, c: np.ndarray,
                      rho: float, cone: str | int, solver: str | None, tol: float,
                      options: dict, gram: tuple[float, float] | None = None) -> ClosureResult:
    """Force closure from a cone basis and its (d_w, N) matrix of (generalized) wrenches.

    The decision, program and certificates of `force_closure`, for any W
    whose columns are the basis's generators (a rigid body's wrenches, a
    chain's generalized forces). ``gram``, when given, is (λ_min, λ_max) of
    W Wᵀ already computed for this W.
    """
    d_w, N = W.shape
    rank, sigma_min, rank_tol = wrench_rank(W, gram)
    common = dict(rank=rank, wrench_dim=d_w, cone=cone, center=c, scale=rho, tol=tol)
    if rank < d_w:
        u = np.linalg.svd(W)[0][:, -1] if N else np.eye(d_w)[0]
        cert, why = check_unresisted(W, basis, u, 0.0, CERT_TOL)
        if cert is None:  # pragma: no cover - a left null vector always passes
            raise CertificateError(f"rank-deficient grasp but its null direction fails: {why}")
        return ClosureResult(False, float("nan"), None, None, cert, None, backend="rank", **common)
    if basis.is_polyhedral and N == d_w + 1:
        return _nullspace_closure(contacts, basis, W, sigma_min, rank_tol, common)
    options = solver_options(options)
    kind = solvers.ProgramClass.LP if basis.is_polyhedral else solvers.ProgramClass.SOCP
    order = backend_order(kind, solver)
    reasons = []
    try:
        sol = _pooled_margin(W, basis, order[0], options)
    except solvers.SolverError as exc:
        sol, reasons = None, [f"{order[0]} (reused solver): {exc}"]
    if sol is not None:
        result, why = _interpret_margin(contacts, basis, W, sol, sigma_min, rank_tol, common,
                                        options)
        if result is not None:
            return result
        reasons.append(f"{order[0]} (reused solver): {why}")
    result, failed = solve_in_order(
        margin_program(W, basis), order, options,
        lambda sol: _interpret_margin(contacts, basis, W, sol, sigma_min, rank_tol, common,
                                      options))
    if result is not None:
        return result
    reasons += failed
    raise CertificateError("no backend gave a checkable force-closure answer: "
                           + "; ".join(reasons))


def _pooled_margin(W, basis, name, options):
    """The margin program solved by a pooled solver of its structure, or None.

    Grasps with the same `margin_structure` (same dimension, cone models
    and contact count) share one prepared solver per thread
    (`closure.solving.MARGIN_POOL`), given only the new nonzeros of A, which
    saves the backend's setup and symbolic factorisation. None when `name`
    has no `FAST_SETTINGS`, the program is large, or the options cannot be
    part of a key.
    """
    if name not in FAST_SETTINGS or W.shape[1] > REUSE_MAX_COLUMNS:
        return None
    given = options_key(options)
    if given is None:
        return None
    structure = margin_structure(W, basis)
    key = (name, structure, given)
    prepared, fresh = take(MARGIN_POOL, key, lambda: margin_program(W, basis), name, options)
    sol = prepared.solve() if fresh else prepared.solve(A=margin_values(W, basis, structure))
    MARGIN_POOL.give(key, prepared)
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


def form_closure(contacts: ContactSet, solver: str | None = None, tol: float = 1e-7,
                 center: ArrayLike | None = None, scale: float | None = None,
                 **options: object) -> ClosureResult:
    """First-order form closure: frictionless force closure on the same points and normals.

    The friction and model of `contacts` are ignored (Mason: frictionless
    force closure ≡ first-order form closure), so every cone is R₊ and the
    margin program an LP; docs/conventions.md, "Force closure". Arguments
    and result as for `force_closure`.
    """
    if not isinstance(contacts, ContactSet):
        raise ValueError(f"contacts must be a ContactSet, got {type(contacts).__name__}")
    return force_closure(contacts.frictionless(), cone="exact", solver=solver, tol=tol,
                         center=center, scale=scale, **options)


def equilibrium(contacts: ContactSet, wrench: ArrayLike, cone: str | int = "exact",
                objective: str = "feasible", solver: str | None = None,
                center: ArrayLike | None = None, scale: float | None = None,
                **options: object) -> EquilibriumResult:
    """Contact forces in the cones that balance an external wrench.

    Finds fᵢ ∈ Kᵢ with Σ wrench(fᵢ) + w_ext = 0, and among them, by
    `objective`: any ("feasible", LP/SOCP), the one minimising the largest
    normal force ("max_normal", LP/SOCP) or Σ‖fᵢ‖² ("sum_squares", QP or QP
    with SOC constraints); docs/conventions.md, "Equilibrium". A backend whose
    forces fail the numpy check hands over to the next of
    `closure.solving.backend_order`.

    Parameters
    ----------
    contacts : ContactSet
    wrench : (d_w,) array
        External wrench (force, torque about `center`) in physical units:
        (fx, fy, τz) in the plane, (f, τ) in space. Gravity m·g acting at
        the centre of mass is (m g, 0) with center = the centre of mass.
    center : array, optional
        Point the torque of `wrench` is taken about (default: the contacts'
        own center, else the mean of the contact points; docs/conventions.md,
        "Wrenches"). The torque scale ρ does not change the forces.
    cone, solver, scale, **options
        As for `force_closure`.
    objective : "feasible", "max_normal" or "sum_squares"
        Which balancing forces to return (see above).

    Returns
    -------
    EquilibriumResult
        Forces re-checked in numpy, or, when no forces exist, a certificate
        u (Wᵢᵀu ∈ Kᵢ*, uᵀw > 0).
    """
    if not isinstance(objective, str) or objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
    check_solver(solver, options)
    cone, g = setup(contacts, cone, center, scale)
    basis, W, c, rho = g.basis, g.W, g.center, g.scale
    d_w, N = W.shape
    w = real_array(wrench, "wrench", f"an array of shape ({d_w},)")
    if w.shape != (d_w,) or not np.isfinite(w).all():
        raise ValueError(f"wrench must be a finite array of shape ({d_w},), got {np.shape(wrench)}")
    w_scaled = w.copy()
    w_scaled[contacts.dim:] /= rho
    size = load_scale(w_scaled)
    w_unit = w_scaled / size
    program = equilibrium_program(W, basis, w_unit, objective, len(contacts))
    result, reasons = solve_in_order(
        program, backend_order(program.kind, solver), options,
        lambda sol: _interpret_equilibrium(contacts, basis, W, w_unit, sol, objective,
                                           (cone, c, rho), size))
    if result is not None:
        return result
    raise CertificateError("no backend gave a checkable equilibrium answer: "
                           + "; ".join(reasons))


def physical_direction(cert: Certificate, dim: int, rho: float) -> Certificate:
    """The certificate direction in the units of the user's load (torque not scaled).

    A scaled wrench is D w with D = diag(1, 1/ρ) on the torque rows, so
    ûᵀ(D w) = (D û)ᵀ w: the physical direction is D û, renormalised
    (docs/conventions.md, "Certificates").
    """
    u = cert.wrench.copy()
    u[dim:] /= rho
    u /= np.linalg.norm(u)
    return Certificate(cert.kind, None, u, cert.residual, cert.slack, cert.sigma_min)


def load_scale(load: np.ndarray) -> float:
    """‖w‖∞ of a (scaled) load, the factor equilibrium divides it by for the solve; 1 for 0.

    Equilibrium is homogeneous: forces x balance w exactly when αx balance αw
    (α > 0), so the solve and its checks run on the unit load w/‖w‖∞, whose
    tolerances are then relative to the load, and the forces are scaled back.
    """
    size = float(np.abs(load).max(initial=0.0))
    return size if size > 0.0 else 1.0


def _interpret_equilibrium(contacts, basis, W, w, sol, objective, conventions, size):
    cone, c, rho = conventions
    d_w, N = W.shape
    if sol.status.is_optimal and sol.x is not None:
        x = sol.x[:N]
        residual, _, why = check_balance(W, basis, x, w)
        if why:
            return None, why
        forces, torsion = contact_forces(contacts, basis, x * size)
        normal = np.einsum("ij,ij->i", forces, contacts.normals)
        return EquilibriumResult(True, forces, torsion, float(normal.max(initial=0.0)), objective,
                                 residual * size, None, sol, cone, c, rho, sol.backend,
                                 size), ""
    if sol.status.is_infeasible and sol.y is not None:
        u = sol.y[:d_w]
        norm = np.linalg.norm(u)
        if norm > 0 and float(u @ w) / norm > 1e-9:
            cert, why = check_unresisted(W, basis, u, 0.0, CERT_TOL)
            if cert is not None:
                cert = physical_direction(cert, contacts.dim, rho)
                return EquilibriumResult(False, None, None, float("nan"), objective, float("nan"),
                                         cert, sol, cone, c, rho, sol.backend, size), ""
            return None, f"infeasible but the certificate fails: {why}"
        return None, "infeasible but the certificate has no positive load component"
    return None, f"solver status {sol.status}"


__all__ = ["force_closure", "form_closure", "equilibrium", "closure_of_matrix", "contact_forces",
           "setup", "check_tol", "physical_direction", "load_scale", "solver_options",
           "CertificateError"]
