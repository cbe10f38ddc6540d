"""Backend registry: what is installed, what it solves, which to pick, in which order.

Names: the direct backends ``clarabel``, ``highs``, ``osqp``, ``scs``,
``scipy``, ``daqp``; ``qpsolvers:NAME`` for any solver qpsolvers sees; ``cvxpy`` (cvxpy
picks the solver) and ``cvxpy:NAME`` for any solver cvxpy has installed.

The default order per class below was chosen by measurement: the solver
micro-benchmark (``benchmarks/solver_micro.py``) and the solver comparison
over every closure program (``python -m benchmarks run``, report in
benchmarks/results/REPORT.md, reading in benchmarks/README.md). The first
entry answers every program; the next ones are the fallbacks
(`fallback_order`) tried when an answer fails its certificate check, so
they are ordered by how often their answers validate, then by speed: for
QPs SCS and HiGHS validate more often than OSQP at default settings. Only
the direct backends but DAQP give infeasibility certificates every time,
so the qpsolvers backends and DAQP (dense, no Farkas vectors; fast on tiny
LPs) are not defaults.
"""

from __future__ import annotations

import importlib
import importlib.util
from functools import cache, lru_cache
from typing import Any

from .backend import Backend, PreparedSolver
from .conic import ConicProgram, ProgramClass
from .errors import InputError, SolverError, backend_failure
from .solution import Solution

#: the direct backends: name -> (module, the package it needs)
DIRECT_BACKENDS = {
    "clarabel": ("solvers.clarabel_", "clarabel"),
    "highs": ("solvers.highs_", "highspy"),
    "osqp": ("solvers.osqp_", "osqp"),
    "scs": ("solvers.scs_", "scs"),
    "scipy": ("solvers.scipy_", "scipy"),
    "daqp": ("solvers.daqp_", "daqp"),
}

#: per class, the backends `default_backend` and `fallback_order` pick from, best first
DEFAULT_ORDER = {
    ProgramClass.LP: ("clarabel", "highs", "scipy", "scs", "cvxpy"),
    ProgramClass.QP: ("clarabel", "scs", "highs", "osqp", "cvxpy"),
    ProgramClass.SOCP: ("clarabel", "scs", "cvxpy"),
    ProgramClass.QPSOC: ("clarabel", "scs", "cvxpy"),
    ProgramClass.MILP: ("highs", "scipy", "cvxpy"),
    ProgramClass.MIQP: ("cvxpy",),
    ProgramClass.MISOCP: ("cvxpy",),
}

_cache: dict[str, Backend] = {}


@cache
def _installed(module):
    return importlib.util.find_spec(module) is not None


def _dependency(family):
    """The package a backend family needs (qpsolvers and cvxpy need themselves)."""
    return DIRECT_BACKENDS[family][1] if family in DIRECT_BACKENDS else family


def get_backend(name: str) -> Backend:
    """The backend object for a name (any case); SolverError if unknown or not installed."""
    if not isinstance(name, str) or not name:
        raise SolverError(f"backend must be a backend name, got {name!r}; "
                          f"installed: {', '.join(available_backends())}")
    key = name.lower()
    if key in _cache:
        return _cache[key]
    family, _, solver = key.partition(":")
    if family in DIRECT_BACKENDS and not solver:
        module, dependency = DIRECT_BACKENDS[family]
        if not _installed(dependency):
            raise SolverError(f"backend {name!r} is not installed (pip install {dependency}); "
                              f"installed: {', '.join(available_backends())}")
        try:
            backend = importlib.import_module(module).BACKEND
        except ImportError as exc:
            raise SolverError(f"backend {name!r} failed to import: {exc}") from exc
    elif (family == "qpsolvers" and solver) or family == "cvxpy":
        if not _installed(family):
            raise SolverError(f"backend {name!r} is not installed (pip install {family}); "
                              f"installed: {', '.join(available_backends())}")
        if family == "qpsolvers":
            from . import qpsolvers_

            backend = qpsolvers_.make(solver)
        else:
            from . import cvxpy_

            backend = cvxpy_.make(solver or None)
    else:
        raise SolverError(f"unknown backend {name!r}; installed: {', '.join(available_backends())}")
    _cache[key] = backend
    return backend


def available_backends() -> dict[str, frozenset[ProgramClass]]:
    """Every installed backend, as ``{name: frozenset of ProgramClass}``."""
    out = {}
    for name, (_, dependency) in DIRECT_BACKENDS.items():
        if _installed(dependency):
            out[name] = get_backend(name).classes
    if _installed("qpsolvers"):
        from . import qpsolvers_

        for solver in qpsolvers_.installed():
            out[f"qpsolvers:{solver}"] = get_backend(f"qpsolvers:{solver}").classes
    if _installed("cvxpy"):
        from . import cvxpy_

        out["cvxpy"] = get_backend("cvxpy").classes
        for solver in cvxpy_.installed():
            out[f"cvxpy:{solver}"] = get_backend(f"cvxpy:{solver}").classes
    return out


def backends_for(kind: ProgramClass | str) -> list[str]:
    """Names of the installed backends that solve programs of class `kind`."""
    return [name for name, classes in available_backends().items() if kind in classes]


