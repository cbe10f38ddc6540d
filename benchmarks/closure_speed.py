"""Speed of `force_closure` against the bare solver call and a fresh cvxpy problem.

For random 3D grasps of 4 hard contacts (μ = 0.5) with 8-edge cones (LP) and
exact cones (SOCP), and random planar frictionless grasps of 4 contacts (the
null-space fast path), prints the median time per call of:

- ``force_closure`` (validation, wrench matrix, program build, solve,
  certificate check),
- the bare solver call inside it (`Solution.solve_time`; with Clarabel the
  grasps of one structure share a pooled solver, so this is Clarabel's data
  update and solve, its setup being paid once per structure),
- the same test written directly as a fresh cvxpy problem and solved with
  the same solver.

Rows marked "numpy path" are the same calls with the compiled arithmetic of
`closure.kernels` switched off (as without numba, or with CLOSURE_JIT=0).
The first call of a process compiles that kernel, or loads it from numba's
disk cache; both are timed in fresh processes with an empty cache directory.

    python -m benchmarks.closure_speed [--grasps 50]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import cvxpy as cp

import solvers
from benchmarks.common import (
    machine,
    markdown_table,
    random_planar_frictionless,
    random_spatial_grasp,
)
from closure import force_closure, kernels, wrench_matrix

_FIRST_CALL = """
import time
from benchmarks.common import random_spatial_grasp
from closure import force_closure
g = random_spatial_grasp(4, 0.5, seed=0)
t0 = time.perf_counter()
force_closure(g, cone=8)
print(time.perf_counter() - t0)
"""


def first_call_seconds():
    """Seconds of the first force_closure of a process: compiling, then loading the cache."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        run = [sys.executable, "-c", _FIRST_CALL]
        return [float(subprocess.run(run, env=env, capture_output=True, text=True, check=True)
                      .stdout.split()[-1]) for _ in range(2)]


def cvxpy_closure(contacts, cone, solver):
    """The margin test written by hand in cvxpy, built fresh every call."""
    mu = contacts.friction
    if cone == "exact":
        G = wrench_matrix(contacts, "exact").matrix
        k = len(contacts)
        f = cp.Variable((k, 3))
        s = cp.Variable()
        cons = [G @ cp.vec(f.T, order="F") == 0, cp.sum(f[:, 0]) == 1]
        cons += [cp.SOC(mu[i] * (f[i, 0] - s), f[i, 1:]) for i in range(k)]
    else:
        W = wrench_matrix(contacts, cone).matrix
        lam = cp.Variable(W.shape[1])
        s = cp.Variable()
        cons = [W @ lam == 0, cp.sum(lam) == 1, lam >= s]
    problem = cp.Problem(cp.Maximize(s), cons)
    problem.solve(solver=solver)
    return problem.value


def timed(fn, items, repeat):
    per_item = []
    for item in items:
        fn(item)
        ts = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            fn(item)
            ts.append(time.perf_counter() - t0)
        per_item.append(statistics.median(ts))
    return statistics.median(per_item)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grasps", type=int, default=50)
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args(argv)
    print(f"machine: {machine()}\n")
    spatial = [random_spatial_grasp(4, 0.5, seed=s) for s in range(args.grasps)]
    planar = [random_planar_frictionless(4, seed=s) for s in range(args.grasps)]
    rows = []
    from solvers.highs_ import silence_banner

    silence_banner()
    cases = [("3D, 4 hard, 8 edges (LP)", spatial, 8, "clarabel", "CLARABEL"),
             ("3D, 4 hard, 8 edges (LP)", spatial, 8, "highs", "HIGHS"),
             ("3D, 4 hard, exact (SOCP)", spatial, "exact", "clarabel", "CLARABEL")]
    if "qpsolvers:daqp" in solvers.available_backends():
        cases.insert(2, ("3D, 4 hard, 8 edges (LP)", spatial, 8, "qpsolvers:daqp", "DAQP"))
    if kernels.enabled():
        cases += [("3D, 4 hard, 8 edges (LP)", spatial, 8, "numpy", "CLARABEL"),
                  ("3D, 4 hard, exact (SOCP)", spatial, "exact", "numpy", "CLARABEL")]
    for label, grasps, cone, backend, cvx_solver in cases:
        numpy_path = backend == "numpy"
        previous = kernels.set_enabled(not numpy_path and kernels.enabled())
        if numpy_path:
            backend = "clarabel"
        results = [force_closure(g, cone=cone, solver=backend) for g in grasps]
        t_call = timed(lambda g: force_closure(g, cone=cone, solver=backend), grasps, args.repeat)
        bare = statistics.median(r.solution.solve_time for r in
                                 (force_closure(g, cone=cone, solver=backend) for g in grasps)
                                 if r.solution is not None)
        t_cvx = timed(lambda g: cvxpy_closure(g, cone, cvx_solver), grasps[:10],
                      max(3, args.repeat // 5))
        kernels.set_enabled(previous)
        closed = sum(r.closed for r in results)
        name = f"{backend} (numpy path)" if numpy_path else backend
        rows.append((label, name, f"{t_call * 1e6:.0f}", f"{bare * 1e6:.0f}",
                     f"{t_call / bare:.2f}", f"{t_cvx * 1e6:.0f} ({cvx_solver})",
                     f"{t_cvx / t_call:.0f}x", f"{closed}/{len(grasps)}"))
    t_fast = timed(lambda g: force_closure(g), planar, args.repeat)
    t_cvx = timed(lambda g: cvxpy_closure(g, 8, "HIGHS"), planar[:10], max(3, args.repeat // 5))
    closed = sum(force_closure(g).closed for g in planar)
    rows.append(("2D, 4 frictionless (null space)", "nullspace", f"{t_fast * 1e6:.0f}", "—",
                 "—", f"{t_cvx * 1e6:.0f} (HIGHS)", f"{t_cvx / t_fast:.0f}x",
                 f"{closed}/{len(planar)}"))
    print(markdown_table(("grasps", "backend", "force_closure µs", "bare solver µs",
                          "call / bare", "fresh cvxpy µs", "speed-up vs cvxpy", "closed"), rows))
    if kernels.enabled():
        compile_s, cached_s = first_call_seconds()
        print(f"\nfirst force_closure of a process (numba imported, kernel compiled): "
              f"{compile_s:.2f} s; with the kernel in numba's disk cache: {cached_s:.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
