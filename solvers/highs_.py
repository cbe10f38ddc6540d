"""HiGHS, called through highspy's own API (no cvxpy or scipy in the path).

Solves LP (dual simplex by default), convex QP (HiGHS's active-set QP
solver) and MILP (branch and cut). Translation: free columns, a Zero row
becomes ``b ≤ a·x ≤ b`` and a NonNeg row ``-inf ≤ a·x ≤ b``; P goes in
whole (HiGHS's "square" Hessian format, from which it keeps the lower
triangle).

Conventions of this backend:

- Duals: HiGHS's row duals have the opposite sign to Clarabel's, so
  ``y = -row_dual``. For INFEASIBLE LPs, ``y`` is HiGHS's dual ray in the same
  convention, scaled to ‖y‖∞ = 1 and checked to be a Farkas certificate
  (Aᵀy ≈ 0, bᵀy < 0, y ≥ 0 on NonNeg rows); None when HiGHS has none or it
  fails the check. For UNBOUNDED programs, ``x`` is HiGHS's primal ray
  (scaled and checked likewise), else None. MILP: ``y`` is None.
- HiGHS's "infeasible or unbounded" (mostly from MILP presolve) is decided
  by a second solve of the feasibility problem (zero cost, no P): INFEASIBLE
  when that is infeasible, UNBOUNDED when it is feasible (for a rational
  MILP, a feasible point plus an unbounded relaxation means unbounded);
  ``extras["status"]`` keeps HiGHS's original answer.
- ``iterations``: LP, simplex iterations (plus IPM/PDLP iterations when
  those solvers were chosen); QP, QP-solver iterations; MILP,
  branch-and-bound nodes. The raw counts are in ``extras``. For a MILP the
  common option ``max_iter`` sets ``mip_max_nodes`` (HiGHS's simplex limit
  does not bound a MILP).
- MILP: ``extras["optimal"]`` is True when HiGHS proved optimality to its gap
  tolerances (``mip_rel_gap`` = 1e-4 and ``mip_abs_gap`` = 1e-6 by default;
  pass ``mip_rel_gap=0`` for an exact proof). At a time, node or iteration
  limit with an incumbent, ``x`` is the incumbent and the status the limit.

Output is off unless ``verbose=True``. Instances are `highspy.Highs`, one
per thread and set of options reused across solves; its once-per-process
banner, where highspy prints one, goes to /dev/null (`silence_banner`).
Processes forked after HiGHS has run get its thread pool reset, without
which HiGHS hangs in the child.
"""

from __future__ import annotations

import os
import sys
import threading
from time import perf_counter
from typing import Any

import highspy
import numpy as np

from .backend import Answer, Backend, PreparedSolver, empty_program_answer, recession_program
from .conic import ConicProgram, ProgramClass, cone_violation
from .errors import SolverError
from .options import native_options
from .solution import Solution, Status


def _quiet(make):
    """Call `make()` with file descriptor 1 sent to /dev/null."""
    try:
        sys.stdout.flush()
        saved = os.dup(1)
    except (OSError, ValueError):
        return make()
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.close(null)
        return make()
    finally:
        os.dup2(saved, 1)
        os.close(saved)


_banner_done = False


def silence_banner() -> None:
    """Let highspy print its once-per-process banner into /dev/null now.

    Versions of highspy that print one do so on the first construction of
    a `highspy.Highs`; this backend, and the qpsolvers and cvxpy paths to
    HiGHS, call this before they build one.
    """
    global _banner_done
    if not _banner_done:
        _banner_done = True
        _quiet(highspy.Highs)


