"""Any QP solver qpsolvers sees, as backend ``qpsolvers:NAME``.

The program's Zero rows become qpsolvers' ``A x = b``, its NonNeg rows
``G x ≤ h`` (sparse matrices for qpsolvers' sparse solvers, dense for the
others); SOC cones and integers are out of reach. qpsolvers' duals
(Lagrangian ½xᵀPx + qᵀx + zᵀ(Gx − h) + yᵀ(Ax − b)) already are Clarabel's,
so they are only scattered back onto the program's rows.

Status: qpsolvers has only ``found``. The status is read from the solver's
own output where qpsolvers keeps it (clarabel, osqp, piqp, proxqp, scs).
quadprog, whose P is positive definite, fails only on inconsistent
constraints: INFEASIBLE. daqp and highs leave nothing, so a failure is
settled by two more solves (see `QpsolversBackend._settle`): INFEASIBLE,
UNBOUNDED with a ray, ITERATION_LIMIT / TIME_LIMIT when the user set one,
else UNKNOWN. OPTIMAL is checked against the KKT conditions at ten times the
solver's tolerance, relative to the data, and downgraded to
OPTIMAL_INACCURATE when that fails.

Timing: ``solve_time`` is the wall time of ``qpsolvers.solve_problem``
(qpsolvers' own conversions and the solver's setup and solve, which
qpsolvers splits differently per solver: its split is in ``extras``),
``build_time`` the rest.
"""

from __future__ import annotations

import threading
import warnings
from time import perf_counter
from typing import Any

import numpy as np
import scipy.sparse as sp

from .backend import (
    Answer,
    Backend,
    farkas_certificate,
    finite_or_none,
    objective_of,
    unbounded_ray,
)
from .conic import ConicProgram, ProgramClass
from .errors import InputError, SolverError
from .options import native_options
from .qpsolvers_status import iterations_of, native_status
from .solution import Solution, Status

#: solvers whose qpsolvers interface requires P positive definite (by their
#: qpsolvers documentation; only quadprog is installed and was tested)
_NEEDS_PD = frozenset({"quadprog", "ecos", "pyqpmad", "nppro"})

#: solvers that fail on LPs (P = 0) though they handle a singular P: ProxQP
#: declares many small feasible random LPs infeasible (through cvxpy too)
_NO_LP = frozenset({"proxqp"})

#: solvers whose failures qpsolvers reports without any status
_NO_STATUS = frozenset({"daqp", "highs"})

#: solvers that print nothing through qpsolvers, whatever ``verbose``
_NO_VERBOSE = frozenset({"daqp", "quadprog"})

#: defaults that differ from the solver's own, each kept when the user sets it:
#: OSQP's as in the direct backend (1e-3 and no polishing are far from the
#: optimum); DAQP's proximal-point tolerance (its default leaves LP duals
#: visibly off); ProxQP's gap check (without it ProxQP can stop far from the
#: optimum even of a 3-variable QP)
_DEFAULTS = {
    "osqp": (("eps_abs", 1e-6), ("eps_rel", 1e-6), ("polishing", True)),
    "daqp": (("eta_prox", 1e-12),),
    "proxqp": (("check_duality_gap", True),),
}

#: the solver's default tolerance, used for the KKT check when no ``tol`` is given
_DEFAULT_TOL = {"osqp": 1e-6, "scs": 1e-4, "proxqp": 1e-5, "daqp": 1e-6, "highs": 1e-7}

def _Problem(*args):
    from qpsolvers import Problem

    return Problem(*args)


def _solve_problem(problem, **kwargs):
    from qpsolvers import solve_problem

    return solve_problem(problem, **kwargs)


_SETTING_NAMES = {}
_HIGHS_LOCK = threading.Lock()


