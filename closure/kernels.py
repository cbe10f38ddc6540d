"""Compiled per-grasp arithmetic for spatial grasps of hard contacts.

`hard_grasp` computes, in one numba-compiled call, what `reference`,
`ContactSet.tangent_frame`, `cone_basis`, `basis_wrenches`,
`programs.margin_values` and the Gram screen of `analysis._rank` compute
with numpy for a grasp whose contacts are all hard with μ > 0 in space:

- c = mean of the points, ρ = max ‖pᵢ − c‖ (1 below 1e-12), unless given;
- the frame (u, v, n) of Duff et al. (JCGT 2017), with s = sign(n_z),
  a = −1/(s + n_z): u = e_x + s n_x w, v = s e_y + n_y w, w = (a n_x, a n_y, −1);
- the cone columns (n, μu, μv) (exact) or n + μ(cos θⱼ u + sin θⱼ v),
  θⱼ = 2πj/m (m edges);
- W's columns (f, ((p − c)/ρ) × f), the margin program's nonzeros, and the
  eigenvalues of W Wᵀ.

The numpy functions stay the reference: tests compare the two on random
grasps, and every answer built on these numbers still passes the numpy
certificate check of `closure.certificates`. Without numba (or with the
environment variable ``CLOSURE_JIT=0``) `enabled()` is False and the
analyses use the numpy path. Compiled code is cached on disk (numba's
``cache=True``), so only the first process on a machine pays the compile.
"""

from __future__ import annotations

import importlib.util
import math
import os

import numpy as np

#: numba is imported on the first compiled call, not with `closure`
_HAVE_NUMBA = importlib.util.find_spec("numba") is not None
_ENABLED = _HAVE_NUMBA and os.environ.get("CLOSURE_JIT", "1") != "0"


def enabled():
    """True when the compiled path is available and not switched off."""
    return _ENABLED


def set_enabled(flag):
    """Switch the compiled path on or off (for comparisons); returns the previous state."""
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
        d2 = 0.0
        for j in range(3):
            r[i, j] = points[i, j] - c[j]
            d2 += r[i, j] * r[i, j]
        far = max(far, d2)
    if scale > 0.0:
        rho = scale
    else:
        rho = math.sqrt(far)
        if not rho > 1e-12:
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
    n_normal = k if m == 0 else n_cols
    data = np.empty(n_cols * 8 + n_normal)
    for col in range(n_cols):
        at = col * 8
        for j in range(6):
            data[at + j] = W[j, col]
        data[at + 6] = 1.0 if (m != 0 or col % 3 == 0) else 0.0
        data[at + 7] = -1.0
    data[n_cols * 8:] = 1.0
    gram = W @ W.T
    lam = np.linalg.eigvalsh(gram)
    return c, rho, forces, W, data, lam[0], lam[5]


_NO_CENTER = np.zeros(0)
_NO_CENTER.flags.writeable = False
_compiled = None


def hard_grasp(points, normals, mu, m, center=None, scale=None):
    """Reference, cone columns, wrench matrix, margin nonzeros and Gram eigenvalues.

    Parameters
    ----------
    points, normals : (k, 3) arrays
        Contact points and unit inward normals (a `ContactSet`'s).
    mu : (k,) array
        Friction coefficients, all > 0.
    m : int
        0 for exact cones, else the number of edges (≥ 3).
    center : (3,) array, optional
        A validated reference point (default: the mean of the points).
    scale : float, optional
        A validated scale ρ > 0 (default: the largest ‖pᵢ − c‖).

    Returns
    -------
    c : (3,) array
    rho : float
    forces : (k·r, 3) array
        Cone columns, r = 3 (exact) or m, contact i's from i·r.
    W : (6, k·r) array
    data : array
        The CSC nonzeros of the margin program's A (`programs.margin_values`).
    lam_min, lam_max : float
        Smallest and largest eigenvalue of W Wᵀ.
    """
    kernel = _compiled or _compile()
    center = _NO_CENTER if center is None else center
    scale = 0.0 if scale is None else scale
    k = np.shape(points)[0] if np.ndim(points) == 2 else -1
    if k < 1 or np.shape(points) != (k, 3):
        raise ValueError(f"points must be a (k, 3) array with k >= 1, got shape {np.shape(points)}")
    if np.shape(normals) != (k, 3):
        raise ValueError(f"normals must have shape ({k}, 3), got {np.shape(normals)}")
    if np.shape(mu) != (k,):
        raise ValueError(f"mu must have shape ({k},), got {np.shape(mu)}")
    if not (m == 0 or m >= 3):
        raise ValueError(f"m must be 0 (exact cones) or a number of edges >= 3, got {m!r}")
    if np.shape(center) not in ((0,), (3,)):
        raise ValueError(f"center must be a point of shape (3,), got {np.shape(center)}")
    return _call(kernel, points, normals, mu, m, center, scale)


def hard_grasp_of(contacts, m, center=None, scale=None):
    """`hard_grasp` of a `ContactSet` with ``contacts.all_hard`` (its shapes need no check)."""
    kernel = _compiled or _compile()
    return _call(kernel, contacts.points, contacts.normals, contacts.friction, m,
                 _NO_CENTER if center is None else center, 0.0 if scale is None else scale)


def _call(kernel, points, normals, mu, m, center, scale):
    try:
        return kernel(points, normals, mu, m, center, scale)
    except TypeError:  # not C-contiguous float64 arrays: convert, then the one signature fits
        return kernel(*(np.ascontiguousarray(a, dtype=float) for a in (points, normals, mu)),
                      int(m), np.ascontiguousarray(center, dtype=float), float(scale))


def _compile():
    """Compile `_hard_grasp` for one signature (C-contiguous float arrays, read-only or not).

    One explicit signature means one compile whatever the arrays' flags;
    numba's disk cache makes later processes load it instead. Where no
    cache directory is writable, it is compiled without a cache.
    """
    global _compiled
    import numba
    from numba import types

    matrix = types.Array(types.float64, 2, "C", readonly=True)
    vector = types.Array(types.float64, 1, "C", readonly=True)
    signature = (matrix, matrix, vector, types.int64, vector, types.float64)
    try:
        _compiled = numba.njit(signature, cache=True, nogil=True)(_hard_grasp)
    except RuntimeError:  # numba found no writable cache directory
        _compiled = numba.njit(signature, cache=False, nogil=True)(_hard_grasp)
    return _compiled


__all__ = ["enabled", "set_enabled", "hard_grasp", "hard_grasp_of"]
