"""Shapes given by data: point clouds with normals and triangle meshes (trimesh)."""

from __future__ import annotations

import os

import numpy as np

from .base import _PLASTIC, Shape, _apportion, _array, _frozen, _runs


class PointCloud(Shape):
    """Boundary points with normals, given by the user; part i is point i.

    ``sample_boundary()`` with neither n nor spacing returns every (selected)
    point; with n, n of them: evenly strided (index ⌊(j + ½) k / n⌋) or, with a
    seed, a random subset. spacing is not supported. Corners are the user's
    business: every given point is a candidate.
    """

    _count_required = False

    def __init__(self, points, normals, inward=False, centroid=None):
        p = _array(points, "points", "(k, 2) or (k, 3)")
        if p.ndim != 2 or p.shape[1] not in (2, 3) or p.shape[0] < 1:
            raise ValueError(f"points must be a (k, 2) or (k, 3) array with k >= 1, got shape {p.shape}")
        if not np.isfinite(p).all():
            raise ValueError("points must be finite (no NaN or inf)")
        nrm = _array(normals, "normals", f"{p.shape}")
        if nrm.shape != p.shape:
            raise ValueError(f"normals must have the shape of points {p.shape}, got {nrm.shape}")
        if not np.isfinite(nrm).all():
            raise ValueError("normals must be finite (no NaN or inf)")
        lengths = np.linalg.norm(nrm, axis=1)
        if (lengths <= 1e-12).any():
            raise ValueError(f"normals must be nonzero; normal {int(np.argmin(lengths))} has zero length")
        nrm = nrm / lengths[:, None]
        self.dim = p.shape[1]
        self.points = _frozen(p)
        self.normals = _frozen(nrm if inward else -nrm)
        if centroid is None:
            c = p.mean(axis=0)
        else:
            c = _array(centroid, "centroid", f"({self.dim},)")
            if c.shape != (self.dim,) or not np.isfinite(c).all():
                raise ValueError(f"centroid must be a finite point of shape ({self.dim},), got {c.shape}")
        self.centroid = _frozen(c)
        self.size = float(np.linalg.norm(p - c, axis=1).max())
        if self.size <= 0:
            raise ValueError("points must not all coincide with the centroid (size would be 0)")
        self.n_parts = p.shape[0]

    def _sample(self, n, spacing, parts, rng, margin):
        if spacing is not None:
            raise ValueError("spacing is not supported by a point cloud; give n or neither")
        k = len(parts)
        if n is None:
            idx = parts
        elif n > k:
            raise ValueError(f"n must be <= the number of available points ({k}), got {n}")
        elif rng is None:
            idx = parts[((np.arange(n) + 0.5) * k / n).astype(int)]
        else:
            idx = parts[np.sort(rng.choice(k, size=n, replace=False))]
        return self.points[idx], self.normals[idx], idx

    def _describe(self):
        return f"{self.n_parts} points in {self.dim}D"


def point_cloud(points, normals, inward=False, centroid=None):
    """A shape given by boundary points and their normals.

    Parameters
    ----------
    points, normals : (k, d) arrays, d = 2 or 3
    inward : bool
        False (default): the normals point OUT of the object and are flipped;
        True: they already point in.
    centroid : (d,) array, optional
        The object's centroid; default the mean of the points.
    """
    return PointCloud(points, normals, inward=inward, centroid=centroid)


