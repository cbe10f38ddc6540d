"""OSQP 1.x (LP and QP), called through its compiled extension.

OSQP's form is ``min ½xᵀPx + qᵀx  s.t.  l ≤ Ax ≤ u``: Zero rows become
``l = u = b``, NonNeg rows ``l = −∞, u = b``. Its multipliers y of
``l ≤ Ax ≤ u`` already follow the common convention (``Px + q + Aᵀy = 0``,
y ≥ 0 where the upper bound is active), and so does its primal
infeasibility certificate (``Aᵀy = 0``, ``bᵀy < 0``, y ≥ 0 on NonNeg rows).

Defaults that differ from OSQP's own: ``eps_abs = eps_rel = 1e-6`` (OSQP's
1e-3 is too loose for exact LP answers; each is kept when the user gives it
or ``tol``), ``polishing = True`` (an active-set refinement that makes LP and
QP answers far more accurate than OSQP's tolerances whenever it succeeds;
``extras["status_polish"]`` says whether it did) and ``verbose = False``.
The deprecated names ``polish`` and ``warm_start`` are accepted for
``polishing`` and ``warm_starting``.

A non-convex P (OSQP's non-convexity error at setup or its ``non convex``
status) raises `SolverError`: P must be positive semidefinite, so this is a
malformed program, not an answer.

The compiled extension of the default algebra (``osqp.OSQP().ext``) is used
directly rather than the ``osqp.OSQP`` wrapper, whose setup runs Python
code (algebra probing, sparse copies and checks) on every call, more than
the solve itself on small programs. OSQP's C code prints its error
messages to stdout even when ``verbose`` is False.
"""

from __future__ import annotations

from time import perf_counter
from typing import Any

import numpy as np
import osqp
import scipy.sparse as sp

from .backend import Backend, PreparedSolver, build_time, finite_or_none
from .conic import ConicProgram, ProgramClass
from .errors import SolverError
from .options import native_options
from .solution import Solution, Status

_ext = osqp.OSQP().ext
_INF = float(_ext.OSQP_INFTY)
_S = osqp.SolverStatus
_STATUS = {
    int(_S.OSQP_SOLVED): Status.OPTIMAL,
    int(_S.OSQP_SOLVED_INACCURATE): Status.OPTIMAL_INACCURATE,
    int(_S.OSQP_PRIMAL_INFEASIBLE): Status.INFEASIBLE,
    int(_S.OSQP_PRIMAL_INFEASIBLE_INACCURATE): Status.INFEASIBLE_INACCURATE,
    int(_S.OSQP_DUAL_INFEASIBLE): Status.UNBOUNDED,
    int(_S.OSQP_DUAL_INFEASIBLE_INACCURATE): Status.UNBOUNDED_INACCURATE,
    int(_S.OSQP_MAX_ITER_REACHED): Status.ITERATION_LIMIT,
    int(_S.OSQP_TIME_LIMIT_REACHED): Status.TIME_LIMIT,
    int(_S.OSQP_SIGINT): Status.INTERRUPTED,
    int(_S.OSQP_UNSOLVED): Status.UNKNOWN,
}
_NON_CVX = int(_S.OSQP_NON_CVX)
_ERRORS = {int(v): k for k, v in _ext.osqp_error_type.__members__.items()}
_SETTING_NAMES = frozenset(k for k in vars(_ext.OSQPSettings) if not k.startswith("_"))
_RENAMED = (("polish", "polishing"), ("warm_start", "warm_starting"))
_DEFAULTS = (("verbose", False), ("eps_abs", 1e-6), ("eps_rel", 1e-6), ("polishing", True))
_EMPTY_P = {}
_NONCVX_MESSAGE = "P is not positive semidefinite (OSQP found the problem non-convex)"


def _settings(options):
    native = native_options("osqp", options)
    for old, new in _RENAMED:
        if old in native:
            value = native.pop(old)
            native.setdefault(new, value)
    for key, value in _DEFAULTS:
        native.setdefault(key, value)
    settings = _ext.OSQPSettings()
    _ext.osqp_set_default_settings(settings)
    for key, value in native.items():
        if key not in _SETTING_NAMES:
            raise SolverError(f"unknown OSQP setting {key!r}", "osqp")
        try:
            setattr(settings, key, value)
        except TypeError as exc:
            raise SolverError(f"bad value {value!r} for OSQP setting {key!r}: {exc}",
                              "osqp") from None
    return settings


_DEFAULT_SETTINGS = []


def _default_settings():
    """`_settings({})`, built once: OSQP copies its settings into every solver it sets up."""
    if not _DEFAULT_SETTINGS:
        _DEFAULT_SETTINGS.append(_settings({}))
    return _DEFAULT_SETTINGS[0]


def _error(code, where):
    try:
        code = int(code)
    except (TypeError, ValueError):
        return SolverError(f"OSQP {where} failed: {code}", "osqp")
    if _ERRORS.get(code) == "OSQP_NONCVX_ERROR":
        return SolverError(_NONCVX_MESSAGE, "osqp")
    return SolverError(f"OSQP {where} failed: {_ERRORS.get(code, code)}", "osqp")


def _empty_p(n):
    P = _EMPTY_P.get(n)
    if P is None:
        P = _EMPTY_P[n] = sp.csc_matrix((n, n))
    return P


def _lower(b, eq):
    """Lower bounds: b on Zero rows (mask `eq`, None when there are none), −∞ elsewhere."""
    lower = np.full(b.shape[0], -_INF)
    if eq is not None:
        lower[eq] = b[eq]
    return lower


