"""Tests of closure.shapes.spatial: boxes, spheres, cylinders.

Distances to the boundary, inside tests and centroids are computed here by
hand, independently of the code under test.
"""

import numpy as np
import pytest

from closure import shapes


def assert_unit(normals):
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)


# ====================================================================================== 3D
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
