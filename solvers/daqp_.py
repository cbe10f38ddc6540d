"""DAQP, the dual active-set solver of Arnström, Bemporad and Axehill (IEEE TAC 2022),
called through its own Python API (no qpsolvers in the path).

DAQP works on dense data and is the fastest backend for small LPs and QPs
(a handful of variables, tens of rows), such as the polar programs of
`closure.metrics.task_resistance` (benchmarks/metrics_speed.py measures
it against Clarabel): an active-set method has no interior-point
iterations to run, and its answers are vertices of the active set, not
interior-point approximations. Not a default for any program class: it
has no Farkas certificates, and dense data do not scale. Translation: a
Zero row becomes ``b ≤ a·x ≤ b`` (DAQP's equality sense 5), a NonNeg row
``a·x ≤ b``; P goes in dense (programs beyond `MAX_DENSE_ENTRIES` are
refused, and `DaqpBackend.max_dense_entries` says so ahead). A one-shot LP
passes no H; the prepared workspace (`daqp.Model`) needs one and gets
zeros, which DAQP solves by proximal-point iterations, whose drift of the
duals this module turns off by default (``eta_prox=1e-12``, as qpsolvers
does; the user's value wins).

Conventions of this backend:

- Duals: DAQP's multipliers λ (H x + f + Aᵀλ = 0, λ ≥ 0 on active upper
  bounds) already are Clarabel's ``y``.
- INFEASIBLE (DAQP's exit flag −1) comes without a Farkas certificate
  (``y`` is None). UNBOUNDED (−3) comes with a ray when a second DAQP solve
  of the recession LP (min qᵀd, Zero rows · d = 0, NonNeg rows · d ≤ 0,
  ‖d‖∞ ≤ 1, P d = 0) finds one that `unbounded_ray` accepts, else ``x`` is None.
- ``solve_time`` is DAQP's own setup and solve time (``info``), the wall time
  of the call minus that being ``build_time`` with the dense translation.
- Redundant Zero rows (linearly dependent equalities) end in DAQP's exit
  flag −6 (initial working set overdetermined): NUMERICAL_ERROR.
"""

from __future__ import annotations

import math
from functools import lru_cache
from time import perf_counter
from typing import Any

import daqp
import numpy as np

from .backend import Backend, PendingPreparedSolver, build_time, stack_rows, unbounded_ray
from .conic import ConicProgram, ProgramClass, dense_vector
from .errors import SolverError
from .options import native_options
from .solution import Solution, Status

_STATUS = {
    1: Status.OPTIMAL,
    2: Status.OPTIMAL,          # optimal with soft constraints relaxed (none are made here)
    -1: Status.INFEASIBLE,
    -2: Status.NUMERICAL_ERROR,  # cycling
    -3: Status.UNBOUNDED,
    -4: Status.ITERATION_LIMIT,
    -5: Status.NUMERICAL_ERROR,  # P not positive semidefinite
    -6: Status.NUMERICAL_ERROR,  # initial working set overdetermined
}
_EQUALITY = 5
_DEFAULTS = {"eta_prox": 1e-12}
#: DAQP's stand-in for an absent bound
_INF = 1e30


@lru_cache(maxsize=1)
def _known_settings():
    return frozenset(daqp.Model().settings)


def _settings(options):
    """DAQP's settings from the options (common names translated); unknown ones raise."""
    settings = dict(_DEFAULTS)
    settings.update(native_options("daqp", options))
    unknown = sorted(set(settings) - _known_settings())
    if unknown:
        raise SolverError(f"unknown DAQP setting(s) {', '.join(map(repr, unknown))}; "
                          f"known: {', '.join(sorted(_known_settings()))}", "daqp")
    return settings


#: most entries of the dense A (and P) this backend builds: 32 MB of float64
MAX_DENSE_ENTRIES = 4_000_000


def _dense_entries(program):
    return program.m * program.n + (program.n ** 2 if program.P is not None else 0)


