"""Tests of closure.wrenches: the grasp map, cone-edge wrenches, reference c and ρ."""

import numpy as np
import pytest

from closure import ContactSet, WrenchMatrix, examples, wrench_matrix
from closure.wrenches import reference

from closure_checks import cross2, generator_wrenches, random_grasp, sort_columns, wrench_of


def spatial(model, k=3, friction=0.5, torsion=0.1, seed=0):
    rng = np.random.default_rng(seed)
    P, N = random_grasp(rng, 3, k)
    return ContactSet(P, N, friction=friction, model=model,
                      torsion=torsion if model == "soft" else 0.0)


# ------------------------------------------------------------------------ shapes
@pytest.mark.parametrize("model, cone, per_contact", [
    ("frictionless", "exact", 1), ("frictionless", 8, 1),
    ("hard", "exact", 3), ("hard", 4, 4), ("hard", 8, 8),
    ("soft", "exact", 4), ("soft", 4, 8), ("soft", 6, 12),
])
def test_spatial_shapes(model, cone, per_contact):
    cs = spatial(model, k=3, friction=0.0 if model == "frictionless" else 0.5)
    wm = wrench_matrix(cs, cone)
    assert isinstance(wm, WrenchMatrix)
    assert isinstance(wm.matrix, np.ndarray)
    assert wm.matrix.shape == (6, 3 * per_contact)
    assert wm.contact.shape == (3 * per_contact,)
    assert list(np.bincount(wm.contact)) == [per_contact] * 3


@pytest.mark.parametrize("friction, cone, per_contact", [
    (0.0, "exact", 1), (0.0, 5, 1), (0.5, "exact", 2), (0.5, 3, 2), (0.5, 16, 2),
])
def test_planar_shapes(friction, cone, per_contact):
    rng = np.random.default_rng(1)
    P, N = random_grasp(rng, 2, 4)
    wm = wrench_matrix(ContactSet(P, N, friction=friction), cone)
    assert wm.matrix.shape == (3, 4 * per_contact)
    assert wm.center.shape == (2,)


def test_mixed_models_shape():
    pts = [[1.0, 0, 0], [-1.0, 0, 0], [0, 1.0, 0]]
    nrm = [[-1.0, 0, 0], [1.0, 0, 0], [0, -1.0, 0]]
    cs = ContactSet(pts, nrm, [0.5, 0.0, 0.5], ["soft", "frictionless", "hard"],
                    torsion=[0.1, 0.0, 0.0])
    assert wrench_matrix(cs).matrix.shape == (6, 4 + 1 + 3)
    assert wrench_matrix(cs, 5).matrix.shape == (6, 10 + 1 + 5)


# ------------------------------------------------------------ hand-derived columns
def test_planar_edge_columns_by_hand():
    # p = (1, 0), n = (−1, 0), μ = 0.5. t = n rotated +90° = (0, −1), so the
    # edges n ± μt are (−1, −0.5) and (−1, 0.5). With c = (0, 0) and ρ = 2 the
    # torques are (p − c) × f / ρ = (px fy − py fx) / 2 = (1·(∓0.5) − 0) / 2 = ∓0.25.
    cs = ContactSet([[1.0, 0.0]], [[-1.0, 0.0]], friction=0.5)
    wm = wrench_matrix(cs, cone=8, center=[0.0, 0.0], scale=2.0)
    want = np.array([[-1.0, -1.0], [-0.5, 0.5], [-0.25, 0.25]])
    assert np.allclose(sort_columns(wm.matrix), sort_columns(want))
    assert np.allclose(wm.center, [0, 0]) and wm.scale == 2.0
    # "exact" in the plane is the grasp map (n, t): columns (−1, 0, 0) and
    # (0, −1, (1·(−1) − 0)/2 = −0.5).
    gm = wrench_matrix(cs, "exact", center=[0.0, 0.0], scale=2.0)
    assert np.allclose(gm.matrix, [[-1.0, 0.0], [0.0, -1.0], [0.0, -0.5]])


def test_planar_edge_columns_with_default_reference():
    # Two contacts p1 = (1, 0), n1 = (−1, 0) and p2 = (−1, 2), n2 = (0, −1), μ = 0.5.
    # Default c = mean = (0, 1); ρ = max ‖p − c‖ = ‖(1, −1)‖ = √2 (both are √2).
    # Contact 1: t1 = (0, −1), edges (−1, ∓0.5); r1 = (1, −1):
    #   τ = (rx fy − ry fx)/ρ = (1·(∓0.5) − (−1)(−1))/√2 = (∓0.5 − 1)/√2.
    # Contact 2: t2 = (1, 0), edges (±0.5, −1); r2 = (−1, 1):
    #   τ = ((−1)(−1) − 1·(±0.5))/√2 = (1 ∓ 0.5)/√2.
    cs = ContactSet([[1.0, 0.0], [-1.0, 2.0]], [[-1.0, 0.0], [0.0, -1.0]], friction=0.5)
    wm = wrench_matrix(cs, cone=4)
    r2 = np.sqrt(2.0)
    want = np.array([
        [-1.0, -1.0, 0.5, -0.5],
        [-0.5, 0.5, -1.0, -1.0],
        [(-0.5 - 1) / r2, (0.5 - 1) / r2, (1 - 0.5) / r2, (1 + 0.5) / r2],
    ])
    assert np.allclose(wm.center, [0.0, 1.0])
    assert np.isclose(wm.scale, r2)
    assert np.allclose(sort_columns(wm.matrix), sort_columns(want))
    assert list(np.bincount(wm.contact)) == [2, 2]


