"""The neutral conic program every backend translates from.

Clarabel's standard form::

    minimize    ½ xᵀ P x + qᵀ x
    subject to  A x + s = b,   s ∈ K = K_1 × K_2 × ...,
                x_j ∈ ℤ for j in `integer`

with each K_i one of `Zero(m)` (s = 0), `NonNeg(m)` (s ≥ 0) or `SOC(k)`
(s_0 ≥ ‖s_1:k‖). Cones may come in any order and repeat.
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike

from .errors import InputError

if TYPE_CHECKING:
    import cvxpy

_T = TypeVar("_T")


@dataclass(frozen=True)
class Zero:
    """The zero cone {0}^dim: rows that hold with equality, A x = b."""

    dim: int


@dataclass(frozen=True)
class NonNeg:
    """The nonnegative orthant R₊^dim: rows A x ≤ b."""

    dim: int


@dataclass(frozen=True)
class SOC:
    """The second-order cone {s ∈ R^dim : s_0 ≥ ‖s_1:dim‖}."""

    dim: int


Cone = Zero | NonNeg | SOC
CONE_TYPES = (Zero, NonNeg, SOC)


class ProgramClass(str, enum.Enum):
    """The class of a program, which decides which backends can solve it."""

    LP = "LP"
    QP = "QP"
    SOCP = "SOCP"
    QPSOC = "QP+SOC"
    MILP = "MILP"
    MIQP = "MIQP"
    MISOCP = "MISOCP"

    def __str__(self) -> str:
        return self.value


def dense_vector(value: ArrayLike, name: str, size: int | None = None) -> np.ndarray:
    """`value` as a finite 1-D float64 array, checked.

    Parameters
    ----------
    value : array_like
        The numbers.
    name : str
        The argument's name, for the error message.
    size : int, optional
        The required length.

    Returns
    -------
    (size,) float64 array
        ``np.asarray(value, dtype=float)``: not a copy when `value` already
        is such an array.

    Raises
    ------
    InputError
        (a ValueError) naming `name` when `value` is not numbers, not 1-D,
        of another length, or not finite.
    """
    _refuse_complex(value, name, "a 1-D array of real numbers")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a 1-D array of numbers") from None
    if arr.ndim != 1:
        raise InputError(f"{name} must be a 1-D array, got shape {arr.shape}")
    if size is not None and arr.shape[0] != size:
        raise InputError(f"{name} must have length {size}, got {arr.shape[0]}")
    if not np.isfinite(arr).all():
        raise InputError(f"{name} must be finite (no NaN or inf)")
    return arr


def _refuse_complex(value, name, expected):
    """InputError naming `name` for complex values or data numpy cannot make an array of."""
    try:
        complex_values = np.iscomplexobj(value.data if sp.issparse(value) else value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be {expected}") from None
    if complex_values:
        raise InputError(f"{name} must be {expected}, got complex values")


def _sparse_matrix(value, name, shape=None, why=""):
    _refuse_complex(value, name, "a 2-D array or sparse matrix of real numbers")
    try:
        mat = sp.csc_matrix(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a 2-D array or sparse matrix: {exc}") from None
    if shape is not None and mat.shape != shape:
        raise InputError(f"{name} must have shape {shape}, got {mat.shape}{why}")
    if not np.isfinite(mat.data).all():
        raise InputError(f"{name} must be finite (no NaN or inf)")
    mat.sum_duplicates()
    mat.sort_indices()
    return mat


def _cone_list(cones):
    if isinstance(cones, CONE_TYPES):
        cones = [cones]
    try:
        cones = tuple(cones)
    except TypeError:
        raise InputError("cones must be a list of Zero, NonNeg and SOC cones") from None
    for i, cone in enumerate(cones):
        if not isinstance(cone, CONE_TYPES):
            raise InputError(
                f"cones[{i}] must be Zero, NonNeg or SOC, got {type(cone).__name__}"
            )
        if not isinstance(cone.dim, (int, np.integer)) or cone.dim < 1:
            raise InputError(f"cones[{i}].dim must be a positive integer, got {cone.dim!r}")
    return cones


def _integer_mask(integer, n):
    if integer is None:
        return None
    arr = np.asarray(integer)
    if arr.dtype == bool:
        if arr.shape != (n,):
            raise InputError(f"integer must be a boolean mask of length {n}, got shape {arr.shape}")
        mask = arr.copy()
    else:
        if arr.ndim != 1 or (arr.size and not np.issubdtype(arr.dtype, np.integer)):
            raise InputError("integer must be a boolean mask or an array of column indices")
        if arr.size and (arr.min() < 0 or arr.max() >= n):
            raise InputError(f"integer indices must lie in [0, {n}), got {arr.min()}..{arr.max()}")
        mask = np.zeros(n, dtype=bool)
        mask[arr] = True
    return mask if mask.any() else None


class ConicProgram:
    """A convex program in Clarabel's standard form (see the module docstring).

    Parameters
    ----------
    q : (n,) array
        Linear cost.
    A : (m, n) array or sparse matrix
        Constraint matrix; stored in CSC.
    b : (m,) array
        Right-hand side.
    cones : list of Zero, NonNeg, SOC
        Their dimensions add up to m, in the order of A's rows.
    P : (n, n) symmetric positive semidefinite matrix, optional
        Quadratic cost; give the full symmetric matrix (convexity is the
        caller's promise and is not checked).
    integer : (n,) bool mask or array of column indices, optional
        Columns constrained to integer values.

    Raises
    ------
    InputError
        (a ValueError) naming the argument that is malformed.
    """

    q: np.ndarray
    A: sp.csc_matrix
    b: np.ndarray
    cones: tuple[Cone, ...]
    P: sp.csc_matrix | None
    integer: np.ndarray | None

    def __init__(self, q: ArrayLike, A: Any, b: ArrayLike, cones: Sequence[Cone] | Cone,
                 P: Any = None, integer: ArrayLike | None = None):
        q = dense_vector(q, "q")
        n = q.shape[0]
        b = dense_vector(b, "b")
        m = b.shape[0]
        A = _sparse_matrix(A, "A", (m, n), f" (rows: len(b) = {m}, columns: len(q) = {n})")
        cones = _cone_list(cones)
        total = sum(int(c.dim) for c in cones)
        if total != m:
            raise InputError(
                f"cones must cover the {m} rows of A exactly; their dimensions add up to {total}"
            )
        if P is not None:
            P = _sparse_matrix(P, "P", (n, n))
            if P.nnz == 0:
                P = None
            else:
                asym = abs(P - P.T)
                if asym.nnz and asym.max() > 1e-9 * max(1.0, abs(P).max()):
                    raise InputError("P must be symmetric: pass the full matrix, not one triangle")
        self.q, self.A, self.b, self.cones, self.P = q, A, b, cones, P
        self.integer = _integer_mask(integer, n)

    @classmethod
    def from_trusted(cls, q: np.ndarray, A: sp.csc_matrix, b: np.ndarray,
                     cones: Sequence[Cone], P: sp.csc_matrix | None = None,
                     integer: np.ndarray | None = None) -> ConicProgram:
        """Build a program from data already validated, without checking them again.

        For program builders that assemble their arrays themselves and call
        this in a loop, where the constructor's checks would cost more than
        the solve. The arrays are kept as they are, not copied: the caller
        gives up changing them. The caller guarantees what the constructor
        would otherwise establish:

        - `q` and `b`: 1-D float64 numpy arrays, finite, of lengths n and m;
        - `A`: a `scipy.sparse` CSC matrix of shape (m, n), float64 data,
          finite, sorted indices, no duplicate entries;
        - `cones`: a tuple or list of `Zero`, `NonNeg` and `SOC` with positive
          integer dimensions adding up to m;
        - `P`: None, or a symmetric (n, n) CSC matrix like `A` with at least
          one stored nonzero (a zero P must be passed as None);
        - `integer`: None, or a boolean mask of length n with at least one
          True (no integer column must be passed as None).

        Data that break these promises give wrong classes or wrong answers,
        not errors: use the constructor for anything else.
        """
        self = cls.__new__(cls)
        self.q, self.A, self.b, self.cones, self.P, self.integer = q, A, b, tuple(cones), P, integer
        return self

    def cached(self, key: str, make: Callable[[], _T]) -> _T:
        """``make()`` computed once per program and kept under `key`.

        For backends' translations of A, b and the cones (row splits, index
        arrays): a program's data are never changed in place (`with_data`
        returns a new program), so what is derived from them stays valid.
        """
        cache = self.__dict__.setdefault("_derived", {})
        value = cache.get(key)
        if value is None:
            value = cache[key] = make()
        return value

    @property
    def n(self) -> int:
        """Number of variables."""
        return self.q.shape[0]

    @property
    def m(self) -> int:
        """Number of constraint rows."""
        return self.b.shape[0]

    @cached_property
    def kind(self) -> ProgramClass:
        """The program's class: LP, QP, SOCP, QP+SOC, MILP, MIQP or MISOCP."""
        has_soc = any(isinstance(c, SOC) for c in self.cones)
        if self.integer is not None:
            if has_soc:
                return ProgramClass.MISOCP
            return ProgramClass.MIQP if self.P is not None else ProgramClass.MILP
        if has_soc:
            return ProgramClass.QPSOC if self.P is not None else ProgramClass.SOCP
        return ProgramClass.QP if self.P is not None else ProgramClass.LP

    @cached_property
    def row_kind(self) -> np.ndarray:
        """Per row, 0 for a Zero cone, 1 for NonNeg, 2 for SOC (an int8 array)."""
        codes = {Zero: 0, NonNeg: 1, SOC: 2}
        return np.repeat(
            np.array([codes[type(c)] for c in self.cones], dtype=np.int8),
            [c.dim for c in self.cones],
        ) if self.cones else np.zeros(0, dtype=np.int8)

    @cached_property
    def soc_blocks(self) -> tuple[tuple[int, int], ...]:
        """(start, dim) of every SOC block, in row order."""
        out, start = [], 0
        for c in self.cones:
            if isinstance(c, SOC):
                out.append((start, c.dim))
            start += c.dim
        return tuple(out)

    @cached_property
    def canonical_order(self) -> np.ndarray | None:
        """Row permutation putting Zero rows first, then NonNeg, then SOC blocks.

        None when the rows already are in that order.
        """
        kinds = self.row_kind
        if kinds.size == 0 or np.all(np.diff(kinds) >= 0):
            return None
        return np.argsort(kinds, kind="stable")

    @cached_property
    def P_triu(self) -> sp.csc_matrix | None:
        """Upper triangle of P in CSC (what Clarabel, OSQP and SCS take), or None."""
        if self.P is None:
            return None
        return sp.triu(self.P, format="csc")

    def with_data(self, q: ArrayLike | None = None, A: Any = None, b: ArrayLike | None = None,
                  P: Any = None) -> ConicProgram:
        """A copy with new numbers; A and P must keep the sparsity pattern.

        A and P may be given as matrices or as the 1-D arrays of their CSC
        nonzeros (see `same_pattern`); what is not given is shared with this
        program. Malformed data raise `InputError` (a ValueError).
        """
        new_q = self.q if q is None else dense_vector(q, "q", self.n)
        new_b = self.b if b is None else dense_vector(b, "b", self.m)
        new_A = self.A if A is None else same_pattern(self.A, A, "A")
        if P is None:
            new_P = self.P
        elif self.P is None:
            raise InputError("P cannot be given to a program that has no quadratic cost")
        else:
            new_P = same_pattern(self.P, P, "P")
        return ConicProgram.from_trusted(new_q, new_A, new_b, self.cones, new_P, self.integer)

    def residuals(self, x: ArrayLike, y: ArrayLike | None = None) -> dict[str, float]:
        """Primal residual, dual residual and duality gap of a candidate (x, y).

        Returns a dict with ``primal`` = distance of b − A x to K (∞-norm
        of the violation), ``dual`` = ‖P x + q + Aᵀ y‖∞ and the distance of
        y to K* (self-dual cones, so K), and ``gap`` = |xᵀPx + qᵀx + bᵀy|,
        all in Clarabel's sign convention (y ∈ K*, Px + q + Aᵀy = 0).
        ``dual`` and ``gap`` only when `y` is given.
        """
        x = np.asarray(x, dtype=float)
        s = self.b - self.A @ x
        out = {"primal": cone_violation(s, self.cones, zero_is_free=False)}
        if y is not None:
            y = np.asarray(y, dtype=float)
            Px = self.P @ x if self.P is not None else np.zeros_like(x)
            r = Px + self.q + self.A.T @ y
            out["dual"] = max(
                float(np.max(np.abs(r), initial=0.0)),
                cone_violation(y, self.cones, zero_is_free=True),
            )
            out["gap"] = float(abs(x @ Px + self.q @ x + self.b @ y))
        return out

    def to_cvxpy(self) -> tuple[cvxpy.Problem, cvxpy.Variable]:
        """The same program as a `cvxpy.Problem`; returns ``(problem, x)``.

        Constraints are built per cone, in order, so that ``problem.constraints[i]``
        belongs to ``cones[i]``; add your own constraints on ``x`` and solve it
        with any solver cvxpy has.
        """
        from .cvxpy_ import build_cvxpy

        problem, x, _ = build_cvxpy(self)
        return problem, x

    def __repr__(self) -> str:
        return (
            f"ConicProgram({self.kind}, n={self.n}, m={self.m}, nnz(A)={self.A.nnz}, "
            f"cones={_cone_summary(self.cones)})"
        )


