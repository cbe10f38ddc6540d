"""Tests of closure.contacts: ContactSet, validation, tangent frames, concatenation."""

import numpy as np
import pytest

import closure
from closure import ContactSet, concatenate

from closure_checks import random_grasp


def planar3():
    return ContactSet([[0, 0], [2, 0], [1, 3]], [[3, 4], [-1, 0], [0, -2]],
                      friction=[0.0, 0.5, 0.25])


# ------------------------------------------------------------------ construction
def test_dimension_and_wrench_dimension():
    cs = planar3()
    assert cs.dim == 2 and cs.wrench_dim == 3
    cs3 = ContactSet(np.zeros((4, 3)), np.tile([0, 0, 1.0], (4, 1)))
    assert cs3.dim == 3 and cs3.wrench_dim == 6


def test_arrays_are_float_numpy():
    cs = planar3()
    for arr in (cs.points, cs.normals, cs.friction, cs.torsion):
        assert isinstance(arr, np.ndarray) and arr.dtype == float
    assert cs.points.shape == (3, 2) and cs.friction.shape == (3,)


def test_normals_are_normalised():
    cs = planar3()
    # (3, 4) has length 5: (0.6, 0.8); (0, -2) -> (0, -1)
    assert np.allclose(cs.normals[0], [0.6, 0.8])
    assert np.allclose(cs.normals[2], [0.0, -1.0])
    assert np.allclose(np.linalg.norm(cs.normals, axis=1), 1.0)
    # points are not touched
    assert np.array_equal(cs.points, [[0, 0], [2, 0], [1, 3]])


def test_inputs_are_copied():
    pts = np.array([[0.0, 0.0], [1.0, 0.0]])
    nrm = np.array([[1.0, 0.0], [-1.0, 0.0]])
    cs = ContactSet(pts, nrm)
    pts[0, 0] = 99.0
    nrm[0, 0] = 99.0
    assert cs.points[0, 0] == 0.0 and cs.normals[0, 0] == 1.0


def test_single_contact_from_1d_arrays():
    cs = ContactSet([1.0, 2.0, 3.0], [0.0, 0.0, -1.0], friction=0.3)
    assert len(cs) == 1 and cs.dim == 3
    assert np.allclose(cs.points, [[1, 2, 3]])


def test_scalar_friction_broadcasts():
    cs = ContactSet(np.zeros((3, 2)), [[1, 0], [0, 1], [-1, 0]], friction=0.4)
    assert np.allclose(cs.friction, 0.4)
    assert np.allclose(cs.torsion, 0.0)


def test_model_auto_follows_friction():
    cs = planar3()
    assert list(cs.models) == ["frictionless", "hard", "hard"]
    cs = ContactSet(np.zeros((2, 3)), [[1, 0, 0], [-1, 0, 0]], friction=0.0)
    assert list(cs.models) == ["frictionless", "frictionless"]


def test_explicit_models():
    pts = np.zeros((3, 3))
    nrm = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    assert list(ContactSet(pts, nrm, 0.5, "hard").models) == ["hard"] * 3
    assert list(ContactSet(pts, nrm, 0.5, "frictionless").models) == ["frictionless"] * 3
    cs = ContactSet(pts, nrm, 0.5, "soft", torsion=0.1)
    assert list(cs.models) == ["soft"] * 3 and np.allclose(cs.torsion, 0.1)
    mixed = ContactSet(pts, nrm, [0.5, 0.0, 0.5], ["hard", "frictionless", "soft"],
                       torsion=[0.0, 0.0, 0.2])
    assert list(mixed.models) == ["hard", "frictionless", "soft"]


def test_len_and_repr():
    cs = planar3()
    assert len(cs) == 3
    text = repr(cs)
    assert "3 contacts" in text and "2D" in text and len(text) < 120


# ---------------------------------------------------------------------- indexing
def test_index_by_int_gives_one_contact_set():
    cs = planar3()
    one = cs[1]
    assert isinstance(one, ContactSet) and len(one) == 1
    assert np.allclose(one.points, [[2, 0]]) and np.allclose(one.normals, [[-1, 0]])
    assert one.friction[0] == 0.5 and list(one.models) == ["hard"]
    last = cs[-1]
    assert np.allclose(last.points, [[1, 3]])
    assert cs[np.int64(0)].friction[0] == 0.0


