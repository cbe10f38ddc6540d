"""Tests of closure.analysis: force closure, form closure, equilibrium, fast path.

Every expected value is derived by hand in the comment beside it. Every
answer's certificate is re-checked here, independently of the library
(tests/closure_checks.py rebuilds wrenches and cones from DESIGN.md).
"""

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

import solvers
from closure import (CertificateError, ClosureResult, ContactSet, EquilibriumResult, equilibrium,
                     examples, force_closure, form_closure)
from closure import analysis
from closure.cones import cone_basis
from closure.programs import margin_program
from solvers import ProgramClass, SolverError

from closure_checks import (assert_closed_certificate, assert_unresisted_certificate, cross2,
                            cube_seven_closing, cube_seven_misplaced, generator_wrenches,
                            random_grasp, random_rotation)

PROPS = settings(max_examples=30, deadline=None, derandomize=True,
                 suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])


def antipodal(mu, center=(0.0, 0.0), half=1.0):
    """Fingers at the middles of the left and right sides of a square of side 2·half."""
    c = np.asarray(center, dtype=float)
    return ContactSet([c + [-half, 0.0], c + [half, 0.0]], [[1.0, 0.0], [-1.0, 0.0]],
                      friction=mu)


# =============================================================== textbook cases
# ---------------------------------------------------- antipodal fingers, square
@pytest.mark.parametrize("mu", [0.05, 0.5, 1.0, 3.0])
@pytest.mark.parametrize("where", ["example", "shifted"])
def test_antipodal_square_closes_with_friction(mu, where):
    # Edges (c = 0): e1 = (1, μ, −μ), e2 = (1, −μ, μ) at (−1, 0); e3 = (−1, −μ, −μ),
    # e4 = (−1, μ, μ) at (1, 0) (t = n rotated +90°). W λ = 0:
    #   fx: λ1 + λ2 = λ3 + λ4; fy: μ(λ1 − λ2 − λ3 + λ4) = 0; τ: μ(−λ1 + λ2 − λ3 + λ4) = 0
    # ⇒ λ3 = λ4, λ1 = λ2 ⇒ all equal. Unit normal total: each λ = 1/4, the only
    # feasible point, so the margin is 1/4 for every μ > 0; the internal force is the
    # squeeze f1 = (1/2, 0), f2 = (−1/2, 0). Position and size do not matter.
    cs = examples.antipodal_square(mu) if where == "example" else antipodal(mu, (3.0, -2.0), 2.5)
    res = force_closure(cs)
    assert res.closed and bool(res)
    assert np.isclose(res.margin, 0.25, atol=1e-9)
    assert res.rank == 3 and res.wrench_dim == 3
    assert np.allclose(res.forces, [[0.5, 0.0], [-0.5, 0.0]], atol=1e-9)
    assert_closed_certificate(res, cs)


@pytest.mark.parametrize("where", ["example", "shifted"])
def test_antipodal_square_without_friction_is_not_closed(where):
    # μ = 0: both wrenches (±1, 0, 0) lie on the fx axis: rank 1 < 3. Any u with
    # u_x = 0 (a sideways push, a torque) is unresisted.
    cs = examples.antipodal_square(0.0) if where == "example" else antipodal(0.0, (3.0, -2.0), 2.5)
    res = force_closure(cs)
    assert not res.closed and not bool(res)
    assert res.rank == 1
    u = assert_unresisted_certificate(res, cs)
    assert abs(u[0]) < 1e-9
    assert res.forces is None


# ------------------------------------------------------- three frictionless, plane
def test_three_frictionless_fingers_never_close():
    # Positively spanning R³ needs at least d_w + 1 = 4 vectors: three normals never do.
    cs = examples.triangle_three()
    res = force_closure(cs)
    assert not res.closed
    assert_unresisted_certificate(res, cs)
    for seed in range(25):
        rng = np.random.default_rng(seed)
        P, N = random_grasp(rng, 2, 3, spread=0.5)
        cs = ContactSet(P, N)
        res = force_closure(cs)
        assert not res.closed
        assert_unresisted_certificate(res, cs)


# ------------------------------------------------------- four on a rectangle
def test_rectangle_four_example_closes():
    # Torques about 0 (px ny − py nx): (−2, .5)+x: −.5; (2, −.5)−x: −.5;
    # (.5, −1)+y: .5; (−.5, 1)−y: .5. W λ = 0: λ1 = λ2, λ3 = λ4, λ1 = λ3 ⇒ all 1/4.
    cs = examples.rectangle_four(True)
    res = force_closure(cs)
    assert res.closed and np.isclose(res.margin, 0.25, atol=1e-9)
    assert np.allclose(res.forces, cs.normals / 4)
    assert_closed_certificate(res, cs)


def test_rectangle_four_built_here_closes_with_derived_margin():
    # Rectangle [0, 4] × [0, 2], centre (2, 1). Torques r × n about the centre:
    #   left  (0, 1.5)  n=+x: r=(−2, .5),   τ = −.5
    #   right (4, .25)  n=−x: r=(2, −.75),  τ = −(−.75)(−1) = −.75
    #   bottom (2.5, 0) n=+y: r=(.5, −1),   τ = .5
    #   top   (1.5, 2)  n=−y: r=(−.5, 1),   τ = (−.5)(−1) = .5
    # W λ = 0: λL = λR = a, λB = λT = b, −.5a − .75a + .5b + .5b = 0 ⇒ b = 1.25a;
    # 2a + 2b = 1 ⇒ a = 2/9, b = 5/18: margin min = 2/9.
    cs = ContactSet([[0, 1.5], [4, 0.25], [2.5, 0], [1.5, 2]], [[1, 0], [-1, 0], [0, 1], [0, -1]])
    res = force_closure(cs)
    assert res.closed and np.isclose(res.margin, 2 / 9, atol=1e-9)
    a, b = 2 / 9, 5 / 18
    assert np.allclose(res.forces, [[a, 0], [-a, 0], [0, b], [0, -b]], atol=1e-9)
    assert_closed_certificate(res, cs)


@pytest.mark.parametrize("make", [lambda: examples.rectangle_four(False),
                                  lambda: ContactSet([[0, 1.5], [4, 1.5], [1, 0], [1, 2]],
                                                     [[1, 0], [-1, 0], [0, 1], [0, -1]])])
def test_rectangle_four_misplaced_is_not_closed(make):
    # All four normal lines pass through one point ((.5, .5) for the example,
    # (1, 1.5) here): opposite pushers are collinear, W has rank 2 and a torque
    # about that point cannot be resisted.
    cs = make()
    res = force_closure(cs)
    assert not res.closed and res.rank == 2
    assert_unresisted_certificate(res, cs)


