"""The installed backends, their tolerances, and the answer checks of the backend tests."""

import functools
import re

import numpy as np
import pytest

import solvers
from solvers import ProgramClass, SolverError
from solvers.conic import cone_violation

import problems as pb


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


@functools.cache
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


# Checks shared by the tests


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
