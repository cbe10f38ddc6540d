"""Errors raised by the solver layer."""


class SolverError(RuntimeError):
    """A backend crashed, is missing, or cannot solve the program's class.

    Infeasible or unbounded programs never raise: they return a `Solution`
    whose `status` says so. This error wraps the backend's own message.
    """

    def __init__(self, message, backend=None):
        super().__init__(message if backend is None else f"[{backend}] {message}")
        self.backend = backend
