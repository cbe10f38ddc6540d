"""solvers.registry: what is installed, what it solves, which is picked, and the errors."""

from __future__ import annotations

import re

import numpy as np
import pytest

import problems as pb
import solvers
from solvers import ProgramClass, SolverError, Status
from solvers.registry import DEFAULT_ORDER

ALL = solvers.available_backends()


def test_available_backends_lists_names_with_classes():
    assert "clarabel" in ALL
    for name, classes in ALL.items():
        assert isinstance(name, str) and name
        assert isinstance(classes, frozenset) and classes, name
        assert all(isinstance(k, ProgramClass) for k in classes), name
        backend = solvers.get_backend(name)
        assert backend.classes == classes, name
        assert backend.name.lower() == name.lower(), (backend.name, name)


def test_clarabel_classes():
    assert ALL["clarabel"] == {ProgramClass.LP, ProgramClass.QP, ProgramClass.SOCP,
                               ProgramClass.QPSOC}


def test_backends_for_matches_available():
    for kind in ProgramClass:
        expected = [n for n, classes in ALL.items() if kind in classes]
        assert solvers.backends_for(kind) == expected


def _first_installed(kind):
    # DEFAULT_ORDER's first entry that is installed and claims the class
    for name in DEFAULT_ORDER[kind]:
        if name in ALL and kind in ALL[name]:
            return name
    return None


@pytest.mark.parametrize("kind", list(ProgramClass), ids=str)
def test_default_backend(kind):
    expected = _first_installed(kind)
    if expected is None:
        pattern = rf"no installed backend solves {re.escape(str(kind))} programs"
        with pytest.raises(SolverError, match=pattern):
            solvers.default_backend(kind)
    else:
        assert solvers.default_backend(kind) == expected
        assert solvers.default_backend(kind.value) == expected  # the string works too
        assert expected in solvers.backends_for(kind)


def test_default_order_names_are_known():
    for names in DEFAULT_ORDER.values():
        for name in names:
            family = name.partition(":")[0]
            assert family in ("clarabel", "highs", "osqp", "scs", "scipy", "cvxpy", "qpsolvers")


def test_unknown_backend():
    with pytest.raises(SolverError, match=r"unknown backend 'gurobi_xyz'; installed: .*clarabel"):
        solvers.solve(pb.LP_TWO.program, "gurobi_xyz")
    with pytest.raises(SolverError, match=r"installed: .*clarabel"):
        solvers.get_backend("")
    with pytest.raises(SolverError, match=r"backend must be a backend name"):
        solvers.get_backend(3)


@pytest.mark.parametrize("family", ["qpsolvers", "cvxpy"])
def test_unknown_sub_solver(family):
    if not any(n.startswith(family + ":") for n in ALL):
        pytest.skip(f"{family} not installed")
    with pytest.raises(SolverError, match=rf"{family}.*no solver 'nosuchsolver'.*installed: "):
        solvers.get_backend(f"{family}:nosuchsolver")


def test_backend_names_are_case_insensitive():
    assert solvers.get_backend("CLARABEL") is solvers.get_backend("clarabel")
    assert solvers.solve(pb.LP_TWO.program, "Clarabel").status is Status.OPTIMAL


def _incapable():
    out = []
    for name, classes in sorted(ALL.items()):
        for kind in ProgramClass:
            c = pb.first_optimal(kind)
            if kind not in classes and c is not None:
                out.append(pytest.param(name, c, id=f"{name}-{kind}"))
    return out


@pytest.mark.parametrize("name,c", _incapable())
def test_backend_refuses_class_it_cannot_solve(name, c):
    able = solvers.backends_for(c.kind)
    refusal = rf"cannot solve {re.escape(str(c.kind))} programs"
    with pytest.raises(SolverError, match=refusal) as info:
        solvers.solve(c.program, name)
    message = str(info.value)
    for other in able:
        assert other in message, f"{other!r} can solve {c.kind} but is not named in {message!r}"
    if not able:
        assert "none installed" in message
    with pytest.raises(SolverError, match=refusal):
        solvers.prepare(c.program, name)


@pytest.mark.parametrize("kind", [k for k in ProgramClass if pb.first_optimal(k) is not None
                                  and solvers.backends_for(k)], ids=str)
def test_solve_with_default_backend(kind):
    c = pb.first_optimal(kind)
    sol = solvers.solve(c.program)
    assert sol.backend.lower() == solvers.default_backend(kind).lower()
    assert sol.status.is_optimal
    assert sol.objective == pytest.approx(c.objective, rel=1e-4, abs=1e-4)
    again = solvers.prepare(c.program).solve()
    assert again.objective == pytest.approx(c.objective, rel=1e-4, abs=1e-4)


@pytest.mark.parametrize("thing", [None, "program", {"q": [1.0]}, np.eye(2),
                                   pb.LP_TWO], ids=["None", "str", "dict", "array", "Case"])
def test_not_a_program(thing):
    with pytest.raises(ValueError, match=r"^program must be a solvers.ConicProgram, got "):
        solvers.solve(thing)
    with pytest.raises(ValueError, match=r"^program must be a solvers.ConicProgram"):
        solvers.solve(thing, "clarabel")
    with pytest.raises(ValueError, match=r"^program must be a solvers.ConicProgram"):
        solvers.prepare(thing)


def test_solver_error_carries_backend():
    err = SolverError("boom", "clarabel")
    assert str(err) == "[clarabel] boom" and err.backend == "clarabel"
    assert isinstance(err, RuntimeError)
    assert str(SolverError("plain")) == "plain"
