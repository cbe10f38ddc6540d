"""Tests of closure.metrics: epsilon (Q1, Q∞), bounds, volume, σ, margin, task, min force.

Expected values are derived by hand in the comments, or recomputed here from the
raw points and normals (wrenches rebuilt with np.cross, hulls with scipy's
ConvexHull called directly), never by the code under test. The only library
call used to rebuild anything is `ContactSet.tangent_frame`, the convention
that places the m polyhedral edges (tests/closure_checks.py says why).
"""

import math
import pickle

import numpy as np
import pytest
from scipy.optimize import minimize
from scipy.spatial import ConvexHull

from closure import ContactSet, examples
from closure import metrics as M

from closure_checks import random_rotation

# --------------------------------------------------------------------------- helpers


def sphere_grasp(seed, k=4, mu=0.5):
    """k hard contacts on the unit sphere pushing inward (as benchmarks.common)."""
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(k, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return ContactSet(p, -p, friction=mu)


def closed_sphere_grasps(n, k=4, mu=0.5):
    """The first n seeds whose grasp is closed with 8 edges (Q1 > 0.02)."""
    out, seed = [], 0
    while len(out) < n:
        cs = sphere_grasp(seed, k, mu)
        if M.epsilon(cs).value > 0.02:
            out.append(cs)
        seed += 1
    return out


def hand_reference(cs):
    """c = mean of the points, ρ = largest distance to it (DESIGN.md)."""
    c = cs.points.mean(axis=0)
    rho = float(np.linalg.norm(cs.points - c, axis=1).max())
    return c, rho


def hand_edge_wrenches(cs, m, c, rho):
    """Per contact, the (m or 2 or 1, d_w) wrenches of its cone edges, built by hand.

    Edge j of a hard 3D contact: n + μ(cos 2πj/m u + sin 2πj/m v); planar:
    n ± μ t, t = n rotated by +90°; frictionless: n. Wrench (f, (p − c) × f / ρ).
    """
    out = []
    frame = cs.tangent_frame()
    for i in range(len(cs)):
        p, n, mu = cs.points[i], cs.normals[i], cs.friction[i]
        if mu == 0:
            F = n[None, :]
        elif cs.dim == 2:
            t = np.array([-n[1], n[0]])
            F = np.array([n + mu * t, n - mu * t])
        else:
            th = 2 * np.pi * np.arange(m) / m
            u, v = frame[i]
            F = n + mu * (np.cos(th)[:, None] * u + np.sin(th)[:, None] * v)
        if cs.dim == 2:
            r = p - c
            tau = (r[0] * F[:, 1] - r[1] * F[:, 0])[:, None]
        else:
            tau = np.cross(p - c, F)
        out.append(np.hstack([F, tau / rho]))
    return out


def hand_q(points):
    """Inradius about 0 of conv(points ∪ {0}) from scipy's facets: min(−b) if all > 0."""
    P = np.vstack([np.zeros(points.shape[1]), points])
    h = ConvexHull(P)
    beta = -h.equations[:, -1]
    return (float(beta.min()) if beta.min() > 1e-12 else 0.0), h


def cross_polytope(d_w, dim, rho):
    """±e_i in the scaled coordinates (f, τ/ρ), i.e. ±ρ e_i on the torque rows physically."""
    T = np.vstack([np.eye(d_w), -np.eye(d_w)])
    T[:, dim:] *= rho
    return T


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


def square_middles():
    """Four frictionless fingers at the middles of the sides of [-1, 1]² (not closed)."""
    return ContactSet([[1, 0], [0, 1], [-1, 0], [0, -1]], [[-1, 0], [0, -1], [1, 0], [0, 1]])


def offset_square(a=0.5):
    """Four frictionless fingers on [-1, 1]², offset from the middles by a (closed)."""
    return ContactSet([[1, a], [a, 1], [-1, -a], [-a, -1]], [[-1, 0], [0, -1], [1, 0], [0, 1]])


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


# ===================================================================== textbook grasps
@pytest.mark.parametrize("mu", [0.3, 1.0, 2.0])
@pytest.mark.parametrize("rho", [None, 0.5, 3.0])
def test_planar_antipodal_q1_by_hand(mu, rho):
    # Fingers at (∓1, 0) of the square pushing inward (±1, 0), c = 0, ρ = 1 by default.
    # Edges (±1, ±μ) give, with s = μ/ρ the torque coordinate of a unit tangential
    # force at arm 1, the four wrenches (−1, μ, s), (−1, −μ, −s), (1, μ, −s), (1, −μ, s):
    # a tetrahedron with centroid 0, all faces congruent (the maps (x, y, z) ↦
    # (−x, y, −z) and (x, −y, −z) permute the vertices transitively). Face opposite
    # (1, −μ, s): edge vectors d1 = (0, −2μ, −2s), d2 = (2, 0, −2s), normal
    # d1 × d2 ∝ (μs, −s, μ), plane μs·x − s·y + μ·z + μs = 0 through (−1, μ, s), so
    #     Q1 = μs / √(μ²s² + s² + μ²)     (μ = 1, ρ = 1: 1/√3).
    cs = examples.antipodal_square(mu)
    s = mu / (1.0 if rho is None else rho)
    expected = mu * s / math.sqrt(mu * mu * s * s + s * s + mu * mu)
    for cone in (8, "exact"):  # the planar cone is exactly its two edges
        got = M.epsilon(cs, cone=cone, scale=rho)
        assert abs(got.value - expected) <= 1e-12
    # Volume of that tetrahedron: |det(d1, d2, (2, −2μ, 0))| / 6 = 16μs/6 = 8μs/3.
    assert abs(M.volume(cs, scale=rho).value - 8 * mu * s / 3) <= 1e-12


@pytest.mark.parametrize("a", [0.25, 0.5, 0.9])
@pytest.mark.parametrize("rho", [None, 1.0, 2.0])
def test_offset_square_q1_q_inf_and_volume_by_hand(a, rho):
    # Frictionless fingers at (1, a), (a, 1), (−1, −a), (−a, −1) pushing inward; c = 0
    # (mean of the points); default ρ = √(1 + a²). Torques p × n: (1, a) × (−1, 0) = a,
    # (a, 1) × (0, −1) = −a, (−1, −a) × (1, 0) = a, (−a, −1) × (0, 1) = −a. With
    # b = a/ρ the wrenches are w1 = (−1, 0, b), w3 = (1, 0, b), w2 = (0, −1, −b),
    # w4 = (0, 1, −b): a tetrahedron with centroid 0, faces congruent (swap x ↔ y with
    # z ↦ −z). Face {w1, w3, w2}: normal ⊥ x and ⊥ w2 − (0, 0, b) = (0, −1, −2b), so
    # ∝ (0, 2b, −1); plane 2b·y − z + b = 0:
    #     Q1 = b / √(1 + 4b²)      (a = 1/2, default ρ: b = 1/√5, Q1 = 1/3).
    # Volume |det(w3 − w1, w2 − w1, w4 − w1)| / 6 = |det((2,0,0), (1,−1,−2b), (1,1,−2b))|/6
    #     = 2·4b/6 = 4b/3.
    # Q∞: the zonotope Σ[0, w_k] (centre ½Σw_k = 0). Facet normals ⊥ pairs: w1 × w3 ∝ y
    # with support Σ max(0, y·w_k) = 1 (likewise x); w1 × w2 = (b, −b, 1) with
    # n·w = (0, 0, 2b, −2b) so support 2b/√(1 + 2b²) (the same for the other three
    # mixed pairs and for −n). Q∞ = min(1, 2b/√(1 + 2b²)).
    cs = offset_square(a)
    rho_used = math.sqrt(1 + a * a) if rho is None else rho
    b = a / rho_used
    q1 = M.epsilon(cs, scale=rho)
    assert np.isclose(q1.scale, rho_used) and np.allclose(q1.center, 0)
    assert abs(q1.value - b / math.sqrt(1 + 4 * b * b)) <= 1e-12
    assert abs(M.volume(cs, scale=rho).value - 4 * b / 3) <= 1e-12
    q_inf = M.epsilon(cs, "linf", scale=rho).value
    assert abs(q_inf - min(1.0, 2 * b / math.sqrt(1 + 2 * b * b))) <= 1e-12
    if a == 0.5 and rho is None:
        assert abs(q1.value - 1 / 3) <= 1e-12


def test_square_middles_is_not_closed_and_scores_zero():
    # Frictionless fingers at the middles of the sides: wrenches (±1, 0, 0), (0, ±1, 0),
    # all torques 0 (every normal passes through c). Rank 2 < 3: the hull is flat, the
    # grasp cannot resist a torque, so every quality metric is 0.
    cs = square_middles()
    T = cross_polytope(3, 2, 1.0)
    out = M.evaluate(cs, metrics=M.METRICS, cone=8, task_vertices=T, wrench=[0, -1, 0])
    assert {k: v for k, v in out.items() if k != "min_force_for"} == {
        k: 0.0 for k in M.METRICS if k != "min_force_for"}
    # ... except the cost min_force_for: gravity (0, −1, 0) at c is held by the finger
    # at (0, −1) pushing up with force 1 (the others cannot help): finite, = 1.
    assert abs(out["min_force_for"] - 1.0) <= 1e-6
    # A task the grasp can produce (pushing up) still scores 0: the grasp is not closed.
    assert M.task_resistance(cs, [[0.0, 1.0, 0.0]], cone=8).value == 0.0
    # A torque cannot be resisted at all: inf.
    assert M.min_force_for(cs, [0, 0, 1.0]).value == np.inf


@pytest.mark.parametrize("name", ["triangle_three", "cube_six"])
def test_textbook_not_closed_scores_zero_everywhere(name):
    cs = getattr(examples, name)()
    d_w = cs.wrench_dim
    out = M.evaluate(cs, metrics=[m for m in M.METRICS if m != "min_force_for"], cone=8,
                     task_vertices=cross_polytope(d_w, cs.dim, 1.0))
    assert all(v == 0.0 for v in out.values()), out


def test_random_spatial_grasp_that_is_not_closed_scores_zero():
    # All four contacts on the upper hemisphere pushing down-and-inward: nothing
    # pushes up, so an upward force is unresisted (not closed).
    rng = np.random.default_rng(3)
    p = rng.normal(size=(4, 3))
    p[:, 2] = np.abs(p[:, 2]) + 0.5
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    cs = ContactSet(p, -p, friction=0.3)
    out = M.evaluate(cs, metrics=[m for m in M.METRICS if m != "min_force_for"], cone=4,
                     task_vertices=cross_polytope(6, 3, 1.0))
    assert all(v == 0.0 for v in out.values()), out
    for cone in (8, "exact"):
        assert M.margin(cs, cone=cone).value == 0.0
        assert M.min_singular_value(cs, cone=cone).value == 0.0
        assert M.task_resistance(cs, cross_polytope(6, 3, 1.0), cone=cone).value == 0.0
    assert M.epsilon_bounds(cs, 8).hi == 0.0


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


# ============================================================== rigid motions
def rotate_task(T, R, dim):
    """Task wrenches seen from the moved grasp: forces by R; torques by R (3D) or fixed."""
    T = np.asarray(T, dtype=float)
    if dim == 2:
        return np.c_[T[:, :2] @ R.T, T[:, 2:]]
    return np.c_[T[:, :3] @ R.T, T[:, 3:] @ R.T]


@pytest.mark.parametrize("seed", range(3))
def test_planar_metrics_invariant_under_rigid_motions(seed):
    rng = np.random.default_rng(seed)
    cs = offset_square(0.4).with_friction(0.3)
    R, t = random_rotation(rng, 2), rng.normal(size=2) * 3
    moved = cs.transformed(R, t)
    T = np.vstack([cross_polytope(3, 2, 1.0), [[0.3, -1.0, 0.2]]])
    w = np.array([0.2, -1.0, 0.1])
    for center in (None, [0.2, -0.1]):
        c2 = None if center is None else R @ np.asarray(center) + t
        a = M.evaluate(cs, M.METRICS, cone=8, center=center, task_vertices=T, wrench=w)
        b = M.evaluate(moved, M.METRICS, cone=8, center=c2, task_vertices=rotate_task(T, R, 2),
                       wrench=rotate_task([w], R, 2)[0])
        for k in M.METRICS:
            assert abs(a[k] - b[k]) <= 1e-7 * max(1.0, abs(a[k])), (k, a[k], b[k])


def test_spatial_frictionless_metrics_invariant_under_rigid_motions():
    rng = np.random.default_rng(11)
    cs = examples.cube_seven()
    R, t = random_rotation(rng, 3), rng.normal(size=3)
    moved = cs.transformed(R, t)
    T = cross_polytope(6, 3, 1.0)
    a = M.evaluate(cs, M.METRICS, cone=8, task_vertices=T, wrench=[0, 0, -0.1, 0, 0, 0])
    b = M.evaluate(moved, M.METRICS, cone=8, task_vertices=rotate_task(T, R, 3),
                   wrench=rotate_task([[0, 0, -0.1, 0, 0, 0]], R, 3)[0])
    assert a["epsilon"] > 0
    for k in M.METRICS:
        assert abs(a[k] - b[k]) <= 1e-7 * max(1.0, abs(a[k])), (k, a[k], b[k])


def test_spatial_hard_metrics_invariant_under_rigid_motions():
    rng = np.random.default_rng(5)
    cs = closed_sphere_grasps(1)[0]
    R, t = random_rotation(rng, 3), rng.normal(size=3)
    moved = cs.transformed(R, t)
    T = np.vstack([cross_polytope(6, 3, 1.0), [[0.2, 0.1, -1.0, 0.05, 0, 0]]])
    w = np.array([0.1, 0.0, -1.0, 0.0, 0.02, 0.0])
    exact = ["min_singular_value", "isotropy", "margin", "task_resistance", "min_force_for"]
    a = M.evaluate(cs, exact, cone="exact", task_vertices=T, wrench=w)
    b = M.evaluate(moved, exact, cone="exact", task_vertices=rotate_task(T, R, 3),
                   wrench=rotate_task([w], R, 3)[0])
    for k in exact:  # exact cones: invariant (to the SOCP's accuracy)
        assert abs(a[k] - b[k]) <= 1e-6 * max(1.0, abs(a[k])), (k, a[k], b[k])
    # Polyhedral: translations are exact; a rotation turns each contact's tangent frame
    # differently from the grasp, so the 8 edges sit elsewhere on each circle. Both
    # edge sets are inscribed polygons of the disk of radius μ and contain the disk of
    # radius μ cos(π/8): both values lie in [lo(μ cos π/8), hi(μ)] of epsilon_bounds.
    shifted = cs.transformed(np.eye(3), t)
    assert abs(M.epsilon(shifted).value - M.epsilon(cs).value) <= 1e-12
    q_rot = M.epsilon(moved).value
    lo = M.epsilon_bounds(cs.with_friction(cs.friction * math.cos(math.pi / 8)), 8).lo
    hi = M.epsilon_bounds(cs, 8).hi
    assert lo <= q_rot <= hi and lo <= M.epsilon(cs).value <= hi


# ============================================================== the torque scale ρ
def test_scaled_hull_is_the_linear_image_and_metrics_follow():
    # Changing ρ1 → ρ2 multiplies the torque rows of every wrench by ρ1/ρ2: the hull is
    # the linear image D·H, D = diag(1, 1, 1, r, r, r), r = ρ1/ρ2. So its volume is
    # r³ times the old one, G becomes D·G (σ's recomputed here from D·G), Q1 equals the
    # hand hull of the mapped points, and what is measured in physical units or does
    # not involve torques' scale (margin, task_resistance with physical T,
    # min_force_for) does not change.
    cs = closed_sphere_grasps(1)[0]
    c, rho1 = hand_reference(cs)
    rho2 = 2.5 * rho1
    r = rho1 / rho2
    D = np.diag([1, 1, 1, r, r, r])
    v1, v2 = M.volume(cs).value, M.volume(cs, scale=rho2).value
    assert abs(v2 - r ** 3 * v1) <= 1e-12
    pts = np.vstack(hand_edge_wrenches(cs, 8, c, rho1)) @ D
    assert abs(M.epsilon(cs, scale=rho2).value - hand_q(pts)[0]) <= 1e-9
    frame = cs.tangent_frame()
    G1 = []
    for i in range(len(cs)):
        for f in (cs.normals[i], frame[i, 0], frame[i, 1]):
            G1.append(np.r_[f, np.cross(cs.points[i] - c, f) / rho1])
    s = np.linalg.svd(D @ np.array(G1).T, compute_uv=False)
    assert abs(M.min_singular_value(cs, scale=rho2).value - s[-1]) <= 1e-12
    assert abs(M.isotropy(cs, scale=rho2).value - s[-1] / s[0]) <= 1e-12
    T = cross_polytope(6, 3, rho1)
    calls = [(M.margin, ()), (M.task_resistance, (T,)),
             (M.min_force_for, ([0, 0, -1.0, 0.1, 0, 0],))]
    for cone in (8, "exact"):
        for f, args in calls:
            a = f(cs, *args, cone=cone).value
            b = f(cs, *args, cone=cone, scale=rho2).value
            assert abs(a - b) <= 1e-6 * max(1, a), (f.__name__, cone, a, b)
    # the margin does not depend on c either
    assert abs(M.margin(cs, center=[0.3, 0.1, -0.2]).value - M.margin(cs).value) <= 1e-6


# ============================================================== degenerate inputs
def test_degenerate_inputs_score_zero_without_exceptions():
    names = [m for m in M.METRICS if m != "min_force_for"]
    T = cross_polytope(6, 3, 1.0)
    # two hard contacts in 3D: no moment about the line through them (rank 5)
    two = sphere_grasp(0, k=2)
    assert all(v == 0.0 for v in M.evaluate(two, names, task_vertices=T).values())
    # one contact, and fewer edge points than d_w + 1
    one = ContactSet([[0, 0, 1.0]], [[0, 0, -1.0]], friction=0.5)
    assert all(v == 0.0 for v in M.evaluate(one, names, cone=3, task_vertices=T).values())
    # a flat hull: planar contacts embedded in 3D (normals in z = 0): no f_z, no τ_x, τ_y
    rng = np.random.default_rng(0)
    t = np.sort(rng.uniform(0, 2 * np.pi, 5))
    P = np.c_[np.cos(t), np.sin(t), np.zeros(5)]
    flat = ContactSet(P, -P, friction=0.0)
    assert all(v == 0.0 for v in M.evaluate(flat, names, task_vertices=T).values())
    # nearly flat: the same with normals tilted by 1e-13 out of the plane
    N = -P + np.c_[np.zeros((5, 2)), 1e-13 * rng.normal(size=5)]
    nearly = ContactSet(P, N, friction=0.0)
    assert M.epsilon(nearly).value == 0.0 and M.volume(nearly).value == 0.0
    assert M.epsilon(nearly, "linf").value == 0.0


def test_duplicate_contacts_do_not_change_q1():
    cs = closed_sphere_grasps(1)[0]
    dup = ContactSet(np.vstack([cs.points, cs.points[:2]]),
                     np.vstack([cs.normals, cs.normals[:2]]), friction=0.5)
    c, rho = hand_reference(cs)  # the duplicates move the mean of the points: fix c, ρ
    assert abs(M.epsilon(dup, center=c, scale=rho).value - M.epsilon(cs).value) <= 1e-12
    assert abs(M.volume(dup, center=c, scale=rho).value - M.volume(cs).value) <= 1e-12


def test_convex_hull_helper_never_passes_qhull_errors_on():
    h, reason, _ = M.convex_hull(np.zeros((10, 6)))
    assert h is None and "flat" in reason
    h, reason, _ = M.convex_hull(np.eye(3))
    assert h is None and "needs 4" in reason
    P = np.random.default_rng(0).normal(size=(40, 4))
    h, reason, options = M.convex_hull(np.vstack([P, P, P]))  # triplicated points
    assert h is not None and reason == "" and options in ("Q0", "default", "QJ")


# ============================================================== task resistance
@pytest.mark.parametrize("index", range(3))
def test_task_resistance_cross_polytope_relation_and_methods(index):
    # T = cross-polytope in the scaled coordinates: Q1 ≤ t* ≤ √d_w·Q1 (derivation in
    # metrics.task_resistance: t* = min_f β_f/‖a_f‖∞ and ‖a‖∞ ≤ ‖a‖₂ = 1 ≤ √d ‖a‖∞).
    cs = closed_sphere_grasps(3)[index]
    rho = M.epsilon(cs).scale
    T = cross_polytope(6, 3, rho)
    q1 = M.epsilon(cs, cone=8).value
    lp = M.task_resistance(cs, T, cone=8)
    hull = M.task_resistance(cs, T, cone=8, method="hull")
    assert q1 - 1e-9 <= lp.value <= math.sqrt(6) * q1 + 1e-9
    assert abs(lp.value - hull.value) <= 1e-7 * max(1, lp.value)
    assert np.allclose(lp.details["per_vertex"], hull.details["per_vertex"], rtol=1e-6)
    # hand: min over scipy's facets of β_f / ‖a_f‖∞
    c, rho_h = hand_reference(cs)
    _, h = hand_q(np.vstack(hand_edge_wrenches(cs, 8, c, rho_h)))
    hand = float((-h.equations[:, -1] / np.abs(h.equations[:, :-1]).max(axis=1)).min())
    assert abs(lp.value - hand) <= 1e-7
    # polyhedral (inscribed) ≤ exact, the SOCP per vertex
    exact = M.task_resistance(cs, T, cone="exact")
    assert lp.value <= exact.value + 1e-7
    assert np.all(lp.details["per_vertex"] <= exact.details["per_vertex"] + 1e-7)
    # and the exact one is below the circumscribed polyhedral value
    wide = cs.with_friction(cs.friction / math.cos(math.pi / 8))
    assert exact.value <= M.task_resistance(wide, T, cone=8, center=c, scale=rho_h).value + 1e-7


def test_task_resistance_planar_by_hand():
    # Antipodal square, c = 0, ρ = 1. Edge wrenches: (1, μ, −μ), (1, −μ, μ) at (−1, 0) and
    # (−1, μ, μ), (−1, −μ, −μ) at (1, 0), weights λ with Σλ ≤ 1.
    # Along +x: (t, 0, 0) = λ1 (1, μ, −μ) + λ2 (1, −μ, μ) with λ1 = λ2, t = λ1 + λ2 ≤ 1,
    # and no edge gives more fx per unit normal force: t_x = 1.
    # Along +y: every edge gives |fy| ≤ μ per unit normal force, and λ1 = λ3 on
    # (1, μ, −μ) and (−1, μ, μ) balances fx and τ with fy = μ(λ1 + λ3): t_y = μ.
    # T = conv{(1, 0, 0), (0, 1, 0)} does not contain the origin, so closure (μ > 0)
    # is checked separately; t* = min(1, μ).
    cs = examples.antipodal_square(1.0)
    T = [[1.0, 0, 0], [0, 1.0, 0]]
    got = M.task_resistance(cs, T, cone="exact")
    assert abs(got.value - 1.0) <= 1e-7
    assert np.allclose(got.details["per_vertex"], [1.0, 1.0], atol=1e-7)
    cs = examples.antipodal_square(0.4)
    got = M.task_resistance(cs, T)
    assert abs(got.value - 0.4) <= 1e-7
    # a zero wrench among the vertices is ignored (t·0 ∈ GWS for every t)
    assert abs(M.task_resistance(cs, T + [[0.0, 0, 0]]).value - 0.4) <= 1e-7


def hand_gauges(cs, m, T, c, rho):
    """t_j = 1/γ(v_j) by scipy's linprog on the hand-built edge wrenches (no closure code).

    γ(v) = min Σλ subject to Σ λ_e w_e = v (scaled coordinates), λ ≥ 0: every
    edge has normal component 1. Infeasible (v outside the wrench cone): t = 0.
    """
    from scipy.optimize import linprog

    E = np.vstack(hand_edge_wrenches(cs, m, c, rho))
    V = np.array(T, dtype=float)
    V[:, cs.dim:] /= rho
    out = []
    for v in V:
        r = linprog(np.ones(len(E)), A_eq=E.T, b_eq=v, bounds=(0, None), method="highs")
        out.append(1.0 / r.fun if r.status == 0 else 0.0)
    return np.array(out)


@pytest.mark.parametrize("index", range(3))
def test_task_resistance_equals_independent_per_vertex_gauges(index):
    # every t_j against its own LP built by hand and solved by scipy, and every direct LP
    # backend (the prepared one-solver-per-vertex path, checked in numpy) on the same value
    import solvers

    cs = closed_sphere_grasps(3)[index]
    c, rho = hand_reference(cs)
    T = cross_polytope(6, 3, rho) * np.array([[1.0], [0.5]]).repeat(6, axis=0)
    hand = hand_gauges(cs, 8, T, c, rho)
    backends = [b for b in ("clarabel", "highs", "scipy") if b in solvers.available_backends()]
    for backend in backends:
        got = M.task_resistance(cs, T, cone=8, solver=backend)
        assert got.details["backend"] == backend
        assert np.allclose(got.details["per_vertex"], hand, rtol=1e-7, atol=0)
        assert abs(got.value - hand.min()) <= 1e-7 * hand.min()
        lo, hi = got.details["bounds"]
        assert lo == got.value and abs(hi - lo) <= 1e-6 * lo  # the dual bound closes the gap


def test_task_resistance_exact_cones_every_socp_backend_and_bounds():
    import solvers

    cs = closed_sphere_grasps(1)[0]
    rho = M.epsilon(cs).scale
    T = cross_polytope(6, 3, rho)
    ref = M.task_resistance(cs, T, cone="exact", solver="clarabel")
    lo, hi = ref.details["bounds"]
    assert lo == ref.value and abs(hi - lo) <= 1e-6 * lo
    for backend in ("scs",):
        if backend not in solvers.available_backends():
            continue
        got = M.task_resistance(cs, T, cone="exact", solver=backend)
        assert abs(got.value - ref.value) <= 1e-4 * ref.value
    # inscribed 8-edge cones ≤ exact ≤ circumscribed, vertex by vertex, by hand
    c, rho_h = hand_reference(cs)
    inner = hand_gauges(cs, 8, T, c, rho_h)
    outer = hand_gauges(cs.with_friction(cs.friction / math.cos(math.pi / 8)), 8, T, c, rho_h)
    per = ref.details["per_vertex"]
    assert np.all(inner <= per * (1 + 1e-7)) and np.all(per <= outer * (1 + 1e-7))


def test_task_resistance_retries_answers_that_fail_the_check(monkeypatch):
    # first settings that stop Clarabel after one iteration: every answer fails the numpy
    # check and is re-solved with Clarabel's defaults, to the same value
    from closure.metrics import task

    cs = closed_sphere_grasps(1)[0]
    T = cross_polytope(6, 3, M.epsilon(cs).scale)
    ref = M.task_resistance(cs, T, cone=8, solver="clarabel")
    monkeypatch.setitem(task._FAST_OPTIONS, "clarabel", {"max_iter": 1})
    got = M.task_resistance(cs, T, cone=8, solver="clarabel")
    assert np.allclose(got.details["per_vertex"], ref.details["per_vertex"], rtol=1e-9)
    assert got.details["bounds"][1] == np.inf  # re-solved vertices carry no dual bound


def test_task_resistance_of_mixed_models_by_hull_and_row_helpers():
    # frictionless + hard + soft contacts: the batched slack and support helpers agree with
    # the one-vector cone_slacks and with the program max u·Wx, x ∈ K, Σ normal ≤ 1
    import solvers
    from closure.certificates import cone_slacks
    from closure.metrics.base import _Grasp
    from closure.metrics.task import _row_slacks, _support
    from closure.programs import cone_list

    rng = np.random.default_rng(5)
    p = rng.normal(size=(5, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    cs = ContactSet(p, -p, friction=[0.0, 0.5, 0.4, 0.6, 0.3],
                    model=["frictionless", "hard", "soft", "hard", "soft"],
                    torsion=[0.0, 0.0, 0.1, 0.0, 0.2])
    for cone in ("exact", 6):
        g = _Grasp(cs, cone)
        basis, W = g.basis(cone)
        X = rng.normal(size=(4, W.shape[1]))
        assert np.allclose(_row_slacks(X, basis), [cone_slacks(x, basis) for x in X])
        U = rng.normal(size=(3, 6))
        h = _support(W, basis, U)
        N = W.shape[1]
        normal = basis.normal.astype(float)
        import scipy.sparse as sp
        A = sp.vstack([sp.csc_matrix(normal[None, :]), -sp.identity(N)], format="csc")
        for u, hu in zip(U, h):
            prog = solvers.ConicProgram(-(W.T @ u), A, np.r_[1.0, np.zeros(N)],
                                        [solvers.NonNeg(1)] + cone_list(basis))
            best = max(0.0, -solvers.solve(prog, "clarabel").objective)
            assert abs(hu - best) <= 1e-6 * (1 + best)
    # and task resistance with these models: LP equals the polar of the hull
    T = cross_polytope(6, 3, M.epsilon(cs, cone=6).scale)
    lp = M.task_resistance(cs, T, cone=6)
    hull = M.task_resistance(cs, T, cone=6, method="hull")
    assert abs(lp.value - hull.value) <= 1e-7 * max(1.0, lp.value)


def test_origin_inside_symmetric_shortcut_agrees_with_qhull():
    from closure.metrics import task

    rng = np.random.default_rng(2)
    A = rng.normal(size=(6, 6))
    sym = np.vstack([A, -A])
    assert task._origin_inside(sym)
    flat = sym.copy()
    flat[:, 5] = 0.0  # symmetric but not full-dimensional: 0 is on the boundary
    assert not task._origin_inside(flat)
    shifted = sym + 10.0  # not symmetric, origin outside: qhull decides
    assert not task._origin_inside(shifted)
    assert task._origin_inside(np.vstack([sym, 0.1 * A[:1]]))  # not symmetric, inside


# ============================================================== min force
def test_min_force_for_by_hand():
    # Antipodal square, μ = 0.5, gravity (0, −1, 0) at c = 0: the fingers must supply
    # fy = 1 by friction. Torque about c: (−1)·fy1 + 1·fy2 = 0 ⇒ fy1 = fy2 = 1/2; fx:
    # c1 = c2 = c. Coulomb: 1/2 ≤ μ c ⇒ c ≥ 1/(2μ) = 1, so the smallest largest normal
    # force is 1.
    cs = examples.antipodal_square(0.5)
    got = M.min_force_for(cs, [0, -1.0, 0])
    assert abs(got.value - 1.0) <= 1e-6 and got.details["feasible"]
    # μ = 0: impossible, inf
    assert M.min_force_for(examples.antipodal_square(0.0), [0, -1.0, 0]).value == np.inf


# ============================================================== evaluate and Score
def test_evaluate_equals_the_individual_metrics():
    cs = closed_sphere_grasps(1)[0]
    T = cross_polytope(6, 3, M.epsilon(cs).scale)
    w = [0, 0, -1.0, 0, 0, 0]
    out = M.evaluate(cs, M.METRICS, cone=4, task_vertices=T, wrench=w)
    assert list(out) == list(M.METRICS)
    assert all(isinstance(v, float) for v in out.values())
    assert out["epsilon"] == M.epsilon(cs, cone=4).value
    assert out["epsilon_linf"] == M.epsilon(cs, "linf", cone=4).value
    assert out["volume"] == M.volume(cs, cone=4).value
    for name, f in [("min_singular_value", M.min_singular_value), ("isotropy", M.isotropy),
                    ("margin", M.margin)]:
        assert abs(out[name] - f(cs, cone=4).value) <= 1e-12
    assert abs(out["task_resistance"] - M.task_resistance(cs, T, cone=4).value) <= 1e-12
    assert abs(out["min_force_for"] - M.min_force_for(cs, w, cone=4).value) <= 1e-12
    # defaults: the five metrics, plus the two whose inputs are given
    assert list(M.evaluate(cs)) == list(M.DEFAULT_METRICS)
    assert list(M.evaluate(cs, task_vertices=T, wrench=w)) == list(M.DEFAULT_METRICS) + [
        "task_resistance", "min_force_for"]
    assert list(M.evaluate(cs, "margin")) == ["margin"]


def test_evaluate_and_scores_pickle():
    cs = examples.antipodal_square(0.5)
    f = pickle.loads(pickle.dumps(M.evaluate))
    assert f(pickle.loads(pickle.dumps(cs)), ("epsilon",)) == M.evaluate(cs, ("epsilon",))
    s = M.epsilon(cs)
    s2 = pickle.loads(pickle.dumps(s))
    assert float(s2) == float(s) == s.value and s2.metric == "epsilon"
    assert "epsilon=" in repr(s) and "scale=" in repr(s)
    b = M.epsilon_bounds(cs, 8)
    assert "width" in repr(b)


# ============================================================== bad input
def test_bad_input_names_the_argument():
    cs3 = sphere_grasp(0)
    with pytest.raises(ValueError, match=r"metrics: unknown .*'nope'.*known: epsilon"):
        M.evaluate(cs3, ["epsilon", "nope"])
    with pytest.raises(ValueError, match=r"cone .*epsilon_bounds"):
        M.epsilon(cs3, cone="exact")
    with pytest.raises(ValueError, match=r"cone .*epsilon_bounds"):
        M.evaluate(cs3, ["epsilon"], cone="exact")
    with pytest.raises(ValueError, match=r"cone .*volume"):
        M.volume(cs3, cone="exact")
    with pytest.raises(ValueError, match="cone"):
        M.epsilon(cs3, cone=2)
    with pytest.raises(ValueError, match=r"task_vertices must be an \(n, 6\)"):
        M.task_resistance(cs3, np.ones((4, 5)))
    with pytest.raises(ValueError, match="task_vertices"):
        M.task_resistance(cs3, np.ones(6))
    with pytest.raises(ValueError, match="task_vertices"):
        M.task_resistance(cs3, [[np.nan] * 6])
    with pytest.raises(ValueError, match="task_vertices"):
        M.task_resistance(cs3, np.zeros((3, 6)))
    with pytest.raises(ValueError, match="task_vertices"):
        M.evaluate(cs3, ["task_resistance"])
    with pytest.raises(ValueError, match="wrench"):
        M.evaluate(cs3, ["min_force_for"])
    with pytest.raises(ValueError, match="wrench"):
        M.min_force_for(cs3, [1.0, 2.0])
    with pytest.raises(ValueError, match="norm"):
        M.epsilon(cs3, norm="l2")
    with pytest.raises(ValueError, match="method"):
        M.task_resistance(cs3, np.eye(6), method="simplex")
    with pytest.raises(ValueError, match="m must"):
        M.epsilon_bounds(cs3, "exact")
    soft = ContactSet(cs3.points, cs3.normals, friction=0.5, model="soft", torsion=0.1)
    with pytest.raises(ValueError, match="contacts"):
        M.epsilon_bounds(soft, 8)
    with pytest.raises(ValueError, match="contacts"):
        M.epsilon("not contacts")
    with pytest.raises(ValueError, match="scale"):
        M.epsilon(cs3, scale=-1.0)
    with pytest.raises(ValueError, match="center"):
        M.margin(cs3, center=[0.0, 1.0])
