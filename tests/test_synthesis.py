"""Tests of closure.synthesis: existence ("fingers everywhere") and synthesis.

Every expected value is derived by hand in the comment beside it, never copied
from the code's output. Every grasp a method returns is re-checked here: with
`force_closure` on ``candidates[indices]``, with the certificate check of
tests/closure_checks.py (which rebuilds wrenches from the raw points and
normals), and for irredundancy by removing each finger in turn.

Notation: planar wrenches are (fx, fy, τ) with τ = (p − c) × n (divided by the
torque scale ρ, which never changes a sign or a rank); spatial ones (f, τ).
"""

import itertools

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull, QhullError

import solvers
from closure import ContactSet, concatenate, force_closure, shapes
from closure.synthesis import Existence, Synthesis, exists_closure, prune_redundant, synthesize

from closure_checks import (assert_closed_certificate, assert_unresisted_certificate,
                            cube_seven_closing, generator_wrenches)

PROPS = settings(max_examples=25, deadline=None, derandomize=True,
                 suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])

#: the L-shaped workpiece (CCW): edges 0 bottom y=0, 1 x=2 (y∈[0,1]), 2 y=1 (x∈[1,2]),
#: 3 x=1 (y∈[1,2]), 4 y=2 (x∈[0,1]), 5 x=0
L_SHAPE = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]


# =============================================================== helpers (independent)
def has_parallel_edges(vertices, sin_tol=0.05):
    """True when two edges of the polygon are (nearly) parallel: |sin ∠(e_i, e_j)| < sin_tol."""
    v = np.asarray(vertices, dtype=float)
    e = np.roll(v, -1, axis=0) - v
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    cross = np.abs(e[:, None, 0] * e[None, :, 1] - e[:, None, 1] * e[None, :, 0])
    np.fill_diagonal(cross, 1.0)
    return bool(cross.min() < sin_tol)


def convex_polygon_vertices(points):
    """CCW hull vertices of planar points (scipy's ConvexHull orders 2D vertices CCW)."""
    hull = ConvexHull(np.asarray(points, dtype=float))
    return hull.points[hull.vertices]


def random_convex_polygon(rng, m=8, min_edge=0.15):
    """A random convex polygon (hull of m normal points) without parallel or tiny edges."""
    while True:
        v = convex_polygon_vertices(rng.normal(size=(m, 2)))
        e = np.linalg.norm(np.roll(v, -1, axis=0) - v, axis=1)
        if not has_parallel_edges(v) and e.min() > min_edge:
            return shapes.polygon(v)


def random_polytope_candidates(rng, m=12, per_face=3):
    """Frictionless candidates inside the facets of the hull of m random 3D points.

    Each facet (a triangle, scipy's ``equations`` a·x + b ≤ 0 inside with a the
    outward unit normal) gets `per_face` interior points at fixed barycentric
    coordinates; the inward normal is −a.
    """
    P = rng.normal(size=(m, 3))
    hull = ConvexHull(P)
    bary = np.array([[0.6, 0.2, 0.2], [0.2, 0.6, 0.2], [0.2, 0.2, 0.6]])[:per_face]
    points, normals = [], []
    for tri, eq in zip(hull.simplices, hull.equations):
        for b in bary:
            points.append(b @ P[tri])
            normals.append(-eq[:3])
    return ContactSet(points, normals, center=P[hull.vertices].mean(axis=0))


def irredundant(contacts, cone="exact"):
    """True when removing any single contact breaks force closure (checked one by one)."""
    k = len(contacts)
    return all(not force_closure(contacts[[j for j in range(k) if j != i]], cone=cone).closed
               for i in range(k))


def assert_valid_grasp(s, candidates, cone="exact"):
    """The Synthesis is a closing grasp re-checked from scratch."""
    assert isinstance(s, Synthesis)
    assert s.found and s.result.closed
    idx = np.asarray(s.indices)
    assert idx.ndim == 1 and idx.size == len(s) and idx.size > 0
    assert np.unique(idx).size == idx.size                      # no finger twice
    assert idx.min() >= 0 and idx.max() < len(candidates)
    # contacts are candidates[indices], point for point
    assert np.array_equal(s.contacts.points, candidates.points[idx])
    assert np.array_equal(s.contacts.normals, candidates.normals[idx])
    # independent re-check: a fresh force_closure on the chosen candidates ...
    assert force_closure(candidates[idx], cone=cone).closed
    # ... and the returned certificate checked against wrenches rebuilt by hand
    assert_closed_certificate(s.result, s.contacts)