# --------------------------------------------------------------------------- meshes
class Mesh(Shape):
    """A triangle mesh (through trimesh); part i is face i.

    Inward normal of a face: minus trimesh's outward face normal (a watertight
    mesh wound inside out, volume < 0, is read the other way round). Centroid:
    ``mesh.center_mass`` for a watertight mesh, else the area-weighted mean of
    the face centroids. Samples lie inside faces with every barycentric
    coordinate ≥ margin; even samples are shared among faces in proportion
    to their area and spread in each by the R2 sequence of Roberts, mapped to
    the triangle by b = (1 − √u, √u (1 − v), √u v).
    """

    dim = 3

    def __init__(self, tm):
        vertices = np.asarray(tm.vertices, dtype=float)
        faces = np.asarray(tm.faces, dtype=int)
        if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
            raise ValueError(f"mesh must have triangle faces, got faces of shape {faces.shape}")
        if not np.isfinite(vertices).all():
            raise ValueError("mesh vertices must be finite (no NaN or inf)")
        tri = vertices[faces]
        cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        areas = 0.5 * np.linalg.norm(cross, axis=1)
        if areas.sum() <= 0:
            raise ValueError("mesh must have a nonzero surface area")
        watertight = bool(tm.is_watertight)
        flip = -1.0 if watertight and tm.volume < 0 else 1.0
        good = areas > 1e-14 * areas.max()
        outward = np.zeros_like(cross)
        outward[good] = cross[good] / (2 * areas[good, None])
        self.mesh = tm
        self.triangles = _frozen(tri)
        self.face_areas = _frozen(np.where(good, areas, 0.0))
        self.face_normals = _frozen(-flip * outward)
        if watertight and abs(tm.volume) > 0:
            c = np.asarray(tm.center_mass, dtype=float)
        else:
            c = (areas[:, None] * tri.mean(axis=1)).sum(axis=0) / areas.sum()
        self.centroid = _frozen(c)
        self.size = float(np.linalg.norm(vertices[np.unique(faces)] - c, axis=1).max())
        self.n_parts = len(faces)
        self.watertight = watertight

    def _sample(self, n, spacing, parts, rng, margin):
        areas = self.face_areas[parts]
        if areas.sum() <= 0:
            raise ValueError("where selects only degenerate (zero-area) faces")
        m = n if n is not None else int(np.ceil(areas.sum() / spacing ** 2))
        if rng is None:
            piece, j = _runs(_apportion(m, areas))
            u = np.mod(4.0 / 9.0 + j / _PLASTIC, 1.0)
            v = np.mod(0.5 + j / _PLASTIC ** 2, 1.0)
        else:
            piece = np.sort(rng.choice(len(parts), size=m, p=areas / areas.sum()))
            u, v = rng.random(m), rng.random(m)
        face = parts[piece]
        su = np.sqrt(u)
        bary = np.stack([1.0 - su, su * (1.0 - v), su * v], axis=1)
        bary = margin + (1.0 - 3.0 * margin) * bary
        points = np.einsum("ki,kij->kj", bary, self.triangles[face])
        return points, self.face_normals[face], face

    def _describe(self):
        return f"{self.n_parts} faces, {'watertight' if self.watertight else 'open'}"


def mesh(mesh_or_path):
    """A triangle mesh: a ``trimesh.Trimesh``, a file path trimesh can load, or (vertices, faces).

    Needs trimesh (optional): ``pip install trimesh`` or ``pip install closure-toolkit[mesh]``.
    """
    try:
        import trimesh
    except ImportError as exc:
        raise ImportError("closure.shapes.mesh needs trimesh: pip install trimesh "
                          "(or pip install 'closure-toolkit[mesh]')") from exc
    if isinstance(mesh_or_path, (str, os.PathLike)):
        tm = trimesh.load(os.fspath(mesh_or_path), force="mesh")
    elif isinstance(mesh_or_path, trimesh.Trimesh):
        tm = mesh_or_path
    elif isinstance(mesh_or_path, (tuple, list)) and len(mesh_or_path) == 2:
        vertices = _array(mesh_or_path[0], "vertices", "(k, 3)")
        try:
            faces = np.array(mesh_or_path[1], dtype=int)
        except (TypeError, ValueError):
            raise ValueError("faces must be an (m, 3) array of vertex indices") from None
        if vertices.ndim != 2 or vertices.shape[1] != 3:
            raise ValueError(f"vertices must be a (k, 3) array, got shape {vertices.shape}")
        if faces.ndim != 2 or faces.shape[1] != 3 or ((faces < 0) | (faces >= len(vertices))).any():
            raise ValueError(f"faces must be an (m, 3) array of indices into the {len(vertices)} vertices")
        tm = trimesh.Trimesh(vertices, faces, process=False)
    else:
        raise ValueError("mesh_or_path must be a trimesh.Trimesh, a path to a mesh file or a "
                         f"(vertices, faces) pair, got {type(mesh_or_path).__name__}")
    return Mesh(tm)