def _cone_summary(cones):
    counts = {}
    for c in cones:
        key = type(c).__name__
        counts.setdefault(key, [0, 0])
        counts[key][0] += 1
        counts[key][1] += c.dim
    return ", ".join(f"{k}×{v[0]}({v[1]} rows)" for k, v in counts.items()) or "none"


def same_pattern(old: sp.csc_matrix, new: Any, name: str) -> sp.csc_matrix:
    """New values for a sparse matrix with the sparsity pattern of `old`.

    `new` may be a sparse matrix (or dense array) of the same pattern, or the
    1-D array of its nonzero values in CSC order. Returns a new CSC matrix
    with `old`'s pattern; `InputError` (a ValueError) naming `name` when `new`
    has entries outside that pattern, the wrong shape or length, or is not
    finite.
    """
    if sp.issparse(new):
        new_arr = None
    else:
        try:
            new_arr = np.asarray(new)
        except (TypeError, ValueError):
            raise InputError(f"{name} must be a matrix or the vector of its nonzeros") from None
    if new_arr is not None and new_arr.ndim == 1:
        data = dense_vector(new_arr, name, old.nnz)
    else:
        mat = _sparse_matrix(new, name, old.shape)
        if mat.nnz != old.nnz or not (
            np.array_equal(mat.indptr, old.indptr) and np.array_equal(mat.indices, old.indices)
        ):
            mat = _on_pattern(mat, old, name)
        data = mat.data
    out = old.copy()
    out.data = np.array(data, dtype=float)
    return out


