"""The force-closure margin program and the separating-direction program.

Matrices are assembled directly in CSC from the cone basis, with no
intermediate COO or dense step, since these builders sit on the hot path of
every closure test (docs/conventions.md, "Force closure").
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.sparse as sp

from solvers import SOC, ConicProgram, NonNeg, Zero

from ..cones import ConeBasis
from .common import cone_list


def margin_program(W: np.ndarray, basis: ConeBasis) -> ConicProgram:
    """The force-closure margin program over (x, s), x the weights of the basis columns.

    ::

        maximize  s
        subject to  W x = 0,   Σ_normal x = 1,   x − s·e ∈ K,

    e the cone axes (every generator, and the first column of every SOC
    block), posed as min −s. Rows: d_w + 1 equalities, then one cone row per
    column. The dual of the first d_w rows is the unresisted wrench direction
    u when s* ≤ 0 (Wᵀu = y_K − s*·e ∈ K*, y_K the duals of the cone rows).
    Closed ⇔ s* > tol and rank W = d_w. docs/conventions.md, "Force closure".
    """
    d_w, N = W.shape
    structure = margin_structure(W, basis)
    indices, indptr, b, q, cones, _ = _margin_pattern(*structure)
    A = sp.csc_matrix((margin_values(W, basis, structure), indices.copy(), indptr.copy()),
                      shape=(d_w + 1 + N, N + 1))
    return ConicProgram.from_trusted(q.copy(), A, b.copy(), cones)


def margin_structure(W: np.ndarray, basis: ConeBasis) -> tuple:
    """A hashable key of everything of the margin program but the numbers of W.

    Two grasps with equal keys give programs of the same sparsity pattern,
    q, b and cones, differing only in `margin_values`.
    """
    return W.shape[0], basis.normal.tobytes(), basis.n_nonneg, basis.soc_sizes


def margin_values(W: np.ndarray, basis: ConeBasis, structure: tuple | None = None) -> np.ndarray:
    """The CSC nonzeros of the margin program's A, in the order of its pattern.

    Column j of x holds (W[:, j], normal_j, −1) in rows (0..d_w−1, d_w,
    d_w + 1 + j); the column of s holds 1 in the cone row of every axis.
    ``structure``, when given, is `margin_structure` of (W, basis), already
    computed by the caller.
    """
    d_w, N = W.shape
    key = margin_structure(W, basis) if structure is None else structure
    data = _margin_pattern(*key)[5].copy()
    data[:N * (d_w + 2)].reshape(N, d_w + 2)[:, :d_w] = W.T
    return data


@lru_cache(maxsize=128)
def _margin_pattern(d_w, normal_bytes, n_nonneg, soc_sizes):
    """Everything of the margin program that depends only on its structure (read-only).

    (indices, indptr, b, q, cones, template): the template holds the nonzeros
    that do not depend on W (normal flags, −1, the axis ones), zeros where W goes.
    """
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
    b = np.zeros(d_w + 1 + N)
    b[d_w] = 1.0
    q = np.zeros(N + 1)
    q[N] = -1.0
    cones = [NonNeg(n_nonneg)] if n_nonneg else []
    cones = tuple([Zero(d_w + 1)] + cones + [SOC(size) for size in soc_sizes])
    template = np.ones(N * width + axis_rows.size)
    per_column = template[:N * width].reshape(N, width)
    per_column[:, :d_w] = 0.0
    per_column[:, d_w] = normal
    per_column[:, d_w + 1] = -1.0
    for arr in (indices, indptr, b, q, template):
        arr.flags.writeable = False
    return indices, indptr, b, q, cones, template


def separating_program(W: np.ndarray, basis: ConeBasis) -> ConicProgram:
    """A direction u, ‖u‖∞ ≤ 1, with Wᵢᵀu ∈ Kᵢ* for every cone, maximising Σ axis·Wᵀu.

    ::

        minimize  −Σ_normal (Wᵀu)_j   subject to   Wᵀu ∈ K*,   −1 ≤ u ≤ 1

    Recovers the "not closed" certificate when a backend gives no usable
    duals. For W of full rank its optimum is 0 exactly when no such u ≠ 0
    exists. docs/conventions.md, "Certificates".
    """
    d_w, N = W.shape
    A = sp.vstack([-sp.csc_matrix(W.T), sp.identity(d_w), -sp.identity(d_w)], format="csc")
    b = np.concatenate([np.zeros(N), np.ones(2 * d_w)])
    q = -(W[:, basis.normal]).sum(axis=1)
    return ConicProgram(q, A, b, cone_list(basis) + [NonNeg(2 * d_w)])


__all__ = ["margin_program", "margin_structure", "margin_values", "separating_program"]
