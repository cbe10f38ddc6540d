"""Deprecated: the neutral program moved to `solvers.conic`; import from there."""

import warnings

from .conic import (
    CONE_TYPES,
    SOC,
    Cone,
    ConicProgram,
    NonNeg,
    ProgramClass,
    Zero,
    cone_violation,
    dense_vector,
    same_pattern,
)

warnings.warn("solvers.program is deprecated; import from solvers.conic (or solvers) instead",
              DeprecationWarning, stacklevel=2)

__all__ = ["CONE_TYPES", "SOC", "Cone", "ConicProgram", "NonNeg", "ProgramClass", "Zero",
           "cone_violation", "dense_vector", "same_pattern"]