def test_index_by_slice():
    cs = planar3()
    sub = cs[1:]
    assert len(sub) == 2
    assert np.allclose(sub.points, cs.points[1:])
    assert np.allclose(sub.normals, cs.normals[1:])
    assert np.allclose(sub.friction, [0.5, 0.25])
    assert len(cs[::2]) == 2 and np.allclose(cs[::2].points, cs.points[[0, 2]])


def test_index_by_index_array_and_mask():
    cs = planar3()
    sub = cs[np.array([2, 0])]
    assert np.allclose(sub.points, [[1, 3], [0, 0]])
    assert list(sub.models) == ["hard", "frictionless"]
    assert np.allclose(sub.friction, [0.25, 0.0])
    sub = cs[[0, 0, 1]]
    assert len(sub) == 3
    mask = np.array([True, False, True])
    assert np.allclose(cs[mask].points, cs.points[mask])


def test_subset_is_a_working_contact_set():
    cs = planar3()
    sub = cs[[0, 2]]
    assert sub.dim == 2 and sub.wrench_dim == 3
    assert sub.tangent_frame().shape == (2, 2)
    both = sub + cs[1]
    assert len(both) == 3


# ---------------------------------------------------------------- concatenation
def test_concatenation_plus_and_function():
    a = planar3()
    b = ContactSet([[5, 5]], [[0, 1]], friction=0.7)
    ab = a + b
    assert len(ab) == 4
    assert np.allclose(ab.points, np.vstack([a.points, b.points]))
    assert np.allclose(ab.normals, np.vstack([a.normals, b.normals]))
    assert np.allclose(ab.friction, [0.0, 0.5, 0.25, 0.7])
    assert list(ab.models) == ["frictionless", "hard", "hard", "hard"]
    abc = concatenate([a, b, a])
    assert len(abc) == 7 and np.allclose(abc.points[4:], a.points)
    assert closure.concatenate is concatenate


def test_concatenation_keeps_models_and_torsion():
    a = ContactSet([[1, 0, 0]], [[-1, 0, 0]], 0.5, "soft", torsion=0.2)
    b = ContactSet([[-1, 0, 0]], [[1, 0, 0]], 0.5, "hard")
    ab = a + b
    assert list(ab.models) == ["soft", "hard"]
    assert np.allclose(ab.torsion, [0.2, 0.0])


def test_concatenate_rejects_mixed_dimensions_and_empty():
    a = planar3()
    b = ContactSet([[0, 0, 0]], [[0, 0, 1]])
    with pytest.raises(ValueError, match="sets"):
        concatenate([a, b])
    with pytest.raises(ValueError, match="sets"):
        concatenate([])
    with pytest.raises(ValueError, match="sets"):
        concatenate([a, "not a contact set"])


# ----------------------------------------------------------------- tangent frames
def test_planar_tangent_is_normal_rotated_plus_90():
    cs = planar3()
    t = cs.tangent_frame()
    assert t.shape == (3, 2)
    n = cs.normals
    assert np.allclose(np.einsum("ij,ij->i", t, n), 0.0)
    assert np.allclose(np.linalg.norm(t, axis=1), 1.0)
    # rotated by +90 degrees: n × t = +1 (counter-clockwise)
    assert np.allclose(n[:, 0] * t[:, 1] - n[:, 1] * t[:, 0], 1.0)
    # (1, 0) rotated by +90° is (0, 1); (0.6, 0.8) -> (-0.8, 0.6)
    assert np.allclose(ContactSet([[0, 0]], [[1, 0]]).tangent_frame(), [[0, 1]])
    assert np.allclose(t[0], [-0.8, 0.6])


@pytest.mark.parametrize("seed", range(5))
def test_spatial_tangent_frames_orthonormal_and_right_handed(seed):
    rng = np.random.default_rng(seed)
    P, N = random_grasp(rng, 3, 20)
    # include axis-aligned normals and ties between components
    N[:6] = [[1, 0, 0], [0, -1, 0], [0, 0, 1], [1, 1, 1], [-1, 1, 0], [0, 0, -3]]
    cs = ContactSet(P, N, friction=0.5)
    frame = cs.tangent_frame()
    assert frame.shape == (20, 2, 3)
    u, v, n = frame[:, 0], frame[:, 1], cs.normals
    assert np.allclose(np.linalg.norm(u, axis=1), 1.0)
    assert np.allclose(np.linalg.norm(v, axis=1), 1.0)
    assert np.allclose(np.einsum("ij,ij->i", u, v), 0.0, atol=1e-12)
    assert np.allclose(np.einsum("ij,ij->i", u, n), 0.0, atol=1e-12)
    assert np.allclose(np.einsum("ij,ij->i", v, n), 0.0, atol=1e-12)
    # right-handed (u, v, n): u × v = n, det [u v n] = +1
    assert np.allclose(np.cross(u, v), n)
    assert np.allclose(np.linalg.det(np.stack([u, v, n], axis=2)), 1.0)


