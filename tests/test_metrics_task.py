"""Tests of closure.metrics.task: task resistance and the least force for a load.

Expected values are derived by hand in the comments, or recomputed here from the
raw points and normals (wrenches rebuilt with np.cross, hulls with scipy's
ConvexHull called directly), never by the code under test. The only library
call used to rebuild anything is `ContactSet.tangent_frame`, the convention
that places the m polyhedral edges (tests/closure_checks.py says why).
"""

import math

import numpy as np
import pytest

from closure import ContactSet, examples, programs, solving
from closure import metrics as M

from metric_checks import (
    closed_sphere_grasps,
    cross_polytope,
    hand_edge_wrenches,
    hand_q,
    hand_reference,
)


# ============================================================== task resistance
@pytest.mark.parametrize("index", range(3))
def test_task_resistance_cross_polytope_relation_and_methods(index):
    # T = cross-polytope in the scaled coordinates: Q1 ≤ t* ≤ √d_w·Q1 (derivation in
    # metrics.task_resistance: t* = min_f β_f/‖a_f‖∞ and ‖a‖∞ ≤ ‖a‖₂ = 1 ≤ √d ‖a‖∞).
    cs = closed_sphere_grasps(3)[index]
    rho = M.epsilon(cs).scale
    T = cross_polytope(6, 3, rho)
    q1 = M.epsilon(cs, cone=8).value
    lp = M.task_resistance(cs, T, cone=8)
    hull = M.task_resistance(cs, T, cone=8, method="hull")
    assert q1 - 1e-9 <= lp.value <= math.sqrt(6) * q1 + 1e-9
    assert abs(lp.value - hull.value) <= 1e-7 * max(1, lp.value)
    assert np.allclose(lp.details["per_vertex"], hull.details["per_vertex"], rtol=1e-6)
    # hand: min over scipy's facets of β_f / ‖a_f‖∞
    c, rho_h = hand_reference(cs)
    _, h = hand_q(np.vstack(hand_edge_wrenches(cs, 8, c, rho_h)))
    hand = float((-h.equations[:, -1] / np.abs(h.equations[:, :-1]).max(axis=1)).min())
    assert abs(lp.value - hand) <= 1e-7
    # polyhedral (inscribed) ≤ exact, the SOCP per vertex
    exact = M.task_resistance(cs, T, cone="exact")
    assert lp.value <= exact.value + 1e-7
    assert np.all(lp.details["per_vertex"] <= exact.details["per_vertex"] + 1e-7)
    # and the exact one is below the circumscribed polyhedral value
    wide = cs.with_friction(cs.friction / math.cos(math.pi / 8))
    assert exact.value <= M.task_resistance(wide, T, cone=8, center=c, scale=rho_h).value + 1e-7


def test_task_resistance_planar_by_hand():
    # Antipodal square, c = 0, ρ = 1. Edge wrenches: (1, μ, −μ), (1, −μ, μ) at (−1, 0) and
    # (−1, μ, μ), (−1, −μ, −μ) at (1, 0), weights λ with Σλ ≤ 1.
    # Along +x: (t, 0, 0) = λ1 (1, μ, −μ) + λ2 (1, −μ, μ) with λ1 = λ2, t = λ1 + λ2 ≤ 1,
    # and no edge gives more fx per unit normal force: t_x = 1.
    # Along +y: every edge gives |fy| ≤ μ per unit normal force, and λ1 = λ3 on
    # (1, μ, −μ) and (−1, μ, μ) balances fx and τ with fy = μ(λ1 + λ3): t_y = μ.
    # T = conv{(1, 0, 0), (0, 1, 0)} does not contain the origin, so closure (μ > 0)
    # is checked separately; t* = min(1, μ).
    cs = examples.antipodal_square(1.0)
    T = [[1.0, 0, 0], [0, 1.0, 0]]
    got = M.task_resistance(cs, T, cone="exact")
    assert abs(got.value - 1.0) <= 1e-7
    assert np.allclose(got.details["per_vertex"], [1.0, 1.0], atol=1e-7)
    cs = examples.antipodal_square(0.4)
    got = M.task_resistance(cs, T)
    assert abs(got.value - 0.4) <= 1e-7
    # a zero wrench among the vertices is ignored (t·0 ∈ GWS for every t)
    assert abs(M.task_resistance(cs, T + [[0.0, 0, 0]]).value - 0.4) <= 1e-7


def hand_gauges(cs, m, T, c, rho):
    """t_j = 1/γ(v_j) by scipy's linprog on the hand-built edge wrenches (no closure code).

    γ(v) = min Σλ subject to Σ λ_e w_e = v (scaled coordinates), λ ≥ 0: every
    edge has normal component 1. Infeasible (v outside the wrench cone): t = 0.
    """
    from scipy.optimize import linprog

    E = np.vstack(hand_edge_wrenches(cs, m, c, rho))
    V = np.array(T, dtype=float)
    V[:, cs.dim:] /= rho
    out = []
    for v in V:
        r = linprog(np.ones(len(E)), A_eq=E.T, b_eq=v, bounds=(0, None), method="highs")
        out.append(1.0 / r.fun if r.status == 0 else 0.0)
    return np.array(out)


