"""cvxpy as a backend: ``cvxpy`` (cvxpy picks the solver) and ``cvxpy:NAME``.

`build_cvxpy` writes the neutral program as a `cvxpy.Problem` with one
constraint per cone, in order, on s = b − A x: Zero as ``A x == b``, NonNeg
as ``A x <= b``, SOC as ``cp.SOC(s_0, s_1:)``; integer columns are tied to
an integer variable by one more equality. cvxpy's duals of these
constraints are Clarabel's y as they are (checked numerically for ==, <= and
SOC against Clarabel), so y is their concatenation; for INFEASIBLE it is
kept when it is a Farkas certificate. cvxpy gives no unboundedness rays.

Status: cvxpy's, with these repairs. "infeasible_or_unbounded" is settled
by a zero-cost solve, as is a failed MILP (unbounded when the relaxation
is). An OPTIMAL answer failing a loose KKT check becomes OPTIMAL_INACCURATE,
or UNBOUNDED when a ray of descent exists at a feasible x (HiGHS's QP
solver calls unbounded QPs optimal). USER_LIMIT is TIME_LIMIT when a
``time_limit`` was given and used up, else ITERATION_LIMIT. A solver
failure ("Solver 'X' failed") is NUMERICAL_ERROR, or SolverError when the
user passed solver settings (which may be the cause); cvxpy refusing the
problem, or any other exception, is SolverError.

Options: the common ones are translated for the named solver (for
``cvxpy`` alone, for the solver cvxpy would pick); ``verbose`` is cvxpy's.
For SCIPY, solver settings go into ``scipy_options``; for ProxQP and DAQP,
whose cvxpy interfaces drop unknown settings silently, those raise.

Timing: ``build_time`` is building the cvxpy problem, cvxpy's compilation
and the unpacking afterwards; ``solve_time`` is cvxpy's wall time of the
solver call (``Problem._solve_time``: the solver's setup and solve plus
cvxpy's thin interface). The solver's own report is in ``extras``.
"""

from __future__ import annotations

import warnings
from time import perf_counter
from typing import Any

import cvxpy as cp
import numpy as np
from cvxpy.constraints import SOC as CvxpySOC
from cvxpy.constraints import NonNeg as CvxpyNonNeg
from cvxpy.error import SolverError as CvxpySolverError

from .backend import (
    Answer,
    Backend,
    farkas_certificate,
    finite_or_none,
    recession_program,
    unbounded_ray,
)
from .conic import SOC, ConicProgram, NonNeg, ProgramClass, Zero
from .errors import InputError, SolverError
from .options import COMMON, native_options
from .solution import Solution, Status

_STATUS = {
    cp.OPTIMAL: Status.OPTIMAL,
    cp.OPTIMAL_INACCURATE: Status.OPTIMAL_INACCURATE,
    cp.INFEASIBLE: Status.INFEASIBLE,
    cp.INFEASIBLE_INACCURATE: Status.INFEASIBLE_INACCURATE,
    cp.UNBOUNDED: Status.UNBOUNDED,
    cp.UNBOUNDED_INACCURATE: Status.UNBOUNDED_INACCURATE,
    cp.USER_LIMIT: Status.ITERATION_LIMIT,
    cp.SOLVER_ERROR: Status.NUMERICAL_ERROR,
    "infeasible_or_unbounded": Status.UNKNOWN,
}

#: solvers cvxpy offers for LPs that fail on them: ProxQP (P = 0) declares
#: many small feasible random LPs infeasible
_NO_LP = frozenset({"PROXQP"})

#: keyword arguments of ``cvxpy.Problem.solve`` itself, not solver settings
_CVXPY_KWARGS = frozenset({"warm_start", "gp", "qcp", "requires_grad", "enforce_dpp",
                           "ignore_dpp", "canon_backend", "method", "bibtex", "solver_verbose",
                           "nlp", "scipy_options", "highs_options"})

#: settings cvxpy's interface reads, for interfaces that drop all others silently
#: (cvxpy 1.9: ProxQP reads these, DAQP its ALLOWED_SOLVER_OPTS and eps_prox)
_READS = {"PROXQP": frozenset({"eps_abs", "eps_rel", "max_iter", "rho", "mu_eq", "mu_in",
                               "backend"})}


def _check_names(backend, solver, names):
    allowed = _READS.get(solver)
    if allowed is None and solver == "DAQP":
        from cvxpy.reductions.solvers.qp_solvers.daqp_qpif import DAQP

        allowed = frozenset(DAQP.ALLOWED_SOLVER_OPTS) | {"eps_prox"}
    if allowed is None:
        return
    unknown = sorted(set(names) - allowed)
    if unknown:
        raise SolverError(f"cvxpy's {solver} interface ignores the option(s) "
                          f"{', '.join(map(repr, unknown))}; it reads only "
                          f"{', '.join(sorted(allowed))}", backend.name)