def _check_settings(backend, settings):
    """Raise SolverError for settings qpsolvers would drop silently (piqp, highs)."""
    if not settings:
        return
    solver = backend.solver
    if solver == "piqp":
        names = _SETTING_NAMES.get(solver)
        if names is None:
            import piqp

            names = {a for a in dir(piqp.SparseSolver().settings) if not a.startswith("_")}
            names = _SETTING_NAMES.setdefault(solver, frozenset(names | {"backend"}))
        unknown = sorted(set(settings) - names)
        if unknown:
            raise SolverError(f"unknown PIQP setting(s) {', '.join(map(repr, unknown))}",
                              backend.name)
    elif solver == "highs":
        import highspy

        with _HIGHS_LOCK:
            checker = _SETTING_NAMES.get(solver)
            if checker is None:
                checker = _SETTING_NAMES.setdefault(solver, highspy.Highs())
            try:
                for key, value in settings.items():
                    checker.setOptionValue("output_flag", False)
                    try:
                        status = checker.setOptionValue(key, value)
                    except Exception as exc:
                        raise SolverError(f"HiGHS rejects option {key}={value!r}: {exc}",
                                          backend.name) from exc
                    if status != highspy.HighsStatus.kOk:
                        raise SolverError(f"HiGHS rejects option {key}={value!r} (unknown "
                                          "name or invalid value)", backend.name)
            finally:
                checker.resetOptions()


def installed() -> list[str]:
    """The solvers qpsolvers can call, lower case."""
    import qpsolvers

    return list(qpsolvers.available_solvers)


def make(name: str) -> QpsolversBackend:
    """The backend ``qpsolvers:NAME``; SolverError when qpsolvers lacks it."""
    key = str(name).lower()
    have = installed()
    if key not in have:
        raise SolverError(f"qpsolvers has no solver {name!r}; installed: "
                          f"{', '.join(f'qpsolvers:{s}' for s in have) or 'none'}")
    if key == "highs":
        from .highs_ import silence_banner

        silence_banner()
    return QpsolversBackend(key)


def _kkt_ok(program, layout, x, y, eps):
    """Whether (x, y) meets the KKT conditions to `eps`, relative to the data's size."""
    q, P, abs_ = program.q, program.P, np.abs
    r = q.copy()
    pobj = float(q @ x)
    if P is not None:
        Px = P @ x
        r += Px
        pobj += float(x @ Px)
    dual_scale = max(abs_(q).max(), abs_(r).max())
    by = 0.0
    if program.m:
        b = program.b
        d = layout.A @ x
        primal_scale = max(abs_(d).max(), abs_(b).max())
        d -= b
        if layout.n_ineq != program.m:
            d = np.where(layout.ineq, d, abs_(d))
        if d.max() > eps * (1.0 + primal_scale):
            return False
        if layout.n_ineq and (y if layout.n_ineq == program.m else y[layout.ineq]).min() < \
                -eps * (1.0 + abs_(y).max()):
            return False
        r += layout.At @ y
        by = float(b @ y)
    if abs_(r).max() > eps * (1.0 + dual_scale):
        return False
    return abs(pobj + by) <= eps * (1.0 + abs(pobj) + abs(by))


