"""Every installed backend against programs with known answers (tests/problems.py).

The backends are whatever `solvers.available_backends()` reports at collection
time; each is run on every program of the suite whose class it claims.
Tolerances depend on the algorithm family (see `TOL`): simplex and active-set
solvers are exact to rounding, interior-point solvers to their 1e-8 default
gap, first-order solvers (OSQP, SCS, ProxQP) only to about 1e-4. Where the
objective grows only quadratically away from the optimum, x is determined to
about the square root of the objective's accuracy: on an SOC boundary a
tangential step ε off the optimum raises the gap sᵀy by only O(ε²), so an
interior-point solver stopping at a gap of 1e-8 leaves x and y off by up to
~1e-4 (``x_soc``); QPs land closer (``x_quad``). The KKT residuals, checked
separately, stay at the solver's tolerance.
"""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import solvers
from solvers import ProgramClass, SolverError, Status

import problems as pb
from backend_checks import (
    BACKENDS,
    CONTINUOUS,
    INTEGER,
    NAMES,
    TOL,
    _declared,
    _outcome,
    capable,
    check_duals,
    check_farkas,
    check_optimum,
    check_ray,
    own_objective,
    pairs,
    scale,
    solve_or_skip,
    solved,
    tiny,
    tol,
    xtol,
)

# =========================================================== The suite, backend by backend


def test_suite_is_consistent():
    """The planted answers satisfy the KKT conditions (own check, no solver involved)."""
    for c in pb.ALL_CASES:
        prog = c.program
        A, P = prog.A.toarray(), (prog.P.toarray() if prog.P is not None else None)
        if c.status is Status.OPTIMAL and c.x is not None:
            assert pb.feasible(A, prog.b, prog.cones, c.x), c.name
            assert abs(own_objective(prog, c.x) - c.objective) < 1e-12 * scale(c.objective), c.name
        if c.status is Status.OPTIMAL and c.x is not None and c.y is not None:
            grad = prog.q + A.T @ c.y + (P @ c.x if P is not None else 0.0)
            assert np.max(np.abs(grad), initial=0.0) < 1e-12 * scale(prog.q, c.y), c.name
            s = prog.b - A @ c.x
            assert abs(s @ c.y) < 1e-12 * scale(prog.b, c.y), c.name
            start = 0
            for cone in prog.cones:
                yb = c.y[start:start + cone.dim]
                if isinstance(cone, solvers.NonNeg):
                    assert np.all(yb >= 0), c.name
                elif isinstance(cone, solvers.SOC):
                    assert yb[0] >= np.linalg.norm(yb[1:]) - 1e-12, c.name
                start += cone.dim
        if c.status is Status.INFEASIBLE and c.certificate is not None:
            check_farkas(c.name, prog, c.certificate, TOL["exact"])
        if c.status is Status.UNBOUNDED:
            check_ray(c.name, prog, c.certificate, TOL["exact"])


@pytest.mark.parametrize("name,c", pairs(lambda c: True))
def test_status(name, c):
    sol = solved(name, c)
    assert sol.status is c.status, f"{name} on {c.name}: got {sol.status}, expected {c.status}"


@pytest.mark.parametrize("name,c", pairs(lambda c: c.status is Status.OPTIMAL))
def test_optimum(name, c):
    check_optimum(name, c, solved(name, c))


@pytest.mark.parametrize("name,c", pairs(lambda c: c.status is Status.OPTIMAL))
def test_duals(name, c):
    sol = solved(name, c)
    if c.kind in INTEGER:
        assert sol.y is None, f"{name}: a mixed-integer program has no duals, got {sol.y}"
        return
    if not solvers.get_backend(name).duals:
        assert sol.y is None
        pytest.skip(f"{name} declares it returns no duals")
    assert sol.status.is_optimal, f"{name} on {c.name}: status {sol.status}"
    assert sol.y is not None, f"{name} claims duals but returned y = None on {c.name}"
    check_duals(name, c, sol)


