"""The rank of a wrench matrix: singular values, and a Gram-matrix screen.

A grasp is force closed only if its wrenches span R^(d_w) (docs/conventions.md,
"Force closure"); the certificate check also needs σ_min(W) to bound how far a
residual moves the internal force.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import lapack

from .tolerances import GRAM_SCREEN, RANK_TOL


def singular_values(W: np.ndarray) -> np.ndarray:
    """Singular values of W, descending (LAPACK's gesdd without numpy's wrapper)."""
    A = W if W.flags.f_contiguous else W.T
    _, sigma, _, info = lapack.dgesdd(A, compute_uv=0)
    return sigma if info == 0 else np.linalg.svd(W, compute_uv=False)


def wrench_rank(W: np.ndarray, gram: tuple[float, float] | None = None
                ) -> tuple[int, float, float]:
    """(rank, σ_min, rank tolerance) of W (d_w, N), σ_min its d_w-th singular value.

    Well-conditioned W (λ_min(W Wᵀ) > `GRAM_SCREEN` · λ_max) are decided from
    the eigenvalues of the d_w × d_w Gram matrix, given in ``gram`` or
    computed here: their error is O(N ε λ_max), so σ_min = √λ_min is then
    accurate to ~1e-8 relative. Every other W gets a full SVD; singular values
    at or below `RANK_TOL` · max(1, σ_max) count as zero.
    """
    d_w, N = W.shape
    if N >= d_w:
        if gram is None:
            lam, _, info = lapack.dsyev(W @ W.T, compute_v=0)
            gram = (lam[0], lam[-1]) if info == 0 else None
        if gram is not None:
            screened = gram_rank(gram[0], gram[1], d_w)
            if screened is not None:
                return screened
    sigma = singular_values(W) if N else np.zeros(0)
    if sigma.size < d_w:
        sigma = np.concatenate([sigma, np.zeros(d_w - sigma.size)])
    top = sigma[0] if sigma.size else 0.0
    rank = int((sigma > RANK_TOL * max(1.0, top)).sum())
    return rank, float(sigma[d_w - 1]), RANK_TOL * max(1.0, top)


def gram_rank(low: float, high: float, d_w: int) -> tuple[int, float, float] | None:
    """`wrench_rank` from the extreme eigenvalues of W Wᵀ when they decide it, else None."""
    if low > GRAM_SCREEN * high > 0:
        return d_w, math.sqrt(low), RANK_TOL * max(1.0, math.sqrt(high))
    return None


__all__ = ["singular_values", "wrench_rank", "gram_rank"]