@pytest.mark.parametrize("index", range(3))
def test_task_resistance_equals_independent_per_vertex_gauges(index):
    # every t_j against its own LP built by hand and solved by scipy, and every direct LP
    # backend (the prepared one-solver-per-vertex path, checked in numpy) on the same value
    import solvers

    cs = closed_sphere_grasps(3)[index]
    c, rho = hand_reference(cs)
    T = cross_polytope(6, 3, rho) * np.array([[1.0], [0.5]]).repeat(6, axis=0)
    hand = hand_gauges(cs, 8, T, c, rho)
    backends = [b for b in ("clarabel", "highs", "scipy", "daqp")
                if b in solvers.available_backends()]
    for backend in backends + [None]:
        got = M.task_resistance(cs, T, cone=8, solver=backend)
        # the default is DAQP for these LPs when installed
        expected = backend or ("daqp" if "daqp" in backends else solvers.default_backend("LP"))
        assert got.details["backend"] == expected
        assert np.allclose(got.details["per_vertex"], hand, rtol=1e-7, atol=0)
        assert abs(got.value - hand.min()) <= 1e-7 * hand.min()
        lo, hi = got.details["bounds"]
        assert lo == got.value and abs(hi - lo) <= 1e-6 * lo  # the dual bound closes the gap


def test_task_resistance_exact_cones_every_socp_backend_and_bounds():
    import solvers

    cs = closed_sphere_grasps(1)[0]
    rho = M.epsilon(cs).scale
    T = cross_polytope(6, 3, rho)
    ref = M.task_resistance(cs, T, cone="exact", solver="clarabel")
    lo, hi = ref.details["bounds"]
    assert lo == ref.value and abs(hi - lo) <= 1e-6 * lo
    for backend in ("scs",):
        if backend not in solvers.available_backends():
            continue
        got = M.task_resistance(cs, T, cone="exact", solver=backend)
        assert abs(got.value - ref.value) <= 1e-4 * ref.value
    # inscribed 8-edge cones ≤ exact ≤ circumscribed, vertex by vertex, by hand
    c, rho_h = hand_reference(cs)
    inner = hand_gauges(cs, 8, T, c, rho_h)
    outer = hand_gauges(cs.with_friction(cs.friction / math.cos(math.pi / 8)), 8, T, c, rho_h)
    per = ref.details["per_vertex"]
    assert np.all(inner <= per * (1 + 1e-7)) and np.all(per <= outer * (1 + 1e-7))


def test_task_resistance_retries_answers_that_fail_the_check(monkeypatch):
    # first settings that stop Clarabel after one iteration: every answer fails the numpy
    # check and is re-solved with Clarabel's defaults, to the same value (iterative
    # refinement changes these values by ~1e-11), with a dual bound again

    cs = closed_sphere_grasps(1)[0]
    T = cross_polytope(6, 3, M.epsilon(cs).scale)
    ref = M.task_resistance(cs, T, cone=8, solver="clarabel")
    monkeypatch.setitem(solving.FAST_SETTINGS, "clarabel", {"max_iter": 1})
    got = M.task_resistance(cs, T, cone=8, solver="clarabel")
    assert np.allclose(got.details["per_vertex"], ref.details["per_vertex"], rtol=1e-9)
    lo, hi = got.details["bounds"]
    assert lo == got.value and got.value <= hi <= got.value * (1 + 1e-6)


def test_task_resistance_falls_back_to_the_gauge_program(monkeypatch):
    # every polar answer rejected: each vertex is settled on the gauge program (the primal
    # of the polar one, same value to the solvers' accuracy ~1e-8), which gives no bound
    from closure.metrics import task

    cs = closed_sphere_grasps(1)[0]
    T = cross_polytope(6, 3, M.epsilon(cs).scale)
    ref = M.task_resistance(cs, T, cone=8, solver="clarabel")

    def rejected(W, basis, V, sols):
        return np.full(V.shape[0], np.nan), np.full(V.shape[0], np.inf)

    monkeypatch.setattr(task, "_polar_answers", rejected)
    got = M.task_resistance(cs, T, cone=8, solver="clarabel")
    assert np.allclose(got.details["per_vertex"], ref.details["per_vertex"], rtol=1e-7)
    assert got.details["bounds"][1] == np.inf


