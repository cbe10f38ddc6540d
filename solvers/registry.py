"""Backend registry: what is installed, what it solves, which to pick.

Names: the direct backends ``clarabel``, ``highs``, ``osqp``, ``scs``,
``scipy``, ``daqp``; ``qpsolvers:NAME`` for any solver qpsolvers sees; ``cvxpy`` (cvxpy
picks the solver) and ``cvxpy:NAME`` for any solver cvxpy has installed.

The default order per class below was chosen by measurement: the solver
micro-benchmark (``benchmarks/solver_micro.py``) and the solver comparison
over every closure program (``python -m benchmarks run``, report in
benchmarks/results/REPORT.md, reading in benchmarks/README.md). The first
entry answers every program; the next ones are the fallbacks of the closure
API when an answer fails its certificate check, so they are ordered by how
often their answers validate, then by speed: for QPs SCS (100% validated at
default settings) and HiGHS before OSQP (75%). Only the direct backends but
DAQP give infeasibility certificates every time, so qpsolvers backends (PIQP
is the fastest on large closure LPs) and DAQP (dense, no Farkas vectors;
the fastest on tiny LPs, which `closure.metrics.task_resistance` picks it
for) are not defaults.
"""

from __future__ import annotations

import importlib
import importlib.util
from functools import lru_cache

from .errors import SolverError
from .program import ConicProgram, ProgramClass

DIRECT_BACKENDS = _DIRECT = {
    "clarabel": ("solvers.clarabel_", "clarabel"),
    "highs": ("solvers.highs_", "highspy"),
    "osqp": ("solvers.osqp_", "osqp"),
    "scs": ("solvers.scs_", "scs"),
    "scipy": ("solvers.scipy_", "scipy"),
    "daqp": ("solvers.daqp_", "daqp"),
}

DEFAULT_ORDER = {
    ProgramClass.LP: ("clarabel", "highs", "scipy", "scs", "cvxpy"),
    ProgramClass.QP: ("clarabel", "scs", "highs", "osqp", "cvxpy"),
    ProgramClass.SOCP: ("clarabel", "scs", "cvxpy"),
    ProgramClass.QPSOC: ("clarabel", "scs", "cvxpy"),
    ProgramClass.MILP: ("highs", "scipy", "cvxpy"),
    ProgramClass.MIQP: ("cvxpy",),
    ProgramClass.MISOCP: ("cvxpy",),
}

_cache = {}


@lru_cache(maxsize=None)
def _installed(module):
    return importlib.util.find_spec(module) is not None


def get_backend(name):
    """The backend object for a name; SolverError if unknown or not installed."""
    if not isinstance(name, str) or not name:
        raise SolverError(f"backend must be a backend name, got {name!r}; "
                          f"installed: {', '.join(available_backends())}")
    key = name.lower()
    if key in _cache:
        return _cache[key]
    family, _, solver = key.partition(":")
    if family in _DIRECT and not solver:
        module, dependency = _DIRECT[family]
        if not _installed(dependency):
            raise SolverError(f"backend {name!r} is not installed (pip install {dependency}); "
                              f"installed: {', '.join(available_backends())}")
        try:
            backend = importlib.import_module(module).BACKEND
        except ImportError as exc:
            raise SolverError(f"backend {name!r} failed to import: {exc}") from exc
    elif family == "qpsolvers" and solver:
        from . import qpsolvers_

        backend = qpsolvers_.make(solver)
    elif family == "cvxpy":
        from . import cvxpy_

        backend = cvxpy_.make(solver or None)
    else:
        raise SolverError(f"unknown backend {name!r}; installed: {', '.join(available_backends())}")
    _cache[key] = backend
    return backend


def available_backends():
    """Every installed backend, as ``{name: frozenset of ProgramClass}``."""
    out = {}
    for name, (_, dependency) in _DIRECT.items():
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


def backends_for(kind):
    """Names of the installed backends that solve programs of class `kind`."""
    return [name for name, classes in available_backends().items() if kind in classes]


@lru_cache(maxsize=None)
def default_backend(kind):
    """The backend `solve` uses for a class when none is named."""
    kind = ProgramClass(kind)
    for name in DEFAULT_ORDER[kind]:
        family = name.partition(":")[0]
        dependency = _DIRECT[family][1] if family in _DIRECT else family
        if _installed(dependency) and kind in get_backend(name).classes:
            return name
    raise SolverError(f"no installed backend solves {kind} programs; "
                      f"install one of {', '.join(DEFAULT_ORDER[kind])}")


def _resolve(program, backend):
    if not isinstance(program, ConicProgram):
        raise ValueError(f"program must be a solvers.ConicProgram, got {type(program).__name__}")
    chosen = get_backend(backend if backend is not None else default_backend(program.kind))
    chosen.check_class(program)
    return chosen


def solve(program, backend=None, **options):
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
    """
    return _resolve(program, backend).solve(program, options)


def prepare(program, backend=None, **options):
    """Bind a program's structure to a backend for repeated solves with new numbers.

    Returns a `PreparedSolver` whose ``solve(q=..., A=..., b=..., P=...)``
    reuses the backend's factorisation or instance where the backend can.
    """
    return _resolve(program, backend).prepare(program, options)