# -------------------------------------------------------------------- disc
@pytest.mark.parametrize("count", range(1, 13))
def test_frictionless_disc_never_closes(count):
    # Every normal passes through the centre: no torque about it, rank ≤ 2.
    cs = examples.disc(count, radius=1.5)
    res = force_closure(cs)
    assert not res.closed and res.rank <= 2
    assert_unresisted_certificate(res, cs)


@pytest.mark.parametrize("seed", range(8))
def test_frictionless_disc_certificate_is_pure_torque(seed):
    # With c = the disc's centre every contact wrench is (n_i, 0): for ≥ 2
    # non-parallel normals the only unresisted direction is u = ±(0, 0, 1).
    rng = np.random.default_rng(seed)
    k = int(rng.integers(3, 10))
    th = rng.uniform(0, 2 * np.pi, k)
    P = 2.0 * np.stack([np.cos(th), np.sin(th)], axis=1) + [1.0, -1.0]
    cs = ContactSet(P, -(P - [1.0, -1.0]))
    res = force_closure(cs, center=[1.0, -1.0])
    assert not res.closed and res.rank == 2
    u = assert_unresisted_certificate(res, cs)
    assert np.allclose(np.abs(u), [0, 0, 1], atol=1e-9)


def test_evenly_spaced_disc_certificate_is_pure_torque_by_default():
    # Evenly spaced: the mean of the points is the centre, so the default c is too.
    for count in range(3, 13):
        cs = examples.disc(count)
        u = assert_unresisted_certificate(force_closure(cs), cs)
        assert np.allclose(np.abs(u), [0, 0, 1], atol=1e-9)


# -------------------------------------------------------------------- cube
def test_seven_frictionless_contacts_built_here_close_the_cube():
    # Null space (derived in closure_checks.cube_seven_closing): (1,1,1,1,1,1,2) only;
    # normalised by its sum 8: λ = (1,1,1,1,1,1,2)/8, margin 1/8.
    cs = cube_seven_closing()
    res = force_closure(cs)
    assert res.closed and res.rank == 6
    assert np.isclose(res.margin, 1 / 8, atol=1e-9)
    lam = np.array([1, 1, 1, 1, 1, 1, 2]) / 8
    assert np.allclose(res.forces, cs.normals * lam[:, None], atol=1e-9)
    assert_closed_certificate(res, cs)


def test_cube_seven_example_closes():
    # closure.examples.cube_seven (c = 0; p × e_x = (0, pz, −py), p × e_y = (−pz, 0, px),
    # p × e_z = (py, −px, 0)):
    #   1 (−1, 0, −.5)   +x  w = ( 1, 0, 0,   0, −.5,   0)
    #   2 (1, −.5, −.5)  −x  w = (−1, 0, 0,   0,  .5, −.5)
    #   3 (.5, −1, −.5)  +y  w = ( 0, 1, 0,  .5,   0,  .5)
    #   4 (0, 1, 0)      −y  w = ( 0,−1, 0,   0,   0,   0)
    #   5 (−.5, −.5, −1) +z  w = ( 0, 0, 1, −.5,  .5,   0)
    #   6 (.5, 0, −1)    +z  w = ( 0, 0, 1,   0, −.5,   0)
    #   7 (0, 0, 1)      −z  w = ( 0, 0,−1,   0,   0,   0)
    # W λ = 0: λ1 = λ2, λ3 = λ4, λ5 + λ6 = λ7; τx: λ3 = λ5; τy: −λ1 + λ2 + λ5 − λ6 = 0
    # ⇒ λ5 = λ6; τz: λ2 = λ3. Null space (1, 1, 1, 1, 1, 1, 2) alone: closed, margin 1/8,
    # forces nᵢ/8 except the top contact's n₇/4.
    cs = examples.cube_seven()
    res = force_closure(cs)
    assert res.closed and res.rank == 6
    assert np.isclose(res.margin, 1 / 8, atol=1e-9)
    lam = np.array([1, 1, 1, 1, 1, 1, 2]) / 8
    assert np.allclose(res.forces, cs.normals * lam[:, None], atol=1e-9)
    assert_closed_certificate(res, cs)


def test_seven_misplaced_contacts_do_not_close_the_cube():
    # Null vector (0,0,0,0,1,1,2) (closure_checks.cube_seven_misplaced): margin 0 exactly.
    cs = cube_seven_misplaced()
    res = force_closure(cs)
    assert not res.closed and res.rank == 6
    assert abs(res.margin) < 1e-9
    assert_unresisted_certificate(res, cs)


def test_six_face_centres_cannot_close_the_cube():
    # Six generators never positively span R⁶; at the face centres every normal
    # passes through the centre: rank 3, every torque direction is unresisted.
    cs = examples.cube_six()
    res = force_closure(cs)
    assert not res.closed and res.rank == 3
    u = assert_unresisted_certificate(res, cs)
    assert np.allclose(u[:3], 0.0, atol=1e-9)


def test_six_random_frictionless_contacts_never_close():
    for seed in range(20):
        rng = np.random.default_rng(seed)
        P, N = random_grasp(rng, 3, 6, spread=0.6)
        cs = ContactSet(P, N)
        res = force_closure(cs)
        assert not res.closed
        assert_unresisted_certificate(res, cs)


# -------------------------------------------------------------------- sphere
def sphere_three_here(mu, radius=2.0, offset=(0.5, -1.0, 3.0)):
    th = 2 * np.pi * np.arange(3) / 3
    d = np.stack([np.cos(th), np.sin(th), np.zeros(3)], axis=1)
    return ContactSet(radius * d + offset, -d, friction=mu)


@pytest.mark.parametrize("make", [lambda: examples.sphere_three(0.5),
                                  lambda: sphere_three_here(0.3)])
def test_sphere_three_hard_contacts_exact(make):
    # SOCP: Σ cᵢ = 1 and s ≤ cᵢ − ‖tᵢ‖/μ ≤ cᵢ give s ≤ 1/3; the squeeze cᵢ = 1/3,
    # tᵢ = 0 balances (Σ nᵢ = 0, every nᵢ through the centre): margin 1/3, forces nᵢ/3
    # (unique: s = 1/3 forces cᵢ = 1/3 and tᵢ = 0).
    cs = make()
    res = force_closure(cs, cone="exact")
    assert res.closed and res.rank == 6
    assert np.isclose(res.margin, 1 / 3, atol=1e-6)
    assert np.allclose(res.forces, cs.normals / 3, atol=1e-5)
    assert_closed_certificate(res, cs)


