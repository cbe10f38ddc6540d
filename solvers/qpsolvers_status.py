"""Statuses and iteration counts of the solvers behind qpsolvers, read from their output.

qpsolvers reports only whether a solution was found; `native_status` reads the
solver's own status where qpsolvers keeps it in ``extras`` (`solvers.qpsolvers_`).
"""

from __future__ import annotations

import numpy as np

from .errors import SolverError
from .solution import Status

NATIVE_STATUS = {
    "Solved": Status.OPTIMAL,
    "AlmostSolved": Status.OPTIMAL_INACCURATE,
    "PrimalInfeasible": Status.INFEASIBLE,
    "AlmostPrimalInfeasible": Status.INFEASIBLE_INACCURATE,
    "DualInfeasible": Status.UNBOUNDED,
    "AlmostDualInfeasible": Status.UNBOUNDED_INACCURATE,
    "MaxIterations": Status.ITERATION_LIMIT,
    "MaxTime": Status.TIME_LIMIT,
    "NumericalError": Status.NUMERICAL_ERROR,
    "InsufficientProgress": Status.NUMERICAL_ERROR,
    "CallbackTerminated": Status.INTERRUPTED,
    "Unsolved": Status.UNKNOWN,
    "OSQP_SOLVED": Status.OPTIMAL,
    "OSQP_SOLVED_INACCURATE": Status.OPTIMAL_INACCURATE,
    "OSQP_PRIMAL_INFEASIBLE": Status.INFEASIBLE,
    "OSQP_PRIMAL_INFEASIBLE_INACCURATE": Status.INFEASIBLE_INACCURATE,
    "OSQP_DUAL_INFEASIBLE": Status.UNBOUNDED,
    "OSQP_DUAL_INFEASIBLE_INACCURATE": Status.UNBOUNDED_INACCURATE,
    "OSQP_MAX_ITER_REACHED": Status.ITERATION_LIMIT,
    "OSQP_TIME_LIMIT_REACHED": Status.TIME_LIMIT,
    "OSQP_NON_CVX": Status.NUMERICAL_ERROR,
    "OSQP_SIGINT": Status.INTERRUPTED,
    "OSQP_UNSOLVED": Status.UNKNOWN,
    "PIQP_SOLVED": Status.OPTIMAL,
    "PIQP_PRIMAL_INFEASIBLE": Status.INFEASIBLE,
    "PIQP_DUAL_INFEASIBLE": Status.UNBOUNDED,
    "PIQP_MAX_ITER_REACHED": Status.ITERATION_LIMIT,
    "PIQP_NUMERICS": Status.NUMERICAL_ERROR,
    "PIQP_UNSOLVED": Status.UNKNOWN,
    "PROXQP_SOLVED": Status.OPTIMAL,
    "PROXQP_PRIMAL_INFEASIBLE": Status.INFEASIBLE,
    "PROXQP_DUAL_INFEASIBLE": Status.UNBOUNDED,
    "PROXQP_MAX_ITER_REACHED": Status.ITERATION_LIMIT,
    "PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE": Status.INFEASIBLE_INACCURATE,
    "PROXQP_NOT_RUN": Status.UNKNOWN,
}
SCS_STATUS = {
    1: Status.OPTIMAL, 2: Status.OPTIMAL_INACCURATE, -1: Status.UNBOUNDED,
    -6: Status.UNBOUNDED_INACCURATE, -2: Status.INFEASIBLE, -7: Status.INFEASIBLE_INACCURATE,
    -3: Status.NUMERICAL_ERROR, -4: Status.NUMERICAL_ERROR, -5: Status.INTERRUPTED,
    0: Status.UNKNOWN,
}


def native_status(solver: str, extras: dict) -> Status | None:
    """The `Status` a solver reported in qpsolvers' ``extras``, or None where it keeps none.

    Read from clarabel's, osqp's, piqp's and proxqp's status names and SCS's status
    value (its "inaccurate" ends at an iteration or time limit count as those limits).
    """
    if solver == "scs":
        status = SCS_STATUS.get(extras.get("status_val"))
        text = str(extras.get("status", ""))
        if status is not None and "inaccurate" in text:
            if "max_iters" in text:
                return Status.ITERATION_LIMIT
            if "time_limit" in text:
                return Status.TIME_LIMIT
        return status
    if solver == "clarabel":
        raw = extras.get("status")
    elif solver == "osqp":
        info = extras.get("info")
        if info is None:
            return None
        import osqp

        try:
            raw = osqp.SolverStatus(int(info.status_val)).name
        except ValueError:
            return Status.UNKNOWN
    elif solver in ("piqp", "proxqp"):
        info = extras.get("info")
        raw = info.status.name if info is not None else None
    else:
        return None
    if raw is None:
        return None
    name = str(raw).rpartition(".")[2]
    if name == "PIQP_INVALID_SETTINGS":
        raise SolverError("PIQP rejected its settings (PIQP_INVALID_SETTINGS)", "qpsolvers:piqp")
    return NATIVE_STATUS.get(name, Status.UNKNOWN)


def iterations_of(extras: dict) -> int | None:
    """The iteration count a solver left in qpsolvers' ``extras`` (or its info), if any."""
    info = extras.get("info")
    for source, key in ((info, "iter"), (info, "iterations"), (extras, "iter"),
                        (extras, "iterations")):
        if source is None:
            continue
        value = source.get(key) if isinstance(source, dict) else getattr(source, key, None)
        if value is not None:
            try:
                return int(np.ravel(value)[0])
            except (TypeError, ValueError, IndexError):
                return None
    return None


__all__ = ["NATIVE_STATUS", "SCS_STATUS", "native_status", "iterations_of"]
