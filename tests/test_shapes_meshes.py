"""Tests of closure.shapes.meshes: triangle meshes (through trimesh).

Distances to the boundary, inside tests and centroids are computed here by
hand, independently of the code under test.
"""

import sys

import numpy as np
import pytest

from closure import shapes


def own_edge_distance(points, tri):
    """(k,) distance from point k to the nearest edge of its own triangle tri[k] (k, 3, 3)."""
    a, b = tri, np.roll(tri, -1, axis=1)
    d = b - a
    t = np.clip(((points[:, None] - a) * d).sum(-1) / (d * d).sum(-1), 0, 1)
    return np.linalg.norm(points[:, None] - (a + t[..., None] * d), axis=-1).min(axis=1)


def assert_unit(normals):
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)


def _trimesh():
    return pytest.importorskip("trimesh",
                               reason="trimesh (optional, closure-toolkit[mesh]) is not installed")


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
    # the smallest height of these right triangles is √2
    assert d.min() >= margin * np.sqrt(2) - 1e-12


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
    faces = m.sample_boundary(n=50, return_labels=True)[1]
    assert np.allclose(cs.normals, -open_box.face_normals[faces])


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


def test_the_module_is_meshes_and_the_constructor_mesh():
    # the module's name no longer shadows the `mesh` constructor of closure.shapes
    from closure.shapes import meshes

    assert shapes.mesh is meshes.mesh and callable(shapes.mesh)
    assert shapes.Mesh is meshes.Mesh
