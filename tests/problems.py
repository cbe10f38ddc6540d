"""Programs with known answers, for testing the solver layer.

Every expected value below is derived by hand in the comment next to it, or
computed here by brute-force enumeration or a closed form, never copied from
a solver. Duals are in Clarabel's convention (the convention of
`solvers.Solution.y`): with s = b − A x ∈ K,

    P x + q + Aᵀ y = 0,   y ∈ K*,   sᵀ y = 0,

so y ≥ 0 on NonNeg rows (Ax ≤ b), y free on Zero rows, y ∈ SOC on SOC blocks.
The duality gap xᵀPx + qᵀx + bᵀy is 0 at an optimum; each derivation checks it.

`Case.x` / `Case.y` are None when the optimal x / y is not unique. For
INFEASIBLE cases `certificate` is a Farkas vector y (Aᵀy = 0, bᵀy < 0,
y ∈ K*); for UNBOUNDED cases it is a ray d (P d = 0, qᵀd < 0, −A d ∈ K).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from solvers import SOC, ConicProgram, NonNeg, ProgramClass, Status, Zero

R2 = np.sqrt(2.0)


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


# ---------------------------------------------------------------------------
# LPs
# ---------------------------------------------------------------------------

# min -x1 - x2  s.t.  x1 + 2x2 <= 4,  3x1 + x2 <= 6,  x >= 0.
# The two first rows cross where x2 = 6 - 3x1 and x1 + 2(6 - 3x1) = 4, i.e.
# x1 = 1.6, x2 = 1.2, objective -2.8. Stationarity with only those rows active:
# (-1, -1) + y1 (1, 2) + y2 (3, 1) = 0  ->  y1 + 3y2 = 1, 2y1 + y2 = 1
# ->  y2 = 0.2, y1 = 0.4 (both > 0, so the vertex is optimal and, being
# nondegenerate with strictly positive duals, x and y are unique).
# Gap: qᵀx + bᵀy = -2.8 + 4(0.4) + 6(0.2) = 0.
LP_TWO = case(
    "lp_two_constraints",
    q=[-1, -1], A=[[1, 2], [3, 1], [-1, 0], [0, -1]], b=[4, 6, 0, 0], cones=[NonNeg(4)],
    objective=-2.8, x=[1.6, 1.2], y=[0.4, 0.2, 0, 0],
)

# LP_TWO plus the row x1 + x2 <= 2.8, which also passes through (1.6, 1.2):
# three active rows in R², so x is still the unique vertex (objective -2.8) but
# the duals are not unique (e.g. y = (0.4, 0.2, 0) or y = (0, 0, 1) on the three).
LP_DEGENERATE = case(
    "lp_degenerate_vertex",
    q=[-1, -1], A=[[1, 2], [3, 1], [1, 1], [-1, 0], [0, -1]], b=[4, 6, 2.8, 0, 0],
    cones=[NonNeg(5)], objective=-2.8, x=[1.6, 1.2], y=None,
)

# min x1 + x2  s.t.  x1 + x2 >= 1, x >= 0: every point of the segment
# x1 + x2 = 1, x >= 0 is optimal (objective 1), so x is not unique.
# Dual: (1, 1) - y1 (1, 1) - (y2, y3) = 0 gives y2 = y3 = 1 - y1; the dual
# objective -bᵀy = y1 is maximised at y1 = 1 subject to y2, y3 >= 0: y = (1, 0, 0),
# unique.
LP_FACE = case(
    "lp_optimal_face",
    q=[1, 1], A=[[-1, -1], [-1, 0], [0, -1]], b=[-1, 0, 0], cones=[NonNeg(3)],
    objective=1.0, x=None, y=[1, 0, 0],
)

# min x1 + 2x2 + 3x3  s.t.  x1 + x2 + x3 = 1 (Zero),  x >= 0.
# All weight on the cheapest coordinate: x = (1, 0, 0), objective 1.
# Stationarity: (1, 2, 3) + y0 (1, 1, 1) - (y1, y2, y3) = 0, x1 > 0 -> y1 = 0
# -> y0 = -1, y2 = 1, y3 = 2. Gap: 1 + 1(-1) = 0.
LP_SIMPLEX = case(
    "lp_simplex_equality",
    q=[1, 2, 3], A=[[1, 1, 1], [-1, 0, 0], [0, -1, 0], [0, 0, -1]], b=[1, 0, 0, 0],
    cones=[Zero(1), NonNeg(3)], objective=1.0, x=[1, 0, 0], y=[-1, 0, 1, 2],
)

# The same LP with the NonNeg block before the Zero block (non-canonical order).
LP_SIMPLEX_NONNEG_FIRST = reorder(LP_SIMPLEX, [1, 0], "lp_simplex_nonneg_first")

# Free variables: min x1 + 2x2  s.t.  x1 + x2 = 3 (Zero), x1 <= 2, -x2 <= 0.
# On the line x2 = 3 - x1 the cost is 6 - x1, smallest at x1 = 2: x = (2, 1),
# objective 4. x2 = 1 > 0 so its row's dual is 0; (1, 2) + y0 (1, 1) + y1 (1, 0) = 0
# -> y0 = -2, y1 = 1. Gap: 4 + 3(-2) + 2(1) = 0.
LP_FREE = case(
    "lp_free_equality",
    q=[1, 2], A=[[1, 1], [1, 0], [0, -1]], b=[3, 2, 0], cones=[Zero(1), NonNeg(2)],
    objective=4.0, x=[2, 1], y=[-2, 1, 0],
)

# Interleaved cones NonNeg(1), Zero(1), NonNeg(1) (rows x1 <= 2, x1 + x2 = 3,
# -x2 <= 0); same program as LP_FREE with its rows permuted.
LP_FREE_INTERLEAVED = case(
    "lp_free_interleaved",
    q=[1, 2], A=[[1, 0], [1, 1], [0, -1]], b=[2, 3, 0], cones=[NonNeg(1), Zero(1), NonNeg(1)],
    objective=4.0, x=[2, 1], y=[1, -2, 0],
)

# Repeated cones NonNeg(1), Zero(1), NonNeg(1), NonNeg(1):
# min 2x1 + 3x2 + 4x3  s.t.  x1 <= 4,  x1 + x2 + x3 = 10,  -x3 <= 0,  x2 <= 5.
# Fill the cheapest first: x1 = 4, x2 = 5, x3 = 1, objective 8 + 15 + 4 = 27.
# x3 > 0 -> y3 = 0; column 3: 4 + y2 = 0 -> y2 = -4; column 1: 2 + y1 - 4 = 0 -> y1 = 2;
# column 2: 3 - 4 + y4 = 0 -> y4 = 1. Gap: 27 + 4(2) + 10(-4) + 5(1) = 0.
LP_REPEATED = case(
    "lp_repeated_cones",
    q=[2, 3, 4], A=[[1, 0, 0], [1, 1, 1], [0, 0, -1], [0, 1, 0]], b=[4, 10, 0, 5],
    cones=[NonNeg(1), Zero(1), NonNeg(1), NonNeg(1)],
    objective=27.0, x=[4, 5, 1], y=[2, -4, 0, 1],
)

# Infeasible: x1 + x2 <= 1, -x1 <= -2, -x2 <= 0. Farkas y = (1, 1, 1):
# Aᵀy = (1 - 1, 1 - 1) = 0, bᵀy = 1 - 2 + 0 = -1 < 0, y >= 0.
LP_INFEASIBLE = case(
    "lp_infeasible",
    q=[1, 1], A=[[1, 1], [-1, 0], [0, -1]], b=[1, -2, 0], cones=[NonNeg(3)],
    status=Status.INFEASIBLE, certificate=[1, 1, 1],
)

# Infeasible with an equality: x1 + x2 = -1 (Zero), x >= 0. Farkas y = (1, 1, 1):
# Aᵀy = (1 - 1, 1 - 1) = 0, bᵀy = -1 < 0, NonNeg part >= 0, Zero part free.
LP_INFEASIBLE_EQ = case(
    "lp_infeasible_equality",
    q=[1, -1], A=[[1, 1], [-1, 0], [0, -1]], b=[-1, 0, 0], cones=[Zero(1), NonNeg(2)],
    status=Status.INFEASIBLE, certificate=[1, 1, 1],
)
LP_INFEASIBLE_EQ_LAST = reorder(LP_INFEASIBLE_EQ, [1, 0], "lp_infeasible_zero_last")

# Unbounded: min -x1 - x2 s.t. x1 - x2 <= 1, -x1 + x2 <= 1, x >= 0. Along
# d = (1, 1): A d = (0, 0, -1, -1) <= 0 and qᵀd = -2 < 0, so the cost goes to -inf.
LP_UNBOUNDED = case(
    "lp_unbounded",
    q=[-1, -1], A=[[1, -1], [-1, 1], [-1, 0], [0, -1]], b=[1, 1, 0, 0], cones=[NonNeg(4)],
    status=Status.UNBOUNDED, certificate=[1, 1],
)

# ---------------------------------------------------------------------------
# QPs
# ---------------------------------------------------------------------------

# Projection of p = (2, -0.5, 0.3) onto the box [0, 1]³: min ½‖x‖² - pᵀx
# (= ½‖x - p‖² minus the constant ½‖p‖²) s.t. x <= 1, -x <= 0.
# Closed form x = clip(p, 0, 1) = (1, 0, 0.3); objective ½(1 + 0.09) - (2 + 0.09)
# = -1.545. Stationarity x - p + y_up - y_lo = 0: y_up - y_lo = p - x = (1, -0.5, 0),
# so y_up = (1, 0, 0), y_lo = (0, 0.5, 0). Gap: xᵀx - pᵀx + 1ᵀy_up = 1.09 - 2.09 + 1 = 0.
QP_BOX = case(
    "qp_box_projection",
    q=[-2, 0.5, -0.3], P=np.eye(3), A=np.vstack([np.eye(3), -np.eye(3)]),
    b=[1, 1, 1, 0, 0, 0], cones=[NonNeg(6)],
    objective=-1.545, x=[1, 0, 0.3], y=[1, 0, 0, 0, 0.5, 0],
)

# Projection of p = (0.8, 0.6, -0.4) onto the probability simplex:
# x = max(p - τ, 0) with Σ x = 1. With the two largest entries positive,
# τ = (0.8 + 0.6 - 1)/2 = 0.2, and indeed 0.6 - 0.2 > 0 > -0.4 - 0.2.
# x = (0.6, 0.4, 0); objective ½(0.36 + 0.16) - (0.48 + 0.24) = -0.46.
# Stationarity x - p + y0 1 - y_lo = 0: coordinates 1, 2 give y0 = p_i - x_i = 0.2;
# coordinate 3 gives y_lo3 = 0 + 0.4 + 0.2 = 0.6. Gap: 0.52 - 0.72 + 1(0.2) = 0.
QP_SIMPLEX = case(
    "qp_simplex_projection",
    q=[-0.8, -0.6, 0.4], P=np.eye(3), A=np.vstack([np.ones((1, 3)), -np.eye(3)]),
    b=[1, 0, 0, 0], cones=[Zero(1), NonNeg(3)],
    objective=-0.46, x=[0.6, 0.4, 0], y=[0.2, 0, 0, 0.6],
)
QP_SIMPLEX_NONNEG_FIRST = reorder(QP_SIMPLEX, [1, 0], "qp_simplex_nonneg_first")

# Equality-constrained with a non-diagonal P = [[2, 1], [1, 2]], q = (1, 0),
# x1 + x2 = 1. KKT: 2x1 + x2 + 1 + y = 0, x1 + 2x2 + y = 0; subtracting,
# x1 - x2 + 1 = 0, and with x1 + x2 = 1: x = (0, 1), y = -2.
# Objective ½ xᵀPx + qᵀx = ½·2 = 1. Gap: 2 + 0 + 1(-2) = 0.
QP_EQUALITY = case(
    "qp_equality_nondiagonal",
    q=[1, 0], P=[[2, 1], [1, 2]], A=[[1, 1]], b=[1], cones=[Zero(1)],
    objective=1.0, x=[0, 1], y=[-2],
)

# Singular P: min ½x1² - x1 + x2 s.t. x1 <= 0.5, -x2 <= 0. The unconstrained
# minimiser in x1 is 1, clipped to 0.5; x2 is pushed to its bound 0.
# Objective 0.125 - 0.5 = -0.375. Stationarity (x1 - 1 + y1, 1 - y2) = 0:
# y = (0.5, 1). Gap: 0.25 - 0.5 + 0.5(0.5) + 0 = 0.
QP_SINGULAR = case(
    "qp_singular_P",
    q=[-1, 1], P=[[1, 0], [0, 0]], A=[[1, 0], [0, -1]], b=[0.5, 0], cones=[NonNeg(2)],
    objective=-0.375, x=[0.5, 0], y=[0.5, 1],
)

# No constraints at all (m = 0): min ½xᵀPx + qᵀx with P = [[2, 1], [1, 2]],
# q = (1, 0). x = -P⁻¹q with P⁻¹ = (1/3)[[2, -1], [-1, 2]]: x = (-2/3, 1/3),
# objective -½ qᵀP⁻¹q = -1/3; y is empty.
QP_UNCONSTRAINED = case(
    "qp_unconstrained",
    q=[1, 0], P=[[2, 1], [1, 2]], A=np.zeros((0, 2)), b=np.zeros(0), cones=[],
    objective=-1 / 3, x=[-2 / 3, 1 / 3], y=np.zeros(0),
)

# Infeasible QP: P = I, x1 + x2 <= -1, x >= 0. Farkas y = (1, 1, 1):
# Aᵀy = (1 - 1, 1 - 1) = 0, bᵀy = -1.
QP_INFEASIBLE = case(
    "qp_infeasible",
    q=[1, 1], P=np.eye(2), A=[[1, 1], [-1, 0], [0, -1]], b=[-1, 0, 0], cones=[NonNeg(3)],
    status=Status.INFEASIBLE, certificate=[1, 1, 1],
)

# Unbounded QP: min ½x1² - x2 s.t. -1 <= x1 <= 1, x2 free. Ray d = (0, 1):
# P d = 0, qᵀd = -1 < 0, A d = 0.
QP_UNBOUNDED = case(
    "qp_unbounded",
    q=[0, -1], P=[[1, 0], [0, 0]], A=[[1, 0], [-1, 0]], b=[1, 1], cones=[NonNeg(2)],
    status=Status.UNBOUNDED, certificate=[0, 1],
)

# ---------------------------------------------------------------------------
# SOCPs
# ---------------------------------------------------------------------------


def point_to_halfplane(c, a, beta, soc_first=False):
    """min t s.t. ‖x − c‖ <= t, aᵀx >= β, for a point c outside the half-plane.

    Variables z = (t, x). Closed form: x = c + (β − aᵀc) a/‖a‖², t = (β − aᵀc)/‖a‖.
    Rows: SOC block s = (t, x − c), i.e. A = −I, b = (0, −c); NonNeg row
    −aᵀx <= −β. Stationarity (1, 0, 0) − u − λ (0, a) = 0 gives u0 = 1,
    u_{1:} = −λ a. Complementarity with s = (t, x − c) on the boundary needs
    u = (1/t)(t, −(x − c)) = (1, −a/‖a‖), hence λ = 1/‖a‖ >= 0.
    Gap: with b = (−β; 0, −c) and y = (λ; 1, −a/‖a‖),
    qᵀz + bᵀy = t − β/‖a‖ + aᵀc/‖a‖ = t − t = 0.
    """
    c, a = np.asarray(c, float), np.asarray(a, float)
    na = np.linalg.norm(a)
    assert a @ c < beta
    t = (beta - a @ c) / na
    x = c + (beta - a @ c) * a / na**2
    k = len(c) + 1
    A_soc, b_soc = -np.eye(k), np.concatenate([[0.0], -c])
    A_lin, b_lin = np.concatenate([[0.0], -a])[None, :], [-beta]
    y_soc, y_lin = np.concatenate([[1.0], -a / na]), [1.0 / na]
    if soc_first:
        A, b, y, cones = np.vstack([A_soc, A_lin]), np.concatenate([b_soc, b_lin]), \
            np.concatenate([y_soc, y_lin]), [SOC(k), NonNeg(1)]
    else:
        A, b, y, cones = np.vstack([A_lin, A_soc]), np.concatenate([b_lin, b_soc]), \
            np.concatenate([y_lin, y_soc]), [NonNeg(1), SOC(k)]
    name = "socp_point_to_halfplane" + ("_soc_first" if soc_first else "")
    return case(name, q=np.eye(k)[0], A=A, b=b, cones=cones,
                objective=t, x=np.concatenate([[t], x]), y=y)


# c = (0, 0), a = (1, 1), β = 2: distance 2/√2 = √2 at x = (1, 1);
# y = (λ; u) = (1/√2; 1, -1/√2, -1/√2).
SOCP_HALFPLANE = point_to_halfplane([0.0, 0.0], [1.0, 1.0], 2.0)
# c = (0.5, -1), a = (3, -4), β = 10 (aᵀc = 5.5): distance 4.5/5 = 0.9.
SOCP_HALFPLANE_SOC_FIRST = point_to_halfplane([0.5, -1.0], [3.0, -4.0], 10.0, soc_first=True)

# Norm-ball LP: min qᵀx s.t. ‖x‖ <= r, q = (1, -2, 2) (‖q‖ = 3), r = 2.
# x = -r q/‖q‖ = -(2/3)(1, -2, 2), objective -r‖q‖ = -6. Block s = (r, x):
# A = [0; -I], b = (r, 0). Stationarity q - y_{1:} = 0 -> y_{1:} = q; complementarity
# with s = (r, x) on the boundary: y = α(r, -x) = α(r, r q/‖q‖), so α = ‖q‖/r and
# y = (‖q‖, q) = (3, 1, -2, 2). Gap: -6 + r·3 = 0.
SOCP_BALL = case(
    "socp_norm_ball_lp",
    q=[1, -2, 2], A=np.vstack([np.zeros((1, 3)), -np.eye(3)]), b=[2, 0, 0, 0], cones=[SOC(4)],
    objective=-6.0, x=-np.array([1, -2, 2]) * 2 / 3, y=[3, 1, -2, 2],
)

# min t s.t. ‖x - c‖ <= t, 0 <= x <= 1, c = (2, -1): nearest box point (1, 0),
# t = √2. z = (t, x1, x2), SOC rows s = (t, x - c) = (√2, -1, 1); u = (1/√2)(√2, 1, -1)
# = (1, 1/√2, -1/√2). Columns: -u1 + λup1 - λlo1 = 0 with x1 = 1 at its upper bound
# -> λup1 = 1/√2; -u2 + λup2 - λlo2 = 0 with x2 = 0 at its lower bound -> λlo2 = 1/√2.
# Rows order: SOC(3), x <= 1 (2 rows), -x <= 0 (2 rows).
# Gap: √2 + (0, -2, 1)·u + 1·(1/√2) = √2 - 2/√2 - 1/√2 + 1/√2 = 0.
SOCP_BOX = case(
    "socp_point_to_box",
    q=[1, 0, 0],
    A=np.vstack([-np.eye(3), [[0, 1, 0], [0, 0, 1], [0, -1, 0], [0, 0, -1]]]),
    b=[0, -2, 1, 1, 1, 0, 0], cones=[SOC(3), NonNeg(4)],
    objective=R2, x=[R2, 1, 0], y=[1, 1 / R2, -1 / R2, 1 / R2, 0, 0, 1 / R2],
)

# Zero row after the SOC block: min t s.t. ‖x - c‖ <= t, x1 + x2 = 1, c = (2, 2).
# Projection onto the line: x = c - (1ᵀc - 1)/2 · 1 = (0.5, 0.5), t = 1.5√2.
# s = (t, -1.5, -1.5), u = (1/t)(t, 1.5, 1.5) = (1, 1/√2, 1/√2); columns
# -u_i + μ = 0 -> μ = 1/√2. Gap: 1.5√2 + (0, -2, -2)·u + 1·μ = 1.5√2 - 2√2 + 0.5√2 = 0.
SOCP_ZERO_LAST = case(
    "socp_zero_after_soc",
    q=[1, 0, 0], A=np.vstack([-np.eye(3), [[0, 1, 1]]]), b=[0, -2, -2, 1],
    cones=[SOC(3), Zero(1)],
    objective=1.5 * R2, x=[1.5 * R2, 0.5, 0.5], y=[1, 1 / R2, 1 / R2, 1 / R2],
)

# Two SOC blocks then a NonNeg row: smallest circle through a = (0, 0), c = (2, 0):
# min t s.t. ‖x - a‖ <= t, ‖x - c‖ <= t, x2 <= 5 (inactive).
# x = (1, 0), t = 1. Stationarity: u + w = (1, 0, 0); with d = x - a = (1, 0),
# u = α(t, -d), w = β(t, d) (complementary to (t, d) and (t, -d)); u_{1:} + w_{1:} = 0
# -> α = β, u0 + w0 = 2α = 1: u = (0.5, -0.5, 0), w = (0.5, 0.5, 0).
# Gap: 1 + (0, 0, 0)·u + (0, -2, 0)·w + 5·0 = 1 - 1 = 0.
SOCP_TWO_BLOCKS = case(
    "socp_two_blocks",
    q=[1, 0, 0], A=np.vstack([-np.eye(3), -np.eye(3), [[0, 0, 1]]]),
    b=[0, 0, 0, 0, -2, 0, 5], cones=[SOC(3), SOC(3), NonNeg(1)],
    objective=1.0, x=[1, 1, 0], y=[0.5, -0.5, 0, 0.5, 0.5, 0, 0],
)

# Infeasible SOCP: ‖x‖ <= 1 (block s = (1, x)) and x1 >= 2. Farkas y = (u; λ)
# with u = (1, -1, 0), λ = 1: Aᵀy = (-u1 - λ, -u2) = 0, bᵀy = u0 - 2λ = -1, u ∈ SOC.
SOCP_INFEASIBLE = case(
    "socp_infeasible",
    q=[1, 1], A=[[0, 0], [-1, 0], [0, -1], [-1, 0]], b=[1, 0, 0, -2], cones=[SOC(3), NonNeg(1)],
    status=Status.INFEASIBLE, certificate=[1, -1, 0, 1],
)

# Unbounded SOCP: min -z0 s.t. z ∈ SOC(3) (A = -I, b = 0). Ray d = (1, 0, 0).
SOCP_UNBOUNDED = case(
    "socp_unbounded",
    q=[-1, 0, 0], A=-np.eye(3), b=[0, 0, 0], cones=[SOC(3)],
    status=Status.UNBOUNDED, certificate=[1, 0, 0],
)

# ---------------------------------------------------------------------------
# QP + SOC
# ---------------------------------------------------------------------------

# Projection of p = (3, 4) onto the unit ball: min ½‖x‖² - pᵀx s.t. ‖x‖ <= 1.
# x = p/‖p‖ = (0.6, 0.8), objective ½ - 5 = -4.5. Block s = (1, x).
# Stationarity x - p - y_{1:} = 0 -> y_{1:} = x - p = (-2.4, -3.2); complementarity
# y = α(1, -x) -> α = 4: y = (4, -2.4, -3.2) (= (‖p‖ - r, (r/‖p‖ - 1) p)).
# Gap: 1 - 5 + 1·4 = 0.
QPSOC_BALL = case(
    "qpsoc_ball_projection",
    q=[-3, -4], P=np.eye(2), A=[[0, 0], [-1, 0], [0, -1]], b=[1, 0, 0], cones=[SOC(3)],
    objective=-4.5, x=[0.6, 0.8], y=[4, -2.4, -3.2],
)

# p = (0.3, 0.4) lies inside the unit ball: x = p, y = 0 (the cone is inactive
# and s = (1, p) is interior, forcing y = 0), objective -½‖p‖² = -0.125.
# Non-canonical: an inactive NonNeg row x1 <= 2 after the SOC block.
QPSOC_INTERIOR = case(
    "qpsoc_ball_interior",
    q=[-0.3, -0.4], P=np.eye(2), A=[[0, 0], [-1, 0], [0, -1], [1, 0]], b=[1, 0, 0, 2],
    cones=[SOC(3), NonNeg(1)], objective=-0.125, x=[0.3, 0.4], y=[0, 0, 0, 0],
)

# QP+SOC infeasible: P = I, ‖x‖ <= 1 and x1 >= 2; Farkas y as in SOCP_INFEASIBLE.
QPSOC_INFEASIBLE = case(
    "qpsoc_infeasible",
    q=[1, 1], P=np.eye(2), A=[[0, 0], [-1, 0], [0, -1], [-1, 0]], b=[1, 0, 0, -2],
    cones=[SOC(3), NonNeg(1)], status=Status.INFEASIBLE, certificate=[1, -1, 0, 1],
)

# ---------------------------------------------------------------------------
# Mixed-integer programs (optimum by enumeration)
# ---------------------------------------------------------------------------


def _integer_case(name, q, A, b, cones, box, P=None, integer=None):
    value, arg, count = enumerate_integer(q, A, b, cones, box, P=P)
    assert np.isfinite(value)
    return case(name, q=q, A=A, b=b, cones=cones, P=P,
                integer=np.ones(len(q), bool) if integer is None else integer,
                objective=value, x=arg if count == 1 else None)


# 0/1 knapsack: values (10, 13, 7, 8, 4), weights (5, 6, 4, 3, 2), capacity 10.
# By hand: {1, 4, 5} weighs 10 and is worth 22; {2, 4} is worth 21, {2, 3} 20; the
# LP relaxation reaches 23 (items 4, 2 and half of 5), so integrality matters.
# The enumeration over {0, 1}^5 below confirms the unique optimum -22.
_V, _W = np.array([10, 13, 7, 8, 4.0]), np.array([5, 6, 4, 3, 2.0])
MILP_KNAPSACK = _integer_case(
    "milp_knapsack", q=-_V, A=np.vstack([_W, np.eye(5), -np.eye(5)]),
    b=np.concatenate([[10], np.ones(5), np.zeros(5)]), cones=[NonNeg(11)], box=[(0, 1)] * 5,
)
assert MILP_KNAPSACK.objective == -22 and np.array_equal(MILP_KNAPSACK.x, [1, 0, 0, 1, 1])

# max 5x1 + 4x2 s.t. 6x1 + 4x2 <= 24, x1 + 2x2 <= 6, x >= 0 integer.
# LP optimum (3, 1.5) worth 21; integer points: (4, 0) worth 20 beats (3, 1) = 19 and
# (2, 2) = 18. Enumerated over [0, 6]².
MILP_INTEGER_LP = _integer_case(
    "milp_general_integer", q=[-5, -4], A=[[6, 4], [1, 2], [-1, 0], [0, -1]], b=[24, 6, 0, 0],
    cones=[NonNeg(4)], box=[(0, 6), (0, 6)],
)
assert MILP_INTEGER_LP.objective == -20 and np.array_equal(MILP_INTEGER_LP.x, [4, 0])


def _assignment(cost):
    """3×3 assignment with NonNeg bounds before the Zero row/column sums."""
    cost = np.asarray(cost, float)
    k = cost.shape[0]
    best = min(itertools.permutations(range(k)), key=lambda p: sum(cost[i, p[i]] for i in range(k)))
    values = sorted(sum(cost[i, p[i]] for i in range(k)) for p in itertools.permutations(range(k)))
    assert values[0] < values[1]  # unique optimum
    x = np.zeros((k, k))
    x[np.arange(k), best] = 1
    rows = np.kron(np.eye(k), np.ones((1, k)))  # Σ_j x_ij = 1
    cols = np.kron(np.ones((1, k)), np.eye(k))  # Σ_i x_ij = 1
    A = np.vstack([np.eye(k * k), -np.eye(k * k), rows, cols])
    b = np.concatenate([np.ones(k * k), np.zeros(k * k), np.ones(2 * k)])
    return case("milp_assignment_zero_last", q=cost.ravel(), A=A, b=b,
                cones=[NonNeg(2 * k * k), Zero(2 * k)], integer=np.arange(k * k),
                objective=values[0], x=x.ravel())


# Cost [[4, 1, 3], [2, 0, 5], [3, 2, 2]]: the six permutations cost 6, 11, 5, 9, 7, 6;
# the unique best is row 0 -> column 1, row 1 -> column 0, row 2 -> column 2, cost 5.
MILP_ASSIGNMENT = _assignment([[4, 1, 3], [2, 0, 5], [3, 2, 2]])
assert MILP_ASSIGNMENT.objective == 5


# Mixed: min -2x - z s.t. x + z <= 3.5, z <= 1.2, x <= 2.7, x, z >= 0, x integer.
# For a fixed integer x the best z is min(1.2, 3.5 - x) (needs x <= 3.5); x ∈ {0, 1, 2}
# (x <= 2.7) gives -1.2, -3.2, -5.2: optimum x = 2, z = 1.2, -5.2. The LP relaxation
# (x = 2.7, z = 0.8) reaches -6.2, so integrality matters.
def _mixed():
    best = min((-2 * x - min(1.2, 3.5 - x), x) for x in range(0, 3))
    xv = best[1]
    return case("milp_mixed_integer", q=[-2, -1], A=[[1, 1], [0, 1], [1, 0], [-1, 0], [0, -1]],
                b=[3.5, 1.2, 2.7, 0, 0], cones=[NonNeg(5)], integer=[True, False],
                objective=best[0], x=[xv, min(1.2, 3.5 - xv)])


MILP_MIXED = _mixed()
assert abs(MILP_MIXED.objective + 5.2) < 1e-12

# Integer infeasible, LP feasible: 0.2 <= x <= 0.8, x integer.
MILP_INFEASIBLE = case(
    "milp_infeasible", q=[1], A=[[1], [-1]], b=[0.8, -0.2], cones=[NonNeg(2)], integer=[0],
    status=Status.INFEASIBLE,
)

# Unbounded MILP: min -x1 - x2 s.t. x1 - x2 <= 0.5, x >= 0, integer. Ray (1, 1).
MILP_UNBOUNDED = case(
    "milp_unbounded", q=[-1, -1], A=[[1, -1], [-1, 0], [0, -1]], b=[0.5, 0, 0],
    cones=[NonNeg(3)], integer=[0, 1], status=Status.UNBOUNDED, certificate=[1, 1],
)

# MIQP: nearest integer point to p = (1.4, -0.7) in the box [-2, 2]²:
# min ½‖x‖² - pᵀx -> x = round(p) = (1, -1), objective 1 - 2.1 = -1.1 (enumerated).
MIQP_ROUND = _integer_case(
    "miqp_rounding", q=[-1.4, 0.7], P=np.eye(2), A=np.vstack([np.eye(2), -np.eye(2)]),
    b=[2, 2, 2, 2], cones=[NonNeg(4)], box=[(-2, 2), (-2, 2)],
)
assert abs(MIQP_ROUND.objective + 1.1) < 1e-12


# MISOCP: min t s.t. ‖x - p‖ <= t, x ∈ ℤ² ∩ [-2, 2]², p = (1.4, -0.7).
# For each integer x the best t is ‖x - p‖; the nearest is (1, -1) at
# √(0.16 + 0.09) = 0.5.
def _misocp():
    p = np.array([1.4, -0.7])
    pts = [np.array(v, float) for v in itertools.product(range(-2, 3), repeat=2)]
    dists = sorted((np.linalg.norm(v - p), tuple(v)) for v in pts)
    assert dists[0][0] < dists[1][0] - 1e-9
    t, xv = dists[0][0], np.array(dists[0][1])
    A = np.vstack([-np.eye(3), np.hstack([np.zeros((4, 1)), np.vstack([np.eye(2), -np.eye(2)])])])
    b = np.concatenate([[0], -p, [2, 2, 2, 2]])
    return case("misocp_nearest_point", q=[1, 0, 0], A=A, b=b, cones=[SOC(3), NonNeg(4)],
                integer=[1, 2], objective=t, x=np.concatenate([[t], xv]))


MISOCP_NEAREST = _misocp()
assert abs(MISOCP_NEAREST.objective - 0.5) < 1e-12

# ---------------------------------------------------------------------------
# Random programs with a planted primal-dual optimum
# ---------------------------------------------------------------------------
#
# Pick x*, and per cone a complementary pair (s, y): Zero rows s = 0, y free;
# NonNeg rows either (s > 0, y = 0) or (s = 0, y > 0); SOC blocks either
# s interior & y = 0, s = 0 & y interior, or both on the boundary on opposite
# rays s = a(1, v), y = β(1, −v) with ‖v‖ = 1 (so sᵀy = aβ(1 − vᵀv) = 0).
# Then b = A x* + s and q = −P x* − Aᵀ y make (x*, s, y) satisfy the KKT
# conditions, so x* is optimal with value ½x*ᵀPx* + qᵀx* and y is an optimal dual.
#
# Uniqueness. Any optimal x is complementary to y: rows with y_i > 0 have
# s_i = 0, SOC blocks with y interior have s = 0, and boundary blocks have s on
# the ray of w = (1, v)/√2, i.e. (I − wwᵀ) s = 0. Stacking these rows of A gives
# a matrix M; x is unique when [M; P] has rank n. Symmetrically any optimal y is
# complementary to s: it lives on the Zero rows, the active NonNeg rows, the
# blocks with s = 0 and (one degree of freedom) the boundary blocks, and solves
# Aᵀy = −q − P x*; y is unique when those columns of Aᵀ are independent.

_KIND_CODE = {"LP": 1, "QP": 2, "SOCP": 3, "QP+SOC": 4}


def _sample_pairs(rng, blocks, keep=None):
    """(s, y) per block; `keep` = previous (s, y) whose directions are reused."""
    s_parts, y_parts = [], []
    for i, (typ, dim, mode) in enumerate(blocks):
        if typ == "Zero":
            s_parts.append(np.zeros(dim))
            y_parts.append(rng.normal(size=dim))
        elif typ == "NonNeg":
            act = np.asarray(mode)
            s_parts.append(np.where(act, 0.0, rng.uniform(0.5, 2.0, dim)))
            y_parts.append(np.where(act, rng.uniform(0.5, 2.0, dim), 0.0))
        else:
            if mode == "boundary":
                v = keep[i] if keep is not None else _unit(rng, dim - 1)
                s_parts.append(rng.uniform(0.5, 2.0) * np.concatenate([[1.0], v]))
                y_parts.append(rng.uniform(0.5, 2.0) * np.concatenate([[1.0], -v]))
            else:
                w = rng.normal(size=dim - 1)
                inner = np.concatenate([[np.linalg.norm(w) + rng.uniform(0.5, 1.5)], w])
                zero = np.zeros(dim)
                s_parts.append(zero if mode == "y_interior" else inner)
                y_parts.append(inner if mode == "y_interior" else zero)
    return s_parts, y_parts


def _unit(rng, k):
    v = rng.normal(size=k)
    return v / np.linalg.norm(v)


def _directions(blocks, s_parts):
    return [s[1:] / s[0] if (t == "SOC" and m == "boundary") else None
            for (t, _, m), s in zip(blocks, s_parts)]


def _uniqueness(blocks, A, P, s_parts):
    """(pinned-row matrix M, dual-direction matrix D) of the planted solution."""
    M, D, start = [], [], 0
    for (typ, dim, mode), s in zip(blocks, s_parts):
        Ab = A[start:start + dim]
        if typ == "Zero":
            M.append(Ab)
            D.append(Ab.T)
        elif typ == "NonNeg":
            act = np.asarray(mode)
            M.append(Ab[act])
            D.append(Ab[act].T)
        elif mode == "y_interior":
            M.append(Ab)
            D.append(Ab.T)
        elif mode == "boundary":
            w = s / np.linalg.norm(s)
            proj = np.eye(dim) - np.outer(w, w)
            M.append((proj @ Ab)[1:])  # rank dim - 1
            u = np.concatenate([[1.0], -s[1:] / s[0]])
            D.append((Ab.T @ u)[:, None])
        start += dim
    n = A.shape[1]
    M = np.vstack(M) if M else np.zeros((0, n))
    D = np.hstack(D) if D else np.zeros((n, 0))
    if P is not None:
        M = np.vstack([M, P])
    return M, D


def _well_conditioned(mat, full_rank_dim):
    if full_rank_dim == 0:
        return True
    sv = np.linalg.svd(mat, compute_uv=False)
    return len(sv) >= full_rank_dim and sv[full_rank_dim - 1] >= 0.05 * sv[0]


def _assemble(name, kind, blocks, A, P, x, s_parts, y_parts):
    s, y = np.concatenate(s_parts), np.concatenate(y_parts)
    b = A @ x + s
    q = -A.T @ y - (P @ x if P is not None else 0.0)
    cones = [{"Zero": Zero, "NonNeg": NonNeg, "SOC": SOC}[t](d) for t, d, _ in blocks]
    prog = ConicProgram(q=q, A=A, b=b, cones=cones, P=P)
    M, D = _uniqueness(blocks, A, P, s_parts)
    n = A.shape[1]
    x_unique = np.linalg.matrix_rank(M) == n
    y_unique = np.linalg.matrix_rank(D) == D.shape[1]
    objective = float(q @ x + (0.5 * x @ P @ x if P is not None else 0.0))
    meta = dict(kind=kind, blocks=blocks, A=A, P=P, x=x, s_parts=s_parts, y_parts=y_parts,
                pattern=A != 0)
    return Case(name, prog, Status.OPTIMAL, objective, x if x_unique else None,
                y if y_unique else None, None, meta), (M, D)


def random_case(kind, seed):
    """A random feasible and bounded LP, QP, SOCP or QP+SOC with planted optimum.

    Deterministic in (kind, seed). Small (n <= 5), with x unique for LP and
    SOCP (the pinned rows number n) and for QP (P positive definite).
    """
    rng = np.random.default_rng([seed, _KIND_CODE[kind]])
    for _ in range(200):
        built = _try_random(kind, rng, f"random_{kind.replace('+', '').lower()}_{seed}")
        if built is not None:
            return built
    raise RuntimeError(f"could not generate a well-conditioned {kind} with seed {seed}")


def _try_random(kind, rng, name):
    n = int(rng.integers(3, 6))
    quad, soc = kind in ("QP", "QP+SOC"), kind in ("SOCP", "QP+SOC")
    blocks, pinned = [], 0
    mz = int(rng.integers(0, 3)) if n > 3 else int(rng.integers(0, 2))
    if mz:
        blocks.append(("Zero", mz, None))
        pinned += mz
    if soc:
        for _ in range(int(rng.integers(1, 3))):
            dim = int(rng.integers(3, 5))
            mode = str(rng.choice(["boundary", "y_interior", "s_interior"]))
            blocks.append(("SOC", dim, mode))
            pinned += {"boundary": dim - 1, "y_interior": dim, "s_interior": 0}[mode]
    if pinned > n:
        return None
    active = int(rng.integers(0, n - pinned + 1)) if quad else n - pinned
    inactive = int(rng.integers(1, 4))
    flags = rng.permutation(np.array([True] * active + [False] * inactive))
    cut = int(rng.integers(1, len(flags))) if len(flags) > 1 and rng.random() < 0.5 else len(flags)
    for part in (flags[:cut], flags[cut:]):
        if len(part):
            blocks.append(("NonNeg", len(part), tuple(bool(f) for f in part)))
    blocks = [blocks[i] for i in rng.permutation(len(blocks))]
    m = sum(d for _, d, _ in blocks)
    A = _random_matrix(rng, m, n)
    P = _random_pd(rng, n) if quad else None
    x = rng.normal(size=n)
    s_parts, y_parts = _sample_pairs(rng, blocks)
    built, (M, D) = _assemble(name, kind, blocks, A, P, x, s_parts, y_parts)
    if built.x is None or built.y is None:
        return None
    if not (_well_conditioned(M, n) and _well_conditioned(D, D.shape[1])):
        return None
    return built


def _random_matrix(rng, m, n, pattern=None):
    A = rng.normal(size=(m, n))
    if pattern is None:
        pattern = rng.random((m, n)) < 0.75
        pattern[np.arange(m), rng.integers(0, n, m)] = True
        pattern[rng.integers(0, m, n), np.arange(n)] = True
    A[~pattern] = 0.0
    A[pattern & (np.abs(A) < 0.1)] += 0.5  # keep the pattern's entries nonzero
    return A


def _random_pd(rng, n):
    M = rng.normal(size=(n, n))
    return M @ M.T / n + 0.5 * np.eye(n)


def refresh(c: Case, seed, change):
    """New numbers for a random case, same sparsity pattern and cones, known optimum.

    change = "q": new y (A, b, P unchanged); "b": new x*, s for LP/SOCP
    (A, q unchanged); "all": new A (same pattern), P, x*, s, y.
    """
    meta = c.meta
    rng = np.random.default_rng([seed, 99])
    blocks, A, P, x = meta["blocks"], meta["A"], meta["P"], meta["x"]
    s_parts, y_parts = meta["s_parts"], meta["y_parts"]
    for _ in range(200):
        if change == "q":
            _, y_new = _sample_pairs(rng, blocks, keep=_directions(blocks, s_parts))
            out, _ = _assemble(c.name + "_q", meta["kind"], blocks, A, P, x, s_parts, y_new)
            return out
        if change == "b":
            if P is not None:
                raise ValueError("a b-only change keeps q only when P is None")
            s_new, _ = _sample_pairs(rng, blocks, keep=_directions(blocks, s_parts))
            # keep each boundary block's y on the opposite ray: same directions reused
            out, _ = _assemble(c.name + "_b", meta["kind"], blocks, A, P, rng.normal(size=len(x)),
                               s_new, y_parts)
            return out
        A_new = _random_matrix(rng, *A.shape, pattern=meta["pattern"])
        P_new = None if P is None else _random_pd(rng, len(x))
        s_new, y_new = _sample_pairs(rng, blocks)
        out, (M, D) = _assemble(c.name + "_all", meta["kind"], blocks, A_new, P_new,
                                rng.normal(size=len(x)), s_new, y_new)
        if out.x is not None and out.y is not None and _well_conditioned(M, len(x)) \
                and _well_conditioned(D, D.shape[1]):
            return out
    raise RuntimeError("could not refresh the case")


RANDOM_SEEDS = (0, 1, 2)
RANDOM_CASES = [random_case(k, s) for k in ("LP", "QP", "SOCP", "QP+SOC") for s in RANDOM_SEEDS]

# ---------------------------------------------------------------------------

CASES = [
    LP_TWO, LP_DEGENERATE, LP_FACE, LP_SIMPLEX, LP_SIMPLEX_NONNEG_FIRST, LP_FREE,
    LP_FREE_INTERLEAVED, LP_REPEATED, LP_INFEASIBLE, LP_INFEASIBLE_EQ, LP_INFEASIBLE_EQ_LAST,
    LP_UNBOUNDED,
    QP_BOX, QP_SIMPLEX, QP_SIMPLEX_NONNEG_FIRST, QP_EQUALITY, QP_SINGULAR, QP_UNCONSTRAINED,
    QP_INFEASIBLE, QP_UNBOUNDED,
    SOCP_HALFPLANE, SOCP_HALFPLANE_SOC_FIRST, SOCP_BALL, SOCP_BOX, SOCP_ZERO_LAST,
    SOCP_TWO_BLOCKS, SOCP_INFEASIBLE, SOCP_UNBOUNDED,
    QPSOC_BALL, QPSOC_INTERIOR, QPSOC_INFEASIBLE,
    MILP_KNAPSACK, MILP_INTEGER_LP, MILP_ASSIGNMENT, MILP_MIXED, MILP_INFEASIBLE,
    MILP_UNBOUNDED, MIQP_ROUND, MISOCP_NEAREST,
]

ALL_CASES = CASES + RANDOM_CASES
BY_NAME = {c.name: c for c in ALL_CASES}
assert len(BY_NAME) == len(ALL_CASES)


def first_optimal(kind):
    """The first hand-written OPTIMAL case of a class, or None."""
    kind = ProgramClass(kind)
    return next((c for c in CASES if c.kind is kind and c.status is Status.OPTIMAL), None)