def test_task_resistance_of_mixed_models_by_hull_and_row_helpers():
    # frictionless + hard + soft contacts: the batched slack and support helpers agree with
    # the one-vector cone_slacks and with the program max u·Wx, x ∈ K, Σ normal ≤ 1
    import solvers
    from closure.certificates import cone_slacks
    from closure.metrics.base import MetricContext
    from closure.metrics.task import _row_slacks, _support
    from closure.programs import cone_list

    rng = np.random.default_rng(5)
    p = rng.normal(size=(5, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    cs = ContactSet(p, -p, friction=[0.0, 0.5, 0.4, 0.6, 0.3],
                    model=["frictionless", "hard", "soft", "hard", "soft"],
                    torsion=[0.0, 0.0, 0.1, 0.0, 0.2])
    for cone in ("exact", 6):
        g = MetricContext(cs, cone)
        basis, W = g.basis(cone)
        X = rng.normal(size=(4, W.shape[1]))
        assert np.allclose(_row_slacks(X, basis), [cone_slacks(x, basis) for x in X])
        U = rng.normal(size=(3, 6))
        h = _support(W, basis, U)
        N = W.shape[1]
        normal = basis.normal.astype(float)
        import scipy.sparse as sp
        A = sp.vstack([sp.csc_matrix(normal[None, :]), -sp.identity(N)], format="csc")
        for u, hu in zip(U, h):
            prog = solvers.ConicProgram(-(W.T @ u), A, np.r_[1.0, np.zeros(N)],
                                        [solvers.NonNeg(1)] + cone_list(basis))
            best = max(0.0, -solvers.solve(prog, "clarabel").objective)
            assert abs(hu - best) <= 1e-6 * (1 + best)
    # and task resistance with these models: LP equals the polar of the hull
    T = cross_polytope(6, 3, M.epsilon(cs, cone=6).scale)
    lp = M.task_resistance(cs, T, cone=6)
    hull = M.task_resistance(cs, T, cone=6, method="hull")
    assert abs(lp.value - hull.value) <= 1e-7 * max(1.0, lp.value)


def test_origin_inside_symmetric_shortcut_agrees_with_qhull():
    from closure.metrics import task

    rng = np.random.default_rng(2)
    A = rng.normal(size=(6, 6))
    sym = np.vstack([A, -A])
    assert task._origin_inside(sym)
    flat = sym.copy()
    flat[:, 5] = 0.0  # symmetric but not full-dimensional: 0 is on the boundary
    assert not task._origin_inside(flat)
    shifted = sym + 10.0  # not symmetric, origin outside: qhull decides
    assert not task._origin_inside(shifted)
    assert task._origin_inside(np.vstack([sym, 0.1 * A[:1]]))  # not symmetric, inside


def test_polar_program_is_the_dual_of_the_gauge_program():
    # mixed frictionless / hard / soft contacts, polyhedral and exact cones: for random
    # task wrenches v the polar program min −v·u, h(u) ≤ 1 has value −γ(v), γ from the
    # gauge program min Σ normal x, W x = v, x ∈ K solved independently; its duals, with
    # the SOC tails' signs flipped, are such weights x (W x = v, x ∈ K, Σ normal x = γ)
    import solvers
    from closure.certificates import cone_slacks
    from closure.metrics.base import MetricContext
    from closure.programs import gauge_program as _gauge_program
    from closure.programs import polar_program as _polar_program
    from closure.programs import polar_weights as _polar_weights

    rng = np.random.default_rng(8)
    p = rng.normal(size=(6, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    cs = ContactSet(p, -p, friction=[0.0, 0.5, 0.4, 0.6, 0.3, 0.7],
                    model=["frictionless", "hard", "soft", "hard", "soft", "hard"],
                    torsion=[0.0, 0.0, 0.1, 0.0, 0.2, 0.0])
    for cone in ("exact", 6):
        basis, W = MetricContext(cs, cone).basis(cone)
        polar, gauge = _polar_program(W, basis), _gauge_program(W, basis)
        for v in rng.normal(size=(3, 6)):
            dual = solvers.solve(polar.with_data(q=-v), "clarabel")
            b = gauge.b.copy()
            b[:6] = v
            primal = solvers.solve(gauge.with_data(b=b), "clarabel")
            assert primal.status.is_optimal and dual.status.is_optimal
            assert abs(-dual.objective - primal.objective) <= 1e-6 * (1 + primal.objective)
            x = _polar_weights([dual.y], basis)[0]
            assert np.allclose(W @ x, v, atol=1e-6)
            assert cone_slacks(x, basis).min() >= -1e-7
            assert abs(x[basis.normal].sum() - primal.objective) <= 1e-6 * (1 + primal.objective)


def test_task_resistance_on_shared_solvers_and_of_open_grasps():
    # grasps of one structure share a pooled polar solver: scoring a, b, a again gives the
    # values of a fresh pool; a grasp that is not closed scores 0, its zero vertices
    # certified by the rays of the unbounded polar programs (unresisted wrenches)
    from closure.metrics import task

    a, b = closed_sphere_grasps(2)
    T = cross_polytope(6, 3, 1.0)
    fresh = []
    for g in (a, b):  # each on a solver of its own
        solving.POLAR_POOL.clear()
        fresh.append(M.task_resistance(g, T, cone=8).details["per_vertex"])
    solving.POLAR_POOL.clear()
    again = [M.task_resistance(g, T, cone=8) for g in (a, b, a)]
    for got, ref in zip(again, [fresh[0], fresh[1], fresh[0]]):
        assert np.allclose(got.details["per_vertex"], ref, rtol=1e-9)
        # answered by the shared polar solver itself (a fallback would carry no bound)
        assert np.isfinite(got.details["bounds"][1])
    # two antipodal hard fingers on a sphere: no torque about their axis, never closed
    p = np.array([[1.0, 0, 0], [-1.0, 0, 0]])
    open_grasp = ContactSet(p, -p, friction=0.5)
    got = M.task_resistance(open_grasp, T, cone=8)
    assert got.value == 0.0
    zero = got.details["per_vertex"] == 0.0
    assert zero[[3, 9]].all()  # ±(torque about the x axis) cannot be resisted at all
    import solvers
    from closure.metrics.base import MetricContext

    basis, W = MetricContext(open_grasp, 8).basis(8)
    polar = programs.polar_program(W, basis)
    V = T / np.r_[np.ones(3), np.full(3, M.epsilon(open_grasp, cone=8).scale)]
    sols = [solvers.solve(polar.with_data(q=-v), "daqp") for v in V]
    t, _ = task._polar_answers(W, basis, V, sols)
    assert np.array_equal(t[zero], np.zeros(zero.sum()))  # settled by the rays alone


@pytest.mark.parametrize("cone,solver", [(8, None), (8, "clarabel"), ("exact", None)])
def test_task_resistance_scales_inversely_with_the_task(cone, solver):
    # t* = max {t : t·T ⊂ GWS}, so t*(αT) = t*(T)/α for α > 0 (the definition), however
    # small or large the task wrenches; the dual bounds scale alike and stay ordered
    cs = closed_sphere_grasps(2)[1]
    T = cross_polytope(6, 3, 1.0)
    ref = M.task_resistance(cs, T, cone=cone, solver=solver)
    for alpha in (1e-8, 1e-3, 1e4, 1e8):
        got = M.task_resistance(cs, alpha * T, cone=cone, solver=solver)
        assert got.value * alpha == pytest.approx(ref.value, rel=1e-7)
        lo, hi = got.details["bounds"]
        assert lo <= hi * (1 + 1e-6)


def test_task_resistance_leaves_programs_too_large_for_daqp_to_the_default(monkeypatch):
    # DAQP takes its programs dense; a polar program beyond its limit goes to the default
    # backend instead of failing, with the same value
    from solvers import daqp_

    cs = closed_sphere_grasps(1)[0]
    T = cross_polytope(6, 3, 1.0)
    ref = M.task_resistance(cs, T, cone=8)
    monkeypatch.setattr(daqp_, "MAX_DENSE_ENTRIES", 100)  # A of the polar LP: 32 × 6 = 192
    got = M.task_resistance(cs, T, cone=8)
    assert ref.details["backend"] == "daqp" and got.details["backend"] != "daqp"
    assert got.value == pytest.approx(ref.value, rel=1e-7)


def test_symmetric_task_sets():
    from closure.metrics.task import _symmetric

    E = np.eye(6)
    assert _symmetric(np.vstack([E, -E])) and _symmetric(np.vstack([-E, E[::-1]]))
    assert not _symmetric(np.vstack([E, -E[:5]]))
    assert not _symmetric(np.vstack([E, -E, [[1.0, 2, 3, 4, 5, 6]]]))
    assert _symmetric(np.vstack([E, -E, [[1.0, 2, 3, 4, 5, 6]], [[-1.0, -2, -3, -4, -5, -6]]]))


# ============================================================== min force
def test_min_force_for_by_hand():
    # Antipodal square, μ = 0.5, gravity (0, −1, 0) at c = 0: the fingers must supply
    # fy = 1 by friction. Torque about c: (−1)·fy1 + 1·fy2 = 0 ⇒ fy1 = fy2 = 1/2; fx:
    # c1 = c2 = c. Coulomb: 1/2 ≤ μ c ⇒ c ≥ 1/(2μ) = 1, so the smallest largest normal
    # force is 1.
    cs = examples.antipodal_square(0.5)
    got = M.min_force_for(cs, [0, -1.0, 0])
    assert abs(got.value - 1.0) <= 1e-6 and got.details["feasible"]
    # μ = 0: impossible, inf
    assert M.min_force_for(examples.antipodal_square(0.0), [0, -1.0, 0]).value == np.inf
