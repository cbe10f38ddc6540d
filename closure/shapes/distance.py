"""Distances from points to planar shapes, and inside tests, in plain numpy.

The gap of a point to a shape is 0 inside the shape and its distance to the
boundary outside:

- a shape with an ``outline()`` (a `Polygon`: exact; an `Ellipse` or a
  `Disc`: their inscribed outline polygon of 256 vertices): inside by the
  even-odd crossing rule, distance to the nearest edge of the outline;
- a `PointCloud` (2D, or 3D alike): 0 when the point lies behind the
  nearest sample's surface (on the side its inward normal points to), else
  the distance to the nearest sample less half the median spacing of the
  samples (`median_spacing`), and at least 0 — a point on the sampled
  boundary between two samples counts as on it.

Work arrays are (points × boundary) in blocks of about a million entries, so
memory stays bounded for large inputs.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..validation import real_number
from .base import float_array
from .cloud import PointCloud

_BLOCK = 1 << 20  # entries of a (points × boundary points) work array


def signed_gap(shape: Any, points: ArrayLike) -> np.ndarray:
    """Per point: 0 inside the shape, else its distance to the shape's boundary.

    Parameters
    ----------
    shape : Polygon, Ellipse, Disc, PointCloud, or any shape with an ``outline()``
        ``outline()`` must return the (m, 2) vertices of a closed polygon,
        m >= 3 (the last vertex joins the first).
    points : (p, d) array_like
        Finite points; d = 2, or the dimension of a point cloud.

    Returns
    -------
    (p,) array
        Gaps >= 0. Outline shapes: exact for the outline polygon; a point
        exactly on the boundary has gap 0 (or a rounding error's worth:
        the even-odd rule may put it on either side, and its distance to the
        boundary is 0). Point clouds: see the module docstring.

    Raises
    ------
    ValueError
        Naming ``shape`` if it has neither an outline nor is a point cloud, or
        its outline is not an (m, 2) finite array with m >= 3; naming
        ``points`` if they are not a finite (p, d) array.
    """
    if isinstance(shape, PointCloud):
        pts = _points(points, shape.dim, "points")
        return _cloud_gap(shape.points, shape.normals, pts)
    poly = _outline(shape)
    pts = _points(points, 2, "points")
    inside = _even_odd_inside(poly, pts)
    return np.where(inside, 0.0, _polygon_distance(poly, pts))


def distance_to(shape: Any, point: ArrayLike) -> float:
    """The gap of one point: 0 inside the shape, else its distance to the boundary.

    Parameters
    ----------
    shape
        As for `signed_gap`.
    point : (d,) array_like
        A finite point; d = 2, or the dimension of a point cloud.

    Returns
    -------
    float
        ``signed_gap(shape, point[None])[0]``.
    """
    dim = shape.dim if isinstance(shape, PointCloud) else 2
    p = float_array(point, "point", f"({dim},)")
    if p.shape != (dim,):
        raise ValueError(f"point must be a single point, a ({dim},) array, got shape {p.shape}")
    if not np.isfinite(p).all():
        raise ValueError("point must be finite (no NaN or inf)")
    return float(signed_gap(shape, p[None, :])[0])


def within(shape: Any, points: ArrayLike, distance: float) -> np.ndarray:
    """Which points lie inside the shape or within a distance of it.

    Parameters
    ----------
    shape, points
        As for `signed_gap`.
    distance : float
        A finite distance >= 0 (0: inside or on the boundary only).

    Returns
    -------
    (p,) bool array
        ``signed_gap(shape, points) <= distance``.
    """
    return signed_gap(shape, points) <= real_number(distance, "distance", 0.0)


def median_spacing(cloud: PointCloud | ArrayLike) -> float:
    """The median distance from a sample to its nearest neighbour.

    Parameters
    ----------
    cloud : PointCloud or (k, d) array_like
        A point cloud, or finite points.

    Returns
    -------
    float
        median_i min_{j ≠ i} ‖x_i − x_j‖; 0.0 for fewer than 2 points.
    """
    if isinstance(cloud, PointCloud):
        pts = cloud.points
    else:
        pts = float_array(cloud, "cloud", "(k, d)")
        if pts.ndim != 2:
            raise ValueError("cloud must be a PointCloud or a (k, d) array of points, "
                             f"got shape {pts.shape}")
        if not np.isfinite(pts).all():
            raise ValueError("cloud must be finite (no NaN or inf)")
    k = len(pts)
    if k < 2:
        return 0.0
    nearest = np.empty(k)
    for rows in _blocks(k, k):
        d = np.linalg.norm(pts[rows, None, :] - pts[None], axis=2)
        d[np.arange(len(rows)), rows] = np.inf
        nearest[rows] = d.min(axis=1)
    return float(np.median(nearest))


def _outline(shape):
    outline = getattr(shape, "outline", None)
    if not callable(outline):
        raise ValueError("shape must be a planar shape with an outline() (Polygon, Ellipse, Disc) "
                         f"or a PointCloud, got {type(shape).__name__}")
    poly = float_array(outline(), "shape.outline()", "(m, 2)")
    if poly.ndim != 2 or poly.shape[1] != 2 or poly.shape[0] < 3:
        raise ValueError("shape.outline() must return an (m, 2) array with m >= 3, "
                         f"got shape {poly.shape}")
    if not np.isfinite(poly).all():
        raise ValueError("shape.outline() must be finite (no NaN or inf)")
    return poly


def _points(points, dim, name):
    pts = float_array(points, name, f"(p, {dim})")
    if pts.ndim != 2 or pts.shape[1] != dim:
        raise ValueError(f"{name} must be a (p, {dim}) array, got shape {pts.shape}")
    if not np.isfinite(pts).all():
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return pts


def _blocks(p, k):
    """Row index blocks over p rows, each block × k about _BLOCK entries."""
    step = max(1, _BLOCK // max(k, 1))
    return [np.arange(s, min(s + step, p)) for s in range(0, p, step)]


def _even_odd_inside(poly, points):
    """(p,) inside the closed polygon by the even-odd rule.

    A horizontal ray from (x, y) to +∞ crosses edge a → b when the edge
    straddles the ray's line, (a_y > y) ≠ (b_y > y), to the right of the
    point, x < a_x + (y − a_y)(b_x − a_x)/(b_y − a_y); inside ⇔ an odd number
    of crossings. Points on the boundary may land on either side.
    """
    a, b = poly, np.roll(poly, -1, axis=0)
    dy = b[:, 1] - a[:, 1]
    slope = np.divide(b[:, 0] - a[:, 0], dy, out=np.zeros_like(dy), where=dy != 0)
    inside = np.zeros(len(points), dtype=bool)
    for rows in _blocks(len(points), len(poly)):
        x, y = points[rows, 0, None], points[rows, 1, None]
        straddle = (a[None, :, 1] > y) != (b[None, :, 1] > y)
        right = x < a[None, :, 0] + (y - a[None, :, 1]) * slope[None]
        inside[rows] = np.count_nonzero(straddle & right, axis=1) % 2 == 1
    return inside


def _polygon_distance(poly, points):
    """(p,) distance to the nearest edge a → b: ‖p − (a + t(b − a))‖,
    t = clip((p − a)·(b − a)/‖b − a‖², 0, 1) (t = 0 for a zero-length edge)."""
    a = poly
    ab = np.roll(poly, -1, axis=0) - a
    ab2 = np.einsum("kd,kd->k", ab, ab)
    out = np.empty(len(points))
    for rows in _blocks(len(points), len(poly)):
        p = points[rows]
        num = np.einsum("pkd,kd->pk", p[:, None, :] - a[None], ab)
        t = np.clip(np.divide(num, ab2, out=np.zeros_like(num), where=ab2 > 0), 0.0, 1.0)
        d = np.linalg.norm(p[:, None, :] - (a[None] + t[..., None] * ab[None]), axis=2)
        out[rows] = d.min(axis=1)
    return out


def _cloud_gap(cloud, inward, points):
    """(p,) gaps to a point cloud with inward unit normals (see the module docstring)."""
    half = 0.5 * median_spacing(cloud)
    out = np.empty(len(points))
    for rows in _blocks(len(points), len(cloud)):
        p = points[rows]
        dist = np.linalg.norm(p[:, None, :] - cloud[None], axis=2)
        nearest = dist.argmin(axis=1)
        d = dist[np.arange(len(rows)), nearest]
        behind = np.einsum("pd,pd->p", p - cloud[nearest], inward[nearest]) > 0
        out[rows] = np.where(behind, 0.0, np.maximum(d - half, 0.0))
    return out
