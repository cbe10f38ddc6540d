"""Even sampling: how n samples are shared among boundary parts and spread in each.

The shapes' deterministic samplers share a count among parts in proportion to
their length or area (`apportion`), number the samples within each part
(`runs`), lay grids on rectangular faces (`grid_cells`), keep clear of part
ends (`inset`), and spread points by low-discrepancy sequences built on
`GOLDEN_ANGLE` (Fibonacci sphere, sunflower) and `PLASTIC` (the R2 sequence).
"""

from __future__ import annotations

import numpy as np

#: The golden angle π(3 − √5) ≈ 2.39996 rad: the angular step of the Fibonacci
#: sphere and of sunflower (Vogel) spirals.
GOLDEN_ANGLE: float = float(np.pi * (3.0 - np.sqrt(5.0)))

#: The plastic number ρ ≈ 1.3247, the real root of x³ = x + 1: the R2 sequence of
#: Roberts is ((½ + j/ρ) mod 1, (½ + j/ρ²) mod 1).
PLASTIC: float = 1.32471795724474602596


def apportion(n: int, weights: np.ndarray) -> np.ndarray:
    """Integer counts summing to n, proportional to weights (largest remainder).

    Parameters
    ----------
    n : int
        The total count, n >= 0.
    weights : (m,) array
        Nonnegative weights with a positive sum.

    Returns
    -------
    (m,) int array
        ⌊q_i⌋ with q_i = n·w_i / Σw, plus one for the n − Σ⌊q_i⌋ parts of
        largest remainder q_i − ⌊q_i⌋ (ties: the first part), so every count
        is within 1 of its quota (Hamilton's method).
    """
    quota = n * weights / weights.sum()
    counts = np.floor(quota).astype(int)
    rest = int(n - counts.sum())
    if rest > 0:
        counts[np.argsort(counts - quota, kind="stable")[:rest]] += 1
    return counts


def runs(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For pieces with the given counts: the piece of each sample and its index within the piece.

    Parameters
    ----------
    counts : (m,) int array
        Samples per piece, each >= 0.

    Returns
    -------
    piece, index : (Σ counts,) int arrays
        Sample s belongs to piece i = piece[s] and is its index[s]-th sample,
        0 <= index[s] < counts[i]; e.g. counts (2, 0, 3) give piece
        (0, 0, 2, 2, 2) and index (0, 1, 0, 1, 2).
    """
    piece = np.repeat(np.arange(len(counts)), counts)
    start = np.cumsum(counts) - counts
    return piece, np.arange(piece.size) - start[piece]


def grid_cells(sides: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Grid sizes of rectangular faces, each with about counts[f] square-ish cells.

    Parameters
    ----------
    sides : (F, 2) array
        Side lengths of each face.
    counts : (F,) int array
        The wanted number of cells on each face.

    Returns
    -------
    (F, 2) int array
        Cells along each side. With cell side h_f = √(area_f / counts_f), the
        shorter side gets c = max(1, round(side / h_f)) cells and the longer
        one max(1, round(counts_f / c)), so each face is within c/2 of its
        count; a face with count 0 gets (0, 0).
    """
    counts = np.asarray(counts)
    short = sides.argmin(axis=1)
    rows = np.arange(len(sides))
    h = np.sqrt(sides.prod(axis=1) / np.maximum(counts, 1))
    cells = np.empty(sides.shape, dtype=int)
    cells[rows, short] = np.maximum(1, np.round(sides[rows, short] / h))
    cells[rows, 1 - short] = np.maximum(1, np.round(counts / cells[rows, short]))
    return np.where(counts[:, None] > 0, cells, 0)


def inset(u: np.ndarray, margin: float) -> np.ndarray:
    """Map u ∈ [0, 1] to margin + (1 − 2·margin)·u, clear of both ends.

    Parameters
    ----------
    u : array
        Relative positions in [0, 1].
    margin : float
        The clearance kept from 0 and from 1, 0 < margin < ½.

    Returns
    -------
    array
        The positions in [margin, 1 − margin], of the shape of u.
    """
    return margin + (1.0 - 2.0 * margin) * u