@cache
def default_backend(kind: ProgramClass | str) -> str:
    """The backend `solve` uses for a class when none is named.

    The first installed backend of ``DEFAULT_ORDER[kind]`` that solves the
    class; SolverError when there is none.
    """
    kind = ProgramClass(kind)
    for name in DEFAULT_ORDER[kind]:
        if _installed(_dependency(name.partition(":")[0])) and kind in get_backend(name).classes:
            return name
    raise SolverError(f"no installed backend solves {kind} programs; "
                      f"install one of {', '.join(DEFAULT_ORDER[kind])}")


def is_direct(name: str) -> bool:
    """Whether `name` (any case) is a direct backend: its solver called through its own API.

    The direct backends are ``DIRECT_BACKENDS``'s, installed or not; the
    ``qpsolvers:NAME`` and ``cvxpy`` backends reach their solvers through
    another layer. False for anything that is not such a name.
    """
    return isinstance(name, str) and name.lower() in DIRECT_BACKENDS


@lru_cache(maxsize=256)
def fallback_order(kind: ProgramClass | str, first: str | None = None,
                   limit: int = 3) -> tuple[str, ...]:
    """The backends to try in turn on a program of class `kind`, best first.

    Parameters
    ----------
    kind : ProgramClass or its value
    first : str, optional
        The backend to try first, as the caller named it; None for
        `default_backend` (kind).
    limit : int
        At most this many names in all (at least `first`).

    Returns
    -------
    tuple of str
        `first`, then up to ``limit - 1`` more: the direct backends of
        ``DEFAULT_ORDER[kind]`` that are installed and solve `kind`, in that
        order, `first` skipped. The fallbacks are direct backends because
        they give certificates and need no other layer.

    Raises
    ------
    SolverError
        When `first` is None and no installed backend solves `kind`.
    """
    kind = ProgramClass(kind)
    first = first if first is not None else default_backend(kind)
    order = [first]
    for name in DEFAULT_ORDER[kind]:
        if len(order) >= limit:
            break
        if name == first or not is_direct(name):
            continue
        if accepts(name, kind):
            order.append(name)
    return tuple(order)


@lru_cache(maxsize=256)
def _installed_backend(name):
    """`get_backend(name)`, or None when it is unknown, not installed or fails to import."""
    try:
        return get_backend(name)
    except (SolverError, ImportError):
        return None


def accepts(name: str, kind: ProgramClass | str, dense_entries: int = 0) -> bool:
    """Whether the backend `name` is installed and takes programs of class `kind` at this size.

    False, without raising, for a name that is unknown or not installed;
    see `Backend.accepts` for `dense_entries`.
    """
    if not isinstance(name, str):
        return False
    backend = _installed_backend(name.lower())
    return backend is not None and backend.accepts(kind, dense_entries)


def backend_modules() -> tuple[str, ...]:
    """The modules of the installed direct backends (``"solvers.clarabel_"`` ...).

    Importing them imports their solvers, most of a fresh process's first
    solve: a process pool can import them ahead (forkserver preload).
    """
    return tuple(module for module, dependency in DIRECT_BACKENDS.values()
                 if _installed(dependency))


def _resolve(program, backend):
    if not isinstance(program, ConicProgram):
        raise InputError(f"program must be a solvers.ConicProgram, got {type(program).__name__}")
    chosen = get_backend(backend if backend is not None else default_backend(program.kind))
    chosen.check_class(program)
    return chosen


def solve(program: ConicProgram, backend: str | None = None, **options: Any) -> Solution:
    """Solve a `ConicProgram` with one backend.

    Parameters
    ----------
    program : ConicProgram
    backend : str, optional
        A name from `available_backends()`; None picks `default_backend`.
    **options
        ``tol``, ``time_limit``, ``max_iter``, ``verbose`` are mapped onto the
        solver's own settings; anything else goes to the solver untouched.

    Returns
    -------
    Solution
        Never raises for an infeasible or unbounded program: see its status.

    Raises
    ------
    SolverError
        For an unknown or missing backend, a class it cannot solve, and
        whatever the backend raised (chained as the cause).
    InputError
        (a ValueError) when `program` is not a ConicProgram or an option
        cannot be translated for the solver.
    """
    chosen = _resolve(program, backend)
    return _guarded(chosen, "solve", chosen.solve, program, options)


def prepare(program: ConicProgram, backend: str | None = None, **options: Any) -> PreparedSolver:
    """Bind a program's structure to a backend for repeated solves with new numbers.

    Returns a `PreparedSolver` whose ``solve(q=..., A=..., b=..., P=...)``
    reuses the backend's factorisation or instance where the backend can.
    Raises as `solve` does.
    """
    chosen = _resolve(program, backend)
    return _guarded(chosen, "prepare", chosen.prepare, program, options)


def _guarded(backend: Backend, action: str, call, *args):
    """``call(*args)``, with anything but SolverError and InputError raised as SolverError."""
    try:
        return call(*args)
    except (SolverError, InputError):
        raise
    except Exception as exc:
        raise backend_failure(backend.name, action, exc) from exc