class QpsolversBackend(Backend):
    """One qpsolvers solver: LP and QP, or QP only when it needs P definite or fails on LPs."""

    def __init__(self, solver: str):
        import qpsolvers

        self.solver = solver
        self.name = f"qpsolvers:{solver}"
        self.needs_pd = solver in _NEEDS_PD
        self.sparse = solver in qpsolvers.sparse_solvers
        self.classes = frozenset({ProgramClass.QP} if self.needs_pd or solver in _NO_LP
                                 else {ProgramClass.LP, ProgramClass.QP})
        self._tol = _DEFAULT_TOL.get(solver, 1e-8)
        self._cached = None

    def _layout(self, program):
        cached = self._cached
        if (cached is not None and cached.A_src is program.A and cached.cones is program.cones
                and cached.P_src is program.P):
            return cached
        layout = _Layout(self, program)
        self._cached = layout
        return layout

    def _settings(self, options):
        tol = options.get("tol")
        verbose = bool(options.pop("verbose", False) or False)
        if verbose and self.solver in _NO_VERBOSE:
            raise InputError(f"option 'verbose' has no equivalent for solver {self.solver!r} "
                             "(it prints nothing through qpsolvers)")
        settings = native_options(self.solver, options)
        for key, value in _DEFAULTS.get(self.solver, ()):
            settings.setdefault(key, value)
        if self.solver == "proxqp" and tol:
            settings.setdefault("eps_duality_gap_abs", float(tol))
            settings.setdefault("eps_duality_gap_rel", float(tol))
        _check_settings(self, settings)
        return tol, verbose, settings

    def _call(self, problem, verbose, settings):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                result = _solve_problem(problem, solver=self.solver, verbose=verbose, **settings)
            except Exception as exc:
                raise SolverError(f"{self.solver} failed through qpsolvers: {exc}",
                                  self.name) from exc
        return result, caught

    def solve(self, program: ConicProgram, options: dict[str, Any]) -> Solution:
        """One qpsolvers call on `program` (more when the status needs settling)."""
        t0 = perf_counter()
        if program.kind not in self.classes:
            self.check_class(program)
        options = dict(options)
        tol, verbose, settings = self._settings(options)
        layout = self._layout(program)
        problem = layout.problem(program)
        t1 = perf_counter()
        result, caught = self._call(problem, verbose, settings)
        solve_time = perf_counter() - t1
        answer = self._answer(program, result, layout, tol, caught)
        if self.solver in _NO_STATUS and (answer.status is Status.UNKNOWN or (
                answer.status is Status.OPTIMAL_INACCURATE and result.found)):
            t3 = perf_counter()
            settled = self._settle(program, layout, answer, options)
            if answer.status is Status.UNKNOWN or settled.status is Status.UNBOUNDED:
                answer = settled
            solve_time += perf_counter() - t3
        return answer.solution(self.name, t0, solve_time)

    def _settle(self, program, layout, sol, options):
        """The status of a failed solve by a solver that reports none (daqp, highs).

        Also run when such a solver calls a program optimal that fails the KKT
        check: HiGHS's QP solver can call an unbounded QP optimal, at a huge x.

        A zero-cost solve decides feasibility (failure: INFEASIBLE); a feasible
        program is UNBOUNDED when min qᵀd over the recession directions
        (Gd ≤ 0, A_eq d = 0, Pd = 0, |d| ≤ 1) is negative, d being the ray.
        Otherwise the first failure was the user's limit, or stays UNKNOWN.
        """
        n = program.n
        zero_P = sp.csc_matrix((n, n)) if self.sparse else np.zeros((n, n))
        defaults = dict(_DEFAULTS.get(self.solver, ()))
        feasible = layout.problem(program)
        feasible.P, feasible.q = zero_P, np.zeros(n)
        found, _ = self._call(feasible, False, defaults)
        extras = dict(sol.extras, first_found=sol.extras.get("found"))
        if not found.found:
            return Answer(Status.INFEASIBLE, None, None, np.inf, sol.iterations,
                          dict(extras, settled="the zero-cost program is infeasible"))
        G = layout.G
        A_eq = layout.A_eq
        if program.P is not None:
            P = layout.P
            if self.sparse:
                A_eq = P if A_eq is None else sp.vstack([A_eq, P], format="csc")
            else:
                A_eq = P if A_eq is None else np.vstack([A_eq, P])
        ray_problem = _Problem(zero_P, program.q, G, None if G is None else np.zeros(G.shape[0]),
                               A_eq, None if A_eq is None else np.zeros(A_eq.shape[0]),
                               -np.ones(n), np.ones(n))
        ray, _ = self._call(ray_problem, False, defaults)
        d = finite_or_none(ray.x, n) if ray.found else None
        d = unbounded_ray(program, d) if d is not None and program.q @ d < -1e-9 else None
        if d is not None:
            return Answer(Status.UNBOUNDED, d, None, -np.inf, sol.iterations,
                          dict(extras, settled="feasible, with a ray of descent"))
        status = (Status.ITERATION_LIMIT if options.get("max_iter") is not None
                  else Status.TIME_LIMIT if options.get("time_limit") is not None
                  else Status.UNKNOWN)
        return Answer(status, None, None, float("nan"), sol.iterations,
                      dict(extras, settled="feasible and bounded"))

    def _duals(self, program, result, layout, cert=False):
        extras = result.extras or {}
        if cert and self.solver == "osqp":
            stacked = extras.get("prim_inf_cert")
            if stacked is None:
                return None
            stacked = np.asarray(stacked, dtype=float)
            z, y = stacked[:layout.n_ineq], stacked[layout.n_ineq:]
        else:
            z, y = result.z, result.y
        m, n_ineq, ineq = program.m, layout.n_ineq, layout.ineq
        if m == 0:
            return np.zeros(0)
        if n_ineq == m:
            return finite_or_none(z, m)
        if n_ineq == 0:
            return finite_or_none(y, m)
        z = finite_or_none(z, n_ineq)
        y = finite_or_none(y, m - n_ineq)
        if z is None or y is None:
            return None
        out = np.empty(m)
        out[ineq] = z
        out[~ineq] = y
        return out

    def _answer(self, program, result, layout, tol, caught):
        """The Answer for qpsolvers' `result` (status read or inferred, then checked)."""
        extras = result.extras or {}
        found = bool(result.found)
        status = native_status(self.solver, extras)
        if status is None:
            if found:
                status = Status.OPTIMAL
            elif self.solver == "quadprog":
                crashed = any("quadprog raised" in str(w.message) for w in caught)
                status = Status.NUMERICAL_ERROR if crashed else Status.INFEASIBLE
            else:
                status = Status.UNKNOWN
        x = y = None
        if status.is_infeasible:
            y = farkas_certificate(program, self._duals(program, result, layout, cert=True))
            objective = np.inf
        elif status.is_unbounded:
            raw = extras.get("dual_inf_cert") if self.solver == "osqp" else result.x
            x = unbounded_ray(program, finite_or_none(raw, program.n))
            objective = -np.inf
        elif status is not Status.UNKNOWN or found:
            x = finite_or_none(result.x, program.n)
            if x is not None:
                y = self._duals(program, result, layout)
            if status is Status.OPTIMAL and (
                    x is None or y is None
                    or not _kkt_ok(program, layout, x, y, 10.0 * (tol if tol else self._tol))):
                status = Status.OPTIMAL_INACCURATE
            objective = objective_of(program, x)
        else:
            objective = float("nan")
        out = {"found": result.found, "qpsolvers_build_time": result.build_time,
               "qpsolvers_solve_time": result.solve_time}
        if "status" in extras or "info" in extras:
            out["status"] = str(extras.get("status", getattr(extras.get("info"), "status", "")))
        if caught:
            out["warnings"] = [str(w.message) for w in caught]
        return Answer(status, x, y, objective, iterations_of(extras), out)


