"""Many grasps at once: `evaluate_many` on any `concurrent.futures.Executor`.

>>> from closure.batch import evaluate_many, to_arrays          # doctest: +SKIP
>>> rows = evaluate_many(grasps, metrics=("epsilon", "margin"), cone=8,
...                      executor=ProcessPoolExecutor(4))       # doctest: +SKIP
>>> table = to_arrays(rows)         # {"index": ..., "epsilon": ..., "margin": ..., "error": ...}
>>> pandas.DataFrame(rows)          # the same table, if pandas is your tool  # doctest: +SKIP

Rows, not exceptions
    One row (a dict) per grasp, in input order: ``"index"`` (the grasp's
    position in the input), one float per metric, and ``"error"``: None, or
    ``"ValueError: ..."`` when evaluating that grasp raised. A failed row has
    NaN for every metric, and never costs the other rows. When a whole chunk
    fails (a grasp that cannot be pickled; a Dask task lost), its grasps are
    retried one per task while the executor still works, and whatever still
    fails is reported in its own row; when the executor itself is broken (a
    worker died: ``BrokenProcessPool``) every grasp not yet done carries that
    error. A metric that the evaluator leaves out of one row is NaN there.
    Errors in the *arguments* (not iterable, chunksize 0, a keyword the
    evaluator does not take, an unknown metric name, an evaluator that cannot
    be pickled for a process pool) raise a ValueError naming the argument,
    before any work is sent.

Executors
    ``executor=None`` evaluates in this process, one grasp after the other.
    Any `concurrent.futures.Executor` works: a ``ProcessPoolExecutor``, a
    Dask cluster through ``Client(...).get_executor()``, or a
    ``ThreadPoolExecutor`` (little gain: the metrics hold the GIL most of
    the time). An int n is a
    shortcut for ``process_pool(n)``, created and shut down inside the call.
    An executor you pass stays open (it is yours).

Chunks
    Grasps travel in chunks, many per task, so that pickling and task
    overhead are paid per chunk. Default size: ceil(n / (4 · workers)),
    clipped to [1, 100]: four chunks per worker balance the load, keep the
    progress bar moving and lose little to a dead worker, and 100 grasps
    already amortise the cost of a task, on a process pool and on Dask. A
    chunk of plain `ContactSet`s of one dimension is sent as one set of
    concatenated numpy arrays (smaller and faster to pickle than the
    ContactSet objects) and rebuilt, read-only, in the worker. At most
    4 · workers chunks are in flight at once, so a long input is not all
    queued (or, with Dask, all shipped) at the start.

Start method of `process_pool`
    "forkserver" by default. Throughput is the same for every start method;
    start-up is not. fork is the fastest to start, but it copies the parent
    with its threads (HiGHS's pool, which solvers/highs_.py resets in
    children; tqdm's monitor; a Dask client's event loop) and whatever locks
    they hold (Python 3.12 warns about it, and 3.14 does not default to it); spawn pays
    a full start for every pool (each worker imports numpy, scipy, the
    solvers and numba, and loads the compiled kernel of `closure.kernels`
    from numba's disk cache); forkserver pays that once per process, its
    server importing closure, closure.metrics, the solver backends and the
    kernel, then little per pool, and never forks a threaded parent.
    Measured tables in benchmarks/README.md, "batch_speed".

Progress
    A tqdm bar on stderr (a plain counter line when tqdm is missing) when
    ``progress=True``, or when ``progress=None`` and there are more than
    1000 grasps and stderr is a terminal.

Worker functions are module-level, so they pickle by reference; numpy,
tqdm, Dask and closure.metrics are imported only when used.
"""

from __future__ import annotations

import concurrent.futures as cf
import inspect
import math
import operator
import sys
from collections.abc import Callable, Iterable, Mapping
from typing import TYPE_CHECKING

from .workers import (
    DEFAULT_START_METHOD,
    PROGRESS_THRESHOLD,
    collect_rows,
    column_order,
    default_chunksize,
    default_evaluator,
    describe_error,
    evaluate_one,
    process_pool,
    progress_bar,
    run_chunks,
    worker_count,
)

if TYPE_CHECKING:
    import numpy as np

    from ..contacts import ContactSet

