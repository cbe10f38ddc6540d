"""The worker side of `evaluate_many`: process pools, chunk transport, ordered results."""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from ..errors import ClosureError

if TYPE_CHECKING:
    from ..contacts import ContactSet


#: The start method of `process_pool` (the `closure.batch` docstring says why).
DEFAULT_START_METHOD = "forkserver"
#: Grasps above which ``progress=None`` shows a bar (on a terminal).
PROGRESS_THRESHOLD = 1000
#: Largest default chunk.
MAX_CHUNK = 100
#: Chunks per worker aimed at by the default chunksize.
CHUNKS_PER_WORKER = 4
#: Chunks in flight per worker.
IN_FLIGHT_PER_WORKER = 4

_PRELOAD = ["closure", "closure.metrics", "closure.batch.warm_kernels"]




def process_pool(max_workers: int | None = None,
                 start_method: str | None = None) -> cf.ProcessPoolExecutor:
    """A ``ProcessPoolExecutor`` with the start method chosen for batch evaluation.

    start_method: None (`DEFAULT_START_METHOD`, "forkserver", falling back to
    "spawn" where the platform has no forkserver), "forkserver", "spawn" or
    "fork". With forkserver the server preloads closure, closure.metrics and
    the compiled kernel of `closure.kernels`, so each worker starts with them.
    ``max_workers`` None: the executor's default (the number of CPUs).
    """
    import multiprocessing as mp

    if max_workers is not None and (isinstance(max_workers, bool)
                                    or not isinstance(max_workers, int) or max_workers < 1):
        raise ValueError(f"max_workers must be None or an int >= 1, got {max_workers!r}")
    methods = mp.get_all_start_methods()
    if start_method is None:
        start_method = DEFAULT_START_METHOD if DEFAULT_START_METHOD in methods else "spawn"
    if start_method not in methods:
        raise ValueError(f"start_method must be one of {methods}, got {start_method!r}")
    ctx = mp.get_context(start_method)
    if start_method == "forkserver":
        ctx.set_forkserver_preload(preload_modules())
    return cf.ProcessPoolExecutor(max_workers=max_workers, mp_context=ctx)


def preload_modules() -> list[str]:
    """The modules the forkserver imports once: closure, closure.metrics, the kernel, backends.

    The installed direct solver backends' modules are included: their imports
    are most of a worker's start-up.
    """
    import importlib.util

    import solvers

    mods = [m for m in _PRELOAD if importlib.util.find_spec(m) is not None]
    return mods + list(solvers.backend_modules())


def worker_count(executor: cf.Executor | None) -> int:
    """How many tasks `executor` runs at once (1 for None; os.cpu_count() when unknown)."""
    if executor is None:
        return 1
    n = getattr(executor, "_max_workers", None)  # ProcessPoolExecutor, ThreadPoolExecutor
    if isinstance(n, int) and n > 0:
        return n
    client = getattr(executor, "_client", None)  # distributed.cfexecutor.ClientExecutor
    if client is not None:
        try:
            n = sum(client.nthreads().values())
        except Exception:  # noqa: BLE001 - a client that cannot answer: guess below
            n = 0
        if n > 0:
            return n
    return os.cpu_count() or 1


def default_chunksize(n: int, workers: int) -> int:
    """ceil(n / (CHUNKS_PER_WORKER · workers)), clipped to [1, MAX_CHUNK].

    Several chunks per worker balance the load; MAX_CHUNK grasps already
    amortise the cost of one task (see the `closure.batch` docstring).
    """
    return max(1, min(MAX_CHUNK, math.ceil(n / (CHUNKS_PER_WORKER * max(1, workers)))))


def default_evaluator() -> Callable[..., Mapping[str, float]]:
    """`closure.metrics.evaluate`, imported on first use (not with `closure.batch`)."""
    from ..metrics import evaluate

    return evaluate


def describe_error(exc: BaseException) -> str:
    """``"Type: message"`` (or ``"Type"`` alone) of an exception, as a row's ``"error"``."""
    message = str(exc)
    return f"{type(exc).__name__}: {message}" if message else type(exc).__name__


