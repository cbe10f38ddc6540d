"""Tests of closure.shapes.sampling: sharing counts among parts and spreading samples.

Expected values are worked out by hand in the comments.
"""

import numpy as np
import pytest

from closure.shapes.sampling import GOLDEN_ANGLE, PLASTIC, apportion, grid_cells, inset, runs


def test_constants():
    assert GOLDEN_ANGLE == pytest.approx(np.pi * (3 - np.sqrt(5)))  # 2.39996...
    phi = (1 + np.sqrt(5)) / 2
    assert GOLDEN_ANGLE == pytest.approx(2 * np.pi * (1 - 1 / phi))  # 2π(1 − 1/φ)
    assert PLASTIC ** 3 == pytest.approx(PLASTIC + 1)  # the real root of x³ = x + 1


@pytest.mark.parametrize("n, weights, expect", [
    (10, [1, 1, 1], [4, 3, 3]),        # quotas 3⅓ each; the one extra goes to the first tie
    (7, [1, 2, 4], [1, 2, 4]),         # exact quotas
    (5, [0.5, 0.3, 0.2], [3, 1, 1]),   # quotas 2.5, 1.5, 1: remainders ½, ½, 0, the first wins
    (3, [1, 10, 1], [0, 3, 0]),        # quotas ¼, 2½, ¼: floors 0, 2, 0, remainder ½ is largest
    (0, [1, 2], [0, 0]),
])
def test_apportion(n, weights, expect):
    counts = apportion(n, np.array(weights, dtype=float))
    assert counts.tolist() == expect and counts.sum() == n


def test_apportion_stays_within_one_of_the_quota():
    rng = np.random.default_rng(1)
    for _ in range(50):
        w = rng.random(rng.integers(1, 20))
        n = int(rng.integers(0, 500))
        counts = apportion(n, w)
        assert counts.sum() == n and (np.abs(counts - n * w / w.sum()) < 1).all()


def test_runs():
    piece, index = runs(np.array([2, 0, 3]))
    assert piece.tolist() == [0, 0, 2, 2, 2] and index.tolist() == [0, 1, 0, 1, 2]
    piece, index = runs(np.array([0, 0]))
    assert piece.size == 0 and index.size == 0


def test_grid_cells():
    sides = np.array([[1.0, 4.0], [2.0, 3.0], [3.0, 1.0], [5.0, 5.0]])
    counts = np.array([4, 6, 3, 0])
    # h = √(area/count) = 1 for the first three: the short side gets side/h cells (1, 2, 1),
    # the long one count / that (4, 3, 3); a face with count 0 gets none
    assert grid_cells(sides, counts).tolist() == [[1, 4], [2, 3], [3, 1], [0, 0]]
    # a 1 × 100 strip with 10 cells: h = √10 ≈ 3.2, round(1/h) = 0 → at least 1, then 10 along
    assert grid_cells(np.array([[1.0, 100.0]]), np.array([10])).tolist() == [[1, 10]]


def test_inset():
    np.testing.assert_allclose(inset(np.array([0.0, 0.5, 1.0]), 0.1), [0.1, 0.5, 0.9])
    np.testing.assert_allclose(inset(np.array([[0.0, 1.0]]), 0.25), [[0.25, 0.75]])