class _Dense:
    """The program in DAQP's form: H (None for an LP), f, A, bounds and senses."""

    def __init__(self, program):
        n, m = program.n, program.m
        entries = _dense_entries(program)
        if entries > MAX_DENSE_ENTRIES:
            raise SolverError(f"DAQP works on dense data: this program ({m} rows, {n} columns) "
                              f"needs {entries} entries, more than MAX_DENSE_ENTRIES = "
                              f"{MAX_DENSE_ENTRIES}; use a sparse backend (clarabel, highs)",
                              "daqp")
        self.lp = program.P is None
        self.H = None if self.lp else program.P.toarray()
        self.A = program.A.toarray()
        zero = program.row_kind == 0
        self.sense = np.where(zero, _EQUALITY, 0).astype(np.int32)
        self.zero = zero
        self.set_b(program.b)
        self.f = np.array(program.q, dtype=float)

    @classmethod
    def of_arrays(cls, A, sense, upper, lower, f):
        """An LP in DAQP's form from its arrays as they are."""
        self = cls.__new__(cls)
        self.lp, self.H, self.f, self.A = True, None, f, A
        self.sense, self.upper, self.lower = sense, upper, lower
        return self

    def set_b(self, b):
        self.upper = np.array(b, dtype=float)
        self.lower = np.where(self.zero, self.upper, -_INF)


class _Scatter:
    """Writes the CSC nonzeros of a fixed pattern into a new dense matrix."""

    def __init__(self, A):
        self.shape = A.shape
        self.rows = A.indices
        self.cols = np.repeat(np.arange(A.shape[1]), np.diff(A.indptr))

    def __call__(self, values):
        out = np.zeros(self.shape)
        out[self.rows, self.cols] = values
        return out


def _call(dense, settings):
    try:
        x, _, flag, info = daqp.solve(dense.H, dense.f, dense.A, dense.upper, dense.lower,
                                      dense.sense, **settings)
    except (TypeError, ValueError) as exc:
        raise SolverError(f"DAQP rejected its settings or data: {exc}", "daqp") from exc
    return x, int(flag), info


class _Workspace:
    """A `daqp.Model` set up on a `_Dense` program: new f or bounds re-solve warm.

    Called like `_call`; it runs the setup again only when the dense data
    object or its A was replaced (new A or P).
    """

    def __init__(self, settings):
        self.model = daqp.Model()
        self.model.settings = {**self.model.settings, **settings}
        self.dense = self.A = self.f = self.upper = None

    def __call__(self, dense, settings):
        try:
            if dense is not self.dense or dense.A is not self.A:
                n = dense.f.shape[0]
                H = np.zeros((n, n)) if dense.H is None else dense.H  # the Model needs one
                flag, _ = self.model.setup(H, dense.f, dense.A, dense.upper, dense.lower,
                                           dense.sense)
                if flag < 0:
                    return None, int(flag), {"setup_time": 0.0, "solve_time": 0.0,
                                             "iterations": 0, "nodes": 0, "lam": None}
                self.dense, self.A, self.f, self.upper = dense, dense.A, dense.f, dense.upper
            else:
                if dense.f is not self.f:
                    self.model.update(f=dense.f)
                    self.f = dense.f
                if dense.upper is not self.upper:
                    self.model.update(bupper=dense.upper, blower=dense.lower)
                    self.upper = dense.upper
            x, _, flag, info = self.model.solve()
        except (TypeError, ValueError) as exc:
            raise SolverError(f"DAQP rejected its data: {exc}", "daqp") from exc
        return x, int(flag), info


def _ray(program, dense, settings):
    """A checked ray of an unbounded program from DAQP's recession LP, or None."""
    n = program.n
    rows = [dense.A]
    senses = [dense.sense]
    if program.P is not None:
        rows.append(dense.H)
        senses.append(np.full(n, _EQUALITY, dtype=np.int32))
    A = np.vstack(rows)
    # the first n bounds are DAQP's simple bounds |d_j| ≤ 1, then the rows with right side 0
    zero_rows = np.concatenate([dense.zero] + ([np.ones(n, bool)] if program.P is not None else []))
    recession = _Dense.of_arrays(
        A, np.concatenate([np.zeros(n, dtype=np.int32)] + senses),
        np.concatenate([np.ones(n), np.zeros(A.shape[0])]),
        np.concatenate([-np.ones(n), np.where(zero_rows, 0.0, -_INF)]), dense.f)
    x, flag, _ = _call(recession, settings)
    if _STATUS.get(flag) is not Status.OPTIMAL:
        return None
    return unbounded_ray(program, np.array(x, dtype=float))


