"""Tests of closure.certificates: cone slacks and the two numpy certificate checks."""

import numpy as np
import pytest

from closure import Certificate, ContactSet, examples, force_closure
from closure.certificates import check_internal_force, check_unresisted, cone_slacks
from closure.cones import cone_basis
from closure.wrenches import basis_wrenches, reference

from closure_checks import assert_closed_certificate, assert_unresisted_certificate


def build(cs, cone="exact"):
    c, rho = reference(cs)
    basis = cone_basis(cs, cone)
    W = basis_wrenches(cs, basis, c, rho)
    sigma = np.linalg.svd(W, compute_uv=False)
    return W, basis, float(sigma[W.shape[0] - 1]) if sigma.size >= W.shape[0] else 0.0


def antipodal(mu=0.5):
    return ContactSet([[-1.0, 0.0], [1.0, 0.0]], [[1.0, 0.0], [-1.0, 0.0]], friction=mu)


# ---------------------------------------------------------------------- slacks
def test_cone_slacks_generators_and_soc_blocks():
    cs = ContactSet(np.eye(3), -np.eye(3), friction=[0.5, 0.0, 0.5])
    basis = cone_basis(cs, "exact")  # one generator, then SOC(3), SOC(3)
    v = np.array([0.7, 5.0, 3.0, 4.0, 1.0, 0.0, -2.0])
    # generator: 0.7; block (5, 3, 4): 5 − 5 = 0; block (1, 0, −2): 1 − 2 = −1
    assert np.allclose(cone_slacks(v, basis), [0.7, 0.0, -1.0])


def test_cone_slacks_of_hard_blocks_only():
    # three hard contacts: blocks of 3 columns with no generator before them (the fast path)
    cs = ContactSet(np.eye(3), -np.eye(3), friction=0.5)
    basis = cone_basis(cs, "exact")
    assert basis.block == 3 and basis.n_nonneg == 0
    v = np.array([5.0, 3.0, 4.0, 1.0, 0.0, -2.0, 2.0, -1e-3, 0.0])
    # (5, 3, 4): 5 − 5 = 0; (1, 0, −2): 1 − 2 = −1; (2, −1e-3, 0): 2 − 1e-3
    assert np.allclose(cone_slacks(v, basis), [0.0, -1.0, 2.0 - 1e-3], atol=1e-15)
    # 1e200 squared overflows: (2e200, 1e200, 1e200) has slack (2 − √2)·1e200, finite
    big = np.array([2e200, 1e200, 1e200, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0])
    assert np.allclose(cone_slacks(big, basis), [(2 - np.sqrt(2)) * 1e200, 1.0, 1.0])


def test_cone_slacks_polyhedral_is_identity():
    basis = cone_basis(antipodal(), 8)
    v = np.array([0.1, -0.2, 0.3, 0.4])
    assert np.allclose(cone_slacks(v, basis), v)


# --------------------------------------------------------------- internal force
def test_internal_force_accepts_the_derived_weights():
    # Antipodal square: W λ = 0 with λ = (1, 1, 1, 1) (see test_programs.py);
    # the check normalises to unit normal total: 1/4 each.
    W, basis, smin = build(antipodal())
    cert, why = check_internal_force(W, basis, np.ones(4), smin, 1e-9)
    assert cert is not None, why
    assert isinstance(cert, Certificate) and cert.kind == "internal_force"
    assert np.allclose(cert.weights, 0.25)
    assert cert.residual < 1e-12 and np.isclose(cert.slack, 0.25)
    assert cert.wrench is None
    assert "internal_force" in repr(cert) and len(repr(cert)) < 120


@pytest.mark.parametrize("weights, reason", [
    (np.array([1.0, 1.0, 1.0, -0.1]), "inside"),   # outside a cone
    (np.array([1.0, 1.0, 0.0, 0.0]), "inside"),    # unbalanced: residual not absorbed
    (np.array([0.0, 0.0, 0.0, 0.0]), "positive"),  # no normal force
    (np.array([1.0, np.nan, 1.0, 1.0]), "finite"),
    (np.ones(3), "finite"),                         # wrong length
    (None, "finite"),
])
def test_internal_force_rejects(weights, reason):
    W, basis, smin = build(antipodal())
    cert, why = check_internal_force(W, basis, weights, smin, 1e-9)
    assert cert is None and reason in why


