"""Tests of closure.shapes.planar: polygons, discs, ellipses, rectangles.

Distances to the boundary, inside tests and centroids are computed here by
hand, independently of the code under test.
"""

import numpy as np
import pytest

from closure import ContactSet, shapes

L_SHAPE = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]


# independent geometry
def segment_distance(points, a, b):
    """(k, m) distances from k points to m segments [a_j, b_j]."""
    d = b - a
    t = ((points[:, None, :] - a[None]) * d[None]).sum(-1) / (d * d).sum(-1)[None]
    t = np.clip(t, 0, 1)
    return np.linalg.norm(points[:, None, :] - (a[None] + t[..., None] * d[None]), axis=-1)


def polygon_boundary_distance(points, vertices):
    v = np.asarray(vertices, dtype=float)
    return segment_distance(points, v, np.roll(v, -1, axis=0)).min(axis=1)


def inside_even_odd(points, vertices):
    """Even-odd rule: a horizontal ray to +x crosses the boundary an odd number of times."""
    v = np.asarray(vertices, dtype=float)
    a, b = v[None], np.roll(v, -1, axis=0)[None]
    x, y = points[:, :1], points[:, 1:2]
    straddles = (a[..., 1] > y) != (b[..., 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = a[..., 0] + (y - a[..., 1]) * (b[..., 0] - a[..., 0]) / (b[..., 1] - a[..., 1])
    return ((straddles & (x_cross > x)).sum(axis=1) % 2) == 1


def assert_unit(normals):
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)


def random_star_polygon(rng, k=9):
    """A non-convex star-shaped polygon: sorted angles, radii in [0.4, 1.2]."""
    th = np.sort(rng.uniform(0, 2 * np.pi, k))
    r = rng.uniform(0.4, 1.2, k)
    return np.stack([r * np.cos(th), r * np.sin(th)], axis=1)


# ================================================================================ polygons
def test_l_shape_centroid_area_size_by_decomposition():
    # [0,2]×[0,1] (area 2, centroid (1, ½)) plus [0,1]×[1,2] (area 1, centroid (½, 3/2)):
    # centroid = (2·(1, ½) + 1·(½, 3/2)) / 3 = (5/6, 5/6), area 3.
    # Farthest vertices from (5/6, 5/6): (2, 0) and (0, 2), at √((7/6)² + (5/6)²) = √74 / 6.
    for verts in (L_SHAPE, L_SHAPE[::-1]):
        poly = shapes.polygon(verts)
        assert poly.dim == 2 and poly.n_parts == 6
        assert poly.area == pytest.approx(3.0)
        assert np.allclose(poly.centroid, [5 / 6, 5 / 6])
        assert poly.size == pytest.approx(np.sqrt(74) / 6)
    assert shapes.polygon(L_SHAPE).orientation == 1
    assert shapes.polygon(L_SHAPE[::-1]).orientation == -1


@pytest.mark.parametrize("seed", [None, 3])
@pytest.mark.parametrize("reverse", [False, True])
def test_polygon_samples_on_boundary_with_inward_unit_normals(seed, reverse):
    verts = np.array(L_SHAPE[::-1] if reverse else L_SHAPE, dtype=float)
    cs = shapes.polygon(verts).sample_boundary(n=300, seed=seed)
    assert len(cs) == 300
    assert_unit(cs.normals)
    assert polygon_boundary_distance(cs.points, verts).max() < 1e-12
    delta = 1e-4
    assert inside_even_odd(cs.points + delta * cs.normals, verts).all()
    assert not inside_even_odd(cs.points - delta * cs.normals, verts).any()


def test_random_nonconvex_polygons_inward_normals():
    rng = np.random.default_rng(7)
    for _ in range(5):
        verts = random_star_polygon(rng)
        cs = shapes.polygon(verts).sample_boundary(spacing=0.05, seed=rng)
        assert polygon_boundary_distance(cs.points, verts).max() < 1e-12
        assert inside_even_odd(cs.points + 1e-5 * cs.normals, verts).all()
        assert not inside_even_odd(cs.points - 1e-5 * cs.normals, verts).any()


@pytest.mark.parametrize("seed", [None, 0])
@pytest.mark.parametrize("margin", [1e-3, 0.05])
def test_polygon_samples_keep_clear_of_vertices(seed, margin):
    poly = shapes.polygon(L_SHAPE)
    cs = poly.sample_boundary(n=2000, seed=seed, margin=margin)
    v = np.asarray(L_SHAPE, dtype=float)
    nearest_vertex = np.linalg.norm(cs.points[:, None] - v[None], axis=-1).min(axis=1)
    # every edge has length >= 1, so the clearance is at least margin · 1
    assert nearest_vertex.min() >= margin * (1 - 1e-9)


def test_polygon_labels_are_the_edges_the_points_lie_on():
    v = np.asarray(L_SHAPE, dtype=float)
    cs, labels = shapes.polygon(v).sample_boundary(n=60, seed=1, return_labels=True)
    assert labels.dtype.kind == "i" and labels.shape == (60,)
    d = segment_distance(cs.points, v, np.roll(v, -1, axis=0))
    assert np.allclose(d[np.arange(60), labels], 0.0, atol=1e-12)
    # the normal of edge i (v_i → v_{i+1}, counter-clockwise) is the edge turned left
    e = (np.roll(v, -1, axis=0) - v)[labels]
    left = np.stack([-e[:, 1], e[:, 0]], 1)
    assert np.allclose(cs.normals, left / np.linalg.norm(e, axis=1)[:, None])


def test_polygon_even_counts_n_and_spacing():
    poly = shapes.polygon(L_SHAPE)  # edge lengths 2, 1, 1, 1, 1, 2
    for n in (1, 5, 8, 99, 1000):
        assert len(poly.sample_boundary(n=n)) == n
    cs, labels = poly.sample_boundary(n=80, return_labels=True)
    assert np.bincount(labels).tolist() == [20, 10, 10, 10, 10, 20]
    # spacing h: ⌈L_i / h⌉ samples per edge, so 2·⌈2/0.3⌉ + 4·⌈1/0.3⌉ = 14 + 16
    cs, labels = poly.sample_boundary(spacing=0.3, return_labels=True)
    assert len(cs) == 30
    for i in range(6):
        p = cs.points[labels == i]
        gaps = np.linalg.norm(np.diff(p, axis=0), axis=1)
        assert gaps.max() <= 0.3 + 1e-12 and np.ptp(gaps) < 1e-12
    assert len(poly.sample_boundary(spacing=0.3, seed=0)) == int(np.ceil(8 / 0.3))


def test_polygon_random_samples_uniform_by_length():
    rect = shapes.box([3.0, 1.0])  # perimeter 8, the two long edges hold 6 of it
    _, labels = rect.sample_boundary(n=20000, seed=5, return_labels=True)
    frac = np.isin(labels, [0, 2]).mean()
    assert abs(frac - 0.75) < 4 * np.sqrt(0.75 * 0.25 / 20000)


def test_seed_determinism():
    poly = shapes.polygon(L_SHAPE)
    a = poly.sample_boundary(n=50, seed=11)
    b = poly.sample_boundary(n=50, seed=11)
    c = poly.sample_boundary(n=50, seed=12)
    g = poly.sample_boundary(n=50, seed=np.random.default_rng(11))
    assert np.array_equal(a.points, b.points) and np.array_equal(a.points, g.points)
    assert not np.array_equal(a.points, c.points)
    assert np.array_equal(poly.sample_boundary(n=50).points, poly.sample_boundary(n=50).points)
    for sh in (shapes.sphere(1), shapes.cylinder(1, 2), shapes.box([1, 2, 3]),
               shapes.ellipse(2, 1)):
        assert np.array_equal(sh.sample_boundary(n=40, seed=4).points,
                              sh.sample_boundary(n=40, seed=4).points)


def test_where_edge_indices_for_fixture_planning():
    v = np.asarray(L_SHAPE, dtype=float)
    poly = shapes.polygon(v)
    cs, labels = poly.sample_boundary(n=30, where=[0, 5], return_labels=True)
    assert len(cs) == 30  # n counts the selected edges only
    assert set(labels.tolist()) == {0, 5}
    # edge 0 is y = 0, edge 5 is x = 0
    assert np.all((np.abs(cs.points[:, 1]) < 1e-12) | (np.abs(cs.points[:, 0]) < 1e-12))
    cs2, labels2 = poly.sample_boundary(n=30, where=(5, 0, 0), seed=2, return_labels=True)
    assert set(labels2.tolist()) <= {0, 5} and len(cs2) == 30
    # np.int64 labels work too
    assert len(poly.sample_boundary(n=4, where=np.array([3]))) == 4


def test_where_predicate_filters_points():
    d = shapes.disc(1.0)
    cs = d.sample_boundary(n=100, where=lambda p: p[:, 0] > 0)
    assert len(cs) == 50 and (cs.points[:, 0] > 0).all()
    cs, labels = shapes.box([2, 2, 2]).sample_boundary(n=600, where=lambda p: p[:, 2] > 0.5,
                                                       return_labels=True)
    assert (cs.points[:, 2] > 0.5).all() and 5 in labels and 4 not in labels
    empty = d.sample_boundary(n=10, where=lambda p: np.zeros(len(p), dtype=bool))
    assert len(empty) == 0 and empty.dim == 2


def test_contactset_carries_friction_model_and_reference():
    poly = shapes.polygon(L_SHAPE)
    cs = poly.sample_boundary(n=10, friction=0.3)
    assert isinstance(cs, ContactSet)
    assert np.allclose(cs.friction, 0.3) and set(cs.models) == {"hard"}
    assert np.allclose(cs.center, poly.centroid) and cs.scale == pytest.approx(poly.size)
    cs = poly.sample_boundary(n=10, friction=0.3, model="frictionless")
    assert set(cs.models) == {"frictionless"}
    cs = shapes.sphere(2.0).sample_boundary(n=10, friction=0.5, model="soft", torsion=0.1)
    assert set(cs.models) == {"soft"} and np.allclose(cs.torsion, 0.1) and cs.scale == 2.0


# ================================================================ disc, ellipse, rectangle
def test_disc():
    d = shapes.disc(2.0)
    assert np.allclose(d.centroid, 0) and d.size == 2.0 and d.dim == 2
    cs = d.sample_boundary(n=12)
    assert np.allclose(np.linalg.norm(cs.points, axis=1), 2.0)
    assert np.allclose(cs.normals, -cs.points / 2.0)
    ang = np.mod(np.arctan2(cs.points[:, 1], cs.points[:, 0]), 2 * np.pi)
    assert np.allclose(np.diff(np.sort(ang)), 2 * np.pi / 12)
    assert len(d.sample_boundary(spacing=0.1)) == int(np.ceil(4 * np.pi / 0.1))
    cs = d.sample_boundary(n=500, seed=0)
    assert np.allclose(np.linalg.norm(cs.points, axis=1), 2.0)


@pytest.mark.parametrize("seed", [None, 1])
def test_ellipse(seed):
    a, b = 3.0, 1.0
    e = shapes.ellipse(a, b)
    assert np.allclose(e.centroid, 0) and e.size == 3.0
    cs = e.sample_boundary(n=200, seed=seed)
    x, y = cs.points.T
    assert np.allclose(x ** 2 / a ** 2 + y ** 2 / b ** 2, 1.0)
    assert_unit(cs.normals)
    grad = np.stack([2 * x / a ** 2, 2 * y / b ** 2], axis=1)
    cross = grad[:, 0] * cs.normals[:, 1] - grad[:, 1] * cs.normals[:, 0]
    assert np.allclose(cross, 0, atol=1e-12) and ((grad * cs.normals).sum(1) < 0).all()
    assert (((e.centroid - cs.points) * cs.normals).sum(1) > 0).all()


def test_ellipse_even_samples_equal_arc_length():
    e = shapes.ellipse(3.0, 1.0)
    p = e.sample_boundary(n=400).points
    chords = np.linalg.norm(p - np.roll(p, -1, axis=0), axis=1)
    assert np.ptp(chords) / chords.mean() < 1e-3
    # Ramanujan: P ≈ π (3(a+b) − √((3a+b)(a+3b)))
    ramanujan = np.pi * (3 * 4 - np.sqrt((9 + 1) * (3 + 3)))
    assert chords.sum() == pytest.approx(ramanujan, rel=1e-4)
    assert len(e.sample_boundary(spacing=0.1)) == int(np.ceil(e.perimeter / 0.1))


def test_rectangle_is_a_polygon_with_documented_edge_numbers():
    r = shapes.box([4.0, 2.0])
    assert isinstance(r, shapes.Polygon) and r.n_parts == 4
    assert np.allclose(r.centroid, 0) and r.size == pytest.approx(np.sqrt(5.0))
    cs, labels = r.sample_boundary(n=8, return_labels=True)
    # 0 bottom (y = −1), 1 right (x = 2), 2 top (y = 1), 3 left (x = −2)
    expect_normal = {0: [0, 1], 1: [-1, 0], 2: [0, -1], 3: [1, 0]}
    for i in range(4):
        on = labels == i
        assert np.allclose(cs.normals[on], expect_normal[i])
    assert np.allclose(cs.points[labels == 0, 1], -1) and np.allclose(cs.points[labels == 1, 0], 2)
