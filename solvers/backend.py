"""The contract every backend module fulfils, the generic re-solve, and shared helpers."""

from __future__ import annotations

import abc
import os
import threading
from collections import OrderedDict
from collections.abc import Hashable
from time import perf_counter
from typing import Any, ClassVar, NamedTuple

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike

from .conic import ConicProgram, NonNeg, ProgramClass, Zero, cone_violation
from .errors import InputError, SolverError, backend_failure
from .solution import Solution, Status


class Backend(abc.ABC):
    """One solver behind the neutral program.

    Subclasses set the capability attributes and implement `solve`; those
    that can reuse a factorisation or a solver instance override `prepare`
    (and set `reuses`).

    Attributes
    ----------
    name : str
        The backend's name in the registry (``"clarabel"``, ``"qpsolvers:piqp"`` ...).
    classes : frozenset of ProgramClass
        The program classes it solves.
    duals : bool
        Whether its answers carry duals ``y`` for continuous programs
        (mixed-integer programs never have them).
    max_dense_entries : int or None
        Most entries of the dense matrices (A, and P for a QP) the backend
        builds, for backends that take their data dense; None for no limit.
    reuses : bool
        Whether `prepare` keeps the solver's state (factorisation, basis,
        workspace) between solves, rather than solving each time afresh.
    """

    name: str = ""
    classes: frozenset[ProgramClass] = frozenset()
    duals: bool = True
    max_dense_entries: int | None = None
    reuses: bool = False

    @abc.abstractmethod
    def solve(self, program: ConicProgram, options: dict[str, Any]) -> Solution:
        """Solve `program` once with these options (common names and the solver's own).

        Returns a `Solution` whatever the status; raises `SolverError` when the
        solver fails or refuses the program (the registry's `solvers.solve`
        turns any other exception into one).
        """

    def prepare(self, program: ConicProgram, options: dict[str, Any]) -> PreparedSolver:
        """A `PreparedSolver` for re-solving `program` with new numbers.

        This generic one solves afresh each time; backends that keep their
        solver's state between solves return their own subclass.
        """
        return PreparedSolver(self, program, options)

    def accepts(self, kind: ProgramClass | str, dense_entries: int = 0) -> bool:
        """Whether this backend takes programs of class `kind`, at this size.

        Parameters
        ----------
        kind : ProgramClass or its value (``"LP"`` ...)
            The program's class; an unknown one is not accepted.
        dense_entries : int
            The number of entries its dense matrices would have (m·n for A,
            plus n·n for P), checked against `max_dense_entries`; 0 to ask
            about the class alone.
        """
        limit = self.max_dense_entries
        return kind in self.classes and (limit is None or dense_entries <= limit)

    def check_class(self, program: ConicProgram) -> None:
        """Raise SolverError when this backend cannot solve the program's class.

        The message names the backends that can.
        """
        if program.kind not in self.classes:
            from .registry import backends_for

            able = ", ".join(backends_for(program.kind)) or "none installed"
            raise SolverError(
                f"backend {self.name!r} cannot solve {program.kind} programs "
                f"(it solves {', '.join(sorted(map(str, self.classes)))}); "
                f"backends that can: {able}"
            )

    def __repr__(self) -> str:
        return f"<backend {self.name}: {', '.join(sorted(map(str, self.classes)))}>"


