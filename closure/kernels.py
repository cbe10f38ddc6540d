"""Compiled per-grasp arithmetic for spatial grasps of hard contacts.

`hard_grasp` computes, in one numba-compiled call, what `reference`,
`ContactSet.tangent_frame`, `cone_basis`, `basis_wrenches` and the Gram
screen of `closure.rank.wrench_rank` compute with numpy for a grasp whose
contacts are all hard with μ > 0 in space:

- c = mean of the points, ρ = max ‖pᵢ − c‖ (1 when every point is c), unless given;
- the frame (u, v, n) of Duff et al. (JCGT 2017), with s = sign(n_z),
  a = −1/(s + n_z): u = e_x + s n_x w, v = s e_y + n_y w, w = (a n_x, a n_y, −1);
- the cone columns (n, μu, μv) (exact) or n + μ(cos θⱼ u + sin θⱼ v),
  θⱼ = 2πj/m (m edges);
- W's columns (f, ((p − c)/ρ) × f) and the extreme eigenvalues of W Wᵀ.

Both paths return a `GraspArrays`; the choice between them is made in one
place, `closure.wrenches.grasp_arrays`. The numpy functions stay the
reference: tests compare the two on random grasps and against the formulas
of docs/conventions.md rebuilt by hand. (The numpy
certificate check of `closure.certificates` runs on every answer, but on
this W: it proves the answer for the W computed, so W itself is guarded by
those tests.) Without numba, with a numba that fails to import, or with
``CLOSURE_JIT`` set to 0 / false / no / off, `enabled()` is False and the
analyses use the numpy path. Compiled code is cached on disk (numba's
``cache=True``), so only the first process on a machine pays the compile.
"""

from __future__ import annotations

import importlib.util
import math
import os
import threading
import warnings

import numpy as np
from numpy.typing import ArrayLike

from .cones import hard_basis_of
from .contacts import ContactSet, check_reference
from .errors import ClosureError
from .grasp_arrays import GraspArrays

#: numba is imported on the first compiled call, not with `closure`
_HAVE_NUMBA = importlib.util.find_spec("numba") is not None
#: values of CLOSURE_JIT that switch the compiled path off
_OFF = ("0", "false", "no", "off")
_ENABLED = _HAVE_NUMBA and os.environ.get("CLOSURE_JIT", "1").strip().lower() not in _OFF
_LOCK = threading.Lock()


def enabled() -> bool:
    """True when the compiled path is available and not switched off.

    `closure.wrenches.grasp_arrays` asks it before taking the compiled path.
    """
    return _ENABLED


def set_enabled(flag: bool) -> bool:
    """Switch the compiled path on or off in this process; returns the previous state.

    Worker processes started afterwards (spawn, forkserver) read
    ``CLOSURE_JIT`` instead.
    """
    global _ENABLED
    previous = _ENABLED
    _ENABLED = bool(flag) and _HAVE_NUMBA
    return previous


