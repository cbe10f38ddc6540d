"""Speed of the quality metrics: Q1 against a Dex-Net-style qhull baseline, and the LP metrics.

For random 3D grasps of 4 hard contacts (μ = 0.5, points on the unit sphere,
inward normals) with 8-edge cones, prints the median time per grasp of:

- ``closure.metrics.epsilon`` (Q1 from qhull's facet equations, unmerged
  hull first), against
- the Dex-Net way [Mahler et al. 2016, ``PointGraspMetrics3D.ferrari_canny_L1``]
  written here: ``ConvexHull`` of the edge wrenches, a minimum-norm QP over
  all wrenches to decide whether the origin is inside, then for every facet
  (simplex) the minimum-norm point of the facet by a small QP
  (min αᵀ(FᵀF + 1e-10 I)α, α ≥ 0, Σα = 1; Dex-Net calls cvxopt, here
  qpsolvers with DAQP, or Clarabel when DAQP is missing), and the minimum
  over facets; and
- the hull alone with scipy's default options and the hyperplane formula
  min(−b) (what the unmerged first try saves);

with a check that the values agree; then the program-based metrics per grasp:
``margin`` (LP, 8 edges), ``task_resistance`` with the cross-polytope (12 polar
LPs on one prepared solver: DAQP, the default, and Clarabel; also the LP-free
``method="hull"``), ``min_force_for``
gravity (LP), their exact-cone SOCP versions, and ``evaluate`` with the
default metrics; then two alternatives to the 12 polar LPs of task_resistance:
the same on a prepared HiGHS (warm-started dual simplex, only q changes) and
one block program for all vertices (`block_task_program`, solve time only).

    python -m benchmarks.metrics_speed [--grasps 30] [--repeat 5] [--baseline-grasps N]
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings

import numpy as np
from scipy.spatial import ConvexHull

from benchmarks.common import machine, markdown_table, random_spatial_grasp
from closure import metrics as M
from closure import wrench_matrix
from closure.cones import cone_basis
from closure.programs import equilibrium_program
from closure.wrenches import basis_wrenches, reference


# ------------------------------------------------------------------ Dex-Net-style baseline
def _qp_solver():
    import qpsolvers

    return "daqp" if "daqp" in qpsolvers.available_solvers else "clarabel"


def min_norm_vector_in_facet(F, solver, wrench_regularizer=1e-10):
    """Minimum-norm point of conv(columns of F) by a QP, as Dex-Net's helper of that name."""
    import qpsolvers

    warnings.filterwarnings("ignore", message="Converted matrix")  # qpsolvers → clarabel
    n = F.shape[1]
    P = 2.0 * (F.T @ F + wrench_regularizer * np.eye(n))
    args = (P, np.zeros(n))
    kwargs = dict(G=-np.eye(n), h=np.zeros(n), A=np.ones((1, n)), b=np.ones(1))
    alpha = qpsolvers.solve_qp(*args, **kwargs, solver=solver)
    if alpha is None and solver != "clarabel":  # DAQP gives up on a few near-singular facets
        alpha = qpsolvers.solve_qp(*args, **kwargs, solver="clarabel")
    value = float(alpha @ (0.5 * P) @ alpha)
    return np.sqrt(abs(value)), alpha


def dexnet_q1(contacts, solver, m=8):
    """Q1 the way Dex-Net computes it: hull, in-hull QP, then a QP per facet."""
    G = wrench_matrix(contacts, m).matrix
    hull = ConvexHull(G.T)
    if len(hull.vertices) == 0:
        return 0.0
    min_norm_in_hull, v = min_norm_vector_in_facet(G, solver)
    if min_norm_in_hull > 1e-3:       # Dex-Net's wrench_norm_thresh
        return 0.0
    if np.sum(v > 1e-4) <= G.shape[0] - 1:  # zero on the boundary
        return 0.0
    min_dist = np.inf
    for simplex in hull.simplices:
        dist, _ = min_norm_vector_in_facet(G[:, simplex], solver)
        min_dist = min(min_dist, dist)
    return float(min_dist)


def default_hull_q1(contacts, m=8):
    """Q1 from scipy's default ConvexHull (merged facets) and min(−b), no fallbacks."""
    W = wrench_matrix(contacts, m).matrix
    h = ConvexHull(np.vstack([np.zeros(W.shape[0]), W.T]))
    q = float((-h.equations[:, -1]).min())
    return q if q > M.ZERO_TOL else 0.0