def own_wrenches(contacts, center, scale):
    """(d_w, N) generator wrenches built by hand (closure_checks), exact planar cones."""
    return generator_wrenches(contacts, "exact", center, scale)


def brute_force_minimum(candidates, center, scale):
    """Smallest closing subset size by enumeration, smallest size first.

    Returns (m, bound, subset) where bound is the largest, over the closing subsets
    of size m, of σ_min(W_S)·s*/(1 + s*) — a robustness margin ε for which the
    MILP can use S (see test_milp_equals_brute_force_minimum for the derivation).
    """
    k = len(candidates)
    for m in range(1, k + 1):
        best = None
        for S in itertools.combinations(range(k), m):
            sub = candidates[list(S)]
            r = force_closure(sub)
            if not r.closed:
                continue
            sigma = np.linalg.svd(own_wrenches(sub, center, scale), compute_uv=False)[-1]
            bound = sigma * r.margin / (1.0 + r.margin)
            if best is None or bound > best[0]:
                best = (bound, S)
        if best is not None:
            return m, best[0], best[1]
    return None, 0.0, ()


# =============================================================== theory: no closure grasp
def test_frictionless_disc_has_no_closure_grasp_pure_torque_certificate():
    # Disc of radius r about c = 0: a sample p = r·d has inward normal n = −d, so its
    # wrench is (−d, (r d) × (−d)/ρ) = (−d, 0): every normal passes through the centre.
    # All wrenches lie in the plane τ = 0 (rank 2 < 3): no closure. The samples' forces
    # span both signs of fx and fy, so the only u ≠ 0 with u·w ≥ 0 for all of them is
    # orthogonal to that plane: u = ±(0, 0, 1), a pure torque about the axis.
    disc = shapes.disc(1.5)
    e = exists_closure(disc, n=200)
    assert isinstance(e, Existence)
    assert not e.exists and not bool(e)
    assert e.result.rank == 2
    u = assert_unresisted_certificate(e.result, e.candidates)
    assert np.allclose(u[:2], 0.0, atol=1e-9)
    assert np.isclose(abs(u[2]), 1.0, atol=1e-9)
    assert e.certificate is e.result.certificate


def test_frictionless_sphere_has_no_closure_grasp_pure_torque_certificate():
    # Sphere: p = r d, n = −d, torque p × n = −r d × d = 0: wrenches (−d, 0, 0, 0),
    # rank 3 < 6. Forces in every direction, so any unresisted u has zero force part
    # (u_f·d ≥ 0 for d and −d ⇒ u_f = 0); any torque direction is unresisted: ‖u_τ‖ = 1.
    e = exists_closure(shapes.sphere(0.7), n=200)
    assert not e.exists
    assert e.result.rank == 3
    u = assert_unresisted_certificate(e.result, e.candidates)
    assert np.allclose(u[:3], 0.0, atol=1e-9)
    assert np.isclose(np.linalg.norm(u[3:]), 1.0, atol=1e-9)


def test_frictionless_cylinder_has_no_closure_grasp_torque_about_axis():
    # Cylinder, axis z. Side: p = (r cθ, r sθ, z), n = −(cθ, sθ, 0),
    #   p × n = (z sθ, −z cθ, 0); caps: p = (x, y, ∓h/2), n = (0, 0, ±1), p × n = (±y, ∓x, 0).
    # Every τz is 0: rank ≤ 5 < 6, no closure. The other 5 directions are resisted (the
    # side fixes x, y and tilts, the caps fix z), so the positive span is the whole
    # subspace τz = 0 and the only unresisted u is ±e_τz: a pure torque about the axis.
    e = exists_closure(shapes.cylinder(0.5, 2.0), n=240)
    assert not e.exists
    assert e.result.rank == 5
    u = assert_unresisted_certificate(e.result, e.candidates)
    assert np.allclose(u[:5], 0.0, atol=1e-9)
    assert np.isclose(abs(u[5]), 1.0, atol=1e-9)


def test_disc_with_friction_does_have_a_closure_grasp():
    # Contrast: with μ = 0.3 two antipodal fingers close a disc (the segment between
    # them is along both normals, inside both cones: Nguyen), so existence is True.
    e = exists_closure(shapes.disc(1.0), n=64, friction=0.3)
    assert e.exists
    assert_closed_certificate(e.result, e.candidates)


