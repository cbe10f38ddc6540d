"""Tests of closure.synthesis: the exact minimum (milp), max_fingers, margin extremes.

Expected values, independent re-checks and notation as in tests/test_synthesis.py.
"""

import numpy as np
import pytest

from closure import ContactSet, concatenate, shapes
from closure.synthesis import synthesize

from closure_checks import cube_seven_closing, generator_wrenches
from synthesis_checks import CANDS, assert_valid_grasp, brute_force_minimum, random_convex_polygon

#: the L-shaped workpiece (CCW): edges 0 bottom y=0, 1 x=2 (y∈[0,1]), 2 y=1 (x∈[1,2]),
#: 3 x=1 (y∈[1,2]), 4 y=2 (x∈[0,1]), 5 x=0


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
