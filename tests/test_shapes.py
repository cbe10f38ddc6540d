"""Tests of closure.shapes: geometry, boundary samples, labels, `where`, validation.

Distances to the boundary, inside tests and centroids are computed here by
hand, independently of the code under test.
"""

import sys

import numpy as np
import pytest

from closure import ContactSet, shapes

L_SHAPE = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]


# --------------------------------------------------------------------------- independent geometry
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


def own_edge_distance(points, tri):
    """(k,) distance from point k to the nearest edge of its own triangle tri[k] (k, 3, 3)."""
    a, b = tri, np.roll(tri, -1, axis=1)
    d = b - a
    t = np.clip(((points[:, None] - a) * d).sum(-1) / (d * d).sum(-1), 0, 1)
    return np.linalg.norm(points[:, None] - (a + t[..., None] * d), axis=-1).min(axis=1)


def assert_unit(normals):
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)


def random_star_polygon(rng, k=9):
    """A non-convex star-shaped polygon: sorted angles, radii in [0.4, 1.2]."""
    th = np.sort(rng.uniform(0, 2 * np.pi, k))
    r = rng.uniform(0.4, 1.2, k)
    return np.stack([r * np.cos(th), r * np.sin(th)], axis=1)


# --------------------------------------------------------------------------- polygons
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
    assert np.allclose(cs.normals, np.stack([-e[:, 1], e[:, 0]], 1) / np.linalg.norm(e, axis=1)[:, None])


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
    for sh in (shapes.sphere(1), shapes.cylinder(1, 2), shapes.box([1, 2, 3]), shapes.ellipse(2, 1)):
        assert np.array_equal(sh.sample_boundary(n=40, seed=4).points, sh.sample_boundary(n=40, seed=4).points)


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


# --------------------------------------------------------------------------- disc, ellipse, rectangle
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


# --------------------------------------------------------------------------- 3D
@pytest.mark.parametrize("seed", [None, 2])
def test_box_3d(seed):
    s = np.array([1.0, 2.0, 3.0])
    bx = shapes.box(s)
    assert isinstance(bx, shapes.Box) and bx.dim == 3 and bx.n_parts == 6
    assert np.allclose(bx.centroid, 0) and bx.size == pytest.approx(np.sqrt(14) / 2)
    margin = 0.01
    cs, labels = bx.sample_boundary(n=1000, seed=seed, margin=margin, return_labels=True)
    assert_unit(cs.normals)
    r = np.abs(cs.points) / (s / 2)
    on_face = np.isclose(r, 1.0)
    assert (on_face.sum(axis=1) == 1).all()  # on exactly one face, never on an edge
    axis = np.argmax(on_face, axis=1)
    sign = np.sign(cs.points[np.arange(len(cs)), axis])
    # documented numbering: face 2k at x_k = −s_k/2, 2k + 1 at +s_k/2
    assert np.array_equal(labels, 2 * axis + (sign > 0))
    expect = np.zeros_like(cs.normals)
    expect[np.arange(len(cs)), axis] = -sign
    assert np.allclose(cs.normals, expect)
    # clearance from the box edges: the other coordinates are within s_i (½ − margin)
    other = np.where(on_face, 0.0, np.abs(cs.points) - s * (0.5 - margin))
    assert other.max() <= 1e-12
    assert (((bx.centroid - cs.points) * cs.normals).sum(1) > 0).all()


def test_box_3d_counts():
    bx = shapes.box([1.0, 2.0, 3.0])
    for n in (100, 1000, 5000):
        assert abs(len(bx.sample_boundary(n=n)) - n) <= 0.05 * n
        assert len(bx.sample_boundary(n=n, seed=0)) == n
    assert len(shapes.box([2, 2, 2]).sample_boundary(n=600)) == 600  # 6 faces of 10 × 10
    # spacing h: ⌈side/h⌉ cells along each side of each face: 2·(2·4 + 2·6 + 4·6) at h = 0.5
    assert len(bx.sample_boundary(spacing=0.5)) == 2 * (8 + 12 + 24)
    cs, labels = bx.sample_boundary(n=100, where=[5], return_labels=True)
    assert (labels == 5).all() and np.allclose(cs.points[:, 2], 1.5) and abs(len(cs) - 100) <= 5


@pytest.mark.parametrize("seed", [None, 0])
def test_sphere(seed):
    sp = shapes.sphere(2.0)
    assert np.allclose(sp.centroid, 0) and sp.size == 2.0
    cs = sp.sample_boundary(n=500, seed=seed)
    assert len(cs) == 500
    assert np.allclose(np.linalg.norm(cs.points, axis=1), 2.0)
    assert np.allclose(cs.normals, -cs.points / 2.0)
    assert len(sp.sample_boundary(spacing=0.5)) == int(np.ceil(16 * np.pi / 0.25))


