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

from __future__ import annotations

import ctypes
import functools
import itertools
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import problems as pb
import solvers
from solvers import ProgramClass, SolverError, Status
from solvers.program import cone_violation

# ---------------------------------------------------------------------------
# Backends known at collection time
# ---------------------------------------------------------------------------


def _installed():
    try:
        return dict(solvers.available_backends())
    except Exception:  # a backend module still being written: probe names one by one
        names = ["clarabel", "highs", "osqp", "scs", "scipy"]
        try:
            import qpsolvers

            names += [f"qpsolvers:{s}" for s in qpsolvers.available_solvers]
        except ImportError:
            pass
        try:
            import cvxpy

            names += ["cvxpy"] + [f"cvxpy:{s}" for s in cvxpy.installed_solvers()]
        except ImportError:
            pass
        out = {}
        for name in names:
            try:
                out[name] = solvers.get_backend(name).classes
            except Exception:
                pass
        return out


BACKENDS = _installed()
NAMES = sorted(BACKENDS)
CONTINUOUS = (ProgramClass.LP, ProgramClass.QP, ProgramClass.SOCP, ProgramClass.QPSOC)
INTEGER = (ProgramClass.MILP, ProgramClass.MIQP, ProgramClass.MISOCP)
SHARP = (ProgramClass.LP, ProgramClass.MILP)  # optimum a vertex: x as accurate as the value
WITH_SOC = (ProgramClass.SOCP, ProgramClass.QPSOC, ProgramClass.MISOCP)

TOL = {
    # simplex / active set: exact vertices; KKT residuals at 10× HiGHS's default primal
    # and dual feasibility tolerances (1e-7), at which its QP solver stops
    "exact": dict(obj=1e-8, x_lin=1e-8, x_quad=1e-6, x_soc=1e-6, kkt=1e-6),
    # DAQP: active set, but LPs go through proximal-point iterations and its default
    # primal tolerance is 1e-6
    "daqp": dict(obj=1e-6, x_lin=1e-5, x_quad=1e-5, x_soc=1e-5, kkt=1e-5),
    # interior point stopping at gaps and residuals of 1e-8
    "ipm": dict(obj=1e-6, x_lin=1e-6, x_quad=1e-4, x_soc=1e-3, kkt=1e-6),
    # ADMM / augmented Lagrangian: residuals ~1e-4, so x off by up to cond(active rows)
    # times that (the random programs keep cond <= 20)
    "first_order": dict(obj=1e-4, x_lin=1e-3, x_quad=1e-3, x_soc=1e-2, kkt=1e-4),
}
_FAMILY = {
    "highs": "exact", "scipy": "exact", "quadprog": "exact", "daqp": "daqp",
    "clarabel": "ipm", "piqp": "ipm", "ecos": "ipm", "cvxopt": "ipm",
    "osqp": "first_order", "scs": "first_order", "proxqp": "first_order",
}

#: (solver, pattern): a SolverError whose message matches is the backend declaring
#: that it cannot handle the program, and the case is skipped
DECLARED = [
    ("quadprog", r"positive definite"),
    ("scs", r"at least one constraint|m must be a positive integer"),
]


def solver_of(name):
    """The underlying solver of a backend name, lower case ("cvxpy" for cvxpy's choice)."""
    return name.rpartition(":")[2].lower()


def tol(name, sol=None):
    """Tolerances for a backend; for ``cvxpy``, those of the solver cvxpy chose."""
    solver = solver_of(name)
    if solver == "cvxpy" and sol is not None and sol.extras.get("solver"):
        solver = str(sol.extras["solver"]).lower()
    return TOL[_FAMILY.get(solver, "ipm")]


def xtol(t, kind):
    """Tolerance on x (and y) for a program class, from a family's `TOL` entry."""
    return t["x_lin"] if kind in SHARP else t["x_soc"] if kind in WITH_SOC else t["x_quad"]


def scale(*values):
    return max([1.0] + [float(np.max(np.abs(v), initial=0.0)) for v in values])


def _declared(name, exc):
    solver = solver_of(name)
    return any(s == solver and re.search(p, str(exc)) for s, p in DECLARED)


@functools.lru_cache(maxsize=None)
def _outcome(name, case_name):
    try:
        return solvers.solve(pb.BY_NAME[case_name].program, name), None
    except SolverError as exc:
        return None, exc


