"""The programs of existence and synthesis: support LPs, the sparse LP and the MILP.

All are over the polyhedral wrenches W (d_w, N) of the candidates, column j
owned by candidate ``owner[j]`` of k, and the d_w + 1 vertices v_k of
`simplex_vertices`: a set of fingers whose cones contain every v_k (or ε·v_k)
positively spans the wrench space (docs/conventions.md, "Existence and
synthesis").
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from solvers import ConicProgram, NonNeg, Zero


def simplex_vertices(d: int) -> np.ndarray:
    """d + 1 unit vectors around the origin: e_1 … e_d and −(1, …, 1)/√d.

    The origin is interior to their convex hull (it is their combination with
    weights 1, …, 1, √d over 1 + … + √d), so a cone containing all of them is
    the whole space.
    """
    return np.vstack([np.eye(d), -np.ones((1, d)) / np.sqrt(d)])


def support_program(W: np.ndarray) -> ConicProgram:
    """min Σλ subject to W λ = v, λ ≥ 0, with v = v_0 (set others through b[:d_w]).

    A vertex solution has at most d_w nonzero weights (Carathéodory), so the
    union of the supports over the d_w + 1 simplex vertices is a small set of
    candidates that still positively spans R^(d_w).
    """
    d_w, N = W.shape
    A = sp.vstack([sp.csc_matrix(W), -sp.identity(N, format="csc")], format="csc")
    b = np.concatenate([simplex_vertices(d_w)[0], np.zeros(N)])
    return ConicProgram(np.ones(N), A, b, [Zero(d_w), NonNeg(N)])


def vertex_blocks(W: np.ndarray, owner: np.ndarray, k: int
                  ) -> tuple[int, np.ndarray, int, sp.csc_matrix, sp.csc_matrix]:
    """Rows shared by the sparse LP and the MILP, over x = (λ⁰ … λ^(d_w), t).

    Returns ``(K, vertices, n_var, eq, cap)``: K = d_w + 1 blocks;
    ``vertices`` the (K, d_w) `simplex_vertices`; n_var = K·N + k; ``eq`` the
    rows W λᵏ (one block per simplex vertex); ``cap`` the rows
    λᵏⱼ − t_owner(j), which the programs bound by 0 (t is the per-finger
    weight cap).
    """
    d_w, N = W.shape
    K = d_w + 1
    Wb = sp.block_diag([sp.csc_matrix(W)] * K, format="csc")
    eq = sp.hstack([Wb, sp.csc_matrix((K * d_w, k))], format="csc")
    owner_cols = sp.csc_matrix((np.ones(N), (np.arange(N), owner)), shape=(N, k))
    cap = sp.hstack([sp.identity(K * N, format="csc"), -sp.vstack([owner_cols] * K)],
                    format="csc")
    return K, simplex_vertices(d_w), K * N + k, eq, cap


def sparse_program(W: np.ndarray, owner: np.ndarray, k: int,
                   weights: np.ndarray | None = None) -> ConicProgram:
    """The reweighted group-L1 LP (Candès, Wakin and Boyd 2008) over x = (λ⁰ … λ^(d_w), t)::

        minimize  Σᵢ wᵢ tᵢ   subject to   W λᵏ = v_k (k = 0..d_w),   0 ≤ λᵏⱼ ≤ t_owner(j)

    ``weights`` w (default 1); a reweighting round changes only q.
    """
    d_w, N = W.shape
    K, vertices, n_var, eq, cap = vertex_blocks(W, owner, k)
    nonneg = -sp.identity(n_var, format="csc")
    A = sp.vstack([eq, cap, nonneg], format="csc")
    b = np.concatenate([vertices.ravel(), np.zeros(K * N + n_var)])
    w = np.ones(k) if weights is None else np.asarray(weights, dtype=float)
    q = np.concatenate([np.zeros(K * N), w])
    return ConicProgram(q, A, b, [Zero(K * d_w), NonNeg(K * N + n_var)])


def milp_program(W: np.ndarray, owner: np.ndarray, k: int, margin: float, min_fingers: int,
                 max_fingers: int | None = None) -> tuple[ConicProgram, int]:
    """The exact minimum number of fingers as a MILP over x = (λ⁰ … λ^(d_w), z)::

        minimize  Σ zᵢ   subject to   W λᵏ = ε v_k,   0 ≤ λᵏⱼ ≤ z_owner(j),   zᵢ ∈ {0, 1},
                                      min_fingers ≤ Σ zᵢ (≤ max_fingers)

    v_k the d_w + 1 simplex vertices, ε = `margin`. Returns ``(program, K·N)``,
    the second the index of the first z.
    """
    d_w, N = W.shape
    K, vertices, n_var, eq, cap = vertex_blocks(W, owner, k)
    bounds = sp.vstack([-sp.identity(n_var, format="csc"),
                        sp.hstack([sp.csc_matrix((k, K * N)), sp.identity(k, format="csc")])],
                       format="csc")
    blocks = [eq, cap, bounds]
    rhs = [margin * vertices.ravel(), np.zeros(K * N), np.zeros(n_var), np.ones(k)]
    count = sp.hstack([sp.csc_matrix((1, K * N)), sp.csc_matrix(np.ones((1, k)))])
    blocks.append(-count)
    rhs.append([-float(min_fingers)])
    if max_fingers is not None:
        blocks.append(count)
        rhs.append([float(max_fingers)])
    A = sp.vstack(blocks, format="csc")
    b = np.concatenate(rhs)
    cones = [Zero(K * d_w), NonNeg(A.shape[0] - K * d_w)]
    q = np.concatenate([np.zeros(K * N), np.ones(k)])
    integer = np.arange(K * N, n_var)
    return ConicProgram(q, A, b, cones, integer=integer), K * N


__all__ = ["simplex_vertices", "support_program", "vertex_blocks", "sparse_program",
           "milp_program"]