_INF = highspy.kHighsInf
_M = highspy.HighsModelStatus
_STATUS = {
    _M.kOptimal: Status.OPTIMAL,
    _M.kInfeasible: Status.INFEASIBLE,
    _M.kUnbounded: Status.UNBOUNDED,
    _M.kUnboundedOrInfeasible: Status.UNKNOWN,
    _M.kIterationLimit: Status.ITERATION_LIMIT,
    _M.kSolutionLimit: Status.ITERATION_LIMIT,
    _M.kTimeLimit: Status.TIME_LIMIT,
    _M.kObjectiveBound: Status.INTERRUPTED,
    _M.kObjectiveTarget: Status.INTERRUPTED,
    _M.kInterrupt: Status.INTERRUPTED,
    _M.kSolveError: Status.NUMERICAL_ERROR,
    _M.kPresolveError: Status.NUMERICAL_ERROR,
    _M.kPostsolveError: Status.NUMERICAL_ERROR,
    _M.kUnknown: Status.UNKNOWN,
    _M.kNotset: Status.UNKNOWN,
}
_STATUS.update({getattr(_M, name): status for name, status in (
    ("kMemoryLimit", Status.UNKNOWN), ("kHighsInterrupt", Status.INTERRUPTED))
    if hasattr(_M, name)})  # statuses of newer highspy versions
_MODEL_ERRORS = (_M.kLoadError, _M.kModelError)
_FEASIBLE = int(highspy.kSolutionStatusFeasible)
_K_ERROR = highspy.HighsStatus.kError
_COLWISE = int(highspy.MatrixFormat.kColwise)
_SQUARE = int(highspy.HessianFormat.kSquare)
_MINIMIZE = int(highspy.ObjSense.kMinimize)
_CERT_TOL = 1e-6


def _after_fork():
    global _local
    _local = threading.local()
    reset = getattr(highspy.Highs, "resetGlobalScheduler", None)  # highspy 1.8 and later
    if reset is not None:
        reset(True)


_local = threading.local()
if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_after_fork)


def _new_highs(native):
    silence_banner()
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    for key, value in native.items():
        if h.setOptionValue(key, value) == _K_ERROR:
            raise SolverError(
                f"HiGHS rejected option {key}={value!r} (unknown name or wrong type/value)",
                "highs")
    return h


def _instance(native):
    """A HiGHS instance with these options, reused per thread while they stay the same.

    `passModel` clears the previous model, basis and solution, so reuse
    changes no answer; it saves HiGHS's costly first-run set-up.
    """
    try:
        key = tuple(sorted(native.items()))
        hash(key)
    except TypeError:
        return _new_highs(native)
    if getattr(_local, "key", None) != key:
        _local.highs = _new_highs(native)
        _local.key = key
    return _local.highs


def _native(program, options):
    """HiGHS settings for these options; for a MILP, ``max_iter`` bounds the B&B nodes."""
    if program.integer is not None and options.get("max_iter") is not None:
        options = dict(options)
        nodes = int(options.pop("max_iter"))
        native = native_options("highs", options)
        native.setdefault("mip_max_nodes", nodes)
        return native
    return native_options("highs", options)


class _Data:
    """The arrays HiGHS's flat `passModel` takes, other than q and b."""

    __slots__ = ("n", "m", "col_lower", "col_upper", "row_lower", "zero", "has_zero",
                 "integrality", "A", "P")

    def __init__(self, program):
        n, m = program.n, program.m
        self.n, self.m = n, m
        self.col_lower = _constant(n, -_INF)
        self.col_upper = _constant(n, _INF)
        self.zero = program.row_kind == 0
        self.has_zero = bool(self.zero.any())
        if self.has_zero:
            self.row_lower = np.where(self.zero, program.b, -_INF)
        else:
            self.row_lower = _constant(m, -_INF)
        if program.integer is None:
            self.integrality = _constant(n, 0, np.int32)
        else:
            self.integrality = program.integer.astype(np.int32)
        self.A = _csc32(program.A)
        self.P = None if program.P is None else _csc32(program.P)

    def pass_to(self, h, q, b, with_P=True):
        A, P = self.A, self.P if with_P else None
        if P is None:
            status = h.passModel(
                self.n, self.m, A[2].shape[0], _COLWISE, _MINIMIZE, 0.0, q,
                self.col_lower, self.col_upper, self.row_lower, b,
                A[0], A[1], A[2], self.integrality)
        else:
            status = h.passModel(
                self.n, self.m, A[2].shape[0], P[2].shape[0], _COLWISE, _SQUARE, _MINIMIZE,
                0.0, q, self.col_lower, self.col_upper, self.row_lower, b,
                A[0], A[1], A[2], P[0], P[1], P[2], self.integrality)
        if status == _K_ERROR:
            raise SolverError("HiGHS refused the model (passModel returned an error)", "highs")