def solved(name, c):
    """The cached solution of case `c` by backend `name`; skip or fail on SolverError."""
    sol, exc = _outcome(name, c.name)
    if exc is not None:
        if _declared(name, exc):
            pytest.skip(f"{name} declares it cannot handle {c.name}: {exc}")
        pytest.fail(f"{name} raised SolverError on {c.name}: {exc}")
    return sol


def solve_or_skip(name, program, **options):
    try:
        return solvers.solve(program, name, **options)
    except SolverError as exc:
        if _declared(name, exc):
            pytest.skip(f"{name} declares it cannot handle this program: {exc}")
        raise


def pairs(predicate, cases=pb.ALL_CASES):
    return [pytest.param(name, c, id=f"{name}-{c.name}")
            for name in NAMES for c in cases
            if c.kind in BACKENDS[name] and predicate(c)]


def capable(kinds):
    """(name, kind) params: each backend with each of `kinds` it claims."""
    return [pytest.param(name, k, id=f"{name}-{k}") for name in NAMES for k in kinds
            if k in BACKENDS[name]]


def tiny(name):
    """A small OPTIMAL hand-written case of a class the backend claims."""
    for kind in ProgramClass:
        if kind in BACKENDS[name] and pb.first_optimal(kind) is not None:
            return pb.first_optimal(kind)
    pytest.skip(f"{name} claims no class the suite has a case for")


# ---------------------------------------------------------------------------
# Checks shared by the tests
# ---------------------------------------------------------------------------


def own_objective(program, x):
    value = float(program.q @ x)
    if program.P is not None:
        value += 0.5 * float(x @ (program.P.toarray() @ x))
    return value


def check_optimum(name, c, sol, t=None):
    """Status, objective, x and feasibility of `sol` against the known answer of `c`."""
    t = t or tol(name, sol)
    prog = c.program
    assert sol.status.is_optimal, f"{name} on {c.name}: status {sol.status}"
    assert sol.x is not None and sol.x.shape == (prog.n,), f"x = {sol.x!r}"
    assert abs(sol.objective - c.objective) <= t["obj"] * scale(c.objective), \
        f"{name} on {c.name}: objective {sol.objective!r}, expected {c.objective!r}"
    assert abs(own_objective(prog, sol.x) - sol.objective) <= t["obj"] * scale(c.objective), \
        f"{name} on {c.name}: reported objective {sol.objective} is not ½xᵀPx + qᵀx at x"
    primal = prog.residuals(sol.x)["primal"]
    assert primal <= t["kkt"] * scale(prog.b), f"{name} on {c.name}: primal residual {primal}"
    if c.x is not None:
        tx = xtol(t, c.kind)
        err = float(np.max(np.abs(sol.x - c.x), initial=0.0))
        assert err <= tx * scale(c.x), f"{name} on {c.name}: x off by {err}: {sol.x} vs {c.x}"
    if prog.integer is not None:
        xi = sol.x[prog.integer]
        assert np.all(np.abs(xi - np.round(xi)) <= 1e-6), f"{name}: x not integral: {xi}"


def check_duals(name, c, sol, t=None):
    """y in Clarabel's convention: KKT via program.residuals, and the known y where unique."""
    t = t or tol(name, sol)
    prog = c.program
    assert sol.y.shape == (prog.m,), f"y has shape {sol.y.shape}, expected ({prog.m},)"
    res = prog.residuals(sol.x, sol.y)
    sc = scale(prog.q, prog.b, c.objective)
    assert res["dual"] <= t["kkt"] * sc, f"{name} on {c.name}: dual residual {res}"
    assert res["gap"] <= t["kkt"] * sc, f"{name} on {c.name}: duality gap {res}"
    if c.y is not None:
        ty = xtol(t, c.kind)
        err = float(np.max(np.abs(sol.y - c.y), initial=0.0))
        assert err <= ty * scale(c.y), f"{name} on {c.name}: y off by {err}: {sol.y} vs {c.y}"


