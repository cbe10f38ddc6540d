"""Tests of closure.solving: the backend order and the pooled prepared solvers."""

import numpy as np
import pytest

import solvers
from closure import solving
from solvers import NonNeg, ProgramClass


def test_backend_order_is_the_requested_one_then_direct_fallbacks():
    order = solving.backend_order(ProgramClass.LP, None)
    assert order[0] == solvers.default_backend(ProgramClass.LP)
    assert 1 <= len(order) <= 3 and len(set(order)) == len(order)
    assert all(solvers.is_direct(name) for name in order[1:])
    assert all(ProgramClass.LP in solvers.get_backend(name).classes for name in order)
    mine = solving.backend_order(ProgramClass.LP, "scs")
    assert mine[0] == "scs" and "scs" not in mine[1:]


def test_options_key_hashes_options_or_says_it_cannot():
    assert solving.options_key({}) == ()
    assert solving.options_key({"b": 1, "a": 2}) == (("a", 2), ("b", 1))
    assert solving.options_key({"a": [1, 2]}) is None


def test_take_prepares_once_per_key_with_the_fast_settings(monkeypatch):
    # min x₀ + x₁ subject to x ≥ (1, 2): optimum 3, then with q = (2, 1): 4
    pool = solvers.PreparedPool(size=4, per_key=1)
    program = solvers.ConicProgram([1.0, 1.0], -np.eye(2), [-1.0, -2.0], [NonNeg(2)])
    built = []

    def build():
        built.append(1)
        return program

    seen = {}
    real_prepare = solvers.prepare

    def spy(prog, backend, **settings):
        seen.update(settings)
        return real_prepare(prog, backend, **settings)

    monkeypatch.setattr(solvers, "prepare", spy)
    prepared, fresh = solving.take(pool, "k", build, "clarabel", {"verbose": False})
    assert fresh and built == [1]
    assert seen == {**solving.FAST_SETTINGS["clarabel"], "verbose": False}
    assert np.isclose(prepared.solve().objective, 3.0)
    pool.give("k", prepared)
    again, fresh = solving.take(pool, "k", build, "clarabel", {})
    assert again is prepared and not fresh and built == [1]
    assert np.isclose(again.solve(q=[2.0, 1.0]).objective, 4.0)


# ----------------------------------------------------------------- fault injection (issue 13)
def _fault(kind, program, backend):
    """What a broken backend gives: it raises, returns NaN, claims OPTIMAL with numbers
    that fail every check, ends with a numerical error or runs past its time limit."""
    n, m = program.n, program.m
    if kind == "raises":
        raise solvers.SolverError(f"backend {backend!r} crashed (injected)")
    if kind == "nan":
        return solvers.Solution(solvers.Status.OPTIMAL, np.full(n, np.nan), np.full(m, np.nan),
                                np.nan, backend)
    if kind == "false_optimal":
        x = np.full(n, 7.0)    # far from W x = 0 / W x + w = 0: no check passes it
        return solvers.Solution(solvers.Status.OPTIMAL, x, np.ones(m), -7.0, backend)
    status = {"numerical": solvers.Status.NUMERICAL_ERROR,
              "time_limit": solvers.Status.TIME_LIMIT}[kind]
    return solvers.Solution(status, None, None, np.nan, backend)


FAULTS = ["raises", "nan", "false_optimal", "numerical", "time_limit"]


def _inject(monkeypatch, kind, broken):
    """`solvers.solve` that fails as `kind` for the backends in `broken`, and records who
    was asked with which options."""
    real = solvers.solve
    calls = []

    def fake(program, backend=None, **options):
        calls.append((backend, dict(options)))
        if backend in broken:
            return _fault(kind, program, backend)
        return real(program, backend, **options)
    monkeypatch.setattr(solvers, "solve", fake)
    return calls


@pytest.mark.parametrize("kind", FAULTS)
def test_force_closure_survives_a_failing_backend(monkeypatch, kind):
    # the sphere grasp of closure.examples is closed with margin 1/3 (derived in
    # tests/test_kernels.py); the answer must come from the next backend, re-checked
    from closure import analysis, examples, force_closure

    monkeypatch.setattr(analysis, "FAST_SETTINGS", {})   # no pooled solver: every solve injected
    calls = _inject(monkeypatch, kind, {"clarabel"})
    res = force_closure(examples.sphere_three(0.5), solver="clarabel")
    assert res.closed and res.backend != "clarabel"
    assert res.margin == pytest.approx(1 / 3, rel=1e-5)
    assert res.certificate.kind == "internal_force"
    assert calls[0][0] == "clarabel"