# =============================================================== theory: closure grasps exist
@pytest.mark.parametrize("seed", range(6))
def test_random_convex_polygons_without_parallel_edges_have_a_closure_grasp(seed):
    # Markenscoff, Ni and Papadimitriou (1990): every planar object other than a disc
    # has a 4-finger frictionless form-closure grasp; for a convex polygon without
    # parallel edges, fingers everywhere therefore close it.
    rng = np.random.default_rng(seed)
    poly = random_convex_polygon(rng)
    assert not has_parallel_edges(poly.vertices)
    cands = poly.sample_boundary(n=12 * poly.n_parts)
    e = exists_closure(cands)
    assert e.exists and e.result.closed
    assert_closed_certificate(e.result, cands)
    # also straight from the shape (default sampling)
    assert exists_closure(poly, n=200).exists


def test_rectangle_has_a_closure_grasp_hand_built_pinwheel():
    # Rectangle [−1, 1] × [−h, h], c = 0; the pinwheel, with a, b > 0:
    #   1 (−1,  a) n=+x: τ = px ny − py nx = −a  → (1, 0, −a)
    #   2 ( 1, −a) n=−x: τ = 0 − (−a)(−1) = −a   → (−1, 0, −a)
    #   3 ( b, −h) n=+y: τ = b                    → (0, 1, b)
    #   4 (−b,  h) n=−y: τ = (−b)(−1) = b         → (0, −1, b)
    # W λ = 0: λ1 = λ2, λ3 = λ4, −2aλ1 + 2bλ3 = 0 ⇒ λ ∝ (b, b, a, a) > 0, rank 3: closed.
    h, a, b = 0.5, 0.3, 0.6
    pin = ContactSet([[-1, a], [1, -a], [b, -h], [-b, h]], [[1, 0], [-1, 0], [0, 1], [0, -1]])
    r = force_closure(pin)
    assert r.closed
    lam = r.certificate.weights
    assert np.allclose(lam / lam.sum(), np.array([b, b, a, a]) / (2 * (a + b)), atol=1e-8)
    # hence fingers everywhere on the rectangle close it too
    rect = shapes.box([2.0, 2 * h])
    assert exists_closure(rect, n=40).exists


def test_restricted_edges_without_a_downward_normal_cannot_close():
    # L-shape edges {0, 1, 3, 5}: inward normals +y, −x, −x, +x, wrenches (0, 1, τ) and
    # (±1, 0, τ). No contact pushes down. Any certificate u must have u_y > 0: if
    # u_y ≤ 0, then u·w = u_y + u_τ τ ≥ 0 on the bottom edge, whose τ = (x − cx) takes
    # both signs (0 < cx < 2), forces u_τ = 0 = u_y; then u = (u_x, 0, 0) and contacts
    # pushing +x and −x force u_x = 0, contradicting u ≠ 0.
    L = shapes.polygon(L_SHAPE)
    cands = L.sample_boundary(n=40, where=[0, 1, 3, 5])
    e = exists_closure(cands)
    assert not e.exists
    u = assert_unresisted_certificate(e.result, cands)
    assert u[1] > 1e-6


def test_ellipse_has_a_closure_grasp_but_disc_does_not():
    # An ellipse with a ≠ b is not a surface of revolution: its normals do not all
    # meet in one point, so fingers everywhere close it (Markenscoff et al.).
    assert exists_closure(shapes.ellipse(1.0, 0.6), n=120).exists
    assert not exists_closure(shapes.disc(1.0), n=120).exists


def test_exists_closure_on_a_point_cloud_uses_every_point_by_default():
    # 50 points on the ellipse x²/4 + y² = 1 with outward normals ∝ (x/4, y) (flipped
    # inward by point_cloud). A point cloud's sample_boundary() with neither n nor
    # spacing returns every point, and exists_closure documents "n = 1000 when neither
    # is given" for shapes, which a 50-point cloud cannot supply; fingers everywhere on
    # a point cloud means all of its points. The ellipse (a ≠ b) has a closure grasp
    # (Markenscoff et al.), so the answer is exists = True on 50 candidates.
    th = np.linspace(0, 2 * np.pi, 50, endpoint=False)
    P = np.c_[2 * np.cos(th), np.sin(th)]
    N = np.c_[np.cos(th) / 4, np.sin(th)]
    cloud = shapes.point_cloud(P, N)
    assert exists_closure(cloud.sample_boundary()).exists       # all 50 points, as a ContactSet
    e = exists_closure(cloud)
    assert e.exists and len(e.candidates) == 50


