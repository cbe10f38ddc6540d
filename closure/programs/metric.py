"""The gauge program of the Q1 grasp wrench space and its polar (dual) program.

GWS = {W x : x ∈ K, Σ normal forces ≤ 1}; its gauge at a task wrench v is

    γ(v) = min {Σ_normal x : W x = v, x ∈ K}                (`gauge_program`)
         = max {v·u : h(u) ≤ 1}                             (`polar_program`)

with h the support function of the GWS (docs/conventions.md, "Quality
metrics"). `closure.metrics.task_resistance` solves these per task vertex.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike

from solvers import ConicProgram, Zero

from ..cones import ConeBasis
from .common import cone_list, dense_pattern


def gauge_program(W: np.ndarray, basis: ConeBasis) -> ConicProgram:
    """min Σ_normal x  subject to  W x = v,  x ∈ K   (v set through b: rows 0..d_w−1).

    A = [W; −I] in CSC, b = (v, 0), cones Zero(d_w) × K; built with v = 0.
    Its value γ(v) is the gauge of the Q1 wrench space at v, so v/γ(v) is on
    its boundary.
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
    return ConicProgram.from_trusted(q, A, np.zeros(d_w + N), cones)


def polar_program(W: np.ndarray, basis: ConeBasis) -> ConicProgram:
    """min −v·u subject to h(u) ≤ 1: the dual of `gauge_program` (v set through q).

    The constraint is one row per generator, w_e·u ≤ 1 (≤ 0 for a generator
    without a normal component), and per SOC block (c, a) the cone
    (1 − g₀·u, G_aᵀu) ∈ SOC (A rows g₀ᵀ and −G_aᵀ): d_w variables, one row
    per column of W; built with v = 0. Its value is −γ(v) (strong duality of
    the gauge, whose program is strictly feasible when the grasp is closed);
    its duals y on the rows, with the sign of every SOC block's tail flipped
    (`polar_weights`), are weights x ∈ K with W x = v, the gauge program's
    answer.
    """
    d_w, N = W.shape
    indices, indptr = dense_pattern(N, d_w)
    A = sp.csc_matrix((polar_values(W, basis), indices.copy(), indptr.copy()), shape=(N, d_w))
    return ConicProgram.from_trusted(np.zeros(d_w), A, basis.normal.astype(float),
                                     cone_list(basis))


def polar_values(W: np.ndarray, basis: ConeBasis) -> np.ndarray:
    """The CSC nonzeros of the polar program's A (full pattern, column by column).

    A = Wᵀ with the rows of every SOC block's tail negated; what a prepared
    polar solver needs for a new grasp of the same `polar_structure`.
    """
    values = np.array(W)
    if basis.soc_sizes:
        values[:, block_tails(basis)] *= -1.0
    return values.ravel()


def polar_structure(W: np.ndarray, basis: ConeBasis) -> tuple:
    """A hashable key of everything of the polar program but the numbers of W and v."""
    return W.shape[0], basis.normal.tobytes(), basis.n_nonneg, basis.soc_sizes


def block_tails(basis: ConeBasis) -> np.ndarray:
    """Mask of the columns of SOC blocks other than their first (axis) column."""
    tail = ~basis.normal
    tail[:basis.n_nonneg] = False
    return tail


def polar_weights(Y: ArrayLike, basis: ConeBasis) -> np.ndarray:
    """Gauge weights x (rows) from the polar program's duals y (rows): SOC tails negated."""
    X = np.array(Y, dtype=float)
    if basis.soc_sizes:
        X[:, block_tails(basis)] *= -1.0
    return X


__all__ = ["gauge_program", "polar_program", "polar_values", "polar_structure", "block_tails",
           "polar_weights"]
