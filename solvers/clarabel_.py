"""Clarabel, called through its own Python API (no cvxpy in the path).

Clarabel's standard form is the neutral form, so the translation is the cone
list and the upper triangle of P; duals come back in the common convention.
"""

from __future__ import annotations

import math
from functools import lru_cache
from time import perf_counter
from typing import Any

import clarabel
import numpy as np
import scipy.sparse as sp

from .backend import Backend, PendingPreparedSolver, build_time, finite_or_none
from .conic import SOC, ConicProgram, NonNeg, ProgramClass, Zero, dense_vector
from .errors import SolverError
from .options import native_options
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
_CONE = {Zero: clarabel.ZeroConeT, NonNeg: clarabel.NonnegativeConeT,
         SOC: clarabel.SecondOrderConeT}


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


def _solution(program, result, started, solve_time):
    """The Solution of Clarabel's `result`, timed from `started` (solver calls: `solve_time`)."""
    status = _STATUS.get(result.status, Status.UNKNOWN)
    x = _vector(result.x, program.n)
    y = _vector(result.z, program.m)
    if status is Status.OPTIMAL or status is Status.OPTIMAL_INACCURATE:
        objective = float(result.obj_val) if x is not None else float("nan")
    else:
        objective = (-np.inf if status.is_unbounded else np.inf if status.is_infeasible
                     else float(result.obj_val) if x is not None else float("nan"))
    extras = {"status": str(result.status), "solver_time": result.solve_time,
              "r_prim": result.r_prim, "r_dual": result.r_dual}
    return Solution(status, x, y, objective, "clarabel", build_time(started, solve_time),
                    solve_time, result.iterations, extras)


def _vector(values, size):
    arr = np.array(values)
    if arr.shape != (size,) or arr.dtype != np.float64 or not math.isfinite(arr @ arr):
        return finite_or_none(arr, size)
    return arr


class ClarabelBackend(Backend):
    """Clarabel's interior-point method: LP, QP, SOCP and QP+SOC."""

    name = "clarabel"
    classes = frozenset({ProgramClass.LP, ProgramClass.QP, ProgramClass.SOCP, ProgramClass.QPSOC})
    reuses = True

    def solve(self, program: ConicProgram, options: dict[str, Any]) -> Solution:
        """One Clarabel solve of `program`."""
        t0 = perf_counter()
        settings = _settings(options)
        P, cones = _inputs(program)
        t1 = perf_counter()
        try:
            solver = clarabel.DefaultSolver(P, program.q, program.A, program.b, cones, settings)
            result = solver.solve()
        except Exception as exc:  # Clarabel raises plain exceptions on bad data
            raise SolverError(f"Clarabel failed: {exc}", "clarabel") from exc
        return _solution(program, result, t0, perf_counter() - t1)

    def prepare(self, program: ConicProgram, options: dict[str, Any]) -> ClarabelPrepared:
        """A `ClarabelPrepared` keeping one Clarabel solver for `program`."""
        return ClarabelPrepared(self, program, options)


class ClarabelPrepared(PendingPreparedSolver):
    """Keeps one Clarabel solver and updates its data in place (Clarabel's `update`).

    Falls back to a new solver when Clarabel refuses updates (after presolve
    removed rows, or with chordal decomposition). New data given as numpy
    vectors (q, b, and A as its CSC nonzeros) go to Clarabel without a new
    sparse matrix being built: `program` is brought up to date when read.
    """

    reuses = True

    def __init__(self, backend: Backend, program: ConicProgram, options: dict[str, Any]):
        super().__init__(backend, program, options)
        self._settings = _settings(options)
        self._solver = self._new_solver()

    def _program_set(self, program):
        self._sizes = {"q": program.n, "b": program.m, "A": program.A.nnz}

    def _new_solver(self):
        P, cones = _inputs(self.program)
        p = self.program
        return clarabel.DefaultSolver(P, p.q, p.A, p.b, cones, self._settings)

    def _vector_update(self, q, A, b):
        """Validated copies of new q, b and A's CSC nonzeros, or None unless all are vectors."""
        out = {}
        for key, value in (("q", q), ("b", b), ("A", A)):
            if value is None:
                continue
            size = self._sizes[key]
            if not isinstance(value, np.ndarray) or value.ndim != 1:
                return None
            if (value.dtype != np.float64 or value.shape[0] != size
                    or not math.isfinite(value @ value)):
                value = dense_vector(value, key, size)
            out[key] = np.array(value, dtype=float)
        return out

    def _solve(self, q, A, b, P):
        t0 = perf_counter()
        update = {}
        if q is not None or A is not None or b is not None or P is not None:
            update = self._vector_update(q, A, b) if P is None else None
            if update is None:
                new = self.program.with_data(q=q, A=A, b=b, P=P)
                update = {k: v for k, v in (("q", new.q if q is not None else None),
                                            ("b", new.b if b is not None else None),
                                            ("A", new.A.data if A is not None else None),
                                            ("P", new.P_triu.data if P is not None else None))
                          if v is not None}
                self.program = new
            else:
                self._pending.update(update)
        t1 = perf_counter()
        try:
            if update:
                if self._solver.is_data_update_allowed():
                    # Clarabel converts a list faster than a numpy array
                    self._solver.update(**{k: v.tolist() for k, v in update.items()})
                else:
                    self._solver = self._new_solver()
            result = self._solver.solve()
        except Exception as exc:
            raise SolverError(f"Clarabel failed: {exc}", "clarabel") from exc
        return _solution(self._program, result, t0, perf_counter() - t1)


BACKEND = ClarabelBackend()
