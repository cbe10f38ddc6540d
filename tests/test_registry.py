"""solvers.registry: what is installed, what it solves, which is picked, and the errors."""

from __future__ import annotations

import importlib
import re

import numpy as np
import pytest

import solvers
from solvers import ProgramClass, SolverError, Status
from solvers.registry import DEFAULT_ORDER, DIRECT_BACKENDS

import problems as pb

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


# ================================================ fallback order, capabilities, direct backends


def _reference_order(kind, first):
    # the fallback order as closure.analysis computed it before `fallback_order` existed:
    # the requested (or default) backend, then up to two direct ones to retry with
    first = first if first is not None else solvers.default_backend(kind)
    order = [first]
    for name in DEFAULT_ORDER[kind]:
        if len(order) >= 3:
            break
        if name == first or name not in DIRECT_BACKENDS:
            continue
        try:
            if kind in solvers.get_backend(name).classes:
                order.append(name)
        except SolverError:
            continue
    return tuple(order)


@pytest.mark.parametrize("kind", [k for k in ProgramClass if _first_installed(k)], ids=str)
def test_fallback_order(kind):
    assert solvers.fallback_order(kind) == _reference_order(kind, None)
    assert solvers.fallback_order(kind.value) == _reference_order(kind, None)
    assert solvers.fallback_order(kind) is solvers.fallback_order(kind)  # cached
    for first in [*ALL, "no_such_backend"]:
        assert solvers.fallback_order(kind, first) == _reference_order(kind, first), first
    order = solvers.fallback_order(kind)
    assert order[0] == solvers.default_backend(kind)
    assert all(solvers.is_direct(name) and kind in ALL[name] for name in order[1:])
    assert solvers.fallback_order(kind, limit=1) == order[:1]
    assert solvers.fallback_order(kind, limit=2) == order[:2]
    assert len(set(solvers.fallback_order(kind, limit=10))) == len(
        solvers.fallback_order(kind, limit=10))


def test_fallback_order_lp_is_clarabel_then_highs_then_scipy():
    if not all(name in ALL for name in ("clarabel", "highs", "scipy")):
        pytest.skip("needs clarabel, highspy and scipy")
    assert solvers.fallback_order(ProgramClass.LP) == ("clarabel", "highs", "scipy")
    assert solvers.fallback_order("LP", "highs") == ("highs", "clarabel", "scipy")
    assert solvers.fallback_order("LP", "qpsolvers:piqp", limit=2) == ("qpsolvers:piqp",
                                                                       "clarabel")


def test_is_direct():
    for name in DIRECT_BACKENDS:
        assert solvers.is_direct(name) and solvers.is_direct(name.upper())
    for name in ("cvxpy", "cvxpy:CLARABEL", "qpsolvers:daqp", "gurobi", "", None, 3):
        assert not solvers.is_direct(name), name


def test_accepts():
    for name, classes in ALL.items():
        backend = solvers.get_backend(name)
        for kind in ProgramClass:
            assert solvers.accepts(name, kind) is (kind in classes), (name, kind)
            assert solvers.accepts(name.upper(), kind.value) is (kind in classes), (name, kind)
            assert backend.accepts(kind) is (kind in classes), (name, kind)
        if backend.max_dense_entries is None:
            assert all(solvers.accepts(name, k, 10**15) for k in classes), name
    for name in ("gurobi_xyz", "", "qpsolvers:nosuchsolver", "cvxpy:NOSUCHSOLVER", None, 3):
        assert solvers.accepts(name, ProgramClass.LP) is False, name
    assert not solvers.accepts("clarabel", "not a class")


def test_daqp_accepts_up_to_its_dense_limit(monkeypatch):
    if "daqp" not in ALL:
        pytest.skip("daqp not installed")
    from solvers import daqp_

    limit = solvers.get_backend("daqp").max_dense_entries
    assert limit == daqp_.MAX_DENSE_ENTRIES
    assert solvers.accepts("daqp", "LP", limit) and not solvers.accepts("daqp", "LP", limit + 1)
    assert not solvers.accepts("daqp", "SOCP", 1)
    monkeypatch.setattr(daqp_, "MAX_DENSE_ENTRIES", 100)  # the module's constant rules
    assert solvers.accepts("daqp", "LP", 100) and not solvers.accepts("daqp", "LP", 101)


def test_backend_capability_attributes():
    for name in ALL:
        backend = solvers.get_backend(name)
        assert isinstance(backend, solvers.Backend)
        assert isinstance(backend.duals, bool) and isinstance(backend.reuses, bool)
        limit = backend.max_dense_entries
        assert limit is None or (isinstance(limit, int) and limit > 0), name
    with pytest.raises(TypeError):
        solvers.Backend()  # abstract: `solve` is not implemented


@pytest.mark.parametrize("name", [n for n in ALL if solvers.is_direct(n)])
def test_backend_reuses_says_what_prepare_does(name):
    backend = solvers.get_backend(name)
    kind = next(k for k in (ProgramClass.LP, ProgramClass.QP, ProgramClass.MILP)
                if k in backend.classes)
    prepared = solvers.prepare(pb.first_optimal(kind).program, name)
    assert type(prepared).reuses is backend.reuses


def test_backend_modules():
    mods = solvers.backend_modules()
    assert mods == tuple(module for name, (module, _) in DIRECT_BACKENDS.items() if name in ALL)
    for module in mods:
        assert importlib.import_module(module).BACKEND.name in ALL