def check_farkas(name, prog, y, t):
    """y certifies infeasibility: Aᵀy = 0, bᵀy < 0, y ∈ K* (after scaling bᵀy to -1)."""
    by = float(prog.b @ y)
    assert by < -1e-12 * scale(y), f"{name}: certificate has bᵀy = {by} (must be < 0)"
    yn = y / -by
    aty = float(np.max(np.abs(prog.A.T @ yn), initial=0.0))
    assert aty <= t["kkt"] * 10, f"{name}: ‖Aᵀy‖ = {aty} for the certificate {yn}"
    viol = cone_violation(yn, prog.cones, zero_is_free=True)
    assert viol <= t["kkt"] * 10, f"{name}: certificate {yn} is not in K* ({viol})"


def check_ray(name, prog, d, t):
    """d certifies unboundedness: P d = 0, qᵀd < 0, −A d ∈ K (after scaling qᵀd to -1)."""
    qd = float(prog.q @ d)
    assert qd < -1e-12 * scale(d), f"{name}: ray has qᵀd = {qd} (must be < 0)"
    dn = d / -qd
    if prog.P is not None:
        pd = float(np.max(np.abs(prog.P @ dn)))
        assert pd <= t["kkt"] * 10, f"{name}: ray {dn} has ‖P d‖ = {pd}"
    viol = cone_violation(-(prog.A @ dn), prog.cones, zero_is_free=False)
    assert viol <= t["kkt"] * 10, f"{name}: ray {dn} leaves the cone (−A d ∉ K by {viol})"


# ---------------------------------------------------------------------------
# The suite, backend by backend
# ---------------------------------------------------------------------------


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


# ---------------------------------------------------------------------------
# Properties (hypothesis)
# ---------------------------------------------------------------------------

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


# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------


def _flush_c_stdio():
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass


def _no_equivalent(exc, key):
    return isinstance(exc, (ValueError, SolverError)) and key in str(exc) \
        and "no equivalent" in str(exc)


COMMON = [("tol", 1e-7), ("max_iter", 1000), ("time_limit", 10.0), ("verbose", False)]


@pytest.mark.parametrize("key,value", COMMON, ids=[k for k, _ in COMMON])
@pytest.mark.parametrize("name", NAMES)
def test_common_option_accepted(name, key, value):
    c = tiny(name)
    try:
        sol = solvers.solve(c.program, name, **{key: value})
    except (ValueError, SolverError) as exc:
        if _no_equivalent(exc, key):
            pytest.skip(f"{name} declares no equivalent for {key!r}: {exc}")
        raise
    assert sol.status is Status.OPTIMAL, f"{name} with {key}={value}: {sol.status}"
    check_optimum(name, c, sol)


@pytest.mark.parametrize("name", NAMES)
def test_silent_by_default(name, capfd):
    c = tiny(name)
    solved(name, c)  # warm any import-time output out of the way
    capfd.readouterr()
    solvers.solve(c.program, name)
    _flush_c_stdio()
    out, err = capfd.readouterr()
    assert out == "" and err == "", f"{name} printed without verbose: {(out + err)[:300]!r}"


_FIRST_USE = """
import sys
sys.path.insert(0, {tests!r})
import problems, solvers
solvers.solve(problems.BY_NAME[{case!r}].program, {name!r})
"""


@functools.lru_cache(maxsize=None)
def _first_use_outputs():
    """Output of each backend's first solve in a fresh process (banners print only once)."""
    import os
    import subprocess
    import sys
    from concurrent.futures import ThreadPoolExecutor

    tests = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(tests)

    def run(name):
        c = next((pb.first_optimal(k) for k in ProgramClass
                  if k in BACKENDS[name] and pb.first_optimal(k) is not None), None)
        if c is None:
            return name, None
        code = _FIRST_USE.format(tests=tests, case=c.name, name=name)
        done = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True,
                              text=True, timeout=120)
        return name, (done.returncode, done.stdout + done.stderr)

    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(pool.map(run, NAMES))


@pytest.mark.parametrize("name", NAMES)
def test_silent_on_first_use(name):
    result = _first_use_outputs()[name]
    if result is None:
        pytest.skip(f"{name} claims no class the suite has a case for")
    code, output = result
    assert code == 0, output[-2000:]
    assert output == "", f"{name} printed on its first solve without verbose: {output[:300]!r}"