@pytest.mark.parametrize("m", [3, 4, 8])
def test_sphere_three_hard_contacts_polyhedral(m):
    # LP: 3m edge weights λ ≥ s with Σλ = 1 give s ≤ 1/(3m); all λ = 1/(3m) gives
    # each contact nᵢ/3 (the ring of θ_j = 2πj/m sums to 0): balanced, margin 1/(3m).
    cs = examples.sphere_three(0.5)
    res = force_closure(cs, cone=m)
    assert res.closed and np.isclose(res.margin, 1 / (3 * m), atol=1e-7)
    assert np.allclose(res.forces, cs.normals / 3, atol=1e-6)
    assert_closed_certificate(res, cs)


def test_sphere_three_without_friction_is_not_closed():
    cs = sphere_three_here(0.0)
    res = force_closure(cs)
    assert not res.closed
    assert_unresisted_certificate(res, cs)


# -------------------------------------------------------------------- soft box
def test_two_hard_contacts_cannot_close_a_box():
    # Forces at (±1, 0, 0) all cut the x axis: torque x-row of W is zero, rank 5,
    # u = ±(0, 0, 0, 1, 0, 0) (torque about the axis joining them) is unresisted.
    for cone in ("exact", 8):
        cs = examples.box_two("hard")
        res = force_closure(cs, cone=cone)
        assert not res.closed and res.rank == 5
        u = assert_unresisted_certificate(res, cs)
        assert np.allclose(np.abs(u), [0, 0, 0, 1, 0, 0], atol=1e-9)


def test_two_soft_contacts_close_a_box():
    # Soft, exact: (cᵢ − s, aᵢ, bᵢ, dᵢ) ∈ SOC(4), Σ cᵢ = 1 ⇒ s ≤ 1/2, attained by the
    # pure squeeze cᵢ = 1/2 (no tangential force, no torsion): margin 1/2.
    cs = examples.box_two("soft", friction=0.5, torsion=0.1)
    res = force_closure(cs)
    assert res.closed and res.rank == 6
    assert np.isclose(res.margin, 0.5, atol=1e-6)
    assert np.allclose(res.forces, [[0.5, 0, 0], [-0.5, 0, 0]], atol=1e-5)
    assert np.allclose(res.torsion, 0.0, atol=1e-6)
    assert_closed_certificate(res, cs)


def test_two_soft_contacts_close_a_box_polyhedral():
    # Soft, 4 edges: 2·4 generators (edge_j, ±γ) per contact, 16 weights λ ≥ s, Σλ = 1
    # ⇒ s ≤ 1/16; all equal gives each contact n/2 and zero torsion: margin 1/16.
    cs = ContactSet([[0, 0, -3.0], [0, 0, 3.0]], [[0, 0, 1.0], [0, 0, -1.0]], 0.4, "soft",
                    torsion=0.2)
    res = force_closure(cs, cone=4)
    assert res.closed and np.isclose(res.margin, 1 / 16, atol=1e-7)
    assert_closed_certificate(res, cs)


# ======================================================== results and conventions
def test_result_fields_and_repr():
    res = force_closure(examples.sphere_three(0.5))
    assert isinstance(res, ClosureResult)
    assert res.cone == "exact" and res.tol == 1e-7 and res.wrench_dim == 6
    assert np.allclose(res.center, 0.0) and np.isclose(res.scale, 1.0)
    assert isinstance(res.solution, solvers.Solution) and res.backend == res.solution.backend
    assert res.forces.shape == (3, 3) and res.torsion.shape == (3,)
    text = repr(res)
    assert "closed=True" in text and len(text) < 200
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.closed = False


def test_nullspace_and_rank_paths_name_their_backend():
    assert force_closure(examples.rectangle_four(True)).backend == "nullspace"
    res = force_closure(examples.disc(5))
    assert res.backend == "rank" and np.isnan(res.margin)


def test_center_and_scale_are_reported_and_change_nothing():
    cs = examples.sphere_three(0.5)
    res = force_closure(cs, center=[0.0, 0.0, 5.0], scale=7.0)
    assert np.allclose(res.center, [0, 0, 5]) and res.scale == 7.0
    assert res.closed and np.isclose(res.margin, 1 / 3, atol=1e-6)
    assert_closed_certificate(res, cs)


def test_form_closure_ignores_friction():
    # The antipodal pair closes with friction but not in form closure (rank 1);
    # the closing rectangle is in form closure whatever its friction.
    assert force_closure(examples.antipodal_square(0.5)).closed
    res = form_closure(examples.antipodal_square(0.5))
    assert not res.closed
    cs = examples.rectangle_four(True).with_friction(0.8)
    res = form_closure(cs)
    assert res.closed and np.isclose(res.margin, 0.25, atol=1e-9)
    assert_closed_certificate(res, cs.frictionless())
    assert form_closure(cube_seven_closing().with_friction(0.3)).closed
    assert not form_closure(examples.sphere_three(0.9)).closed


def test_tol_decides_the_threshold():
    # margin 2/9 ≈ 0.222 (derived above): closed at tol 0.2
    cs = ContactSet([[0, 1.5], [4, 0.25], [2.5, 0], [1.5, 2]], [[1, 0], [-1, 0], [0, 1], [0, -1]])
    assert force_closure(cs, tol=0.2).closed


def test_margin_between_zero_and_tol_is_not_closed_and_does_not_raise():
    # force_closure's contract: closed ⇔ s* > tol (and full rank). The antipodal
    # square has s* = 1/4 (derived above), the 3-finger sphere s* = 1/3 (exact) and
    # 1/24 (8 edges); with a larger tol the answer must be closed=False with that
    # margin, not a CertificateError (the solvers answered correctly).
    cases = [(antipodal(0.5), "exact", 0.3, 0.25),
             (examples.sphere_three(0.5), "exact", 0.5, 1 / 3),
             (examples.sphere_three(0.5), 8, 0.05, 1 / 24)]
    for cs, cone, tol, margin in cases:
        res = force_closure(cs, cone=cone, tol=tol)
        assert not res.closed
        assert np.isclose(res.margin, margin, atol=1e-6)


# ------------------------------------------------------------ retry on bad answers
def _bad_answer(n, backend):
    # claims margin 1 with no internal force at all: the check must refuse it
    x = np.zeros(n)
    x[-1] = 1.0
    return solvers.Solution(solvers.Status.OPTIMAL, x, None, -1.0, backend)


def _corrupting(real_solve, bad):
    def fake(program, backend=None, **options):
        sol = real_solve(program, backend, **options)
        return _bad_answer(program.n, sol.backend) if sol.backend in bad else sol
    return fake


def _corrupting_pool(monkeypatch, bad):
    """Make the pooled (reused-solver) path of force_closure answer badly too."""
    real = analysis._pooled_margin

    def fake(W, basis, name, options):
        sol = real(W, basis, name, options)
        return _bad_answer(W.shape[1] + 1, sol.backend) if sol and sol.backend in bad else sol
    monkeypatch.setattr(analysis, "_pooled_margin", fake)