# ------------------------------------------------------------------ derived sets
def test_frictionless_and_with_friction():
    cs = planar3()
    fl = cs.frictionless()
    assert list(fl.models) == ["frictionless"] * 3
    assert np.allclose(fl.friction, 0.0)
    assert np.allclose(fl.points, cs.points) and np.allclose(fl.normals, cs.normals)
    wf = cs.with_friction(0.9)
    assert list(wf.models) == ["hard"] * 3 and np.allclose(wf.friction, 0.9)


def test_transformed_is_rigid_motion():
    cs = planar3()
    th = 0.3
    R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    moved = cs.transformed(R, [1.0, -2.0])
    assert np.allclose(moved.points, cs.points @ R.T + [1.0, -2.0])
    assert np.allclose(moved.normals, cs.normals @ R.T)
    assert np.allclose(moved.friction, cs.friction)
    with pytest.raises(ValueError, match="rotation"):
        cs.transformed(np.eye(3))


# -------------------------------------------------------------------- bad input
GOOD_P = [[0.0, 0.0], [1.0, 0.0]]
GOOD_N = [[1.0, 0.0], [-1.0, 0.0]]


@pytest.mark.parametrize("points", [np.zeros((3, 4)), np.zeros((2, 1)), np.zeros((2, 2, 2))])
def test_points_of_wrong_shape(points):
    with pytest.raises(ValueError, match="points"):
        ContactSet(points, np.ones(points.shape))


def test_points_1d_of_wrong_size():
    with pytest.raises(ValueError, match="points"):
        ContactSet(np.zeros(5), GOOD_N)


def test_ragged_points_name_the_argument():
    # A ragged list is a wrong shape too: the message must name `points`
    # (docs/conventions.md: never a bare numpy error from deep inside).
    with pytest.raises(ValueError, match="points"):
        ContactSet([[0.0, 0.0], [1.0]], GOOD_N)


@pytest.mark.parametrize("normals", [np.ones((3, 2)), np.ones((2, 3)), np.ones(2 * 2)])
def test_normals_of_wrong_shape(normals):
    with pytest.raises(ValueError, match="normals"):
        ContactSet(GOOD_P, normals)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_points(bad):
    with pytest.raises(ValueError, match="points"):
        ContactSet([[0.0, bad], [1.0, 0.0]], GOOD_N)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_normals(bad):
    with pytest.raises(ValueError, match="normals"):
        ContactSet(GOOD_P, [[bad, 0.0], [-1.0, 0.0]])


def test_zero_normal():
    with pytest.raises(ValueError, match="normals"):
        ContactSet(GOOD_P, [[0.0, 0.0], [-1.0, 0.0]])
    with pytest.raises(ValueError, match="normals"):
        ContactSet([[0, 0, 0]], [[0, 0, 0]])


@pytest.mark.parametrize("friction", [-0.1, [0.5, -1e-3], np.nan, np.inf, [0.5, 0.5, 0.5]])
def test_bad_friction(friction):
    with pytest.raises(ValueError, match="friction"):
        ContactSet(GOOD_P, GOOD_N, friction=friction)


@pytest.mark.parametrize("torsion", [-0.1, np.nan, [0.1]])
def test_bad_torsion(torsion):
    pts = [[1, 0, 0], [-1, 0, 0]]
    nrm = [[-1, 0, 0], [1, 0, 0]]
    with pytest.raises(ValueError, match="torsion"):
        ContactSet(pts, nrm, 0.5, "soft", torsion=torsion)


def test_torsion_with_auto_model():
    with pytest.raises(ValueError, match="torsion"):
        ContactSet([[1, 0, 0]], [[-1, 0, 0]], 0.5, "auto", torsion=0.1)


@pytest.mark.parametrize("model", ["sticky", "Hard", "", ["hard", "glue"], ["hard"]])
def test_unknown_model(model):
    with pytest.raises(ValueError, match="model"):
        ContactSet(GOOD_P, GOOD_N, friction=0.5, model=model)


