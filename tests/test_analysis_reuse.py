"""Tests of closure.analysis: prepared Clarabel solvers reused per program structure.

Every expected value is derived by hand in the comment beside it. Every
answer's certificate is re-checked here, independently of the library
(tests/closure_checks.py rebuilds wrenches and cones from docs/conventions.md).
"""

import numpy as np
import pytest

import solvers
from closure import analysis, force_closure, solving
from closure.programs import margin_program
from solvers import SolverError

from closure_checks import assert_closed_certificate, assert_unresisted_certificate, make_grasp


# ========================================================= reused (pooled) solvers
def _fresh_margin(cs, cone, **settings):
    """The margin program of `cs` solved by a new Clarabel solver."""
    _, g = analysis.setup(cs, cone)
    basis, W = g.basis, g.W
    return solvers.solve(margin_program(W, basis), "clarabel", **settings)


@pytest.mark.parametrize("cone", [8, "exact"])
def test_pooled_solver_answers_as_a_fresh_one_on_grasps_of_one_structure(cone):
    # Twelve grasps of 4 hard contacts share one pattern, so after the first they are
    # solved by the pooled solver, updated with only the new A. With the pool's
    # settings its answer equals a fresh solver's with the same settings to the
    # last bit, whichever grasp made it, and matches Clarabel's defaults to tolerance.
    solving.MARGIN_POOL.clear()
    grasps = [make_grasp(seed, 3, 4, 0.5) for seed in range(12)]
    for cs in grasps + grasps[::-1]:
        res = force_closure(cs, cone=cone)
        if res.solution is None:
            continue
        assert res.backend == "clarabel"
        fresh = _fresh_margin(cs, cone, **solving.FAST_SETTINGS["clarabel"])
        assert res.solution.status is fresh.status
        np.testing.assert_array_equal(res.solution.x, fresh.x)
        np.testing.assert_array_equal(res.solution.y, fresh.y)
        default = _fresh_margin(cs, cone)
        if default.status.is_optimal and res.solution.status.is_optimal:
            assert np.isclose(res.solution.x[-1], default.x[-1], atol=1e-6)
        if res.closed:
            assert_closed_certificate(res, cs)
        else:
            assert_unresisted_certificate(res, cs)
    assert len(solving.MARGIN_POOL) == 1


def test_pool_is_keyed_by_structure_and_options():
    solving.MARGIN_POOL.clear()
    force_closure(make_grasp(1, 3, 4, 0.5), cone=8)
    force_closure(make_grasp(2, 3, 4, 0.5), cone=8)
    assert len(solving.MARGIN_POOL) == 1
    force_closure(make_grasp(3, 3, 5, 0.5), cone=8)       # another contact count
    force_closure(make_grasp(4, 3, 4, 0.5), cone=6)       # another edge count
    force_closure(make_grasp(5, 3, 4, 0.5), cone=8, max_iter=50)  # other settings
    assert len(solving.MARGIN_POOL) == 4
    force_closure(make_grasp(6, 3, 4, 0.5), cone=8, solver="highs")  # no pooling
    assert len(solving.MARGIN_POOL) == 4


def test_pooled_solver_is_never_shared_between_threads():
    # Eight threads decide the same 24 grasps at once; each takes a solver out of the
    # pool for the length of one solve, so the answers equal the serial ones exactly.
    import concurrent.futures

    grasps = [make_grasp(seed, 3, 4, 0.5) for seed in range(24)]
    serial = [force_closure(cs, cone=8) for cs in grasps]
    lent = []
    real_take = solving.MARGIN_POOL.take

    def take(key):
        prepared = real_take(key)
        assert prepared is None or all(prepared is not other for other in lent)
        if prepared is not None:
            lent.append(prepared)
        return prepared

    def give(key, prepared):
        if prepared in lent:
            lent.remove(prepared)
        real_give(key, prepared)

    real_give = solving.MARGIN_POOL.give
    solving.MARGIN_POOL.take, solving.MARGIN_POOL.give = take, give
    try:
        with concurrent.futures.ThreadPoolExecutor(8) as pool:
            for _ in range(3):
                threaded = list(pool.map(lambda cs: force_closure(cs, cone=8), grasps))
                for a, b in zip(serial, threaded):
                    assert a.closed == b.closed and a.margin == b.margin
    finally:
        del solving.MARGIN_POOL.take, solving.MARGIN_POOL.give


def test_pooled_solver_failure_falls_back_to_a_fresh_solve(monkeypatch):
    # A reused solver that raises is dropped (not returned to the pool) and the
    # grasp is decided by a fresh solve.
    solving.MARGIN_POOL.clear()
    cs = make_grasp(1, 3, 4, 0.5)
    expected = force_closure(cs, cone=8)
    key_count = len(solving.MARGIN_POOL)

    def broken(key):
        raise SolverError("reused solver broke", "clarabel")
    monkeypatch.setattr(solving.MARGIN_POOL, "take", broken)
    res = force_closure(cs, cone=8)
    assert res.closed == expected.closed
    assert np.isclose(res.margin, expected.margin, atol=1e-6)
    assert len(solving.MARGIN_POOL) == key_count
