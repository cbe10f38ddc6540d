"""Tests of closure.metrics.hull: Q1 against scipy's hull, Q∞, the epsilon bounds.

Expected values are derived by hand in the comments, or recomputed here from the
raw points and normals (wrenches rebuilt with np.cross, hulls with scipy's
ConvexHull called directly), never by the code under test. The only library
call used to rebuild anything is `ContactSet.tangent_frame`, the convention
that places the m polyhedral edges (tests/closure_checks.py says why).
"""

import math

import numpy as np
import pytest
from scipy.optimize import minimize

from closure import ContactSet, examples
from closure import metrics as M

from metric_checks import (
    closed_sphere_grasps,
    hand_edge_wrenches,
    hand_q,
    hand_reference,
    sphere_grasp,
)

# --------------------------------------------------------------------------- helpers


def zonotope_q(W):
    """Inradius about the origin of the zonotope Z = Σ_k [0, w_k] (rows w_k of W), by hand.

    Every facet of a zonotope in R^d is spanned by d − 1 generators, its unit
    normal n ⊥ them and its support h(n) = Σ_k max(0, n·w_k); with the origin
    inside, the inradius about it is min over these ±n of h(n) (candidates that
    are not facets have h(n) ≥ the inradius anyway).
    """
    from itertools import combinations

    d = W.shape[1]
    best = np.inf
    for S in combinations(range(W.shape[0]), d - 1):
        _, s, vt = np.linalg.svd(W[list(S)])
        if s[-1] < 1e-12:
            continue
        n = vt[-1]
        for sign in (1.0, -1.0):
            best = min(best, np.maximum(0.0, (sign * n) @ W.T).sum())
    return best


# ====================================================== Q1 against scipy, in this file
@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("m", [4, 8])
def test_q1_matches_scipy_hull_of_hand_built_wrenches(seed, m):
    cs = sphere_grasp(seed)
    c, rho = hand_reference(cs)
    pts = np.vstack(hand_edge_wrenches(cs, m, c, rho))
    expected, h = hand_q(pts)
    got = M.epsilon(cs, cone=m)
    assert np.allclose(got.center, c) and np.isclose(got.scale, rho)
    assert got.cone == m and got.metric == "epsilon"
    assert abs(got.value - expected) <= 1e-9
    vol = M.volume(cs, cone=m).value
    assert abs(vol - (h.volume if expected > 0 else 0.0)) <= 1e-9


@pytest.mark.parametrize("seed", range(4))
def test_q1_matches_scipy_planar_and_mixed_models(seed):
    rng = np.random.default_rng(100 + seed)
    # planar, 4 contacts with random friction (some frictionless)
    P = rng.normal(size=(4, 2))
    N = -P + 0.4 * rng.normal(size=(4, 2))
    mu = np.where(rng.random(4) < 0.3, 0.0, rng.uniform(0.1, 1.0, 4))
    cs = ContactSet(P, N, friction=mu)
    c, rho = hand_reference(cs)
    expected, _ = hand_q(np.vstack(hand_edge_wrenches(cs, 2, c, rho)))
    assert abs(M.epsilon(cs).value - expected) <= 1e-9
    # 3D, 5 contacts, two of them frictionless, with a user center and scale
    P = rng.normal(size=(5, 3))
    P /= np.linalg.norm(P, axis=1, keepdims=True)
    cs = ContactSet(P, -P + 0.3 * rng.normal(size=(5, 3)), friction=[0.6, 0.0, 0.4, 0.0, 0.8])
    c, rho = np.array([0.1, -0.2, 0.05]), 0.7
    expected, _ = hand_q(np.vstack(hand_edge_wrenches(cs, 6, c, rho)))
    got = M.epsilon(cs, cone=6, center=c, scale=rho)
    assert abs(got.value - expected) <= 1e-9
    assert np.allclose(got.center, c) and got.scale == rho