_constants = {}


def _constant(size, value, dtype=np.float64):
    """A shared read-only array filled with `value` (HiGHS copies what it is given)."""
    key = (size, value, dtype)
    arr = _constants.get(key)
    if arr is None:
        if len(_constants) > 256:
            _constants.clear()
        arr = np.full(size, value, dtype=dtype)
        arr.flags.writeable = False
        _constants[key] = arr
    return arr


def _csc32(mat):
    return (mat.indptr.astype(np.int32, copy=False), mat.indices.astype(np.int32, copy=False),
            mat.data)


def _run(h):
    try:
        h.run()
    except Exception as exc:  # highspy raises plain exceptions on internal failures
        raise SolverError(f"HiGHS failed: {exc}", "highs") from exc
    model_status = h.getModelStatus()
    if model_status in _MODEL_ERRORS:
        raise SolverError(f"HiGHS: {h.modelStatusToString(model_status)}", "highs")
    return model_status


def _unit(v):
    v = np.asarray(v, dtype=float)
    scale = float(np.max(np.abs(v), initial=0.0))
    if not np.isfinite(scale) or scale == 0.0:
        return None
    return v / scale


def _farkas(program, ray):
    """y = -ray as a Farkas certificate (Aᵀy = 0, bᵀy < 0, y ≥ 0 on NonNeg), or None."""
    y = _unit(-np.asarray(ray, dtype=float))
    if y is None or y.shape[0] != program.m:
        return None
    nonneg = program.row_kind == 1
    if np.any(y[nonneg] < -_CERT_TOL):
        return None
    y[nonneg] = np.maximum(y[nonneg], 0.0)
    scale_A = 1.0 + float(np.max(np.abs(program.A.data), initial=0.0))
    if np.max(np.abs(program.A.T @ y), initial=0.0) > _CERT_TOL * scale_A:
        return None
    if not program.b @ y < -_CERT_TOL * (1.0 + float(np.max(np.abs(program.b), initial=0.0))):
        return None
    return y


def _ray(program, d):
    """d as a primal ray (A d ∈ -K, P d = 0, qᵀd < 0), scaled to ‖d‖∞ = 1, or None."""
    d = _unit(d)
    if d is None or d.shape[0] != program.n:
        return None
    tol = _CERT_TOL * (1.0 + float(np.max(np.abs(program.A.data), initial=0.0)))
    if cone_violation(-(program.A @ d), program.cones) > tol:
        return None
    if program.P is not None and np.max(np.abs(program.P @ d), initial=0.0) > tol:
        return None
    if not program.q @ d < -_CERT_TOL * (1.0 + float(np.max(np.abs(program.q), initial=0.0))):
        return None
    return d


def _feasibility(program, native):
    """Model status of the feasibility problem (zero cost, no P) on a fresh instance."""
    h = _new_highs(native)
    _Data(program).pass_to(h, np.zeros(program.n), program.b, with_P=False)
    return _run(h), h


