"""Shapes given by data: boundary points with normals."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .base import Shape, float_array, frozen


class PointCloud(Shape):
    """Boundary points with normals, given by the user; part i is point i.

    ``sample_boundary()`` with neither n nor spacing returns every (selected)
    point; with n, n of them: evenly strided (index ⌊(j + ½) k / n⌋) or, with a
    seed, a random subset. spacing is not supported. Corners are the user's
    business: every given point is a candidate.

    Parameters
    ----------
    points, normals : (k, d) array_like, d = 2 or 3
        Finite points, k >= 1, and their nonzero normals (any length).
    inward : bool
        False: the normals point out of the object and are flipped; True:
        they already point in.
    centroid : (d,) array_like, optional
        The object's centroid; default the mean of the points.

    Attributes
    ----------
    points : (k, d) array
        As given.
    normals : (k, d) array
        The inward unit normals.
    """

    _count_required = False

    def __init__(self, points: ArrayLike, normals: ArrayLike, inward: bool = False,
                 centroid: ArrayLike | None = None) -> None:
        p = float_array(points, "points", "(k, 2) or (k, 3)")
        if p.ndim != 2 or p.shape[1] not in (2, 3) or p.shape[0] < 1:
            raise ValueError("points must be a (k, 2) or (k, 3) array with k >= 1, "
                             f"got shape {p.shape}")
        if not np.isfinite(p).all():
            raise ValueError("points must be finite (no NaN or inf)")
        nrm = float_array(normals, "normals", f"{p.shape}")
        if nrm.shape != p.shape:
            raise ValueError(f"normals must have the shape of points {p.shape}, got {nrm.shape}")
        if not np.isfinite(nrm).all():
            raise ValueError("normals must be finite (no NaN or inf)")
        lengths = np.linalg.norm(nrm, axis=1)
        if (lengths <= 1e-12).any():
            raise ValueError(f"normals must be nonzero; normal {int(np.argmin(lengths))} "
                             "has zero length")
        nrm = nrm / lengths[:, None]
        self.dim = p.shape[1]
        self.points = frozen(p)
        self.normals = frozen(nrm if inward else -nrm)
        if centroid is None:
            c = p.mean(axis=0)
        else:
            c = float_array(centroid, "centroid", f"({self.dim},)")
            if c.shape != (self.dim,) or not np.isfinite(c).all():
                raise ValueError(f"centroid must be a finite point of shape ({self.dim},), "
                                 f"got {c.shape}")
        self.centroid = frozen(c)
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


def point_cloud(points: ArrayLike, normals: ArrayLike, inward: bool = False,
                centroid: ArrayLike | None = None) -> PointCloud:
    """A shape given by boundary points and their normals; part i is point i.

    Parameters
    ----------
    points, normals : (k, d) array_like, d = 2 or 3
    inward : bool
        False (default): the normals point OUT of the object and are flipped;
        True: they already point in.
    centroid : (d,) array_like, optional
        The object's centroid; default the mean of the points.

    Returns
    -------
    PointCloud
    """
    return PointCloud(points, normals, inward=inward, centroid=centroid)