def test_q1_of_symmetric_grasp_with_coplanar_points_falls_back_cleanly():
    # Antipodal hard fingers on the box faces x = ±1, y = ±1 at the face centres, μ = 0.5,
    # m = 4: the 17 points are highly symmetric (many exactly coplanar facets), which
    # makes qhull's unmerged mode ("Q0") report precision errors; the value must still
    # be the one of scipy's default hull.
    cs = ContactSet([[1, 0, 0.3], [-1, 0, 0.3], [0, 1, -0.3], [0, -1, -0.3]],
                    [[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0]], friction=0.5)
    c, rho = hand_reference(cs)
    for m in (4, 8):
        expected, _ = hand_q(np.vstack(hand_edge_wrenches(cs, m, c, rho)))
        assert abs(M.epsilon(cs, cone=m).value - expected) <= 1e-9


# ============================================================== Q∞
def test_q_inf_of_frictionless_grasps_is_the_zonotope_inradius():
    # Frictionless: each contact's hull is the segment [0, w_k], so the Q∞ space is
    # the zonotope Σ[0, w_k] (zonotope_q above, by hand).
    cs = examples.cube_seven()  # 7 contacts in 6D: C(7, 5) = 21 facet directions
    c, rho = hand_reference(cs)
    W = np.vstack(hand_edge_wrenches(cs, 1, c, rho))
    assert abs(M.epsilon(cs, "linf").value - zonotope_q(W)) <= 1e-9
    rng = np.random.default_rng(7)
    t = np.sort(rng.uniform(0, 2 * np.pi, 6))
    cs = ContactSet(np.c_[np.cos(t), np.sin(t)], -np.c_[np.cos(t + 0.3), np.sin(t + 0.3)])
    c, rho = hand_reference(cs)
    W = np.vstack(hand_edge_wrenches(cs, 1, c, rho))
    assert abs(M.epsilon(cs, "linf").value - zonotope_q(W)) <= 1e-9


@pytest.mark.parametrize("seed", range(3))
def test_q_inf_between_q1_and_k_q1(seed):
    # GWS_1 ⊂ GWS_∞ (Σ c_i ≤ 1 ⇒ each c_i ≤ 1) and GWS_∞ = Σ_i P_i ⊂ k·conv(∪ P_i)
    # = k·GWS_1 (a sum of k points of a convex set H is k times their mean), so
    # Q1 ≤ Q∞ ≤ k·Q1.
    cs = closed_sphere_grasps(seed + 1)[seed]
    q1, qi = M.epsilon(cs, cone=4).value, M.epsilon(cs, "linf", cone=4).value
    assert q1 - 1e-12 <= qi <= 4 * q1 + 1e-12


def test_q_inf_guard_on_the_minkowski_size():
    cs = sphere_grasp(0)
    with pytest.raises(ValueError, match=r"lower the number of edges m .*norm='l1'"):
        M.epsilon(cs, "linf", cone=16)  # 17⁴ = 83521 points in 6D
    with pytest.raises(ValueError, match="norm='l1'"):
        M.epsilon(cs, "linf", cone=4, max_points=100)  # 5⁴ = 625


# ============================================================== epsilon_bounds
@pytest.mark.parametrize("m", [3, 8, 720])
def test_planar_bounds_are_exact(m):
    cs = examples.antipodal_square(0.7)
    b = M.epsilon_bounds(cs, m)
    q = M.epsilon(cs).value
    assert b.lo == b.hi == q and b.width == 0.0 and q in b


def exact_support(cs, u, c, rho):
    """max_i over the exact disk of contact i of u·w: g·n + μ‖g_t‖, g = u_f + u_τ × r / ρ."""
    best = 0.0
    for p, n, mu in zip(cs.points, cs.normals, cs.friction):
        g = u[:3] + np.cross(u[3:], p - c) / rho
        gn = g @ n
        best = max(best, gn + mu * np.linalg.norm(g - gn * n))
    return best