def test_bad_solver_answer_is_retried_with_another_backend(monkeypatch):
    monkeypatch.setattr(solvers, "solve", _corrupting(solvers.solve, {"clarabel"}))
    _corrupting_pool(monkeypatch, {"clarabel"})
    cs = examples.sphere_three(0.5)
    res = force_closure(cs, solver="clarabel")
    assert res.backend != "clarabel"
    assert res.closed and np.isclose(res.margin, 1 / 3, atol=1e-3)
    assert_closed_certificate(res, cs)


def test_bad_solver_answers_everywhere_raise(monkeypatch):
    real = solvers.solve
    monkeypatch.setattr(solvers, "solve",
                        lambda p, b=None, **o: _corrupting(real, {real(p, b, **o).backend})(p, b, **o))
    _corrupting_pool(monkeypatch, {"clarabel"})
    with pytest.raises(CertificateError, match="certificate"):
        force_closure(examples.sphere_three(0.5), solver="clarabel")


# ==================================================================== equilibrium
def assert_balances(res, cs, w, center, atol=1e-6):
    """Σ fᵢ + w_f = 0 and Σ (pᵢ − c) × fᵢ + w_τ = 0 in physical units, forces in cones."""
    assert res.feasible and isinstance(res, EquilibriumResult)
    F = res.forces
    d = cs.dim
    assert np.allclose(F.sum(axis=0) + w[:d], 0.0, atol=atol)
    r = cs.points - np.asarray(center)
    if d == 2:
        tau = cross2(r, F).sum()
    else:
        tau = np.cross(r, F).sum(axis=0) + (res.torsion[:, None] * cs.normals).sum(axis=0)
    assert np.allclose(tau + w[d:], 0.0, atol=atol)
    cn = np.einsum("ij,ij->i", F, cs.normals)
    tang = np.linalg.norm(F - cn[:, None] * cs.normals, axis=1)
    assert (cn >= -atol).all()
    assert (tang <= cs.friction * cn + atol).all()
    assert res.residual < 1e-6


@pytest.mark.parametrize("objective", ["feasible", "max_normal", "sum_squares"])
def test_planar_two_fingers_hold_a_square_under_gravity(objective):
    # Square with centre of mass at 0, weight mg = 2: w = (0, −2, 0) about c = 0.
    # Σf = (0, 2); torques −f1y + f2y = 0 ⇒ each finger carries half the weight,
    # f1y = f2y = 1; fx: f1x = −f2x = N (squeeze). Friction: 1 ≤ μN ⇒ N ≥ 1/μ = 2.
    # max_normal: min N = 2. sum_squares: 2N² + 2·1² is smallest at the same N = 2.
    cs = antipodal(0.5)
    w = np.array([0.0, -2.0, 0.0])
    res = equilibrium(cs, w, objective=objective, center=[0.0, 0.0])
    assert_balances(res, cs, w, [0.0, 0.0])
    assert np.allclose(res.forces[:, 1], 1.0, atol=1e-6)
    assert np.isclose(res.forces[0, 0], -res.forces[1, 0], atol=1e-6)
    assert res.forces[0, 0] >= 2.0 - 1e-6
    if objective != "feasible":
        assert np.allclose(res.forces, [[2.0, 1.0], [-2.0, 1.0]], atol=1e-5)
        assert np.isclose(res.max_normal, 2.0, atol=1e-5)
    assert res.objective == objective


def test_bar_on_three_supports_max_normal_vs_sum_squares():
    # Bar on frictionless supports at x = −1, 0, 1 pushing up, centre of mass at
    # x = 0.5, weight 1: w = (0, −1, 0) about c = (0.5, 0).
    # c1 + c2 + c3 = 1 and torques −1.5c1 − .5c2 + .5c3 = 0. With c1 = a:
    # c3 = .5 + a, c2 = .5 − 2a, 0 ≤ a ≤ 1/4.
    # max_normal: max(a, .5 − 2a, .5 + a) = .5 + a, least at a = 0: (0, .5, .5), 0.5.
    # sum_squares: a² + (.5 − 2a)² + (.5 + a)², derivative 12a − 1 = 0 ⇒ a = 1/12:
    # (1/12, 1/3, 7/12), Σ c² = (1 + 16 + 49)/144 = 11/24.
    cs = ContactSet([[-1.0, 0.0], [0.0, 0.0], [1.0, 0.0]], [[0.0, 1.0]] * 3)
    w = np.array([0.0, -1.0, 0.0])
    c = [0.5, 0.0]
    res = equilibrium(cs, w, objective="max_normal", center=c)
    assert_balances(res, cs, w, c)
    assert np.allclose(res.forces[:, 1], [0.0, 0.5, 0.5], atol=1e-6)
    assert np.isclose(res.max_normal, 0.5, atol=1e-6)
    res = equilibrium(cs, w, objective="sum_squares", center=c)
    assert_balances(res, cs, w, c)
    assert np.allclose(res.forces[:, 1], [1 / 12, 1 / 3, 7 / 12], atol=1e-5)
    assert np.isclose((res.forces ** 2).sum(), 11 / 24, atol=1e-5)
    assert np.isclose(res.max_normal, 7 / 12, atol=1e-5)


@pytest.mark.parametrize("cone, expected_n", [("exact", 2.0), (8, 2.0), (4, 2.0), (3, 4.0)])
@pytest.mark.parametrize("objective", ["max_normal", "sum_squares"])
def test_spatial_two_fingers_hold_a_cube_under_gravity(cone, expected_n, objective):
    # Cube, fingers at (∓1, 0, 0) pushing ±x, μ = 0.5, weight 2 at c = 0:
    # w = (0, 0, −2, 0, 0, 0). Σf = (0, 0, 2); torques (−1,0,0)×f1 + (1,0,0)×f2 =
    # (0, f1z − f2z, f2y − f1y) = 0 and f1y + f2y = 0 ⇒ f1y = f2y = 0, f1z = f2z = 1
    # (half the weight each), f1x = −f2x = N. Exact cone: 1 ≤ μN ⇒ N* = 2.
    # Polyhedral: the tangent frame (ContactSet.tangent_frame: u = n × e_y here)
    # gives u = +z for n = +x and u = −z for n = −x, so the edge θ = 0 of contact 1
    # points along +z (full μN available): N ≥ 2. For contact 2, +z is the edge θ = π
    # when m is even (N ≥ 2), but for m = 3 +z points at the middle of the side between
    # θ = 2π/3 and 4π/3, at distance μN·cos(π/3) = μN/2: 1 ≤ N/4 ⇒ N* = 4.
    # sum_squares: Σ‖f‖² = 2(N² + 1), smallest at the smallest feasible N: same forces.
    cs = ContactSet([[-1.0, 0, 0], [1.0, 0, 0]], [[1.0, 0, 0], [-1.0, 0, 0]], friction=0.5)
    w = np.array([0.0, 0.0, -2.0, 0.0, 0.0, 0.0])
    res = equilibrium(cs, w, cone=cone, objective=objective, center=np.zeros(3))
    assert_balances(res, cs, w, np.zeros(3), atol=1e-5)
    want = [[expected_n, 0.0, 1.0], [-expected_n, 0.0, 1.0]]
    assert np.allclose(res.forces, want, atol=1e-4)
    if objective == "max_normal":
        assert np.isclose(res.max_normal, expected_n, atol=1e-5)


