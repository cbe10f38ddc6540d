"""SCS 3 (LP, QP, SOCP, QP+SOC), called through its own Python API.

SCS's form is the neutral form with the cones in the fixed order Zero,
NonNeg, SOC (``{"z": m0, "l": m1, "q": [k1, ...]}``): programs whose rows
come in another order are permuted on the way in and y, s un-permuted on
the way out. SCS's y follows the common convention, its infeasibility
certificate is y with ``Aᵀy ≈ 0``, ``bᵀy = −1``, y ∈ K*, and its unboundedness
certificate is a ray x with ``qᵀx = −1`` (``extras["s"]`` holds the slack).

Defaults that differ from SCS's own: ``eps_abs = eps_rel = 1e-7`` (SCS's
1e-4 is too loose for this toolkit; each is kept when the user gives it or
``tol``), ``linear_solver = "qdldl"`` (SCS's "auto" picks MKL Pardiso when
present, slower on small programs) and ``verbose = False``.

SCS's ``*_inaccurate`` answers are unchecked best guesses made when it hits
``max_iters`` or ``time_limit_secs``; they are reported as ITERATION_LIMIT or
TIME_LIMIT (with the iterate as x, y), SCS's guess being in
``extras["status"]``.
"""

from __future__ import annotations

from time import perf_counter
from typing import Any

import numpy as np
import scipy.sparse as sp
import scs

from .backend import Backend, PreparedSolver, build_time, finite_or_none
from .conic import ConicProgram, NonNeg, ProgramClass, Zero
from .errors import SolverError
from .options import native_options
from .solution import Solution, Status

_STATUS = {
    scs.SOLVED: Status.OPTIMAL,
    scs.SOLVED_INACCURATE: Status.OPTIMAL_INACCURATE,
    scs.INFEASIBLE: Status.INFEASIBLE,
    scs.INFEASIBLE_INACCURATE: Status.INFEASIBLE_INACCURATE,
    scs.UNBOUNDED: Status.UNBOUNDED,
    scs.UNBOUNDED_INACCURATE: Status.UNBOUNDED_INACCURATE,
    scs.INDETERMINATE: Status.NUMERICAL_ERROR,
    scs.FAILED: Status.NUMERICAL_ERROR,
    scs.SIGINT: Status.INTERRUPTED,
    scs.UNFINISHED: Status.UNKNOWN,
}
_INACCURATE = frozenset({scs.SOLVED_INACCURATE, scs.INFEASIBLE_INACCURATE,
                         scs.UNBOUNDED_INACCURATE})
_DEFAULTS = (("verbose", False), ("eps_abs", 1e-7), ("eps_rel", 1e-7), ("linear_solver", "qdldl"))


def _settings(options):
    native = native_options("scs", options)
    for key, value in _DEFAULTS:
        native.setdefault(key, value)
    return native


class _Layout:
    """The program's rows in SCS's cone order, and SCS's cone dictionary.

    `perm` is None when the rows already are in order; otherwise row i of
    SCS's A is row perm[i] of the program's, and `amap` maps SCS's CSC
    nonzeros to the program's.
    """

    __slots__ = ("perm", "amap", "indices", "cone")

    def __init__(self, program):
        if program.m == 0:
            raise SolverError("SCS needs at least one constraint row (m = 0)", "scs")
        z = l = 0
        q = []
        for c in program.cones:
            if isinstance(c, Zero):
                z += c.dim
            elif isinstance(c, NonNeg):
                l += c.dim
            else:
                q.append(c.dim)
        cone = {}
        if z:
            cone["z"] = z
        if l:
            cone["l"] = l
        if q:
            cone["q"] = q
        self.cone = cone
        self.perm = perm = program.canonical_order
        self.amap = self.indices = None
        if perm is not None:
            A = program.A
            inv = np.empty_like(perm)
            inv[perm] = np.arange(perm.shape[0])
            rows = inv[A.indices]
            cols = np.repeat(np.arange(A.shape[1]), np.diff(A.indptr))
            self.amap = np.lexsort((rows, cols))
            self.indices = rows[self.amap]

    def A(self, A):
        if self.perm is None:
            return A
        out = sp.csc_matrix((A.data[self.amap], self.indices, A.indptr), shape=A.shape)
        out.has_sorted_indices = True
        return out

    def b(self, b):
        return b if self.perm is None else b[self.perm]

    def unpermute(self, v):
        if self.perm is None or v is None:
            return v
        out = np.empty_like(v)
        out[self.perm] = v
        return out

    def data(self, program):
        return {"A": self.A(program.A), "b": self.b(program.b), "c": program.q,
                "P": program.P_triu}


