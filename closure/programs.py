"""The closure questions as `solvers.ConicProgram` instances.

Matrices are assembled directly in CSC from the cone basis, with no
intermediate COO or dense step, since these builders sit on the hot path of
every closure test.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.sparse as sp

import solvers
from solvers import SOC, ConicProgram, NonNeg, Zero

from .cones import ConeBasis


def cone_list(basis: ConeBasis):
    """The cones of the basis's weights: NonNeg for generators, then SOC blocks."""
    cones = [NonNeg(basis.n_nonneg)] if basis.n_nonneg else []
    cones.extend(SOC(size) for size in basis.soc_sizes)
    return cones


def margin_program(W, basis: ConeBasis) -> ConicProgram:
    """The force-closure margin program of DESIGN.md.

    Variables (x, s), x the weights of the basis columns::

        maximize  s
        subject to  W x = 0,   Σ_normal x = 1,   x − s·e ∈ K,

    e the cone axes (every generator, and the first column of every SOC
    block). Rows: d_w + 1 equalities, then one cone row per column. The
    dual of the first d_w rows is the unresisted wrench direction u when
    s* ≤ 0 (Gᵢᵀu = yᵢ − s* e₁ ∈ Kᵢ*).
    """
    d_w, N = W.shape
    indices, indptr, _, b, q, cones = _margin_pattern(*margin_structure(W, basis))
    A = sp.csc_matrix((margin_values(W, basis), indices.copy(), indptr.copy()),
                      shape=(d_w + 1 + N, N + 1))
    return ConicProgram._trusted(q.copy(), A, b.copy(), cones)


def margin_structure(W, basis: ConeBasis):
    """A hashable key of everything of the margin program but the numbers of W.

    Two grasps with equal keys give programs of the same sparsity pattern,
    q, b and cones, differing only in `margin_values`.
    """
    return W.shape[0], basis.normal.tobytes(), basis.n_nonneg, basis.soc_sizes


def margin_values(W, basis: ConeBasis):
    """The CSC nonzeros of the margin program's A, in the order of its pattern."""
    d_w, N = W.shape
    data = np.empty(N * (d_w + 2) + int(np.count_nonzero(basis.normal)))
    vals = data[:N * (d_w + 2)].reshape(N, d_w + 2)
    vals[:, :d_w] = W.T
    vals[:, d_w] = basis.normal
    vals[:, d_w + 1] = -1.0
    data[N * (d_w + 2):] = 1.0
    return data


@lru_cache(maxsize=128)
def _margin_pattern(d_w, normal_bytes, n_nonneg, soc_sizes):
    """Everything of the margin program that depends only on its structure."""
    normal = np.frombuffer(normal_bytes, dtype=bool)
    N = normal.size
    width = d_w + 2
    rows = np.empty((N, width), dtype=np.int32)
    rows[:, :d_w] = np.arange(d_w, dtype=np.int32)
    rows[:, d_w] = d_w
    rows[:, d_w + 1] = d_w + 1 + np.arange(N, dtype=np.int32)
    axis_rows = d_w + 1 + np.flatnonzero(normal).astype(np.int32)
    indices = np.concatenate([rows.ravel(), axis_rows])
    indptr = np.empty(N + 2, dtype=np.int32)
    indptr[: N + 1] = np.arange(0, (N + 1) * width, width, dtype=np.int32)[: N + 1]
    indptr[N + 1] = indices.size
    m = d_w + 1 + N
    b = np.zeros(m)
    b[d_w] = 1.0
    q = np.zeros(N + 1)
    q[N] = -1.0
    cones = [NonNeg(n_nonneg)] if n_nonneg else []
    cones = tuple([Zero(d_w + 1)] + cones + [SOC(size) for size in soc_sizes])
    for arr in (indices, indptr, b, q):
        arr.flags.writeable = False
    return indices, indptr, np.ones(axis_rows.size), b, q, cones


def equilibrium_program(W, basis: ConeBasis, wrench, objective="feasible",
                        owner_count=None) -> ConicProgram:
    """Contact weights x in the cones with W x + w_ext = 0.

    objective:
      - "feasible": no cost;
      - "max_normal": minimise t with every contact's normal force ≤ t
        (an extra variable t and one row per contact);
      - "sum_squares": minimise Σᵢ ‖fᵢ‖², fᵢ = Σ_j x_j f_j over contact i's
        columns (P = 2 FᵀF, F the sparse map from weights to stacked forces).
    """
    d_w, N = W.shape
    k = int(owner_count if owner_count is not None else basis.owner.max(initial=-1) + 1)
    cones = [Zero(d_w)] + cone_list(basis)
    max_normal = objective == "max_normal"
    width = d_w + 1 + int(max_normal)
    rows = np.empty((N, width), dtype=np.int32)
    vals = np.empty((N, width))
    rows[:, :d_w] = np.arange(d_w, dtype=np.int32)
    vals[:, :d_w] = W.T
    rows[:, d_w] = d_w + np.arange(N, dtype=np.int32)
    vals[:, d_w] = -1.0
    m = d_w + N
    if max_normal:
        rows[:, d_w + 1] = d_w + N + basis.owner
        vals[:, d_w + 1] = basis.normal
        indices = np.concatenate([rows.ravel(), d_w + N + np.arange(k, dtype=np.int32)])
        data = np.concatenate([vals.ravel(), -np.ones(k)])
        indptr = np.concatenate([np.arange(0, (N + 1) * width, width, dtype=np.int32),
                                 [N * width + k]]).astype(np.int32)
        m += k
        cones.append(NonNeg(k))
        shape = (m, N + 1)
        q = np.zeros(N + 1)
        q[N] = 1.0
    else:
        indices, data = rows.ravel(), vals.ravel()
        indptr = np.arange(0, (N + 1) * width, width, dtype=np.int32)
        shape = (m, N)
        q = np.zeros(N)
    A = sp.csc_matrix((data, indices, indptr), shape=shape)
    b = np.zeros(m)
    b[:d_w] = -wrench
    P = None
    if objective == "sum_squares":
        P = _sum_squares_hessian(basis.forces, basis.owner, k)
    return ConicProgram._trusted(q, A, b, cones, P=P)


def _sum_squares_hessian(forces, owner, k):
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


def separating_program(W, basis: ConeBasis) -> ConicProgram:
    """A direction u, ‖u‖∞ ≤ 1, with Wᵢᵀu ∈ Kᵢ* for every cone, maximising Σ axis·Wᵀu.

    Used to recover the "not closed" certificate when a backend gives no
    usable duals. Its optimum is 0 exactly when no such u ≠ 0 exists.
    """
    d_w, N = W.shape
    A = sp.vstack([-sp.csc_matrix(W.T), sp.identity(d_w), -sp.identity(d_w)], format="csc")
    b = np.concatenate([np.zeros(N), np.ones(2 * d_w)])
    q = -(W[:, basis.normal]).sum(axis=1)
    return ConicProgram(q, A, b, cone_list(basis) + [NonNeg(2 * d_w)])


__all__ = ["margin_program", "margin_structure", "margin_values", "equilibrium_program", "separating_program", "cone_list", "solvers"]
