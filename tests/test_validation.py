"""Tests of closure.validation: scalar arguments checked with the argument's name."""

import numpy as np
import pytest

from closure.validation import real_number


def test_real_number_accepts_finite_reals_within_the_bound():
    assert real_number(3, "n") == 3.0 and isinstance(real_number(np.float32(2.5), "n"), float)
    assert real_number(0.0, "tol", 0.0) == 0.0
    assert real_number(1e-300, "scale", 0.0, strict=True) == 1e-300


@pytest.mark.parametrize("value", [True, np.bool_(False), "1", b"1", 1j, np.complex128(1), None,
                                   [1.0], np.nan, np.inf, -np.inf])
def test_real_number_refuses_what_is_not_a_finite_real(value):
    with pytest.raises(ValueError, match=r"^width must be a finite number, got "):
        real_number(value, "width")


def test_real_number_bounds_name_the_argument_and_the_bound():
    with pytest.raises(ValueError, match=r"tol must be a finite number >= 0, got -1"):
        real_number(-1, "tol", 0.0)
    with pytest.raises(ValueError, match=r"scale must be a finite number > 0, got 0"):
        real_number(0, "scale", 0.0, strict=True)
