"""Tests of closure.analysis on inputs in any units: points, normals and torque scales.

The answers of the margin program do not depend on the units of the points or on the
torque scale ρ (docs/conventions.md, "Wrenches"); these tests scale them far from 1.
"""

import numpy as np
import pytest

from closure import ContactSet, examples, force_closure


@pytest.mark.parametrize("jit", [True, False])
@pytest.mark.parametrize("factor", [1e-150, 1e-12, 1.1e-12, 1e-3, 1e3, 1e12, 1e150])
def test_answers_do_not_depend_on_the_units_of_the_points(factor, jit):
    # the two-finger square of the README: margin 1/4 in any units (the margin program is
    # homogeneous in the points once torques are divided by ρ = the largest distance to c);
    # this failed at 1e-12, where ρ fell back to 1 and the torques vanished
    from closure import kernels

    previous = kernels.set_enabled(jit and kernels.enabled())
    try:
        square = ContactSet(np.array([[-1.0, 0.0], [1.0, 0.0]]) * factor,
                            [[1.0, 0.0], [-1.0, 0.0]], friction=0.5)
        res = force_closure(square)
        assert res.closed and res.margin == pytest.approx(0.25, rel=1e-9)
        rng = np.random.default_rng(3)
        P = rng.normal(size=(4, 3))
        N = -P + 0.2 * rng.normal(size=(4, 3))
        ref = force_closure(ContactSet(P, N, friction=0.5))
        for length in (1e-200, 1.0, 1e200):    # normals of any finite nonzero length
            scaled = ContactSet(P * factor, N * length, friction=0.5)
            got = force_closure(scaled)
            assert got.closed == ref.closed and got.margin == pytest.approx(ref.margin, rel=1e-7)
    finally:
        kernels.set_enabled(previous)


@pytest.mark.parametrize("scale", [1e-9, 1e9])
def test_a_torque_scale_far_from_the_grasp_is_refused_not_answered_wrongly(scale):
    # the sphere grasp is closed (margin 1/3) whatever ρ, but with ρ = 1e9 its torque rows
    # vanish beside the force rows and the rank test said "not closed"; with ρ = 1e-9 they
    # swamped them and the null direction failed. Within a factor 1e6 the answer holds.
    grasp = examples.sphere_three(0.5)
    with pytest.raises(ValueError, match="scale must lie within a factor 1e\\+06"):
        force_closure(grasp, scale=scale)
    for ok in (1e-6, 1e6):
        assert force_closure(grasp, scale=ok).margin == pytest.approx(1 / 3, rel=1e-6)


def test_a_bad_solver_tol_is_named_as_given():
    with pytest.raises(ValueError, match="^solver_tol must be a finite number >= 0"):
        force_closure(examples.sphere_three(0.5), solver_tol=float("nan"))