def test_equilibrium_feasible_objective_just_balances():
    cs = ContactSet([[-1.0, 0, 0], [1.0, 0, 0]], [[1.0, 0, 0], [-1.0, 0, 0]], friction=0.5)
    w = np.array([0.0, 0.0, -2.0, 0.0, 0.0, 0.0])
    res = equilibrium(cs, w, center=np.zeros(3))
    assert_balances(res, cs, w, np.zeros(3), atol=1e-5)
    assert res.max_normal >= 2.0 - 1e-5  # no cheaper squeeze exists (derived above)


def test_equilibrium_with_torque_load_and_soft_fingers():
    # Soft box (contacts at (∓1, 0, 0), n = ±x, μ = 0.5, γ = 0.1) under a pure torque
    # 0.05 about x. Points on the x axis give no x-torque, so torsion must carry it:
    # τ1 (n1·x = 1) + τ2 (n2·x = −1) + 0.05 = 0 ⇒ τ1 − τ2 = −0.05. Force and y/z
    # torque balance ((0, f1z, −f1y) + (0, −f2z, f2y) = 0, f1 + f2 = 0) leave only the
    # squeeze c1 = c2 = c with no tangential force, so |τᵢ| ≤ γ c = 0.1 c and
    # |τ1| + |τ2| ≥ 0.05 ⇒ 0.2 c ≥ 0.05 ⇒ min max normal force c* = 0.25.
    cs = examples.box_two("soft", friction=0.5, torsion=0.1)
    w = np.array([0, 0, 0, 0.05, 0, 0])
    res = equilibrium(cs, w, objective="max_normal", center=np.zeros(3))
    assert res.feasible
    F, T = res.forces, res.torsion
    assert np.allclose(F.sum(axis=0), 0.0, atol=1e-6)
    assert np.allclose(np.cross(cs.points, F).sum(axis=0) + (T[:, None] * cs.normals).sum(axis=0)
                       + w[3:], 0.0, atol=1e-6)
    assert np.isclose(res.max_normal, 0.25, atol=1e-5)


def _assert_infeasible(res, cs, w):
    """feasible=False with a certificate u: uᵀw > 0 for the load w as passed, and
    uᵀwᵢ ≥ 0 for every contact wrench wᵢ = (f, (p − c) × f) in the same physical units
    (EquilibriumResult's docstring: "a unit u with Wᵢᵀu ∈ Kᵢ* and uᵀw_ext > 0")."""
    assert not res.feasible and not bool(res)
    assert res.forces is None and np.isnan(res.max_normal)
    cert = res.certificate
    assert cert is not None and cert.kind == "unresisted_wrench"
    u = cert.wrench
    assert u @ np.asarray(w, dtype=float) > 1e-9, "uᵀw ≤ 0 for the load as passed"
    G = generator_wrenches(cs, res.cone, res.center, 1.0)
    assert (u @ G).min() >= -1e-6, "u is not in the dual cone of the physical contact wrenches"


def test_impossible_planar_load_pulling_away_from_frictionless_fingers():
    # Two frictionless supports from below (n = (0, 1)) cannot hold a lift (0, 1, 0):
    # every contact force has fy ≥ 0, and Σf + w = 0 needs Σ fy = −1.
    cs = ContactSet([[-1.0, 0.0], [1.0, 0.0]], [[0.0, 1.0], [0.0, 1.0]])
    w = np.array([0.0, 1.0, 0.0])
    for objective in ("feasible", "max_normal", "sum_squares"):
        _assert_infeasible(equilibrium(cs, w, objective=objective), cs, w)


def test_impossible_sideways_load_on_frictionless_antipodal_pair():
    # Frictionless fingers push along ±x only: gravity (0, −1, 0) cannot be carried.
    cs = antipodal(0.0)
    w = np.array([0.0, -1.0, 0.0])
    _assert_infeasible(equilibrium(cs, w), cs, w)


def test_impossible_spatial_load():
    # Three frictionless supports under a plate (n = +z) cannot hold a lift
    # (0, 0, 1, 0, 0, 0): every fz ≥ 0 but Σ fz = −1 is needed. With friction
    # (μ = 0.5) they cannot hold a sideways pull (1, 0, 0, 0, 0, 0) either: Σ fz = 0
    # with every fz = cᵢ ≥ 0 makes every cᵢ = 0, hence no friction, Σ fx = 0 ≠ −1.
    cs = ContactSet([[1, 0, 0], [-1, 1, 0], [-1, -1, 0]], [[0, 0, 1]] * 3)
    w = np.array([0, 0, 1.0, 0, 0, 0])
    _assert_infeasible(equilibrium(cs, w), cs, w)
    hard = cs.with_friction(0.5)
    w = np.array([1.0, 0, 0, 0, 0, 0])
    _assert_infeasible(equilibrium(hard, w), hard, w)
    _assert_infeasible(equilibrium(hard, w, cone=6), hard, w)


def test_infeasible_certificate_is_in_the_units_of_the_load():
    # Three frictionless normal contacts at 0°, 120°, 240° on the unit disc, torques
    # about c = (1, 0): (pᵢ − c) × nᵢ = c × eᵢ = (0, 1)·eᵢ (nᵢ = −eᵢ), so the contact
    # wrenches (−eᵢ, (0, 1)·eᵢ) positively span the plane S = {(f, τ): τ = −f_y}
    # (the −eᵢ positively span R²). Feasible loads are −S; the only directions with
    # uᵀwᵢ ≥ 0 for all i are u ∝ ±(0, 1, 1), the normal of S. The load
    # w = (0, 1, −0.8) has (0, 1, 1)·w = 0.2 > 0: infeasible, and the certificate must
    # be u = (0, 1, 1)/√2 with uᵀw = 0.2/√2 ≈ 0.141 > 0.
    # (In the library's scaled wrench space, torque/ρ with ρ = √3, the direction is
    # (0, 1/√3, 1) normalised, whose product with the load as passed is
    # (1/√3 − 0.8)/‖·‖ < 0: a user checking uᵀw > 0 would be misled.)
    cs = examples.disc(3)
    w = np.array([0.0, 1.0, -0.8])
    res = equilibrium(cs, w, center=[1.0, 0.0])
    assert not res.feasible
    u = res.certificate.wrench
    assert np.allclose(u, np.array([0.0, 1.0, 1.0]) / np.sqrt(2.0), atol=1e-6), u
    _assert_infeasible(res, cs, w)


