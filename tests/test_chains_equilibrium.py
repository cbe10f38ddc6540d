"""Tests of closure.chains: equilibrium of a chain under a load.

Expected values, independent re-checks and notation as in tests/test_chains.py.
"""

import numpy as np
import pytest

from closure import Chain, ContactSet, chain_equilibrium

from chain_checks import numeric_generalized_forces, rectangles


# =============================================================== equilibrium
#: two rectangles [0, 2] × [0, 1] (weight w0 at (1, 1/2)) and [2, 4] × [0, 1] (weight w1 at
#: (3, 1/2)), hinge J = (2, 1/2) = c. Gravity's generalized force: Σ Jᵀ(0, −w) =
#: (0, −(w0 + w1), −w0 (1 − 2) − w1 (3 − 2), −w1 (3 − 2)) = (0, −w0 − w1, w0 − w1, −w1).
#: A frictionless support at (x, 0) pushing up with λ contributes (0, λ, λ (x − 2), and
#: λ (x − 2) in the joint row when on body 1).
def two_slabs(**kwargs):
    joints, bodies = rectangles(2)
    return Chain(joints, bodies, **kwargs)


def gravity(w0, w1):
    return np.array([0.0, -(w0 + w1), w0 - w1, -w1])


def test_equilibrium_on_a_table():
    # supports at x = 1/2, 3/2 (body 0) and 5/2, 7/2 (body 1), w0 = w1 = 1: g = (0, −2, 0, −1).
    # Equations: Σλ = 2; −3/2 λa − 1/2 λb + 1/2 λc + 3/2 λd = 0; 1/2 λc + 3/2 λd = 1.
    # λ = 1/2 each solves them; as Σλ = 2 over 4 supports, max λ ≥ 1/2, so 1/2 is the least
    # largest normal force and the only minimiser (all four equal to 1/2).
    chain = two_slabs()
    np.testing.assert_allclose(chain.center, [2.0, 0.5])
    table = ContactSet([[0.5, 0], [1.5, 0], [2.5, 0], [3.5, 0]], [[0, 1]] * 4)
    body = [0, 0, 1, 1]
    assert chain_equilibrium(chain, table, body, gravity(1, 1)).feasible
    best = chain_equilibrium(chain, table, body, gravity(1, 1), objective="max_normal")
    assert best.feasible and best.max_normal == pytest.approx(0.5, abs=1e-6)
    np.testing.assert_allclose(best.forces, [[0, 0.5]] * 4, atol=1e-6)
    # the returned forces balance the load in the physical generalized coordinates
    G = numeric_generalized_forces(chain, table.points, best.forces, body)
    G[2:] *= chain.scale
    np.testing.assert_allclose(G.sum(axis=1) + gravity(1, 1), 0, atol=1e-6)


def test_equilibrium_of_a_cantilever_passive_vs_actuated():
    # only body 0 is supported (x = 1/2, 3/2), w0 = 4, w1 = 1: g = (0, −5, 3, −1).
    # Joint row: no contact beyond the hinge, so 0 + τ − 1 = 0: the joint must carry τ = 1
    # (w1 times its lever 3 − 2). Base: λa + λb = 5, −3/2 λa − 1/2 λb + 3 = 0 ⇒ λa = 1/2,
    # λb = 9/2 (both ≥ 0: the base can carry the overhanging body since w0 ≥ 3 w1).
    supports = ContactSet([[0.5, 0], [1.5, 0]], [[0, 1]] * 2)
    g = gravity(4, 1)
    passive = chain_equilibrium(two_slabs(), supports, [0, 0], g)
    assert not passive.feasible
    # certificate: g_iᵀu ≥ 0 for every support and uᵀg > 0 (then uᵀ(Σλg_i + g) > 0 for all λ ≥ 0)
    u = passive.certificate.wrench
    G = numeric_generalized_forces(two_slabs(), supports.points, supports.normals, [0, 0])
    G[2:] *= two_slabs().scale
    assert (G.T @ u >= -1e-6).all() and u @ g > 1e-6

    for limit in (1.5, np.inf):
        ok = chain_equilibrium(two_slabs(actuated=[True], torque_limits=limit), supports,
                               [0, 0], g)
        assert ok.feasible
        np.testing.assert_allclose(ok.forces, [[0, 0.5], [0, 4.5]], atol=1e-6)
        # the actuator torque τ = 1: `joint_torques`, which is solution.x[N:N + a] · ρ ·
        # load_scale (N = 2 generators; the solve is of the load over its largest entry)
        assert ok.joint_torques == pytest.approx([1.0], abs=1e-6)
        assert ok.solution.x[2] * two_slabs().scale * ok.load_scale == pytest.approx(1.0, abs=1e-6)

    weak = two_slabs(actuated=[True], torque_limits=0.5)          # 0.5 < 1 needed
    short = chain_equilibrium(weak, supports, [0, 0], g)
    assert not short.feasible
    # with a bounded actuator the Farkas condition is uᵀg > T |u_joint|: then for every λ ≥ 0
    # and |τ| ≤ T, uᵀ(Σλg_i + τ e_joint + g) ≥ 0 − T|u_joint| + uᵀg > 0
    u = short.certificate.wrench
    assert (G.T @ u >= -1e-6).all() and u @ g > 0.5 * abs(u[3]) + 1e-9


@pytest.mark.parametrize("size", [1e-12, 1e12])
def test_chain_equilibrium_scales_with_the_load(size):
    # the cantilever above with its actuator: forces (0, 1/2), (0, 9/2) and τ = 1 for the
    # gravity load g; a load α·g needs α times all of them
    supports = ContactSet([[0.5, 0], [1.5, 0]], [[0, 1]] * 2)
    g = gravity(4, 1)
    res = chain_equilibrium(two_slabs(actuated=[True]), supports, [0, 0], size * g)
    assert res.feasible
    np.testing.assert_allclose(res.forces, size * np.array([[0, 0.5], [0, 4.5]]),
                               atol=1e-6 * size)
    assert res.joint_torques == pytest.approx([size], rel=1e-6)
