"""The direct DAQP backend (solvers/daqp_.py): what the shared backend suite does not pin.

The suite of tests/test_backends.py runs it on every LP and QP with a known
answer; here: the settings it changes and refuses, its warm re-solves, and
the certificates it does and does not give.
"""

import numpy as np
import pytest

import solvers
from solvers import SolverError, Status
from solvers.backend import unbounded_ray

import problems as pb

pytest.importorskip("daqp")


def test_lp_duals_exact_with_the_default_proximal_setting():
    # a random LP with a unique optimum: the one-shot solve passes no H (DAQP's LP mode),
    # the prepared workspace a zero H, which DAQP treats by proximal-point iterations; with
    # DAQP's own eta_prox their duals drift ~1e-6 from the vertex solution, with the
    # backend's 1e-12 both are the planted multipliers to rounding
    c = pb.random_case("LP", 0)
    assert np.allclose(solvers.solve(c.program, "daqp").y, c.y, atol=1e-10)
    assert np.allclose(solvers.prepare(c.program, "daqp").solve().y, c.y, atol=1e-10)
    drift = solvers.prepare(c.program, "daqp", eta_prox=-1.0).solve()  # DAQP's own default
    assert 1e-8 < np.abs(drift.y - c.y).max() < 1e-4


def test_unknown_settings_are_refused_by_name():
    c = pb.random_case("LP", 0)
    for call in (solvers.solve, solvers.prepare):
        with pytest.raises(SolverError, match="unknown DAQP setting.*'nonsense'"):
            call(c.program, "daqp", nonsense=1)


def test_warm_resolves_match_fresh_solves():
    # the prepared solver keeps one DAQP workspace: new q (warm from the last active set),
    # new b and new A nonzeros give the optimum a fresh solve gives, to rounding (both are
    # the same vertex of a unique optimum), within DAQP's primal tolerance 1e-6 of the
    # planted one
    c0 = pb.random_case("LP", 1)
    prep = solvers.prepare(c0.program, "daqp")
    for c, change in ((pb.refresh(c0, 1, "q"), "q"), (pb.refresh(c0, 2, "q"), "q"),
                      (pb.refresh(c0, 3, "b"), "b"), (pb.refresh(c0, 4, "all"), "all")):
        if change == "q":
            got = prep.solve(q=c.program.q)
        elif change == "b":
            got = prep.solve(q=c.program.q, b=c.program.b)
        else:
            got = prep.solve(q=c.program.q, b=c.program.b, A=c.program.A.data.copy())
        fresh = solvers.solve(c.program, "daqp")
        assert got.status is Status.OPTIMAL
        assert np.allclose(got.x, fresh.x, atol=1e-9) and np.allclose(got.y, fresh.y, atol=1e-9)
        assert got.objective == pytest.approx(c.objective, abs=1e-6)
        assert prep.program.A.nnz == c.program.A.nnz
        assert np.array_equal(prep.program.q, c.program.q)  # kept current when read


def test_solve_many_after_a_new_matrix():
    # solve_many(q=rows, A=values): one workspace set up on the new A, then warm re-solves;
    # both rows are planted cases (refresh "q" keeps A and b), so their optima are known
    c0 = pb.random_case("LP", 2)
    ca = pb.refresh(c0, 3, "all")
    cases = [ca, pb.refresh(ca, 6, "q")]
    prep = solvers.prepare(c0.program, "daqp")
    prep.solve(b=ca.program.b)
    got = prep.solve_many(q=np.array([c.program.q for c in cases]), A=ca.program.A.data.copy())
    for c, sol in zip(cases, got):
        assert sol.status is Status.OPTIMAL
        assert sol.objective == pytest.approx(c.objective, abs=1e-6)
        assert np.allclose(sol.x, c.x, atol=1e-5)


def test_infeasible_without_certificate_and_unbounded_with_a_checked_ray():
    # DAQP reports infeasibility without a Farkas vector; an unbounded program gets its
    # ray from a second DAQP solve (the recession LP), accepted only if it checks
    inf = solvers.solve(pb.LP_INFEASIBLE.program, "daqp")
    assert inf.status is Status.INFEASIBLE and inf.y is None and inf.objective == np.inf
    for case in (pb.LP_UNBOUNDED, pb.QP_UNBOUNDED):
        unb = solvers.solve(case.program, "daqp")
        assert unb.status is Status.UNBOUNDED and unb.objective == -np.inf
        assert unb.x is not None and unbounded_ray(case.program, unb.x) is not None


def test_programs_too_large_for_dense_data_are_refused(monkeypatch):
    # the dense translation of an m × n LP has m·n entries of A: refused, by name, under a
    # limit one below that, solved under the default one
    from solvers import daqp_

    c = pb.random_case("LP", 0)
    monkeypatch.setattr(daqp_, "MAX_DENSE_ENTRIES", c.program.m * c.program.n - 1)
    with pytest.raises(SolverError, match="dense data.*MAX_DENSE_ENTRIES"):
        solvers.solve(c.program, "daqp")
    monkeypatch.undo()
    assert solvers.solve(c.program, "daqp").status is Status.OPTIMAL


def test_a_refused_update_changes_nothing():
    # a call whose b has the wrong length raises before any of its data (the good q
    # included) reaches the workspace: the next solve is the original program's
    c = pb.random_case("LP", 0)
    prep = solvers.prepare(c.program, "daqp")
    with pytest.raises(ValueError, match="b"):
        prep.solve(q=c.program.q + 1.0, b=np.ones(c.program.m + 1))
    assert np.array_equal(prep.program.q, c.program.q)
    assert prep.solve().objective == pytest.approx(c.objective, abs=1e-6)


def test_a_program_set_directly_is_the_one_solved():
    c0, c1 = pb.random_case("LP", 0), pb.random_case("LP", 3)
    prep = solvers.prepare(c0.program, "daqp")
    prep.solve()
    prep.program = c1.program
    assert prep.solve().objective == pytest.approx(c1.objective, abs=1e-6)
