"""Tests of closure.synthesis: existence ("fingers everywhere"), greedy and sparse synthesis.

Every expected value is derived by hand in the comment beside it, never copied
from the code's output. Every grasp a method returns is re-checked here: with
`force_closure` on ``candidates[indices]``, with the certificate check of
tests/closure_checks.py (which rebuilds wrenches from the raw points and
normals), and for irredundancy by removing each finger in turn.

Notation: planar wrenches are (fx, fy, τ) with τ = (p − c) × n (divided by the
torque scale ρ, which never changes a sign or a rank); spatial ones (f, τ).
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.spatial import QhullError

import solvers
from closure import ContactSet, force_closure, shapes
from closure.synthesis import Existence, Synthesis, exists_closure, prune_redundant, synthesize

from closure_checks import assert_closed_certificate, assert_unresisted_certificate
from synthesis_checks import (
    CANDS,
    assert_valid_grasp,
    convex_polygon_vertices,
    has_parallel_edges,
    irredundant,
    random_convex_polygon,
    random_polytope_candidates,
)

PROPS = settings(max_examples=25, deadline=None, derandomize=True,
                 suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])

#: the L-shaped workpiece (CCW): edges 0 bottom y=0, 1 x=2 (y∈[0,1]), 2 y=1 (x∈[1,2]),
#: 3 x=1 (y∈[1,2]), 4 y=2 (x∈[0,1]), 5 x=0
L_SHAPE = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]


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
    # docs/conventions.md: bad input raises a ValueError whose message names the argument.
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


def test_synthesis_counts_say_what_they_count_and_iterations_is_deprecated():
    # greedy: programs solved = support LPs (d_w + 1 = 4 simplex vertices) + closure tests;
    # sparse: rounds of reweighting, and at least that many programs; milp: one MILP
    cands = shapes.polygon([[0, 0], [3, 0], [3, 2], [0, 2]]).sample_boundary(n=60)
    greedy = synthesize(cands, method="greedy")
    assert greedy.solves >= 4 and greedy.rounds == 0 and greedy.nodes is None
    sparse = synthesize(cands, method="sparse")
    assert 1 <= sparse.rounds <= sparse.solves and sparse.nodes is None
    milp = synthesize(cands, method="milp")
    assert milp.solves == 1 and milp.rounds == 0
    with pytest.warns(DeprecationWarning, match="solves, rounds or nodes"):
        assert greedy.iterations == greedy.solves
    with pytest.warns(DeprecationWarning):
        assert sparse.iterations == sparse.rounds


def test_arguments_a_method_would_ignore_are_refused():
    cands = shapes.polygon([[0, 0], [3, 0], [3, 2], [0, 2]]).sample_boundary(n=40)
    with pytest.raises(ValueError, match="n: sampling arguments apply to a shape"):
        exists_closure(cands, n=100)
    with pytest.raises(ValueError, match="friction"):
        exists_closure(cands, friction=0.5)
    with pytest.raises(ValueError, match="time_limit applies to method='milp' only"):
        synthesize(cands, method="greedy", time_limit=5)
    with pytest.raises(ValueError, match="order must list each of the indices"):
        prune_redundant(cands, indices=[0, 1, 2], order=[0, 1])
    assert exists_closure(cands).exists          # the defaults are not "given"


@pytest.mark.parametrize("arg, value", [("margin", "0.01"), ("time_limit", "1")])
def test_strings_for_numbers_are_refused(arg, value):
    cands = shapes.polygon([[0, 0], [3, 0], [3, 2], [0, 2]]).sample_boundary(n=20)
    with pytest.raises(ValueError, match=f"{arg} must be a finite number"):
        synthesize(cands, method="milp", **{arg: value})
