"""Tests of closure.shapes.cloud: point clouds given by points and normals.

Centroids, sizes and strided indices are computed here by hand,
independently of the code under test.
"""

import numpy as np
import pytest

from closure import shapes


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


def test_point_cloud_is_the_package_class():
    from closure.shapes.cloud import PointCloud, point_cloud

    assert shapes.PointCloud is PointCloud and shapes.point_cloud is point_cloud
    pc = point_cloud([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]], [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
    assert isinstance(pc, PointCloud) and isinstance(pc, shapes.Shape)
    # the mean of the points is (0, 1/3); the farthest point, (±1, 0), is √(1 + 1/9) = √10/3 away
    assert np.allclose(pc.centroid, [0.0, 1 / 3]) and pc.size == pytest.approx(np.sqrt(10) / 3)
