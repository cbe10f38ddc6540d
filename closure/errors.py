"""The errors the closure toolkit raises besides bad input.

Bad input is a `ValueError` (or `TypeError`) naming the argument; a backend
that fails reaches the caller as `solvers.SolverError`. Everything else the
toolkit itself decides to refuse is a `ClosureError`:

- `CertificateError`: no backend gave an answer whose certificate passes the
  numpy check (docs/conventions.md, "Certificates");
- `MetricError`: qhull could not hull a full-dimensional, well-conditioned
  point set, even joggled;
- `SynthesisError`: a synthesis method chose fingers that fail the closure
  re-check.

`ClosureError` derives from `RuntimeError`, so ``except RuntimeError`` also
catches every one of them.
"""

from __future__ import annotations


class ClosureError(RuntimeError):
    """Base class of the toolkit's own errors (not bad input, not a backend's)."""


class CertificateError(ClosureError):
    """No backend produced an answer whose certificate passes the numpy check."""


class MetricError(ClosureError):
    """qhull could not hull a full-dimensional, well-conditioned point set, even joggled."""


class SynthesisError(ClosureError):
    """A synthesis method chose fingers that do not pass the closure re-check."""


__all__ = ["ClosureError", "CertificateError", "MetricError", "SynthesisError"]