# =============================================================== greedy
def _planar_cases():
    rng = np.random.default_rng(100)
    cases = [("rectangle", shapes.box([2.0, 1.0]).sample_boundary(n=48)),
             ("L-shape", shapes.polygon(L_SHAPE).sample_boundary(n=60)),
             ("L-shape random", shapes.polygon(L_SHAPE).sample_boundary(n=60, seed=3))]
    for i in range(3):
        cases.append((f"polygon {i}", random_convex_polygon(rng).sample_boundary(n=60)))
    return cases


PLANAR_CASES = _planar_cases()


@pytest.mark.parametrize("name,cands", PLANAR_CASES, ids=[c[0] for c in PLANAR_CASES])
def test_greedy_planar_frictionless_at_most_six_and_irredundant(name, cands):
    # Steinitz: a positive spanning set of R^d with no redundant vector has at most
    # 2d vectors, so the frictionless GRASP loop ends with ≤ 2·3 = 6 fingers; at least
    # d + 1 = 4 (d vectors cannot positively span R^d).
    s = synthesize(cands, method="greedy")
    assert_valid_grasp(s, cands)
    assert 4 <= len(s) <= 6
    assert irredundant(s.contacts)
    assert s.method == "greedy" and s.optimal is False


def _spatial_cases():
    rng = np.random.default_rng(5)
    return [("box", shapes.box([1.0, 2.0, 3.0]).sample_boundary(n=90)),
            ("cube random", shapes.box([2.0, 2.0, 2.0]).sample_boundary(n=90, seed=2)),
            ("polytope", random_polytope_candidates(rng))]


SPATIAL_CASES = _spatial_cases()


@pytest.mark.parametrize("name,cands", SPATIAL_CASES, ids=[c[0] for c in SPATIAL_CASES])
def test_greedy_spatial_frictionless_at_most_twelve_and_irredundant(name, cands):
    # Steinitz in R^6: ≤ 2·6 = 12 fingers, and ≥ 7.
    assert exists_closure(cands).exists
    s = synthesize(cands, method="greedy")
    assert_valid_grasp(s, cands)
    assert 7 <= len(s) <= 12
    assert irredundant(s.contacts)


def test_greedy_with_friction_is_irredundant():
    # With μ = 0.5 on a square two antipodal fingers already close (see the milp test),
    # so greedy must end with 2 or more fingers, none of them redundant.
    cands = shapes.box([2.0, 2.0]).sample_boundary(n=24, friction=0.5)
    s = synthesize(cands, method="greedy")
    assert_valid_grasp(s, cands)
    assert len(s) >= 2
    assert irredundant(s.contacts)


def test_prune_redundant_from_all_candidates_leaves_no_redundant_finger():
    # The plain GRASP loop from all candidates: the same ≤ 6 bound and irredundancy.
    cands = shapes.box([2.0, 1.0]).sample_boundary(n=16)
    keep, tests = prune_redundant(cands)
    assert 4 <= keep.size <= 6
    assert tests >= 1
    assert force_closure(cands[keep]).closed
    assert irredundant(cands[keep])


# =============================================================== sparse
@pytest.mark.parametrize("name,cands", PLANAR_CASES[:4] + SPATIAL_CASES[:1],
                         ids=[c[0] for c in PLANAR_CASES[:4] + SPATIAL_CASES[:1]])
def test_sparse_is_closing_irredundant_and_close_to_greedy(name, cands):
    # The same Steinitz bound 2·d_w holds for any irredundant frictionless grasp; on
    # these easy cases sparse should land near greedy (within 2 fingers).
    d_w = cands.wrench_dim
    s = synthesize(cands, method="sparse")
    g = synthesize(cands, method="greedy")
    assert_valid_grasp(s, cands)
    assert d_w + 1 <= len(s) <= 2 * d_w
    assert irredundant(s.contacts)
    assert abs(len(s) - len(g)) <= 2
    assert s.optimal is False


def test_sparse_with_friction_is_closing_and_irredundant():
    cands = shapes.box([2.0, 2.0]).sample_boundary(n=24, friction=0.5)
    s = synthesize(cands, method="sparse")
    assert_valid_grasp(s, cands)
    assert irredundant(s.contacts)


