"""Tests of closure.batch's argument checks: bad arguments refused once, before any work."""

import pytest

import solvers
from closure.batch import evaluate_many


def test_a_bad_cone_or_solver_is_refused_once_per_call_not_per_row():
    from closure import examples

    grasps = [examples.sphere_three(0.5)] * 3
    with pytest.raises(solvers.SolverError, match="installed"):
        evaluate_many(grasps, solver="nope")
    with pytest.raises(ValueError, match="cone must have at least 3 edges"):
        evaluate_many(grasps, cone=2)
