"""Tests of closure.analysis's solver-free paths: the null space of W, the Gram rank.

Every expected value is derived by hand in the comment beside it. Every
answer's certificate is re-checked here, independently of the library
(tests/closure_checks.py rebuilds wrenches and cones from docs/conventions.md).
"""

import numpy as np
import pytest

import solvers
from closure import ContactSet, force_closure
from closure.cones import cone_basis
from closure.programs import margin_program

from closure_checks import (
    assert_closed_certificate,
    assert_unresisted_certificate,
    cross2,
    random_grasp,
)


# ===================================================================== fast path
def _program_answer(cs):
    """The margin LP solved through solvers directly, W built here."""
    c = cs.points.mean(axis=0)
    rho = np.linalg.norm(cs.points - c, axis=1).max()
    basis = cone_basis(cs, "exact")
    cols = []
    for i, f in zip(basis.owner, basis.forces):
        r = cs.points[i] - c
        tau = cross2(r, f) if cs.dim == 2 else np.cross(r, f)
        cols.append(np.concatenate([f, np.atleast_1d(tau) / rho]))
    W = np.array(cols).T
    sol = solvers.solve(margin_program(W, basis))
    rank = np.linalg.matrix_rank(W)
    if sol.status.is_infeasible:
        return False, -np.inf
    assert sol.status.is_optimal
    s = float(sol.x[-1])
    return bool(s > 1e-7 and rank == W.shape[0]), s


@pytest.mark.parametrize("d, k, friction, seeds", [
    (2, 4, 0.0, 250),                       # planar, 4 frictionless
    (2, 3, [0.4, 0.0, 0.0], 150),           # planar, 1 hard (2 edges) + 2 frictionless
    (3, 7, 0.0, 400),                       # spatial, 7 frictionless
])
def test_nullspace_fast_path_agrees_with_program(d, k, friction, seeds):
    n_closed = n_open = 0
    for seed in range(seeds):
        rng = np.random.default_rng(seed)
        P, N = random_grasp(rng, d, k, spread=0.8)
        cs = ContactSet(P, N, friction=friction)
        res = force_closure(cs)
        if res.rank < cs.wrench_dim:
            continue
        assert res.backend == "nullspace"
        closed, margin = _program_answer(cs)
        assert res.closed == closed, seed
        assert np.isclose(res.margin, margin, atol=1e-6), (seed, res.margin, margin)
        if res.closed:
            n_closed += 1
            assert_closed_certificate(res, cs)
        else:
            n_open += 1
            assert_unresisted_certificate(res, cs)
    assert n_closed >= 5 and n_open >= 5, (n_closed, n_open)


# ==================================================================== rank screen
def test_rank_from_the_gram_matrix_agrees_with_the_svd():
    # well-conditioned W take the Gram-matrix path, ill-conditioned ones the SVD;
    # both must give the SVD's rank and smallest singular value
    from closure.rank import wrench_rank as _rank

    rng = np.random.default_rng(7)
    for scale in (1.0, 1e-2, 1e-4, 1e-8, 0.0):
        W = rng.normal(size=(6, 32))
        W[5] = W[4] + scale * rng.normal(size=32)   # σ_min ≈ scale
        rank, sigma_min, rank_tol = _rank(W)
        sigma = np.linalg.svd(W, compute_uv=False)
        assert rank == int((sigma > 1e-9 * max(1.0, sigma[0])).sum())
        assert sigma_min == pytest.approx(sigma[-1], rel=1e-7, abs=1e-12 * sigma[0])
