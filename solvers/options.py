"""Common option names mapped onto each solver's own settings.

The common names are ``tol`` (feasibility and optimality tolerance),
``time_limit`` (seconds), ``max_iter`` and ``verbose``. Every other keyword
goes to the solver untouched. The same table serves a solver whether it is
called directly, through qpsolvers or through cvxpy, since those pass
options through to the solver.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from .errors import InputError

COMMON = ("tol", "time_limit", "max_iter", "verbose")

_TOL = {
    "clarabel": ("tol_gap_abs", "tol_gap_rel", "tol_feas", "tol_ktratio"),
    "highs": ("primal_feasibility_tolerance", "dual_feasibility_tolerance",
              "ipm_optimality_tolerance"),
    "osqp": ("eps_abs", "eps_rel"),
    "scs": ("eps_abs", "eps_rel"),
    "piqp": ("eps_abs", "eps_rel"),
    "proxqp": ("eps_abs", "eps_rel"),
    "daqp": ("primal_tol", "dual_tol"),
    "ecos": ("abstol", "reltol", "feastol"),
    "scipy": ("primal_feasibility_tolerance", "dual_feasibility_tolerance"),
}
_TIME = {
    "clarabel": "time_limit", "highs": "time_limit", "osqp": "time_limit",
    "scs": "time_limit_secs", "piqp": None, "proxqp": None, "daqp": "time_limit",
    "scipy": "time_limit", "scipy_milp": "time_limit",
}
_ITER = {
    "clarabel": "max_iter", "highs": "simplex_iteration_limit", "osqp": "max_iter",
    "scs": "max_iters", "piqp": "max_iter", "proxqp": "max_iter", "daqp": "iter_limit",
    "ecos": "max_iters", "scipy": "maxiter", "scipy_milp": "node_limit",
}
_VERBOSE = {
    "clarabel": "verbose", "highs": "output_flag", "osqp": "verbose", "scs": "verbose",
    "piqp": "verbose", "proxqp": "verbose", "daqp": None, "ecos": "verbose",
    "scipy": "disp", "scipy_milp": "disp",
}


def check_options(options: Mapping[str, Any]) -> None:
    """Refuse bad values of the common options before any work, naming the option.

    ``tol``: a finite number ≥ 0; ``time_limit``: a finite number > 0;
    ``max_iter``: an integer ≥ 1 (not a fraction, not a bool); ``verbose``: a
    bool. None leaves an option unset. Other options are the solver's own and
    are checked by the solver.
    """
    for key in COMMON:
        value = options.get(key)
        if value is None:
            continue
        if key == "verbose":
            if not isinstance(value, (bool, np.bool_)):
                raise InputError(f"verbose must be True or False, got {value!r}")
            continue
        if key == "max_iter":
            if (isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer))
                    or value < 1):
                raise InputError(f"max_iter must be an integer >= 1, got {value!r}")
            continue
        number = None
        if not isinstance(value, (bool, np.bool_, str, bytes)):
            try:
                number = float(value)
            except (TypeError, ValueError):
                number = None
        positive = key == "time_limit"
        if number is None or not math.isfinite(number) or number < 0 or (positive
                                                                        and number == 0):
            bound = "> 0" if positive else ">= 0"
            raise InputError(f"{key} must be a finite number {bound}, got {value!r}")


def native_options(solver: str, options: Mapping[str, Any]) -> dict[str, Any]:
    """Translate the common option names for `solver` (lower-case name).

    Returns a new dict of the solver's own settings. A common name the
    solver has no setting for raises `InputError` (a ValueError), naming it,
    so that a user never believes a tolerance was applied when it was not.
    """
    check_options(options)
    out = {}
    for key, value in options.items():
        if key not in COMMON:
            out[key] = value
            continue
        if value is None:
            continue
        table = {"tol": _TOL, "time_limit": _TIME, "max_iter": _ITER, "verbose": _VERBOSE}[key]
        names = table.get(solver)
        if names is None:
            raise InputError(
                f"option {key!r} has no equivalent for solver {solver!r}; "
                "pass the solver's own setting instead"
            )
        if key == "tol":
            for name in names:
                out.setdefault(name, float(value))
        elif key == "max_iter":
            out.setdefault(names, int(value))
            if solver == "highs":
                out.setdefault("ipm_iteration_limit", int(value))
        elif key == "verbose":
            out.setdefault(names, bool(value))
        else:
            out.setdefault(names, float(value))
    return out
