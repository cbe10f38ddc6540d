"""Pieces every program builder shares: the cones of a basis, dense CSC patterns."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from solvers import SOC, NonNeg

from ..cones import ConeBasis


def cone_list(basis: ConeBasis) -> list[NonNeg | SOC]:
    """The cones of a basis's weights: NonNeg for the generators, then one SOC per block.

    K of docs/conventions.md, "Friction cones", in the order of the columns.
    """
    cones = [NonNeg(basis.n_nonneg)] if basis.n_nonneg else []
    cones.extend(SOC(size) for size in basis.soc_sizes)
    return cones


@lru_cache(maxsize=64)
def dense_pattern(rows: int, cols: int) -> tuple[np.ndarray, np.ndarray]:
    """CSC ``indices`` and ``indptr`` of a full rows × cols matrix (read-only arrays).

    Cached, so the programs built on one dense pattern share it.
    """
    indices = np.tile(np.arange(rows, dtype=np.int32), cols)
    indptr = np.arange(0, rows * cols + 1, rows, dtype=np.int32)
    indices.flags.writeable = indptr.flags.writeable = False
    return indices, indptr


__all__ = ["cone_list", "dense_pattern"]
