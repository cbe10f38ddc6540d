"""The container of the solver-layer test programs, and checks written without solvers.

A `Case` is a program and what is known about its answer, in Clarabel's dual
convention (see tests/problems.py).
"""

import itertools
from dataclasses import dataclass, field

import numpy as np

from solvers import SOC, ConicProgram, NonNeg, Status, Zero


@dataclass(frozen=True)
class Case:
    """A program and what is known about its answer."""

    name: str
    program: ConicProgram
    status: Status
    objective: float | None = None
    x: np.ndarray | None = None
    y: np.ndarray | None = None
    certificate: np.ndarray | None = None
    meta: dict = field(default_factory=dict, compare=False)

    @property
    def kind(self):
        return self.program.kind

    def __repr__(self):
        return f"Case({self.name}, {self.kind}, {self.status})"


def _arr(v):
    return None if v is None else np.asarray(v, dtype=float)


def case(name, q, A, b, cones, status=Status.OPTIMAL, objective=None, x=None, y=None,
         P=None, integer=None, certificate=None):
    """Build a Case from dense data (validated by ConicProgram)."""
    prog = ConicProgram(q=q, A=np.asarray(A, dtype=float), b=b, cones=cones, P=P,
                        integer=integer)
    return Case(name, prog, status, objective, _arr(x), _arr(y), _arr(certificate))


# ---------------------------------------------------------------------------
# Independent helpers (no code of `solvers` beyond the container)
# ---------------------------------------------------------------------------

def feasible(A, b, cones, x, tol=1e-9):
    """Whether b − A x lies in the product of `cones` (own check, for enumeration)."""
    s = np.asarray(b, float) - np.asarray(A, float) @ np.asarray(x, float)
    start = 0
    for c in cones:
        block = s[start:start + c.dim]
        if isinstance(c, Zero) and np.any(np.abs(block) > tol):
            return False
        if isinstance(c, NonNeg) and np.any(block < -tol):
            return False
        if isinstance(c, SOC) and np.linalg.norm(block[1:]) > block[0] + tol:
            return False
        start += c.dim
    return True


def enumerate_integer(q, A, b, cones, box, P=None):
    """Minimum of ½xᵀPx + qᵀx over the integer points of `box` feasible for (A, b, K).

    Returns (value, argmin, number of minimisers).
    """
    q = np.asarray(q, float)
    best, arg, count = np.inf, None, 0
    for point in itertools.product(*[range(lo, hi + 1) for lo, hi in box]):
        x = np.array(point, dtype=float)
        if not feasible(A, b, cones, x):
            continue
        value = q @ x + (0.0 if P is None else 0.5 * x @ np.asarray(P, float) @ x)
        if value < best - 1e-12:
            best, arg, count = value, x, 1
        elif abs(value - best) <= 1e-12:
            count += 1
    return best, arg, count


def reorder(c: Case, order, name=None):
    """The same program with its cones (and their rows) in the block order `order`."""
    prog = c.program
    starts = np.cumsum([0] + [k.dim for k in prog.cones])
    rows = np.concatenate([np.arange(starts[i], starts[i + 1]) for i in order])
    cones = [prog.cones[i] for i in order]
    new = ConicProgram(q=prog.q, A=prog.A[rows], b=prog.b[rows], cones=cones, P=prog.P,
                       integer=prog.integer)
    y = None if c.y is None else c.y[rows]
    cert = c.certificate
    if cert is not None and c.status is Status.INFEASIBLE:
        cert = cert[rows]
    return Case(name or f"{c.name}_reordered", new, c.status, c.objective, c.x, y, cert,
                dict(c.meta, rows=rows))
