"""Planar shapes: polygons, ellipses and discs."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .base import Shape, float_array, frozen, positive_float
from .sampling import apportion, inset, runs


class Polygon(Shape):
    """A simple planar polygon; part i is the edge from vertex i to vertex i + 1 (mod k).

    Inward normal of edge e = v_{i+1} − v_i: sign(A)·(−e_y, e_x)/‖e‖, with A
    the signed area ½ Σ (x_i y_{i+1} − x_{i+1} y_i) (positive counter-clockwise).
    Centroid: C = Σ (v_i + v_{i+1}) (x_i y_{i+1} − x_{i+1} y_i) / (6A).

    Parameters
    ----------
    vertices : (k, 2) array_like
        The vertices of a simple polygon, k >= 3, either orientation, the
        first vertex not repeated at the end.

    Attributes
    ----------
    vertices : (k, 2) array
        As given.
    signed_area, area : float
        A (positive counter-clockwise) and |A|.
    orientation : int
        +1 counter-clockwise, −1 clockwise.
    edge_lengths : (k,) array
        ‖v_{i+1} − v_i‖.
    edge_normals : (k, 2) array
        The inward unit normal of each edge.
    perimeter : float
        Σ edge_lengths.
    """

    dim = 2

    def __init__(self, vertices: ArrayLike) -> None:
        v = _validate_polygon(vertices)
        e = np.roll(v, -1, axis=0) - v
        cross = v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]
        area = 0.5 * cross.sum()
        lengths = np.linalg.norm(e, axis=1)
        self.vertices = frozen(v)
        self.signed_area = float(area)
        self.area = abs(self.signed_area)
        self.orientation = 1 if area > 0 else -1
        self.edge_lengths = frozen(lengths)
        self.edge_normals = frozen(self.orientation * np.stack([-e[:, 1], e[:, 0]], axis=1)
                                    / lengths[:, None] + 0.0)
        self.centroid = frozen(((v + np.roll(v, -1, axis=0)) * cross[:, None]).sum(axis=0)
                               / (6 * area))
        self.size = float(np.linalg.norm(v - self.centroid, axis=1).max())
        self.n_parts = len(v)
        self.perimeter = float(lengths.sum())

    def outline(self) -> np.ndarray:
        """The boundary as a closed polygon.

        Returns
        -------
        (k, 2) array
            A copy of the vertices, in the given order (the edge k − 1 → 0
            closes it).
        """
        return np.array(self.vertices)

    def _sample(self, n, spacing, parts, rng, margin):
        L = self.edge_lengths[parts]
        if rng is None:
            counts = apportion(n, L) if n is not None else np.ceil(L / spacing).astype(int)
            piece, j = runs(counts)
            u = (j + 0.5) / counts[piece]
        else:
            m = n if n is not None else int(np.ceil(L.sum() / spacing))
            piece = rng.choice(len(parts), size=m, p=L / L.sum())
            u = rng.random(m)
            order = np.lexsort((u, piece))
            piece, u = piece[order], u[order]
        edge = parts[piece]
        v = self.vertices
        t = inset(u, margin)[:, None]
        points = v[edge] + t * (np.roll(v, -1, axis=0)[edge] - v[edge])
        return points, self.edge_normals[edge], edge

    def _describe(self):
        return f"{self.n_parts} vertices, area={self.area:.4g}"


def _validate_polygon(vertices):
    v = float_array(vertices, "vertices", "(k, 2)")
    if v.ndim != 2 or v.shape[1] != 2:
        raise ValueError(f"vertices must be a (k, 2) array, got shape {v.shape}")
    if v.shape[0] < 3:
        raise ValueError(f"vertices must hold at least 3 points, got {v.shape[0]}")
    if not np.isfinite(v).all():
        raise ValueError("vertices must be finite (no NaN or inf)")
    extent = float(np.linalg.norm(v.max(axis=0) - v.min(axis=0)))
    e = np.roll(v, -1, axis=0) - v
    lengths = np.linalg.norm(e, axis=1)
    if (lengths <= 1e-12 * extent).any():
        i = int(np.argmin(lengths))
        raise ValueError(f"vertices must not repeat consecutively: vertex {i} equals vertex "
                         f"{(i + 1) % len(v)} (do not close the polygon by repeating the first "
                         "vertex)")
    area = 0.5 * (v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]).sum()
    if abs(area) <= 1e-12 * extent ** 2:
        raise ValueError("vertices must enclose a nonzero area")
    _check_simple(v, e, extent)
    return v


def _orient(p, q, r):
    """Twice the signed area of the triangles (p, q, r), broadcast: (q − p) × (r − p)."""
    return ((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
            - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))


def _check_simple(v, e, extent):
    """Raise unless no two edges meet except adjacent ones at their shared vertex.

    Only pairs whose x-ranges overlap (found by sorting) are tested: (o1·o2 ≤ 0) ∧ (o3·o4 ≤ 0)
    with o the orientations of each segment's ends about the other, plus y-range overlap.
    """
    k = len(v)
    eps = 1e-12 * extent ** 2
    turn = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
    back = (np.abs(turn) <= eps) & ((e * np.roll(e, -1, axis=0)).sum(axis=1) < 0)
    if back.any():
        raise ValueError(f"vertices must form a simple polygon: it folds back on itself at vertex "
                         f"{(int(np.argmax(back)) + 1) % k}")
    if k < 4:
        return
    a, b = v, np.roll(v, -1, axis=0)
    tol = 1e-12 * extent
    lo, hi = np.minimum(a, b) - tol, np.maximum(a, b) + tol
    order = np.argsort(lo[:, 0], kind="stable")
    first = np.arange(1, k + 1)
    last = np.searchsorted(lo[order, 0], hi[order, 0], side="right")
    counts = np.maximum(last - first, 0)
    ends = np.cumsum(counts)
    block = 2_000_000
    for s in range(0, int(ends[-1]), block):
        rows = np.arange(np.searchsorted(ends, s, side="right"),
                         np.searchsorted(ends, s + block, side="left") + 1).clip(max=k - 1)
        rows = np.unique(rows)
        piece, j = runs(counts[rows])
        i, j = order[rows[piece]], order[first[rows[piece]] + j]
        gap = (j - i) % k
        keep = (gap > 1) & (gap < k - 1) & (lo[i, 1] <= hi[j, 1]) & (lo[j, 1] <= hi[i, 1])
        i, j = i[keep], j[keep]
        o1, o2 = _orient(a[i], b[i], a[j]), _orient(a[i], b[i], b[j])
        o3, o4 = _orient(a[j], b[j], a[i]), _orient(a[j], b[j], b[i])
        hit = (o1 * o2 <= eps * eps) & (o3 * o4 <= eps * eps)
        if hit.any():
            r, c = sorted((int(i[hit][0]), int(j[hit][0])))
            raise ValueError(f"vertices must form a simple polygon: edge {r} meets edge {c}")


def polygon(vertices: ArrayLike) -> Polygon:
    """A simple polygon (convex or not, either orientation) from its (k, 2) vertices.

    Part i is the edge from vertex i to vertex i + 1 (mod k).

    Parameters
    ----------
    vertices : (k, 2) array_like
        k >= 3 distinct consecutive vertices enclosing a nonzero area, no two
        non-adjacent edges meeting; do not repeat the first vertex at the end.

    Returns
    -------
    Polygon
    """
    return Polygon(vertices)


class Ellipse(Shape):
    """The ellipse x²/a² + y²/b² ≤ 1; one part (0).

    Point at parameter θ: (a cos θ, b sin θ); inward normal −∇(x²/a² + y²/b²)
    ∝ −(x/a², y/b²). Even samples are equally spaced in arc length
    s(θ) = ∫ √(a² sin² θ + b² cos² θ) dθ, starting at (a, 0).

    Parameters
    ----------
    a, b : float
        The semi-axes along x and y, > 0.

    Attributes
    ----------
    a, b : float
        The semi-axes.
    perimeter : float
        The arc length of the boundary (trapezoidal rule on 4096 intervals of θ).
    """

    dim = 2
    n_parts = 1
    _grid = 4096

    def __init__(self, a: float, b: float) -> None:
        self.a = positive_float(a, "a")
        self.b = positive_float(b, "b")
        self.centroid = frozen([0.0, 0.0])
        self.size = max(self.a, self.b)
        th = np.linspace(0.0, 2 * np.pi, self._grid + 1)
        speed = np.hypot(self.a * np.sin(th), self.b * np.cos(th))
        self._theta = th
        self._arc = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(th))])
        self.perimeter = float(self._arc[-1])

    def outline(self, m: int = 256) -> np.ndarray:
        """The boundary as an inscribed polygon.

        Parameters
        ----------
        m : int
            Number of vertices.

        Returns
        -------
        (m, 2) array
            (a cos θ_j, b sin θ_j) at θ_j = 2πj/m, counter-clockwise from (a, 0).
        """
        th = np.linspace(0.0, 2 * np.pi, m, endpoint=False)
        return np.stack([self.a * np.cos(th), self.b * np.sin(th)], axis=1)

    def _sample(self, n, spacing, parts, rng, margin):
        m = n if n is not None else int(np.ceil(self.perimeter / spacing))
        u = np.arange(m) / m if rng is None else np.sort(rng.random(m))
        th = np.interp(u * self.perimeter, self._arc, self._theta)
        x, y = self.a * np.cos(th), self.b * np.sin(th)
        normals = -np.stack([x / self.a ** 2, y / self.b ** 2], axis=1)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        return np.stack([x, y], axis=1), normals, np.zeros(m, dtype=int)

    def _describe(self):
        return f"a={self.a:.4g}, b={self.b:.4g}"


class Disc(Ellipse):
    """The disc of radius r centred at the origin; one part (0).

    Even samples: angles 2πj/n from (r, 0); inward normal −(cos θ, sin θ).

    Parameters
    ----------
    radius : float
        r > 0.

    Attributes
    ----------
    radius : float
        r (also a = b = r, as an `Ellipse`).
    """

    def __init__(self, radius: float) -> None:
        r = positive_float(radius, "radius")
        super().__init__(r, r)
        self.radius = r

    def _sample(self, n, spacing, parts, rng, margin):
        m = n if n is not None else int(np.ceil(2 * np.pi * self.radius / spacing))
        u = np.arange(m) / m if rng is None else np.sort(rng.random(m))
        d = np.stack([np.cos(2 * np.pi * u), np.sin(2 * np.pi * u)], axis=1)
        return self.radius * d, -d, np.zeros(m, dtype=int)

    def _describe(self):
        return f"radius={self.radius:.4g}"


def disc(radius: float) -> Disc:
    """The disc of the given radius (> 0) centred at the origin; one part (0)."""
    return Disc(radius)


def ellipse(a: float, b: float) -> Ellipse:
    """The ellipse x²/a² + y²/b² ≤ 1 (semi-axes a > 0 along x, b > 0 along y); one part (0)."""
    return Ellipse(a, b)
