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
"""

from __future__ import annotations

import numbers
import os

import numpy as np

from .contacts import ContactSet

_GOLDEN_ANGLE = np.pi * (3.0 - np.sqrt(5.0))
_PLASTIC = 1.32471795724474602596
_DEFAULT_MARGIN = 1e-3


# --------------------------------------------------------------------------- helpers
def _positive(value, name):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}") from None
    if not np.isfinite(x) or x <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return x


def _array(value, name, shape_text):
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a {shape_text} array of numbers") from None
    return arr


def _frozen(arr):
    arr = np.array(arr, dtype=float)
    arr.flags.writeable = False
    return arr


def _apportion(n, weights):
    """Integer counts summing to n, proportional to weights (largest remainder)."""
    quota = n * weights / weights.sum()
    counts = np.floor(quota).astype(int)
    rest = int(n - counts.sum())
    if rest > 0:
        counts[np.argsort(counts - quota, kind="stable")[:rest]] += 1
    return counts


def _runs(counts):
    """For pieces with the given counts: (piece of each sample, index within its piece)."""
    piece = np.repeat(np.arange(len(counts)), counts)
    start = np.cumsum(counts) - counts
    return piece, np.arange(piece.size) - start[piece]


def _grid_cells(sides, counts):
    """Cells (F, 2) of per-face grids with about counts[f] cells of side ≈ h_f = √(area_f / counts_f).

    The shorter side gets c = max(1, round(side / h_f)) cells, the longer one
    max(1, round(counts_f / c)), so each face is within c/2 of its count.
    """
    counts = np.asarray(counts)
    short = sides.argmin(axis=1)
    rows = np.arange(len(sides))
    h = np.sqrt(sides.prod(axis=1) / np.maximum(counts, 1))
    cells = np.empty(sides.shape, dtype=int)
    cells[rows, short] = np.maximum(1, np.round(sides[rows, short] / h))
    cells[rows, 1 - short] = np.maximum(1, np.round(counts / cells[rows, short]))
    return np.where(counts[:, None] > 0, cells, 0)


def _inset(u, margin):
    """Map u ∈ [0, 1] to margin + (1 − 2·margin)·u, clear of both ends."""
    return margin + (1.0 - 2.0 * margin) * u


# --------------------------------------------------------------------------- base class
class Shape:
    """A rigid object's boundary, sampled into candidate contacts.

    Attributes
    ----------
    dim : int
        2 (planar) or 3 (spatial).
    centroid : (d,) array
        Area (2D) or volume (3D) centroid; the torque reference of the samples.
    size : float
        The largest distance from the centroid to the boundary; the torque scale.
    n_parts : int
        The number of boundary parts (labels run from 0 to n_parts − 1).
    """

    dim: int
    centroid: np.ndarray
    size: float
    n_parts: int
    _count_required = True

    def sample_boundary(self, n=None, spacing=None, friction=0.0, model="auto", torsion=0.0,
                        seed=None, where=None, margin=_DEFAULT_MARGIN, return_labels=False):
        """Candidate contacts on the boundary, with inward unit normals.

        Parameters
        ----------
        n : int, optional
            Number of samples. Exact for every shape with a seed, and without one
            for polygons, discs, ellipses, spheres, meshes and point clouds. Even
            samples on a 3D box and a cylinder side form grids: each face is then
            within half a grid row of its share of n (a few percent of n).
        spacing : float, optional
            Distance between neighbouring samples along the boundary: arc length
            in 2D; in 3D a length h, each sample covering about h² of area.
            Exactly one of n and spacing must be given (point clouds: at most one).
        friction, model, torsion
            Passed to `ContactSet`.
        seed : None, int or numpy Generator
            None: deterministic, evenly spaced samples. Otherwise random samples,
            uniform with respect to boundary length or area.
        where : iterable of int or callable, optional
            Labels of the parts that may carry contacts (see the shape's
            docstring for its numbering); n and spacing then refer to these parts.
            A callable takes the (k, d) sample points and returns a boolean mask
            of shape (k,); it filters the samples after they are drawn, so n is
            then a density over the parts, not the count returned.
        margin : float
            Relative clearance from corners, edges and rims, 0 < margin < 0.25:
            a fraction of each edge (polygon), face side (box), height or radius
            (cylinder), or the least barycentric coordinate (mesh).
        return_labels : bool
            Also return the (k,) integer label of each sample's part.

        Returns
        -------
        ContactSet, or (ContactSet, labels) when return_labels is True
            With center = shape.centroid and scale = shape.size.
        """
        if n is not None and spacing is not None:
            raise ValueError("give exactly one of n and spacing, not both")
        if n is None and spacing is None and self._count_required:
            raise ValueError("give exactly one of n (number of samples) and spacing")
        if n is not None:
            if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 1:
                raise ValueError(f"n must be an integer >= 1, got {n!r}")
            n = int(n)
        if spacing is not None:
            spacing = _positive(spacing, "spacing")
        try:
            margin = float(margin)
        except (TypeError, ValueError):
            margin = float("nan")
        if not 0.0 < margin < 0.25:
            raise ValueError(f"margin must be a number with 0 < margin < 0.25, got {margin!r}")
        parts, predicate = self._parse_where(where)
        rng = None if seed is None else np.random.default_rng(seed)
        points, normals, labels = self._sample(n, spacing, parts, rng, margin)
        if predicate is not None:
            mask = np.asarray(predicate(points))
            if mask.shape != (points.shape[0],) or mask.dtype != bool:
                raise ValueError(f"where(points) must return a boolean array of shape ({points.shape[0]},), "
                                 f"got {mask.dtype} array of shape {mask.shape}")
            points, normals, labels = points[mask], normals[mask], labels[mask]
        contacts = ContactSet(points.reshape(-1, self.dim), normals.reshape(-1, self.dim), friction, model,
                              torsion, center=self.centroid, scale=self.size)
        return (contacts, labels.astype(int)) if return_labels else contacts

    def _parse_where(self, where):
        if where is None:
            return np.arange(self.n_parts), None
        if callable(where):
            return np.arange(self.n_parts), where
        try:
            labels = np.asarray(list(where))
        except TypeError:
            raise ValueError("where must be None, an iterable of part labels or a callable "
                             f"on points, got {type(where).__name__}") from None
        if labels.size == 0:
            raise ValueError("where selects no parts (empty list of labels)")
        if labels.dtype.kind not in "iu" or labels.ndim != 1:
            raise ValueError(f"where must hold integer part labels, got {labels.dtype} array "
                             f"of shape {labels.shape}")
        bad = (labels < 0) | (labels >= self.n_parts)
        if bad.any():
            raise ValueError(f"where labels must lie in 0..{self.n_parts - 1} "
                             f"({type(self).__name__} has {self.n_parts} parts), got {labels[bad][0]}")
        return np.unique(labels), None

    def _sample(self, n, spacing, parts, rng, margin):
        raise NotImplementedError

    def __repr__(self):
        c = ", ".join(f"{x:.4g}" for x in self.centroid)
        return f"{type(self).__name__}({self._describe()}, centroid=({c}), size={self.size:.4g})"

    def _describe(self):
        return f"{self.n_parts} parts"


# --------------------------------------------------------------------------- polygons
class Polygon(Shape):
    """A simple planar polygon; part i is the edge from vertex i to vertex i + 1 (mod k).

    Inward normal of edge e = v_{i+1} − v_i: sign(A)·(−e_y, e_x)/‖e‖, with A
    the signed area ½ Σ (x_i y_{i+1} − x_{i+1} y_i) (positive counter-clockwise).
    Centroid: C = Σ (v_i + v_{i+1}) (x_i y_{i+1} − x_{i+1} y_i) / (6A).
    """

    dim = 2

    def __init__(self, vertices):
        v = _validate_polygon(vertices)
        e = np.roll(v, -1, axis=0) - v
        cross = v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]
        area = 0.5 * cross.sum()
        lengths = np.linalg.norm(e, axis=1)
        self.vertices = _frozen(v)
        self.signed_area = float(area)
        self.area = abs(self.signed_area)
        self.orientation = 1 if area > 0 else -1
        self.edge_lengths = _frozen(lengths)
        self.edge_normals = _frozen(self.orientation * np.stack([-e[:, 1], e[:, 0]], axis=1)
                                    / lengths[:, None] + 0.0)
        self.centroid = _frozen(((v + np.roll(v, -1, axis=0)) * cross[:, None]).sum(axis=0) / (6 * area))
        self.size = float(np.linalg.norm(v - self.centroid, axis=1).max())
        self.n_parts = len(v)
        self.perimeter = float(lengths.sum())

    def outline(self):
        """The (k, 2) vertices, in the given order."""
        return np.array(self.vertices)

    def _sample(self, n, spacing, parts, rng, margin):
        L = self.edge_lengths[parts]
        if rng is None:
            counts = _apportion(n, L) if n is not None else np.ceil(L / spacing).astype(int)
            piece, j = _runs(counts)
            u = (j + 0.5) / counts[piece]
        else:
            m = n if n is not None else int(np.ceil(L.sum() / spacing))
            piece = rng.choice(len(parts), size=m, p=L / L.sum())
            u = rng.random(m)
            order = np.lexsort((u, piece))
            piece, u = piece[order], u[order]
        edge = parts[piece]
        v = self.vertices
        t = _inset(u, margin)[:, None]
        points = v[edge] + t * (np.roll(v, -1, axis=0)[edge] - v[edge])
        return points, self.edge_normals[edge], edge

    def _describe(self):
        return f"{self.n_parts} vertices, area={self.area:.4g}"


def _validate_polygon(vertices):
    v = _array(vertices, "vertices", "(k, 2)")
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
                         f"{(i + 1) % len(v)} (do not close the polygon by repeating the first vertex)")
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
        piece, j = _runs(counts[rows])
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


def polygon(vertices):
    """A simple polygon (convex or not, either orientation) from its (k, 2) vertices.

    Part i is the edge from vertex i to vertex i + 1 (mod k).
    """
    return Polygon(vertices)


def box(sizes):
    """A rectangle (2 sizes) or a box (3 sizes), centred at the origin, axis-aligned.

    2 sizes (w, h): a `Polygon` with counter-clockwise vertices (−w/2, −h/2),
    (w/2, −h/2), (w/2, h/2), (−w/2, h/2); edges 0 bottom, 1 right, 2 top, 3 left.
    3 sizes: a `Box`; face 2k is at x_k = −s_k/2 and face 2k + 1 at x_k = +s_k/2
    (0: −x, 1: +x, 2: −y, 3: +y, 4: −z, 5: +z).
    """
    s = _array(sizes, "sizes", "(2,) or (3,)")
    if s.shape not in ((2,), (3,)):
        raise ValueError(f"sizes must hold 2 (rectangle) or 3 (box) side lengths, got shape {s.shape}")
    if not np.isfinite(s).all() or (s <= 0).any():
        raise ValueError(f"sizes must be finite and > 0, got {s.tolist()}")
    if s.shape == (2,):
        w, h = s / 2
        return Polygon([[-w, -h], [w, -h], [w, h], [-w, h]])
    return Box(s)


# --------------------------------------------------------------------------- ellipses
class Ellipse(Shape):
    """The ellipse x²/a² + y²/b² ≤ 1; one part (0).

    Point at parameter θ: (a cos θ, b sin θ); inward normal −∇(x²/a² + y²/b²)
    ∝ −(x/a², y/b²). Even samples are equally spaced in arc length
    s(θ) = ∫ √(a² sin² θ + b² cos² θ) dθ, starting at (a, 0).
    """

    dim = 2
    n_parts = 1
    _grid = 4096

    def __init__(self, a, b):
        self.a = _positive(a, "a")
        self.b = _positive(b, "b")
        self.centroid = _frozen([0.0, 0.0])
        self.size = max(self.a, self.b)
        th = np.linspace(0.0, 2 * np.pi, self._grid + 1)
        speed = np.hypot(self.a * np.sin(th), self.b * np.cos(th))
        self._theta = th
        self._arc = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(th))])
        self.perimeter = float(self._arc[-1])

    def outline(self, m=256):
        """(m, 2) points around the boundary."""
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
    """The disc of radius r centred at the origin; one part (0)."""

    def __init__(self, radius):
        r = _positive(radius, "radius")
        super().__init__(r, r)
        self.radius = r

    def _sample(self, n, spacing, parts, rng, margin):
        m = n if n is not None else int(np.ceil(2 * np.pi * self.radius / spacing))
        u = np.arange(m) / m if rng is None else np.sort(rng.random(m))
        d = np.stack([np.cos(2 * np.pi * u), np.sin(2 * np.pi * u)], axis=1)
        return self.radius * d, -d, np.zeros(m, dtype=int)

    def _describe(self):
        return f"radius={self.radius:.4g}"


def disc(radius):
    """The disc of the given radius centred at the origin."""
    return Disc(radius)


def ellipse(a, b):
    """The ellipse x²/a² + y²/b² ≤ 1 (semi-axes a along x, b along y)."""
    return Ellipse(a, b)


# --------------------------------------------------------------------------- 3D solids
class Box(Shape):
    """An axis-aligned box centred at the origin with side lengths s.

    Face 2k lies at x_k = −s_k/2 (inward normal +e_k), face 2k + 1 at
    x_k = +s_k/2 (inward normal −e_k): 0 −x, 1 +x, 2 −y, 3 +y, 4 −z, 5 +z.
    Even samples: n is shared among the faces by area, and each face carries
    a grid of about its share (see `_grid_cells`); spacing h: ⌈side/h⌉ cells
    along each side.
    """

    dim = 3
    n_parts = 6

    def __init__(self, sizes):
        s = _array(sizes, "sizes", "(3,)")
        if s.shape != (3,) or not np.isfinite(s).all() or (s <= 0).any():
            raise ValueError(f"sizes must be 3 finite side lengths > 0, got {np.asarray(sizes).tolist()}")
        self.sizes = _frozen(s)
        self.centroid = _frozen(np.zeros(3))
        self.size = float(np.linalg.norm(s) / 2)
        axes = np.arange(6) // 2
        self._along = np.array([[a for a in range(3) if a != k] for k in axes])
        self._areas = s[self._along[:, 0]] * s[self._along[:, 1]]

    def _sample(self, n, spacing, parts, rng, margin):
        areas = self._areas[parts]
        if rng is None:
            sides = self.sizes[self._along[parts]]
            cells = (np.ceil(sides / spacing).astype(int) if spacing is not None
                     else _grid_cells(sides, _apportion(n, areas)))
            counts = cells.prod(axis=1)
            piece, j = _runs(counts)
            nu = cells[piece, 0]
            uv = np.stack([(j % nu + 0.5) / nu, (j // nu + 0.5) / cells[piece, 1]], axis=1)
        else:
            m = n if n is not None else int(np.ceil(areas.sum() / spacing ** 2))
            piece = np.sort(rng.choice(len(parts), size=m, p=areas / areas.sum()))
            uv = rng.random((m, 2))
        face = parts[piece]
        axis, sign = face // 2, np.where(face % 2 == 1, 1.0, -1.0)
        k = len(face)
        points = np.empty((k, 3))
        rows = np.arange(k)
        points[rows, axis] = sign * self.sizes[axis] / 2
        along = self._along[face]
        points[rows[:, None], along] = self.sizes[along] * (_inset(uv, margin) - 0.5)
        normals = np.zeros((k, 3))
        normals[rows, axis] = -sign
        return points, normals, face

    def _describe(self):
        return "sizes=(" + ", ".join(f"{x:.4g}" for x in self.sizes) + ")"


class Sphere(Shape):
    """The sphere of radius r centred at the origin; one part (0).

    Even samples: the Fibonacci sphere z_j = 1 − (2j + 1)/n, φ_j = j·π(3 − √5).
    """

    dim = 3
    n_parts = 1

    def __init__(self, radius):
        self.radius = _positive(radius, "radius")
        self.centroid = _frozen(np.zeros(3))
        self.size = self.radius

    def _sample(self, n, spacing, parts, rng, margin):
        m = n if n is not None else int(np.ceil(4 * np.pi * self.radius ** 2 / spacing ** 2))
        if rng is None:
            j = np.arange(m)
            z = 1.0 - (2 * j + 1) / m
            r = np.sqrt(1.0 - z * z)
            d = np.stack([r * np.cos(j * _GOLDEN_ANGLE), r * np.sin(j * _GOLDEN_ANGLE), z], axis=1)
        else:
            d = rng.normal(size=(m, 3))
            d /= np.linalg.norm(d, axis=1, keepdims=True)
        return self.radius * d, -d, np.zeros(m, dtype=int)

    def _describe(self):
        return f"radius={self.radius:.4g}"


class Cylinder(Shape):
    """The solid cylinder x² + y² ≤ r², |z| ≤ h/2 (axis z, centred at the origin).

    Parts: 0 the side (inward normal −(cos θ, sin θ, 0)), 1 the bottom cap
    z = −h/2 (normal +e_z), 2 the top cap z = +h/2 (normal −e_z); the rims are
    excluded. Even samples: a θ–z grid on the side, a sunflower on each cap.
    """

    dim = 3
    n_parts = 3

    def __init__(self, radius, height):
        self.radius = _positive(radius, "radius")
        self.height = _positive(height, "height")
        self.centroid = _frozen(np.zeros(3))
        self.size = float(np.hypot(self.radius, self.height / 2))
        r, h = self.radius, self.height
        self._areas = np.array([2 * np.pi * r * h, np.pi * r * r, np.pi * r * r])

    def _sample(self, n, spacing, parts, rng, margin):
        r, H = self.radius, self.height
        areas = self._areas[parts]
        if rng is None:
            if n is not None:
                counts = np.zeros(3, dtype=int)
                counts[parts] = _apportion(n, areas)
                grid = _grid_cells(np.array([[2 * np.pi * r, H]]), counts[:1])[0]
                caps = counts[1:]
            else:
                grid = (int(np.ceil(2 * np.pi * r / spacing)), int(np.ceil(H / spacing))) if 0 in parts else (0, 0)
                caps = np.array([np.ceil(self._areas[c] / spacing ** 2) if c in parts else 0 for c in (1, 2)],
                                dtype=int)
            j = np.arange(grid[0] * grid[1])
            th = 2 * np.pi * (j % grid[0]) / max(grid[0], 1)
            zu = (j // max(grid[0], 1) + 0.5) / max(grid[1], 1)
            cap_label = np.repeat([1, 2], caps)
            _, jj = _runs(caps)
            rad = r * (1 - margin) * np.sqrt((jj + 0.5) / caps[cap_label - 1].clip(1))
            ang = jj * _GOLDEN_ANGLE
        else:
            m = n if n is not None else int(np.ceil(areas.sum() / spacing ** 2))
            label = np.sort(parts[rng.choice(len(parts), size=m, p=areas / areas.sum())])
            u = rng.random((m, 2))
            side = label == 0
            th, zu = 2 * np.pi * u[side, 0], u[side, 1]
            cap_label = label[~side]
            rad = r * (1 - margin) * np.sqrt(u[~side, 0])
            ang = 2 * np.pi * u[~side, 1]
        c, s = np.cos(th), np.sin(th)
        side_points = np.stack([r * c, r * s, H * (_inset(zu, margin) - 0.5)], axis=1)
        side_normals = np.stack([-c, -s, np.zeros_like(c)], axis=1)
        zsign = np.where(cap_label == 1, -1.0, 1.0)
        zero = np.zeros_like(rad)
        cap_points = np.stack([rad * np.cos(ang), rad * np.sin(ang), zsign * H / 2], axis=1)
        cap_normals = np.stack([zero, zero, -zsign], axis=1)
        return (np.concatenate([side_points, cap_points]), np.concatenate([side_normals, cap_normals]),
                np.concatenate([np.zeros(len(th), dtype=int), cap_label]))

    def _describe(self):
        return f"radius={self.radius:.4g}, height={self.height:.4g}"


def sphere(radius):
    """The sphere of the given radius centred at the origin."""
    return Sphere(radius)


def cylinder(radius, height):
    """The solid cylinder of the given radius and height, axis z, centred at the origin."""
    return Cylinder(radius, height)


# --------------------------------------------------------------------------- given samples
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


__all__ = ["Shape", "Polygon", "Ellipse", "Disc", "Box", "Sphere", "Cylinder", "PointCloud", "Mesh",
           "polygon", "disc", "ellipse", "box", "sphere", "cylinder", "point_cloud", "mesh"]