class _Raw:
    """What HiGHS returned for one run (read in the solver's time)."""

    __slots__ = ("model_status", "text", "info", "run_time", "solution", "dual_ray",
                 "primal_ray", "decided")

    def __init__(self, h, program, model_status, native):
        self.model_status = model_status
        self.text = h.modelStatusToString(model_status)
        self.info = h.getInfo()
        self.run_time = h.getRunTime()
        self.solution = self.dual_ray = self.primal_ray = self.decided = None
        mip = program.integer is not None
        if model_status == _M.kUnboundedOrInfeasible:
            self.decided, h2 = _feasibility(program, native)
            if self.decided == _M.kInfeasible and not mip:
                self.dual_ray = _ray_of(h2.getDualRay())
            elif self.decided == _M.kOptimal:
                self.primal_ray = _ray_of(h.getPrimalRay())
        elif model_status == _M.kInfeasible:
            if not mip:
                self.dual_ray = _ray_of(h.getDualRay())
        elif model_status == _M.kUnbounded:
            self.primal_ray = _ray_of(h.getPrimalRay())
        elif model_status != _M.kModelEmpty:
            self.solution = h.getSolution()


def _ray_of(answer):
    _, has, ray = answer
    return ray if has else None


def _answer(program, raw):
    """The Answer for what HiGHS returned, `raw` (translation only, no solver calls)."""
    mip = program.integer is not None
    info, model_status = raw.info, raw.model_status
    status = _STATUS.get(model_status, Status.UNKNOWN)
    extras = {"status": raw.text, "objective": info.objective_function_value,
              "solver_time": raw.run_time,
              "simplex_iterations": info.simplex_iteration_count,
              "ipm_iterations": info.ipm_iteration_count}
    x = y = None
    if model_status == _M.kModelEmpty:
        status, x, y = empty_program_answer(program)
    elif model_status == _M.kUnboundedOrInfeasible:
        if raw.decided == _M.kInfeasible:
            status = Status.INFEASIBLE
        elif raw.decided == _M.kOptimal:
            status = Status.UNBOUNDED
        extras["decided_by_feasibility_solve"] = status is not Status.UNKNOWN
    if raw.solution is not None:
        sol = raw.solution
        if sol.value_valid and (status is Status.OPTIMAL
                                or info.primal_solution_status == _FEASIBLE):
            x = np.array(sol.col_value)
        if (not mip and sol.dual_valid and x is not None
                and (status is Status.OPTIMAL or info.dual_solution_status == _FEASIBLE)):
            y = np.negative(sol.row_dual)
    elif status is Status.INFEASIBLE and raw.dual_ray is not None:
        y = _farkas(program, raw.dual_ray)
    elif status is Status.UNBOUNDED and raw.primal_ray is not None:
        x = _ray(program, raw.primal_ray)
    if mip:
        iterations = info.mip_node_count
        extras.update(mip_gap=info.mip_gap, mip_dual_bound=info.mip_dual_bound,
                      mip_nodes=iterations, optimal=model_status == _M.kOptimal)
    elif program.P is not None:
        iterations = info.qp_iteration_count
        extras["qp_iterations"] = iterations
    else:
        iterations = (max(info.simplex_iteration_count, 0) + max(info.ipm_iteration_count, 0)
                      + max(info.pdlp_iteration_count, 0))
    if status.is_unbounded:
        objective = -np.inf
    elif status.is_infeasible:
        objective = np.inf
    elif x is not None:
        objective = info.objective_function_value if model_status != _M.kModelEmpty else 0.0
    else:
        objective = float("nan")
    return Answer(status, x, y, objective, iterations, extras)


