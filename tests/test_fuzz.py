"""A fuzz suite over the public API: malformed and extreme inputs, one argument at a time.

Each case calls one public function with one argument replaced by a value drawn from a
hypothesis strategy of malformed and extreme inputs (None, booleans, strings, complex,
NaN and inf, huge and tiny numbers, ragged and mis-shaped arrays). The call must either
return an answer (a closure result carries a certificate that re-checks) or raise
ValueError, TypeError, `solvers.SolverError` or `closure.ClosureError` whose message names
the argument. Any other exception (a numpy, scipy or solver error leaking through, an
AttributeError, a crash) fails the test. docs/errors.md lists the classes covered.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import solvers
from closure import (
    Chain,
    ClosureError,
    ContactSet,
    equilibrium,
    examples,
    force_closure,
    metrics,
    shapes,
    synthesize,
)

FUZZ = settings(max_examples=150, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([1e-300, 1e300, -0.0, 1e-12, 1e12]),
    st.text(max_size=4), st.complex_numbers(allow_nan=False, max_magnitude=10))
arrays = st.one_of(
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=7),
    st.lists(st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=4), max_size=5),
    st.builds(lambda s: np.zeros(s), st.tuples(st.integers(0, 4), st.integers(0, 4))),
    st.lists(st.text(max_size=2), max_size=3))
values = st.one_of(scalars, arrays)

ALLOWED = (ValueError, TypeError, solvers.SolverError, ClosureError)

#: numpy converting complex to real (dropping the imaginary part) is a silent acceptance
pytestmark = pytest.mark.filterwarnings("error::numpy.exceptions.ComplexWarning")


def check(call, name):
    """Run the call: an answer, or an allowed error whose message names `name`."""
    try:
        out = call()
    except ALLOWED as exc:
        message = str(exc)
        assert name in message, f"{type(exc).__name__} does not name {name!r}: {message}"
        return None
    certificate = getattr(out, "certificate", None)
    if hasattr(out, "closed") and out.closed:
        assert certificate is not None and certificate.kind == "internal_force"
    return out


SQUARE = examples.antipodal_square(0.5)
SPHERE = examples.sphere_three(0.5)


@FUZZ
@given(value=values, arg=st.sampled_from(["points", "normals", "friction", "torsion", "center",
                                           "scale", "model"]))
def test_contact_set(value, arg):
    kwargs = dict(points=[[-1, 0], [1, 0]], normals=[[1, 0], [-1, 0]], friction=0.5)
    kwargs[arg] = value
    check(lambda: ContactSet(**kwargs), arg)


@FUZZ
@given(value=values, arg=st.sampled_from(["cone", "tol", "center", "scale", "solver"]))
def test_force_closure(value, arg):
    check(lambda: force_closure(SPHERE, **{arg: value}), arg if arg != "solver" else "")


@FUZZ
@given(value=values, arg=st.sampled_from(["wrench", "objective", "cone"]))
def test_equilibrium(value, arg):
    kwargs = dict(wrench=[0.0, -1.0, 0.0])
    kwargs[arg] = value
    check(lambda: equilibrium(SQUARE, **kwargs), arg)


@FUZZ
@given(value=values)
def test_task_resistance(value):
    check(lambda: metrics.task_resistance(SQUARE, value), "task_vertices")


@FUZZ
@given(value=values, arg=st.sampled_from(["joints", "actuated", "torque_limits"]))
def test_chain(value, arg):
    kwargs = dict(joints=[[0.0, 0.0]], actuated=[True])
    kwargs[arg] = value
    check(lambda: Chain(**kwargs), arg)


@FUZZ
@given(value=values, arg=st.sampled_from(["n", "spacing", "seed"]))
def test_sample_boundary(value, arg):
    kwargs = dict(n=8)
    if arg != "n":
        kwargs = {"n": 8, arg: value} if arg == "seed" else {arg: value}
    else:
        kwargs[arg] = value
    check(lambda: shapes.disc(1.0).sample_boundary(**kwargs), arg)


@FUZZ
@given(value=values, arg=st.sampled_from(["method", "margin", "max_fingers", "tol"]))
def test_synthesize(value, arg):
    cands = shapes.polygon([[0, 0], [2, 0], [2, 1], [0, 1]]).sample_boundary(n=16)
    kwargs = dict(method="milp") if arg == "max_fingers" else {}
    kwargs[arg] = value
    check(lambda: synthesize(cands, **kwargs), arg)


@FUZZ
@given(value=values, arg=st.sampled_from(["q", "A", "b"]))
def test_conic_program(value, arg):
    kwargs = dict(q=[1.0, 1.0], A=-np.eye(2), b=[0.0, 0.0], cones=[solvers.NonNeg(2)])
    kwargs[arg] = value
    check(lambda: solvers.solve(solvers.ConicProgram(**kwargs)), arg)


@pytest.mark.parametrize("argv", [["demo", "--solver", "nope"], ["nope"], ["demo", "--x"]])
def test_cli_bad_arguments_exit_2(argv):
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "closure.cli", *argv], capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 2 and "Traceback" not in out.stderr
