"""The equilibrium program: contact forces in the cones that balance a load.

Shared by rigid bodies (`closure.equilibrium`, `metrics.min_force_for`) and
planar chains (`closure.chain_equilibrium`, whose actuated joints add free
torque variables); docs/conventions.md, "Equilibrium".
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from solvers import ConicProgram, NonNeg, Zero

from ..cones import ConeBasis
from .common import cone_list

#: the objectives of `equilibrium_program`
OBJECTIVES = ("feasible", "max_normal", "sum_squares")


def equilibrium_program(W: np.ndarray, basis: ConeBasis, wrench: np.ndarray,
                        objective: str = "feasible", owner_count: int | None = None,
                        actuators: sp.spmatrix | np.ndarray | None = None,
                        torque_bounds: np.ndarray | None = None) -> ConicProgram:
    """Contact weights x in the cones (and free torques τ) with W x + E τ + w = 0.

    Variables (x, τ, t): x the weights of the basis columns, τ one torque per
    column of ``actuators`` E (none for a rigid body), t only for
    "max_normal". Rows: the d_w equalities, the cone rows of x, then
    ``|τ_j| ≤ T_j`` for the finite entries of ``torque_bounds``, then the
    "max_normal" rows. ``wrench`` w is in the scaled units of W (torques
    divided by ρ); ``owner_count`` is the number of contacts k (default:
    from ``basis.owner``). docs/conventions.md, "Equilibrium".

    objective:
      - "feasible": no cost;
      - "max_normal": minimise t with every contact's normal force ≤ t;
      - "sum_squares": minimise Σᵢ ‖fᵢ‖², fᵢ = Σ_j x_j f_j over contact i's
        columns (P = 2 FᵀF, F the sparse map from weights to stacked forces).
    """
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
    d_w, N = W.shape
    k = int(owner_count if owner_count is not None else basis.owner.max(initial=-1) + 1)
    max_normal = objective == "max_normal"
    width = d_w + 1 + int(max_normal)
    rows = np.empty((N, width), dtype=np.int32)
    vals = np.empty((N, width))
    rows[:, :d_w] = np.arange(d_w, dtype=np.int32)
    vals[:, :d_w] = W.T
    rows[:, d_w] = d_w + np.arange(N, dtype=np.int32)
    vals[:, d_w] = -1.0
    E = None if actuators is None else sp.csc_matrix(actuators)
    a = 0 if E is None else E.shape[1]
    T = np.full(a, np.inf) if torque_bounds is None else np.asarray(torque_bounds, dtype=float)
    bounded = np.flatnonzero(np.isfinite(T))
    nb = 2 * bounded.size
    m = d_w + N + nb + (k if max_normal else 0)
    if max_normal:
        rows[:, d_w + 1] = d_w + N + nb + basis.owner
        vals[:, d_w + 1] = basis.normal
    x_part = sp.csc_matrix((vals.ravel(), rows.ravel(),
                            np.arange(0, (N + 1) * width, width, dtype=np.int32)),
                           shape=(m, N))
    blocks = [x_part]
    if a:
        sel = sp.csc_matrix((np.ones(bounded.size), (np.arange(bounded.size), bounded)),
                            shape=(bounded.size, a))
        blocks.append(sp.vstack([E, sp.csc_matrix((N, a)), sel, -sel,
                                 sp.csc_matrix((m - d_w - N - nb, a))], format="csc"))
    if max_normal:
        t_rows = d_w + N + nb + np.arange(k, dtype=np.int32)
        blocks.append(sp.csc_matrix((-np.ones(k), (t_rows, np.zeros(k, dtype=np.int32))),
                                    shape=(m, 1)))
    if len(blocks) == 1:
        A = blocks[0]
    else:
        A = sp.hstack(blocks, format="csc")
        A.sort_indices()
    n_var = A.shape[1]
    b = np.zeros(m)
    b[:d_w] = -wrench
    b[d_w + N:d_w + N + nb] = np.concatenate([T[bounded], T[bounded]])
    q = np.zeros(n_var)
    if max_normal:
        q[-1] = 1.0
    P = None
    if objective == "sum_squares":
        P = sum_squares_hessian(basis.forces, basis.owner, k)
        if n_var > N:
            P = sp.block_diag([P, sp.csc_matrix((n_var - N, n_var - N))], format="csc")
    cones = [Zero(d_w)] + cone_list(basis)
    if m > d_w + N:
        cones.append(NonNeg(m - d_w - N))
    if E is not None:
        # a chain's program is solved once, not re-solved on its pattern: store no explicit
        # zeros of G, and one NonNeg block for the generator, bound and max-normal rows
        A.eliminate_zeros()
        if basis.is_polyhedral and len(cones) == 3:
            cones = [cones[0], NonNeg(cones[1].dim + cones[2].dim)]
    return ConicProgram.from_trusted(q, A, b, cones, P=P)


def sum_squares_hessian(forces: np.ndarray, owner: np.ndarray, k: int) -> sp.csc_matrix:
    """P = 2 FᵀF of Σᵢ ‖fᵢ‖², fᵢ = Σ_{j of contact i} x_j f_j, in CSC.

    P_jl = 2 f_j · f_l for columns of one contact, else 0. The pattern is the
    structural one (every pair of one contact's columns, zeros kept), so
    grasps with the same contacts and cones give the same pattern whatever
    the numbers, as `solvers.prepare` re-solves need.
    """
    N = owner.size
    incidence = sp.csc_matrix((np.ones(N), (owner, np.arange(N))), shape=(k, N))
    same = (incidence.T @ incidence).tocsc()
    same.sort_indices()
    cols = np.repeat(np.arange(N), np.diff(same.indptr))
    values = 2.0 * np.einsum("ij,ij->i", forces[same.indices], forces[cols])
    return sp.csc_matrix((values, same.indices, same.indptr), shape=(N, N))


__all__ = ["equilibrium_program", "sum_squares_hessian", "OBJECTIVES"]