def _solution(program_now, dense, settings, t0, call=_call):
    """The Solution of one DAQP call; `program_now()` gives the program (for a ray)."""
    x, flag, info = call(dense, settings)
    status = _STATUS.get(flag, Status.UNKNOWN)
    solve_time = info["setup_time"] + info["solve_time"]
    y = None
    if status is Status.OPTIMAL:
        y = info["lam"]
        objective = float(dense.f @ x) if dense.lp else float(dense.f @ x + 0.5 * x @ dense.H @ x)
        if not (math.isfinite(objective) and math.isfinite(x @ x) and math.isfinite(y @ y)):
            status, x, y, objective = Status.NUMERICAL_ERROR, None, None, float("nan")
    elif status is Status.UNBOUNDED:
        x = _ray(program_now(), dense, settings)
        objective = -np.inf
    else:
        x = None
        objective = np.inf if status is Status.INFEASIBLE else float("nan")
    extras = {"exitflag": flag, "nodes": info["nodes"]}
    return Solution(status, x, y, objective, "daqp", build_time(t0, solve_time), solve_time,
                    info["iterations"], extras)


class DaqpBackend(Backend):
    """DAQP's dual active-set method on dense data: LP and QP, up to `MAX_DENSE_ENTRIES`."""

    name = "daqp"
    classes = frozenset({ProgramClass.LP, ProgramClass.QP})
    reuses = True

    @property
    def max_dense_entries(self) -> int:
        """The module's `MAX_DENSE_ENTRIES`, read at each call."""
        return MAX_DENSE_ENTRIES

    def solve(self, program: ConicProgram, options: dict[str, Any]) -> Solution:
        """One DAQP solve of `program` (dense: SolverError beyond `MAX_DENSE_ENTRIES`)."""
        self.check_class(program)
        t0 = perf_counter()
        return _solution(lambda: program, _Dense(program), _settings(options), t0)

    def prepare(self, program: ConicProgram, options: dict[str, Any]) -> DaqpPrepared:
        """A `DaqpPrepared` keeping one DAQP workspace for `program`."""
        return DaqpPrepared(self, program, options)


class DaqpPrepared(PendingPreparedSolver):
    """Keeps one DAQP workspace (`daqp.Model`) and swaps in new q and b.

    New q and b are passed with `daqp.Model.update`, and the solve starts
    from the previous active set; new A or P set the workspace up again.
    New q and b given as finite float vectors of the right length are used
    as they are (`program` is brought up to date when read); anything else
    goes through `ConicProgram.with_data` and its checks.
    """

    reuses = True

    def __init__(self, backend: Backend, program: ConicProgram, options: dict[str, Any]):
        super().__init__(backend, program, options)  # sets the program: `_program_set`
        self._settings = _settings(options)
        self._workspace = _Workspace(self._settings)

    def _solve(self, q, A, b, P):
        t0 = perf_counter()
        dense = self._dense
        if P is not None or not (A is None or self._is_values(A, "A")):
            self.program = self.program.with_data(q=q, A=A, b=b, P=P)
            dense = self._dense
        else:
            self._set(q=q, b=b, A=A)
        return _solution(lambda: self.program, dense, self._settings, t0, self._workspace)

    def _program_set(self, program):
        self._dense = _Dense(program)
        self._scatter = None

    def _sizes(self, key):
        p = self._program
        return {"q": p.n, "b": p.m, "A": p.A.nnz}[key]

    def _is_values(self, value, key):
        """Whether `value` is a finite float vector of the right length (used as it is)."""
        return (isinstance(value, np.ndarray) and value.shape == (self._sizes(key),)
                and value.dtype == np.float64 and math.isfinite(value @ value))

    def _set(self, **new):
        """Check every new vector first, then apply them all (none when one is bad)."""
        checked = {key: (value if self._is_values(value, key)
                         else dense_vector(value, key, self._sizes(key))).copy()
                   for key, value in new.items() if value is not None}
        dense = self._dense
        for key, value in checked.items():
            self._pending[key] = value
            if key == "q":
                dense.f = value
            elif key == "b":
                dense.set_b(value)
            else:
                if self._scatter is None:
                    self._scatter = _Scatter(self._program.A)
                dense.A = self._scatter(value)

    def _solve_many(self, q, b, A):
        """One Solution per row of q or b (after a new A), checked once, solved in one loop."""
        rows = stack_rows(q, b, self._program)
        if A is not None:
            if not self._is_values(A, "A"):
                return super()._solve_many(q, b, A)
            self._set(A=A)
        dense, key = self._dense, "q" if q is not None else "b"
        out = []
        for row in rows:
            t0 = perf_counter()
            self._pending[key] = row
            if key == "q":
                dense.f = row
            else:
                dense.set_b(row)
            out.append(_solution(lambda: self.program, dense, self._settings, t0,
                                 self._workspace))
        return out


BACKEND = DaqpBackend()