def _hard_grasp(points, normals, mu, m, center, scale):
    k = points.shape[0]
    c = np.empty(3)
    if center.shape[0] == 3:
        c[:] = center
    else:
        for j in range(3):
            total = 0.0
            for i in range(k):
                total += points[i, j]
            c[j] = total / k
    r = np.empty((k, 3))
    far = 0.0
    for i in range(k):
        big = 0.0
        for j in range(3):
            r[i, j] = points[i, j] - c[j]
            big = max(big, abs(r[i, j]))
        if big > 0.0:
            d2 = 0.0
            for j in range(3):
                d2 += (r[i, j] / big) ** 2
            far = max(far, big * math.sqrt(d2))
    if scale > 0.0:
        rho = scale
    else:
        rho = far
        if not rho > 0.0:
            rho = 1.0
    per = 3 if m == 0 else m
    n_cols = k * per
    forces = np.empty((n_cols, 3))
    cos_t = np.empty(per)
    sin_t = np.empty(per)
    for j in range(per):
        theta = 2.0 * np.pi * j / per
        cos_t[j] = math.cos(theta)
        sin_t[j] = math.sin(theta)
    u = np.empty(3)
    v = np.empty(3)
    for i in range(k):
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        s = 1.0 if nz >= 0.0 else -1.0
        a = -1.0 / (s + nz)
        wx, wy, wz = nx * a, ny * a, -1.0
        sx = s * nx
        u[0], u[1], u[2] = sx * wx + 1.0, sx * wy, sx * wz
        v[0], v[1], v[2] = ny * wx, ny * wy + s, ny * wz
        base = i * per
        if m == 0:
            forces[base, 0], forces[base, 1], forces[base, 2] = nx, ny, nz
            for j in range(3):
                forces[base + 1, j] = mu[i] * u[j]
                forces[base + 2, j] = mu[i] * v[j]
        else:
            for e in range(per):
                for j in range(3):
                    forces[base + e, j] = normals[i, j] + mu[i] * (cos_t[e] * u[j]
                                                                   + sin_t[e] * v[j])
    W = np.empty((6, n_cols))
    for i in range(k):
        rx, ry, rz = r[i, 0] / rho, r[i, 1] / rho, r[i, 2] / rho
        for e in range(per):
            col = i * per + e
            fx, fy, fz = forces[col, 0], forces[col, 1], forces[col, 2]
            W[0, col], W[1, col], W[2, col] = fx, fy, fz
            W[3, col] = ry * fz - rz * fy
            W[4, col] = rz * fx - rx * fz
            W[5, col] = rx * fy - ry * fx
    gram = W @ W.T
    lam = np.linalg.eigvalsh(gram)
    return c, rho, forces, W, lam[0], lam[5]


_NO_CENTER = np.zeros(0)
_NO_CENTER.flags.writeable = False
_compiled = None


def hard_grasp(points: ArrayLike, normals: ArrayLike, mu: ArrayLike, m: int,
               center: ArrayLike | None = None, scale: float | None = None) -> GraspArrays:
    """Reference, cone basis, wrench matrix and Gram eigenvalues of hard spatial contacts.

    One compiled call computes the formulas of the module docstring
    (docs/conventions.md, "Friction cones" and "Wrenches"), with every
    argument validated here.

    Parameters
    ----------
    points, normals : (k, 3) arrays
        Contact points and unit inward normals (a `ContactSet`'s).
    mu : (k,) array
        Friction coefficients, all > 0.
    m : int
        0 for exact cones, else the number of edges (≥ 3).
    center : (3,) array, optional
        The torque reference point (default: the mean of the points).
    scale : float, optional
        The torque scale ρ > 0 (default: the largest ‖pᵢ − c‖).

    Returns
    -------
    GraspArrays
        ``basis.forces`` are the cone columns, r = 3 (exact: n, μu, μv) or m
        (edges) per contact, contact i's from i·r; ``gram`` the smallest and
        largest eigenvalue of W Wᵀ.

    Raises
    ------
    ValueError
        Bad shapes, non-finite or non-real arrays, a bad m, center or scale.
    ClosureError
        When the compiled path is not available (numba missing or broken).
    """
    k = np.shape(points)[0] if np.ndim(points) == 2 else -1
    if k < 1 or np.shape(points) != (k, 3):
        raise ValueError(f"points must be a (k, 3) array with k >= 1, got shape {np.shape(points)}")
    if np.shape(normals) != (k, 3):
        raise ValueError(f"normals must have shape ({k}, 3), got {np.shape(normals)}")
    if np.shape(mu) != (k,):
        raise ValueError(f"mu must have shape ({k},), got {np.shape(mu)}")
    if (isinstance(m, (bool, np.bool_)) or not isinstance(m, (int, np.integer))
            or not (m == 0 or m >= 3)):
        raise ValueError(f"m must be 0 (exact cones) or an int number of edges >= 3, got {m!r}")
    arrays = [_real(a, name) for a, name in ((points, "points"), (normals, "normals"), (mu, "mu"))]
    if center is not None:
        center = _real(center, "center")
    center, scale = check_reference(center, scale, 3)
    kernel = _compiled or _compile()
    if kernel is None:
        raise ClosureError("the compiled path is not available (numba missing or broken)")
    raw = kernel(*arrays, int(m), _NO_CENTER if center is None else center,
                 0.0 if scale is None else scale)
    return _arrays_of(raw, k, "exact" if m == 0 else int(m))


