"""Solver comparison over every closure program: ``python -m benchmarks run|report|list``.

    python -m benchmarks run [--quick] [--family F ...] [--backend GLOB ...]
                             [--settings S ...] [--rerun] [--results CSV]
    python -m benchmarks report [--results CSV] [--out MD]
    python -m benchmarks list

The single-purpose scripts (``python -m benchmarks.closure_speed`` ...) are
the speed measurements of the issues; this is the comparison harness
(``benchmarks/harness``), described in benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import os
import sys

RESULTS = os.path.join(os.path.dirname(__file__), "results")


def _default_results(quick):
    return os.path.join(RESULTS, "quick.csv" if quick else "results.csv")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m benchmarks",
                                     description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="measure the missing rows and append them to the CSV")
    run.add_argument("--quick", action="store_true",
                     help="small sizes, 2 seeds, default settings (a few minutes)")
    run.add_argument("--family", action="append", help="a family name (repeatable)")
    run.add_argument("--backend", action="append", help="a backend name or glob (repeatable)")
    run.add_argument("--settings", action="append", help="default, low, mid, high (repeatable)")
    run.add_argument("--size", action="append", type=int, help="only these sizes")
    run.add_argument("--time-limit", type=float, help="seconds per solve (default 10)")
    run.add_argument("--rerun", action="store_true", help="measure again the rows the CSV has")
    run.add_argument("--no-resolve", action="store_true", help="skip the re-solve timing")
    run.add_argument("--results", help="the CSV (default benchmarks/results/results.csv, "
                                       "quick.csv with --quick)")
    run.add_argument("--no-progress", action="store_true")
    report = sub.add_parser("report", help="write the markdown report and its plots")
    report.add_argument("--results", help="the CSV (default benchmarks/results/results.csv)")
    report.add_argument("--out", help="the report (default: REPORT.md beside results.csv, "
                                      "<name>_REPORT.md beside another CSV)")
    sub.add_parser("list", help="the families and the backends that would run")
    args = parser.parse_args(argv)

    if args.command == "run":
        from .harness.run import run as run_all

        path = args.results or _default_results(args.quick)
        try:
            written = run_all(path, args.family, args.settings, args.backend, args.quick,
                              args.rerun, args.time_limit, args.size, not args.no_resolve,
                              not args.no_progress)
        except ValueError as exc:
            parser.error(str(exc))
        print(f"{written} rows written to {path}")
    elif args.command == "report":
        from .harness.report import write_report

        path = args.results or _default_results(False)
        out = write_report(path, args.out)
        print(f"report written to {out}")
    else:
        from .harness.families import FAMILIES
        from .harness.run import backends_for

        for family in FAMILIES.values():
            print(f"{family.name:26s} {family.kind:7s} sizes {list(family.sizes)} "
                  f"(quick {list(family.quick_sizes)}), {family.seeds} seeds: "
                  f"{', '.join(backends_for(family.kind))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
