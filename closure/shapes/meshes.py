"""Shapes given by data: triangle meshes, through trimesh (optional, imported when needed)."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

import numpy as np

from .base import Shape, float_array, frozen
from .sampling import PLASTIC, apportion, runs

if TYPE_CHECKING:
    import trimesh


class Mesh(Shape):
    """A triangle mesh (through trimesh); part i is face i.

    Inward normal of a face: minus trimesh's outward face normal (a watertight
    mesh wound inside out, volume < 0, is read the other way round). Centroid:
    ``mesh.center_mass`` for a watertight mesh, else the area-weighted mean of
    the face centroids. Samples lie inside faces with every barycentric
    coordinate ≥ margin; even samples are shared among faces in proportion
    to their area and spread in each by the R2 sequence of Roberts, mapped to
    the triangle by b = (1 − √u, √u (1 − v), √u v), then to
    margin + (1 − 3·margin)·b.

    Parameters
    ----------
    tm : trimesh.Trimesh
        The mesh; see `mesh` for the other ways to give one.

    Attributes
    ----------
    mesh : trimesh.Trimesh
        As given.
    triangles : (F, 3, 3) array
        The vertices of each face.
    face_areas : (F,) array
        Face areas; 0 for degenerate faces (area <= 1e-14 of the largest),
        which never carry samples.
    face_normals : (F, 3) array
        Inward unit normals (0 for degenerate faces).
    watertight : bool
        trimesh's ``is_watertight``.
    """

    dim = 3

    def __init__(self, tm: trimesh.Trimesh) -> None:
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
        self.triangles = frozen(tri)
        self.face_areas = frozen(np.where(good, areas, 0.0))
        self.face_normals = frozen(-flip * outward)
        if watertight and abs(tm.volume) > 0:
            c = np.asarray(tm.center_mass, dtype=float)
        else:
            c = (areas[:, None] * tri.mean(axis=1)).sum(axis=0) / areas.sum()
        self.centroid = frozen(c)
        self.size = float(np.linalg.norm(vertices[np.unique(faces)] - c, axis=1).max())
        self.n_parts = len(faces)
        self.watertight = watertight

    def _sample(self, n, spacing, parts, rng, margin):
        areas = self.face_areas[parts]
        if areas.sum() <= 0:
            raise ValueError("where selects only degenerate (zero-area) faces")
        m = n if n is not None else int(np.ceil(areas.sum() / spacing ** 2))
        if rng is None:
            piece, j = runs(apportion(m, areas))
            u = np.mod(4.0 / 9.0 + j / PLASTIC, 1.0)
            v = np.mod(0.5 + j / PLASTIC ** 2, 1.0)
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


def mesh(mesh_or_path: Any) -> Mesh:
    """A triangle mesh: a ``trimesh.Trimesh``, a file path trimesh can load, or (vertices, faces).

    Needs trimesh (optional): ``pip install trimesh`` or ``pip install closure-toolkit[mesh]``.

    Parameters
    ----------
    mesh_or_path : trimesh.Trimesh, str or os.PathLike, or (vertices, faces)
        A mesh; a file loaded with ``trimesh.load(path, force="mesh")``; or a
        (k, 3) array of vertices and an (m, 3) array of vertex indices, taken
        as they are (``process=False``: nothing merged or removed).

    Returns
    -------
    Mesh

    Raises
    ------
    ImportError
        If trimesh is not installed.
    ValueError
        Naming the argument, for anything else or malformed vertices and faces.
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
        vertices = float_array(mesh_or_path[0], "vertices", "(k, 3)")
        try:
            faces = np.array(mesh_or_path[1], dtype=int)
        except (TypeError, ValueError):
            raise ValueError("faces must be an (m, 3) array of vertex indices") from None
        if vertices.ndim != 2 or vertices.shape[1] != 3:
            raise ValueError(f"vertices must be a (k, 3) array, got shape {vertices.shape}")
        if faces.ndim != 2 or faces.shape[1] != 3 or ((faces < 0) | (faces >= len(vertices))).any():
            raise ValueError(f"faces must be an (m, 3) array of indices into the {len(vertices)} "
                             "vertices")
        tm = trimesh.Trimesh(vertices, faces, process=False)
    else:
        raise ValueError("mesh_or_path must be a trimesh.Trimesh, a path to a mesh file or a "
                         f"(vertices, faces) pair, got {type(mesh_or_path).__name__}")
    return Mesh(tm)
