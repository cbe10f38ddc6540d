"""The `Shape` base class and the input checks every shape uses."""

from __future__ import annotations

import numbers
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..contacts import ContactSet
from ..tolerances import MAX_SAMPLES

_DEFAULT_MARGIN = 1e-3


def positive_float(value: Any, name: str) -> float:
    """``float(value)``, checked to be finite and > 0.

    Parameters
    ----------
    value : number
        The value to check.
    name : str
        The argument's name, for the error message.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        Naming `name`, if value is not a number, not finite or <= 0.
    """
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}") from None
    if not np.isfinite(x) or x <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return x


def float_array(value: ArrayLike, name: str, shape_text: str) -> np.ndarray:
    """A new float array holding value; its shape and finiteness are the caller's to check.

    Parameters
    ----------
    value : array_like
        The input.
    name : str
        The argument's name, for the error message.
    shape_text : str
        The expected shape, for the error message, e.g. ``"(k, 2)"``.

    Raises
    ------
    ValueError
        "`name` must be a `shape_text` array of numbers", if value does not
        convert to a float array (ragged, strings, objects).
    """
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a {shape_text} array of numbers") from None
    return arr


def frozen(arr: ArrayLike) -> np.ndarray:
    """A read-only float copy of arr (shapes' arrays are immutable, like the shapes)."""
    arr = np.array(arr, dtype=float)
    arr.flags.writeable = False
    return arr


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

    def sample_boundary(self, n: int | None = None, spacing: float | None = None,
                        friction: ArrayLike = 0.0, model: str | ArrayLike = "auto",
                        torsion: ArrayLike = 0.0, seed: int | np.random.Generator | None = None,
                        where: Iterable[int] | Callable[[np.ndarray], np.ndarray] | None = None,
                        margin: float = _DEFAULT_MARGIN, return_labels: bool = False
                        ) -> ContactSet | tuple[ContactSet, np.ndarray]:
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
            if n > MAX_SAMPLES:
                raise ValueError(f"n must be at most {MAX_SAMPLES} (the memory budget of "
                                 f"closure.tolerances.MAX_SAMPLES), got {n}")
        if spacing is not None:
            spacing = positive_float(spacing, "spacing")
            # a boundary within the ball of radius `size`: about 2π·size/spacing samples in
            # the plane and 4π·size²/spacing² in space (convex shapes; an estimate otherwise)
            ratio = self.size / spacing
            estimate = 2 * np.pi * ratio if self.dim == 2 else 4 * np.pi * ratio ** 2
            if estimate > MAX_SAMPLES:
                raise ValueError(f"spacing {spacing:g} would draw about {estimate:.3g} samples, "
                                 f"more than the {MAX_SAMPLES} of "
                                 "closure.tolerances.MAX_SAMPLES; give a larger spacing")
        try:
            margin = float(margin)
        except (TypeError, ValueError):
            margin = float("nan")
        if not 0.0 < margin < 0.25:
            raise ValueError(f"margin must be a number with 0 < margin < 0.25, got {margin!r}")
        parts, predicate = self._parse_where(where)
        try:
            rng = None if seed is None else np.random.default_rng(seed)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"seed must be None, a non-negative integer or a numpy Generator "
                             f"({exc})") from None
        points, normals, labels = self._sample(n, spacing, parts, rng, margin)
        if predicate is not None:
            mask = np.asarray(predicate(points))
            if mask.shape != (points.shape[0],) or mask.dtype != bool:
                raise ValueError(f"where(points) must return a boolean array of shape "
                                 f"({points.shape[0]},), got {mask.dtype} array of shape "
                                 f"{mask.shape}")
            points, normals, labels = points[mask], normals[mask], labels[mask]
        contacts = ContactSet(points.reshape(-1, self.dim), normals.reshape(-1, self.dim), friction,
                              model, torsion, center=self.centroid, scale=self.size)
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
                             f"({type(self).__name__} has {self.n_parts} parts), "
                             f"got {labels[bad][0]}")
        return np.unique(labels), None

    def _sample(self, n, spacing, parts, rng, margin):
        raise NotImplementedError

    def __repr__(self) -> str:
        c = ", ".join(f"{x:.4g}" for x in self.centroid)
        return f"{type(self).__name__}({self._describe()}, centroid=({c}), size={self.size:.4g})"

    def _describe(self):
        return f"{self.n_parts} parts"