def test_internal_force_rejects_rank_deficient():
    W, basis, _ = build(antipodal(0.0))
    cert, why = check_internal_force(W, basis, np.ones(2), 0.0, 1e-9)
    assert cert is None and "rank" in why


def test_internal_force_slack_must_beat_residual():
    # A tiny imbalance is accepted only if the interior slack exceeds 2‖r‖/σ_min.
    W, basis, smin = build(antipodal())
    x = np.full(4, 0.25)
    x[0] += 1e-9
    cert, _ = check_internal_force(W, basis, x, smin, 1e-9)
    assert cert is not None
    x = np.array([0.5, 0.0, 0.25, 0.25])  # slack 0 < residual
    cert, _ = check_internal_force(W, basis, x, smin, 1e-9)
    assert cert is None


# ------------------------------------------------------------- unresisted wrench
def test_unresisted_accepts_a_valid_direction_and_normalises():
    # Frictionless antipodal pair: W columns (1, 0, 0), (−1, 0, 0) (c = 0, torques 0).
    # u = (0, 3, 0): Wᵀu = 0 ≥ 0, valid; returned unit length.
    W, basis, _ = build(antipodal(0.0))
    cert, why = check_unresisted(W, basis, np.array([0.0, 3.0, 0.0]), 0.0, 1e-6)
    assert cert is not None, why
    assert cert.kind == "unresisted_wrench" and np.allclose(cert.wrench, [0, 1, 0])
    assert cert.weights is None


def test_unresisted_rejects_bad_directions():
    W, basis, smin = build(antipodal(0.5))
    # closed grasp: every u ≠ 0 violates some dual cone
    for u in np.random.default_rng(0).normal(size=(20, 3)):
        cert, why = check_unresisted(W, basis, u, smin, 1e-6)
        assert cert is None and "violates" in why
    assert check_unresisted(W, basis, np.zeros(3), smin, 1e-6)[0] is None
    assert check_unresisted(W, basis, np.ones(2), smin, 1e-6)[0] is None
    assert check_unresisted(W, basis, np.array([np.inf, 0, 0]), smin, 1e-6)[0] is None


def test_unresisted_soc_dual_cone():
    # sphere_three, exact cones: u must make (Wᵢᵀu)₀ ≥ ‖(Wᵢᵀu)₁:‖ per block.
    cs = examples.sphere_three(0.5)
    W, basis, smin = build(cs)
    for u in np.random.default_rng(1).normal(size=(20, 6)):
        assert check_unresisted(W, basis, u, smin, 1e-6)[0] is None


# ------------------------------------------- results carry checkable certificates
@pytest.mark.parametrize("make, cone", [
    (lambda: antipodal(0.5), "exact"),
    (examples.sphere_three, "exact"),
    (examples.sphere_three, 6),
    (lambda: examples.box_two("soft"), "exact"),
    (lambda: examples.box_two("soft"), 4),
    (examples.rectangle_four, "exact"),
])
def test_closed_results_recheck(make, cone):
    cs = make()
    res = force_closure(cs, cone=cone)
    assert_closed_certificate(res, cs)
    # and the library's own check agrees on the returned weights
    c, rho = res.center, res.scale
    basis = cone_basis(cs, cone)
    W = basis_wrenches(cs, basis, c, rho)
    cert, why = check_internal_force(W, basis, res.certificate.weights,
                                     res.certificate.sigma_min, 1e-9)
    assert cert is not None, why
    assert np.linalg.norm(W @ res.certificate.weights) < 1e-6


@pytest.mark.parametrize("make, cone", [
    (lambda: antipodal(0.0), "exact"),
    (examples.triangle_three, "exact"),
    (lambda: examples.box_two("hard"), "exact"),
    (lambda: examples.box_two("hard"), 8),
    (examples.cube_six, "exact"),
])
def test_not_closed_results_recheck(make, cone):
    cs = make()
    assert_unresisted_certificate(force_closure(cs, cone=cone), cs)