@pytest.mark.parametrize("name,c", pairs(lambda c: c.status is not Status.OPTIMAL))
def test_certificate(name, c):
    sol = solved(name, c)
    assert sol.status is c.status, f"{name} on {c.name}: got {sol.status}, expected {c.status}"
    if c.status is Status.INFEASIBLE:
        assert sol.objective == np.inf, f"objective of an infeasible program: {sol.objective}"
        if sol.y is not None:
            check_farkas(name, c.program, sol.y, tol(name, sol))
    else:
        assert sol.objective == -np.inf, f"objective of an unbounded program: {sol.objective}"
        if sol.x is not None:
            check_ray(name, c.program, sol.x, tol(name, sol))


@pytest.mark.parametrize("name", NAMES)
def test_solution_fields(name):
    c = tiny(name)
    sol = solved(name, c)
    assert isinstance(sol, solvers.Solution)
    assert isinstance(sol.status, Status)
    assert sol.backend.lower() == name.lower()
    assert sol.build_time >= 0 and sol.solve_time >= 0
    assert sol.iterations is None or int(sol.iterations) >= 0
    assert isinstance(sol.extras, dict)


@pytest.mark.parametrize("c", pb.RANDOM_CASES, ids=lambda c: c.name)
def test_random_backends_agree(c):
    got = {}
    for name in NAMES:
        if c.kind in BACKENDS[name]:
            sol, exc = _outcome(name, c.name)
            if sol is not None and sol.status.is_optimal:
                got[name] = sol
    if len(got) < 2:
        pytest.skip("fewer than two backends solve this class")
    for (n1, s1), (n2, s2) in itertools.combinations(got.items(), 2):
        allowed = (tol(n1, s1)["obj"] + tol(n2, s2)["obj"]) * scale(c.objective)
        assert abs(s1.objective - s2.objective) <= allowed, \
            f"{n1} ({s1.objective}) and {n2} ({s2.objective}) disagree on {c.name}"


# ================================================================= Properties (hypothesis)

LP_NAMES = [n for n in NAMES if ProgramClass.LP in BACKENDS[n]]


@pytest.mark.parametrize("name", LP_NAMES)
@settings(max_examples=4, deadline=None, derandomize=True, database=None)
@given(seed=st.integers(0, 10_000), alpha=st.floats(0.25, 8.0))
def test_scaling_q_scales_lp(name, seed, alpha):
    # With (x*, y*) optimal for q, (x*, α y*) satisfies the KKT conditions for α q
    # (α q + Aᵀ(α y*) = 0, α y* ∈ K*, complementarity unchanged): the optimum
    # moves to α·(qᵀx*) and x* stays optimal (and unique when it was).
    c = pb.random_case("LP", seed)
    scaled = c.program.with_data(q=alpha * c.program.q)
    sol = solve_or_skip(name, scaled)
    t = tol(name, sol)
    assert sol.status is Status.OPTIMAL, f"{name}: {sol.status}"
    assert abs(sol.objective - alpha * c.objective) <= t["obj"] * scale(alpha * c.objective)
    assert np.max(np.abs(sol.x - c.x)) <= t["x_lin"] * scale(c.x)
    if sol.y is not None:
        assert np.max(np.abs(sol.y - alpha * c.y)) <= t["x_lin"] * scale(alpha * c.y)


def _richest(name):
    for kind in (ProgramClass.QPSOC, ProgramClass.SOCP, ProgramClass.QP, ProgramClass.LP):
        if kind in BACKENDS[name]:
            return kind
    return None


PERM_NAMES = [n for n in NAMES if _richest(n) is not None]


@pytest.mark.parametrize("name", PERM_NAMES)
@settings(max_examples=4, deadline=None, derandomize=True, database=None)
@given(seed=st.integers(0, 10_000), data=st.data())
def test_permuting_cones_keeps_optimum(name, seed, data):
    # Reordering the cones (and their rows of A and b) describes the same feasible
    # set and cost: optimum and x are unchanged, y is permuted with the rows.
    kind = _richest(name)
    c = pb.random_case(kind.value, seed)
    order = data.draw(st.permutations(range(len(c.program.cones))))
    p = pb.reorder(c, order)
    sol = solve_or_skip(name, p.program)
    check_optimum(name, p, sol)
    if sol.y is not None:
        check_duals(name, p, sol)


# ================================================== prepare(): re-solving with new numbers


