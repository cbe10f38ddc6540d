"""Tests of closure.solving: the backend order and the pooled prepared solvers."""

import numpy as np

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
