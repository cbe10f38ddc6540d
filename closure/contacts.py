"""`ContactSet`: where the fingers touch, which way they push, and how.

Contact i has a point p_i, a unit normal n_i pointing INTO the object (the
direction in which the finger pushes), a friction coefficient μ_i, a torsion
coefficient γ_i (soft fingers, a length: |τ_n| ≤ γ c) and a model:

- ``frictionless``: f = c n, c ≥ 0;
- ``hard``: point contact with Coulomb friction, f = c n + t, t ⊥ n, ‖t‖ ≤ μ c;
- ``soft`` (3D only): hard contact plus a moment τ_n about n, ‖(t/μ, τ_n/γ)‖ ≤ c.
"""

from __future__ import annotations

import numpy as np

FRICTIONLESS, HARD, SOFT = 0, 1, 2
MODEL_NAMES = ("frictionless", "hard", "soft")
_MODEL_CODES = {name: code for code, name in enumerate(MODEL_NAMES)}


def _float_array(value, name):
    try:
        return np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a (k, 2) or (k, 3) array of numbers") from None


def _per_contact(value, k, name):
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or an array of {k} numbers") from None
    if arr.ndim == 0:
        arr = np.full(k, float(arr))
    if arr.shape != (k,):
        raise ValueError(f"{name} must be a scalar or an array of length {k}, got shape {arr.shape}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    if (arr < 0).any():
        raise ValueError(f"{name} must be >= 0, got min {arr.min()}")
    return arr


def _models(model, friction, torsion, k, dim):
    if isinstance(model, str):
        if model == "auto":
            codes = np.where(friction > 0, HARD, FRICTIONLESS).astype(np.int8)
            if (torsion > 0).any():
                raise ValueError("torsion needs model='soft' (model='auto' never makes soft contacts)")
            return codes
        if model not in _MODEL_CODES:
            raise ValueError(f"model must be 'frictionless', 'hard', 'soft' or 'auto', got {model!r}")
        codes = np.full(k, _MODEL_CODES[model], dtype=np.int8)
    else:
        names = np.asarray(model)
        if names.shape != (k,):
            raise ValueError(f"model must be a string or an array of {k} model names, got shape {names.shape}")
        try:
            codes = np.array([_MODEL_CODES[str(s)] for s in names], dtype=np.int8)
        except KeyError as exc:
            raise ValueError(f"model entries must be 'frictionless', 'hard' or 'soft', got {exc}") from None
    if dim == 2 and (codes == SOFT).any():
        raise ValueError("model 'soft' needs 3D contacts: a planar contact has no torsion about its normal")
    return codes


class ContactSet:
    """Contacts on one rigid object, in the plane (d = 2) or in space (d = 3).

    Parameters
    ----------
    points : (k, d) array
        Contact points p_i.
    normals : (k, d) array
        Normals pointing into the object; normalised here.
    friction : float or (k,) array
        Coulomb coefficients μ_i ≥ 0.
    model : str or (k,) array of str
        "frictionless", "hard", "soft" or "auto" (frictionless where μ = 0,
        hard otherwise). A hard contact with μ = 0 behaves as frictionless.
    torsion : float or (k,) array
        Torsional friction γ_i ≥ 0 of soft contacts (a length).
    """

    __slots__ = ("points", "normals", "friction", "torsion", "model")

    def __init__(self, points, normals, friction=0.0, model="auto", torsion=0.0):
        points = _float_array(points, "points")
        normals = _float_array(normals, "normals")
        if points.ndim == 1 and points.size in (2, 3):
            points = points[None, :]
        if normals.ndim == 1 and normals.size in (2, 3):
            normals = normals[None, :]
        if points.ndim != 2 or points.shape[1] not in (2, 3):
            raise ValueError(f"points must be a (k, 2) or (k, 3) array, got shape {points.shape}")
        if normals.shape != points.shape:
            raise ValueError(f"normals must have the shape of points {points.shape}, got {normals.shape}")
        if not np.isfinite(points).all():
            raise ValueError("points must be finite (no NaN or inf)")
        if not np.isfinite(normals).all():
            raise ValueError("normals must be finite (no NaN or inf)")
        lengths = np.linalg.norm(normals, axis=1)
        if (lengths <= 1e-12).any():
            raise ValueError(f"normals must be nonzero; normal {int(np.argmin(lengths))} has zero length")
        k, dim = points.shape
        friction = _per_contact(friction, k, "friction")
        torsion = _per_contact(torsion, k, "torsion")
        self.points = points
        self.normals = normals / lengths[:, None]
        self.friction = friction
        self.torsion = torsion
        self.model = _models(model, friction, torsion, k, dim)
        for arr in (self.points, self.normals, self.friction, self.torsion, self.model):
            arr.flags.writeable = False

    @classmethod
    def _from_arrays(cls, points, normals, friction, torsion, model):
        self = cls.__new__(cls)
        self.points, self.normals, self.friction = points, normals, friction
        self.torsion, self.model = torsion, model
        for arr in (points, normals, friction, torsion, model):
            arr.flags.writeable = False
        return self

    @property
    def dim(self):
        """2 in the plane, 3 in space."""
        return self.points.shape[1]

    @property
    def wrench_dim(self):
        """d_w: 3 in the plane (fx, fy, τz), 6 in space."""
        return 3 if self.dim == 2 else 6

    @property
    def models(self):
        """The model name of each contact."""
        return np.array([MODEL_NAMES[c] for c in self.model])

    def __len__(self):
        return self.points.shape[0]

    def __getitem__(self, index):
        if isinstance(index, (int, np.integer)):
            index = [index]
        idx = np.arange(len(self))[index]
        return ContactSet._from_arrays(self.points[idx], self.normals[idx], self.friction[idx],
                                       self.torsion[idx], self.model[idx])

    def __add__(self, other):
        if not isinstance(other, ContactSet):
            return NotImplemented
        return concatenate([self, other])

    def frictionless(self):
        """The same points and normals with every contact frictionless."""
        k = len(self)
        return ContactSet._from_arrays(self.points, self.normals, np.zeros(k), np.zeros(k),
                                       np.zeros(k, dtype=np.int8))

    def with_friction(self, friction, model="auto", torsion=0.0):
        """The same points and normals with other friction (and model)."""
        return ContactSet(self.points, self.normals, friction, model, torsion)

    def transformed(self, rotation, translation=None):
        """The contacts moved rigidly: p ↦ R p + t, n ↦ R n."""
        R = np.asarray(rotation, dtype=float)
        if R.shape != (self.dim, self.dim):
            raise ValueError(f"rotation must be a ({self.dim}, {self.dim}) matrix, got {R.shape}")
        t = np.zeros(self.dim) if translation is None else np.asarray(translation, dtype=float)
        return ContactSet._from_arrays(self.points @ R.T + t, self.normals @ R.T, self.friction,
                                       self.torsion, self.model)

    def tangent_frame(self):
        """Unit tangents: (k, 2) t = n rotated by +90° in the plane; (k, 2, 3) (u, v) in space.

        In space u is n × a, normalised, with a the coordinate axis least
        aligned with n, and v = n × u, so (u, v, n) is right-handed.
        """
        n = self.normals
        if self.dim == 2:
            return np.stack([-n[:, 1], n[:, 0]], axis=1)
        axis = np.zeros_like(n)
        axis[np.arange(len(n)), np.argmin(np.abs(n), axis=1)] = 1.0
        u = np.cross(n, axis)
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        v = np.cross(n, u)
        return np.stack([u, v], axis=1)

    def __repr__(self):
        kinds = ", ".join(f"{(self.model == c).sum()} {MODEL_NAMES[c]}" for c in range(3)
                          if (self.model == c).any())
        return f"ContactSet({len(self)} contacts in {self.dim}D: {kinds or 'none'})"


def concatenate(sets):
    """One ContactSet holding the contacts of several, in order."""
    sets = list(sets)
    if not sets or not all(isinstance(s, ContactSet) for s in sets):
        raise ValueError("sets must be a non-empty sequence of ContactSet")
    dims = {s.dim for s in sets}
    if len(dims) != 1:
        raise ValueError(f"sets must all be planar or all spatial, got dimensions {sorted(dims)}")
    return ContactSet._from_arrays(
        *(np.concatenate([getattr(s, a) for s in sets]) for a in
          ("points", "normals", "friction", "torsion", "model"))
    )
