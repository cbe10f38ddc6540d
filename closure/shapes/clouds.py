"""Deprecated: point clouds live in `closure.shapes.cloud`, meshes in `closure.shapes.meshes`.

Importing this module warns (DeprecationWarning); import from `closure.shapes`
instead, whose names are unchanged.
"""

from __future__ import annotations

import warnings

from .cloud import PointCloud, point_cloud
from .meshes import Mesh, mesh

warnings.warn("closure.shapes.clouds is deprecated: import PointCloud and point_cloud from "
              "closure.shapes (or closure.shapes.cloud), Mesh and mesh from closure.shapes "
              "(or closure.shapes.meshes)", DeprecationWarning, stacklevel=2)

__all__ = ["PointCloud", "point_cloud", "Mesh", "mesh"]