def test_soft_model_in_the_plane():
    with pytest.raises(ValueError, match="model"):
        ContactSet(GOOD_P, GOOD_N, friction=0.5, model="soft", torsion=0.1)
    with pytest.raises(ValueError, match="model"):
        ContactSet(GOOD_P, GOOD_N, friction=0.5, model=["hard", "soft"])


def test_check_reference_is_the_one_validator_of_c_and_rho():
    from closure.contacts import check_reference

    c, rho = check_reference([1, 2], 3, 2)
    assert np.array_equal(c, [1.0, 2.0]) and not c.flags.writeable and rho == 3.0
    assert check_reference(None, None, 3) == (None, None)
    for bad in ([1, 2, 3], [np.nan, 0.0], "ab"):
        with pytest.raises(ValueError, match="center"):
            check_reference(bad, None, 2)
    for bad in (0.0, -1.0, np.inf, np.nan, "2", True, [1.0]):
        with pytest.raises(ValueError, match="scale"):
            check_reference(None, bad, 2)


def test_model_is_deprecated_for_model_codes():
    cs = ContactSet([[0, 0], [1, 0]], [[1, 0], [-1, 0]], friction=[0.0, 0.5])
    assert np.array_equal(cs.model_codes, [0, 1])
    assert list(cs.models) == ["frictionless", "hard"]
    with pytest.warns(DeprecationWarning, match="model_codes"):
        assert np.array_equal(cs.model, cs.model_codes)
    with pytest.warns(DeprecationWarning, match="model_codes"):
        cs.model = np.array([1, 1], dtype=np.int8)
    assert np.array_equal(cs.model_codes, [1, 1])


def test_friction_beyond_the_bound_is_refused_up_front_and_large_friction_is_answered():
    # μ = 1e12 used to end in a CertificateError from the rank test in the plane; it is
    # refused with the bound, and μ at the bound is still decided: two antipodal fingers
    # squeezing a square close it with margin 1/4 for any μ > 0 (the README's example)
    from closure import force_closure
    from closure.tolerances import MAX_FRICTION

    with pytest.raises(ValueError, match=r"friction must be at most 1e\+06"):
        ContactSet([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], friction=1e12)
    square = ContactSet([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], friction=MAX_FRICTION)
    res = force_closure(square)
    assert res.closed and res.margin == pytest.approx(0.25, rel=1e-9)


@pytest.mark.parametrize("make, name", [
    (lambda: ContactSet([[0, 0]], [[1j, 0]]), "normals"),                 # complex
    (lambda: ContactSet([["0", "0"]], [[1, 0]]), "points"),               # strings
    (lambda: ContactSet([[0, 0]], [[1, 0]], friction="0.5"), "friction"),
    (lambda: ContactSet([[0, 0]], [[1, 0]], friction=True), "friction"),
    (lambda: ContactSet([[0, 0, 0]], [[1, 0, 0]], friction=0.5, model="hard", torsion=0.1),
     "torsion"),
])
def test_inputs_that_used_to_be_converted_silently_are_refused(make, name):
    with pytest.raises(ValueError, match=name):
        make()


def test_transformed_takes_only_rigid_motions():
    cs = ContactSet([[1, 0], [-1, 0]], [[-1, 0], [1, 0]], friction=0.5)
    quarter = np.array([[0.0, -1.0], [1.0, 0.0]])           # rotation by 90°: orthogonal
    moved = cs.transformed(quarter, [1.0, 2.0])
    assert np.allclose(moved.points, [[1.0, 3.0], [1.0, 1.0]])
    for bad, name in ((2 * quarter, "orthogonal"), (np.full((2, 2), np.nan), "finite"),
                      (np.eye(3), "rotation")):
        with pytest.raises(ValueError, match=name):
            cs.transformed(bad)
    with pytest.raises(ValueError, match="translation"):
        cs.transformed(quarter, [np.inf, 0.0])


def test_bad_indices_get_our_own_messages_and_iteration_still_ends():
    cs = ContactSet([[0, 0], [1, 0]], [[1, 0], [-1, 0]])
    with pytest.raises(IndexError, match="out of range for 2 contacts"):
        cs[5]
    with pytest.raises(ValueError, match="index must be"):
        cs["a"]
    assert len(list(cs)) == 2 and len(cs[[True, False]]) == 1