def _same(name, a, b, c):
    t = tol(name, b)
    assert a.status is b.status
    assert abs(a.objective - b.objective) <= 2 * t["obj"] * scale(c.objective), \
        f"prepared {a.objective} vs fresh {b.objective}"
    tx = xtol(t, c.kind)
    assert np.max(np.abs(a.x - b.x)) <= 2 * tx * scale(c.x if c.x is not None else b.x)


def _fresh(name, program):
    return solvers.solve(program, name)


def _prepared_or_skip(name, program):
    try:
        return solvers.prepare(program, name)
    except SolverError as exc:
        if _declared(name, exc):
            pytest.skip(f"{name}: {exc}")
        raise


@pytest.mark.parametrize("name,kind", capable(CONTINUOUS))
def test_prepare_resolves_like_fresh(name, kind):
    c0 = pb.random_case(kind.value, 0)
    prep = _prepared_or_skip(name, c0.program)
    assert isinstance(prep, solvers.PreparedSolver)
    check_optimum(name, c0, prep.solve())
    check_optimum(name, c0, prep.solve())  # a second solve without new data

    cq = pb.refresh(c0, 1, "q")  # new q only
    s = prep.solve(q=cq.program.q)
    check_optimum(name, cq, s)
    _same(name, s, _fresh(name, cq.program), cq)

    if cq.program.P is None:
        cb = pb.refresh(cq, 2, "b")  # new b only (q unchanged: LP / SOCP)
        s = prep.solve(b=cb.program.b)
        check_optimum(name, cb, s)
        _same(name, s, _fresh(name, cb.program), cb)
    else:
        # new b only for a strongly convex QP: feasible since x* + δ satisfies it,
        # bounded since P ≻ 0; its optimum is unknown, compared with a fresh solve
        delta = np.random.default_rng(5).normal(size=cq.program.n) * 0.1
        b_new = cq.program.b + cq.program.A @ delta
        s = prep.solve(b=b_new)
        fresh = _fresh(name, cq.program.with_data(b=b_new))
        assert fresh.status is Status.OPTIMAL
        _same(name, s, fresh, pb.Case("qp_b", cq.program, Status.OPTIMAL, fresh.objective, None))

    ca = pb.refresh(cq, 3, "all")  # new A (same pattern), b, q and P
    s = prep.solve(q=ca.program.q, b=ca.program.b, A=ca.program.A,
                   P=ca.program.P)
    check_optimum(name, ca, s)
    _same(name, s, _fresh(name, ca.program), ca)

    cv = pb.refresh(ca, 4, "all")  # A given as its vector of CSC nonzeros
    assert cv.program.A.nnz == ca.program.A.nnz
    s = prep.solve(q=cv.program.q, b=cv.program.b, A=cv.program.A.data,
                   P=cv.program.P)
    check_optimum(name, cv, s)
    _same(name, s, _fresh(name, cv.program), cv)


@pytest.mark.parametrize("name,kind", capable((ProgramClass.LP, ProgramClass.SOCP)))
def test_prepared_solve_many_is_one_solve_per_row(name, kind):
    # three planted cases sharing A and b, differing in q (refresh "q" keeps A, b and
    # P): solve_many(q=rows) answers each as a fresh solve does; then, after a new A
    # given as CSC nonzeros, row by row like solve(q=..., A=...) then solve(q=...)
    c0 = pb.random_case(kind.value, 0)
    cases = [c0, pb.refresh(c0, 1, "q"), pb.refresh(c0, 2, "q")]
    prep = _prepared_or_skip(name, c0.program)
    sols = prep.solve_many(q=np.array([c.program.q for c in cases]))
    assert len(sols) == 3
    for c, s in zip(cases, sols):
        check_optimum(name, c, s)
    ca = pb.refresh(c0, 3, "all")  # new A, b and q: b set first, then A with the rows
    later = [ca, pb.refresh(ca, 5, "q")]
    prep.solve(b=ca.program.b)
    sols = prep.solve_many(q=np.array([c.program.q for c in later]), A=ca.program.A.data)
    for c, s in zip(later, sols):
        check_optimum(name, c, s)


