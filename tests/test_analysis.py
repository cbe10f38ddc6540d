"""Tests of closure.analysis: textbook closure grasps, result conventions, bad input.

Every expected value is derived by hand in the comment beside it. Every
answer's certificate is re-checked here, independently of the library
(tests/closure_checks.py rebuilds wrenches and cones from docs/conventions.md).
"""

import dataclasses

import numpy as np
import pytest

import solvers
from closure import (
    CertificateError,
    ClosureResult,
    ContactSet,
    analysis,
    equilibrium,
    examples,
    force_closure,
    form_closure,
)
from solvers import SolverError

from closure_checks import (
    assert_closed_certificate,
    assert_unresisted_certificate,
    cube_seven_closing,
    cube_seven_misplaced,
    random_grasp,
)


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
    cs = examples.disc_normals(count, radius=1.5)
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
        cs = examples.disc_normals(count)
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
    res = force_closure(examples.disc_normals(5))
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


def test_margin_above_what_its_forces_reach_is_retried(monkeypatch):
    # three hard fingers at 120° on a sphere, μ = 0.5: equal normal forces of 1/3 are an
    # internal force (the normals sum to 0 and pass through the centre) with margin 1/3,
    # the optimum (frictional components only lower a block's c − ‖a‖). An answer giving
    # exactly that force but claiming s = 1 passes the internal-force check and must
    # still be refused for its margin, then answered by the next backend
    cs = examples.sphere_three(0.5)

    def overclaim(n, backend):
        x = np.zeros(n)
        x[0:n - 1:3] = 1.0 / 3.0
        x[-1] = 1.0
        return solvers.Solution(solvers.Status.OPTIMAL, x, None, -1.0, backend)

    monkeypatch.setattr(analysis, "_pooled_margin", lambda W, basis, name, options: overclaim(
        W.shape[1] + 1, name))
    real_solve = solvers.solve
    monkeypatch.setattr(solvers, "solve", lambda p, backend=None, **o: (
        overclaim(p.n, backend) if backend == "clarabel" else real_solve(p, backend, **o)))
    res = force_closure(cs, solver="clarabel")
    assert res.backend != "clarabel" and res.closed
    assert np.isclose(res.margin, 1 / 3, atol=1e-6)


def test_bad_solver_answers_everywhere_raise(monkeypatch):
    real = solvers.solve
    monkeypatch.setattr(solvers, "solve",
                        lambda p, b=None, **o: _corrupting(real, {real(p, b, **o).backend})(
                            p, b, **o))
    _corrupting_pool(monkeypatch, {"clarabel"})
    with pytest.raises(CertificateError, match="certificate"):
        force_closure(examples.sphere_three(0.5), solver="clarabel")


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
                                  lambda: examples.disc_normals(4)])               # rank path
def test_unknown_backend_is_rejected_on_the_solver_free_paths(make):
    # docs/conventions.md: an unknown backend is bad input (SolverError naming the installed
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