# =============================================================== milp
@pytest.mark.parametrize("seed", range(4))
def test_milp_four_frictionless_fingers_on_polygons(seed):
    # Lower bound: d_w = 3 vectors cannot positively span R^3 (they span at most a
    # pointed cone), so ≥ 4 fingers; Markenscoff et al.: 4 suffice on every polygon
    # (dense candidates contain such a grasp with a margin far above ε = 1e-2).
    poly = random_convex_polygon(np.random.default_rng(200 + seed))
    cands = poly.sample_boundary(n=40)
    s = synthesize(cands, method="milp")
    assert_valid_grasp(s, cands)
    assert len(s) == 4
    assert s.optimal is True
    assert s.method == "milp"


def test_milp_four_on_rectangle():
    cands = shapes.box([2.0, 1.0]).sample_boundary(n=32)
    s = synthesize(cands, method="milp")
    assert_valid_grasp(s, cands)
    assert len(s) == 4 and s.optimal


def test_milp_seven_frictionless_fingers_on_a_box():
    # Lower bound 7 = d_w + 1 in space (as above). Upper bound: the candidates include
    # the hand-verified seven-finger cube grasp of closure_checks (null vector
    # (1, 1, 1, 1, 1, 1, 2) > 0, rank 6), whose wrenches give the MILP a margin above
    # ε = 1e-2 by the bound σ_min·s/(1 + s) derived in the brute-force test (checked
    # here as a precondition, on wrenches built by hand with the box's c = 0, ρ = √3).
    cube = shapes.box([2.0, 2.0, 2.0])
    seven = cube_seven_closing()
    seven = ContactSet(seven.points, seven.normals, center=cube.centroid, scale=cube.size)
    W7 = generator_wrenches(seven, "exact", cube.centroid, cube.size)
    s7 = 1.0 / 8.0                      # min of (1, 1, 1, 1, 1, 1, 2)/8
    assert np.linalg.svd(W7, compute_uv=False)[-1] * s7 / (1 + s7) > 1e-2
    cands = concatenate([cube.sample_boundary(n=54), seven])
    s = synthesize(cands, method="milp")
    assert_valid_grasp(s, cands)
    assert len(s) == 7
    assert s.optimal


def test_milp_two_fingers_with_friction_on_a_square():
    # μ = 0.5: one planar hard finger yields a 2-dim cone, which cannot positively span
    # R^3, so ≥ 2 fingers; two antipodal fingers at the midpoints of opposite sides
    # close (the segment between them lies along both normals, inside both cones of
    # half-angle atan 0.5 ≈ 26.6°: Nguyen). The candidates (4 per side, symmetric)
    # contain antipodal pairs, so the minimum is 2.
    mu = 0.5
    cands = shapes.box([2.0, 2.0]).sample_boundary(n=16, friction=mu)
    s = synthesize(cands, method="milp")
    assert_valid_grasp(s, cands)
    assert len(s) == 2 and s.optimal
    # Nguyen's two-finger test, by hand: the segment p1→p2 makes an angle < atan μ
    # with n1, and p2→p1 with n2.
    (p1, p2), (n1, n2) = s.contacts.points, s.contacts.normals
    d = (p2 - p1) / np.linalg.norm(p2 - p1)
    assert np.arccos(np.clip(d @ n1, -1, 1)) < np.arctan(mu)
    assert np.arccos(np.clip(-d @ n2, -1, 1)) < np.arctan(mu)


def _brute_cases():
    rng = np.random.default_rng(11)
    cases = []
    for i in range(3):
        poly = random_convex_polygon(rng, m=7)
        n = min(16, 3 * poly.n_parts)
        cases.append((f"polygon {i} frictionless", poly.sample_boundary(n=n), poly))
        cases.append((f"polygon {i} mu=0.3", poly.sample_boundary(n=n, friction=0.3), poly))
    rect = shapes.box([2.0, 1.0])
    cases.append(("rectangle mu=0.2", rect.sample_boundary(n=12, friction=0.2), rect))
    return cases


BRUTE_CASES = _brute_cases()


