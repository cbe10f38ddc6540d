"""Micro-benchmark of the solver layer on the small programs of closure tests.

Prints, for a 7-row × 33-column LP (the margin LP of 4 hard contacts with 8
edges in 3D) and a small SOCP (the same grasp with exact cones), the median
time per solve of every installed backend, the time inside the solver's own
calls, the translation time measured inside the backend (`build_time`:
building the solver's input and the `Solution`), the difference total −
solver (translation plus dispatch, noisy when the solver's own time varies),
and the same program solved through a fresh cvxpy problem.

    python -m benchmarks.solver_micro [--repeat 200] [--scaling]
"""

from __future__ import annotations

import argparse
import statistics

import solvers
from benchmarks.common import machine, markdown_table, median_time, random_spatial_grasp


def closure_programs():
    from closure.cones import cone_basis
    from closure.programs import margin_program
    from closure.wrenches import basis_wrenches, reference

    grasp = random_spatial_grasp(4, 0.5, seed=1)
    c, rho = reference(grasp)
    out = {}
    for label, cone in (("LP 7x33 (4 hard contacts, 8 edges)", 8),
                        ("SOCP (4 hard contacts, exact)", "exact")):
        basis = cone_basis(grasp, cone)
        out[label] = margin_program(basis_wrenches(grasp, basis, c, rho), basis)
    return out


def planar_margin_lp(k, seed=0):
    """The margin LP of k hard contacts (μ = 0.3) on an ellipse: 4 equalities, 2k columns."""
    import numpy as np

    from closure import ContactSet
    from closure.cones import cone_basis
    from closure.programs import margin_program
    from closure.wrenches import basis_wrenches, reference

    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * np.pi, k))
    grasp = ContactSet(np.c_[2 * np.cos(t), np.sin(t)], -np.c_[np.cos(t) / 2, np.sin(t)],
                       friction=0.3)
    c, rho = reference(grasp)
    basis = cone_basis(grasp, "exact")
    return margin_program(basis_wrenches(grasp, basis, c, rho), basis)


def scaling(sizes, names):
    """Median-of-3 seconds per solve of the planar margin LP as it grows."""
    rows = []
    slow = set()
    for k in sizes:
        program = planar_margin_lp(k)
        row = [f"{k} contacts ({program.n} columns)"]
        for name in names:
            if name in slow:
                row.append("skipped (over 5 s at a smaller size)")
                continue
            try:
                sol = solvers.solve(program, name, time_limit=20.0)
                times = [sol.solve_time + sol.build_time]
                for _ in range(2 if k <= 500 else 0):
                    s = solvers.solve(program, name, time_limit=20.0)
                    times.append(s.solve_time + s.build_time)
                row.append(f"{statistics.median(times) * 1e3:.1f} ms ({sol.status})")
                if min(times) > 5.0:
                    slow.add(name)
            except solvers.SolverError as exc:
                row.append(f"— ({str(exc)[:30]})")
        rows.append(row)
    return markdown_table(["margin LP"] + list(names), rows)


def measure(program, name, repeat):
    sols = []

    def run():
        sols.append(solvers.solve(program, name))

    total = median_time(run, repeat=repeat)
    sols = sols[5:] or sols
    solve = statistics.median(s.solve_time for s in sols)
    build = statistics.median(s.build_time for s in sols)
    return total, solve, build, sols[-1]


def fresh_cvxpy(program, solver, repeat):
    def run():
        problem, _ = program.to_cvxpy()
        problem.solve(solver=solver)
        return problem

    return median_time(run, repeat=max(5, repeat // 10), warmup=2)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=200)
    parser.add_argument("--scaling", action="store_true",
                        help="also time the margin LP at 50 to 5,000 contacts")
    args = parser.parse_args(argv)
    print(f"machine: {machine()}\n")
    for label, program in closure_programs().items():
        rows = []
        for name, classes in solvers.available_backends().items():
            if program.kind not in classes:
                continue
            try:
                total, solve, build, sol = measure(program, name, args.repeat)
            except solvers.SolverError as exc:
                rows.append((name, "—", "—", "—", "—", f"skipped: {str(exc)[:60]}"))
                continue
            outside = total - solve
            rows.append((name, f"{total * 1e6:.0f}", f"{solve * 1e6:.0f}",
                         f"{build * 1e6:.1f}", f"{outside * 1e6:.1f}",
                         f"{sol.status}, obj {sol.objective:.6f}"))
        for solver in ("CLARABEL", "HIGHS", "SCS"):
            import cvxpy

            if solver in cvxpy.installed_solvers():
                try:
                    t = fresh_cvxpy(program, solver, args.repeat)
                except Exception as exc:  # cvxpy may not take this class with this solver
                    rows.append((f"fresh cvxpy + {solver}", "—", "—", "—", "—", str(exc)[:60]))
                    continue
                rows.append((f"fresh cvxpy + {solver}", f"{t * 1e6:.0f}", "—", "—", "—",
                             "problem built and compiled every call"))
        rows.sort(key=lambda r: float(r[1]) if r[1] != "—" else float("inf"))
        print(f"### {label}: {program}\n")
        print(markdown_table(("backend", "median µs/solve", "in solver µs", "translation µs",
                              "total − solver µs", "answer"), rows))
        print()
    if args.scaling:
        names = [n for n in ("clarabel", "highs", "qpsolvers:daqp", "scs", "osqp")
                 if n in solvers.available_backends()]
        print("### Growth: planar margin LP, every contact hard (2 edges each)\n")
        print(scaling((50, 500, 2000, 5000), names))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