class _Layout:
    """A program's matrices in the solver's format, kept while A, P and the cones stay."""

    __slots__ = ("A_src", "P_src", "cones", "ineq", "eq", "n_ineq", "A", "At", "G", "A_eq", "P")

    def __init__(self, backend, program):
        self.A_src, self.P_src, self.cones = program.A, program.P, program.cones
        self.ineq = program.row_kind == 1
        self.eq = ~self.ineq
        self.n_ineq = int(np.count_nonzero(self.ineq))
        n, P = program.n, program.P
        if backend.sparse:
            self.A = program.A
            self.At = program.A.T.tocsr()
            self.P = sp.csc_matrix((n, n)) if P is None else P
        else:
            self.A = program.A.toarray()
            self.At = self.A.T
            self.P = np.zeros((n, n)) if P is None else P.toarray()
            if backend.needs_pd:
                try:
                    np.linalg.cholesky(self.P)
                except np.linalg.LinAlgError:
                    raise SolverError(
                        f"{backend.name} needs P positive definite, and this P is not "
                        "(its Cholesky factorisation fails); use a solver that accepts "
                        "a semidefinite P, e.g. qpsolvers:daqp, qpsolvers:piqp or clarabel",
                        backend.name) from None
        self.G = self.A_eq = None
        if program.m == 0:
            pass
        elif self.n_ineq == program.m:
            self.G = self.A
        elif self.n_ineq == 0:
            self.A_eq = self.A
        else:
            self.G, self.A_eq = self.A[self.ineq], self.A[self.eq]

    def problem(self, program):
        b = program.b
        h = b_eq = None
        if self.G is not None:
            h = b if self.A_eq is None else b[self.ineq]
        if self.A_eq is not None:
            b_eq = b if self.G is None else b[self.eq]
        return _Problem(self.P, program.q, self.G, h, self.A_eq, b_eq)