@pytest.mark.parametrize("name", NAMES)
def test_verbose_prints(name, capfd):
    c = tiny(name)
    try:
        sol = solvers.solve(c.program, name, verbose=True)
    except (ValueError, SolverError) as exc:
        if _no_equivalent(exc, "verbose"):
            pytest.skip(f"{name} declares no equivalent for 'verbose': {exc}")
        raise
    _flush_c_stdio()
    out, err = capfd.readouterr()
    assert sol.status is Status.OPTIMAL
    assert out or err, f"{name} printed nothing with verbose=True"


@pytest.mark.parametrize("name", NAMES)
def test_max_iter_one(name):
    c = tiny(name)
    try:
        sol = solvers.solve(c.program, name, max_iter=1)
    except (ValueError, SolverError) as exc:
        if _no_equivalent(exc, "max_iter"):
            pytest.skip(f"{name} declares no equivalent for 'max_iter': {exc}")
        raise
    assert sol.status in (Status.ITERATION_LIMIT, Status.OPTIMAL, Status.OPTIMAL_INACCURATE), \
        f"{name} with max_iter=1: {sol.status}"
    if sol.status is Status.OPTIMAL:
        check_optimum(name, c, sol)


@pytest.mark.parametrize("name", NAMES)
def test_unknown_option_raises(name):
    c = tiny(name)
    with pytest.raises(SolverError, match="not_a_real_option_xyz"):
        solvers.solve(c.program, name, not_a_real_option_xyz=1)


#: per solver, native settings with an invalid value (or type) that the solver rejects
CRASH = {
    "clarabel": [{"direct_solve_method": "nonsense"}, {"max_step_fraction": "nonsense"}],
    "highs": [{"presolve": "nonsense"}],
    "osqp": [{"rho": -1.0}],
    "scs": [{"eps_abs": -1.0}],
    "piqp": [{"eps_abs": -1.0}],
    "proxqp": [{"eps_abs": "nonsense"}],
    "daqp": [{"primal_tol": "nonsense"}],
    "scipy": [{"dual_feasibility_tolerance": "nonsense"}],
}


def _crash_params():
    out = []
    for name in NAMES:
        solver = solver_of(name)
        if solver == "cvxpy":
            continue  # cvxpy's own choice of solver: options depend on the choice
        for i, opts in enumerate(CRASH.get(solver, [])):
            out.append(pytest.param(name, opts, id=f"{name}-{i}"))
    return out


@pytest.mark.parametrize("name,opts", _crash_params())
def test_invalid_native_setting_raises(name, opts):
    c = tiny(name)
    with pytest.raises(SolverError) as info:
        solvers.solve(c.program, name, **opts)
    exc = info.value
    message = str(exc)
    cause = exc.__cause__ or exc.__context__
    if cause is not None and str(cause) and not str(cause).strip().lstrip("-").isdigit():
        # the solver's own message (a bare error code may be translated instead)
        assert str(cause) in message, f"{message!r} does not contain the solver's {str(cause)!r}"
    assert message.strip()


@pytest.mark.parametrize("name", [n for n in NAMES if solver_of(n) == "quadprog"
                                  and ProgramClass.QP in BACKENDS[n]])
def test_quadprog_refuses_singular_p(name):
    with pytest.raises(SolverError, match="positive definite"):
        solvers.solve(pb.QP_SINGULAR.program, name)


# ---------------------------------------------------------------------------
# prepare(): re-solving with new numbers
# ---------------------------------------------------------------------------


def _same(name, a, b, c):
    t = tol(name, b)
    assert a.status is b.status
    assert abs(a.objective - b.objective) <= 2 * t["obj"] * scale(c.objective), \
        f"prepared {a.objective} vs fresh {b.objective}"
    tx = xtol(t, c.kind)
    assert np.max(np.abs(a.x - b.x)) <= 2 * tx * scale(c.x if c.x is not None else b.x)


def _fresh(name, program):
    return solvers.solve(program, name)


@pytest.mark.parametrize("name,kind", capable(CONTINUOUS))
def test_prepare_resolves_like_fresh(name, kind):
    c0 = pb.random_case(kind.value, 0)
    try:
        prep = solvers.prepare(c0.program, name)
    except SolverError as exc:
        if _declared(name, exc):
            pytest.skip(f"{name}: {exc}")
        raise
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


# ---------------------------------------------------------------------------
# PreparedPool: idle prepared solvers lent to one caller at a time
# ---------------------------------------------------------------------------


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
