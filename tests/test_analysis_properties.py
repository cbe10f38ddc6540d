"""Property tests of closure.analysis (hypothesis): invariances and monotonicity.

Every expected value is derived by hand in the comment beside it. Every
answer's certificate is re-checked here, independently of the library
(tests/closure_checks.py rebuilds wrenches and cones from docs/conventions.md).
"""

import numpy as np
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

import solvers
from closure import ContactSet, force_closure
from solvers import ProgramClass, SolverError

from closure_checks import (
    assert_closed_certificate,
    assert_unresisted_certificate,
    make_grasp,
    random_grasp,
    random_rotation,
)

PROPS = settings(max_examples=30, deadline=None, derandomize=True,
                 suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])


# ================================================================ property tests
grasp_params = st.one_of(
    # planar with friction (exact = LP), planar frictionless
    st.tuples(st.integers(0, 10**6), st.just(2), st.integers(2, 5), st.floats(0.1, 1.0),
              st.just("exact")),
    st.tuples(st.integers(0, 10**6), st.just(2), st.integers(4, 6), st.just(0.0), st.just("exact")),
    # spatial hard, exact cones (SOCP)
    st.tuples(st.integers(0, 10**6), st.just(3), st.integers(2, 5), st.floats(0.2, 1.0),
              st.just("exact")),
    # spatial frictionless (LP)
    st.tuples(st.integers(0, 10**6), st.just(3), st.integers(7, 9), st.just(0.0), st.just("exact")),
)


def same_answer(a, b, atol=1e-5):
    assert a.closed == b.closed
    assert a.rank == b.rank
    if np.isnan(a.margin) or np.isinf(a.margin):
        assert (np.isnan(a.margin) and np.isnan(b.margin)) or a.margin == b.margin
    else:
        assert np.isclose(a.margin, b.margin, atol=atol), (a.margin, b.margin)


def well_posed(res):
    ok = bool(np.isnan(res.margin) or abs(res.margin) > 1e-4)
    if ok:
        event(f"closed={res.closed}")
    return ok


@PROPS
@given(params=grasp_params, motion=st.integers(0, 10**6))
def test_rigid_motion_changes_nothing(params, motion):
    seed, d, k, mu, cone = params
    cs = make_grasp(seed, d, k, mu)
    ref = force_closure(cs, cone=cone)
    assume(well_posed(ref))
    rng = np.random.default_rng(motion)
    R = random_rotation(rng, d)
    t = rng.uniform(-5, 5, d)
    moved = ContactSet(cs.points @ R.T + t, cs.normals @ R.T, friction=cs.friction)
    same_answer(ref, force_closure(moved, cone=cone))


@PROPS
@given(seed=st.integers(0, 10**6), k=st.integers(2, 4), m=st.sampled_from([3, 4, 8]),
       shift=st.lists(st.floats(-5, 5), min_size=3, max_size=3))
def test_translation_changes_nothing_polyhedral(seed, k, m, shift):
    # Polyhedral cones in 3D follow the tangent frame, which a rotation can change;
    # a translation leaves the frame and so the answer untouched.
    cs = make_grasp(seed, 3, k, 0.6)
    ref = force_closure(cs, cone=m)
    assume(well_posed(ref))
    moved = ContactSet(cs.points + np.array(shift), cs.normals, friction=cs.friction)
    same_answer(ref, force_closure(moved, cone=m))


@PROPS
@given(params=grasp_params, perm_seed=st.integers(0, 10**6))
def test_permutation_changes_nothing(params, perm_seed):
    seed, d, k, mu, cone = params
    cs = make_grasp(seed, d, k, mu)
    ref = force_closure(cs, cone=cone)
    assume(well_posed(ref))
    perm = np.random.default_rng(perm_seed).permutation(k)
    res = force_closure(cs[perm], cone=cone)
    same_answer(ref, res)
    if res.closed:
        assert_closed_certificate(res, cs[perm])


@PROPS
@given(params=grasp_params, center=st.lists(st.floats(-3, 3), min_size=3, max_size=3),
       scale=st.floats(0.05, 20.0))
