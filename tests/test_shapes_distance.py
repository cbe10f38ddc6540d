"""Tests of closure.shapes.distance: gaps of points to planar shapes, inside tests.

Expected gaps are derived by hand in the comments; the property tests compare
with an independent segment distance, a brute-force distance to densely
sampled boundary points, and matplotlib's Path.contains_points.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from closure import shapes
from closure.shapes.distance import distance_to, median_spacing, signed_gap, within

SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]
TRIANGLE = [[0, 0], [4, 0], [0, 3]]
L_SHAPE = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]


# independent geometry
def segment_distance(points, vertices):
    """(p,) distance from each point to the closed polyline through the vertices."""
    a = np.asarray(vertices, dtype=float)
    b = np.roll(a, -1, axis=0)
    d = b - a
    t = np.clip(((points[:, None, :] - a[None]) * d[None]).sum(-1) / (d * d).sum(-1)[None], 0, 1)
    foot = a[None] + t[..., None] * d[None]
    return np.linalg.norm(points[:, None, :] - foot, axis=-1).min(axis=1)


def dense_boundary(vertices, per_edge):
    """per_edge points on each edge (ends included) and the largest step between neighbours."""
    a = np.asarray(vertices, dtype=float)
    b = np.roll(a, -1, axis=0)
    t = np.linspace(0.0, 1.0, per_edge)[:, None, None]
    step = np.linalg.norm(b - a, axis=1).max() / (per_edge - 1)
    return (a[None] + t * (b - a)[None]).reshape(-1, 2), step


# ============================================================================ polygons
@pytest.mark.parametrize("vertices", [SQUARE, SQUARE[::-1]])
def test_unit_square(vertices):
    sq = shapes.polygon(vertices)
    pts = np.array([[0.5, 0.5],    # inside: 0
                    [2.0, 0.5],    # right of the edge x = 1: 2 − 1 = 1
                    [2.0, 2.0],    # beyond the corner (1, 1): √(1² + 1²) = √2
                    [0.5, -0.25],  # below the edge y = 0: 0.25
                    [-3.0, 0.5]])  # left of the edge x = 0: 3
    np.testing.assert_allclose(signed_gap(sq, pts), [0.0, 1.0, np.sqrt(2), 0.25, 3.0], atol=1e-15)
    # on the boundary (an edge, a vertex): either side of the even-odd rule, distance 0
    on = [[1.0, 0.5], [0.0, 0.0], [0.5, 1.0]]
    np.testing.assert_allclose(signed_gap(sq, on), 0.0, atol=1e-15)
    assert distance_to(sq, [2.0, 2.0]) == pytest.approx(np.sqrt(2))
    assert isinstance(distance_to(sq, [0.5, 0.5]), float)


def test_rectangle_from_box_is_a_polygon():
    r = shapes.box([2.0, 1.0])  # [−1, 1] × [−½, ½]
    # (3, 0): 3 − 1 = 2; (0, 1): 1 − ½ = ½; (2, 1.5): to the corner (1, ½): √(1 + 1) = √2
    np.testing.assert_allclose(signed_gap(r, [[3.0, 0.0], [0.0, 1.0], [2.0, 1.5], [0.9, 0.4]]),
                               [2.0, 0.5, np.sqrt(2), 0.0])


@pytest.mark.parametrize("vertices", [TRIANGLE, TRIANGLE[::-1]])
def test_triangle(vertices):
    tri = shapes.polygon(vertices)
    pts = np.array([[1.0, 1.0],     # 3·1 + 4·1 = 7 < 12 and x, y > 0: inside, 0
                    [4.0, 3.0],     # to the hypotenuse 3x + 4y = 12: (12 + 12 − 12)/5 = 2.4,
                                    # its foot (4, 3) − 2.4·(3, 4)/5 = (2.56, 1.08) is on the edge
                    [-3.0, -4.0],   # to the vertex (0, 0): √(9 + 16) = 5
                    [2.0, -1.0],    # below the edge y = 0: 1
                    [5.0, -1.0]])   # the feet on y = 0 and on the hypotenuse ((5.12, −0.84))
                                    # fall beyond the vertex (4, 0): √(1 + 1) = √2
    np.testing.assert_allclose(signed_gap(tri, pts), [0.0, 2.4, 5.0, 1.0, np.sqrt(2)])


def test_concave_l_shape():
    ell = shapes.polygon(L_SHAPE)
    pts = np.array([[0.5, 0.5], [1.5, 0.5], [0.5, 1.5],  # the three unit squares: inside, 0
                    [1.5, 1.5],    # in the notch (inside the convex hull): the edges x = 1 and
                                   # y = 1 are ½ away, the reflex corner (1, 1) √½: ½
                    [1.25, 1.75],  # in the notch, nearest the edge x = 1: ¼
                    [2.0, 2.0],    # the notch's far corner: 1 to the edges and to (2, 1), (1, 2)
                    [3.0, 0.5],    # right of the edge x = 2: 1
                    [-1.0, -1.0]])  # to the vertex (0, 0): √2
    np.testing.assert_allclose(signed_gap(ell, pts), [0, 0, 0, 0.5, 0.25, 1.0, 1.0, np.sqrt(2)],
                               atol=1e-15)
    np.testing.assert_array_equal(within(ell, pts, 0.5), [True] * 5 + [False] * 3)


# ============================================================================ curved shapes
def test_disc_uses_its_outline_polygon():
    d = shapes.disc(1.0)  # outline: 256 vertices (cos θ_j, sin θ_j), θ_j = 2πj/256
    h = np.pi / 256       # half the angle between neighbouring vertices
    pts = np.array([[0.0, 0.0],                        # inside: 0
                    [2.0, 0.0],                        # nearest the vertex (1, 0): 1
                    [2 * np.cos(h), 2 * np.sin(h)],    # on the bisector of edge 0, whose midpoint
                                                       # is at radius cos h: 2 − cos h
                    [0.9999 * np.cos(h), 0.9999 * np.sin(h)],    # 0.9999 < cos h ≈ 0.999925: 0
                    [0.99995 * np.cos(h), 0.99995 * np.sin(h)]])  # inside the disc but outside
                                                                  # its chord: 0.99995 − cos h
    np.testing.assert_allclose(signed_gap(d, pts),
                               [0.0, 1.0, 2 - np.cos(h), 0.0, 0.99995 - np.cos(h)],
                               rtol=1e-9, atol=1e-15)


def test_ellipse():
    e = shapes.ellipse(2.0, 1.0)  # outline vertices (2 cos θ_j, sin θ_j), (2, 0) and (0, 1) too
    # (3, 0): to the vertex (2, 0): 1; (0, 3): to the vertex (0, 1): 2 (the outline is symmetric
    # about both axes); (1.9, 0) and (0, 0.9): inside
    np.testing.assert_allclose(signed_gap(e, [[3.0, 0.0], [0.0, 3.0], [1.9, 0.0], [0.0, 0.9]]),
                               [1.0, 2.0, 0.0, 0.0], atol=1e-12)


# ============================================================================ point clouds
def octagon_cloud():
    th = 2 * np.pi * np.arange(8) / 8
    p = np.stack([np.cos(th), np.sin(th)], axis=1)
    return shapes.point_cloud(p, p)  # outward normals p, so inward −p


def test_point_cloud_gap():
    pc = octagon_cloud()
    s = np.sin(np.pi / 8)
    # every sample's nearest neighbour is 2 sin(π/8) away (a chord of π/4): the median spacing
    assert median_spacing(pc) == pytest.approx(2 * s)
    pts = np.array([[0.0, 0.0],  # nearest sample (1, 0) (first of the ties), (0 − 1)·(−1) = 1 > 0:
                                 # behind its surface: 0
                    [3.0, 0.0],  # nearest (1, 0), 2 away, in front (2·(−1) < 0): 2 − sin(π/8)
                    [1.2, 0.0],  # 0.2 away, less than half the spacing sin(π/8) ≈ 0.383: 0
                    [0.0, -4.0],  # nearest (0, −1), 3 away, in front: 3 − sin(π/8)
                    [(1 + np.cos(np.pi / 4)) / 2 * 1.5, np.sin(np.pi / 4) / 2 * 1.5]])
    # the last: 1.5 × the midpoint m of the chord from (1, 0) to (cos π/4, sin π/4); |m| = cos(π/8),
    # so it is 1.5 cos(π/8) from the origin, and its distance to either end of the chord is
    # √(|1.5 m|² + 1 − 2·1.5·|m|·cos(π/8)) = √(1 − 0.75 cos²(π/8)); less half the spacing
    d = np.sqrt(1 - 0.75 * np.cos(np.pi / 8) ** 2) - s
    np.testing.assert_allclose(signed_gap(pc, pts), [0.0, 2 - s, 0.0, 3 - s, d], atol=1e-15)
    np.testing.assert_array_equal(within(pc, pts, 1.0), [True, False, True, False, True])


def test_point_cloud_in_3d():
    e = np.vstack([np.eye(3), -np.eye(3)])  # the six ±e_k; nearest neighbours √2 apart
    pc = shapes.point_cloud(e, e)
    assert median_spacing(pc) == pytest.approx(np.sqrt(2))
    # (0, 0, 3): nearest e_z, 2 away, in front: 2 − √2/2; the origin: behind e_x's surface: 0
    np.testing.assert_allclose(signed_gap(pc, [[0.0, 0.0, 3.0], [0.0, 0.0, 0.0]]),
                               [2 - np.sqrt(0.5), 0.0])


def test_median_spacing_of_arrays():
    # nearest neighbours of 0, 1, 3 on a line: 1, 1, 2: median 1
    assert median_spacing([[0.0, 0.0], [1.0, 0.0], [3.0, 0.0]]) == 1.0
    assert median_spacing(np.array([[0.0, 0.0], [0.0, 2.0]])) == 2.0
    assert median_spacing([[1.0, 2.0]]) == 0.0  # one point: no neighbour


# ============================================================================ within, sizes
def test_within():
    sq = shapes.polygon(SQUARE)
    pts = [[0.5, 0.5], [1.25, 0.5], [2.0, 0.5], [1.5, 1.5]]  # gaps 0, ¼, 1, √½ ≈ 0.707
    np.testing.assert_array_equal(within(sq, pts, 0.5), [True, True, False, False])
    np.testing.assert_array_equal(within(sq, pts, 0), [True, False, False, False])
    np.testing.assert_array_equal(within(sq, pts, 1.0), [True, True, True, True])
    assert within(sq, pts, 0.5).dtype == bool


def test_no_points():
    assert signed_gap(shapes.polygon(SQUARE), np.zeros((0, 2))).shape == (0,)
    assert signed_gap(octagon_cloud(), np.zeros((0, 2))).shape == (0,)
    assert within(shapes.disc(1.0), np.zeros((0, 2)), 0.1).shape == (0,)


def test_large_inputs_match_one_point_at_a_time():
    # 1200 × 1100 entries: more than one work block; each point alone, or 30 of them: one block
    rng = np.random.default_rng(0)
    th = 2 * np.pi * np.arange(1100) / 1100
    ring = np.stack([np.cos(th), np.sin(th)], axis=1) * (1 + 0.2 * np.cos(7 * th))[:, None]
    pts = rng.uniform(-1.5, 1.5, size=(1200, 2))
    poly = shapes.polygon(ring)
    cloud = shapes.point_cloud(ring, ring)
    gaps = signed_gap(poly, pts)
    assert np.array_equal(gaps, [distance_to(poly, p) for p in pts])
    assert np.array_equal(signed_gap(cloud, pts)[::40], signed_gap(cloud, pts[::40]))
    np.testing.assert_allclose(signed_gap(poly, pts)[signed_gap(poly, pts) > 0],
                               segment_distance(pts, ring)[signed_gap(poly, pts) > 0])
    full = np.linalg.norm(ring[:, None] - ring[None], axis=2)
    np.fill_diagonal(full, np.inf)
    assert median_spacing(cloud) == np.median(full.min(axis=1))


# ============================================================================ bad input
class _BadOutline:
    dim = 2

    def outline(self):
        return np.array([[0.0, 0.0], [1.0, 0.0]])


@pytest.mark.parametrize("call, match", [
    (lambda: signed_gap(shapes.box([1.0, 1.0, 1.0]), [[0.0, 0.0, 0.0]]), "shape must be a planar"),
    (lambda: signed_gap(shapes.sphere(1.0), [[0.0, 0.0, 0.0]]), "shape must be a planar"),
    (lambda: signed_gap("square", [[0.0, 0.0]]), "shape"),
    (lambda: signed_gap(_BadOutline(), [[0.0, 0.0]]), r"outline\(\)"),
    (lambda: signed_gap(shapes.polygon(SQUARE), [[0.0, 0.0, 0.0]]), r"points must be a \(p, 2\)"),
    (lambda: signed_gap(shapes.polygon(SQUARE), [0.5, 0.5]), r"points must be a \(p, 2\)"),
    (lambda: signed_gap(shapes.polygon(SQUARE), [[np.nan, 0.0]]), "points must be finite"),
    (lambda: signed_gap(shapes.polygon(SQUARE), "abc"), "points"),
    (lambda: signed_gap(octagon_cloud(), [[0.0, 0.0, 0.0]]), r"points must be a \(p, 2\)"),
    (lambda: distance_to(shapes.polygon(SQUARE), [[0.0, 0.0]]), r"a single point, a \(2,\)"),
    (lambda: distance_to(shapes.polygon(SQUARE), [0.0, np.inf]), "point must be finite"),
    (lambda: distance_to(octagon_cloud(), [0.0, 0.0, 0.0]), r"point must be a single point"),
    (lambda: distance_to(shapes.point_cloud(np.eye(3), np.eye(3)), [0.0, 0.0]), r"a \(3,\) array"),
    (lambda: within(shapes.polygon(SQUARE), [[0.0, 0.0]], -0.1), "distance"),
    (lambda: within(shapes.polygon(SQUARE), [[0.0, 0.0]], np.nan), "distance"),
    (lambda: within(shapes.polygon(SQUARE), [[0.0, 0.0]], "near"), "distance"),
    (lambda: median_spacing(np.zeros(3)), "cloud"),
    (lambda: median_spacing([[0.0, np.nan]]), "cloud must be finite"),
    (lambda: median_spacing("abc"), "cloud"),
])
def test_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# ============================================================================ properties
@st.composite
def star_polygons(draw):
    """Simple polygons: vertices at increasing angles about the origin, each gap < π."""
    k = draw(st.integers(3, 12))
    gaps = draw(arrays(float, k, elements=st.floats(0.6, 1.0)))  # largest share ≤ 1/2.2 of 2π
    radii = draw(arrays(float, k, elements=st.floats(0.2, 2.0)))
    th = 2 * np.pi * np.cumsum(gaps) / gaps.sum()
    return np.stack([radii * np.cos(th), radii * np.sin(th)], axis=1)


POINTS = arrays(float, (24, 2), elements=st.floats(-2.5, 2.5))


@settings(deadline=None, max_examples=60)
@given(star_polygons(), POINTS)
def test_inside_agrees_with_matplotlib(vertices, pts):
    path_module = pytest.importorskip("matplotlib.path")
    poly = shapes.polygon(vertices)
    off = segment_distance(pts, vertices) > 1e-7  # off the boundary, where either side is right
    inside = signed_gap(poly, pts) == 0
    expect = path_module.Path(vertices).contains_points(pts)
    np.testing.assert_array_equal(inside[off], expect[off])


@settings(deadline=None, max_examples=60)
@given(star_polygons(), POINTS)
def test_gap_is_the_distance_to_the_boundary(vertices, pts):
    poly = shapes.polygon(vertices)
    gap = signed_gap(poly, pts)
    boundary, step = dense_boundary(vertices, 400)
    brute = np.linalg.norm(pts[:, None] - boundary[None], axis=2).min(axis=1)
    out = gap > 0
    # outside: the nearest boundary point is at most step/2 from a sample, so
    # gap ≤ brute ≤ √(gap² + (step/2)²) ≤ gap + step/2
    assert (gap[out] <= brute[out] + 1e-12).all()
    assert (brute[out] <= gap[out] + step / 2 + 1e-12).all()
    np.testing.assert_allclose(gap[out], segment_distance(pts[out], vertices),
                               rtol=1e-12, atol=1e-14)
    # inside (gap 0): these polygons are star-shaped about the origin (angular gaps < π), so a
    # point is inside iff it lies in a triangle (0, v_i, v_{i+1}): in the sector, left of the edge
    assert (gap >= 0).all()
    off = segment_distance(pts, vertices) > 1e-7
    np.testing.assert_array_equal(~out[off], star_inside(vertices, pts)[off])
    assert np.array_equal(within(poly, pts, 0.0), ~out)


def star_inside(vertices, pts):
    """(p,) inside a polygon with counter-clockwise vertices about the origin, all sectors < π."""
    a, b = vertices, np.roll(vertices, -1, axis=0)

    def cross(u, v):
        return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]

    q = pts[:, None, :]
    in_sector = (cross(a[None], q) >= 0) & (cross(q, b[None]) >= 0)
    left = cross((b - a)[None], q - a[None]) >= 0
    return (in_sector & left).any(axis=1)