@pytest.mark.parametrize("name,cands,shape", BRUTE_CASES, ids=[c[0] for c in BRUTE_CASES])
def test_milp_equals_brute_force_minimum(name, cands, shape):
    # Brute force: every subset, smallest size first, force_closure on each; m is the
    # size of the smallest closing subset. milp ≥ m: its answer is re-checked closed,
    # so a smaller answer would be a closing subset brute force missed.
    # milp ≤ m needs the margin: the MILP asks for ε v_k = W λᵏ with 0 ≤ λᵏ ≤ 1 for d+1
    # unit vectors v_k. For a closing subset S with generator wrenches W (full row
    # rank, σ_min) and internal force x (Σx = 1, min x = s*): take λ0 = W⁺v,
    # ‖λ0‖∞ ≤ ‖λ0‖₂ ≤ 1/σ_min, and λ = λ0 + t x with t = ‖λ0‖∞/s* ≥ 0 so λ ≥ 0; then
    # max λ ≤ ‖λ0‖∞ (1 + 1/s*), so ε ≤ σ_min s*/(1 + s*) is achievable with S. We pass
    # 0.9 × the best such bound (W built by hand, with the shape's c and ρ as the
    # library uses), after checking that the bound is comfortably positive.
    assert len(cands) <= 16
    m, bound, _ = brute_force_minimum(cands, shape.centroid, shape.size)
    assert m is not None and bound > 1e-3
    s = synthesize(cands, method="milp", margin=0.9 * bound)
    assert_valid_grasp(s, cands)
    assert len(s) == m
    assert s.optimal


def test_milp_equals_brute_force_six_needed():
    # Three independent antipodal pairs on the square [−1, 1]², each pair along one
    # line of action, wrenches ±a, ±b, ±c (c = 0, ρ = 1 for the hand computation):
    #   a: (−1, 0) n=+x and (1, 0) n=−x                 → ±(1, 0, 0)
    #   b: (0, −1) n=+y and (0, 1) n=−y                 → ±(0, 1, 0)
    #   c: (−1, .5) n=+x and (1, .5) n=−x: τ = −py nx   → ±(1, 0, −.5)
    # a, b, c are linearly independent, so {±a, ±b, ±c} positively spans R^3 and is a
    # minimal positive basis: without −a, say, every combination has a nonnegative
    # a-coordinate. Duplicates moved along their line of action (same wrench: p × n is
    # unchanged by p ↦ p + t n) add nothing. So the minimum is 6 = 2·d_w, and greedy
    # and sparse also end with exactly 6.
    pts = [[-1, 0], [1, 0], [0, -1], [0, 1], [-1, 0.5], [1, 0.5]]
    nrm = [[1, 0], [-1, 0], [0, 1], [0, -1], [1, 0], [-1, 0]]
    pts2 = [np.add(p, 0.3 * np.asarray(n)) for p, n in zip(pts, nrm)]
    cands = ContactSet(pts + pts2, nrm + nrm, center=[0, 0], scale=1.0)
    m, bound, _ = brute_force_minimum(cands, np.zeros(2), 1.0)
    assert m == 6 and bound > 1e-3
    s = synthesize(cands, method="milp", margin=0.9 * bound)
    assert_valid_grasp(s, cands)
    assert len(s) == 6
    for method in ("greedy", "sparse"):
        g = synthesize(cands, method=method)
        assert_valid_grasp(g, cands)
        assert len(g) == 6


def test_milp_with_time_limit_and_explicit_backends():
    cands = shapes.box([2.0, 1.0]).sample_boundary(n=24)
    for backend in ("highs", "scipy"):
        s = synthesize(cands, method="milp", solver=backend, time_limit=30)
        assert_valid_grasp(s, cands)
        assert len(s) == 4 and s.optimal


# =============================================================== fixture planning
def test_fixture_planning_four_locators_on_allowed_edges():
    # L-shape, locators allowed on edges {0, 2, 3, 5} only. CCW, so the inward normal of
    # edge e = v_{i+1} − v_i is (−e_y, e_x)/‖e‖:
    #   0 (0,0)→(2,0): +y;  2 (2,1)→(1,1): −y;  3 (1,1)→(1,2): −x;  5 (0,2)→(0,0): +x.
    # A 4-locator closure exists: bottom (a, 0) +y, foot top (b, 1) −y, inner wall
    # (1, y3) −x, left wall (0, y4) +x; W λ = 0 gives λ1 = λ2 = α, λ3 = λ4 = β and
    # α (a − b) + β (y3 − y4) = 0, solvable with α, β > 0 when a < b and y3 > y4
    # (e.g. a = .5, b = 1.5, y3 = 1.5, y4 = .5). Fewer than 4 cannot close (d_w + 1),
    # so milp gives exactly 4, every one on an allowed edge.
    L = shapes.polygon(L_SHAPE)
    allowed = [0, 2, 3, 5]
    cands, labels = L.sample_boundary(n=48, where=allowed, return_labels=True)
    assert set(labels.tolist()) == set(allowed)
    s = synthesize(cands, method="milp")
    assert_valid_grasp(s, cands)
    assert len(s) == 4 and s.optimal
    assert set(labels[s.indices].tolist()) <= set(allowed)
    # independently: each locator lies on an allowed edge, with that edge's normal
    v = np.asarray(L_SHAPE, dtype=float)
    hand_normals = {0: [0, 1], 2: [0, -1], 3: [-1, 0], 5: [1, 0]}
    for p, n in zip(s.contacts.points, s.contacts.normals):
        on = []
        for e in allowed:
            a, b = v[e], v[(e + 1) % len(v)]
            t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
            if np.linalg.norm(p - (a + t * (b - a))) < 1e-9 and 0 < t < 1:
                on.append(e)
        assert len(on) == 1, (p, on)
        assert np.allclose(n, hand_normals[on[0]])
    # greedy also plans a valid fixture on the same edges, with ≤ 6 locators
    g = synthesize(cands, method="greedy")
    assert_valid_grasp(g, cands)
    assert 4 <= len(g) <= 6 and set(labels[g.indices].tolist()) <= set(allowed)