def evaluate_one(grasp: ContactSet, evaluate: Callable[..., Mapping[str, float]] | None,
                 call: dict[str, Any]) -> tuple[dict[str, Any] | None, str | None]:
    """(values, None) or (None, "Type: message") for one grasp; never raises an Exception."""
    try:
        fn = default_evaluator() if evaluate is None else evaluate
        values = fn(grasp, **call)
        if not isinstance(values, Mapping):
            raise TypeError(f"the evaluator must return a dict of metric values, got "
                            f"{type(values).__name__}")
        return dict(values), None
    except Exception as exc:  # noqa: BLE001 - every failure of one grasp goes in its row
        return None, describe_error(exc)


def evaluate_chunk(chunk: list | tuple, evaluate: Callable[..., Mapping[str, float]] | None,
                   call: dict[str, Any]) -> list[tuple[dict[str, Any] | None, str | None]]:
    """Worker task: a chunk (grasps, or `pack_chunk`'s arrays) → list of (values, error)."""
    if isinstance(chunk, tuple) and chunk and chunk[0] == _PACKED:
        chunk = unpack_chunk(chunk)
    return [evaluate_one(g, evaluate, call) for g in chunk]


_PACKED = "closure.batch:packed-contacts:v1"


def pack_chunk(grasps: list) -> list | tuple:
    """A chunk of plain ContactSets of one dimension as concatenated arrays (else the list).

    The arrays pickle smaller and faster than the ContactSet objects;
    `unpack_chunk` rebuilds the sets in the worker.
    """
    from ..contacts import ContactSet

    if not grasps or any(type(g) is not ContactSet for g in grasps):
        return grasps
    dim = grasps[0].dim
    if any(g.dim != dim for g in grasps):
        return grasps
    import numpy as np

    counts = np.array([len(g) for g in grasps], dtype=np.int64)
    centers = np.full((len(grasps), dim), np.nan)
    has_center = np.zeros(len(grasps), dtype=bool)
    for i, g in enumerate(grasps):
        if g.center is not None:
            centers[i], has_center[i] = g.center, True
    scales = np.array([np.nan if g.scale is None else g.scale for g in grasps])
    cat = [np.concatenate([getattr(g, a) for g in grasps]) for a in
           ("points", "normals", "friction", "torsion", "model_codes")]
    return (_PACKED, counts, *cat, centers, has_center, scales)


def unpack_chunk(packed: tuple) -> list[ContactSet]:
    """The ContactSets of a `pack_chunk` tuple, read-only, with their center and scale."""
    import numpy as np

    from ..contacts import ContactSet

    _, counts, points, normals, friction, torsion, model, centers, has_center, scales = packed
    ends = np.cumsum(counts)
    out = []
    start = 0
    for i, end in enumerate(ends.tolist()):
        center = centers[i].copy() if has_center[i] else None
        if center is not None:
            center.flags.writeable = False
        scale = None if np.isnan(scales[i]) else float(scales[i])
        sl = slice(start, end)
        out.append(ContactSet._from_arrays(points[sl], normals[sl], friction[sl], torsion[sl],
                                           model[sl], center, scale))
        start = end
    return out