def _eq_mask(program):
    eq = program.row_kind == 0
    return eq if eq.any() else None


def _setup(P, q, A, lower, upper, settings):
    try:
        return _ext.OSQPSolver(_ext.CSC(P), q, _ext.CSC(A), lower, upper,
                               A.shape[0], A.shape[1], settings)
    except ValueError as exc:
        raise _error(exc.args[0] if exc.args else exc, "setup") from None
    except Exception as exc:
        raise SolverError(f"OSQP setup failed: {exc}", "osqp") from exc


def _solution(program, solver, started, solve_time):
    """The Solution of OSQP's answer, timed from `started` (solver calls: `solve_time`)."""
    info = solver.info
    code = info.status_val
    if code == _NON_CVX:
        raise SolverError(_NONCVX_MESSAGE, "osqp")
    status = _STATUS.get(code, Status.UNKNOWN)
    result = solver.solution
    if status.is_infeasible:
        x, y, objective = None, finite_or_none(result.prim_inf_cert, program.m), np.inf
    elif status.is_unbounded:
        x, y, objective = finite_or_none(result.dual_inf_cert, program.n), None, -np.inf
    else:
        x = finite_or_none(result.x, program.n)
        y = finite_or_none(result.y, program.m)
        objective = float(info.obj_val) if x is not None else float("nan")
    extras = {"status": info.status, "status_polish": info.status_polish,
              "solver_time": info.run_time, "setup_time": info.setup_time,
              "polish_time": info.polish_time, "prim_res": info.prim_res,
              "dual_res": info.dual_res, "duality_gap": info.duality_gap}
    return Solution(
        status=status, x=x, y=y, objective=objective, backend="osqp",
        build_time=build_time(started, solve_time), solve_time=solve_time,
        iterations=int(info.iter), extras=extras,
    )


class OSQPBackend(Backend):
    """OSQP's ADMM method: LP and QP."""

    name = "osqp"
    classes = frozenset({ProgramClass.LP, ProgramClass.QP})
    reuses = True

    def solve(self, program: ConicProgram, options: dict[str, Any]) -> Solution:
        """One OSQP solve of `program`."""
        t0 = perf_counter()
        settings = _settings(options) if options else _default_settings()
        P = program.P_triu if program.P is not None else _empty_p(program.n)
        lower = program.cached("osqp_lower", lambda: _lower(program.b, _eq_mask(program)))
        t1 = perf_counter()
        solver = _setup(P, program.q, program.A, lower, program.b, settings)
        solver.solve()
        return _solution(program, solver, t0, perf_counter() - t1)

    def prepare(self, program: ConicProgram, options: dict[str, Any]) -> OSQPPrepared:
        """An `OSQPPrepared` keeping one OSQP solver for `program`."""
        return OSQPPrepared(self, program, options)


class OSQPPrepared(PreparedSolver):
    """Keeps one OSQP solver and updates q, l/u, A and P in place.

    New q or b are vector updates (no refactorisation), new A or P values
    refactorise the KKT matrix of the same pattern. OSQP warm-starts each
    solve from the previous solution (its default), except after an answer
    that was not optimal, when it restarts from zero.
    """

    reuses = True

    def __init__(self, backend: Backend, program: ConicProgram, options: dict[str, Any]):
        super().__init__(backend, program, options)
        self._settings = _settings(options)
        self._eq = _eq_mask(program)
        self._solver = self._new_solver(program)
        self._restart = False

    def _new_solver(self, p):
        P = p.P_triu if p.P is not None else _empty_p(p.n)
        return _setup(P, p.q, p.A, _lower(p.b, self._eq), p.b, self._settings)

    def _solve(self, q, A, b, P):
        t0 = perf_counter()
        vec, mat, new = {}, {}, self.program
        if q is not None or A is not None or b is not None or P is not None:
            new = self.program.with_data(q=q, A=A, b=b, P=P)
            if q is not None:
                vec["q"] = new.q
            if b is not None:
                vec["l"] = _lower(new.b, self._eq)
                vec["u"] = new.b
            if A is not None:
                mat["A_x"] = new.A.data
            if P is not None:
                mat["P_x"] = new.P_triu.data
                if new.P_triu.nnz != self.program.P_triu.nnz:
                    self._solver = None
        t1 = perf_counter()
        if self._solver is None:
            self._solver = self._new_solver(new)
            self.program = new
        else:
            self._update(vec, mat)
            self.program = new
            if self._restart:
                self._solver.warm_start(np.zeros(new.n), np.zeros(new.m))
        self._solver.solve()
        sol = _solution(self.program, self._solver, t0, perf_counter() - t1)
        self._restart = not sol.status.is_optimal
        return sol

    def _update(self, vec, mat):
        """Vector, then matrix updates; on failure the solver is rebuilt at the next solve."""
        code = 0
        if vec:
            code = self._solver.update_data_vec(vec.get("q"), vec.get("l"), vec.get("u"))
        if mat and not code:
            code = self._solver.update_data_mat(mat.get("P_x"), None, mat.get("A_x"), None)
        if code:
            self._solver = None
            if "P_x" in mat:
                raise SolverError(f"OSQP rejected the new data ({_ERRORS.get(int(code), code)}); "
                                  "P must stay positive semidefinite", "osqp")
            raise _error(code, "update")


BACKEND = OSQPBackend()