def _arrays_of(raw, k, cone):
    """The kernel's raw tuple (c, ρ, columns, W, λ_min, λ_max) as `GraspArrays`."""
    c, rho, columns, W, low, high = raw
    return GraspArrays(c, rho, hard_basis_of(columns, k, cone), W, (low, high))


def _real(value, name):
    """A C-contiguous float64 copy (or view) of a finite real array."""
    arr = np.asarray(value)
    if arr.dtype.kind not in "biuf":
        raise ValueError(f"{name} must be an array of real numbers, got dtype {arr.dtype}")
    arr = np.ascontiguousarray(arr, dtype=float)
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return arr


def hard_grasp_of(contacts: ContactSet, cone: str | int, center: np.ndarray | None = None,
                  scale: float | None = None) -> GraspArrays | None:
    """`hard_grasp` of a `ContactSet` with ``contacts.all_hard``, or None without numba.

    ``cone`` is "exact" or an int m ≥ 3, as `closure.cones.check_cone` returns
    it. The contact set's arrays are C-contiguous float64 by construction
    (others are converted) and `center`, `scale` come validated by
    `wrenches.reference`, so nothing is checked here. None, with the
    compiled path switched off, when numba cannot import or compile.
    """
    kernel = _compiled or _compile()
    if kernel is None:
        return None
    m = 0 if cone == "exact" else cone
    arrays = (contacts.points, contacts.normals, contacts.friction)
    center = _NO_CENTER if center is None else center
    scale = 0.0 if scale is None else scale
    try:
        raw = kernel(*arrays, m, center, scale)
    except TypeError:  # arrays of a ContactSet built around the constructor: make them fit
        raw = kernel(*(np.ascontiguousarray(a, dtype=float) for a in arrays), m,
                     np.ascontiguousarray(center, dtype=float), scale)
    return _arrays_of(raw, len(contacts), cone)


def warm() -> bool:
    """Compile (or load from the disk cache) the kernel now, when enabled; True if ready.

    For processes that fork workers: a parent that warmed the kernel hands
    it to every child, which then need not import numba and read the cache.
    """
    return enabled() and (_compiled or _compile()) is not None


def _compile():
    """Compile `_hard_grasp` for one signature (C-contiguous float arrays, read-only or not).

    One explicit signature means one compile whatever the arrays' flags;
    numba's disk cache makes later processes load it instead. Where no
    cache directory is writable, it is compiled without a cache. When numba
    fails to import or to compile, the compiled path is switched off with a
    warning and None returned.
    """
    global _compiled, _ENABLED
    with _LOCK:
        if _compiled is not None or not _HAVE_NUMBA:
            return _compiled
        try:
            import numba
            from numba import types

            matrix = types.Array(types.float64, 2, "C", readonly=True)
            vector = types.Array(types.float64, 1, "C", readonly=True)
            signature = (matrix, matrix, vector, types.int64, vector, types.float64)
            try:
                _compiled = numba.njit(signature, cache=True, nogil=True)(_hard_grasp)
            except RuntimeError:  # numba found no writable cache directory
                _compiled = numba.njit(signature, cache=False, nogil=True)(_hard_grasp)
        except Exception as exc:  # a numba that cannot import (version mismatch) or compile
            _ENABLED = False
            warnings.warn(f"closure.kernels: compiled path off, numpy path used ({exc!r})",
                          RuntimeWarning, stacklevel=3)
            return None
        return _compiled


__all__ = ["enabled", "set_enabled", "warm", "hard_grasp", "hard_grasp_of"]