class HighsBackend(Backend):
    """HiGHS: dual simplex for LP, its active-set solver for QP, branch and cut for MILP."""

    name = "highs"
    classes = frozenset({ProgramClass.LP, ProgramClass.QP, ProgramClass.MILP})
    reuses = True

    def solve(self, program: ConicProgram, options: dict[str, Any]) -> Solution:
        """One HiGHS solve of `program` (a QP's optimum checked, see `_check_qp`)."""
        t0 = perf_counter()
        native = _native(program, options)
        data = program.cached("highs", lambda: _Data(program))
        t1 = perf_counter()
        h = _instance(native)
        data.pass_to(h, program.q, program.b)
        raw = _Raw(h, program, _run(h), native)
        solve_time = perf_counter() - t1
        answer = _answer(program, raw)
        if program.P is not None and answer.status is Status.OPTIMAL:
            t3 = perf_counter()
            answer = self._check_qp(program, answer, options)
            solve_time += perf_counter() - t3
        return answer.solution("highs", t0, solve_time)

    def _check_qp(self, program, answer, options):
        """Re-examine a QP that HiGHS calls optimal but fails KKT.

        HiGHS's QP solver can report an unbounded QP as optimal, at a huge
        x; the recession LP (`recession_program`) tells UNBOUNDED (with its
        ray) from merely inaccurate.
        """
        res = program.residuals(answer.x, answer.y) if answer.y is not None else {"dual": np.inf}
        scale = 1.0 + float(np.abs(program.q).max(initial=0.0))
        if res["dual"] <= 1e-5 * scale:
            return answer
        ray = self.solve(recession_program(program), {k: v for k, v in options.items()
                                                      if k != "max_iter"})
        if ray.ok and ray.objective < -1e-9:
            return Answer(Status.UNBOUNDED, ray.x, None, -np.inf, answer.iterations,
                          dict(answer.extras, settled="KKT failed; recession LP has a ray"))
        return answer._replace(status=Status.OPTIMAL_INACCURATE,
                               extras=dict(answer.extras, settled="KKT failed; no ray"))

    def prepare(self, program: ConicProgram, options: dict[str, Any]) -> HighsPrepared:
        """A `HighsPrepared` keeping one HiGHS instance for `program`."""
        return HighsPrepared(self, program, options)


class HighsPrepared(PreparedSolver):
    """Keeps one HiGHS instance and changes its data in place.

    New q: `changeColsCost`; new b: `changeRowsBounds`; new P: `passHessian`;
    new A (same pattern): the model is passed again and the previous basis
    restored. HiGHS keeps its basis across cost and bound changes, so LPs
    re-solve from the last basis (warm-started dual/primal simplex).
    """

    reuses = True

    def __init__(self, backend: Backend, program: ConicProgram, options: dict[str, Any]):
        super().__init__(backend, program, options)
        self._native = _native(program, options)
        self._data = _Data(program)
        self._cols = np.arange(program.n, dtype=np.int32)
        self._rows = np.arange(program.m, dtype=np.int32)
        self._h = _new_highs(self._native)
        self._data.pass_to(self._h, program.q, program.b)

    def _solve(self, q, A, b, P):
        t0 = perf_counter()
        changed = q is not None or A is not None or b is not None or P is not None
        data, h = self._data, self._h
        if changed:
            new = self.program.with_data(q=q, A=A, b=b, P=P)
            if b is not None and data.has_zero:
                data.row_lower = np.where(data.zero, new.b, -_INF)
            if A is not None:
                data.A = _csc32(new.A)
            if P is not None:
                data.P = _csc32(new.P)
            self.program = new
        t1 = perf_counter()
        try:
            if A is not None:
                basis = h.getBasis() if new.integer is None else None
                data.pass_to(h, new.q, new.b)
                if basis is not None and basis.valid:
                    h.setBasis(basis)
            elif changed:
                if q is not None and data.n:
                    h.changeColsCost(data.n, self._cols, new.q)
                if b is not None and data.m:
                    h.changeRowsBounds(data.m, self._rows, data.row_lower, new.b)
                if P is not None:
                    Pd = data.P
                    h.passHessian(data.n, Pd[2].shape[0], _SQUARE, Pd[0], Pd[1], Pd[2])
        except SolverError:
            raise
        except Exception as exc:
            raise SolverError(f"HiGHS failed: {exc}", "highs") from exc
        raw = _Raw(h, self.program, _run(h), self._native)
        return _answer(self.program, raw).solution("highs", t0, perf_counter() - t1)


BACKEND = HighsBackend()
