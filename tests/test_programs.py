"""Tests of closure.programs: the margin, equilibrium and separating programs.

Each program is solved through `solvers.solve` directly and its value is
compared with a value derived by hand.
"""

import numpy as np

import solvers
from closure import ContactSet, examples
from closure.cones import cone_basis
from closure.programs import equilibrium_program, margin_program, separating_program
from closure.wrenches import basis_wrenches, reference
from solvers import SOC, NonNeg, ProgramClass, Zero

from closure_checks import cube_seven_misplaced, generator_wrenches


def build(cs, cone="exact", center=None, scale=None):
    c, rho = reference(cs, center, scale)
    basis = cone_basis(cs, cone)
    return basis_wrenches(cs, basis, c, rho), basis, c, rho


def antipodal(mu):
    return ContactSet([[-1.0, 0.0], [1.0, 0.0]], [[1.0, 0.0], [-1.0, 0.0]], friction=mu)


# ----------------------------------------------------------------- margin program
def test_margin_program_structure_lp():
    W, basis, _, _ = build(antipodal(0.5))
    prog = margin_program(W, basis)
    N = W.shape[1]
    assert prog.kind == ProgramClass.LP
    assert prog.n == N + 1 and prog.m == 3 + 1 + N
    assert list(prog.cones) == [Zero(4), NonNeg(N)]
    # maximise s: q = −e_s
    assert np.allclose(prog.q, np.r_[np.zeros(N), -1.0])


def test_margin_program_structure_socp():
    W, basis, _, _ = build(examples.sphere_three(0.5), "exact")
    prog = margin_program(W, basis)
    assert prog.kind == ProgramClass.SOCP
    assert list(prog.cones) == [Zero(7), SOC(3), SOC(3), SOC(3)]


def test_margin_of_antipodal_square_is_one_quarter():
    # Edges (W columns, c = 0, ρ = 1): contact 1 at (−1, 0), n = (1, 0), t = (0, 1):
    # e1 = (1, .5, −.5), e2 = (1, −.5, .5); contact 2 at (1, 0), n = (−1, 0), t = (0, −1):
    # e3 = (−1, −.5, −.5), e4 = (−1, .5, .5). W λ = 0 gives
    #   fx: λ1 + λ2 = λ3 + λ4;  fy: λ1 − λ2 = λ3 − λ4;  τ: λ2 − λ1 = λ3 − λ4,
    # so λ1 = λ2 = λ3 = λ4, and Σλ = 1 makes each 1/4: the only feasible point,
    # so s* = 1/4.
    W, basis, _, _ = build(antipodal(0.5))
    sol = solvers.solve(margin_program(W, basis))
    assert sol.status.is_optimal
    N = W.shape[1]
    assert np.isclose(sol.x[N], 0.25, atol=1e-7)
    assert np.allclose(sol.x[:N], 0.25, atol=1e-6)


def test_margin_of_sphere_three():
    # Exact cones: Σ cᵢ = 1 and s ≤ cᵢ − ‖(aᵢ, bᵢ)‖ ≤ cᵢ, so s ≤ 1/3; the squeeze
    # cᵢ = 1/3, t = 0 balances (Σ nᵢ = 0, each nᵢ passes through the centre), so s* = 1/3.
    W, basis, _, _ = build(examples.sphere_three(0.5), "exact")
    sol = solvers.solve(margin_program(W, basis), "clarabel")
    assert np.isclose(sol.x[-1], 1.0 / 3.0, atol=1e-6)
    # 8 edges: 24 weights λ ≥ s with Σλ = 1, so s ≤ 1/24; all λ = 1/24 gives each
    # contact n/3 (the ring Σ_j (cos θ_j u + sin θ_j v) vanishes): balanced, s* = 1/24.
    W, basis, _, _ = build(examples.sphere_three(0.5), 8)
    sol = solvers.solve(margin_program(W, basis))
    assert np.isclose(sol.x[-1], 1.0 / 24.0, atol=1e-7)


def test_margin_dual_gives_unresisted_wrench():
    # Seven frictionless contacts on the cube whose only null vector is
    # (0, 0, 0, 0, 1, 1, 2) (derived in closure_checks.cube_seven_misplaced): s* = 0,
    # not closed. The
    # duals of the first d_w rows are u with Wᵀu = y_K − s*·e ≥ 0 (docs/conventions.md).
    cs = cube_seven_misplaced()
    W, basis, _, _ = build(cs)
    sol = solvers.solve(margin_program(W, basis), "clarabel")
    assert abs(sol.x[-1]) < 1e-6
    u = sol.y[:6] / np.linalg.norm(sol.y[:6])
    assert (W.T @ u).min() > -1e-6


