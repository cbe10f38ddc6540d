"""Boxes (2D and 3D), spheres and cylinders."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .base import Shape, float_array, frozen, positive_float
from .planar import Polygon
from .sampling import GOLDEN_ANGLE, apportion, grid_cells, inset, runs


def box(sizes: ArrayLike) -> Polygon | Box:
    """A rectangle (2 sizes) or a box (3 sizes), centred at the origin, axis-aligned.

    2 sizes (w, h): a `Polygon` with counter-clockwise vertices (−w/2, −h/2),
    (w/2, −h/2), (w/2, h/2), (−w/2, h/2); edges 0 bottom, 1 right, 2 top, 3 left.
    3 sizes: a `Box`; face 2k is at x_k = −s_k/2 and face 2k + 1 at x_k = +s_k/2
    (0: −x, 1: +x, 2: −y, 3: +y, 4: −z, 5: +z).

    Parameters
    ----------
    sizes : (2,) or (3,) array_like
        The side lengths, finite and > 0.

    Returns
    -------
    Polygon or Box
    """
    s = float_array(sizes, "sizes", "(2,) or (3,)")
    if s.shape not in ((2,), (3,)):
        raise ValueError("sizes must hold 2 (rectangle) or 3 (box) side lengths, "
                         f"got shape {s.shape}")
    if not np.isfinite(s).all() or (s <= 0).any():
        raise ValueError(f"sizes must be finite and > 0, got {s.tolist()}")
    if s.shape == (2,):
        w, h = s / 2
        return Polygon([[-w, -h], [w, -h], [w, h], [-w, h]])
    return Box(s)


class Box(Shape):
    """An axis-aligned box centred at the origin with side lengths s.

    Face 2k lies at x_k = −s_k/2 (inward normal +e_k), face 2k + 1 at
    x_k = +s_k/2 (inward normal −e_k): 0 −x, 1 +x, 2 −y, 3 +y, 4 −z, 5 +z.
    Even samples: n is shared among the faces by area, and each face carries
    a grid of about its share (see `closure.shapes.sampling.grid_cells`);
    spacing h: ⌈side/h⌉ cells along each side.

    Parameters
    ----------
    sizes : (3,) array_like
        The side lengths s, finite and > 0.

    Attributes
    ----------
    sizes : (3,) array
        s; the size (torque scale) is the half-diagonal ‖s‖/2.
    """

    dim = 3
    n_parts = 6

    def __init__(self, sizes: ArrayLike) -> None:
        s = float_array(sizes, "sizes", "(3,)")
        if s.shape != (3,) or not np.isfinite(s).all() or (s <= 0).any():
            raise ValueError("sizes must be 3 finite side lengths > 0, "
                             f"got {np.asarray(sizes).tolist()}")
        self.sizes = frozen(s)
        self.centroid = frozen(np.zeros(3))
        self.size = float(np.linalg.norm(s) / 2)
        axes = np.arange(6) // 2
        self._along = np.array([[a for a in range(3) if a != k] for k in axes])
        self._areas = s[self._along[:, 0]] * s[self._along[:, 1]]

    def _sample(self, n, spacing, parts, rng, margin):
        areas = self._areas[parts]
        if rng is None:
            sides = self.sizes[self._along[parts]]
            cells = (np.ceil(sides / spacing).astype(int) if spacing is not None
                     else grid_cells(sides, apportion(n, areas)))
            counts = cells.prod(axis=1)
            piece, j = runs(counts)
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
        points[rows[:, None], along] = self.sizes[along] * (inset(uv, margin) - 0.5)
        normals = np.zeros((k, 3))
        normals[rows, axis] = -sign
        return points, normals, face

    def _describe(self):
        return "sizes=(" + ", ".join(f"{x:.4g}" for x in self.sizes) + ")"


class Sphere(Shape):
    """The sphere of radius r centred at the origin; one part (0).

    Even samples: the Fibonacci sphere z_j = 1 − (2j + 1)/n, φ_j = j·π(3 − √5).
    Random samples: normalised standard normal vectors (uniform on the sphere).

    Parameters
    ----------
    radius : float
        r > 0.

    Attributes
    ----------
    radius : float
        r.
    """

    dim = 3
    n_parts = 1

    def __init__(self, radius: float) -> None:
        self.radius = positive_float(radius, "radius")
        self.centroid = frozen(np.zeros(3))
        self.size = self.radius

    def _sample(self, n, spacing, parts, rng, margin):
        m = n if n is not None else int(np.ceil(4 * np.pi * self.radius ** 2 / spacing ** 2))
        if rng is None:
            j = np.arange(m)
            z = 1.0 - (2 * j + 1) / m
            r = np.sqrt(1.0 - z * z)
            d = np.stack([r * np.cos(j * GOLDEN_ANGLE), r * np.sin(j * GOLDEN_ANGLE), z], axis=1)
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
    excluded. Even samples: a θ–z grid on the side, a sunflower on each cap
    (radius r(1 − margin)√((j + ½)/n_cap), angle j·π(3 − √5)).

    Parameters
    ----------
    radius, height : float
        r > 0 and h > 0.

    Attributes
    ----------
    radius, height : float
        r and h; the size (torque scale) is √(r² + (h/2)²).
    """

    dim = 3
    n_parts = 3

    def __init__(self, radius: float, height: float) -> None:
        self.radius = positive_float(radius, "radius")
        self.height = positive_float(height, "height")
        self.centroid = frozen(np.zeros(3))
        self.size = float(np.hypot(self.radius, self.height / 2))
        r, h = self.radius, self.height
        self._areas = np.array([2 * np.pi * r * h, np.pi * r * r, np.pi * r * r])

    def _sample(self, n, spacing, parts, rng, margin):
        r, H = self.radius, self.height
        areas = self._areas[parts]
        if rng is None:
            if n is not None:
                counts = np.zeros(3, dtype=int)
                counts[parts] = apportion(n, areas)
                grid = grid_cells(np.array([[2 * np.pi * r, H]]), counts[:1])[0]
                caps = counts[1:]
            else:
                grid = ((int(np.ceil(2 * np.pi * r / spacing)), int(np.ceil(H / spacing)))
                        if 0 in parts else (0, 0))
                caps = np.array([np.ceil(self._areas[c] / spacing ** 2) if c in parts else 0
                                 for c in (1, 2)], dtype=int)
            j = np.arange(grid[0] * grid[1])
            th = 2 * np.pi * (j % grid[0]) / max(grid[0], 1)
            zu = (j // max(grid[0], 1) + 0.5) / max(grid[1], 1)
            cap_label = np.repeat([1, 2], caps)
            _, jj = runs(caps)
            rad = r * (1 - margin) * np.sqrt((jj + 0.5) / caps[cap_label - 1].clip(1))
            ang = jj * GOLDEN_ANGLE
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
        side_points = np.stack([r * c, r * s, H * (inset(zu, margin) - 0.5)], axis=1)
        side_normals = np.stack([-c, -s, np.zeros_like(c)], axis=1)
        zsign = np.where(cap_label == 1, -1.0, 1.0)
        zero = np.zeros_like(rad)
        cap_points = np.stack([rad * np.cos(ang), rad * np.sin(ang), zsign * H / 2], axis=1)
        cap_normals = np.stack([zero, zero, -zsign], axis=1)
        return (np.concatenate([side_points, cap_points]),
                np.concatenate([side_normals, cap_normals]),
                np.concatenate([np.zeros(len(th), dtype=int), cap_label]))

    def _describe(self):
        return f"radius={self.radius:.4g}, height={self.height:.4g}"


def sphere(radius: float) -> Sphere:
    """The sphere of the given radius (> 0) centred at the origin; one part (0)."""
    return Sphere(radius)


def cylinder(radius: float, height: float) -> Cylinder:
    """The solid cylinder of the given radius and height (> 0), axis z, centred at the origin.

    Parts: 0 the side, 1 the bottom cap (z = −h/2), 2 the top cap (z = +h/2).
    """
    return Cylinder(radius, height)
