"""Accuracy settings: what each backend is asked for, and what a run is validated at.

Following qpbenchmark, a setting asks every backend for one absolute
accuracy ε and validates the answer at that same ε (primal residual, dual
residual and duality gap, recomputed in numpy), with one time limit. The
request goes through `solvers`' common ``tol`` option, which sets each
solver's own absolute and relative tolerance names to ε (the table of
`solvers.options`); a backend without a tolerance or a time-limit setting
runs without it (the report lists which), and the harness's wall-clock
limit stops it.

``default`` asks for nothing: each backend runs as `solvers.solve` runs it
out of the box. It is validated at 1e-6, the tolerance at which the closure
API re-checks its certificates (`closure.analysis.CERT_TOL`), so it answers
"can the API use this backend's answer as it comes?" (qpbenchmark validates
its default setting at 1; for closure decisions that accepts anything).
"""

from __future__ import annotations

from dataclasses import dataclass

from solvers.options import native_options


@dataclass(frozen=True)
class Settings:
    """One accuracy setting.

    Attributes
    ----------
    tol : float or None
        ε asked of the solver (None: the backend's defaults).
    eps : float
        Validation tolerance on the primal and dual residuals and the gap.
    decision_tol : float
        τ of the closure decision (closed ⇔ margin s* > τ).
    time_limit : float
        Seconds; a longer run fails and is charged this time.
    """

    name: str
    tol: float | None
    eps: float
    decision_tol: float
    time_limit: float


SETTINGS = {
    "default": Settings("default", None, 1e-6, 1e-7, 10.0),
    "low": Settings("low", 1e-3, 1e-3, 1e-3, 10.0),
    "mid": Settings("mid", 1e-6, 1e-6, 1e-6, 10.0),
    "high": Settings("high", 1e-9, 1e-9, 1e-9, 10.0),
}


def solver_name(backend, kind):
    """The name `solvers.options` knows the solver behind a backend by."""
    family, _, solver = backend.partition(":")
    if solver:
        return solver.lower()
    if family == "scipy" and kind == "MILP":
        return "scipy_milp"
    return family


def backend_options(backend, kind, settings, time_limit=None):
    """The common options for one backend and setting, and the ones it lacks.

    Returns ``(options, missing)``: options for `solvers.solve`, and the
    names of requested options the solver has no setting for (they are left
    out rather than silently ignored).
    """
    wanted = {"time_limit": float(time_limit or settings.time_limit)}
    if settings.tol is not None:
        wanted["tol"] = settings.tol
    name = solver_name(backend, kind)
    options, missing = {}, []
    for key, value in wanted.items():
        try:
            native_options(name, {key: value})
        except ValueError:
            missing.append(key)
            continue
        options[key] = value
    return options, missing


def native_table(backends, kind="LP"):
    """Rows (backend, common option, the solver's own names) for the report."""
    rows = []
    for backend in backends:
        name = solver_name(backend, kind)
        for key, value in (("tol", 1e-6), ("time_limit", 10.0)):
            try:
                native = native_options(name, {key: value})
            except ValueError:
                rows.append((backend, key, "— (not settable; wall-clock limit only)"
                             if key == "time_limit" else "— (solver defaults)"))
                continue
            rows.append((backend, key, ", ".join(f"`{k}`" for k in native)))
    return rows