class PreparedSolver:
    """A program's structure bound to one backend, re-solved with new numbers.

    ``solve(q=..., A=..., b=..., P=...)`` takes new data of the same sparsity
    (A and P as matrices of the same pattern, or as the vector of their CSC
    nonzeros). This generic version re-solves from scratch; backends that can
    update their solver in place subclass it, override the hooks `_solve`
    (and `_solve_many` where a loop of `_solve` does more work than needed),
    and say so in `reuses`. ``program`` is the program as last given, to be
    read: new numbers go through `solve` (or `solve_many`), which keeps the
    solver in step.

    Malformed new data raise `InputError` (a ValueError); every other failure
    reaches the caller as `SolverError`.
    """

    reuses: ClassVar[bool] = False

    def __init__(self, backend: Backend, program: ConicProgram, options: dict[str, Any]):
        backend.check_class(program)
        self.backend = backend
        self.program = program
        self.options = dict(options)

    def solve(self, q: ArrayLike | None = None, A: Any = None, b: ArrayLike | None = None,
              P: Any = None) -> Solution:
        """The Solution for the program with the given new data (the last program if none).

        Parameters
        ----------
        q, b : (n,) and (m,) arrays, optional
            New cost and right-hand side.
        A, P : sparse matrix, array or (nnz,) array of CSC nonzeros, optional
            New values on the prepared sparsity patterns.
        """
        try:
            return self._solve(q, A, b, P)
        except (SolverError, InputError):
            raise
        except Exception as exc:
            raise backend_failure(self.backend.name, "a prepared solve", exc) from exc

    def solve_many(self, q: ArrayLike | None = None, b: ArrayLike | None = None,
                   A: Any = None) -> list[Solution]:
        """One Solution per row of q (k, n) or b (k, m); A (same pattern), if given, first.

        The other data stay as they are and the program is left with the
        last row.
        """
        try:
            return self._solve_many(q, b, A)
        except (SolverError, InputError):
            raise
        except Exception as exc:
            raise backend_failure(self.backend.name, "a prepared solve", exc) from exc

    def _solve(self, q: ArrayLike | None, A: Any, b: ArrayLike | None, P: Any) -> Solution:
        """Hook of `solve`: apply the new data and solve (here, afresh with the backend)."""
        if q is not None or A is not None or b is not None or P is not None:
            self.program = self.program.with_data(q=q, A=A, b=b, P=P)
        return self.backend.solve(self.program, self.options)

    def _solve_many(self, q: ArrayLike | None, b: ArrayLike | None, A: Any) -> list[Solution]:
        """Hook of `solve_many`: here `_solve` per row, the new A with the first."""
        rows = stack_rows(q, b, self.program)
        key = "q" if q is not None else "b"
        out = []
        for i, row in enumerate(rows):
            new = {key: row, "A": A} if i == 0 and A is not None else {key: row}
            out.append(self._solve(new.get("q"), new.get("A"), new.get("b"), None))
        return out

    def __repr__(self) -> str:
        return f"<prepared {self.program!r} on {self.backend.name} (reuses={self.reuses})>"


class PendingPreparedSolver(PreparedSolver):
    """A prepared solver that takes new vectors without rebuilding its program at once.

    New data go to the solver directly and wait in ``_pending``; `program`
    applies them (`ConicProgram.with_data`) when it is read. Setting
    `program` drops what is pending and calls `_program_set`.
    """

    @property
    def program(self) -> ConicProgram:
        """The program with every pending new vector applied."""
        if self._pending:
            self._program = self._program.with_data(**self._pending)
            self._pending = {}
        return self._program

    @program.setter
    def program(self, value: ConicProgram) -> None:
        """Set a whole new program; the subclass's `_program_set` brings its solver in step."""
        self._program, self._pending = value, {}
        self._program_set(value)

    def _program_set(self, program: ConicProgram) -> None:
        """Hook: a new program was set (also the first, from `PreparedSolver.__init__`)."""


def stack_rows(q: ArrayLike | None, b: ArrayLike | None, program: ConicProgram) -> np.ndarray:
    """The rows given to `PreparedSolver.solve_many`, as a checked (k, size) float array.

    Exactly one of `q` (rows of length n) and `b` (rows of length m) is
    given; `InputError` (a ValueError) naming it when it is not a finite
    (k, size) array of numbers.
    """
    if (q is None) == (b is None):
        raise InputError("solve_many needs exactly one of q and b")
    name, value, size = ("q", q, program.n) if q is not None else ("b", b, program.m)
    try:
        rows = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a (k, {size}) array of numbers") from None
    if rows.ndim != 2 or rows.shape[1] != size:
        raise InputError(f"{name} must be a (k, {size}) array, got shape {rows.shape}")
    if not np.isfinite(rows).all():
        raise InputError(f"{name} must be finite (no NaN or inf)")
    return rows


class PreparedPool:
    """Idle prepared solvers by key, each lent to one caller at a time.

    `take` removes an idle solver for a key (None when there is none) and
    `give` puts it back after use, so two threads never use one solver at
    once. A process forked from this one starts with an empty pool. At most
    `size` keys are kept (the least recently given is dropped first), with
    up to `per_key` idle solvers each.
    """

    def __init__(self, size: int = 16, per_key: int = 2):
        self.size, self.per_key = int(size), int(per_key)
        self._reset()
        if hasattr(os, "register_at_fork"):  # not on Windows
            os.register_at_fork(after_in_child=self._reset)

    def _reset(self):
        self._lock = threading.Lock()
        self._idle = OrderedDict()

    def take(self, key: Hashable) -> PreparedSolver | None:
        """An idle solver for `key`, now owned by the caller, or None."""
        with self._lock:
            stack = self._idle.get(key)
            return stack.pop() if stack else None

    def give(self, key: Hashable, prepared: PreparedSolver) -> None:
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

    def clear(self) -> None:
        """Drop every idle solver."""
        with self._lock:
            self._idle.clear()

    def __len__(self) -> int:
        with self._lock:
            return sum(len(stack) for stack in self._idle.values())


