"""Errors raised by the solver layer."""

from __future__ import annotations


class SolverError(RuntimeError):
    """A backend crashed, is missing, or cannot solve the program's class.

    Infeasible or unbounded programs never raise: they return a `Solution`
    whose `status` says so. This error wraps the backend's own message;
    `backend` names the backend (None when no single one is concerned).
    """

    def __init__(self, message: str, backend: str | None = None):
        super().__init__(message if backend is None else f"[{backend}] {message}")
        self.backend = backend


class InputError(ValueError):
    """Malformed input found by the solver layer's own checks.

    Raised for program data (`ConicProgram`, `ConicProgram.with_data`, new
    data given to a prepared solver), for options that cannot be translated
    and for arguments that are not programs. It is a ValueError, and the
    registry and prepared solvers pass it on as it is, where every other
    exception raised inside a backend reaches the caller as `SolverError`.
    """


def backend_failure(name: str, where: str, exc: BaseException) -> SolverError:
    """The `SolverError` for an exception `exc` a backend raised in `where`.

    Its message names the backend, the step (``"solve"``, ``"prepare"``
    ...) and the original exception, which the caller chains with
    ``raise backend_failure(...) from exc``.
    """
    err = SolverError(f"backend {name!r} failed in {where}: {type(exc).__name__}: {exc}")
    err.backend = name
    return err