def test_fibonacci_sphere_is_even():
    p = shapes.sphere(1.0).sample_boundary(n=400).points
    d = np.linalg.norm(p[:, None] - p[None], axis=-1) + 3 * np.eye(400)
    nearest = d.min(axis=1)
    # equal-area cells of area 4π/n have a side ≈ √(4π/n) ≈ 0.177
    assert nearest.min() > 0.5 * np.sqrt(4 * np.pi / 400)
    assert np.allclose(p.mean(axis=0), 0, atol=1e-2)


@pytest.mark.parametrize("seed", [None, 9])
def test_cylinder(seed):
    R, H, margin = 1.0, 3.0, 0.02
    cy = shapes.cylinder(R, H)
    assert cy.n_parts == 3 and np.allclose(cy.centroid, 0)
    assert cy.size == pytest.approx(np.sqrt(1 + 2.25))
    cs, labels = cy.sample_boundary(n=800, seed=seed, margin=margin, return_labels=True)
    assert_unit(cs.normals)
    x, y, z = cs.points.T
    rho = np.hypot(x, y)
    side, bottom, top = labels == 0, labels == 1, labels == 2
    assert side.any() and bottom.any() and top.any()
    assert np.allclose(rho[side], R) and (np.abs(z[side]) <= H / 2 - margin * H + 1e-12).all()
    assert np.allclose(cs.normals[side], -np.stack([x / rho, y / rho, 0 * x], 1)[side])
    assert np.allclose(z[bottom], -H / 2) and np.allclose(cs.normals[bottom], [0, 0, 1])
    assert np.allclose(z[top], H / 2) and np.allclose(cs.normals[top], [0, 0, -1])
    assert (rho[~side] <= R * (1 - margin) + 1e-12).all()  # the rims are never candidates
    # areas: side 2πRH = 6π, each cap π: the side holds 6/8 of the samples
    assert abs(side.mean() - 0.75) < 0.06
    assert (((cy.centroid - cs.points) * cs.normals).sum(1) > 0).all()


def test_cylinder_counts_and_where():
    cy = shapes.cylinder(1.0, 2.0)
    for n in (200, 2000):
        assert abs(len(cy.sample_boundary(n=n)) - n) <= 0.05 * n
        assert len(cy.sample_boundary(n=n, seed=1)) == n
    cs, labels = cy.sample_boundary(n=50, where=[1, 2], return_labels=True)
    assert len(cs) == 50 and set(labels.tolist()) == {1, 2}
    cs, labels = cy.sample_boundary(spacing=0.2, where=[0], return_labels=True)
    # ⌈2π/0.2⌉ × ⌈2/0.2⌉ = 32 × 10
    assert len(cs) == 320 and (labels == 0).all()


# --------------------------------------------------------------------------- point clouds
def test_point_cloud_outward_normals_are_flipped():
    th = np.linspace(0, 2 * np.pi, 20, endpoint=False)
    pts = np.stack([np.cos(th), np.sin(th)], 1) + [5.0, 0.0]
    out = pts - [5.0, 0.0]
    pc = shapes.point_cloud(pts, 3 * out)
    assert np.allclose(pc.centroid, [5, 0]) and pc.size == pytest.approx(1.0) and pc.dim == 2
    cs, labels = pc.sample_boundary(return_labels=True)
    assert len(cs) == 20 and np.array_equal(labels, np.arange(20))
    assert np.allclose(cs.normals, -out)
    assert np.allclose(cs.center, [5, 0])
    pc_in = shapes.point_cloud(pts, -out, inward=True, centroid=[5.0, 0.1])
    assert np.allclose(pc_in.sample_boundary().normals, -out)
    assert np.allclose(pc_in.centroid, [5.0, 0.1])


def test_point_cloud_subsets():
    rng = np.random.default_rng(0)
    pts = rng.normal(size=(30, 3))
    pc = shapes.point_cloud(pts, pts)
    cs, idx = pc.sample_boundary(n=10, return_labels=True)
    assert np.array_equal(idx, np.arange(1, 30, 3))  # ⌊(j + ½)·30/10⌋
    assert np.allclose(cs.points, pts[idx])
    cs, idx = pc.sample_boundary(n=10, seed=3, return_labels=True)
    assert len(np.unique(idx)) == 10 and np.allclose(cs.points, pts[idx])
    cs, idx = pc.sample_boundary(where=[4, 2, 8], return_labels=True)
    assert idx.tolist() == [2, 4, 8]
    with pytest.raises(ValueError, match="spacing"):
        pc.sample_boundary(spacing=0.1)
    with pytest.raises(ValueError, match="n must be <="):
        pc.sample_boundary(n=31)