def build_cvxpy(program: ConicProgram) -> tuple[cp.Problem, cp.Variable, list[Any]]:
    """The program as a `cvxpy.Problem`.

    Returns
    -------
    problem : cvxpy.Problem
    x : cvxpy.Variable
        The program's n variables.
    constraints_per_cone : list
        The constraint of ``program.cones[i]`` at index i (also the first
        entries of ``problem.constraints``; integer columns add one equality
        ``x[idx] == z`` with z an integer variable after them).
    """
    x = cp.Variable(program.n, name="x")
    A = program.A.tocsr()
    b = program.b
    per_cone = []
    start = 0
    for cone in program.cones:
        stop = start + cone.dim
        block, rhs = A[start:stop], b[start:stop]
        if isinstance(cone, Zero):
            per_cone.append(block @ x == rhs)
        elif isinstance(cone, NonNeg):
            per_cone.append(block @ x <= rhs)
        else:
            head = rhs[:1] - block[:1] @ x
            tail = rhs[1:] - block[1:] @ x if cone.dim > 1 else cp.Constant(np.zeros(1))
            per_cone.append(cp.SOC(head, tail))
        start = stop
    constraints = list(per_cone)
    if program.integer is not None:
        idx = np.flatnonzero(program.integer)
        z = cp.Variable(idx.size, integer=True, name="x_int")
        constraints.append(x[idx] == z)
    objective = program.q @ x
    if program.P is not None:
        objective = objective + 0.5 * cp.quad_form(x, program.P, assume_PSD=True)
    return cp.Problem(cp.Minimize(objective), constraints), x, per_cone


def installed() -> list[str]:
    """The solvers cvxpy can call, in cvxpy's (upper-case) spelling."""
    return list(cp.installed_solvers())


def make(name: str | None = None) -> CvxpyBackend:
    """The backend ``cvxpy`` (name None) or ``cvxpy:NAME`` (any case)."""
    if name is None or str(name).upper() == "HIGHS":
        import importlib.util

        if importlib.util.find_spec("highspy") is not None:
            from .highs_ import silence_banner

            silence_banner()
    if name is None:
        return CvxpyBackend(None)
    have = installed()
    match = {s.lower(): s for s in have}.get(str(name).lower())
    if match is None:
        raise SolverError(f"cvxpy has no solver {name!r} installed; installed: "
                          f"{', '.join(f'cvxpy:{s}' for s in have) or 'none'}")
    return CvxpyBackend(match)


def solver_classes(solver: str) -> frozenset[ProgramClass]:
    """Program classes cvxpy can hand to `solver`, from cvxpy's solver metadata."""
    from cvxpy.reductions.solvers import defines

    conic = defines.SOLVER_MAP_CONIC.get(solver)
    qp = defines.SOLVER_MAP_QP.get(solver)
    out = set()
    if conic is None and qp is None:
        return frozenset()
    if solver not in _NO_LP:
        out.add(ProgramClass.LP)
    soc = conic is not None and CvxpySOC in conic.SUPPORTED_CONSTRAINTS
    quad = conic is not None and conic.supports_quad_obj()
    if qp is not None or quad or soc:
        out.add(ProgramClass.QP)
    if soc:
        out.update({ProgramClass.SOCP, ProgramClass.QPSOC})
    if qp is not None and qp.MIP_CAPABLE:
        out.update({ProgramClass.MILP, ProgramClass.MIQP})
    if conic is not None and conic.MIP_CAPABLE:
        mi = conic.MI_SUPPORTED_CONSTRAINTS
        if CvxpyNonNeg in mi:
            out.add(ProgramClass.MILP)
        if CvxpySOC in mi:
            out.update({ProgramClass.MIQP, ProgramClass.MISOCP})
        elif quad:
            out.add(ProgramClass.MIQP)
    return frozenset(out)


def _chosen_solver(problem, common):
    """The solver cvxpy would pick, needed to translate the common options."""
    try:
        _, chain, _ = problem.get_problem_data(solver=None)
        return chain.solver.name()
    except Exception as exc:  # noqa: BLE001 - whatever keeps cvxpy from choosing
        raise InputError(f"options {sorted(common)} need a named solver here "
                         f"(backend 'cvxpy:NAME'): cvxpy would not say which it picks ({exc})"
                         ) from None


