"""SciPy's HiGHS: `scipy.optimize.linprog` (method "highs") for LP and
`scipy.optimize.milp` for MILP.

Needs nothing beyond SciPy, at the price of SciPy's per-call overhead
(mostly input checking, more than the solve on small programs); prefer
the ``highs`` backend when highspy is installed. SciPy's HiGHS cannot keep a model between calls, so
`prepare` re-solves from scratch.

Conventions of this backend:

- LP: Zero rows go to ``A_eq``, NonNeg rows to ``A_ub``, variables are free.
  Duals: ``y = -marginals`` (SciPy's marginals are the sensitivities
  ∂objective/∂b, the opposite sign to Clarabel's y). SciPy gives no
  certificates: ``y`` is None for INFEASIBLE and ``x`` None for UNBOUNDED.
- MILP: one ``LinearConstraint`` with ``lb = b`` on Zero rows and ``-inf``
  on NonNeg rows. ``extras["optimal"]`` is True only for a proven optimum
  (to ``mip_rel_gap``, 1e-4 by default; pass ``mip_rel_gap=0`` for an exact
  proof). At a time or node limit with an incumbent, ``x`` is the incumbent
  and the status TIME_LIMIT or ITERATION_LIMIT. ``y`` is None.
- HiGHS's "infeasible or unbounded" is decided by a second solve with zero
  cost: INFEASIBLE when that is infeasible, UNBOUNDED when it is feasible.
- ``iterations``: LP, simplex (or IPM) iterations; MILP, branch-and-bound nodes.
- Options: ``tol`` sets ``primal_feasibility_tolerance`` and
  ``dual_feasibility_tolerance`` (LP only; milp has no tolerance setting),
  ``time_limit``, ``max_iter`` (LP ``maxiter``, MILP ``node_limit``) and
  ``verbose`` (``disp``); anything else goes into SciPy's ``options`` dict,
  which passes names it does not know on to HiGHS with an OptimizeWarning.
"""

from __future__ import annotations

import warnings
from time import perf_counter
from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.optimize import Bounds, LinearConstraint, OptimizeWarning, linprog, milp

from .backend import Backend, build_time, empty_program_answer
from .conic import ConicProgram, ProgramClass
from .errors import SolverError
from .options import native_options
from .solution import Solution, Status

# HiGHS model status codes, as SciPy quotes them in its message
_H_MODEL_ERROR, _H_LOAD_ERROR = 2, 1
_H_UNBOUNDED_OR_INFEASIBLE = 9
_H_OPTIMAL = 7
_H_TIME_LIMIT = 13
_H_BY_CODE = {11: Status.INTERRUPTED, 12: Status.INTERRUPTED, 13: Status.TIME_LIMIT,
              14: Status.ITERATION_LIMIT, 15: Status.UNKNOWN, 16: Status.ITERATION_LIMIT,
              17: Status.INTERRUPTED, 18: Status.UNKNOWN, 19: Status.INTERRUPTED}
_STATUS = {0: Status.OPTIMAL, 1: Status.ITERATION_LIMIT, 2: Status.INFEASIBLE,
           3: Status.UNBOUNDED, 4: Status.NUMERICAL_ERROR}
_TAG = "HiGHS Status "
_FREE = (None, None)


def _highs_code(message):
    """The HiGHS model status code quoted in SciPy's message ("... (HiGHS Status 7: ...)")."""
    message = message or ""
    start = message.find(_TAG)
    if start < 0:
        return None
    start += len(_TAG)
    end = message.find(":", start)
    digits = message[start:end if end >= 0 else None].strip()
    return int(digits) if digits.isdigit() else None


def _status(result):
    """Common status of a linprog/milp result and the HiGHS model status code."""
    if result.status == 0:
        return Status.OPTIMAL, _H_OPTIMAL
    code = _highs_code(result.message)
    if code in (_H_MODEL_ERROR, _H_LOAD_ERROR):
        raise SolverError(f"HiGHS rejected the model: {result.message}", "scipy")
    status = _STATUS.get(result.status, Status.UNKNOWN)
    if result.status == 1 and code == _H_TIME_LIMIT:
        status = Status.TIME_LIMIT
    elif result.status == 4 and code in _H_BY_CODE:
        status = _H_BY_CODE[code]
    return status, code


def _select_rows(A, mask, count):
    """Rows `mask` of the CSC matrix A, as CSC, without scipy's fancy indexing."""
    keep = mask[A.indices]
    cum = np.zeros(A.indices.shape[0] + 1, dtype=A.indptr.dtype)
    np.cumsum(keep, out=cum[1:])
    new_row = np.cumsum(mask, dtype=A.indices.dtype) - 1
    return sp.csc_matrix((A.data[keep], new_row[A.indices[keep]], cum[A.indptr]),
                         shape=(count, A.shape[1]))


def _split(program):
    """(A_ub, b_ub, A_eq, b_eq, zero mask) for linprog."""
    zero = program.row_kind == 0
    n_eq = int(np.count_nonzero(zero))
    A, b = program.A, program.b
    if n_eq == 0:
        return A, b, None, None, zero
    if n_eq == program.m:
        return None, None, A, b, zero
    nonneg = ~zero
    return (_select_rows(A, nonneg, program.m - n_eq), b[nonneg],
            _select_rows(A, zero, n_eq), b[zero], zero)