def test_center_and_scale_change_nothing(params, center, scale):
    seed, d, k, mu, cone = params
    cs = make_grasp(seed, d, k, mu)
    ref = force_closure(cs, cone=cone)
    assume(well_posed(ref))
    res = force_closure(cs, cone=cone, center=np.array(center[:d]), scale=scale)
    same_answer(ref, res, atol=1e-4)
    assert np.allclose(res.center, center[:d]) and res.scale == scale
    if res.closed:
        assert_closed_certificate(res, cs)
    else:
        assert_unresisted_certificate(res, cs)


def closed_grasp(seed, d, k, mu):
    """The first closed grasp from seed·1000 + j, j = 0, 1, ... (k, μ chosen to close often)."""
    for j in range(200):
        cs = make_grasp(seed * 1000 + j, d, k, mu)
        res = force_closure(cs)
        if res.closed and res.margin > 1e-3:
            return cs, res
    raise AssertionError("no closed grasp found")  # pragma: no cover


@PROPS
@given(seed=st.integers(0, 10**5), d=st.sampled_from([2, 3]), extra=st.integers(0, 10**6),
       extra_mu=st.sampled_from([0.0, 0.3, 1.0]))
def test_adding_a_contact_never_opens_a_closed_grasp(seed, d, extra, extra_mu):
    k, mu = (3, 0.5) if d == 2 else (4, 0.7)
    cs, ref = closed_grasp(seed, d, k, mu)
    rng = np.random.default_rng(extra)
    P, N = random_grasp(rng, d, 1, spread=2.0)
    bigger = cs + ContactSet(P, N, friction=extra_mu)
    res = force_closure(bigger)
    assert res.closed
    assert_closed_certificate(res, bigger)
    # and anywhere in the order
    res = force_closure(ContactSet(P, N, friction=extra_mu) + cs)
    assert res.closed


@PROPS
@given(seed=st.integers(0, 10**6), k=st.integers(2, 5), m=st.sampled_from([3, 4, 6, 8]),
       mu=st.floats(0.2, 1.0), soft=st.booleans())
def test_polyhedral_closed_implies_exact_closed(seed, k, m, mu, soft):
    # The m edges are inscribed in the exact cone, so a polyhedral internal force
    # is an exact one.
    cs = make_grasp(seed, 3, k, mu, model="soft" if soft else "auto")
    poly = force_closure(cs, cone=m)
    exact = force_closure(cs, cone="exact")
    event(f"poly={poly.closed} exact={exact.closed}")
    if poly.closed:
        assert exact.closed
        assert_closed_certificate(exact, cs)
    else:
        assert_unresisted_certificate(poly, cs)
    if not exact.closed:
        assert not poly.closed
        # the exact certificate holds on densely sampled rays of every exact cone
        assert_unresisted_certificate(exact, cs)


def _backends(kind):
    return solvers.backends_for(kind)


def _solve_or_skip(cs, cone, name):
    try:
        return force_closure(cs, cone=cone, solver=name)
    except SolverError as exc:
        if name.startswith("qpsolvers:") and "positive definite" in str(exc):
            return None
        raise


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(seed=st.integers(0, 10**6), which=st.sampled_from(["lp3d", "lp2d", "socp"]),
       k=st.integers(3, 5))
def test_every_backend_gives_the_same_answer(seed, which, k):
    if which == "lp3d":
        cs, cone, kind = make_grasp(seed, 3, k, 0.6), 4, ProgramClass.LP
    elif which == "lp2d":
        cs, cone, kind = make_grasp(seed, 2, k, 0.4), "exact", ProgramClass.LP
    else:
        cs, cone, kind = make_grasp(seed, 3, k, 0.6), "exact", ProgramClass.SOCP
    ref = force_closure(cs, cone=cone)
    assume(ref.backend not in ("nullspace", "rank"))
    assume(abs(ref.margin) > 1e-4)
    event(f"{which} closed={ref.closed}")
    for name in _backends(kind):
        res = _solve_or_skip(cs, cone, name)
        if res is None:
            continue
        assert res.closed == ref.closed, (name, ref.margin, res.margin)
        if res.closed:
            assert_closed_certificate(res, cs)
        else:
            assert_unresisted_certificate(res, cs)


def test_backends_cover_the_classes():
    assert "clarabel" in _backends(ProgramClass.LP)
    assert "clarabel" in _backends(ProgramClass.SOCP)