# ------------------------------------------------------------ equilibrium program
def test_equilibrium_program_kinds():
    W, basis, _, _ = build(antipodal(0.5))
    w = np.array([0.0, -1.0, 0.0])
    assert equilibrium_program(W, basis, w).kind == ProgramClass.LP
    assert equilibrium_program(W, basis, w, "max_normal", 2).kind == ProgramClass.LP
    assert equilibrium_program(W, basis, w, "sum_squares", 2).kind == ProgramClass.QP
    W3, b3, _, _ = build(examples.sphere_three(0.5))
    w3 = np.zeros(6)
    assert equilibrium_program(W3, b3, w3).kind == ProgramClass.SOCP
    assert equilibrium_program(W3, b3, w3, "max_normal", 3).kind == ProgramClass.SOCP
    assert equilibrium_program(W3, b3, w3, "sum_squares", 3).kind == ProgramClass.QPSOC


def test_equilibrium_program_max_normal_by_hand():
    # Square held by the antipodal pair with μ = 0.5 under w = (0, −1, 0) about c = 0:
    # Σf = (0, 1), torques −f1y + f2y = 0 ⇒ f1y = f2y = 1/2; friction needs
    # 1/2 ≤ μ N ⇒ N ≥ 1: min max normal force = 1.
    W, basis, _, _ = build(antipodal(0.5), center=[0.0, 0.0], scale=1.0)
    prog = equilibrium_program(W, basis, np.array([0.0, -1.0, 0.0]), "max_normal", 2)
    sol = solvers.solve(prog)
    assert sol.status.is_optimal
    assert np.isclose(sol.objective, 1.0, atol=1e-6)


def test_equilibrium_program_sum_squares_by_hand():
    # Same grasp: Σ‖fᵢ‖² = 2 N² + 2 (1/2)², minimal at N = 1: value 2.5.
    W, basis, _, _ = build(antipodal(0.5), center=[0.0, 0.0], scale=1.0)
    prog = equilibrium_program(W, basis, np.array([0.0, -1.0, 0.0]), "sum_squares", 2)
    sol = solvers.solve(prog, "clarabel")
    assert sol.status.is_optimal
    assert np.isclose(sol.objective, 2.5, atol=1e-6)


def test_equilibrium_program_infeasible_farkas():
    # Frictionless pair: no tangential force at all; the load (0, −1, 0) cannot
    # be balanced. Farkas: u = y[:3] with Wᵀu ≥ 0 and uᵀw > 0.
    W, basis, _, _ = build(antipodal(0.0))
    w = np.array([0.0, -1.0, 0.0])
    sol = solvers.solve(equilibrium_program(W, basis, w), "clarabel")
    assert sol.status.is_infeasible
    u = sol.y[:3]
    assert u @ w > 0
    assert (W.T @ u).min() > -1e-8 * np.linalg.norm(u)


# ------------------------------------------------------------- separating program
def test_separating_program_not_closed_and_closed():
    # not closed (cube_seven_misplaced: full rank, s* = 0): a direction with value < 0 exists
    W, basis, c, rho = build(cube_seven_misplaced())
    sol = solvers.solve(separating_program(W, basis))
    assert sol.status.is_optimal and sol.objective < -1e-6
    u = sol.x / np.linalg.norm(sol.x)
    G = generator_wrenches(cube_seven_misplaced(), "exact", c, rho)
    assert (u @ G).min() > -1e-7
    # closed: only u = 0, optimum 0
    W, basis, _, _ = build(antipodal(0.5))
    sol = solvers.solve(separating_program(W, basis))
    assert sol.status.is_optimal and abs(sol.objective) < 1e-7
    assert np.allclose(sol.x, 0.0, atol=1e-6)