def test_fixture_planning_on_three_edges_of_an_irregular_quadrilateral():
    # Irregular convex quadrilateral, no parallel edges; locators on edges {0, 1, 2}.
    # Three edges with pairwise non-parallel normals n0, n1, n2 that positively span
    # R² (they surround the polygon: the 3 edges are not all within a half-turn) give
    # force closure with 4 locators (two on one edge make the couple). milp: 4, on
    # the allowed edges. (Verified by existence first: a precondition, not a result.)
    quad = shapes.polygon([[0, 0], [3, 0.4], [2.4, 2.2], [0.3, 1.6]])
    assert not has_parallel_edges(quad.vertices)
    cands, labels = quad.sample_boundary(n=36, where=[0, 1, 2], return_labels=True)
    N = quad.edge_normals[[0, 1, 2]]
    # positive spanning of R² by the three normals: 0 strictly inside their hull,
    # i.e. barycentric weights of 0 all > 0 (solve [N^T; 1 1 1] w = [0; 0; 1])
    w = np.linalg.solve(np.vstack([N.T, np.ones(3)]), [0, 0, 1])
    assert (w > 0).all()
    assert exists_closure(cands).exists
    s = synthesize(cands, method="milp")
    assert_valid_grasp(s, cands)
    assert len(s) == 4
    assert set(labels[s.indices].tolist()) <= {0, 1, 2}


# =============================================================== no grasp
@pytest.mark.parametrize("method", ["greedy", "sparse", "milp"])
def test_synthesize_on_frictionless_disc_returns_no_grasp_with_certificate(method):
    # As in the existence test: no closure on a frictionless disc, unresisted u = ±e_τ.
    cands = shapes.disc(1.0).sample_boundary(n=64)
    s = synthesize(cands, method=method)
    assert isinstance(s, Synthesis)
    assert s.indices.size == 0 and len(s) == 0 and len(s.contacts) == 0
    assert s.found is False
    assert not s.result.closed
    assert s.optimal is False
    u = assert_unresisted_certificate(s.result, cands)
    assert np.allclose(u[:2], 0.0, atol=1e-9) and np.isclose(abs(u[2]), 1.0)


# =============================================================== bad input
CANDS = shapes.box([2.0, 1.0]).sample_boundary(n=16)


@pytest.mark.parametrize("kwargs,match", [
    (dict(method="random"), "method"),
    (dict(method=None), "method"),
    (dict(margin=0.0), "margin"),
    (dict(margin=-1e-3), "margin"),
    (dict(margin=float("nan")), "margin"),
    (dict(margin=float("inf")), "margin"),
    (dict(max_fingers=0), "max_fingers"),
    (dict(max_fingers=-2), "max_fingers"),
    (dict(max_fingers=2.5), "max_fingers"),
    (dict(time_limit=0), "time_limit"),
    (dict(time_limit=-5.0), "time_limit"),
    (dict(cone=2), "cone"),
])
def test_bad_arguments_raise_value_error_naming_them(kwargs, match):
    with pytest.raises(ValueError, match=match):
        synthesize(CANDS, **kwargs)


@pytest.mark.parametrize("kwargs,match", [
    (dict(margin="wide"), "margin"),
    (dict(time_limit="soon"), "time_limit"),
])
def test_non_numeric_arguments_raise_value_error_naming_them(kwargs, match):
    # DESIGN.md: bad input raises a ValueError whose message names the argument.
    with pytest.raises(ValueError, match=match):
        synthesize(CANDS, **kwargs)