def _new_scs(data, cone, settings):
    try:
        return scs.SCS(data, cone, **settings)
    except (TypeError, ValueError) as exc:
        raise SolverError(f"SCS setup failed: {exc}", "scs") from None
    except Exception as exc:
        raise SolverError(f"SCS setup failed: {exc}", "scs") from exc


def _run(solver, **warm):
    try:
        return solver.solve(**warm)
    except Exception as exc:
        raise SolverError(f"SCS failed: {exc}", "scs") from exc


def _status(info):
    code = info["status_val"]
    if code in _INACCURATE:
        text = info["status"]
        if "max_iters" in text:
            return Status.ITERATION_LIMIT
        if "time_limit" in text:
            return Status.TIME_LIMIT
    return _STATUS.get(code, Status.UNKNOWN)


def _solution(program, layout, result, started, solve_time):
    """The Solution of SCS's `result`, timed from `started` (solver calls: `solve_time`)."""
    info = result["info"]
    status = _status(info)
    x = finite_or_none(result["x"], program.n)
    y = finite_or_none(layout.unpermute(result["y"]), program.m)
    if status.is_infeasible:
        x, objective = None, np.inf
    elif status.is_unbounded:
        y, objective = None, -np.inf
    else:
        objective = float(info["pobj"]) if x is not None else float("nan")
    extras = {"status": info["status"], "status_val": info["status_val"],
              "solver_time": 1e-3 * info["solve_time"], "setup_time": 1e-3 * info["setup_time"],
              "res_pri": info["res_pri"], "res_dual": info["res_dual"], "gap": info["gap"],
              "pobj": info["pobj"], "dobj": info["dobj"],
              "s": layout.unpermute(result["s"])}
    return Solution(
        status=status, x=x, y=y, objective=objective, backend="scs",
        build_time=build_time(started, solve_time), solve_time=solve_time,
        iterations=int(info["iter"]), extras=extras,
    )


class SCSBackend(Backend):
    """SCS's splitting conic solver: LP, QP, SOCP and QP+SOC."""

    name = "scs"
    classes = frozenset({ProgramClass.LP, ProgramClass.QP, ProgramClass.SOCP, ProgramClass.QPSOC})
    reuses = True

    def solve(self, program: ConicProgram, options: dict[str, Any]) -> Solution:
        """One SCS solve of `program` (SolverError for a program without rows)."""
        t0 = perf_counter()
        settings = _settings(options)
        layout = _Layout(program)
        data = layout.data(program)
        t1 = perf_counter()
        result = _run(_new_scs(data, layout.cone, settings), warm_start=False)
        return _solution(program, layout, result, t0, perf_counter() - t1)

    def prepare(self, program: ConicProgram, options: dict[str, Any]) -> SCSPrepared:
        """An `SCSPrepared` keeping one SCS workspace for `program`."""
        return SCSPrepared(self, program, options)


class SCSPrepared(PreparedSolver):
    """Keeps one SCS workspace while only q and b change (SCS's `update`).

    New q or b reuse the factorisation and warm-start from the previous
    solution; new A or P values build a new SCS workspace (SCS cannot update
    matrices), warm-started from the previous solution too. Warm starts are
    used only after an optimal answer.
    """

    reuses = True

    def __init__(self, backend: Backend, program: ConicProgram, options: dict[str, Any]):
        super().__init__(backend, program, options)
        self._settings = _settings(options)
        self._layout = _Layout(program)
        self._solver = _new_scs(self._layout.data(program), self._layout.cone, self._settings)
        self._last = None

    def _solve(self, q, A, b, P):
        t0 = perf_counter()
        layout, new, last = self._layout, self.program, self._last
        new_b = new_c = data = None
        if q is not None or A is not None or b is not None or P is not None:
            new = self.program.with_data(q=q, A=A, b=b, P=P)
            if A is not None or P is not None:
                data = layout.data(new)
            else:
                new_c = new.q if q is not None else None
                new_b = layout.b(new.b) if b is not None else None
        t1 = perf_counter()
        if data is not None:
            self._solver = _new_scs(data, layout.cone, self._settings)
            self.program = new
            if last is not None:
                result = _run(self._solver, warm_start=True, x=last["x"], y=last["y"], s=last["s"])
            else:
                result = _run(self._solver, warm_start=False)
        else:
            if new_b is not None or new_c is not None:
                try:
                    self._solver.update(b=new_b, c=new_c)
                except Exception as exc:
                    raise SolverError(f"SCS update failed: {exc}", "scs") from exc
                self.program = new
            result = _run(self._solver, warm_start=last is not None)
        sol = _solution(self.program, layout, result, t0, perf_counter() - t1)
        self._last = result if sol.status.is_optimal else None
        return sol


BACKEND = SCSBackend()
