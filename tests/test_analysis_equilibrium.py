"""Tests of closure.analysis: equilibrium under a load.

Every expected value is derived by hand in the comment beside it. Every
answer's certificate is re-checked here, independently of the library
(tests/closure_checks.py rebuilds wrenches and cones from docs/conventions.md).
"""

import dataclasses

import numpy as np
import pytest

import solvers
from closure import ContactSet, EquilibriumResult, equilibrium, examples

from closure_checks import cross2, generator_wrenches


def antipodal(mu, center=(0.0, 0.0), half=1.0):
    """Fingers at the middles of the left and right sides of a square of side 2·half."""
    c = np.asarray(center, dtype=float)
    return ContactSet([c + [-half, 0.0], c + [half, 0.0]], [[1.0, 0.0], [-1.0, 0.0]],
                      friction=mu)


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
    cs = examples.disc_normals(3)
    w = np.array([0.0, 1.0, -0.8])
    res = equilibrium(cs, w, center=[1.0, 0.0])
    assert not res.feasible
    u = res.certificate.wrench
    assert np.allclose(u, np.array([0.0, 1.0, 1.0]) / np.sqrt(2.0), atol=1e-6), u
    _assert_infeasible(res, cs, w)


def test_torque_scale_does_not_change_equilibrium_forces():
    # docs/conventions.md: ρ does not change the forces (derived case above: (±2, 1)).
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


# ----------------------------------------------------------------- loads of any size (issue 13)
def test_one_finger_cannot_balance_a_tiny_load_along_its_push():
    # one frictionless finger at the origin pushes +x; a load +x (the same way) needs a pull,
    # so no force balances it, whatever its size. With tolerances absolute in the load this
    # "balanced" 1e-10 with a pulling force of −8e-11.
    finger = ContactSet([[0.0, 0.0]], [[1.0, 0.0]])
    for size in (1e-12, 1e-10, 1.0, 1e12):
        res = equilibrium(finger, [size, 0.0, 0.0])
        assert not res.feasible
        u = res.certificate.wrench             # u·w > 0 and u·(finger's wrench) ≥ 0
        assert u @ [1.0, 0.0, 0.0] > 0 and u[0] >= -1e-9


@pytest.mark.parametrize("objective", ["max_normal", "sum_squares"])
@pytest.mark.parametrize("size", [1e-12, 1e-6, 1e6, 1e12])
def test_equilibrium_scales_with_the_load(objective, size):
    # two fingers squeezing x with μ = 0.5 hold a unit load along −y with normal forces
    # 1 each (0.5 vertical per finger at μ = 0.5); a load α times as large needs α times the
    # forces (equilibrium is homogeneous), with the same relative accuracy
    grasp = ContactSet([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], friction=0.5)
    res = equilibrium(grasp, [0.0, -size, 0.0], objective=objective)
    assert res.feasible and res.load_scale == pytest.approx(size)
    assert res.max_normal == pytest.approx(size, rel=1e-6)
    np.testing.assert_allclose(res.forces, [[size, 0.5 * size], [-size, 0.5 * size]],
                               rtol=1e-6, atol=1e-6 * size)
    assert res.residual <= 1e-6 * size


@pytest.mark.parametrize("wrench", ["abc", [1j, 0, 0], [True, False, False], [[1], [2, 3]]])
def test_a_load_that_is_not_real_numbers_is_refused_naming_it(wrench):
    grasp = ContactSet([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], friction=0.5)
    with pytest.raises(ValueError, match="wrench must be"):
        equilibrium(grasp, wrench)