@pytest.mark.parametrize("kind", FAULTS)
def test_equilibrium_survives_a_failing_backend(monkeypatch, kind):
    # two fingers squeezing x with μ = 0.5 hold a unit load along −y: 0.5 of vertical load per
    # finger needs normal force ≥ 0.5/μ = 1 each; the least largest normal force is 1
    from closure import ContactSet, equilibrium

    grasp = ContactSet([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], friction=0.5)
    order = solving.backend_order(ProgramClass.LP, None)
    _inject(monkeypatch, kind, {order[0]})
    res = equilibrium(grasp, [0.0, -1.0, 0.0], objective="max_normal")
    assert res.feasible and res.backend != order[0]
    assert res.max_normal == pytest.approx(1.0, rel=1e-6)


@pytest.mark.parametrize("kind", FAULTS)
def test_chain_equilibrium_survives_a_failing_backend(monkeypatch, kind):
    # one body on two hinged bodies, loaded along −y: the same answer from the next backend
    from closure import Chain, ContactSet, chain_equilibrium

    chain = Chain([[0.0, 0.0]])
    contacts = ContactSet([[-1, 0.5], [-1, -0.5], [1, 0.5], [1, -0.5]],
                          [[1, 0], [1, 0], [-1, 0], [-1, 0]], friction=0.8)
    body = [0, 0, 1, 1]
    load = [0.0, -1.0, 0.0, 0.0]
    want = chain_equilibrium(chain, contacts, body, load, objective="max_normal")
    order = solving.backend_order(ProgramClass.LP, None)
    _inject(monkeypatch, kind, {order[0]})
    got = chain_equilibrium(chain, contacts, body, load, objective="max_normal")
    assert got.feasible == want.feasible and got.solution.backend != order[0]
    if want.feasible:
        assert got.max_normal == pytest.approx(want.max_normal, rel=1e-5, abs=1e-9)


@pytest.mark.parametrize("kind", FAULTS)
def test_task_resistance_survives_a_failing_backend(monkeypatch, kind):
    from closure import examples, metrics

    cs = examples.sphere_three(0.5)
    task = np.vstack([np.eye(6), -np.eye(6)])
    want = metrics.task_resistance(cs, task, cone=8, solver="clarabel").value
    solving.POLAR_POOL.clear()
    monkeypatch.setattr(solving, "FAST_SETTINGS", {"clarabel": {"max_iter": 1}})  # pool fails
    _inject(monkeypatch, kind, {"clarabel"})
    got = metrics.task_resistance(cs, task, cone=8, solver="clarabel").value
    solving.POLAR_POOL.clear()
    assert got == pytest.approx(want, rel=1e-6)


def test_fallbacks_get_only_the_common_options(monkeypatch):
    # an option named for Clarabel goes to Clarabel only; the common `tol` goes to every one
    from closure import analysis, examples, force_closure

    monkeypatch.setattr(analysis, "FAST_SETTINGS", {})
    calls = _inject(monkeypatch, "false_optimal", {"clarabel"})
    force_closure(examples.sphere_three(0.5), solver="clarabel", solver_tol=1e-8,
                  max_step_fraction=0.9)
    assert calls[0] == ("clarabel", {"tol": 1e-8, "max_step_fraction": 0.9})
    assert len(calls) > 1 and all(opts == {"tol": 1e-8} for _, opts in calls[1:])


def test_when_every_backend_fails_certificate_error_says_what_each_did(monkeypatch):
    from closure import CertificateError, analysis, examples, force_closure

    monkeypatch.setattr(analysis, "FAST_SETTINGS", {})
    order = solving.backend_order(ProgramClass.SOCP, None)
    _inject(monkeypatch, "raises", set(order))
    with pytest.raises(CertificateError) as info:
        force_closure(examples.sphere_three(0.5))
    for name in order:
        assert f"{name}: raised" in str(info.value)


def test_a_requested_backend_that_cannot_take_the_program_is_refused_not_replaced():
    # HiGHS solves no SOCP: asked for one (exact 3D cones) it must say so, naming the
    # backends that can, rather than hand the question to another backend silently
    from closure import equilibrium, examples, force_closure

    grasp = examples.sphere_three(0.5)
    with pytest.raises(solvers.SolverError, match="cannot solve SOCP"):
        force_closure(grasp, solver="highs")
    with pytest.raises(solvers.SolverError, match="cannot solve SOCP"):
        equilibrium(grasp, np.zeros(6), solver="highs")
