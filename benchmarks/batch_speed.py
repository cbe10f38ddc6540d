"""Grasps per second of `closure.batch.evaluate_many` against the serial loop.

Random 3D grasps of 4 hard contacts (μ = 0.5) scored with 8-edge cones on
the epsilon metric and the LP metrics of `closure.metrics` (margin,
task_resistance on the cross-polytope, min_force_for of unit gravity).
Measured:

- the plain serial loop ``[evaluate(g, ...) for g in grasps]``;
- ``evaluate_many`` with ``executor=None`` (its own overhead);
- ``evaluate_many`` on 2 processes: `process_pool` with each start method
  (forkserver, the default; fork; spawn), counting the pool's start-up and,
  separately, on a warm pool; on a Dask LocalCluster of 2 single-thread
  worker processes (when dask[distributed] is installed);
- the chunk size, on the warm default pool, with the metrics and with an
  evaluator that does nothing (the cost of moving grasps and rows alone);
- the time from creating a pool to its first answer, per start method, for
  the first pool of the process and for a second one.

Every parallel run is checked to give exactly the serial numbers.

    python -m benchmarks.batch_speed [--grasps 10000] [--serial-grasps N] [--chunk-grasps 2000]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from benchmarks.common import machine, markdown_table
from closure import ContactSet
from closure import metrics as closure_metrics
from closure.batch import default_chunksize, evaluate_many, process_pool

WORKERS = 2
CONE = 8
#: epsilon (qhull) and the LP metrics of closure.metrics
METRICS = ("epsilon", "margin", "task_resistance", "min_force_for")


def trivial_evaluate(contacts, metrics=None, **kw):
    """No work at all: what is left of a batch run is the cost of moving grasps and rows."""
    return {"contacts": float(len(contacts))}


def metric_kwargs(names):
    kw = {"cone": CONE}
    if "task_resistance" in names:  # the 6D cross-polytope of unit wrenches
        kw["task_vertices"] = np.vstack([np.eye(6), -np.eye(6)])
    if "min_force_for" in names:    # gravity on a unit mass along -z
        kw["wrench"] = np.array([0.0, 0.0, -1.0, 0.0, 0.0, 0.0])
    return kw


def random_grasps(n, seed=0):
    """n grasps: 4 contacts on the unit sphere, normals -p tilted at random, μ = 0.5."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        p = rng.normal(size=(4, 3))
        p /= np.linalg.norm(p, axis=1, keepdims=True)
        out.append(ContactSet(p, -p + 0.3 * rng.normal(size=(4, 3)), friction=0.5))
    return out