__all__ = ["evaluate_many", "to_arrays", "process_pool", "default_chunksize", "worker_count",
           "DEFAULT_START_METHOD"]


def to_arrays(rows: Iterable[Mapping[str, object]]) -> dict[str, np.ndarray]:
    """The rows of `evaluate_many` as a dict of numpy arrays, one per column.

    "index": int64; each metric: float64 (NaN where a row has none);
    "error": an object array of None or the message. Columns are ordered as
    in the rows (first seen first). Empty rows give {"index": int64[0],
    "error": object[0]}.
    """
    import numpy as np

    rows = list(rows)
    keys = column_order(rows)
    out = {}
    for key in keys:
        if key == "index":
            out[key] = np.array([r.get(key, -1) for r in rows], dtype=np.int64)
        elif key == "error":
            out[key] = np.array([r.get(key) for r in rows] + [None], dtype=object)[:-1]
        else:
            column = [r.get(key, math.nan) for r in rows]
            try:
                out[key] = np.array(column, dtype=float)
            except (TypeError, ValueError):  # a non-numeric metric: keep it as objects
                out[key] = np.array(column + [None], dtype=object)[:-1]
    return out


def evaluate_many(grasps: Iterable[ContactSet], metrics: str | Iterable[str] | None = None,
                  executor: cf.Executor | int | None = None, chunksize: int | None = None,
                  progress: bool | None = None,
                  evaluate: Callable[..., Mapping[str, float]] | None = None,
                  **kwargs: object) -> list[dict[str, object]]:
    """Evaluate metrics of many grasps, serially or on an executor; one row per grasp.

    Parameters
    ----------
    grasps : iterable of ContactSet
        Consumed once (a generator is fine). A single ContactSet is refused:
        wrap it in a list.
    metrics : sequence of str, optional
        Passed to the evaluator as ``metrics=``; None: the evaluator's default.
    executor : concurrent.futures.Executor, int or None
        None: in this process. An int n: ``process_pool(n)``, shut down on
        return. Any executor with ``submit`` (ProcessPoolExecutor, a Dask
        ``Client.get_executor()``); it is left open.
    chunksize : int >= 1, optional
        Grasps per task; default `default_chunksize(len(grasps), workers)`.
    progress : bool or None
        True: a bar on stderr; False: none; None: a bar when there are more
        than 1000 grasps and stderr is a terminal.
    evaluate : callable, optional
        ``evaluate(contacts, metrics=..., **kwargs) -> dict[str, float]``;
        default `closure.metrics.evaluate`. Must be picklable (module-level)
        for a process executor.
    **kwargs
        Passed to the evaluator (cone, center, scale, task_vertices, wrench,
        solver ...), the same for every grasp.

    Returns
    -------
    list of dict
        In input order: ``{"index": i, <metric>: float, ..., "error": None | str}``.
        Every row has the same keys; a failed grasp has NaN metrics and its
        error as ``"ExceptionType: message"``. `to_arrays` turns the rows
        into columns.
    """
    grasps = _check_grasps(grasps)
    chunksize = _check_chunksize(chunksize)
    if progress is not None and not isinstance(progress, bool):
        raise ValueError(f"progress must be True, False or None, got {progress!r}")
    call = _call_kwargs(metrics, kwargs)
    expected = _check_evaluator(evaluate, call)
    owned = False
    if executor is not None and not isinstance(executor, cf.Executor):
        if isinstance(executor, bool) or not (
                isinstance(executor, int) or callable(getattr(executor, "submit", None))):
            raise ValueError("executor must be None, an int (number of processes) or a "
                             f"concurrent.futures.Executor, got {type(executor).__name__}")
        if isinstance(executor, int):
            if executor < 1:
                raise ValueError("executor must be an int >= 1 (number of processes), "
                                 f"got {executor}")
            owned = True
    if owned or isinstance(executor, cf.ProcessPoolExecutor):
        _check_picklable(evaluate, call)
    if owned:
        executor = process_pool(executor)
    n = len(grasps)
    if n == 0:
        if owned:
            executor.shutdown()
        return []
    workers = worker_count(executor)
    if chunksize is None:
        chunksize = default_chunksize(n, workers)
    show = progress if progress is not None else (n > PROGRESS_THRESHOLD and _stderr_is_tty())
    bar = progress_bar(n) if show else None
    try:
        if executor is None:
            results = []
            for g in grasps:
                results.append(evaluate_one(g, evaluate, call))
                if bar is not None:
                    bar.update(1)
        else:
            results = run_chunks(executor, grasps, chunksize, evaluate, call, workers, bar)
    finally:
        if bar is not None:
            bar.close()
        if owned:
            executor.shutdown(wait=True, cancel_futures=True)
    return collect_rows(results, expected)


