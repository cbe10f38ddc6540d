"""Tests of closure.metrics: textbook grasps, invariances, degenerate inputs, evaluate.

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

from closure import ContactSet, examples
from closure import metrics as M

from closure_checks import random_rotation
from metric_checks import (
    closed_sphere_grasps,
    cross_polytope,
    hand_edge_wrenches,
    hand_q,
    hand_reference,
    sphere_grasp,
)

# --------------------------------------------------------------------------- helpers


def square_middles():
    """Four frictionless fingers at the middles of the sides of [-1, 1]² (not closed)."""
    return ContactSet([[1, 0], [0, 1], [-1, 0], [0, -1]], [[-1, 0], [0, -1], [1, 0], [0, 1]])


def offset_square(a=0.5):
    """Four frictionless fingers on [-1, 1]², offset from the middles by a (closed)."""
    return ContactSet([[1, a], [a, 1], [-1, -a], [-a, -1]], [[-1, 0], [0, -1], [1, 0], [0, 1]])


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