def test_public_methods_are_documented_and_annotated():
    import inspect

    for cls in (solvers.Backend, solvers.PreparedSolver):
        for attr, value in vars(cls).items():
            if attr.startswith("__") or not callable(value):
                continue
            assert value.__doc__, f"{cls.__name__}.{attr} has no docstring"
            sig = inspect.signature(value)
            assert sig.return_annotation is not inspect.Signature.empty, f"{cls.__name__}.{attr}"
            for p in sig.parameters.values():
                if p.name != "self":
                    assert p.annotation is not inspect.Parameter.empty, f"{attr}({p.name})"
    for fn in (solvers.solve, solvers.prepare, solvers.fallback_order, solvers.accepts,
               solvers.is_direct, solvers.backend_modules, solvers.default_backend,
               solvers.available_backends, solvers.backends_for, solvers.get_backend):
        assert fn.__doc__, fn


# ============================== errors: whatever a backend raises reaches the caller wrapped


class _Exploding(solvers.Backend):
    """A fake LP backend raising `exc` from `where`: "solve", "prepare" or "prepared"."""

    name = "exploding"
    classes = frozenset({ProgramClass.LP})

    def __init__(self, exc, where):
        self.exc, self.where = exc, where

    def solve(self, program, options):
        if self.where == "solve":
            raise self.exc
        return solvers.solve(program, "clarabel")

    def prepare(self, program, options):
        if self.where == "prepare":
            raise self.exc
        return _ExplodingPrepared(self, program, options)


class _ExplodingPrepared(solvers.PreparedSolver):
    def _solve(self, q, A, b, P):
        if self.backend.where == "prepared":
            raise self.backend.exc
        return super()._solve(q, A, b, P)


@pytest.fixture
def exploding(monkeypatch):
    """`make(exc, where)` registers an `_Exploding` backend under the name "exploding"."""
    real = solvers.registry.get_backend

    def make(exc, where):
        fake = _Exploding(exc, where)
        monkeypatch.setattr(solvers.registry, "get_backend",
                            lambda name: fake if name == "exploding" else real(name))
        return fake

    return make


_CRASHES = [RuntimeError("boom"), ValueError("bad data, says the solver library"),
            KeyError("missing"), ZeroDivisionError("division by zero"),
            TypeError("wrong type inside the library")]


@pytest.mark.parametrize("exc", _CRASHES, ids=lambda e: type(e).__name__)
@pytest.mark.parametrize("where", ["solve", "prepare", "prepared"])
def test_backend_exceptions_reach_the_caller_as_solver_error(exploding, exc, where):
    exploding(exc, where)
    prog = pb.LP_TWO.program
    with pytest.raises(SolverError) as info:
        if where == "solve":
            solvers.solve(prog, "exploding")
        elif where == "prepare":
            solvers.prepare(prog, "exploding")
        else:
            solvers.prepare(prog, "exploding").solve(q=prog.q)
    err = info.value
    assert err.__cause__ is exc and err.backend == "exploding"
    message = str(err)
    assert "'exploding'" in message and type(exc).__name__ in message and str(exc) in message
    if where == "prepared":
        prep = solvers.prepare(prog, "exploding")
        for call in (lambda: prep.solve(), lambda: prep.solve_many(q=[prog.q, prog.q])):
            with pytest.raises(SolverError) as again:
                call()
            assert again.value.__cause__ is exc


@pytest.mark.parametrize("where", ["solve", "prepare", "prepared"])
def test_solver_and_input_errors_pass_unchanged(exploding, where):
    prog = pb.LP_TWO.program
    for exc in (SolverError("its own words", "exploding"), solvers.InputError("q must be ...")):
        exploding(exc, where)
        with pytest.raises(type(exc)) as info:
            if where == "solve":
                solvers.solve(prog, "exploding")
            elif where == "prepare":
                solvers.prepare(prog, "exploding")
            else:
                solvers.prepare(prog, "exploding").solve()
        assert info.value is exc


def test_exploding_backend_works_when_nothing_explodes(exploding):
    exploding(RuntimeError("never"), "nowhere")
    prog = pb.LP_TWO.program
    assert solvers.solve(prog, "exploding").objective == pytest.approx(pb.LP_TWO.objective)
    prep = solvers.prepare(prog, "exploding")
    assert [s.status for s in prep.solve_many(q=[prog.q, 2 * prog.q])] == [Status.OPTIMAL] * 2


def test_malformed_prepared_data_stay_value_errors():
    # the neutral program's checks on new data are InputError (a ValueError), not wrapped
    for name in [n for n in ALL if solvers.is_direct(n) and ProgramClass.LP in ALL[n]]:
        prep = solvers.prepare(pb.LP_TWO.program, name)
        with pytest.raises(solvers.InputError, match="^q must have length 2"):
            prep.solve(q=[1.0, 2.0, 3.0])
        with pytest.raises(solvers.InputError, match="^b must be finite"):
            prep.solve(b=[np.nan, 0.0, 0.0, 0.0])
        with pytest.raises(solvers.InputError, match="exactly one"):
            prep.solve_many()


def test_solutions_are_frozen():
    import dataclasses

    sol = solvers.solve(pb.LP_TWO.program)
    with pytest.raises(dataclasses.FrozenInstanceError):
        sol.solve_time = 0.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        sol.build_time = 0.0
