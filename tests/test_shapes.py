"""Tests of closure.shapes and closure.shapes.base: bad input and what every shape shares.

Distances to the boundary, inside tests and centroids are computed here by
hand, independently of the code under test.
"""

import numpy as np
import pytest

from closure import shapes

L_SHAPE = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]


# =============================================================================== bad input
@pytest.mark.parametrize("verts, match", [
    ([[0, 0], [1, 0]], "at least 3"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], r"\(k, 2\)"),
    ([[0, 0], [1, np.nan], [0, 1]], "finite"),
    ([[0, 0], [1, 1], [2, 2]], "nonzero area"),
    ([[0, 0], [1, 0], [1, 0], [0, 1]], "repeat"),
    ([[0, 0], [1, 0], [0, 1], [0, 0]], "repeat"),
    ([[0, 0], [2, 2], [2, 0], [0, 1]], "simple"),  # a bow tie (signed area ≠ 0)
    ([[0, 0], [2, 0], [1, 0], [1, 1]], "simple"),  # folds back along y = 0
    ([[0, 0], [2, 0], [2, 2], [1, 0], [0, 2]], "simple"),  # vertex (1, 0) touches edge 0
    ("abc", "vertices"),
])
def test_polygon_bad_vertices(verts, match):
    with pytest.raises(ValueError, match=match):
        shapes.polygon(verts)


@pytest.mark.parametrize("make, match", [
    (lambda: shapes.disc(0), "radius"),
    (lambda: shapes.disc(-1), "radius"),
    (lambda: shapes.disc(np.nan), "radius"),
    (lambda: shapes.disc("big"), "radius"),
    (lambda: shapes.ellipse(1, 0), "b"),
    (lambda: shapes.ellipse(np.inf, 1), "a"),
    (lambda: shapes.box([1]), "sizes"),
    (lambda: shapes.box([1, -1]), "sizes"),
    (lambda: shapes.box([1, 2, np.nan]), "sizes"),
    (lambda: shapes.box([[1, 2], [3, 4]]), "sizes"),
    (lambda: shapes.sphere(0), "radius"),
    (lambda: shapes.cylinder(1, 0), "height"),
    (lambda: shapes.cylinder(-1, 1), "radius"),
    (lambda: shapes.point_cloud(np.zeros((3, 2)), np.zeros((3, 3))), "normals"),
    (lambda: shapes.point_cloud(np.zeros((3, 2)), np.zeros((3, 2))), "nonzero"),
    (lambda: shapes.point_cloud(np.zeros(3), np.ones(3)), "points"),
    (lambda: shapes.point_cloud([[0, 0], [1, 0]], [[1, 0], [1, 0]], centroid=[0, 0, 0]),
     "centroid"),
])
def test_bad_shape_arguments(make, match):
    with pytest.raises(ValueError, match=match):
        make()


@pytest.mark.parametrize("kwargs, match", [
    ({}, "exactly one of n"),
    ({"n": 5, "spacing": 0.1}, "exactly one of n"),
    ({"n": 0}, "n must be"),
    ({"n": 2.5}, "n must be"),
    ({"n": True}, "n must be"),
    ({"spacing": -1.0}, "spacing"),
    ({"spacing": np.nan}, "spacing"),
    ({"n": 5, "margin": 0}, "margin"),
    ({"n": 5, "margin": 0.3}, "margin"),
    ({"n": 5, "where": [6]}, "where labels"),
    ({"n": 5, "where": [-1]}, "where labels"),
    ({"n": 5, "where": []}, "where selects no"),
    ({"n": 5, "where": ["a"]}, "where must hold integer"),
    ({"n": 5, "where": [True]}, "where must hold integer"),
    ({"n": 5, "where": 3}, "where must be"),
    ({"n": 5, "where": lambda p: p[:, 0]}, "boolean"),
    ({"n": 5, "where": lambda p: np.ones(2, dtype=bool)}, "boolean"),
    ({"n": 5, "friction": -1}, "friction"),
])
def test_bad_sample_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        shapes.polygon(L_SHAPE).sample_boundary(**kwargs)


def test_polygon_with_collinear_vertex_and_many_vertices():
    # (1, 0) lies inside a straight side: allowed, it only splits the bottom edge in two
    p = shapes.polygon([[0, 0], [1, 0], [2, 0], [2, 1], [0, 1]])
    assert p.n_parts == 5 and np.allclose(p.centroid, [1, 0.5])
    th = np.linspace(0, 2 * np.pi, 20000, endpoint=False)
    r = 1 + 0.3 * np.sin(7 * th)
    flower = shapes.polygon(np.stack([r * np.cos(th), r * np.sin(th)], 1))
    assert flower.n_parts == 20000 and np.allclose(flower.centroid, 0, atol=1e-9)


def test_repr_is_short():
    assert repr(shapes.polygon(L_SHAPE)).startswith("Polygon(6 vertices")
    assert "radius=2" in repr(shapes.sphere(2))


# ========================================================================= the package
def test_public_names():
    assert sorted(shapes.__all__) == sorted([
        "Shape", "Polygon", "Ellipse", "Disc", "Box", "Sphere", "Cylinder", "PointCloud", "Mesh",
        "polygon", "disc", "ellipse", "box", "sphere", "cylinder", "point_cloud", "mesh"])
    for name in shapes.__all__:
        assert getattr(shapes, name).__doc__, name


def test_no_module_imports_another_modules_private_name():
    import ast
    import pathlib

    for path in pathlib.Path(shapes.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                private = [a.name for a in node.names if a.name.startswith("_")]
                assert not private, f"{path.name} imports {private} from {node.module}"


def test_input_checks():
    from closure.shapes.base import float_array, frozen, positive_float

    assert positive_float("2.5", "x") == 2.5 and isinstance(positive_float(np.int64(3), "x"), float)
    for bad in (0, -1.0, np.inf, np.nan, "abc", None):
        with pytest.raises(ValueError, match="x must be a finite number > 0"):
            positive_float(bad, "x")
    a = float_array([[1, 2]], "pts", "(k, 2)")
    assert a.dtype == float and a.shape == (1, 2)
    with pytest.raises(ValueError, match=r"pts must be a \(k, 2\) array of numbers"):
        float_array([[1, 2], [3]], "pts", "(k, 2)")
    src = np.array([1.0, 2.0])
    f = frozen(src)
    assert not f.flags.writeable and src.flags.writeable and f.tolist() == [1.0, 2.0]
    src[0] = 5.0
    assert f[0] == 1.0  # a copy


def test_sampling_beyond_the_memory_budget_is_refused_before_allocating():
    # n = 10**9 samples, or a spacing of 1e-9 on a unit disc (about 2π·10⁹ samples)
    from closure.tolerances import MAX_SAMPLES

    disc = shapes.disc(1.0)
    with pytest.raises(ValueError, match=f"n must be at most {MAX_SAMPLES}"):
        disc.sample_boundary(n=10**9)
    with pytest.raises(ValueError, match="spacing 1e-09 would draw about 6.28e"):
        disc.sample_boundary(spacing=1e-9)
    assert len(disc.sample_boundary(spacing=0.1)) > 0


@pytest.mark.parametrize("seed", [-1, "x", 1.5])
def test_a_bad_seed_is_a_value_error_naming_it(seed):
    with pytest.raises(ValueError, match="seed must be"):
        shapes.disc(1.0).sample_boundary(n=5, seed=seed)