def test_torque_scale_does_not_change_equilibrium_forces():
    # DESIGN.md: ρ does not change the forces (derived case above: (±2, 1)).
    cs = antipodal(0.5, center=(0.3, 0.2))
    w = np.array([0.0, -2.0, 0.0])
    for scale in (None, 0.1, 5.0, 100.0):
        res = equilibrium(cs, w, objective="max_normal", center=[0.3, 0.2], scale=scale)
        assert np.allclose(res.forces, [[2.0, 1.0], [-2.0, 1.0]], atol=1e-5)


def test_equilibrium_result_fields():
    res = equilibrium(antipodal(0.5), [0.0, -2.0, 0.0], objective="max_normal")
    assert isinstance(res.solution, solvers.Solution)
    assert res.cone == "exact" and res.center.shape == (2,)
    assert "feasible=True" in repr(res) and len(repr(res)) < 200
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.feasible = False


# ===================================================================== fast path
def _program_answer(cs):
    """The margin LP solved through solvers directly, W built here."""
    c = cs.points.mean(axis=0)
    rho = np.linalg.norm(cs.points - c, axis=1).max()
    basis = cone_basis(cs, "exact")
    cols = []
    for i, f in zip(basis.owner, basis.forces):
        r = cs.points[i] - c
        tau = cross2(r, f) if cs.dim == 2 else np.cross(r, f)
        cols.append(np.concatenate([f, np.atleast_1d(tau) / rho]))
    W = np.array(cols).T
    sol = solvers.solve(margin_program(W, basis))
    rank = np.linalg.matrix_rank(W)
    if sol.status.is_infeasible:
        return False, -np.inf
    assert sol.status.is_optimal
    s = float(sol.x[-1])
    return bool(s > 1e-7 and rank == W.shape[0]), s


@pytest.mark.parametrize("d, k, friction, seeds", [
    (2, 4, 0.0, 250),                       # planar, 4 frictionless
    (2, 3, [0.4, 0.0, 0.0], 150),           # planar, 1 hard (2 edges) + 2 frictionless
    (3, 7, 0.0, 400),                       # spatial, 7 frictionless
])
def test_nullspace_fast_path_agrees_with_program(d, k, friction, seeds):
    n_closed = n_open = 0
    for seed in range(seeds):
        rng = np.random.default_rng(seed)
        P, N = random_grasp(rng, d, k, spread=0.8)
        cs = ContactSet(P, N, friction=friction)
        res = force_closure(cs)
        if res.rank < cs.wrench_dim:
            continue
        assert res.backend == "nullspace"
        closed, margin = _program_answer(cs)
        assert res.closed == closed, seed
        assert np.isclose(res.margin, margin, atol=1e-6), (seed, res.margin, margin)
        if res.closed:
            n_closed += 1
            assert_closed_certificate(res, cs)
        else:
            n_open += 1
            assert_unresisted_certificate(res, cs)
    assert n_closed >= 5 and n_open >= 5, (n_closed, n_open)


# ========================================================= reused (pooled) solvers
def _fresh_margin(cs, cone, **settings):
    """The margin program of `cs` solved by a new Clarabel solver."""
    _, basis, W, _, _ = analysis._setup(cs, cone, None, None)
    return solvers.solve(margin_program(W, basis), "clarabel", **settings)


@pytest.mark.parametrize("cone", [8, "exact"])
def test_pooled_solver_answers_as_a_fresh_one_on_grasps_of_one_structure(cone):
    # Twelve grasps of 4 hard contacts share one pattern, so after the first they are
    # solved by the pooled solver, updated with only the new A. With the pool's
    # settings its answer equals a fresh solver's with the same settings to the
    # last bit, whichever grasp made it, and matches Clarabel's defaults to tolerance.
    analysis._POOL.clear()
    grasps = [make_grasp(seed, 3, 4, 0.5) for seed in range(12)]
    for cs in grasps + grasps[::-1]:
        res = force_closure(cs, cone=cone)
        if res.solution is None:
            continue
        assert res.backend == "clarabel"
        fresh = _fresh_margin(cs, cone, **analysis.REUSE_SETTINGS["clarabel"])
        assert res.solution.status is fresh.status
        np.testing.assert_array_equal(res.solution.x, fresh.x)
        np.testing.assert_array_equal(res.solution.y, fresh.y)
        default = _fresh_margin(cs, cone)
        if default.status.is_optimal and res.solution.status.is_optimal:
            assert np.isclose(res.solution.x[-1], default.x[-1], atol=1e-6)
        if res.closed:
            assert_closed_certificate(res, cs)
        else:
            assert_unresisted_certificate(res, cs)
    assert len(analysis._POOL) == 1


def test_pool_is_keyed_by_structure_and_options():
    analysis._POOL.clear()
    force_closure(make_grasp(1, 3, 4, 0.5), cone=8)
    force_closure(make_grasp(2, 3, 4, 0.5), cone=8)
    assert len(analysis._POOL) == 1
    force_closure(make_grasp(3, 3, 5, 0.5), cone=8)       # another contact count
    force_closure(make_grasp(4, 3, 4, 0.5), cone=6)       # another edge count
    force_closure(make_grasp(5, 3, 4, 0.5), cone=8, max_iter=50)  # other settings
    assert len(analysis._POOL) == 4
    force_closure(make_grasp(6, 3, 4, 0.5), cone=8, solver="highs")  # no pooling
    assert len(analysis._POOL) == 4


def test_pooled_solver_is_never_shared_between_threads():
    # Eight threads decide the same 24 grasps at once; each takes a solver out of the
    # pool for the length of one solve, so the answers equal the serial ones exactly.
    import concurrent.futures

    grasps = [make_grasp(seed, 3, 4, 0.5) for seed in range(24)]
    serial = [force_closure(cs, cone=8) for cs in grasps]
    lent = []
    real_take = analysis._POOL.take

    def take(key):
        prepared = real_take(key)
        assert prepared is None or all(prepared is not other for other in lent)
        if prepared is not None:
            lent.append(prepared)
        return prepared

    def give(key, prepared):
        if prepared in lent:
            lent.remove(prepared)
        real_give(key, prepared)

    real_give = analysis._POOL.give
    analysis._POOL.take, analysis._POOL.give = take, give
    try:
        with concurrent.futures.ThreadPoolExecutor(8) as pool:
            for _ in range(3):
                threaded = list(pool.map(lambda cs: force_closure(cs, cone=8), grasps))
                for a, b in zip(serial, threaded):
                    assert a.closed == b.closed and a.margin == b.margin
    finally:
        del analysis._POOL.take, analysis._POOL.give