def same_numbers(rows, reference, names):
    for row, ref in zip(rows, reference):
        if row["error"] is not None:
            return False
        for m in names:
            a, b = row[m], ref[m]
            if not (a == b or (math.isnan(a) and math.isnan(b))):
                return False
    return len(rows) == len(reference)


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grasps", type=int, default=10_000)
    ap.add_argument("--serial-grasps", type=int, default=None,
                    help="grasps of the serial loops (default: all)")
    ap.add_argument("--chunk-grasps", type=int, default=2_000,
                    help="grasps of the chunk-size sweep and of evaluate_many(executor=None)")
    args = ap.parse_args(argv)

    evaluate, names, label = None, METRICS, ", ".join(METRICS)
    kw = metric_kwargs(names)
    fn = closure_metrics.evaluate
    n = args.grasps
    grasps = random_grasps(n)
    ns = min(n, args.serial_grasps or n)
    print(f"{n} grasps (4 hard contacts, {CONE} edges, 3D); metrics: {label}; {machine()}")

    rows_out = []

    def record(what, seconds, count, same="reference"):
        rows_out.append([what, count, f"{seconds:.2f}", f"{count / seconds:,.0f}",
                         f"{seconds / count * 1e3:.3f}", same])
        print(" | ".join(str(c) for c in rows_out[-1]), flush=True)

    for g in grasps[-50:]:  # warm-up: imports, solver set-up, caches
        fn(g, metrics=names, **kw)
    t, reference = timed(lambda: [fn(g, metrics=names, **kw) for g in grasps[:ns]])
    record("serial loop (plain Python)", t, ns)
    serial_rate = ns / t
    n1 = min(ns, args.chunk_grasps)
    t, rows = timed(lambda: evaluate_many(grasps[:n1], names, evaluate=evaluate, progress=False,
                                          **kw))
    record("evaluate_many, executor=None", t, n1,
           "yes" if same_numbers(rows, reference[:n1], names) else "NO")

    def check(rows):
        return "yes" if same_numbers(rows[:ns], reference, names) else "NO"

    startup = []
    for method in ("forkserver", "fork", "spawn"):
        t0 = time.perf_counter()
        ex = process_pool(WORKERS, start_method=method)
        evaluate_many(grasps[:2 * WORKERS], names, executor=ex, chunksize=1, evaluate=evaluate,
                      progress=False, **kw)
        first = time.perf_counter() - t0
        t, rows = timed(lambda: evaluate_many(grasps, names, executor=ex, evaluate=evaluate,
                                              progress=False, **kw))
        cold = first + t
        startup.append([method, f"{first:.2f}"])
        tag = " (default)" if method == "forkserver" else ""
        record(f"2 processes, {method}{tag}, incl. pool start", cold, n, check(rows))
        record(f"2 processes, {method}{tag}, warm pool", t, n, check(rows))
        if method == "forkserver":
            overhead = []
            for chunk in (1, 10, 100, 1000):
                tc, _ = timed(lambda: evaluate_many(grasps, executor=ex, chunksize=chunk,
                                                    evaluate=trivial_evaluate, progress=False))
                overhead.append(["2 processes, forkserver", chunk, n, f"{tc:.2f}",
                                 f"{tc / n * 1e6:.0f}"])
                print("overhead", " | ".join(str(c) for c in overhead[-1]), flush=True)
            sweep = []
            m = min(n, args.chunk_grasps)
            for chunk in sorted({1, 10, default_chunksize(n, WORKERS), 100, 1000}):
                tc, rc = timed(lambda: evaluate_many(grasps[:m], names, executor=ex,
                                                     chunksize=chunk, evaluate=evaluate,
                                                     progress=False, **kw))
                sweep.append([chunk, m, f"{tc:.2f}", f"{m / tc:,.0f}",
                              "yes" if same_numbers(rc[:min(m, ns)], reference[:min(m, ns)], names)
                              else "NO"])
                print("chunksize", " | ".join(str(c) for c in sweep[-1]), flush=True)
        ex.shutdown()
        # a second pool of the same method: forkserver's server is already running
        t0 = time.perf_counter()
        with process_pool(WORKERS, start_method=method) as ex:
            evaluate_many(grasps[:2 * WORKERS], names, executor=ex, chunksize=1, evaluate=evaluate,
                          progress=False, **kw)
        startup[-1].append(f"{time.perf_counter() - t0:.2f}")

    try:
        import distributed
    except ImportError:
        distributed = None
    if distributed is not None:
        t0 = time.perf_counter()
        cluster = distributed.LocalCluster(n_workers=WORKERS, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=40)
        client = distributed.Client(cluster)
        ex = client.get_executor()
        evaluate_many(grasps[:2 * WORKERS], names, executor=ex, chunksize=1, evaluate=evaluate,
                      progress=False, **kw)
        first = time.perf_counter() - t0
        startup.append(["Dask LocalCluster", f"{first:.2f}", "—"])
        t, rows = timed(lambda: evaluate_many(grasps, names, executor=ex, evaluate=evaluate,
                                              progress=False, **kw))
        record("Dask LocalCluster, 2 workers (warm)", t, n, check(rows))
        for chunk in (1, 10, 100, 1000):
            tc, _ = timed(lambda: evaluate_many(grasps, executor=ex, chunksize=chunk,
                                                evaluate=trivial_evaluate, progress=False))
            overhead.append(["Dask LocalCluster", chunk, n, f"{tc:.2f}", f"{tc / n * 1e6:.0f}"])
            print("overhead", " | ".join(str(c) for c in overhead[-1]), flush=True)
        client.close()
        cluster.close()

    header = ["run", "grasps", "wall s", "grasps/s", "ms/grasp", "same numbers as serial"]
    table = markdown_table(header, rows_out)
    chunk_table = markdown_table(["chunksize", "grasps", "wall s", "grasps/s", "same numbers"],
                                 sweep)
    overhead_table = markdown_table(["executor (warm)", "chunksize", "grasps", "wall s",
                                     "µs per grasp"], overhead)
    start_table = markdown_table(["2 workers", "first pool: s to first answer",
                                  "second pool: s to first answer"], startup)
    best = max(float(r[3].replace(",", "")) for r in rows_out if r[0].startswith("2 processes")
               and "warm" in r[0])
    print()
    print(table)
    print()
    print(chunk_table)
    print()
    print(start_table)
    print()
    print(overhead_table)
    print(f"\nbest warm 2-process rate / serial loop: {best / serial_rate:.2f}x")
    return table, chunk_table, start_table, overhead_table, label, best / serial_rate


if __name__ == "__main__":
    main()
