"""The contract every backend module fulfils, and the generic re-solve."""

from __future__ import annotations

import os
import threading
from collections import OrderedDict
from time import perf_counter

import numpy as np

from .errors import SolverError
from .program import ConicProgram, ProgramClass
from .program import cone_violation as _cone_violation
from .solution import Solution, Status


class Backend:
    """One solver behind the neutral program.

    Subclasses set `name` and `classes` and implement `solve`; those that can
    reuse a factorisation or a solver instance override `prepare`.
    """

    name: str = ""
    classes: frozenset = frozenset()
    #: whether the solver returns duals y (MILP never does)
    duals: bool = True

    def solve(self, program: ConicProgram, options: dict) -> Solution:  # pragma: no cover
        raise NotImplementedError

    def prepare(self, program: ConicProgram, options: dict) -> "PreparedSolver":
        return PreparedSolver(self, program, options)

    def check_class(self, program: ConicProgram):
        """Raise SolverError when this backend cannot solve the program's class."""
        if program.kind not in self.classes:
            from .registry import backends_for

            able = ", ".join(backends_for(program.kind)) or "none installed"
            raise SolverError(
                f"backend {self.name!r} cannot solve {program.kind} programs "
                f"(it solves {', '.join(sorted(map(str, self.classes)))}); "
                f"backends that can: {able}"
            )

    def __repr__(self):
        return f"<backend {self.name}: {', '.join(sorted(map(str, self.classes)))}>"


class PreparedSolver:
    """A program's structure bound to one backend, re-solved with new numbers.

    ``solve(q=..., A=..., b=..., P=...)`` takes new data of the same sparsity
    (A and P as matrices of the same pattern, or as the vector of their CSC
    nonzeros). This generic version re-solves from scratch; backends that can
    update their solver in place subclass it, and say so in `reuses`.
    ``program`` is the program as last given, to be read: new numbers go
    through `solve` (or `solve_many`), which keeps the solver in step.
    """

    reuses = False

    def __init__(self, backend: Backend, program: ConicProgram, options: dict):
        backend.check_class(program)
        self.backend = backend
        self.program = program
        self.options = dict(options)

    def solve(self, q=None, A=None, b=None, P=None) -> Solution:
        if q is not None or A is not None or b is not None or P is not None:
            self.program = self.program.with_data(q=q, A=A, b=b, P=P)
        return self.backend.solve(self.program, self.options)

    def solve_many(self, q=None, b=None, A=None) -> list:
        """One Solution per row of q (k, n) or b (k, m); A (same pattern), if given, first.

        The other data stay as they are and the program is left with the
        last row. This version calls `solve` per row; backends whose per-call
        cost is mostly translation override it.
        """
        rows = _stack(q, b, self.program)
        key = "q" if q is not None else "b"
        out = []
        for i, row in enumerate(rows):
            new = {key: row, "A": A} if i == 0 and A is not None else {key: row}
            out.append(self.solve(**new))
        return out

    def __repr__(self):
        return f"<prepared {self.program!r} on {self.backend.name} (reuses={self.reuses})>"


class PendingPreparedSolver(PreparedSolver):
    """A prepared solver that takes new vectors without rebuilding its program at once.

    New data go to the solver directly and wait in ``_pending``; `program`
    applies them (`ConicProgram.with_data`) when it is read. Setting
    `program` drops what is pending and calls `_program_set`.
    """

    @property
    def program(self):
        if self._pending:
            self._program = self._program.with_data(**self._pending)
            self._pending = {}
        return self._program

    @program.setter
    def program(self, value):
        self._program, self._pending = value, {}
        self._program_set(value)

    def _program_set(self, program):
        """Hook: a new program was set."""


def _stack(q, b, program):
    """The rows given to `PreparedSolver.solve_many`, as a checked (k, size) float array."""
    if (q is None) == (b is None):
        raise ValueError("solve_many needs exactly one of q and b")
    name, value, size = ("q", q, program.n) if q is not None else ("b", b, program.m)
    try:
        rows = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a (k, {size}) array of numbers") from None
    if rows.ndim != 2 or rows.shape[1] != size:
        raise ValueError(f"{name} must be a (k, {size}) array, got shape {rows.shape}")
    if not np.isfinite(rows).all():
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return rows