def _cone_duals(program, per_cone):
    parts = []
    for cone, con in zip(program.cones, per_cone):
        value = con.dual_value
        if value is None:
            return None
        if isinstance(cone, SOC):
            value = np.concatenate([np.ravel(v) for v in value])[:cone.dim]
        parts.append(np.ravel(value))
    if not parts:
        return np.zeros(0)
    return finite_or_none(np.concatenate(parts), program.m)


class CvxpyBackend(Backend):
    """cvxpy with one named solver, or with cvxpy's own choice (solver None)."""

    def __init__(self, solver: str | None):
        self.solver = solver
        if solver is None:
            self.name = "cvxpy"
            classes = set()
            for each in installed():
                classes |= solver_classes(each)
            self.classes = frozenset(classes)
        else:
            self.name = f"cvxpy:{solver}"
            self.classes = solver_classes(solver)

    def _settings(self, problem, options):
        options = dict(options)
        verbose = bool(options.pop("verbose", False) or False)
        common = {}
        for key in ("tol", "time_limit", "max_iter"):
            value = options.pop(key, None)
            if value is not None:
                common[key] = value
        own = {k for k in options if k not in _CVXPY_KWARGS}
        native = bool(own) or any(k in options for k in ("scipy_options", "highs_options"))
        solver = self.solver
        if solver is not None:
            _check_names(self, solver, own)
        if solver == "SCIPY":
            scipy_options = dict(options.pop("scipy_options", {}))
            for key in own:
                scipy_options[key] = options.pop(key)
            options["scipy_options"] = scipy_options
        if common:
            if solver is None:
                solver = _chosen_solver(problem, common)
            native = native_options(solver.lower(), common)
            target = options["scipy_options"] if solver == "SCIPY" else options
            for key, value in native.items():
                target.setdefault(key, value)
        return solver, verbose, options, common, native

    def _run(self, problem, solver, verbose, kwargs):
        """Solve; the failure message when the solver failed, else None."""
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                problem.solve(solver=solver, verbose=verbose, **kwargs)
            except CvxpySolverError as exc:
                if "failed" not in str(exc):
                    raise SolverError(f"cvxpy refused the problem: {exc}", self.name) from exc
                return str(exc)
            except Exception as exc:
                raise SolverError(f"cvxpy failed: {type(exc).__name__}: {exc}",
                                  self.name) from exc
        for w in caught:
            if "Unrecognized options" in str(w.message):
                raise SolverError(f"{solver} does not know the option(s): {w.message}",
                                  self.name)
        return None

    def solve(self, program: ConicProgram, options: dict[str, Any]) -> Solution:
        """One cvxpy solve of `program` (more when the status needs settling)."""
        t0 = perf_counter()
        if program.kind not in self.classes:
            self.check_class(program)
        if program.m == 0 and self.solver == "SCS":
            raise SolverError("SCS needs at least one constraint row (m = 0)", self.name)
        problem, x, per_cone = build_cvxpy(program)
        solver, verbose, kwargs, common, native = self._settings(problem, options)
        t1 = perf_counter()
        failure = self._run(problem, solver, verbose, kwargs)
        t2 = perf_counter()
        own = {k for k in options if k not in COMMON}
        limit = (Status.ITERATION_LIMIT if "max_iter" in common
                 else Status.TIME_LIMIT if "time_limit" in common else None)
        if failure is not None and limit is not None and not own:
            # cvxpy's interfaces (SCIPY among them) call a stop at the user's limit a failure
            return Solution(status=limit, x=None, y=None, objective=float("nan"),
                            backend=self.name, build_time=t1 - t0, solve_time=t2 - t1,
                            extras={"failure": failure, "solver": solver})
        if failure is not None and native:
            raise SolverError(f"{failure} (with the settings "
                              f"{ {k: v for k, v in options.items() if k not in COMMON} })",
                              self.name)
        compile_time = problem.compilation_time or 0.0
        solve_time = problem._solve_time  # cvxpy's timing of the solver call; nothing public has it
        if solve_time is None:
            solve_time = max((t2 - t1) - compile_time, 0.0)
        answer = self._answer(program, problem, x, per_cone, failure, common, solve_time)
        undecided = (failure is not None and program.integer is not None) or \
            problem.status == "infeasible_or_unbounded"
        if undecided or answer.extras.get("implausible"):
            t3 = perf_counter()
            if undecided:
                answer = self._settle(program, answer, solver, kwargs, failure is None)
            else:
                answer = self._ray(program, answer, solver, kwargs)
            solve_time += perf_counter() - t3
        return answer.solution(self.name, t0, solve_time)

    def _settle(self, program, sol, solver, kwargs, either):
        """INFEASIBLE or UNBOUNDED for "infeasible or unbounded" (`either`) or a failed MILP.

        A zero-cost solve decides feasibility; a feasible program that the
        solver called "infeasible or unbounded" is unbounded, and a feasible
        MILP whose failure came with an unbounded relaxation is unbounded
        (rational data). Otherwise `sol` stands.
        """
        zero_cost = ConicProgram.from_trusted(np.zeros(program.n), program.A, program.b,
                                              program.cones, None, program.integer)
        feasibility, _, _ = build_cvxpy(zero_cost)
        if self._run(feasibility, solver, False, kwargs) is not None:
            return sol
        extras = dict(sol.extras, settled_by=f"zero-cost solve: {feasibility.status}")
        if feasibility.status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
            return Answer(Status.INFEASIBLE, None, None, np.inf, None, extras)
        if feasibility.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
            return sol
        if not either:
            relaxed = ConicProgram.from_trusted(program.q, program.A, program.b, program.cones,
                                                program.P, None)
            relaxation, _, _ = build_cvxpy(relaxed)
            if self._run(relaxation, solver, False, kwargs) is not None or \
                    relaxation.status not in (cp.UNBOUNDED, cp.UNBOUNDED_INACCURATE):
                return sol
            extras["settled_by"] += f"; relaxation: {relaxation.status}"
        return Answer(Status.UNBOUNDED, None, None, -np.inf, None, extras)

    def _ray(self, program, sol, solver, kwargs):
        """UNBOUNDED with a ray for an implausible OPTIMAL answer at a feasible x, if one exists.

        Solves min qᵀd over the recession directions (−Ad ∈ K, Pd = 0,
        |d| ≤ 1); a negative optimum at a feasible program means unbounded.
        """
        n = program.n
        if program.integer is not None or program.residuals(sol.x)["primal"] > 1e-6 * (
                1.0 + float(np.abs(program.b).max(initial=0.0))):
            return sol
        problem, d, _ = build_cvxpy(recession_program(program))
        if self._run(problem, solver, False, kwargs) is not None or \
                problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
            return sol
        ray = finite_or_none(d.value, n)
        ray = unbounded_ray(program, ray) if ray is not None and program.q @ ray < -1e-9 else None
        if ray is None:
            return sol
        return Answer(Status.UNBOUNDED, ray, None, -np.inf, sol.iterations,
                      dict(sol.extras, settled_by="a ray of descent at a feasible x"))

    def _answer(self, program, problem, x_var, per_cone, failure, common, solve_time):
        """The Answer for cvxpy's solved `problem` (or its `failure` message)."""
        extras = {"status": failure or problem.status,
                  "compilation_time": problem.compilation_time}
        stats = problem.solver_stats if failure is None else None
        if stats is not None:
            extras.update(solver=stats.solver_name, solver_solve_time=stats.solve_time,
                          solver_setup_time=stats.setup_time)
        if failure is not None:
            return Answer(Status.NUMERICAL_ERROR, None, None, float("nan"), None, extras)
        status = _STATUS.get(problem.status, Status.UNKNOWN)
        time_limit = common.get("time_limit")
        if status is Status.ITERATION_LIMIT and time_limit and solve_time >= 0.9 * time_limit:
            status = Status.TIME_LIMIT
        x = y = None
        if status.is_infeasible:
            objective = np.inf
            if program.integer is None:
                y = farkas_certificate(program, _cone_duals(program, per_cone))
        elif status.is_unbounded:
            objective = -np.inf
        else:
            x = finite_or_none(x_var.value, program.n)
            if x is not None and program.integer is None:
                y = _cone_duals(program, per_cone)
            value = problem.value
            objective = float(value) if x is not None and value is not None else float("nan")
            if status is Status.OPTIMAL and x is not None and \
                    not _plausible(program, x, y, objective, common.get("tol")):
                status = Status.OPTIMAL_INACCURATE
                extras["implausible"] = True
        iterations = stats.num_iters if stats is not None else None
        return Answer(status, x, y, objective,
                      int(iterations) if iterations is not None else None, extras)


def _plausible(program, x, y, objective, tol):
    """A loose KKT check of an OPTIMAL answer (10·tol, default 1e-3, relative to the data).

    Catches answers cvxpy passes on as optimal that are far off (HiGHS's QP
    solver can call an unbounded QP optimal, at a huge x).
    """
    eps = 10.0 * (tol if tol else 1e-4)
    size = 1.0 + max(float(np.abs(program.q).max(initial=0.0)),
                     float(np.abs(program.b).max(initial=0.0)), abs(objective))
    return max(program.residuals(x, y).values()) <= eps * size