def run_chunks(executor: cf.Executor, grasps: Sequence[ContactSet], chunksize: int,
               evaluate: Callable[..., Mapping[str, float]] | None, call: dict[str, Any],
               workers: int, bar: Any) -> list[tuple[dict[str, Any] | None, str | None]]:
    """(values, error) of every grasp, in input order, evaluated chunk by chunk on `executor`.

    At most IN_FLIGHT_PER_WORKER · workers chunks are pending at once. A
    chunk that fails as a whole while the executor still works is retried one
    grasp per task, so that only the guilty grasp fails; when the executor is
    broken every grasp not yet done gets its error. ``bar`` (or None) is
    advanced as chunks finish.
    """
    n = len(grasps)
    results = [None] * n
    starts = list(range(0, n, chunksize))
    limit = max(2, IN_FLIGHT_PER_WORKER * workers)
    pending = {}  # future -> (start, stop)
    retry = []    # chunks that failed as a whole while the executor still works

    def fail(start, stop, error):
        for i in range(start, stop):
            results[i] = (None, error)
        if bar is not None:
            bar.update(stop - start)

    def submit(start, stop):
        chunk = grasps[start:stop]
        try:
            future = executor.submit(evaluate_chunk, pack_chunk(chunk), evaluate, call)
        except Exception as exc:  # noqa: BLE001 - a broken or shut-down executor, unpicklable work
            fail(start, stop, describe_error(exc))
            return
        pending[future] = (start, stop)

    def collect(done):
        for future in done:
            start, stop = pending.pop(future)
            try:
                out = future.result()
                if not isinstance(out, list) or len(out) != stop - start:
                    raise ClosureError(f"worker returned {type(out).__name__} for a chunk of "
                                       f"{stop - start} grasps")
            except Exception as exc:  # noqa: BLE001 - the whole chunk failed
                if stop - start > 1 and not isinstance(exc, cf.BrokenExecutor):
                    retry.append((start, stop))
                else:
                    fail(start, stop, describe_error(exc))
                continue
            results[start:stop] = out
            if bar is not None:
                bar.update(stop - start)

    queue = [(s, min(s + chunksize, n)) for s in starts]
    queue.reverse()
    try:
        while queue or pending or retry:
            if retry:  # one grasp per task, so that only the guilty grasp fails
                for start, stop in retry:
                    queue.extend((i, i + 1) for i in range(stop - 1, start - 1, -1))
                retry.clear()
            while queue and len(pending) < limit:
                submit(*queue.pop())
            if pending:
                done, _ = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
                collect(done)
    except BaseException:
        for future in pending:
            future.cancel()
        raise
    return results


def collect_rows(results: Sequence[tuple[dict[str, Any] | None, str | None]],
                 expected: Sequence[str] | None) -> list[dict[str, Any]]:
    """The rows of `evaluate_many` from (values, error) pairs: every row with the same keys.

    The metric names are those of the values in order of first appearance
    (``expected`` when no grasp succeeded); a row without a metric has NaN.
    """
    names = {}
    for values, _ in results:
        if values is not None:
            for key in values:
                names.setdefault(key, None)
    if not names and expected:  # nothing succeeded: the names the evaluator would give
        for m in expected:
            if isinstance(m, str):
                names.setdefault(m, None)
    names.pop("index", None)
    names.pop("error", None)
    names = list(names)
    nan = math.nan
    rows = []
    for i, (values, error) in enumerate(results):
        row = {"index": i}
        if values is None:
            row.update((k, nan) for k in names)
        else:
            row.update((k, values.get(k, nan)) for k in names)
        row["error"] = error
        rows.append(row)
    return rows


def column_order(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """The columns of `to_arrays`: "index", the keys in order of first appearance, "error"."""
    keys = {"index": None}
    for r in rows:
        for k in r:
            keys.setdefault(k, None)
    keys.pop("error", None)
    keys["error"] = None
    return list(keys)


def progress_bar(total: int) -> Any:
    """A tqdm bar of ``total`` grasps on stderr, or a plain counter line without tqdm.

    Either has ``update(k)`` and ``close()``.
    """
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return _CounterLine(total)
    return tqdm(total=total, desc="evaluate_many", unit="grasp", file=sys.stderr,
                dynamic_ncols=True, smoothing=0.1)


class _CounterLine:
    """The progress bar when tqdm is not installed: "evaluate_many: i/n grasps" on stderr."""

    def __init__(self, total: int) -> None:
        self.total, self.n, self._last = total, 0, 0.0
        self._write()

    def update(self, k: int) -> None:
        self.n += k
        now = time.monotonic()
        if now - self._last > 0.5 or self.n >= self.total:
            self._write()

    def _write(self) -> None:
        self._last = time.monotonic()
        try:
            sys.stderr.write(f"\revaluate_many: {self.n}/{self.total} grasps")
            sys.stderr.flush()
        except (AttributeError, ValueError, OSError):
            pass

    def close(self) -> None:
        try:
            sys.stderr.write("\n")
            sys.stderr.flush()
        except (AttributeError, ValueError, OSError):
            pass
