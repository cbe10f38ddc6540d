"""Scale of existence and synthesis, beside their baselines, in one run.

- existence ("fingers everywhere") on 1,000 and 10,000 planar candidates
  (frictionless, on a random convex polygon) and 5,000 spatial ones (hard
  contacts μ = 0.3 on a box), beside the same margin LP built fresh in cvxpy;
- greedy on 1,000 planar candidates beside the naive GRASP loop that
  re-solves force closure for every finger (`prune_redundant` over all);
- milp on 100 and 300 planar candidates to proven optimality.

    python -m benchmarks.synthesis_scale [--naive-size 1000]
"""

from __future__ import annotations

import argparse
import time

import cvxpy as cp
import numpy as np
from scipy.spatial import ConvexHull

from benchmarks.common import machine, markdown_table
from closure import shapes, wrench_matrix
from closure.synthesis import exists_closure, prune_redundant, synthesize


def random_polygon(seed=0, points=12):
    """A random convex polygon: the hull of random points in the unit disc."""
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(points, 2))
    hull = ConvexHull(p)
    return shapes.polygon(p[hull.vertices])


def fresh_cvxpy_existence(candidates):
    W = wrench_matrix(candidates, "exact" if candidates.dim == 2 else 8).matrix
    lam = cp.Variable(W.shape[1])
    s = cp.Variable()
    problem = cp.Problem(cp.Maximize(s), [W @ lam == 0, cp.sum(lam) == 1, lam >= s])
    problem.solve(solver="CLARABEL")
    return problem.value


def timed(fn):
    start = time.perf_counter()
    value = fn()
    return time.perf_counter() - start, value


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--naive-size", type=int, default=1000)
    args = parser.parse_args(argv)
    print(f"machine: {machine()}\n")
    poly = random_polygon(0)
    box = shapes.box([2.0, 1.5, 1.0])
    rows = []
    for label, cands, cone in (
            ("existence, 1,000 planar frictionless", poly.sample_boundary(n=1000), "exact"),
            ("existence, 10,000 planar frictionless", poly.sample_boundary(n=10000), "exact"),
            ("existence, 5,000 spatial hard μ=0.3 (SOCP)",
             box.sample_boundary(n=5000, friction=0.3), "exact"),
            ("existence, 5,000 spatial hard μ=0.3 (8 edges)",
             box.sample_boundary(n=5000, friction=0.3), 8)):
        exists_closure(cands[:50], cone=cone)
        t, res = timed(lambda: exists_closure(cands, cone=cone))
        t_cvx, _ = timed(lambda: fresh_cvxpy_existence(cands)) if cone != "exact" or \
            cands.dim == 2 else (float("nan"), None)
        rows.append((label, f"{t:.3f}", res.result.backend, str(res.exists),
                     "—" if np.isnan(t_cvx) else f"{t_cvx:.3f} (fresh cvxpy LP)",
                     "—" if np.isnan(t_cvx) else f"{t_cvx / t:.1f}x"))
    cands = poly.sample_boundary(n=args.naive_size)
    t_greedy, syn = timed(lambda: synthesize(cands, "greedy"))
    t_naive, (naive, tests) = timed(lambda: prune_redundant(cands))
    rows.append((f"greedy, {len(cands)} planar frictionless", f"{t_greedy:.3f}",
                 f"{len(syn)} fingers, {syn.solves} LPs", str(syn.found),
                 f"{t_naive:.3f} (naive: {tests} closure tests, {naive.size} fingers)",
                 f"{t_naive / t_greedy:.0f}x"))
    for size in (100, 300):
        cands = poly.sample_boundary(n=size)
        t_milp, syn = timed(lambda: synthesize(cands, "milp", time_limit=60))
        t_g, g = timed(lambda: synthesize(cands, "greedy"))
        rows.append((f"milp, {size} planar frictionless", f"{t_milp:.3f}",
                     f"{len(syn)} fingers, optimal={syn.optimal}", str(syn.found),
                     f"{t_g:.3f} (greedy: {len(g)} fingers)", "—"))
    cands = shapes.box([1.0, 1.0]).sample_boundary(n=100, friction=0.5)
    t_milp, syn = timed(lambda: synthesize(cands, "milp", time_limit=60))
    rows.append(("milp, 100 on a square, μ=0.5", f"{t_milp:.3f}",
                 f"{len(syn)} fingers, optimal={syn.optimal}", str(syn.found), "—", "—"))
    print(markdown_table(("task", "seconds", "answer", "found", "baseline seconds",
                          "speed-up"), rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