@pytest.mark.parametrize("bad", [shapes.box([2.0, 1.0]), np.zeros((4, 2)), None,
                                 [[0, 0], [1, 0]]])
def test_non_contactset_candidates_raise(bad):
    with pytest.raises(ValueError, match="candidates"):
        synthesize(bad)


def test_exists_closure_rejects_non_shapes():
    with pytest.raises(ValueError, match="shape_or_candidates"):
        exists_closure(np.zeros((4, 2)))


@pytest.mark.parametrize("method", ["greedy", "milp"])
def test_unknown_solver_raises_solver_error(method):
    with pytest.raises(solvers.SolverError, match="no-such-solver"):
        synthesize(CANDS, method=method, solver="no-such-solver")


def test_milp_on_a_backend_without_milp_names_the_ones_that_can():
    with pytest.raises(solvers.SolverError, match="MILP"):
        synthesize(CANDS, method="milp", solver="clarabel")


# =============================================================== max_fingers
def test_milp_max_fingers_at_the_minimum_is_met():
    # The rectangle's minimum is 4 (see above): max_fingers = 4 or 5 leaves it feasible.
    for cap in (4, 5):
        s = synthesize(CANDS, method="milp", max_fingers=cap)
        assert_valid_grasp(s, CANDS)
        assert len(s) == 4


def test_milp_max_fingers_below_the_minimum_returns_no_grasp():
    # The docstring: milp with max_fingers is "infeasible beyond" the cap, and a
    # Synthesis has "empty indices when no closure grasp exists". With max_fingers = 3
    # on a frictionless rectangle (minimum 4 = d_w + 1) no grasp meets the cap, so the
    # answer must be: no fingers, found False, not optimal.
    s = synthesize(CANDS, method="milp", max_fingers=3)
    assert s.indices.size == 0 and len(s.contacts) == 0
    assert s.optimal is False
    assert s.found is False      # a grasp with 0 fingers was not "found"


# =============================================================== property
@st.composite
def convex_polygons(draw):
    pts = draw(st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=3, max_size=8))
    try:
        v = convex_polygon_vertices(np.array(pts))
    except (QhullError, ValueError):
        assume(False)
    e = np.linalg.norm(np.roll(v, -1, axis=0) - v, axis=1)
    assume(e.min() > 0.1)
    assume(not has_parallel_edges(v))
    poly = shapes.polygon(v)
    assume(poly.area > 0.05)
    return poly


@PROPS
@given(poly=convex_polygons(), mu=st.sampled_from([0.0, 0.0, 0.4]))
def test_property_greedy_closed_and_irredundant_on_random_convex_polygons(poly, mu):
    # Fingers everywhere close every such polygon (frictionless, hence also with
    # friction); greedy then returns a closing grasp with no redundant finger, and,
    # frictionless, at most 6 (Steinitz).
    cands = poly.sample_boundary(n=8 * poly.n_parts, friction=mu)
    s = synthesize(cands, method="greedy")
    assert_valid_grasp(s, cands)
    assert irredundant(s.contacts)
    if mu == 0:
        assert 4 <= len(s) <= 6


# =============================================================== milp margin extremes
def test_milp_margin_too_large_for_any_grasp_returns_no_grasp():
    # Rectangle, 16 candidates, c = centroid, ρ = size (the largest ‖p − c‖): each
    # wrench w = (n, (p − c) × n / ρ) has ‖w‖ ≤ √(1 + 1) = √2, so with weights ≤ 1,
    # ‖W λ‖ ≤ 16·√2 ≈ 22.6 < 100 = ‖ε v_k‖: the MILP is infeasible for ε = 100 and no
    # grasp meets the requested robustness. Expected as for max_fingers: no fingers,
    # found False.
    s = synthesize(CANDS, method="milp", margin=100.0)
    assert s.indices.size == 0
    assert s.found is False


def test_milp_tiny_margin_either_refused_or_answered_correctly():
    # ε = 1e-6 is a valid "finite number > 0" by the docstring. The rectangle's 4-finger
    # grasps exist (see the pinwheel), so a correct answer is 4 closing fingers; a
    # ValueError naming margin (a documented lower limit) would also be acceptable.
    # Never a RuntimeError "this is a bug".
    try:
        s = synthesize(CANDS, method="milp", margin=1e-6)
    except ValueError as exc:
        assert "margin" in str(exc)
    else:
        assert_valid_grasp(s, CANDS)
        assert len(s) == 4
