"""Tests of solvers.qpsolvers_status: statuses and iteration counts read from qpsolvers' extras."""

from types import SimpleNamespace

from solvers import Status
from solvers.qpsolvers_status import iterations_of, native_status


def test_scs_status_values_and_its_inaccurate_limits():
    # SCS: 1 solved, -2 infeasible, 2 solved/inaccurate; an inaccurate end that names
    # max_iters or time_limit in its text is that limit, not an inaccurate optimum
    assert native_status("scs", {"status_val": 1}) is Status.OPTIMAL
    assert native_status("scs", {"status_val": -2}) is Status.INFEASIBLE
    iters = {"status_val": 2, "status": "solved (inaccurate - reached max_iters)"}
    timed = {"status_val": 2, "status": "solved (inaccurate - reached time_limit_secs)"}
    assert native_status("scs", iters) is Status.ITERATION_LIMIT
    assert native_status("scs", timed) is Status.TIME_LIMIT


def test_named_statuses_unknown_names_and_solvers_that_keep_none():
    assert native_status("clarabel", {"status": "SolverStatus.PrimalInfeasible"}) \
        is Status.INFEASIBLE
    assert native_status("clarabel", {"status": "SomethingNew"}) is Status.UNKNOWN
    assert native_status("piqp", {"info": SimpleNamespace(
        status=SimpleNamespace(name="PIQP_MAX_ITER_REACHED"))}) is Status.ITERATION_LIMIT
    assert native_status("daqp", {}) is None and native_status("clarabel", {}) is None


def test_iterations_from_dicts_objects_and_arrays():
    assert iterations_of({"info": {"iter": 7}}) == 7
    assert iterations_of({"info": SimpleNamespace(iterations=[12])}) == 12
    assert iterations_of({"iter": 3.0}) == 3
    assert iterations_of({}) is None and iterations_of({"iter": "x"}) is None