def test_pooled_solver_failure_falls_back_to_a_fresh_solve(monkeypatch):
    # A reused solver that raises is dropped (not returned to the pool) and the
    # grasp is decided by a fresh solve.
    analysis._POOL.clear()
    cs = make_grasp(1, 3, 4, 0.5)
    expected = force_closure(cs, cone=8)
    key_count = len(analysis._POOL)

    def broken(key):
        raise SolverError("reused solver broke", "clarabel")
    monkeypatch.setattr(analysis._POOL, "take", broken)
    res = force_closure(cs, cone=8)
    assert res.closed == expected.closed
    assert np.isclose(res.margin, expected.margin, atol=1e-6)
    assert len(analysis._POOL) == key_count


# ================================================================ property tests
def make_grasp(seed, d, k, mu, model="auto", spread=0.5):
    rng = np.random.default_rng(seed)
    P, N = random_grasp(rng, d, k, spread=spread)
    if model == "soft":
        return ContactSet(P, N, friction=mu, model="soft", torsion=0.05)
    return ContactSet(P, N, friction=mu)


grasp_params = st.one_of(
    # planar with friction (exact = LP), planar frictionless
    st.tuples(st.integers(0, 10**6), st.just(2), st.integers(2, 5), st.floats(0.1, 1.0),
              st.just("exact")),
    st.tuples(st.integers(0, 10**6), st.just(2), st.integers(4, 6), st.just(0.0), st.just("exact")),
    # spatial hard, exact cones (SOCP)
    st.tuples(st.integers(0, 10**6), st.just(3), st.integers(2, 5), st.floats(0.2, 1.0),
              st.just("exact")),
    # spatial frictionless (LP)
    st.tuples(st.integers(0, 10**6), st.just(3), st.integers(7, 9), st.just(0.0), st.just("exact")),
)


def same_answer(a, b, atol=1e-5):
    assert a.closed == b.closed
    assert a.rank == b.rank
    if np.isnan(a.margin) or np.isinf(a.margin):
        assert (np.isnan(a.margin) and np.isnan(b.margin)) or a.margin == b.margin
    else:
        assert np.isclose(a.margin, b.margin, atol=atol), (a.margin, b.margin)


def well_posed(res):
    ok = bool(np.isnan(res.margin) or abs(res.margin) > 1e-4)
    if ok:
        event(f"closed={res.closed}")
    return ok


@PROPS
@given(params=grasp_params, motion=st.integers(0, 10**6))
def test_rigid_motion_changes_nothing(params, motion):
    seed, d, k, mu, cone = params
    cs = make_grasp(seed, d, k, mu)
    ref = force_closure(cs, cone=cone)
    assume(well_posed(ref))
    rng = np.random.default_rng(motion)
    R = random_rotation(rng, d)
    t = rng.uniform(-5, 5, d)
    moved = ContactSet(cs.points @ R.T + t, cs.normals @ R.T, friction=cs.friction)
    same_answer(ref, force_closure(moved, cone=cone))


@PROPS
@given(seed=st.integers(0, 10**6), k=st.integers(2, 4), m=st.sampled_from([3, 4, 8]),
       shift=st.lists(st.floats(-5, 5), min_size=3, max_size=3))
def test_translation_changes_nothing_polyhedral(seed, k, m, shift):
    # Polyhedral cones in 3D follow the tangent frame, which a rotation can change;
    # a translation leaves the frame and so the answer untouched.
    cs = make_grasp(seed, 3, k, 0.6)
    ref = force_closure(cs, cone=m)
    assume(well_posed(ref))
    moved = ContactSet(cs.points + np.array(shift), cs.normals, friction=cs.friction)
    same_answer(ref, force_closure(moved, cone=m))


@PROPS
@given(params=grasp_params, perm_seed=st.integers(0, 10**6))
def test_permutation_changes_nothing(params, perm_seed):
    seed, d, k, mu, cone = params
    cs = make_grasp(seed, d, k, mu)
    ref = force_closure(cs, cone=cone)
    assume(well_posed(ref))
    perm = np.random.default_rng(perm_seed).permutation(k)
    res = force_closure(cs[perm], cone=cone)
    same_answer(ref, res)
    if res.closed:
        assert_closed_certificate(res, cs[perm])


@PROPS
@given(params=grasp_params, center=st.lists(st.floats(-3, 3), min_size=3, max_size=3),
       scale=st.floats(0.05, 20.0))
def test_center_and_scale_change_nothing(params, center, scale):
    seed, d, k, mu, cone = params
    cs = make_grasp(seed, d, k, mu)
    ref = force_closure(cs, cone=cone)
    assume(well_posed(ref))
    res = force_closure(cs, cone=cone, center=np.array(center[:d]), scale=scale)
    same_answer(ref, res, atol=1e-4)
    assert np.allclose(res.center, center[:d]) and res.scale == scale
    if res.closed:
        assert_closed_certificate(res, cs)
    else:
        assert_unresisted_certificate(res, cs)


def closed_grasp(seed, d, k, mu):
    """The first closed grasp from seed·1000 + j, j = 0, 1, ... (k, μ chosen to close often)."""
    for j in range(200):
        cs = make_grasp(seed * 1000 + j, d, k, mu)
        res = force_closure(cs)
        if res.closed and res.margin > 1e-3:
            return cs, res
    raise AssertionError("no closed grasp found")  # pragma: no cover


@PROPS
@given(seed=st.integers(0, 10**5), d=st.sampled_from([2, 3]), extra=st.integers(0, 10**6),
       extra_mu=st.sampled_from([0.0, 0.3, 1.0]))
def test_adding_a_contact_never_opens_a_closed_grasp(seed, d, extra, extra_mu):
    k, mu = (3, 0.5) if d == 2 else (4, 0.7)
    cs, ref = closed_grasp(seed, d, k, mu)
    rng = np.random.default_rng(extra)
    P, N = random_grasp(rng, d, 1, spread=2.0)
    bigger = cs + ContactSet(P, N, friction=extra_mu)
    res = force_closure(bigger)
    assert res.closed
    assert_closed_certificate(res, bigger)
    # and anywhere in the order
    res = force_closure(ContactSet(P, N, friction=extra_mu) + cs)
    assert res.closed


