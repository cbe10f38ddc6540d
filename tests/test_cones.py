"""Tests of closure.cones: cone checking and the generator bases of every model."""

import numpy as np
import pytest

from closure import ContactSet
from closure.cones import check_cone, cone_basis

from closure_checks import random_grasp


# --------------------------------------------------------------------- check_cone
@pytest.mark.parametrize("cone, expected", [("exact", "exact"), (3, 3), (8, 8),
                                            (np.int64(16), 16)])
def test_check_cone_accepts(cone, expected):
    out = check_cone(cone)
    assert out == expected and type(out) is type(expected)


@pytest.mark.parametrize("cone", [2, 1, 0, -4, "poly", "Exact", "", True, 3.5, 8.0, None, [8]])
def test_check_cone_rejects(cone):
    with pytest.raises(ValueError, match="cone"):
        check_cone(cone)


# ---------------------------------------------------------------------- planar
def test_planar_frictional_cone_is_two_edges_n_plus_minus_mu_t():
    # p irrelevant; n = (0, 1), t = n rotated +90° = (-1, 0), μ = 0.5:
    # edges n + μt = (-0.5, 1) and n − μt = (0.5, 1).
    cs = ContactSet([[0.0, -1.0]], [[0.0, 2.0]], friction=0.5)
    for cone in ("exact", 3, 8):
        b = cone_basis(cs, cone)
        assert b.is_polyhedral and b.soc_sizes == () and b.n_nonneg == 2
        assert b.size == 2
        got = sorted(map(tuple, np.round(b.forces, 12)))
        assert got == [(-0.5, 1.0), (0.5, 1.0)]
        assert np.all(b.normal) and np.array_equal(b.owner, [0, 0])
        assert np.allclose(b.moments, 0.0)


def test_planar_frictionless_cone_is_the_normal():
    cs = ContactSet([[0.0, 0.0], [1.0, 0.0]], [[1.0, 0.0], [0.0, -1.0]])
    b = cone_basis(cs)
    assert b.size == 2 and b.is_polyhedral
    assert np.allclose(sorted(map(tuple, b.forces)), sorted([(1.0, 0.0), (0.0, -1.0)]))


def test_planar_edges_have_unit_normal_component():
    rng = np.random.default_rng(3)
    P, N = random_grasp(rng, 2, 6)
    cs = ContactSet(P, N, friction=rng.uniform(0.1, 1.0, 6))
    b = cone_basis(cs)
    n = cs.normals[b.owner]
    assert np.allclose(np.einsum("ij,ij->i", b.forces, n), 1.0)
    tang = b.forces - n
    assert np.allclose(np.linalg.norm(tang, axis=1), cs.friction[b.owner])


# ----------------------------------------------------------------- spatial exact
def test_spatial_exact_hard_cone_is_soc_of_n_mu_u_mu_v():
    cs = ContactSet([[0, 0, 1.0], [1.0, 0, 0]], [[0, 0, -1.0], [-1.0, 0, 0]], friction=0.4)
    b = cone_basis(cs, "exact")
    assert not b.is_polyhedral
    assert b.soc_sizes == (3, 3) and b.n_nonneg == 0 and b.size == 6
    frame = cs.tangent_frame()
    for i in range(2):
        block = b.forces[3 * i:3 * i + 3]
        assert np.array_equal(b.owner[3 * i:3 * i + 3], [i, i, i])
        assert np.allclose(block[0], cs.normals[i])
        assert np.allclose(block[1], 0.4 * frame[i, 0])
        assert np.allclose(block[2], 0.4 * frame[i, 1])
    assert list(b.normal) == [True, False, False, True, False, False]
    assert np.allclose(b.moments, 0.0)


def test_spatial_exact_soft_cone_is_soc4_with_torsion_column():
    cs = ContactSet([[1.0, 0, 0]], [[-1.0, 0, 0]], 0.5, "soft", torsion=0.2)
    b = cone_basis(cs, "exact")
    assert b.soc_sizes == (4,)
    assert np.allclose(b.forces[3], 0.0)  # the torsion column carries no force
    assert np.allclose(b.moments, [0, 0, 0, 0.2])
    assert list(b.normal) == [True, False, False, False]


def test_frictionless_columns_come_first_then_soc_blocks():
    cs = ContactSet(np.eye(3), -np.eye(3), friction=[0.5, 0.0, 0.5])
    b = cone_basis(cs, "exact")
    assert b.n_nonneg == 1 and b.soc_sizes == (3, 3)
    assert b.owner[0] == 1 and np.allclose(b.forces[0], [0, -1, 0])
    assert list(b.owner[1:]) == [0, 0, 0, 2, 2, 2]


def test_hard_model_with_zero_friction_is_frictionless():
    cs = ContactSet(np.eye(3), -np.eye(3), friction=0.0, model="hard")
    for cone in ("exact", 8):
        b = cone_basis(cs, cone)
        assert b.size == 3 and b.is_polyhedral


def test_frictionless_model_ignores_friction():
    cs = ContactSet(np.eye(3), -np.eye(3), friction=0.7, model="frictionless")
    assert cone_basis(cs, "exact").size == 3
    assert cone_basis(cs, 8).size == 3