# ------------------------------------------------------------------ one program for all vertices
def block_task_program(contacts, task, cone=8):
    """max t s.t. W x_j = t v_j, Σ normal(x_j) ≤ 1, x_j ∈ K for every task vertex v_j.

    The single-program alternative to task_resistance's one gauge program
    per vertex (same value min_j 1/γ(v_j)); built directly in CSC. Variables
    (x_1 … x_k, t); rows: k·d_w equalities, k normalisations, k·N cone rows.
    """
    import scipy.sparse as sp

    from closure.programs import cone_list
    from solvers import ConicProgram, NonNeg, Zero

    basis = cone_basis(contacts, cone)
    c, rho = reference(contacts)
    W = basis_wrenches(contacts, basis, c, rho)
    V = np.array(task, dtype=float)
    V[:, 3:] /= rho
    d_w, N = W.shape
    k = V.shape[0]
    normal = basis.normal.astype(float)
    per = d_w + 2
    data = np.empty((k, N, per))
    data[:, :, :d_w] = W.T
    data[:, :, d_w] = normal
    data[:, :, d_w + 1] = -1.0
    rows = np.empty((k, N, per), dtype=np.int32)
    rows[:, :, :d_w] = np.arange(k)[:, None, None] * d_w + np.arange(d_w)
    rows[:, :, d_w] = k * d_w + np.arange(k)[:, None]
    rows[:, :, d_w + 1] = k * d_w + k + np.arange(k * N).reshape(k, N)
    indptr = np.append(np.arange(0, k * N * per + 1, per), k * N * per + k * d_w)
    m = k * (d_w + 1 + N)
    A = sp.csc_matrix((np.concatenate([data.ravel(), -V.ravel()]),
                       np.concatenate([rows.ravel(), np.arange(k * d_w, dtype=np.int32)]),
                       indptr.astype(np.int32)), shape=(m, k * N + 1))
    q = np.zeros(k * N + 1)
    q[-1] = -1.0
    b = np.zeros(m)
    b[k * d_w:k * d_w + k] = 1.0
    cones = ([Zero(k * d_w), NonNeg(k)] + cone_list(basis) * k if basis.soc_sizes
             else [Zero(k * d_w), NonNeg(k + k * N)])
    return ConicProgram(q, A, b, cones)


# ------------------------------------------------------------------ timing
def per_grasp(fn, grasps, repeat):
    """Median over grasps of the median wall time of fn(grasp) (after one warm-up call)."""
    out = []
    for g in grasps:
        fn(g)
        ts = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            fn(g)
            ts.append(time.perf_counter() - t0)
        out.append(statistics.median(ts))
    return statistics.median(out)