def test_prepared_solve_many_refuses_bad_rows():
    prep = solvers.prepare(pb.random_case("LP", 0).program, "clarabel")
    n, m = prep.program.n, prep.program.m
    for kwargs, word in (({}, "exactly one"), ({"q": np.zeros((2, n)), "b": np.zeros((2, m))},
                                                "exactly one"),
                         ({"q": np.zeros(n)}, "array, got shape"), ({"q": np.zeros((2, n + 1))},
                                                                   "array, got shape"),
                         ({"b": np.full((1, m), np.nan)}, "finite"), ({"q": [["x"] * n]}, "q")):
        with pytest.raises(ValueError, match=word):
            prep.solve_many(**kwargs)


@pytest.mark.parametrize("name", [n for n in NAMES if ProgramClass.MILP in BACKENDS[n]])
def test_prepare_milp_new_costs(name):
    c = pb.MILP_KNAPSACK
    prep = solvers.prepare(c.program, name)
    check_optimum(name, c, prep.solve())
    # New item values (9, 14, 7, 12, 4), weights (5, 6, 4, 3, 2), capacity 10: by hand
    # items {2, 4} (weight 9) are worth 26, beating {1, 4, 5} (25) and {3, 4, 5} (23);
    # the enumeration below confirms it.
    values = np.array([9.0, 14, 7, 12, 4])
    prog = c.program
    best, arg, count = pb.enumerate_integer(-values, prog.A.toarray(), prog.b, prog.cones,
                                            [(0, 1)] * 5)
    assert best == -26 and count == 1 and np.array_equal(arg, [0, 1, 0, 1, 0])
    new = pb.Case("knapsack_new_values", prog.with_data(q=-values), Status.OPTIMAL, best, arg)
    s = prep.solve(q=-values)
    check_optimum(name, new, s)
    _same(name, s, _fresh(name, new.program), new)


def test_clarabel_prepared_vector_update_keeps_program_current():
    # New q, b and A nonzeros given as numpy vectors skip the sparse rebuild; the
    # prepared program still reports them when read, and bad vectors are refused.
    c0 = pb.random_case("LP", 0)
    prep = solvers.prepare(c0.program, "clarabel")
    cv = pb.refresh(c0, 4, "all")
    values = cv.program.A.data.copy()
    s = prep.solve(q=cv.program.q.copy(), b=cv.program.b.copy(), A=values)
    check_optimum("clarabel", cv, s)
    values[:] = 0.0  # the caller's array is not kept
    assert np.array_equal(prep.program.A.data, cv.program.A.data)
    assert np.array_equal(prep.program.q, cv.program.q)
    assert np.array_equal(prep.program.A.indices, c0.program.A.indices)
    with pytest.raises(ValueError, match="A"):
        prep.solve(A=np.full(cv.program.A.nnz, np.nan))
    with pytest.raises(ValueError, match="A"):
        prep.solve(A=np.ones(cv.program.A.nnz + 1))


# ======================== PreparedPool: idle prepared solvers lent to one caller at a time


def test_prepared_pool_lends_each_solver_once():
    pool = solvers.PreparedPool(size=2, per_key=2)
    a, b, c = object(), object(), object()
    assert pool.take("k") is None
    pool.give("k", a)
    pool.give("k", b)
    pool.give("k", c)  # over per_key: dropped
    assert len(pool) == 2
    first, second = pool.take("k"), pool.take("k")
    assert {id(first), id(second)} == {id(a), id(b)}
    assert pool.take("k") is None and len(pool) == 0


def test_prepared_pool_drops_least_recent_keys():
    pool = solvers.PreparedPool(size=2, per_key=1)
    pool.give("a", 1)
    pool.give("b", 2)
    pool.give("a", 3)  # "a" is full; it becomes the most recent key
    pool.give("c", 4)  # over size: "b" goes
    assert pool.take("b") is None
    assert pool.take("a") == 1 and pool.take("c") == 4
    pool.give("a", 5)
    pool.clear()
    assert len(pool) == 0 and pool.take("a") is None


def test_prepared_pool_is_empty_in_a_forked_child():
    import os

    if not hasattr(os, "fork"):
        pytest.skip("no fork on this platform")
    pool = solvers.PreparedPool()
    pool.give("k", "solver")
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - runs in the child
        os.write(w, b"1" if len(pool) == 0 and pool.take("k") is None else b"0")
        os._exit(0)
    os.close(w)
    assert os.read(r, 1) == b"1"
    os.waitpid(pid, 0)
    assert pool.take("k") == "solver"