def exact_q_upper_estimate(cs, starts, c, rho):
    """min over unit u of the exact support function, locally from `starts` (by hand).

    Every unit u bounds the inradius of the exact wrench space from above (the ball
    of radius Q lies in the half-space u·x ≤ h(u)), so the result U ≥ Q_exact, and
    from good starts it is Q_exact itself. Epigraph form for SLSQP:
    min t s.t. g_i(u)·n_i + μ‖…‖ ≤ t for every i, ‖u‖² = 1.
    """
    r, n, mu = cs.points - c, cs.normals, cs.friction

    def per_contact(u):
        g = u[:3] + np.cross(u[3:], r) / rho
        gn = (g * n).sum(axis=1)
        return gn + mu * np.sqrt(np.maximum(((g - gn[:, None] * n) ** 2).sum(axis=1), 1e-30))

    best = np.inf
    for u0 in starts:
        x0 = np.concatenate([u0, [per_contact(u0).max()]])
        res = minimize(lambda x: x[-1], x0, method="SLSQP",
                       constraints=[{"type": "ineq", "fun": lambda x: x[-1] - per_contact(x[:6])},
                                    {"type": "eq", "fun": lambda x: x[:6] @ x[:6] - 1.0}],
                       options={"ftol": 1e-14, "maxiter": 60})
        u = res.x[:6] / np.linalg.norm(res.x[:6])
        best = min(best, exact_support(cs, u, c, rho))
    return best


@pytest.mark.parametrize("index", range(2))
def test_spatial_bounds_contain_the_exact_value_and_narrow(index):
    # The fine reference: 720 edges per contact are out of qhull's reach in 6D (m = 64
    # already gives 1.7e5 facets and 3.5 s, m = 360 fails with a topology error), so
    # the finest hull here is m = 32, and the exact value is approached from above by
    # minimising the exact support function (exact_q_upper_estimate, by hand) from the
    # closest facet normals of the m = 32 hull.
    cs = closed_sphere_grasps(2)[index]
    c, rho = hand_reference(cs)
    ms = [4, 8, 16, 32]
    bounds = [M.epsilon_bounds(cs, m) for m in ms]
    lo32, h = hand_q(np.vstack(hand_edge_wrenches(cs, 32, c, rho)))
    assert abs(bounds[-1].lo - lo32) <= 1e-9
    order = np.argsort(-h.equations[:, -1])[:3]
    U = exact_q_upper_estimate(cs, h.equations[order, :-1], c, rho)
    assert lo32 - 1e-12 <= U <= lo32 + 5e-3  # the m = 32 polygon is within 0.5% of the disk
    for b, m in zip(bounds, ms):
        assert b.m == m and b.lo <= b.hi
        assert b.lo <= U + 1e-9, (m, b, U)            # lo ≤ Q_exact ≤ U
        assert b.hi >= lo32 - 1e-12, (m, b, lo32)      # hi ≥ Q_exact ≥ lo(32)
        assert b.hi >= U - 1e-7, (m, b, U)             # U is Q_exact up to SLSQP's accuracy
        assert b.hi <= b.details["hi_circumscribed"] + 1e-15
        # the circumscribed part alone: epsilon of the grasp with μ / cos(π/m), by hand
        wide = cs.with_friction(cs.friction / math.cos(math.pi / m))
        hi_hand, _ = hand_q(np.vstack(hand_edge_wrenches(wide, m, c, rho)))
        assert abs(b.details["hi_circumscribed"] - hi_hand) <= 1e-9
    for b1, b2 in zip(bounds, bounds[1:]):  # m doubles: inscribed grow, circumscribed shrink
        assert b2.lo >= b1.lo - 1e-12
        assert b2.details["hi_circumscribed"] <= b1.details["hi_circumscribed"] + 1e-12
        assert b2.width < b1.width
    assert bounds[-1].width < 0.05 * bounds[0].width


def test_bounds_linf_and_degenerate():
    cs = closed_sphere_grasps(1)[0]
    b = M.epsilon_bounds(cs, 4, norm="linf")
    assert 0 < b.lo <= b.hi
    assert b.lo == M.epsilon(cs, "linf", cone=4).value
    two = sphere_grasp(0, k=2)
    b = M.epsilon_bounds(two, 8)
    assert b.lo == b.hi == 0.0


def test_epsilon_bounds_names_m_not_cone():
    from closure import examples

    with pytest.raises(ValueError, match="^m must have at least 3 edges, got 2"):
        M.epsilon_bounds(examples.sphere_three(0.5), m=2)