def ms(seconds):
    return f"{seconds * 1e3:.3f}" if seconds < 0.01 else f"{seconds * 1e3:.1f}"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grasps", type=int, default=30)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--baseline-grasps", type=int, default=None,
                        help="grasps for the slow Dex-Net-style baseline (default: all)")
    args = parser.parse_args(argv)

    grasps = [random_spatial_grasp(4, 0.5, seed) for seed in range(args.grasps)]
    qp = _qp_solver()
    ours = [M.epsilon(g).value for g in grasps]
    closed = sum(v > 0 for v in ours)
    sub = grasps[: args.baseline_grasps or len(grasps)]
    base = [dexnet_q1(g, qp) for g in sub]
    plain = [default_hull_q1(g) for g in grasps]
    diff_base = max(abs(a - b) for a, b in zip(ours, base))
    diff_plain = max(abs(a - b) for a, b in zip(ours, plain))
    facets = statistics.median(M.epsilon(g).details["facets"] for g in grasps)

    t_ours = per_grasp(M.epsilon, grasps, args.repeat)
    t_plain = per_grasp(default_hull_q1, grasps, args.repeat)
    t_base = per_grasp(lambda g: dexnet_q1(g, qp), sub, 1)

    rows = [
        ["Q1, closure.metrics.epsilon (cone=8)", ms(t_ours), "1.0x",
         f"{closed}/{len(grasps)} closed; median {facets:.0f} facets"],
        ["Q1, default ConvexHull + min(−b)", ms(t_plain), f"{t_plain / t_ours:.1f}x",
         f"max |Δ| vs ours {diff_plain:.1e}"],
        [f"Q1, Dex-Net way (hull + QP per facet, {qp})", ms(t_base), f"{t_base / t_ours:.0f}x",
         f"max |Δ| vs ours {diff_base:.1e} on {len(sub)} grasps"],
    ]

    w_gravity = np.array([0.0, 0.0, -1.0, 0.0, 0.0, 0.0])

    def cross(g):
        rho = reference(g)[1]
        t = np.vstack([np.eye(6), -np.eye(6)])
        t[:, 3:] *= rho
        return t

    tasks = {id(g): cross(g) for g in grasps}
    lp_rows = [
        ("margin (cone=8, LP)", lambda g: M.margin(g, cone=8)),
        ("task_resistance, cross-polytope (cone=8, 12 LPs, default: daqp)",
         lambda g: M.task_resistance(g, tasks[id(g)], cone=8)),
        ("task_resistance, cross-polytope (cone=8, 12 LPs, clarabel)",
         lambda g: M.task_resistance(g, tasks[id(g)], cone=8, solver="clarabel")),
        ("task_resistance, cross-polytope (cone=8, method='hull')",
         lambda g: M.task_resistance(g, tasks[id(g)], cone=8, method="hull")),
        ("min_force_for gravity (cone=8, LP)", lambda g: M.min_force_for(g, w_gravity, cone=8)),
        ("margin (exact, SOCP)", lambda g: M.margin(g, cone="exact")),
        ("task_resistance, cross-polytope (exact, 12 SOCPs)",
         lambda g: M.task_resistance(g, tasks[id(g)], cone="exact")),
        ("min_force_for gravity (exact, SOCP)",
         lambda g: M.min_force_for(g, w_gravity, cone="exact")),
        ("evaluate, default metrics (cone=8)", lambda g: M.evaluate(g, cone=8)),
    ]
    gap = 0.0  # the default (DAQP) against Clarabel, vertex by vertex
    for g in grasps:
        a = M.task_resistance(g, tasks[id(g)], cone=8).details["per_vertex"]
        b = M.task_resistance(g, tasks[id(g)], cone=8, solver="clarabel").details["per_vertex"]
        both = (a > 0) & (b > 0)
        gap = max(gap, float(np.max(np.abs(a - b)[both] / b[both], initial=0.0)))
        gap = max(gap, float(np.any((a > 0) != (b > 0))))
    notes = {"task_resistance, cross-polytope (cone=8, 12 LPs, default: daqp)":
             f"max rel Δ per vertex vs clarabel {gap:.1e}"}
    for name, fn in lp_rows:
        rows.append([name, ms(per_grasp(fn, grasps, args.repeat)), "—", notes.get(name, "")])
    # where min_force_for spends its time: the program builder of closure.equilibrium
    def build(g):
        basis = cone_basis(g, 8)
        c, rho = reference(g)
        W = basis_wrenches(g, basis, c, rho)
        return equilibrium_program(W, basis, w_gravity, "max_normal", len(g))
    rows.append(["  of which closure.programs.equilibrium_program (build only)",
                 ms(per_grasp(build, grasps, args.repeat)), "—", ""])

    # alternatives to task_resistance's 12 gauge LPs (issue 6's 0.5 ms target), same value
    import solvers

    blocks = {id(g): block_task_program(g, tasks[id(g)]) for g in grasps}
    worst = 0.0
    for g in grasps:
        ref = M.task_resistance(g, tasks[id(g)], cone=8).value
        sol = solvers.solve(blocks[id(g)], "highs")
        if ref > 0:
            worst = max(worst, abs(-sol.objective - ref) / ref)
    alt = [
        ("  task_resistance, 12 LPs on prepared HiGHS (warm-started simplex)",
         lambda g: M.task_resistance(g, tasks[id(g)], cone=8, solver="highs"), ""),
        ("  one block LP max t (12 blocks, 385 columns), solve only, clarabel",
         lambda g: solvers.solve(blocks[id(g)], "clarabel"),
         f"max rel Δ vs task_resistance {worst:.1e} (highs)"),
        ("  one block LP max t, solve only, highs",
         lambda g: solvers.solve(blocks[id(g)], "highs"), ""),
    ]
    for name, fn, note in alt:
        rows.append([name, ms(per_grasp(fn, grasps, args.repeat)), "—", note])
    print(f"Machine: {machine()}")
    print(f"Grasps: {len(grasps)} random 3D grasps, 4 hard contacts, mu = 0.5, 8 edges; "
          f"repeat {args.repeat}\n")
    print(markdown_table(["metric per grasp", "median ms", "vs ours", "notes"], rows))
    ok = diff_base <= 1e-6 and diff_plain <= 1e-9
    print(f"\nvalues agree: {ok} (Dex-Net way within 1e-6, default hull within 1e-9)")
    return rows


if __name__ == "__main__":
    main()
