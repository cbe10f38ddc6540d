"""The `closure` command: `closure demo`, `closure backends`."""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence


def _demo(args: argparse.Namespace) -> int:
    import solvers

    from .analysis import force_closure
    from .examples import catalog

    if args.solver is not None:
        try:
            solvers.get_backend(args.solver)
        except solvers.SolverError as exc:
            print(f"closure demo: --solver: {exc}", file=sys.stderr)
            return 2
    rows = []
    for name, contacts, cone in catalog():
        try:
            result = force_closure(contacts, cone=cone, solver=args.solver)
        except solvers.SolverError:
            rows.append((name, f"{contacts.dim}D", str(len(contacts)), str(cone), "—", "—",
                         f"n/a: {args.solver} cannot solve it", "—"))
            continue
        times = []
        for _ in range(5):
            start = time.perf_counter()
            force_closure(contacts, cone=cone, solver=args.solver)
            times.append(time.perf_counter() - start)
        elapsed = sorted(times)[2]
        rows.append((name, f"{contacts.dim}D", str(len(contacts)), str(cone),
                     "yes" if result.closed else "no", f"{result.margin:.4g}", result.backend,
                     f"{elapsed * 1e3:.2f}"))
    header = ("grasp", "dim", "k", "cone", "closed", "margin", "solver", "ms")
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(len(header))]
    line = "  ".join(h.ljust(w) for h, w in zip(header, widths))
    print(line)
    print("-" * len(line))
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)))
    print("\nms: median of 5 calls after a first one. margin: the force-closure program's "
          "value s*; nan where the wrench matrix is rank deficient\n(decided by its SVD, "
          "solver 'rank'); 'nullspace': decided without a solver.")
    return 0


def _backends(args: argparse.Namespace) -> int:
    import solvers

    for name, classes in solvers.available_backends().items():
        print(f"{name:24s} {', '.join(sorted(map(str, classes)))}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the `closure` command line; returns the exit status.

    ``closure demo [--solver NAME]`` decides force closure of the textbook
    grasps of `closure.examples.catalog` and prints the margin, the backend
    that answered and the median time of a call; ``closure backends`` lists
    the installed solver backends and the program classes each solves.
    ``argv`` defaults to ``sys.argv[1:]``.
    """
    parser = argparse.ArgumentParser(prog="closure", description="Grasp and fixture closure.")
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="analyse the built-in textbook grasps")
    demo.add_argument("--solver", default=None, help="backend name (see `closure backends`)")
    demo.set_defaults(func=_demo)
    backends = sub.add_parser("backends", help="list installed solver backends")
    backends.set_defaults(func=_backends)
    args = parser.parse_args(argv)
    return args.func(args)  # 0, or 2 for a bad argument (argparse's own status for usage)


if __name__ == "__main__":
    sys.exit(main())