# --------------------------------------------------------------------------- meshes
def _trimesh():
    return pytest.importorskip("trimesh", reason="trimesh (optional, closure-toolkit[mesh]) is not installed")


@pytest.mark.parametrize("seed", [None, 5])
def test_mesh_box(seed):
    tm = _trimesh()
    m = shapes.mesh(tm.creation.box(extents=(2.0, 2.0, 2.0)))
    assert m.dim == 3 and m.n_parts == 12 and m.watertight
    assert np.allclose(m.centroid, 0) and m.size == pytest.approx(np.sqrt(3))
    margin = 0.01
    cs, faces = m.sample_boundary(n=600, seed=seed, margin=margin, return_labels=True)
    assert len(cs) == 600 and faces.min() >= 0 and faces.max() < 12
    assert np.allclose(np.abs(cs.points).max(axis=1), 1.0)  # on the surface of [-1, 1]³
    assert_unit(cs.normals)
    assert np.allclose(cs.normals, -m.mesh.face_normals[faces])
    assert (((m.centroid - cs.points) * cs.normals).sum(1) > 0).all()
    # clear of every triangle edge: barycentric coordinates ≥ margin, so a distance ≥ margin·height
    tri = m.mesh.triangles[faces]
    d = own_edge_distance(cs.points, tri)
    assert d.min() >= margin * np.sqrt(2) - 1e-12  # the smallest height of these right triangles is √2


def test_mesh_even_samples_follow_face_area():
    tm = _trimesh()
    m = shapes.mesh(tm.creation.box(extents=(1.0, 2.0, 4.0)))
    _, faces = m.sample_boundary(n=700, return_labels=True)
    counts = np.bincount(faces, minlength=12)
    expect = 700 * m.mesh.area_faces / m.mesh.area
    assert np.abs(counts - expect).max() < 1.0
    assert len(m.sample_boundary(spacing=0.5)) == int(np.ceil(m.mesh.area / 0.25))


def test_mesh_icosphere_and_tuple_and_file(tmp_path):
    tm = _trimesh()
    ico = tm.creation.icosphere(subdivisions=2, radius=1.0)
    m = shapes.mesh(ico)
    cs = m.sample_boundary(n=300, seed=0)
    r = np.linalg.norm(cs.points, axis=1)
    assert (r <= 1 + 1e-9).all() and (r > 0.95).all()
    assert ((-cs.points * cs.normals).sum(1) > 0).all()
    m2 = shapes.mesh((ico.vertices, ico.faces))
    assert np.allclose(m2.centroid, m.centroid) and m2.n_parts == m.n_parts
    path = tmp_path / "ico.stl"
    ico.export(path)
    m3 = shapes.mesh(path)
    assert m3.n_parts == m.n_parts and np.allclose(m3.centroid, m.centroid, atol=1e-6)


def test_open_mesh_centroid_is_area_weighted():
    tm = _trimesh()
    b = tm.creation.box(extents=(2.0, 2.0, 2.0))
    keep = b.face_normals[:, 2] < 0.5  # drop the two triangles of the top face
    open_box = tm.Trimesh(b.vertices, b.faces[keep], process=False)
    m = shapes.mesh(open_box)
    assert not m.watertight
    # five unit-weight faces of area 4: ±x and ±y cancel, the bottom is at z = −1: (0, 0, −1/5)
    assert np.allclose(m.centroid, [0, 0, -0.2])
    cs = m.sample_boundary(n=50)
    assert np.allclose(cs.normals, -open_box.face_normals[m.sample_boundary(n=50, return_labels=True)[1]])


def test_mesh_without_trimesh_says_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "trimesh", None)
    with pytest.raises(ImportError, match="pip install trimesh"):
        shapes.mesh("anything.stl")


def test_mesh_bad_input():
    _trimesh()
    with pytest.raises(ValueError, match="mesh_or_path"):
        shapes.mesh(42)
    with pytest.raises(ValueError, match="faces"):
        shapes.mesh((np.zeros((3, 3)), [[0, 1, 5]]))
    with pytest.raises(ValueError, match="area"):
        shapes.mesh((np.zeros((3, 3)), [[0, 1, 2]]))


# --------------------------------------------------------------------------- bad input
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
    (lambda: shapes.point_cloud([[0, 0], [1, 0]], [[1, 0], [1, 0]], centroid=[0, 0, 0]), "centroid"),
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