class Answer(NamedTuple):
    """A backend's answer before its timings are known: a `Solution`'s other fields.

    For backends that may revise a first answer with more solves (a status
    settled by a feasibility solve, an optimum checked against a ray): they
    work on Answers and build the Solution once, at the end, with `solution`.
    """

    status: Status
    x: np.ndarray | None
    y: np.ndarray | None
    objective: float
    iterations: int | None
    extras: dict[str, Any]

    def solution(self, backend: str, started: float, solve_time: float) -> Solution:
        """The Solution, with `solve_time` and the `build_time` since `started`."""
        return Solution(self.status, self.x, self.y, self.objective, backend,
                        build_time(started, solve_time), solve_time, self.iterations,
                        self.extras)


def build_time(started: float, solve_time: float) -> float:
    """Seconds of translation in a solve begun at `started` (a `perf_counter` reading).

    The wall time since `started` less `solve_time` (the solver's own
    calls), never negative: a backend calls it just before it builds its
    `Solution`, so that the Solution is built once with both timings.
    """
    return max(0.0, perf_counter() - started - solve_time)


def recession_program(program: ConicProgram) -> ConicProgram:
    """min qᵀd over the recession directions: −A d ∈ K, P d = 0, ‖d‖∞ ≤ 1.

    A feasible convex program is unbounded below exactly when this LP (or
    SOCP) has a negative optimum; its solution d is then a ray.
    """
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


def empty_program_answer(program: ConicProgram) -> tuple[Status, np.ndarray | None, np.ndarray]:
    """(status, x, y) of a program with no variables: s = b must lie in K.

    Infeasible programs get the Farkas certificate y = ±e_i of the most
    violated row (Aᵀy = 0 trivially, bᵀy < 0, y ∈ K*).
    """
    if cone_violation(program.b, program.cones) <= 1e-9:
        return Status.OPTIMAL, np.zeros(0), np.zeros(program.m)
    y = np.zeros(program.m)
    i = int(np.argmax(np.where(program.row_kind == 0, np.abs(program.b), -program.b)))
    y[i] = -np.sign(program.b[i]) if program.row_kind[i] == 0 else 1.0
    return Status.INFEASIBLE, None, y


def farkas_certificate(program: ConicProgram, y: np.ndarray | None,
                       eps: float = 1e-5) -> np.ndarray | None:
    """`y` when it certifies infeasibility (Aᵀy ≈ 0, bᵀy < 0, y ∈ K*), else None."""
    if y is None:
        return None
    size = np.max(np.abs(y), initial=0.0)
    by = float(program.b @ y)
    if size == 0.0 or by >= 0.0:
        return None
    if cone_violation(y, program.cones, zero_is_free=True) > eps * size:
        return None
    if np.max(np.abs(program.A.T @ y), initial=0.0) > eps * max(size, -by):
        return None
    return y


def unbounded_ray(program: ConicProgram, x: np.ndarray | None,
                  eps: float = 1e-5) -> np.ndarray | None:
    """`x` when it is a ray of unboundedness (−Ax ∈ K, Px ≈ 0, qᵀx < 0), else None."""
    if x is None:
        return None
    size = np.max(np.abs(x), initial=0.0)
    qx = float(program.q @ x)
    if size == 0.0 or qx >= 0.0:
        return None
    tol = eps * max(size, -qx)
    if cone_violation(-(program.A @ x), program.cones) > tol:
        return None
    if program.P is not None and np.max(np.abs(program.P @ x), initial=0.0) > tol:
        return None
    return x


def objective_of(program: ConicProgram, x: np.ndarray | None) -> float:
    """½ xᵀ P x + qᵀ x, or nan when x is None."""
    if x is None:
        return float("nan")
    value = float(program.q @ x)
    if program.P is not None:
        value += 0.5 * float(x @ (program.P @ x))
    return value


def finite_or_none(v: ArrayLike | None, size: int) -> np.ndarray | None:
    """An array of floats of the given size, or None when the solver gave none."""
    if v is None:
        return None
    arr = np.asarray(v, dtype=float).ravel()
    if arr.shape[0] != size or not np.isfinite(arr).all():
        return None
    return arr
