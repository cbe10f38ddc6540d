"""`GraspArrays`: the numbers of one grasp that its programs are built from."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .cones import ConeBasis


class GraspArrays(NamedTuple):
    """A grasp's reference, cone basis and wrench matrix, from either computing path.

    `closure.wrenches.grasp_arrays` returns it, from numpy or from the
    compiled kernel (`closure.kernels`) for all-hard spatial grasps; both
    paths fill the same fields.

    Attributes
    ----------
    center : (d,) array
        Torque reference point c.
    scale : float
        Torque scale ρ.
    basis : ConeBasis
        The cone generators of every contact.
    W : (d_w, N) array
        The wrenches (f, (p − c) × f / ρ) of the basis columns.
    gram : (float, float) or None
        The smallest and largest eigenvalue of W Wᵀ when the path computed
        them (the compiled one does), for the rank screen; None otherwise.
    """

    center: np.ndarray
    scale: float
    basis: ConeBasis
    W: np.ndarray
    gram: tuple[float, float] | None = None


__all__ = ["GraspArrays"]
