"""`ContactSet`: where the fingers touch, which way they push, and how.

Contact i has a point p_i, a unit normal n_i pointing INTO the object (the
direction in which the finger pushes), a friction coefficient μ_i, a torsion
coefficient γ_i (soft fingers, a length: |τ_n| ≤ γ c) and a model:

- ``frictionless``: f = c n, c ≥ 0;
- ``hard``: point contact with Coulomb friction, f = c n + t, t ⊥ n, ‖t‖ ≤ μ c;
- ``soft`` (3D only): hard contact plus a moment τ_n about n, ‖(t/μ, τ_n/γ)‖ ≤ c.

docs/conventions.md, "Contacts".
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from .tolerances import MAX_FRICTION
from .validation import real_array

FRICTIONLESS, HARD, SOFT = 0, 1, 2
MODEL_NAMES = ("frictionless", "hard", "soft")
_MODEL_CODES = {name: code for code, name in enumerate(MODEL_NAMES)}


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross products a × b of two (k, 3) float arrays (np.cross without its overhead)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _float_array(value, name):
    return real_array(value, name, "a (k, 2) or (k, 3) array of numbers")


def row_norms(X: np.ndarray) -> np.ndarray:
    """Euclidean norm of every row of a finite 2-D array, safe from overflow and underflow.

    ‖x‖ = m·‖x/m‖ with m = max|xᵢ|, so rows of 1e-200 or 1e200 get their true
    length (a plain sum of squares would give 0 or inf); 0 for a zero row.
    """
    big = np.abs(X).max(axis=1, initial=0.0)
    safe = np.where(big > 0.0, big, 1.0)
    scaled = X / safe[:, None]
    return big * np.sqrt(np.einsum("ij,ij->i", scaled, scaled))


def check_reference(center: ArrayLike | None, scale: float | None,
                    dim: int) -> tuple[np.ndarray | None, float | None]:
    """The validated torque reference point c and scale ρ, each None when not given.

    ``center`` must be a finite point of shape (dim,) (returned as a read-only
    float array), ``scale`` a finite number > 0 (returned as a float). The one
    check of (c, ρ) for contact sets, wrenches, metrics, chains and the
    compiled kernel; docs/conventions.md, "Wrenches".
    """
    if center is not None:
        c = real_array(center, "center", f"a finite point of shape ({dim},)")
        if c.shape != (dim,) or not np.isfinite(c).all():
            raise ValueError(f"center must be a finite point of shape ({dim},), got {center!r}")
        c.flags.writeable = False
        center = c
    if scale is not None:
        if isinstance(scale, (bool, np.bool_, str, bytes)):
            raise ValueError(f"scale must be a finite number > 0, got {scale!r}")
        try:
            rho = float(scale)
        except (TypeError, ValueError):
            rho = float("nan")
        if not np.isfinite(rho) or rho <= 0:
            raise ValueError(f"scale must be a finite number > 0, got {scale!r}")
        scale = rho
    return center, scale


def _per_contact(value, k, name):
    arr = real_array(value, name, f"a number or an array of {k} numbers")
    if arr.ndim == 0:
        arr = np.full(k, float(arr))
    if arr.shape != (k,):
        raise ValueError(f"{name} must be a scalar or an array of length {k}, "
                         f"got shape {arr.shape}")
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
                raise ValueError("torsion needs model='soft' "
                                 "(model='auto' never makes soft contacts)")
            return codes
        if model not in _MODEL_CODES:
            raise ValueError("model must be 'frictionless', 'hard', 'soft' or 'auto', "
                             f"got {model!r}")
        codes = np.full(k, _MODEL_CODES[model], dtype=np.int8)
    else:
        names = np.asarray(model)
        if names.shape != (k,):
            raise ValueError(f"model must be a string or an array of {k} model names, "
                             f"got shape {names.shape}")
        try:
            codes = np.array([_MODEL_CODES[str(s)] for s in names], dtype=np.int8)
        except KeyError as exc:
            raise ValueError("model entries must be 'frictionless', 'hard' or 'soft', "
                             f"got {exc}") from None
    if dim == 2 and (codes == SOFT).any():
        raise ValueError("model 'soft' needs 3D contacts: a planar contact has no torsion "
                         "about its normal")
    plain = np.flatnonzero((codes != SOFT) & (torsion > 0))
    if plain.size:
        raise ValueError(f"torsion must be 0 for hard and frictionless contacts (only soft "
                         f"ones carry a torsional moment); contact {int(plain[0])} has "
                         f"torsion {float(torsion[plain[0]]):g}")
    return codes


def _all_hard(model, friction, dim):
    """True for spatial contacts that are all hard with μ > 0 (the commonest grasp)."""
    k = model.shape[0]
    return bool(dim == 3 and k and model.tobytes() == _HARD_BYTES * k and friction.min() > 0)


_HARD_BYTES = np.int8(HARD).tobytes()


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
    center, scale : optional
        The object's torque reference point and scale, used by default by
        every wrench computation on these contacts (shapes set their centroid
        and size here); None: the mean of the points and their largest
        distance from it (docs/conventions.md, "Wrenches").

    Attributes
    ----------
    points, normals : (k, d) arrays
        The points and the unit inward normals (read-only).
    friction, torsion : (k,) arrays
        μ_i and γ_i (read-only).
    model_codes : (k,) int8 array
        `FRICTIONLESS`, `HARD` or `SOFT` per contact (read-only; names: `models`).
    center : (d,) array or None, scale : float or None
        The reference given on construction (None: computed per question).
    all_hard : bool
        Spatial contacts, every one hard with μ > 0 (set on construction;
        the analyses take the compiled path of `closure.kernels` for it).

    Notes
    -----
    docs/conventions.md, "Contacts". The arrays are read-only; indexing
    (``contacts[idx]``), `frictionless`, `with_friction`, `transformed` and
    ``+`` return new sets.
    """

    __slots__ = ("points", "normals", "friction", "torsion", "model_codes", "center", "scale",
                 "all_hard")

    def __init__(self, points: ArrayLike, normals: ArrayLike, friction: ArrayLike = 0.0,
                 model: str | ArrayLike = "auto", torsion: ArrayLike = 0.0,
                 center: ArrayLike | None = None, scale: float | None = None) -> None:
        points = _float_array(points, "points")
        normals = _float_array(normals, "normals")
        if points.ndim == 1 and points.size in (2, 3):
            points = points[None, :]
        if normals.ndim == 1 and normals.size in (2, 3):
            normals = normals[None, :]
        if points.ndim != 2 or points.shape[1] not in (2, 3):
            raise ValueError(f"points must be a (k, 2) or (k, 3) array, got shape {points.shape}")
        if normals.shape != points.shape:
            raise ValueError(f"normals must have the shape of points {points.shape}, "
                             f"got {normals.shape}")
        if not np.isfinite(points).all():
            raise ValueError("points must be finite (no NaN or inf)")
        if not np.isfinite(normals).all():
            raise ValueError("normals must be finite (no NaN or inf)")
        lengths = row_norms(normals)
        if not lengths.all():
            raise ValueError(f"normals must be nonzero; normal {int(np.argmin(lengths))} "
                             "has zero length")
        k, dim = points.shape
        friction = _per_contact(friction, k, "friction")
        if (friction > MAX_FRICTION).any():
            raise ValueError(f"friction must be at most {MAX_FRICTION:g} (beyond it a cone's "
                             f"edges are numerically its tangent alone), got "
                             f"{float(friction.max()):g}")
        torsion = _per_contact(torsion, k, "torsion")
        self.points = points
        self.normals = normals / lengths[:, None]
        self.friction = friction
        self.torsion = torsion
        self.model_codes = _models(model, friction, torsion, k, dim)
        for arr in (self.points, self.normals, self.friction, self.torsion, self.model_codes):
            arr.flags.writeable = False
        self.center, self.scale = check_reference(center, scale, dim)
        self.all_hard = _all_hard(self.model_codes, friction, dim)

    @classmethod
    def _from_arrays(cls, points, normals, friction, torsion, model, center=None, scale=None):
        self = cls.__new__(cls)
        self.points, self.normals, self.friction = points, normals, friction
        self.torsion, self.model_codes = torsion, model
        self.center, self.scale = center, scale
        for arr in (points, normals, friction, torsion, model):
            arr.flags.writeable = False
        self.all_hard = _all_hard(model, friction, points.shape[1])
        return self

    def __reduce__(self):
        return (_rebuild, (self.points, self.normals, self.friction, self.torsion, self.model_codes,
                           self.center, self.scale))

    @property
    def dim(self) -> int:
        """d: 2 in the plane, 3 in space."""
        return self.points.shape[1]

    @property
    def wrench_dim(self) -> int:
        """d_w: 3 in the plane (fx, fy, τz), 6 in space (docs/conventions.md, "Wrench space")."""
        return 3 if self.dim == 2 else 6

    @property
    def models(self) -> np.ndarray:
        """The model name of each contact ("frictionless", "hard" or "soft")."""
        return np.array([MODEL_NAMES[c] for c in self.model_codes])

    @property
    def model(self) -> np.ndarray:
        """Deprecated alias of `model_codes` (int8 codes; names: `models`)."""
        warnings.warn("ContactSet.model is deprecated: use model_codes (int8 codes "
                      "FRICTIONLESS, HARD, SOFT) or models (names)", DeprecationWarning,
                      stacklevel=2)
        return self.model_codes

    @model.setter
    def model(self, codes: np.ndarray) -> None:
        """Deprecated: assigns `model_codes`."""
        warnings.warn("ContactSet.model is deprecated: use model_codes", DeprecationWarning,
                      stacklevel=2)
        self.model_codes = codes

    def __len__(self) -> int:
        return self.points.shape[0]

    def __getitem__(self, index: int | slice | ArrayLike) -> ContactSet:
        if isinstance(index, (int, np.integer)) and not isinstance(index, (bool, np.bool_)):
            index = [index]
        elif isinstance(index, (str, bytes, float, complex, bool, np.bool_, np.floating)):
            raise ValueError(f"index must be an int, a slice, an array of ints or a boolean "
                             f"mask of length {len(self)}, got {index!r}")
        try:
            idx = np.arange(len(self))[index]
        except IndexError as exc:   # out of range: IndexError, as for any sequence
            raise IndexError(f"index out of range for {len(self)} contacts ({exc})") from None
        except (TypeError, ValueError) as exc:
            raise ValueError(f"index must be an int, a slice, an array of ints or a boolean "
                             f"mask of length {len(self)} ({exc})") from None
        return ContactSet._from_arrays(self.points[idx], self.normals[idx], self.friction[idx],
                                       self.torsion[idx], self.model_codes[idx], self.center,
                                       self.scale)

    def __add__(self, other: object) -> ContactSet:
        if not isinstance(other, ContactSet):
            return NotImplemented
        return concatenate([self, other])

    def frictionless(self) -> ContactSet:
        """The same points and normals with every contact frictionless.

        The contacts of first-order form closure (`closure.form_closure`);
        center and scale are kept.
        """
        k = len(self)
        return ContactSet._from_arrays(self.points, self.normals, np.zeros(k), np.zeros(k),
                                       np.zeros(k, dtype=np.int8), self.center, self.scale)

    def with_friction(self, friction: ArrayLike, model: str | ArrayLike = "auto",
                      torsion: ArrayLike = 0.0) -> ContactSet:
        """The same points and normals with other friction (and model), validated anew.

        Arguments as for `ContactSet`; center and scale are kept.
        """
        return ContactSet(self.points, self.normals, friction, model, torsion, self.center,
                          self.scale)

    def transformed(self, rotation: ArrayLike, translation: ArrayLike | None = None
                    ) -> ContactSet:
        """The contacts moved rigidly: p ↦ R p + t, n ↦ R n (and c ↦ R c + t).

        ``rotation`` R is a (d, d) orthogonal matrix (checked to 1e-9, so the
        normals stay unit); ``translation`` t defaults to 0. The scale is
        kept. Exact cones, frictionless contacts and planar grasps give the
        same answers after the move; polyhedral cones in 3D
        may give slightly different values (docs/conventions.md, "Friction
        cones").
        """
        d = self.dim
        R = real_array(rotation, "rotation", f"a ({d}, {d}) rotation matrix")
        if R.shape != (d, d) or not np.isfinite(R).all():
            raise ValueError(f"rotation must be a finite ({d}, {d}) matrix, got shape {R.shape}")
        if np.abs(R.T @ R - np.eye(d)).max() > 1e-9:
            raise ValueError("rotation must be orthogonal (RᵀR = I to 1e-9): a rigid motion "
                             "keeps the normals unit and the cones undistorted")
        t = np.zeros(d) if translation is None else real_array(translation, "translation",
                                                           f"a point of shape ({d},)")
        if t.shape != (d,) or not np.isfinite(t).all():
            raise ValueError(f"translation must be a finite point of shape ({d},), "
                             f"got shape {t.shape}")
        center = None if self.center is None else R @ self.center + t
        return ContactSet._from_arrays(self.points @ R.T + t, self.normals @ R.T, self.friction,
                                       self.torsion, self.model_codes, center, self.scale)

    def tangent_frame(self) -> np.ndarray:
        """Unit tangents: (k, 2) t = n rotated by +90° in the plane; (k, 2, 3) (u, v) in space.

        In space (u, v, n) is a right-handed orthonormal frame built by the
        branch-free construction of Duff et al., "Building an Orthonormal
        Basis, Revisited" (JCGT 2017): with s = sign(n_z), a = −1/(s + n_z),
        b = n_x n_y a: u = (1 + s n_x² a, s b, −s n_x), v = (b, s + n_y² a, −n_y).
        The frame depends only on n (docs/conventions.md, "Friction cones").
        """
        n = self.normals
        if self.dim == 2:
            return np.stack([-n[:, 1], n[:, 0]], axis=1)
        s = np.where(n[:, 2] >= 0.0, 1.0, -1.0)
        w = n * (-1.0 / (s + n[:, 2]))[:, None]
        w[:, 2] = -1.0
        # with w = (a n_x, a n_y, −1): u = e_x + s n_x w, v = s e_y + n_y w
        frame = np.empty((n.shape[0], 2, 3))
        frame[:, 0] = (s * n[:, 0])[:, None] * w
        frame[:, 0, 0] += 1.0
        frame[:, 1] = n[:, 1, None] * w
        frame[:, 1, 1] += s
        return frame

    def __repr__(self) -> str:
        kinds = ", ".join(f"{(self.model_codes == c).sum()} {MODEL_NAMES[c]}" for c in range(3)
                          if (self.model_codes == c).any())
        return f"ContactSet({len(self)} contacts in {self.dim}D: {kinds or 'none'})"