def test_sum_squares_hessian_pattern_is_structural():
    # P = 2 FᵀF has exact zeros between a contact's cone axes only up to rounding, so
    # its pattern must not depend on the numbers: every pair of one contact's columns
    # (3 × 3 per exact hard contact here), for any grasp of the same size
    patterns = set()
    for seed in range(6):
        rng = np.random.default_rng(seed)
        p = rng.normal(size=(4, 3))
        contacts = ContactSet(p, -p, friction=0.5)
        basis = cone_basis(contacts, "exact")
        c, rho = reference(contacts)
        W = basis_wrenches(contacts, basis, c, rho)
        P = equilibrium_program(W, basis, np.zeros(6), "sum_squares").P
        patterns.add((P.indices.tobytes(), P.indptr.tobytes()))
        assert P.nnz == 4 * 3 * 3
        F = np.zeros((12, basis.size))
        for j in range(basis.size):
            F[3 * basis.owner[j]: 3 * basis.owner[j] + 3, j] = basis.forces[j]
        np.testing.assert_allclose(P.toarray(), 2 * F.T @ F, atol=1e-14)
    assert len(patterns) == 1


# ----------------------------------------------------------------- actuated joints (chains)
def test_equilibrium_program_rows_with_actuators_by_hand():
    # Variables z = (x, τ, t). The program's rows, A z + s = b with s in the cones, must be
    #   W x + E τ + w = 0                         (Zero, d_w rows)
    #   x ∈ K                                      (−x + s = 0: the cone rows)
    #   τ_j ≤ T_j and −τ_j ≤ T_j for finite T_j    (NonNeg)
    #   Σ_{columns of contact i} normal_j x_j − t ≤ 0   ("max_normal", NonNeg)
    from closure.programs import equilibrium_program

    W, basis, _, _ = build(antipodal(0.5))
    d_w, N = W.shape
    E = np.array([[0.0, 1.0], [1.0, 0.0], [0.0, 0.0]])
    T = np.array([2.0, np.inf])
    w = np.array([0.1, -0.2, 0.3])
    prog = equilibrium_program(W, basis, w, "max_normal", 2, actuators=E, torque_bounds=T)
    rng = np.random.default_rng(0)
    x, tau, t = rng.normal(size=N), rng.normal(size=2), rng.normal()
    Az = prog.A @ np.r_[x, tau, t]
    assert prog.n == N + 2 + 1 and prog.m == d_w + N + 2 + 2
    assert np.allclose(Az[:d_w], W @ x + E @ tau) and np.allclose(prog.b[:d_w], -w)
    assert np.allclose(Az[d_w:d_w + N], -x) and np.allclose(prog.b[d_w:d_w + N], 0.0)
    # one bounded torque (T_0 = 2): two rows ±τ_0 ≤ 2
    assert np.allclose(Az[d_w + N:d_w + N + 2], [tau[0], -tau[0]])
    assert np.allclose(prog.b[d_w + N:d_w + N + 2], [2.0, 2.0])
    normal_sums = np.bincount(basis.owner, weights=x * basis.normal, minlength=2)
    assert np.allclose(Az[d_w + N + 2:], normal_sums - t)
    assert np.allclose(prog.q, np.r_[np.zeros(N + 2), 1.0])


def test_chain_equilibrium_program_is_the_equilibrium_program_with_joint_columns():
    # a two-body chain: the actuated joint's generalized force is the unit vector of its row
    # (row 3 + k for joint k), and an unbounded actuator adds no bound rows
    from closure.programs import actuator_columns, chain_equilibrium_program, equilibrium_program

    E = actuator_columns(5, np.array([False, True]))
    assert E.shape == (5, 1) and np.array_equal(E.toarray()[:, 0], [0, 0, 0, 0, 1])
    W, basis, _, _ = build(antipodal(0.5))
    G = np.vstack([W, rng_rows(2, W.shape[1])])
    load = np.arange(5.0)
    chain = chain_equilibrium_program(G, basis, load, np.array([False, True]), np.array([np.inf]))
    body = equilibrium_program(G, basis, load, actuators=E, torque_bounds=[np.inf])
    assert chain.m == body.m == 5 + W.shape[1]
    assert (chain.A != body.A).nnz == 0 and np.array_equal(chain.b, body.b)


def rng_rows(k, n):
    return np.random.default_rng(1).normal(size=(k, n))


def test_chain_margin_program_drops_the_free_rows():
    from closure.programs import chain_margin_program

    W, basis, _, _ = build(antipodal(0.5))
    G = np.vstack([W, rng_rows(2, W.shape[1])])
    prog = chain_margin_program(G, basis, free_rows=[4])
    want = margin_program(G[:4], basis)
    assert (prog.A != want.A).nnz == 0 and np.array_equal(prog.b, want.b)