@PROPS
@given(seed=st.integers(0, 10**6), k=st.integers(2, 5), m=st.sampled_from([3, 4, 6, 8]),
       mu=st.floats(0.2, 1.0), soft=st.booleans())
def test_polyhedral_closed_implies_exact_closed(seed, k, m, mu, soft):
    # The m edges are inscribed in the exact cone, so a polyhedral internal force
    # is an exact one.
    cs = make_grasp(seed, 3, k, mu, model="soft" if soft else "auto")
    poly = force_closure(cs, cone=m)
    exact = force_closure(cs, cone="exact")
    event(f"poly={poly.closed} exact={exact.closed}")
    if poly.closed:
        assert exact.closed
        assert_closed_certificate(exact, cs)
    else:
        assert_unresisted_certificate(poly, cs)
    if not exact.closed:
        assert not poly.closed
        # the exact certificate holds on densely sampled rays of every exact cone
        assert_unresisted_certificate(exact, cs)


def _backends(kind):
    return solvers.backends_for(kind)


def _solve_or_skip(cs, cone, name):
    try:
        return force_closure(cs, cone=cone, solver=name)
    except SolverError as exc:
        if name.startswith("qpsolvers:") and "positive definite" in str(exc):
            return None
        raise


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(seed=st.integers(0, 10**6), which=st.sampled_from(["lp3d", "lp2d", "socp"]),
       k=st.integers(3, 5))
def test_every_backend_gives_the_same_answer(seed, which, k):
    if which == "lp3d":
        cs, cone, kind = make_grasp(seed, 3, k, 0.6), 4, ProgramClass.LP
    elif which == "lp2d":
        cs, cone, kind = make_grasp(seed, 2, k, 0.4), "exact", ProgramClass.LP
    else:
        cs, cone, kind = make_grasp(seed, 3, k, 0.6), "exact", ProgramClass.SOCP
    ref = force_closure(cs, cone=cone)
    assume(ref.backend not in ("nullspace", "rank"))
    assume(abs(ref.margin) > 1e-4)
    event(f"{which} closed={ref.closed}")
    for name in _backends(kind):
        res = _solve_or_skip(cs, cone, name)
        if res is None:
            continue
        assert res.closed == ref.closed, (name, ref.margin, res.margin)
        if res.closed:
            assert_closed_certificate(res, cs)
        else:
            assert_unresisted_certificate(res, cs)


def test_backends_cover_the_classes():
    assert "clarabel" in _backends(ProgramClass.LP)
    assert "clarabel" in _backends(ProgramClass.SOCP)


# ===================================================================== bad input
def test_contacts_must_be_a_contact_set():
    for fn in (force_closure, form_closure):
        with pytest.raises(ValueError, match="contacts"):
            fn(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="contacts"):
        equilibrium([[0, 0]], [0, 0, 0])


@pytest.mark.parametrize("cone", [2, 1, "poly", "EXACT", 2.5, True])
def test_bad_cone(cone):
    with pytest.raises(ValueError, match="cone"):
        force_closure(examples.sphere_three(0.5), cone=cone)
    with pytest.raises(ValueError, match="cone"):
        equilibrium(examples.sphere_three(0.5), np.zeros(6), cone=cone)


@pytest.mark.parametrize("tol", [-1e-3, np.nan, np.inf])
def test_bad_tol(tol):
    with pytest.raises(ValueError, match="tol"):
        force_closure(examples.sphere_three(0.5), tol=tol)


@pytest.mark.parametrize("kw, name", [
    ({"center": [0.0, 0.0]}, "center"), ({"center": [np.nan, 0, 0]}, "center"),
    ({"scale": 0.0}, "scale"), ({"scale": -2.0}, "scale"), ({"scale": np.inf}, "scale"),
])
def test_bad_center_or_scale(kw, name):
    with pytest.raises(ValueError, match=name):
        force_closure(examples.sphere_three(0.5), **kw)
    with pytest.raises(ValueError, match=name):
        equilibrium(examples.sphere_three(0.5), np.zeros(6), **kw)


def test_unknown_backend_names_installed_ones():
    with pytest.raises(SolverError, match="installed.*clarabel"):
        force_closure(examples.sphere_three(0.5), solver="no-such-solver")
    with pytest.raises(SolverError, match="installed.*clarabel"):
        equilibrium(antipodal(0.5), [0.0, -1.0, 0.0], solver="no-such-solver")


@pytest.mark.parametrize("make", [lambda: examples.rectangle_four(True),   # null-space path
                                  lambda: examples.disc(4)])               # rank path
def test_unknown_backend_is_rejected_on_the_solver_free_paths(make):
    # DESIGN.md: an unknown backend is bad input (SolverError naming the installed
    # ones), whichever path would have answered; a typo must not pass silently
    # just because this grasp needed no solver.
    with pytest.raises(SolverError, match="installed"):
        force_closure(make(), solver="no-such-solver")


@pytest.mark.parametrize("wrench", [np.zeros(2), np.zeros(6), np.zeros((3, 1)), [0.0, np.nan, 0.0],
                                    [np.inf, 0.0, 0.0]])
def test_equilibrium_wrench_of_wrong_shape(wrench):
    with pytest.raises(ValueError, match="wrench"):
        equilibrium(antipodal(0.5), wrench)


def test_equilibrium_spatial_wrench_of_wrong_shape():
    with pytest.raises(ValueError, match="wrench"):
        equilibrium(examples.sphere_three(0.5), np.zeros(3))


@pytest.mark.parametrize("objective", ["min", "maxnormal", "", None, "sum-squares"])
def test_equilibrium_unknown_objective(objective):
    with pytest.raises(ValueError, match="objective"):
        equilibrium(antipodal(0.5), [0.0, -1.0, 0.0], objective=objective)


def test_rank_from_the_gram_matrix_agrees_with_the_svd():
    # well-conditioned W take the Gram-matrix path, ill-conditioned ones the SVD;
    # both must give the SVD's rank and smallest singular value
    from closure.analysis import _rank

    rng = np.random.default_rng(7)
    for scale in (1.0, 1e-2, 1e-4, 1e-8, 0.0):
        W = rng.normal(size=(6, 32))
        W[5] = W[4] + scale * rng.normal(size=32)   # σ_min ≈ scale
        rank, sigma_min, rank_tol = _rank(W)
        sigma = np.linalg.svd(W, compute_uv=False)
        assert rank == int((sigma > 1e-9 * max(1.0, sigma[0])).sum())
        assert sigma_min == pytest.approx(sigma[-1], rel=1e-7, abs=1e-12 * sigma[0])