def _rebuild(points, normals, friction, torsion, model, center, scale):
    """Unpickle a ContactSet with its arrays read-only again."""
    if center is not None:
        center = np.array(center)
        center.flags.writeable = False
    return ContactSet._from_arrays(np.array(points), np.array(normals), np.array(friction),
                                   np.array(torsion), np.array(model), center, scale)


def concatenate(sets: Iterable[ContactSet]) -> ContactSet:
    """One ContactSet holding the contacts of several, in order.

    The sets must all be planar or all spatial. The result keeps the center
    and scale that all of them share, else has none (computed per question).
    """
    sets = list(sets)
    if not sets or not all(isinstance(s, ContactSet) for s in sets):
        raise ValueError("sets must be a non-empty sequence of ContactSet")
    dims = {s.dim for s in sets}
    if len(dims) != 1:
        raise ValueError(f"sets must all be planar or all spatial, got dimensions {sorted(dims)}")
    first = sets[0]
    same = all(s.scale == first.scale and (s.center is first.center or (
        s.center is not None and first.center is not None
        and np.array_equal(s.center, first.center)))
        for s in sets)
    return ContactSet._from_arrays(
        *(np.concatenate([getattr(s, a) for s in sets]) for a in
          ("points", "normals", "friction", "torsion", "model_codes")),
        first.center if same else None, first.scale if same else None,
    )
