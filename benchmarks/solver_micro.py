"""Micro-benchmark of the solver layer on the small programs of closure tests.

Prints, for a 7-row × 33-column LP (the margin LP of 4 hard contacts with 8
edges in 3D) and a small SOCP (the same grasp with exact cones), the median
time per solve of every installed backend, the part spent outside the
solver (translation and result assembly), and the same program solved
through a fresh cvxpy problem.

    python -m benchmarks.solver_micro [--repeat 200]
"""

from __future__ import annotations

import argparse
import statistics
import time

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
                         f"{outside * 1e6:.1f}", f"{100 * outside / total:.0f}%",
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
        print(markdown_table(("backend", "median µs/solve", "in solver µs", "outside µs",
                              "outside share", "answer"), rows))
        print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