def test_spatial_frictionless_column_by_hand():
    # p = (0, 1, 0), n = (1, 0, 0): p × n = (1·0 − 0·0, 0·1 − 0·0, 0·0 − 1·1) = (0, 0, −1).
    # With c = 0, ρ = 2: column (1, 0, 0, 0, 0, −0.5).
    cs = ContactSet([[0.0, 1.0, 0.0]], [[1.0, 0.0, 0.0]])
    wm = wrench_matrix(cs, center=np.zeros(3), scale=2.0)
    assert np.allclose(wm.matrix[:, 0], [1, 0, 0, 0, 0, -0.5])


def test_spatial_hard_grasp_map_columns():
    # Grasp map of a hard contact: wrenches of n, u, v with (u, v) the tangent frame.
    cs = ContactSet([[0.0, 1.0, 0.0]], [[1.0, 0.0, 0.0]], friction=0.3)
    c, rho = np.array([0.0, 0.0, 0.5]), 3.0
    wm = wrench_matrix(cs, center=c, scale=rho)
    u, v = cs.tangent_frame()[0]
    p = cs.points[0]
    for col, f in zip(wm.matrix.T, [cs.normals[0], u, v]):
        assert np.allclose(col, np.concatenate([f, np.cross(p - c, f) / rho]))


def test_soft_torsion_column_is_pure_moment_about_normal():
    # The 4th grasp-map column of a soft contact: a unit moment about n,
    # wrench (0, n/ρ).
    cs = ContactSet([[1.0, 0, 0], [-1.0, 0, 0]], [[-1.0, 0, 0], [1.0, 0, 0]], 0.5, "soft",
                    torsion=0.1)
    wm = wrench_matrix(cs, scale=2.0)
    cols = wm.matrix[:, wm.contact == 0]
    assert np.allclose(cols[:, 3], [0, 0, 0, -0.5, 0, 0])
    # polyhedral: (edge_j, ±γ) moments: the torque differs by ±γ n / ρ
    pm = wrench_matrix(cs, 4, scale=2.0).matrix
    G = generator_wrenches(cs, 4, np.zeros(3), 2.0)
    assert np.allclose(sort_columns(pm), sort_columns(G))


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("m", [3, 8])
def test_polyhedral_matrix_matches_independent_construction(seed, m):
    rng = np.random.default_rng(seed)
    P, N = random_grasp(rng, 3, 4)
    cs = ContactSet(P, N, friction=rng.uniform(0.1, 1.0, 4))
    wm = wrench_matrix(cs, m)
    # our own: wrench (f, (p − c) × f / ρ) of every inscribed edge, c = mean, ρ = max dist
    c = P.mean(axis=0)
    rho = np.linalg.norm(P - c, axis=1).max()
    G = generator_wrenches(cs, m, c, rho)
    assert np.allclose(wm.center, c) and np.isclose(wm.scale, rho)
    assert np.allclose(sort_columns(wm.matrix), sort_columns(G))


def test_planar_random_matches_independent_construction():
    rng = np.random.default_rng(11)
    P, N = random_grasp(rng, 2, 5)
    cs = ContactSet(P, N, friction=[0.0, 0.3, 0.6, 0.0, 1.0])
    c, rho = np.array([0.2, -0.1]), 1.7
    wm = wrench_matrix(cs, 8, center=c, scale=rho)
    cols = []
    for p, n, mu in zip(cs.points, cs.normals, cs.friction):
        t = np.array([-n[1], n[0]])
        for f in ([n] if mu == 0 else [n + mu * t, n - mu * t]):
            cols.append([f[0], f[1], cross2(p - c, f)[0] / rho])
    assert np.allclose(sort_columns(wm.matrix), sort_columns(np.array(cols).T))


# ------------------------------------------------------------- reference c and ρ
def test_default_center_is_mean_and_scale_is_max_distance():
    # points (0,0), (2,0), (1,3): mean (1,1); distances √2, √2, 2 → ρ = 2
    cs = ContactSet([[0, 0], [2, 0], [1, 3]], [[1, 1], [-1, 1], [0, -1]])
    wm = wrench_matrix(cs)
    assert np.allclose(wm.center, [1, 1]) and np.isclose(wm.scale, 2.0)


