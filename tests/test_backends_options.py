"""Every installed backend with the common options (tol, time_limit, max_iter, verbose),
silence by default, unknown options and crashes.

Backends and tolerances as in tests/test_backends.py (tests/backend_checks.py).
"""

import ctypes
import functools

import pytest

import solvers
from solvers import ProgramClass, SolverError, Status

import problems as pb
from backend_checks import BACKENDS, NAMES, check_optimum, solved, solver_of, tiny

# ================================================================================= Options


def _flush_c_stdio():
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass


def _no_equivalent(exc, key):
    return isinstance(exc, (ValueError, SolverError)) and key in str(exc) \
        and "no equivalent" in str(exc)


COMMON = [("tol", 1e-7), ("max_iter", 1000), ("time_limit", 10.0), ("verbose", False)]


@pytest.mark.parametrize("key,value", COMMON, ids=[k for k, _ in COMMON])
@pytest.mark.parametrize("name", NAMES)
def test_common_option_accepted(name, key, value):
    c = tiny(name)
    try:
        sol = solvers.solve(c.program, name, **{key: value})
    except (ValueError, SolverError) as exc:
        if _no_equivalent(exc, key):
            pytest.skip(f"{name} declares no equivalent for {key!r}: {exc}")
        raise
    assert sol.status is Status.OPTIMAL, f"{name} with {key}={value}: {sol.status}"
    check_optimum(name, c, sol)


@pytest.mark.parametrize("name", NAMES)
def test_silent_by_default(name, capfd):
    c = tiny(name)
    solved(name, c)  # warm any import-time output out of the way
    capfd.readouterr()
    solvers.solve(c.program, name)
    _flush_c_stdio()
    out, err = capfd.readouterr()
    assert out == "" and err == "", f"{name} printed without verbose: {(out + err)[:300]!r}"


_FIRST_USE = """
import sys
sys.path.insert(0, {tests!r})
import problems, solvers
solvers.solve(problems.BY_NAME[{case!r}].program, {name!r})
"""


@functools.cache
def _first_use_outputs():
    """Output of each backend's first solve in a fresh process (banners print only once)."""
    import os
    import subprocess
    import sys
    from concurrent.futures import ThreadPoolExecutor

    tests = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(tests)

    def run(name):
        c = next((pb.first_optimal(k) for k in ProgramClass
                  if k in BACKENDS[name] and pb.first_optimal(k) is not None), None)
        if c is None:
            return name, None
        code = _FIRST_USE.format(tests=tests, case=c.name, name=name)
        done = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True,
                              text=True, timeout=120)
        return name, (done.returncode, done.stdout + done.stderr)

    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(pool.map(run, NAMES))


@pytest.mark.parametrize("name", NAMES)
def test_silent_on_first_use(name):
    result = _first_use_outputs()[name]
    if result is None:
        pytest.skip(f"{name} claims no class the suite has a case for")
    code, output = result
    assert code == 0, output[-2000:]
    assert output == "", f"{name} printed on its first solve without verbose: {output[:300]!r}"


@pytest.mark.parametrize("name", NAMES)
def test_verbose_prints(name, capfd):
    c = tiny(name)
    try:
        sol = solvers.solve(c.program, name, verbose=True)
    except (ValueError, SolverError) as exc:
        if _no_equivalent(exc, "verbose"):
            pytest.skip(f"{name} declares no equivalent for 'verbose': {exc}")
        raise
    _flush_c_stdio()
    out, err = capfd.readouterr()
    assert sol.status is Status.OPTIMAL
    assert out or err, f"{name} printed nothing with verbose=True"


@pytest.mark.parametrize("name", NAMES)
def test_max_iter_one(name):
    c = tiny(name)
    try:
        sol = solvers.solve(c.program, name, max_iter=1)
    except (ValueError, SolverError) as exc:
        if _no_equivalent(exc, "max_iter"):
            pytest.skip(f"{name} declares no equivalent for 'max_iter': {exc}")
        raise
    assert sol.status in (Status.ITERATION_LIMIT, Status.OPTIMAL, Status.OPTIMAL_INACCURATE), \
        f"{name} with max_iter=1: {sol.status}"
    if sol.status is Status.OPTIMAL:
        check_optimum(name, c, sol)


@pytest.mark.parametrize("name", NAMES)
def test_unknown_option_raises(name):
    c = tiny(name)
    with pytest.raises(SolverError, match="not_a_real_option_xyz"):
        solvers.solve(c.program, name, not_a_real_option_xyz=1)


#: per solver, native settings with an invalid value (or type) that the solver rejects
CRASH = {
    "clarabel": [{"direct_solve_method": "nonsense"}, {"max_step_fraction": "nonsense"}],
    "highs": [{"presolve": "nonsense"}],
    "osqp": [{"rho": -1.0}],
    "scs": [{"eps_abs": -1.0}],
    "piqp": [{"eps_abs": -1.0}],
    "proxqp": [{"eps_abs": "nonsense"}],
    "daqp": [{"primal_tol": "nonsense"}],
    "scipy": [{"dual_feasibility_tolerance": "nonsense"}],
}


def _crash_params():
    out = []
    for name in NAMES:
        solver = solver_of(name)
        if solver == "cvxpy":
            continue  # cvxpy's own choice of solver: options depend on the choice
        for i, opts in enumerate(CRASH.get(solver, [])):
            out.append(pytest.param(name, opts, id=f"{name}-{i}"))
    return out


@pytest.mark.parametrize("name,opts", _crash_params())
def test_invalid_native_setting_raises(name, opts):
    c = tiny(name)
    with pytest.raises(SolverError) as info:
        solvers.solve(c.program, name, **opts)
    exc = info.value
    message = str(exc)
    cause = exc.__cause__ or exc.__context__
    if cause is not None and str(cause) and not str(cause).strip().lstrip("-").isdigit():
        # the solver's own message (a bare error code may be translated instead)
        assert str(cause) in message, f"{message!r} does not contain the solver's {str(cause)!r}"
    assert message.strip()


@pytest.mark.parametrize("name", [n for n in NAMES if solver_of(n) == "quadprog"
                                  and ProgramClass.QP in BACKENDS[n]])
def test_quadprog_refuses_singular_p(name):
    with pytest.raises(SolverError, match="positive definite"):
        solvers.solve(pb.QP_SINGULAR.program, name)