def _on_pattern(mat, old, name):
    pattern = old.copy()
    pattern.data = np.ones_like(pattern.data)
    outside = mat - mat.multiply(pattern)
    outside.eliminate_zeros()
    if outside.nnz:
        raise InputError(f"{name} must keep the sparsity pattern of the prepared program")
    rows, cols = _csc_coords(old)
    out = old.copy()
    out.data = np.asarray(mat[rows, cols], dtype=float).ravel()
    return out


def _csc_coords(mat):
    cols = np.repeat(np.arange(mat.shape[1]), np.diff(mat.indptr))
    return mat.indices, cols


def cone_violation(s: np.ndarray, cones: Sequence[Cone], zero_is_free: bool = False) -> float:
    """∞-norm distance-like violation of s ∈ K (or of s ∈ K* with Zero free).

    Zero rows: |s_i| (or nothing when `zero_is_free`, the dual of {0} being R);
    NonNeg rows: max(0, −s_i); SOC blocks: max(0, ‖s_1:‖ − s_0).
    """
    worst, start = 0.0, 0
    for c in cones:
        block = s[start:start + c.dim]
        if isinstance(c, Zero):
            if not zero_is_free and block.size:
                worst = max(worst, float(np.max(np.abs(block))))
        elif isinstance(c, NonNeg):
            worst = max(worst, float(np.max(-block, initial=0.0)))
        else:
            worst = max(worst, float(np.linalg.norm(block[1:]) - block[0]))
        start += c.dim
    return max(worst, 0.0)