class PreparedPool:
    """Idle prepared solvers by key, each lent to one caller at a time.

    `take` removes an idle solver for a key (None when there is none) and
    `give` puts it back after use, so two threads never use one solver at
    once. A process forked from this one starts with an empty pool. At most
    `size` keys are kept (the least recently given is dropped first), with
    up to `per_key` idle solvers each.
    """

    def __init__(self, size=16, per_key=2):
        self.size, self.per_key = int(size), int(per_key)
        self._reset()
        if hasattr(os, "register_at_fork"):
            os.register_at_fork(after_in_child=self._reset)

    def _reset(self):
        self._lock = threading.Lock()
        self._idle = OrderedDict()

    def take(self, key):
        """An idle solver for `key`, now owned by the caller, or None."""
        with self._lock:
            stack = self._idle.get(key)
            return stack.pop() if stack else None

    def give(self, key, prepared):
        """Return a solver taken (or prepared) for `key` once its caller is done with it."""
        with self._lock:
            stack = self._idle.get(key)
            if stack is None:
                stack = self._idle[key] = []
                while len(self._idle) > self.size:
                    self._idle.popitem(last=False)
            else:
                self._idle.move_to_end(key)
            if len(stack) < self.per_key:
                stack.append(prepared)

    def clear(self):
        """Drop every idle solver."""
        with self._lock:
            self._idle.clear()

    def __len__(self):
        with self._lock:
            return sum(len(stack) for stack in self._idle.values())


def recession_program(program: ConicProgram) -> ConicProgram:
    """min qᵀd over the recession directions: −A d ∈ K, P d = 0, ‖d‖∞ ≤ 1.

    A feasible convex program is unbounded below exactly when this LP (or
    SOCP) has a negative optimum; its solution d is then a ray.
    """
    import scipy.sparse as sp

    from .program import NonNeg, Zero

    n = program.n
    blocks, cones = [program.A], list(program.cones)
    if program.P is not None:
        blocks.append(program.P)
        cones.append(Zero(n))
    eye = sp.identity(n, format="csc")
    blocks += [eye, -eye]
    cones.append(NonNeg(2 * n))
    A = sp.vstack(blocks, format="csc")
    b = np.zeros(A.shape[0])
    b[-2 * n:] = 1.0
    return ConicProgram(program.q, A, b, cones)


def empty_program_answer(program: ConicProgram):
    """(status, x, y) of a program with no variables: s = b must lie in K.

    Infeasible programs get the Farkas certificate y = ±e_i of the most
    violated row (Aᵀy = 0 trivially, bᵀy < 0, y ∈ K*).
    """
    from .program import cone_violation

    if cone_violation(program.b, program.cones) <= 1e-9:
        return Status.OPTIMAL, np.zeros(0), np.zeros(program.m)
    y = np.zeros(program.m)
    i = int(np.argmax(np.where(program.row_kind == 0, np.abs(program.b), -program.b)))
    y[i] = -np.sign(program.b[i]) if program.row_kind[i] == 0 else 1.0
    return Status.INFEASIBLE, None, y


def farkas_certificate(program, y, eps=1e-5):
    """`y` when it certifies infeasibility (Aᵀy ≈ 0, bᵀy < 0, y ∈ K*), else None."""
    if y is None:
        return None
    size = np.max(np.abs(y), initial=0.0)
    by = float(program.b @ y)
    if size == 0.0 or by >= 0.0:
        return None
    if _cone_violation(y, program.cones, zero_is_free=True) > eps * size:
        return None
    if np.max(np.abs(program.A.T @ y), initial=0.0) > eps * max(size, -by):
        return None
    return y


def unbounded_ray(program, x, eps=1e-5):
    """`x` when it is a ray of unboundedness (−Ax ∈ K, Px ≈ 0, qᵀx < 0), else None."""
    if x is None:
        return None
    size = np.max(np.abs(x), initial=0.0)
    qx = float(program.q @ x)
    if size == 0.0 or qx >= 0.0:
        return None
    tol = eps * max(size, -qx)
    if _cone_violation(-(program.A @ x), program.cones) > tol:
        return None
    if program.P is not None and np.max(np.abs(program.P @ x), initial=0.0) > tol:
        return None
    return x


def objective_of(program: ConicProgram, x):
    """½ xᵀ P x + qᵀ x, or nan when x is None."""
    if x is None:
        return float("nan")
    value = float(program.q @ x)
    if program.P is not None:
        value += 0.5 * float(x @ (program.P @ x))
    return value


def finite_or_none(v, size):
    """An array of floats of the given size, or None when the solver gave none."""
    if v is None:
        return None
    arr = np.asarray(v, dtype=float).ravel()
    if arr.shape[0] != size or not np.isfinite(arr).all():
        return None
    return arr


__all__ = ["Backend", "PreparedSolver", "PendingPreparedSolver", "PreparedPool", "objective_of",
           "recession_program", "empty_program_answer", "farkas_certificate", "unbounded_ray",
           "finite_or_none", "Solution", "Status", "SolverError", "ProgramClass", "perf_counter"]
