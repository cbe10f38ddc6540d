"""The grasp map: wrenches of contact forces about a reference point.

The wrench of a force f at p is (f, (p − c) × f / ρ), with reference point c
and torque scale ρ > 0; a pure moment τ (about the normal of a soft contact)
contributes (0, τ n / ρ). Defaults (docs/conventions.md, "Wrenches"): the
contacts' own `center` and `scale` (a shape's centroid and size, set by
`sample_boundary`), else
c = the mean of the contact points and ρ = the largest ‖p_i − c‖ (1 when
all contacts sit at c). Closure does not depend on c or ρ;
metrics do, so results carry the c and ρ used.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from . import kernels
from .cones import ConeBasis, check_cone, cone_basis
from .contacts import FRICTIONLESS, SOFT, ContactSet, check_reference, cross3, row_norms
from .grasp_arrays import GraspArrays
from .tolerances import MAX_LEVER, MIN_SCALE


class WrenchMatrix(NamedTuple):
    """A matrix of wrench columns with the conventions that made it.

    Attributes
    ----------
    matrix : (d_w, N) array
        The wrench columns (f, (p − c) × f / ρ).
    contact : (N,) int array
        The contact each column belongs to.
    center : (d,) array
        Torque reference point c.
    scale : float
        Torque scale ρ.
    """

    matrix: np.ndarray
    contact: np.ndarray
    center: np.ndarray
    scale: float


def reference(contacts: ContactSet, center: ArrayLike | None = None,
              scale: float | None = None) -> tuple[np.ndarray, float]:
    """The torque reference point c and scale ρ of a grasp.

    Given values first (validated by `check_reference`), then the contacts'
    own, else the mean of the points and their largest distance from c (1
    when every contact sits at c); docs/conventions.md, "Wrenches".
    """
    d = contacts.dim
    k = len(contacts)
    center, scale = check_reference(center, scale, d)
    if center is None:
        center = contacts.center
    if scale is None:
        scale = contacts.scale
    points = contacts.points
    if center is None:
        c = points.sum(axis=0) / k if k else np.zeros(d)
    else:
        c = center
    if scale is None:
        r = _largest_norm(points - c) if k else 0.0
        rho = r if r > MIN_SCALE else 1.0
    else:
        rho = scale
        extent = float(np.abs(points - c).max()) if k else 0.0
        if extent > 0.0 and not extent / MAX_LEVER <= rho <= extent * MAX_LEVER:
            raise ValueError(f"scale must lie within a factor {MAX_LEVER:g} of the contacts' "
                             f"distance from the reference point ({extent:.3g}): beyond it the "
                             f"torque rows (p − c) × f / ρ swamp or vanish beside the force "
                             f"rows and the rank test cannot tell; got {rho:g}")
    return c, rho


def _largest_norm(r: np.ndarray) -> float:
    """max ‖rᵢ‖ over the rows: the plain sum of squares, or `row_norms` where it would
    overflow or underflow (points in units far from 1)."""
    squares = float(np.einsum("ij,ij->i", r, r).max())
    if 1e-280 < squares < 1e280:
        return math.sqrt(squares)
    return float(row_norms(r).max())


def grasp_arrays(contacts: ContactSet, cone: str | int = "exact",
                 center: ArrayLike | None = None, scale: float | None = None) -> GraspArrays:
    """The reference (c, ρ), cone basis and wrench matrix W of a grasp.

    The one place the computing path is chosen: all-hard spatial grasps go
    through the compiled `closure.kernels` when it is enabled (which also
    gives the Gram eigenvalues of the rank screen), every other grasp
    through numpy (`reference`, `cone_basis`, `basis_wrenches`). ``cone``
    is "exact" or an int m ≥ 3, already checked by `check_cone`.
    """
    if contacts.all_hard and kernels.enabled():
        given = (None, None)
        if (center is not None or scale is not None or contacts.center is not None
                or contacts.scale is not None):
            given = reference(contacts, center, scale)
        out = kernels.hard_grasp_of(contacts, cone, *given)
        if out is not None:
            return out
    c, rho = reference(contacts, center, scale)
    basis = cone_basis(contacts, cone)
    return GraspArrays(c, rho, basis, basis_wrenches(contacts, basis, c, rho))


def wrenches(points: np.ndarray, forces: np.ndarray, center: np.ndarray, scale: float,
             moments: np.ndarray | None = None, axes: np.ndarray | None = None) -> np.ndarray:
    """Columns (f, (p − c) × f / ρ [+ τ·axis / ρ]) for rows of points and forces.

    ``points`` and ``forces`` are (N, d); in space, ``moments`` (N,) are pure
    moments τ about the unit ``axes`` (N, 3) (a soft contact's normal).
    Returns a (d_w, N) array: 3 rows in the plane, 6 in space
    (docs/conventions.md, "Wrenches").
    """
    r = points - center
    if points.shape[1] == 2:
        torque = (r[:, 0] * forces[:, 1] - r[:, 1] * forces[:, 0]) / scale
        return np.vstack([forces.T, torque])
    torque = cross3(r, forces)
    if moments is not None:
        torque = torque + moments[:, None] * axes
    return np.vstack([forces.T, torque.T / scale])


#: entries (row, column) of the 3 × 6 map f ↦ (f, r × f / ρ) that hold ±r_j / ρ
_SKEW_AT = (np.array([1, 2, 0, 2, 0, 1]), np.array([3, 3, 4, 4, 5, 5]))
_SKEW_OF = np.array([2, 1, 2, 0, 1, 0])
_SKEW_SIGN = np.array([-1.0, 1.0, 1.0, -1.0, -1.0, 1.0])
_FORCE_PART = np.eye(3, 6)


def _block_wrenches(points, forces, center, scale, r):
    """`wrenches` of 3D forces when contact i owns the r columns from i·r (no moments)."""
    k = points.shape[0]
    maps = np.empty((k, 3, 6))
    maps[:] = _FORCE_PART
    maps[:, _SKEW_AT[0], _SKEW_AT[1]] = ((points - center) / scale)[:, _SKEW_OF] * _SKEW_SIGN
    return (forces.reshape(k, r, 3) @ maps).reshape(k * r, 6).T


def basis_wrenches(contacts: ContactSet, basis: ConeBasis, center: np.ndarray,
                   scale: float) -> np.ndarray:
    """The (d_w, N) wrench matrix W of a cone basis's columns, about c = ``center``.

    Column j is the wrench of ``basis.forces[j]`` at its owner's point (plus
    its moment about the owner's normal); the matrix of every program.
    """
    owner = basis.owner
    if basis.block and contacts.dim == 3:
        return _block_wrenches(contacts.points, basis.forces, center, scale, basis.block)
    if contacts.dim == 2:
        return wrenches(contacts.points[owner], basis.forces, center, scale)
    return wrenches(contacts.points[owner], basis.forces, center, scale,
                    basis.moments, contacts.normals[owner])


def wrench_matrix(contacts: ContactSet, cone: str | int = "exact",
                  center: ArrayLike | None = None, scale: float | None = None) -> WrenchMatrix:
    """The grasp map (cone="exact") or the matrix of cone-edge wrenches (cone=m).

    For cone="exact" the columns are the wrenches of the unit basis forces of
    each contact: n for a frictionless contact, (n, u, v) for a hard one and
    (n, u, v, moment about n) for a soft one, with (u, v) from
    `ContactSet.tangent_frame` (in the plane: (n, t)). For cone=m they are
    the wrenches of the inscribed edges n + μ (cos θ_j u + sin θ_j v), and of
    (edge, ±γ) for soft contacts; in the plane always the two edges n ± μt.
    docs/conventions.md, "Generators and normalisation".

    Returns
    -------
    WrenchMatrix
        ``matrix`` (d_w, N), ``contact`` (N,) owner of each column, and the
        ``center`` and ``scale`` used.
    """
    if not isinstance(contacts, ContactSet):
        raise ValueError(f"contacts must be a ContactSet, got {type(contacts).__name__}")
    c, rho = reference(contacts, center, scale)
    if check_cone(cone) != "exact":
        basis = cone_basis(contacts, cone)
        return WrenchMatrix(basis_wrenches(contacts, basis, c, rho), basis.owner, c, rho)
    return WrenchMatrix(*_grasp_map(contacts, c, rho), c, rho)


def _grasp_map(contacts, c, rho):
    k, d = len(contacts), contacts.dim
    sizes = np.where(contacts.model_codes == FRICTIONLESS, 1, d + (contacts.model_codes == SOFT))
    start = (np.cumsum(sizes) - sizes).astype(int)
    total = int(sizes.sum())
    forces = np.zeros((total, d))
    moments = np.zeros(total)
    forces[start] = contacts.normals
    frame = contacts.tangent_frame()
    fr = np.flatnonzero(sizes > 1)
    if d == 2:
        forces[start[fr] + 1] = frame[fr]
    else:
        forces[start[fr] + 1] = frame[fr, 0]
        forces[start[fr] + 2] = frame[fr, 1]
        soft = np.flatnonzero(sizes == 4)
        moments[start[soft] + 3] = 1.0
    owner = np.repeat(np.arange(k), sizes)
    if d == 2:
        mat = wrenches(contacts.points[owner], forces, c, rho)
    else:
        mat = wrenches(contacts.points[owner], forces, c, rho, moments, contacts.normals[owner])
    return mat, owner