def _call(fn, *args, **kwargs):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", OptimizeWarning)
        try:
            result = fn(*args, **kwargs)
        except (ValueError, TypeError, RuntimeError, OverflowError) as exc:
            raise SolverError(f"SciPy's HiGHS failed: {exc}", "scipy") from exc
    for w in caught:
        if "Unrecognized options" in str(w.message) or "Unknown" in str(w.message):
            raise SolverError(f"SciPy does not know the option(s): {w.message}", "scipy")
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return result


def _duals(program, zero, ineq, eq):
    """y in the common convention from linprog's marginals (which are −y), rows in order."""
    if eq.size == 0:
        return -ineq
    if ineq.size == 0:
        return -eq
    n_eq = eq.size
    if zero[:n_eq].all():
        return -np.concatenate([eq, ineq])
    y = np.empty(program.m)
    y[~zero] = ineq
    y[zero] = eq
    return np.negative(y, out=y)


def _objective(status, x, fun):
    if status.is_unbounded:
        return -np.inf
    if status.is_infeasible:
        return np.inf
    return float(fun) if x is not None and fun is not None else float("nan")


def _empty_solution(program, t0):
    status, x, y = empty_program_answer(program)
    if program.integer is not None:
        y = None
    return Solution(status=status, x=x, y=y, objective=0.0 if x is not None else np.inf,
                    backend="scipy", build_time=build_time(t0, 0.0), iterations=0,
                    extras={"status": "empty program (no variables)"})


class ScipyBackend(Backend):
    """SciPy's HiGHS: `scipy.optimize.linprog` for LP, `scipy.optimize.milp` for MILP."""

    name = "scipy"
    classes = frozenset({ProgramClass.LP, ProgramClass.MILP})

    def solve(self, program: ConicProgram, options: dict[str, Any]) -> Solution:
        """One linprog or milp call on `program` (two when the status needs settling)."""
        t0 = perf_counter()
        if program.n == 0:
            return _empty_solution(program, t0)
        if program.integer is not None:
            return self._milp(program, options, t0)
        return self._linprog(program, options, t0)

    def _linprog(self, program, options, t0):
        native = native_options("scipy", options)
        A_ub, b_ub, A_eq, b_eq, zero = program.cached("scipy", lambda: _split(program))
        t1 = perf_counter()
        res = _call(linprog, program.q, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq,
                    bounds=_FREE, method="highs", options=native)
        t2 = perf_counter()
        status, code = _status(res)
        extra = 0.0
        if code == _H_UNBOUNDED_OR_INFEASIBLE:
            status, extra = self._decide(program, lambda: linprog(
                np.zeros(program.n), A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq,
                bounds=_FREE, method="highs", options=native).status)
        x = y = None
        if res.x is not None and status in (Status.OPTIMAL, Status.TIME_LIMIT,
                                            Status.ITERATION_LIMIT):
            x = np.asarray(res.x, dtype=float)
        if status is Status.OPTIMAL and res.ineqlin.marginals is not None:
            y = _duals(program, zero, res.ineqlin.marginals, res.eqlin.marginals)
        solve_time = (t2 - t1) + extra
        extras = {"status": res.message, "scipy_status": int(res.status),
                  "objective": res.fun, "crossover_iterations": res.get("crossover_nit")}
        return Solution(
            status=status, x=x, y=y, objective=_objective(status, x, res.fun), backend="scipy",
            build_time=build_time(t0, solve_time), solve_time=solve_time,
            iterations=int(res.nit), extras=extras,
        )

    def _milp(self, program, options, t0):
        native = native_options("scipy_milp", options)
        zero = program.row_kind == 0
        if program.m:
            lower = np.where(zero, program.b, -np.inf)
            constraints = LinearConstraint(program.A, lower, program.b)
        else:
            constraints = None
        integrality = program.integer.astype(np.uint8)
        bounds = Bounds(-np.inf, np.inf)
        t1 = perf_counter()
        res = _call(milp, program.q, integrality=integrality, bounds=bounds,
                    constraints=constraints, options=native)
        t2 = perf_counter()
        status, code = _status(res)
        extra = 0.0
        if code == _H_UNBOUNDED_OR_INFEASIBLE:
            status, extra = self._decide(program, lambda: milp(
                np.zeros(program.n), integrality=integrality, bounds=bounds,
                constraints=constraints, options=native).status)
        x = None
        if res.x is not None and status in (Status.OPTIMAL, Status.TIME_LIMIT,
                                            Status.ITERATION_LIMIT, Status.INTERRUPTED):
            x = np.asarray(res.x, dtype=float)
        solve_time = (t2 - t1) + extra
        extras = {"status": res.message, "scipy_status": int(res.status),
                  "objective": res.fun, "mip_gap": res.mip_gap,
                  "mip_dual_bound": res.mip_dual_bound, "mip_nodes": res.mip_node_count,
                  "optimal": res.status == 0}
        return Solution(
            status=status, x=x, y=None, objective=_objective(status, x, res.fun),
            backend="scipy", build_time=build_time(t0, solve_time), solve_time=solve_time,
            iterations=None if res.mip_node_count is None else int(res.mip_node_count),
            extras=extras,
        )

    @staticmethod
    def _decide(program, feasibility):
        """INFEASIBLE or UNBOUNDED from the status of the zero-cost problem; and its time."""
        t = perf_counter()
        code = _call(feasibility)
        elapsed = perf_counter() - t
        if code == 2:
            return Status.INFEASIBLE, elapsed
        if code == 0:
            return Status.UNBOUNDED, elapsed
        return Status.UNKNOWN, elapsed


BACKEND = ScipyBackend()