def _check_grasps(grasps):
    from ..contacts import ContactSet

    if isinstance(grasps, ContactSet):
        raise ValueError("grasps must be an iterable of ContactSet, got a single ContactSet "
                         "(its contacts would be taken as separate grasps): pass [contacts]")
    if (grasps is None or isinstance(grasps, (str, bytes, Mapping))
            or not isinstance(grasps, Iterable)):
        raise ValueError(f"grasps must be an iterable of ContactSet, got {type(grasps).__name__}")
    try:
        return list(grasps)
    except TypeError as exc:
        raise ValueError(f"grasps must be an iterable of ContactSet; iterating it failed: "
                         f"{exc}") from None


def _check_chunksize(chunksize):
    if chunksize is None:
        return None
    if isinstance(chunksize, bool):
        raise ValueError(f"chunksize must be None or an int >= 1, got {chunksize!r}")
    try:
        value = operator.index(chunksize)
    except TypeError:
        raise ValueError(f"chunksize must be None or an int >= 1, got {chunksize!r}") from None
    if value < 1:
        raise ValueError(f"chunksize must be None or an int >= 1, got {value}")
    return value


def _call_kwargs(metrics, kwargs):
    call = dict(kwargs)
    if metrics is not None:
        if isinstance(metrics, str):
            metrics = (metrics,)
        elif not isinstance(metrics, Iterable):
            raise ValueError(f"metrics must be a sequence of metric names, got "
                             f"{type(metrics).__name__}")
        call["metrics"] = tuple(metrics)
    return call


def _check_evaluator(evaluate, call):
    """Raise ValueError now, not in every row, for an evaluator or keywords that cannot work.

    Returns the metric names expected in the rows, as far as known (None if not)."""
    if evaluate is not None and not callable(evaluate):
        raise ValueError(f"evaluate must be a callable, got {type(evaluate).__name__}")
    fn = evaluate if evaluate is not None else default_evaluator()
    try:
        signature = inspect.signature(fn)
    except (TypeError, ValueError):  # builtins without a signature: nothing to check
        return call.get("metrics")
    try:
        signature.bind(None, **call)
    except TypeError as exc:
        name = getattr(fn, "__qualname__", repr(fn))
        raise ValueError(f"keyword arguments {sorted(call)} do not fit {name}{signature}: "
                         f"{exc}") from None
    if evaluate is None:
        return _check_metric_names(call)
    return call.get("metrics")


def _check_picklable(evaluate, call):
    """A process pool pickles the evaluator and keywords with every chunk: fail once, here."""
    import pickle

    for name, value in (("evaluate", evaluate), *sorted(call.items())):
        try:
            pickle.dumps(value)
        except Exception as exc:  # noqa: BLE001 - PicklingError, AttributeError, TypeError ...
            hint = " (a module-level function)" if name == "evaluate" else ""
            raise ValueError(f"{name} must be picklable{hint} to run on a process pool: "
                             f"{describe_error(exc)}") from None


def _check_metric_names(call):
    """The metric names of the call, checked by `closure.metrics.metric_names` before any
    work is sent (unknown names, or a metric without its input such as task_resistance
    without task_vertices, are a ValueError), with the cone and the solver name: once per
    call, not once per row."""
    from ..cones import check_cone
    from ..metrics import metric_names
    from ..solving import check_solver

    if "cone" in call:
        check_cone(call["cone"])
    check_solver(call.get("solver"))
    return tuple(metric_names(call.get("metrics"), call.get("task_vertices"), call.get("wrench")))


def _stderr_is_tty():
    try:
        return sys.stderr is not None and sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False
