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

The `Case` container and the solver-free checks are in tests/cases.py, the
random programs with a planted optimum in tests/planted_problems.py; this
module re-exports them beside the hand-written cases.
"""

import itertools

import numpy as np

from solvers import SOC, NonNeg, ProgramClass, Status, Zero

from cases import Case, case, enumerate_integer, feasible, reorder  # noqa: F401 (re-exported)
from planted_problems import RANDOM_CASES, RANDOM_SEEDS, random_case, refresh  # noqa: F401

R2 = np.sqrt(2.0)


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
