"""Planar serial chains of rigid bodies joined by revolute joints.

n bodies, body 0 the base; joint k (hinge point J_k) joins bodies k and
k + 1. Generalized coordinates: the base pose (x, y, θ) about the reference
point c, then the n − 1 joint angles, so generalized forces live in
R^(n+2). A force f at p on body b has the generalized force

    (f, (p − c) × f / ρ, (p − J_0) × f / ρ, …, (p − J_(b−1)) × f / ρ, 0, …, 0)

(Jᵀf, J the Jacobian of p; the joint rows are the joint torques, divided by
the torque scale ρ like the base torque). Passive joints carry no torque, so
equilibrium holds with equality in every row (Harada, Kaneko and Tsuji's
"vector of generalized forces"; docs/conventions.md, "Planar chains"). Force
closure of a chain: the generalized forces of the contact cones positively
span R^(n+2); with frictionless contacts that needs at least n + 3 contacts.

Actuated joints with unbounded torque remove their row (the actuator takes
any torque there); actuated joints with finite `torque_limits` do not change
force closure — a closed convex cone K plus a bounded set B is R^d only if
K = R^d — so closure treats them as passive, and their limits bound the
torques in `chain_equilibrium`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .analysis import check_tol, closure_of_matrix, contact_forces, load_scale, solver_options
from .certificates import Certificate, check_balance, check_unresisted
from .cones import ConeBasis, check_cone, cone_basis
from .contacts import ContactSet, check_reference, concatenate
from .errors import CertificateError
from .programs import OBJECTIVES, actuator_columns, chain_equilibrium_program
from .results import ClosureResult, EquilibriumResult
from .shapes.base import Shape
from .shapes.distance import distance_to, within
from .solving import backend_order, check_solver, solve_in_order
from .tolerances import CERT_TOL, MIN_SCALE, SLACK_TOL
from .validation import real_array, real_number

if TYPE_CHECKING:
    from .shapes import Shape
    from .synthesis import Synthesis


def body_indices(body: ArrayLike, k: int, n: int) -> np.ndarray:
    """The body index of each of k contacts on a chain of n bodies, as an int array.

    ``body`` is one integer for all contacts or k integers in [0, n).
    """
    body = np.asarray(body)
    if body.ndim == 0 and np.issubdtype(body.dtype, np.integer):
        body = np.full(k, int(body))
    if body.shape != (k,) or (body.size and not np.issubdtype(body.dtype, np.integer)):
        raise ValueError(f"body must be an integer or an array of {k} body indices")
    if body.size and (body.min() < 0 or body.max() >= n):
        raise ValueError(f"body indices must lie in [0, {n}) for a chain of {n} bodies, "
                         f"got {body.min()}..{body.max()}")
    return body.astype(int)


class Chain:
    """A planar serial chain (see the module docstring).

    Parameters
    ----------
    joints : (n − 1, 2) array
        Hinge points; joint k joins body k and body k + 1 (body 0 is the base).
    bodies : list of n shapes, optional
        Each body's shape (`closure.shapes` polygon, disc, ellipse, box or point
        cloud) in the world frame at this placement; needed for
        `sample_boundary` and for checking that each joint lies on or between
        its two bodies.
    center, scale : optional
        Base reference point c and torque scale ρ (default: the mean of the
        bodies' centroids, or of the joints without bodies, and the largest
        of the joints' distances from c and of ‖centroid_b − c‖ + size_b; 1
        when that is 0).
    actuated : (n − 1,) bool array, optional
        Joints that may carry torque.
    torque_limits : float or (n − 1,) array, optional
        Bounds |τ_k| ≤ T_k of the actuated joints (inf: unbounded).

    Attributes
    ----------
    joints : (n − 1, 2) array
    n_bodies : int
        n.
    bodies : list of shapes or None
    actuated : (n − 1,) bool array
    torque_limits : (n − 1,) array
    center : (2,) array, scale : float
        The reference c and ρ of every generalized force of the chain.

    Notes
    -----
    docs/conventions.md, "Planar chains".
    """

    def __init__(self, joints: ArrayLike, bodies: Sequence[Shape] | None = None,
                 center: ArrayLike | None = None, scale: float | None = None,
                 actuated: ArrayLike | None = None,
                 torque_limits: ArrayLike | None = None) -> None:
        try:
            J = np.array(joints, dtype=float)
        except (TypeError, ValueError):
            raise ValueError("joints must be an (n - 1, 2) array of hinge points") from None
        if J.ndim == 1 and J.size == 2:
            J = J[None, :]
        if J.ndim != 2 or J.shape[1] != 2 or J.shape[0] < 1:
            raise ValueError("joints must be an (n - 1, 2) array with n >= 2 bodies "
                             f"(at least one hinge point), got shape {J.shape}")
        if not np.isfinite(J).all():
            raise ValueError("joints must be finite (no NaN or inf)")
        self.joints = J
        self.n_bodies = J.shape[0] + 1
        m = J.shape[0]
        try:
            act = np.zeros(m, dtype=bool) if actuated is None else np.asarray(actuated)
        except ValueError:
            raise ValueError(f"actuated must be a boolean array of length {m}") from None
        if act.shape != (m,) or act.dtype != bool:
            raise ValueError(f"actuated must be a boolean array of length {m}, got "
                             f"{act.dtype} of shape {act.shape}")
        limits = np.full(m, np.inf)
        if torque_limits is not None:
            try:
                raw = np.asarray(torque_limits)
            except ValueError:
                raise ValueError(f"torque_limits must be a number or {m} numbers >= 0") from None
            if raw.dtype.kind not in "iuf":
                raise ValueError(f"torque_limits must be a number or {m} numbers >= 0, got "
                                 f"dtype {raw.dtype}")
            limits = np.full(m, float(raw)) if raw.ndim == 0 else raw.astype(float)
            if limits.shape != (m,) or np.isnan(limits).any() or (limits < 0).any():
                raise ValueError(f"torque_limits must be a number or {m} numbers >= 0")
            if not act.any():
                raise ValueError("torque_limits needs an actuated joint (actuated=...): "
                                 "passive joints carry no torque")
            if raw.ndim and np.isfinite(limits[~act]).any():
                raise ValueError("torque_limits: a finite limit on a passive joint "
                                 f"({int(np.flatnonzero(~act & np.isfinite(limits))[0])}) "
                                 "means nothing; give inf there or actuate the joint")
        self.actuated, self.torque_limits = act, limits
        self.bodies = None
        if bodies is not None:
            bodies = list(bodies)
            if len(bodies) != self.n_bodies:
                raise ValueError(f"bodies must hold one shape per body ({self.n_bodies}), "
                                 f"got {len(bodies)}")
            for b, shape in enumerate(bodies):
                if not isinstance(shape, Shape) or shape.dim != 2:
                    raise ValueError(f"bodies[{b}] must be a planar closure.shapes shape")
            self.bodies = bodies
            self._check_joints()
        self.center, self.scale = self._reference(center, scale)

    @property
    def dim(self) -> int:
        """n + 2: the dimension of generalized forces (base x, y, θ and n − 1 joints)."""
        return self.n_bodies + 2

    @property
    def free_rows(self) -> np.ndarray:
        """Joint rows an unbounded actuator removes from the closure question.

        Row 3 + k for every actuated joint k with an infinite torque limit: the
        actuator balances any torque there, so the row constrains nothing.
        """
        return 3 + np.flatnonzero(self.actuated & np.isinf(self.torque_limits))

    def _reference(self, center, scale):
        center, scale = check_reference(center, scale, 2)
        if center is None:
            pts = (np.array([s.centroid for s in self.bodies]) if self.bodies is not None
                   else self.joints)
            center = pts.mean(axis=0)
        if scale is None:
            reach = [np.linalg.norm(self.joints - center, axis=1).max()]
            if self.bodies is not None:
                reach += [np.linalg.norm(s.centroid - center) + s.size for s in self.bodies]
            scale = float(max(reach))
            scale = scale if scale > MIN_SCALE else 1.0
        return center, scale

    def _check_joints(self):
        for k, J in enumerate(self.joints):
            for b in (k, k + 1):
                shape = self.bodies[b]
                if distance_to(shape, J) > 0.05 * shape.size:
                    raise ValueError(f"joint {k} at {J} does not lie on or between bodies {k} "
                                     f"and {k + 1} (it is {distance_to(shape, J):.3g} from body "
                                     f"{b}, more than 5% of its size)")

    @property
    def closure_rows(self) -> np.ndarray:
        """The generalized-force rows of the closure question: all but `free_rows`."""
        return np.setdiff1d(np.arange(self.dim), self.free_rows)

    def generalized_forces(self, contacts: ContactSet, body: ArrayLike,
                           cone: str | int = "exact") -> tuple[np.ndarray, np.ndarray]:
        """The (n + 2, N) generalized forces of the contacts' cone generators.

        Planar cones are always their two exact edges n ± μt (frictionless:
        the normal); returns ``(matrix, owner)``, owner the contact of each
        column.
        """
        G, basis = self.generalized_basis(contacts, body, cone)
        return G, basis.owner

    def generalized_basis(self, contacts: ContactSet, body: ArrayLike,
                          cone: str | int = "exact") -> tuple[np.ndarray, ConeBasis]:
        """The generalized forces (n + 2, N) and the `ConeBasis` of their columns.

        Column j, a force f at p on body b, is (f, (p − c) × f / ρ,
        (p − J_0) × f / ρ, …, (p − J_(b−1)) × f / ρ, 0, …, 0): Jᵀf, J the
        Jacobian of p (docs/conventions.md, "Planar chains"). ``body`` is the
        body index of each contact (one int for all). ``cone`` is checked
        only: planar cones are always their two exact edges.
        """
        if not isinstance(contacts, ContactSet) or contacts.dim != 2:
            raise ValueError("contacts must be a planar ContactSet")
        check_cone(cone)
        body = body_indices(body, len(contacts), self.n_bodies)
        basis = cone_basis(contacts, "exact")
        p = contacts.points[basis.owner]
        f = basis.forces
        b = body[basis.owner]
        G = np.zeros((self.dim, basis.size))
        G[:2] = f.T
        G[2] = _cross(p - self.center, f) / self.scale
        for k, J in enumerate(self.joints):
            on = b > k
            G[3 + k, on] = _cross(p[on] - J, f[on]) / self.scale
        return G, basis

    def sample_boundary(self, n: int | None = None, spacing: float | None = None,
                        friction: ArrayLike = 0.0, model: str | ArrayLike = "auto",
                        seed: int | np.random.Generator | None = None,
                        clearance: float = 0.05) -> tuple[ContactSet, np.ndarray]:
        """Candidates on every body's boundary and their body indices.

        Each body is sampled by its shape's ``sample_boundary(n=, spacing=,
        friction=, model=, seed=)``. Skips points inside (or within
        `clearance`·size of) another body and points within `clearance`·size
        of a joint, where no finger fits. Returns ``(contacts, body)`` with the
        chain's center and scale set on the contacts.
        """
        if self.bodies is None:
            raise ValueError("sample_boundary needs the chain's bodies")
        clearance = real_number(clearance, "clearance", 0.0)
        sets, labels = [], []
        for b, shape in enumerate(self.bodies):
            C = shape.sample_boundary(n=n, spacing=spacing, friction=friction, model=model,
                                      seed=seed)
            keep = np.ones(len(C), dtype=bool)
            for J in self.joints:
                keep &= np.linalg.norm(C.points - J, axis=1) > clearance * shape.size
            for other, oshape in enumerate(self.bodies):
                if other != b:
                    keep &= ~within(oshape, C.points, clearance * oshape.size)
            sets.append(C[np.flatnonzero(keep)])
            labels.append(np.full(int(keep.sum()), b))
        allc = concatenate(sets)
        out = ContactSet(allc.points, allc.normals, allc.friction, allc.models, allc.torsion,
                         center=self.center, scale=self.scale)
        return out, np.concatenate(labels)

    def __repr__(self) -> str:
        return (f"Chain({self.n_bodies} bodies, {len(self.joints)} joints, "
                f"{int(self.actuated.sum())} actuated)")


def _cross(r, f):
    return r[:, 0] * f[:, 1] - r[:, 1] * f[:, 0]


def chain_force_closure(chain: Chain, contacts: ContactSet, body: ArrayLike,
                        cone: str | int = "exact", solver: str | None = None,
                        tol: float = 1e-7, **options: object) -> ClosureResult:
    """Force closure of a chain: its contacts' generalized forces positively span their space.

    Passive joints' torque rows are equality constraints of the margin
    program; unbounded actuated joints drop their row; bounded ones count as
    passive (they cannot change closure, see the module docstring;
    docs/conventions.md, "Planar chains"). ``body`` is the body index of
    each contact (one int for all); ``cone`` is checked only, since planar
    cones are exact. Same program
    (`closure.programs.chain_margin_program`), certificates and result as
    `force_closure`, with the generalized force matrix as W; ``wrench_dim``
    is the number of rows kept.
    """
    if not isinstance(chain, Chain):
        raise ValueError(f"chain must be a Chain, got {type(chain).__name__}")
    tol = check_tol(tol)
    check_solver(solver, solver_options(options))
    G, basis = chain.generalized_basis(contacts, body, cone)
    return closure_of_matrix(contacts, basis, G[chain.closure_rows], chain.center, chain.scale,
                             "exact", solver, tol, options)


def chain_equilibrium(chain: Chain, contacts: ContactSet, body: ArrayLike, load: ArrayLike,
                      objective: str = "feasible", solver: str | None = None,
                      **options: object) -> EquilibriumResult:
    """Contact forces (and actuated joint torques) that balance a generalized load.

    Solves Σ G λ + E τ + g = 0 with λ ≥ 0 in the cones, τ_k free within
    |τ_k| ≤ T_k on actuated joints and 0 on passive ones
    (`closure.programs.chain_equilibrium_program`). `load` is the
    generalized load g in physical units: (f_x, f_y, base torque about the
    chain's center, then joint torques), e.g. gravity on each body. Objectives
    as in `equilibrium`: "feasible", "max_normal" (minimise the largest normal
    force) or "sum_squares" (Σ‖fᵢ‖²). A backend whose answer fails the check
    hands over to the next of `closure.solving.backend_order`;
    docs/conventions.md, "Planar chains".

    Returns
    -------
    EquilibriumResult
        ``forces`` per contact; ``joint_torques`` the actuated joints'
        torques, in physical units and in the order of the actuated joints
        (``solution.x[N:N + a] * chain.scale * load_scale``, N = number of
        cone generators, a = number of actuated joints: the solve is of the
        load divided by its largest scaled entry). When infeasible, a certificate u (in
        the units of the load) with Gᵀu in the dual cones, where the solver
        gave a Farkas direction that passes the check (else None).
    """
    if not isinstance(chain, Chain):
        raise ValueError(f"chain must be a Chain, got {type(chain).__name__}")
    if not isinstance(objective, str) or objective not in OBJECTIVES:
        raise ValueError(f"objective must be 'feasible', 'max_normal' or 'sum_squares', "
                         f"got {objective!r}")
    check_solver(solver, options)
    G, basis = chain.generalized_basis(contacts, body)
    d, N = G.shape
    g = real_array(load, "load", f"an array of shape ({d},)")
    if g.shape != (d,) or not np.isfinite(g).all():
        raise ValueError(f"load must be a finite array of shape ({d},), got {np.shape(load)}")
    g_scaled = g.copy()
    g_scaled[2:] /= chain.scale
    act = np.flatnonzero(chain.actuated)
    size = load_scale(g_scaled)
    g_scaled = g_scaled / size
    limits = chain.torque_limits[act] / chain.scale / size
    program = chain_equilibrium_program(G, basis, g_scaled, chain.actuated, limits, objective,
                                        len(contacts))
    E = actuator_columns(d, chain.actuated)
    uncertified = []

    def interpret(sol):
        result, why = _interpret_chain_equilibrium(chain, contacts, basis, G, E, g_scaled, sol,
                                                   objective, act, limits, size)
        if result is not None and not result.feasible and result.certificate is None:
            uncertified.append(result)
            return None, "infeasible without a checkable certificate"
        return result, why

    result, reasons = solve_in_order(program, backend_order(program.kind, solver), options,
                                     interpret)
    if result is not None:
        return result
    if uncertified:
        return uncertified[0]
    raise CertificateError("no backend gave a checkable chain equilibrium answer: "
                           + "; ".join(reasons))


def _interpret_chain_equilibrium(chain, contacts, basis, G, E, g, sol, objective, act, limits,
                                 size):
    d, N = G.shape
    conventions = ("exact", chain.center, chain.scale, sol.backend, size)
    if sol.ok and sol.x is not None:
        x = sol.x[:N]
        tau = sol.x[N:N + act.size]
        residual, _, why = check_balance(G, basis, x, g, E @ tau)
        if why:
            return None, why
        over = np.abs(tau) - limits
        if over.size and not over.max() <= SLACK_TOL * (1.0 + float(np.abs(g).max())):
            return None, f"actuator torques beyond their limits by {over.max():.2e}"
        forces, torsion = contact_forces(contacts, basis, x * size)
        normal = np.einsum("ij,ij->i", forces, contacts.normals)
        return EquilibriumResult(True, forces, torsion, float(normal.max(initial=0.0)), objective,
                                 residual * size, None, sol, *conventions,
                                 tau * (size * chain.scale)), ""
    if sol.status.is_infeasible:
        cert = None
        if sol.y is not None:
            cert, _ = check_unresisted(G, basis, sol.y[:d].copy(), 0.0, CERT_TOL)
            if cert is not None and not _blocks_load(cert.wrench, g, act, limits):
                cert = None
        if cert is not None:
            u_phys = cert.wrench.copy()
            u_phys[2:] /= chain.scale
            u_phys /= np.linalg.norm(u_phys)
            cert = Certificate(cert.kind, None, u_phys, cert.residual, cert.slack, 0.0)
        return EquilibriumResult(False, None, None, float("nan"), objective, float("nan"), cert,
                                 sol, *conventions), ""
    return None, f"solve ended with {sol.status}"


def _blocks_load(u, g, act, limits):
    """Whether u proves no (λ, τ) balances g: besides Gᵀu ∈ K*, u_k = 0 on
    unbounded actuated joints and uᵀg > Σ_bounded T_k |u_k|, since then
    uᵀ(Gλ + Eτ + g) ≥ uᵀg − Σ T_k |u_k| > 0 for every feasible λ, τ."""
    u_act = u[3 + act]
    free = ~np.isfinite(limits)
    if np.abs(u_act[free]).max(initial=0.0) > 1e-7:
        return False
    return float(u @ g) - float(np.abs(u_act[~free]) @ limits[~free]) > 1e-9


class ChainCandidates:
    """A chain's candidates as `closure.synthesis` sees them (see `BodyCandidates`).

    Lets `run_synthesis` pick contacts of a chain: its LP steps work on the
    generalized forces of the closure rows, its closure test is
    `chain_force_closure`.
    """

    def __init__(self, chain: Chain, candidates: ContactSet, body: ArrayLike,
                 solver: str | None) -> None:
        self.chain, self.candidates, self.solver = chain, candidates, solver
        self.body = body_indices(body, len(candidates), chain.n_bodies)
        self.cone = "exact"

    def lp(self) -> tuple[ConeBasis, np.ndarray]:
        """The candidates' cone basis and generalized forces on the closure rows."""
        G, basis = self.chain.generalized_basis(self.candidates, self.body)
        return basis, G[self.chain.closure_rows]

    def closure(self, indices: ArrayLike | None, tol: float) -> ClosureResult:
        """`chain_force_closure` of the candidates at ``indices`` (None: all)."""
        if indices is None:
            return chain_force_closure(self.chain, self.candidates, self.body, solver=self.solver,
                                       tol=tol)
        idx = np.asarray(indices)
        return chain_force_closure(self.chain, self.candidates[idx], self.body[idx],
                                   solver=self.solver, tol=tol)

    def finger_bound(self, d_w: int) -> int:
        """The finger lower bound of `closure.synthesis.finger_lower_bound`."""
        from .synthesis import finger_lower_bound

        return finger_lower_bound(self.candidates, d_w)


def chain_synthesize(chain: Chain, candidates: ContactSet, body: ArrayLike,
                     method: str = "greedy", margin: float = 1e-2,
                     max_fingers: int | None = None, solver: str | None = None,
                     time_limit: float | None = None, tol: float = 1e-7) -> Synthesis:
    """`synthesize` for a chain: the fewest contacts that close it (n + 3 frictionless).

    The methods and arguments of `closure.synthesize` on the generalized
    forces (docs/conventions.md, "Planar chains" and "Existence and
    synthesis"); ``body`` is the body index of each candidate. Returns a
    `closure.synthesis.Synthesis`; the chosen contacts' bodies are
    ``body[result.indices]``.
    """
    from .synthesis import check_synthesis_arguments, run_synthesis

    if not isinstance(chain, Chain):
        raise ValueError(f"chain must be a Chain, got {type(chain).__name__}")
    margin, time_limit = check_synthesis_arguments(candidates, method, margin, max_fingers,
                                                   time_limit, solver)
    return run_synthesis(ChainCandidates(chain, candidates, body, solver), method, margin,
                         max_fingers, time_limit, tol)


__all__ = ["Chain", "ChainCandidates", "chain_force_closure", "chain_equilibrium",
           "chain_synthesize", "body_indices"]
