"""Shapes and their boundary samples: candidate contacts with inward normals.

Every shape is a union of smooth boundary *parts* numbered 0, 1, ...: the
edges of a polygon, the faces of a box or a mesh, the side and caps of a
cylinder, the points of a point cloud; a disc, an ellipse and a sphere have
one part, 0. ``sample_boundary(..., return_labels=True)`` says which part
each sample came from, and ``where`` selects parts by these labels (or
points by a predicate), which is how a fixture planner restricts locators to
chosen edges or faces.

Points without a unique normal (polygon vertices, box edges, cylinder rims,
mesh edges) are never candidates: every sample stays a relative distance
``margin`` clear of its part's boundary.

>>> from closure import shapes
>>> square = shapes.box([2.0, 2.0])
>>> cs, labels = square.sample_boundary(n=8, return_labels=True)
>>> labels.tolist()
[0, 0, 1, 1, 2, 2, 3, 3]
>>> cs.normals[0].tolist()
[0.0, 1.0]

Modules: `base` (the `Shape` class and input checks), `sampling` (how
samples are shared among parts and spread), `planar`, `spatial`, `cloud`
(point clouds), `meshes` (triangle meshes, with trimesh), and `distance`
(planar distances and inside tests).
"""

from .base import Shape
from .cloud import PointCloud, point_cloud
from .meshes import Mesh, mesh
from .planar import Disc, Ellipse, Polygon, disc, ellipse, polygon
from .spatial import Box, Cylinder, Sphere, box, cylinder, sphere

__all__ = ["Shape", "Polygon", "Ellipse", "Disc", "Box", "Sphere", "Cylinder", "PointCloud",
           "Mesh", "polygon", "disc", "ellipse", "box", "sphere", "cylinder", "point_cloud",
           "mesh"]