# ------------------------------------------------------------ spatial polyhedral
@pytest.mark.parametrize("m", [3, 4, 7, 8])
def test_polyhedral_edges_are_inscribed_and_evenly_spaced(m):
    rng = np.random.default_rng(m)
    P, N = random_grasp(rng, 3, 3)
    mu = np.array([0.2, 0.5, 1.0])
    cs = ContactSet(P, N, friction=mu)
    b = cone_basis(cs, m)
    assert b.is_polyhedral and b.size == 3 * m and b.n_nonneg == 3 * m
    assert np.all(b.normal)
    frame = cs.tangent_frame()
    for i in range(3):
        E = b.forces[b.owner == i]
        assert E.shape == (m, 3)
        n = cs.normals[i]
        # normal component 1 (docs/conventions.md), tangential part of length exactly μ:
        # the edges lie on the boundary of the exact cone (inscribed).
        assert np.allclose(E @ n, 1.0)
        T = E - n
        assert np.allclose(np.linalg.norm(T, axis=1), mu[i])
        # θ_j = 2πj/m measured in the frame (u, v): the edge set is
        # {n + μ(cos θ_j u + sin θ_j v)}.
        th = 2 * np.pi * np.arange(m) / m
        want = n + mu[i] * (np.cos(th)[:, None] * frame[i, 0] + np.sin(th)[:, None] * frame[i, 1])
        assert np.allclose(sorted(map(tuple, np.round(E, 10))),
                           sorted(map(tuple, np.round(want, 10))))
        # the ring sums to zero: the mean edge is the normal
        assert np.allclose(E.mean(axis=0), n)


def test_soft_polyhedral_cone_is_the_box_prism():
    m = 4
    cs = ContactSet([[1.0, 0, 0]], [[-1.0, 0, 0]], 0.5, "soft", torsion=0.1)
    b = cone_basis(cs, m)
    assert b.is_polyhedral and b.size == 2 * m
    # each edge appears with +γ and −γ torsion: generators of ‖t‖ ≤ μc, |τ| ≤ γc
    pairs = sorted((tuple(np.round(f, 10)), round(float(t), 10))
                   for f, t in zip(b.forces, b.moments))
    edges = sorted({p[0] for p in pairs})
    assert len(edges) == m
    for e in edges:
        assert (e, 0.1) in pairs and (e, -0.1) in pairs


def test_mixed_models_polyhedral_owner_grouping():
    pts = [[1.0, 0, 0], [-1.0, 0, 0], [0, 1.0, 0]]
    nrm = [[-1.0, 0, 0], [1.0, 0, 0], [0, -1.0, 0]]
    cs = ContactSet(pts, nrm, [0.5, 0.0, 0.5], ["soft", "frictionless", "hard"],
                    torsion=[0.1, 0.0, 0.0])
    b = cone_basis(cs, 6)
    counts = np.bincount(b.owner, minlength=3)
    assert list(counts) == [12, 1, 6]
    # every column's force has unit normal component along its owner's normal
    assert np.allclose(np.einsum("ij,ij->i", b.forces, cs.normals[b.owner]), 1.0)


# ------------------------------------------------- hard contacts in blocks
@pytest.mark.parametrize("cone", [3, 8, "exact"])
def test_hard_contacts_basis_is_in_contact_blocks(cone):
    # Every contact hard with μ > 0: contact i owns the r columns from i·r (r = m, or
    # 3 for the exact cone), written out here from the module docstring's formulas.
    rng = np.random.default_rng(3)
    P, N = random_grasp(rng, 3, 5, spread=0.6)
    mu = np.array([0.2, 0.5, 1.0, 0.3, 0.7])
    cs = ContactSet(P, N, friction=mu)
    basis = cone_basis(cs, cone)
    frame = cs.tangent_frame()
    n = cs.normals
    if cone == "exact":
        r = 3
        expected = np.concatenate([[n[i], mu[i] * frame[i, 0], mu[i] * frame[i, 1]]
                                   for i in range(5)])
        assert basis.soc_sizes == (3,) * 5 and basis.n_nonneg == 0
        assert np.array_equal(basis.normal, np.tile([True, False, False], 5))
    else:
        r = cone
        theta = 2 * np.pi * np.arange(cone) / cone
        expected = np.concatenate([[n[i] + mu[i] * (np.cos(t) * frame[i, 0]
                                                     + np.sin(t) * frame[i, 1])
                                    for t in theta] for i in range(5)])
        assert basis.soc_sizes == () and basis.n_nonneg == 5 * cone and basis.normal.all()
    assert basis.block == r
    assert np.allclose(basis.forces, expected, atol=1e-15)
    assert np.array_equal(basis.owner, np.repeat(np.arange(5), r))
    assert not basis.moments.any()


@pytest.mark.parametrize("cone", [8, "exact"])
def test_block_wrenches_match_the_generic_formula(cone):
    from closure.wrenches import basis_wrenches, reference, wrenches

    rng = np.random.default_rng(4)
    P, N = random_grasp(rng, 3, 4, spread=0.6)
    cs = ContactSet(P * 3.0, N, friction=0.5)
    basis = cone_basis(cs, cone)
    c, rho = reference(cs)
    W = basis_wrenches(cs, basis, c, rho)
    expected = wrenches(cs.points[basis.owner], basis.forces, c, rho)
    assert W.shape == expected.shape == (6, basis.size)
    assert np.allclose(W, expected, atol=1e-14)


def test_a_cone_beyond_the_memory_budget_is_refused_before_allocating():
    # cone=10**6 used to abort the whole process; the bound is the documented budget
    from closure import examples, force_closure
    from closure.tolerances import MAX_CONE_EDGES

    assert check_cone(MAX_CONE_EDGES) == MAX_CONE_EDGES
    with pytest.raises(ValueError, match=f"at most {MAX_CONE_EDGES} edges"):
        force_closure(examples.sphere_three(0.5), cone=10**6)
