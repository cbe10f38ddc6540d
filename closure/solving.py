"""How closure hands its programs to the solvers: backend order and pooled solvers.

The one home of the toolkit's solver-reuse policy:

- `backend_order`: the requested (or default) backend of a program class,
  then up to two direct backends to retry with when an answer fails its
  certificate check (`solvers.fallback_order`);
- `FAST_SETTINGS`: the settings of the pooled solvers, per backend;
- `MARGIN_POOL` and `POLAR_POOL`: prepared solvers shared by the grasps of one
  program structure (only the numbers of A, b or q change between them), per
  thread, through `take` and `PreparedPool.give`;
- `solve_in_order`: the fallback loop, in which a backend that raises or whose
  answer fails its check hands over to the next, with `fallback_options`;
- `check_solver`: the backend name and common options, checked before any work.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import Any

import solvers

#: Settings of the pooled solvers, per backend. The pooled programs' columns
#: are normalised (unit normal forces, torques over ρ), so equilibration is
#: off, which also makes a reused solver's answer the same, to the last bit,
#: as a fresh one's with these settings whatever grasp it was made for;
#: presolve is off so that Clarabel accepts data updates; iterative
#: refinement is off: on these well-scaled programs it adds no accuracy that
#: the numpy re-check of every answer needs, and infeasibility is detected
#: more reliably without it. Tolerances are the backend's defaults (or the
#: user's).
FAST_SETTINGS = {"clarabel": {"presolve_enable": False, "equilibrate_enable": False,
                              "iterative_refinement_enable": False}}

#: programs with more columns than this get a fresh solver every time
REUSE_MAX_COLUMNS = 1000

#: prepared margin-program solvers (`closure.analysis.force_closure`)
MARGIN_POOL = solvers.PreparedPool(size=16, per_key=2)
#: prepared polar-program solvers (`closure.metrics.task_resistance`)
POLAR_POOL = solvers.PreparedPool(size=16, per_key=2)


def backend_order(kind: solvers.ProgramClass, solver: str | None) -> tuple[str, ...]:
    """The requested (or default) backend for `kind`, then up to two direct ones to retry."""
    return solvers.fallback_order(kind, solver, 3)


def check_solver(solver: str | None, options: dict | None = None) -> None:
    """Refuse an unknown or missing backend, and bad common options, before any work.

    An unknown backend is a `solvers.SolverError` naming the installed ones
    (None, the default order, passes); a bad ``tol``, ``time_limit``,
    ``max_iter`` or ``verbose`` a ValueError naming it (`solvers.check_options`),
    on every path, also those that need no solver.
    """
    if solver is not None:
        solvers.get_backend(solver)
    if options:
        solvers.check_options(options)


def fallback_options(options: dict) -> dict:
    """The options a fallback backend gets: only the common ones (`solvers.COMMON_OPTIONS`).

    Options named for one solver (Clarabel's ``presolve_enable``, HiGHS's
    ``presolve`` ...) would be refused by, or mean something else to, the
    next backend of the order.
    """
    return {key: value for key, value in options.items() if key in solvers.COMMON_OPTIONS}


def solve_in_order(program: solvers.ConicProgram, order: tuple[str, ...], options: dict,
                   interpret: Callable[[solvers.Solution], tuple[Any, str]]
                   ) -> tuple[Any, list[str]]:
    """The first answer of the backends in ``order`` that ``interpret`` accepts.

    Each backend solves `program` (the first with all of ``options``, the
    others with `fallback_options`); ``interpret(solution)`` returns
    ``(result, "")`` for an answer whose certificate checks, or ``(None,
    reason)``. A backend that raises `solvers.SolverError` (it crashed,
    refused the program or its options) is passed over like one whose
    answer fails. The first backend (the one the user asked for) must take
    the program's class: `solvers.SolverError` naming those that can, as
    `solvers.solve` says. Returns ``(result or None, reasons)``, one reason
    per backend that failed.
    """
    solvers.get_backend(order[0]).check_class(program)
    reasons = []
    for i, name in enumerate(order):
        try:
            sol = solvers.solve(program, name, **(options if i == 0 else fallback_options(options)))
        except solvers.SolverError as exc:
            reasons.append(f"{name}: raised {exc}")
            continue
        result, why = interpret(sol)
        if result is not None:
            return result, reasons
        reasons.append(f"{name}: {why}")
    return None, reasons


def options_key(options: dict) -> tuple | None:
    """A hashable key of solver options (part of a pool key); None when one is unhashable.

    ``()`` for no options. None tells the caller to use a fresh solver
    instead of a pooled one.
    """
    if not options:
        return ()
    try:
        key = tuple(sorted(options.items()))
        hash(key)
    except TypeError:
        return None
    return key


def take(pool: solvers.PreparedPool, key: Hashable, build: Callable[[], solvers.ConicProgram],
         backend: str, options: dict) -> tuple[solvers.PreparedSolver, bool]:
    """A prepared solver of ``key`` from the pool, else a new one; returns (prepared, fresh).

    Pooling saves the backend's setup and symbolic factorisation for grasps of
    one program structure (only the numbers of A, b or q differ).

    A new one is ``solvers.prepare(build(), backend)`` with the backend's
    `FAST_SETTINGS` under the user's options. Give it back with
    ``pool.give(key, prepared)`` after solving.
    """
    prepared = pool.take(key)
    if prepared is not None:
        return prepared, False
    settings = {**FAST_SETTINGS.get(backend, {}), **options}
    return solvers.prepare(build(), backend, **settings), True


__all__ = ["FAST_SETTINGS", "REUSE_MAX_COLUMNS", "MARGIN_POOL", "POLAR_POOL", "backend_order",
           "check_solver", "fallback_options", "solve_in_order", "options_key", "take"]
