"""benchmarks.harness.settings: every request reaches a solver or is reported missing."""

from benchmarks.harness.settings import SETTINGS, backend_options, solver_name


def test_the_four_settings():
    assert [s for s in SETTINGS] == ["default", "low", "mid", "high"]
    assert SETTINGS["low"].tol == SETTINGS["low"].eps == 1e-3
    assert SETTINGS["mid"].tol == 1e-6 and SETTINGS["high"].tol == 1e-9
    assert SETTINGS["default"].tol is None


def test_solver_names():
    assert solver_name("qpsolvers:daqp", "LP") == "daqp"
    assert solver_name("cvxpy:CLARABEL", "SOCP") == "clarabel"
    assert solver_name("scipy", "MILP") == "scipy_milp"
    assert solver_name("scipy", "LP") == "scipy"


def test_options_and_what_is_missing():
    opts, missing = backend_options("clarabel", "LP", SETTINGS["high"])
    assert opts == {"tol": 1e-9, "time_limit": 10.0} and missing == []
    opts, missing = backend_options("qpsolvers:piqp", "QP", SETTINGS["mid"], time_limit=2.0)
    assert opts == {"tol": 1e-6} and missing == ["time_limit"]
    opts, missing = backend_options("qpsolvers:quadprog", "QP", SETTINGS["low"])
    assert "tol" in missing
    opts, _ = backend_options("highs", "LP", SETTINGS["default"])
    assert opts == {"time_limit": 10.0}