def test_scale_defaults_to_max_distance_from_given_center():
    cs = ContactSet([[0, 0], [2, 0], [1, 3]], [[1, 1], [-1, 1], [0, -1]])
    wm = wrench_matrix(cs, center=[0.0, 0.0])
    assert np.isclose(wm.scale, np.sqrt(10.0))  # ‖(1, 3)‖


def test_scale_is_one_when_all_contacts_at_center():
    cs = ContactSet([[1.0, 1.0, 1.0]] * 2, [[1, 0, 0], [0, 1, 0]])
    wm = wrench_matrix(cs)
    assert np.allclose(wm.center, [1, 1, 1]) and wm.scale == 1.0


def test_change_of_reference_is_the_expected_linear_map():
    # torque about c2 = torque about c1 + (c1 − c2) × f: τ2 ρ2 = τ1 ρ1 + (c1 − c2) × f
    rng = np.random.default_rng(5)
    P, N = random_grasp(rng, 3, 4)
    cs = ContactSet(P, N, friction=0.5)
    c1, r1 = np.zeros(3), 1.0
    c2, r2 = np.array([0.3, -1.0, 2.0]), 4.0
    W1 = wrench_matrix(cs, 6, c1, r1).matrix
    W2 = wrench_matrix(cs, 6, c2, r2).matrix
    assert np.allclose(W1[:3], W2[:3])
    assert np.allclose(W2[3:] * r2, W1[3:] * r1 + np.cross(c1 - c2, W1[:3].T).T)


@pytest.mark.parametrize("center", [[0.0, 0.0, 0.0], [np.nan, 0.0], [np.inf, 0.0], [1.0], 3.0,
                                    [[0.0, 0.0]]])
def test_bad_center(center):
    cs = ContactSet([[1.0, 0.0], [-1.0, 0.0]], [[-1.0, 0.0], [1.0, 0.0]], friction=0.5)
    with pytest.raises(ValueError, match="center"):
        wrench_matrix(cs, center=center)


@pytest.mark.parametrize("scale", [0.0, -1.0, np.nan, np.inf])
def test_bad_scale(scale):
    cs = ContactSet([[1.0, 0.0], [-1.0, 0.0]], [[-1.0, 0.0], [1.0, 0.0]], friction=0.5)
    with pytest.raises(ValueError, match="scale"):
        wrench_matrix(cs, scale=scale)


@pytest.mark.parametrize("scale", [[1.0, 2.0], "big"])
def test_scale_of_wrong_type_names_the_argument(scale):
    # A vector or a string for the (scalar) scale is bad input: docs/conventions.md wants a
    # ValueError that names `scale`, not numpy's/float()'s own message or a TypeError.
    cs = ContactSet([[1.0, 0.0], [-1.0, 0.0]], [[-1.0, 0.0], [1.0, 0.0]], friction=0.5)
    with pytest.raises(ValueError, match="scale"):
        wrench_matrix(cs, scale=scale)


@pytest.mark.parametrize("cone", [2, "poly", 0])
def test_bad_cone(cone):
    cs = ContactSet([[1.0, 0.0], [-1.0, 0.0]], [[-1.0, 0.0], [1.0, 0.0]], friction=0.5)
    with pytest.raises(ValueError, match="cone"):
        wrench_matrix(cs, cone)


def test_not_a_contact_set():
    with pytest.raises(ValueError, match="contacts"):
        wrench_matrix(np.zeros((2, 2)))


def test_wrench_of_helper_agrees_with_library():
    # sanity of the test helper itself on one derived case (see test_spatial_frictionless...)
    assert np.allclose(wrench_of([0, 1, 0], [1, 0, 0], [0, 0, 0], 2.0), [1, 0, 0, 0, 0, -0.5])


def test_grasp_arrays_chooses_the_path_in_one_place():
    # all-hard spatial grasps take the compiled kernel when it is on (it also gives the Gram
    # extremes of the rank screen); everything else, and the kernel switched off, numpy;
    # both give the same reference, basis and W
    from closure import kernels
    from closure.wrenches import grasp_arrays

    hard = examples.sphere_three(0.5)
    numpy_hard = None
    previous = kernels.set_enabled(False)
    try:
        numpy_hard = grasp_arrays(hard, "exact")
    finally:
        kernels.set_enabled(previous)
    assert numpy_hard.gram is None
    c, rho = reference(hard)
    assert np.allclose(numpy_hard.center, c) and numpy_hard.scale == rho
    if kernels.enabled():
        compiled = grasp_arrays(hard, "exact")
        lam = np.linalg.eigvalsh(compiled.W @ compiled.W.T)
        assert np.allclose(compiled.gram, (lam[0], lam[-1]), rtol=1e-10, atol=1e-12)
        assert np.allclose(compiled.W, numpy_hard.W, atol=1e-13)
        assert np.array_equal(compiled.basis.owner, numpy_hard.basis.owner)
    planar = examples.antipodal_square(0.5)
    assert grasp_arrays(planar, "exact").gram is None
