"""Clarabel, called through its own Python API (no cvxpy in the path).

Clarabel's standard form is the neutral form, so the translation is the cone
list and the upper triangle of P; duals come back in the common convention.
"""

from __future__ import annotations

from functools import lru_cache

import clarabel
import numpy as np
import scipy.sparse as sp

from .backend import Backend, PreparedSolver, finite_or_none, perf_counter
from .errors import SolverError
from .options import native_options
from .program import SOC, NonNeg, ProgramClass, Zero
from .solution import Solution, Status

_S = clarabel.SolverStatus
_STATUS = {
    _S.Solved: Status.OPTIMAL,
    _S.AlmostSolved: Status.OPTIMAL_INACCURATE,
    _S.PrimalInfeasible: Status.INFEASIBLE,
    _S.AlmostPrimalInfeasible: Status.INFEASIBLE_INACCURATE,
    _S.DualInfeasible: Status.UNBOUNDED,
    _S.AlmostDualInfeasible: Status.UNBOUNDED_INACCURATE,
    _S.MaxIterations: Status.ITERATION_LIMIT,
    _S.MaxTime: Status.TIME_LIMIT,
    _S.NumericalError: Status.NUMERICAL_ERROR,
    _S.InsufficientProgress: Status.NUMERICAL_ERROR,
    _S.CallbackTerminated: Status.INTERRUPTED,
    _S.Unsolved: Status.UNKNOWN,
}
_CONE = {Zero: clarabel.ZeroConeT, NonNeg: clarabel.NonnegativeConeT, SOC: clarabel.SecondOrderConeT}


def _settings(options):
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    for key, value in native_options("clarabel", options).items():
        if not hasattr(settings, key):
            raise SolverError(f"unknown Clarabel setting {key!r}", "clarabel")
        try:
            setattr(settings, key, value)
        except (TypeError, ValueError, OverflowError) as exc:
            raise SolverError(f"bad value for Clarabel setting {key}={value!r}: {exc}",
                              "clarabel") from exc
    return settings


@lru_cache(maxsize=256)
def _zero_P(n):
    return sp.csc_matrix((n, n))


@lru_cache(maxsize=1024)
def _cones(cones):
    return [_CONE[type(c)](c.dim) for c in cones]


def _inputs(program):
    P = program.P_triu
    return (_zero_P(program.n) if P is None else P), _cones(program.cones)


def _solution(program, result, build_time, solve_time):
    status = _STATUS.get(result.status, Status.UNKNOWN)
    x = _vector(result.x, program.n)
    y = _vector(result.z, program.m)
    if status.is_unbounded:
        objective = -np.inf
    elif status.is_infeasible:
        objective = np.inf
    else:
        objective = float(result.obj_val) if x is not None else float("nan")
    return Solution(
        status=status, x=x, y=y, objective=objective, backend="clarabel",
        build_time=build_time, solve_time=solve_time, iterations=int(result.iterations),
        extras={"status": str(result.status), "solver_time": result.solve_time,
                "r_prim": result.r_prim, "r_dual": result.r_dual},
    )


def _vector(values, size):
    arr = np.array(values, dtype=float)
    if arr.shape != (size,) or not np.isfinite(arr).all():
        return finite_or_none(arr, size)
    return arr


class ClarabelBackend(Backend):
    name = "clarabel"
    classes = frozenset({ProgramClass.LP, ProgramClass.QP, ProgramClass.SOCP, ProgramClass.QPSOC})

    def solve(self, program, options):
        t0 = perf_counter()
        settings = _settings(options)
        P, cones = _inputs(program)
        t1 = perf_counter()
        try:
            solver = clarabel.DefaultSolver(P, program.q, program.A, program.b, cones, settings)
            result = solver.solve()
        except Exception as exc:  # Clarabel raises plain exceptions on bad data
            raise SolverError(f"Clarabel failed: {exc}", "clarabel") from exc
        t2 = perf_counter()
        sol = _solution(program, result, 0.0, t2 - t1)
        return _with_build(sol, (t1 - t0) + (perf_counter() - t2))

    def prepare(self, program, options):
        return ClarabelPrepared(self, program, options)


def _with_build(sol, build_time):
    object.__setattr__(sol, "build_time", build_time)
    return sol


class ClarabelPrepared(PreparedSolver):
    """Keeps one Clarabel solver and updates its data in place (Clarabel's `update`).

    Falls back to a new solver when Clarabel refuses updates (after presolve
    removed rows, or with chordal decomposition).
    """

    reuses = True

    def __init__(self, backend, program, options):
        super().__init__(backend, program, options)
        self._settings = _settings(options)
        self._solver = self._new_solver()

    def _new_solver(self):
        P, cones = _inputs(self.program)
        p = self.program
        return clarabel.DefaultSolver(P, p.q, p.A, p.b, cones, self._settings)

    def solve(self, q=None, A=None, b=None, P=None):
        t0 = perf_counter()
        update = {}
        if q is not None or A is not None or b is not None or P is not None:
            new = self.program.with_data(q=q, A=A, b=b, P=P)
            if q is not None:
                update["q"] = new.q
            if b is not None:
                update["b"] = new.b
            if A is not None:
                update["A"] = new.A.data
            if P is not None:
                update["P"] = new.P_triu.data
            self.program = new
        t1 = perf_counter()
        try:
            if update:
                if self._solver.is_data_update_allowed():
                    self._solver.update(**update)
                else:
                    self._solver = self._new_solver()
            result = self._solver.solve()
        except Exception as exc:
            raise SolverError(f"Clarabel failed: {exc}", "clarabel") from exc
        t2 = perf_counter()
        sol = _solution(self.program, result, 0.0, t2 - t1)
        return _with_build(sol, (t1 - t0) + (perf_counter() - t2))


BACKEND = ClarabelBackend()
