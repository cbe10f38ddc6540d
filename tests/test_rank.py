"""Tests of closure.rank: singular values and the Gram-matrix rank screen."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from closure.rank import gram_rank, singular_values, wrench_rank
from closure.tolerances import GRAM_SCREEN, RANK_TOL


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.integers(0, 10**6), st.integers(3, 6), st.integers(1, 12), st.integers(0, 6))
def test_rank_and_sigma_min_agree_with_numpy(seed, d, n, drop):
    # W = A B with A (d, r), B (r, n): rank min(r, n) for generic A, B; numpy's SVD decides
    rng = np.random.default_rng(seed)
    r = max(1, min(d, n) - drop)
    W = rng.normal(size=(d, r)) @ rng.normal(size=(r, n))
    sigma = np.linalg.svd(W, compute_uv=False)
    rank, sigma_min, tol = wrench_rank(W)
    assert rank == int((sigma > RANK_TOL * max(1.0, sigma[0])).sum())
    want = sigma[d - 1] if sigma.size >= d else 0.0
    assert sigma_min == pytest.approx(want, rel=1e-6, abs=1e-12)
    assert tol == pytest.approx(RANK_TOL * max(1.0, sigma[0]))
    assert np.allclose(singular_values(W), sigma, rtol=1e-12, atol=1e-12)


def test_gram_screen_decides_only_well_conditioned_matrices():
    # λ_min/λ_max = 0.25 > GRAM_SCREEN: full rank with σ_min = √λ_min = 1 and the tolerance of
    # σ_max = √λ_max = 2; below the screen (or λ_max = 0) the SVD has to decide: None
    assert gram_rank(1.0, 4.0, 3) == (3, 1.0, RANK_TOL * 2.0)
    assert gram_rank(GRAM_SCREEN * 0.5, 1.0, 3) is None
    assert gram_rank(0.0, 0.0, 3) is None


def test_given_gram_extremes_are_used_and_a_wide_rank_deficient_matrix_gets_the_svd():
    W = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [0.0, 0.0, 0.0]])   # rank 2
    assert wrench_rank(W)[0] == 2
    # extremes of W Wᵀ computed elsewhere (here: exact, 3 and 1 ... and 0): 0 fails the
    # screen, so the answer comes from the SVD whatever the extremes say
    assert wrench_rank(W, (0.0, 3.0))[0] == 2
    W2 = np.eye(3)
    assert wrench_rank(W2, (1.0, 1.0)) == (3, 1.0, RANK_TOL)
    assert wrench_rank(np.zeros((3, 0)))[:2] == (0, 0.0)
