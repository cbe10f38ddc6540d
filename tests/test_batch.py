"""Tests of closure.batch: `evaluate_many` serially, on process pools and on Dask.

The reference everywhere is the serial loop written in the test itself
(``[closure.metrics.evaluate(g, ...) for g in grasps]``); a parallel run must give the same
numbers (bit for bit: the same deterministic solvers run on the same floats),
in input order, with a failed grasp reported in its own row and the others
intact. Batches are small (20–200 grasps) so that the file runs in seconds;
throughput is measured by benchmarks/batch_speed.py, never asserted here.
"""

import math
import os
import pickle
import re
import sys
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

from closure import ContactSet, batch, force_closure
from closure import metrics as closure_metrics
from closure.batch import default_chunksize, evaluate_many, process_pool, to_arrays, worker_count

#: what the comparisons evaluate: closure.metrics.evaluate (evaluate_many's default) on
#: the hull metric, the LP margin and a grasp-map metric, 8-edge cones
METRICS = ("epsilon", "margin", "isotropy")
KW = {"cone": 8}
#: the LP metrics that need inputs: the 6D cross-polytope of unit wrenches, gravity on a
#: unit mass (arrays that must travel to the workers with every chunk)
LP_KW = {"cone": 8, "task_vertices": np.vstack([np.eye(6), -np.eye(6)]),
         "wrench": np.array([0.0, 0.0, -1.0, 0.0, 0.0, 0.0])}
LP_METRICS = ("margin", "task_resistance", "min_force_for")


# =============================================================== module-level (picklable)
def own_evaluate(contacts, metrics=("margin",), cone=8, solver=None, center=None, scale=None):
    """A user's own evaluator (evaluate=...), built on force_closure: margin (0 if open), closed."""
    result = force_closure(contacts, cone=cone, solver=solver, center=center, scale=scale)
    out = {}
    for m in metrics:
        if m == "margin":
            out[m] = float(result.margin) if result.closed else 0.0
        elif m == "closed":
            out[m] = float(result.closed)
        else:
            raise ValueError(f"metrics: unknown {m!r}")
    return out


def crashing_evaluate(contacts, metrics=("margin",), cone=8):
    """Kills its worker process on the grasp with friction 0.123 (a segfault, in effect)."""
    if np.isclose(contacts.friction[0], 0.123):
        os._exit(3)
    return own_evaluate(contacts, metrics, cone)


def pid_evaluate(contacts, metrics=("margin",), cone=8):
    return {"pid": float(os.getpid())}


def kernel_loaded_before_any_grasp():
    """In a fresh worker: is the compiled kernel of closure.kernels already in memory?"""
    from closure import kernels

    return kernels._compiled is not None


class Unpicklable(ContactSet):
    """A ContactSet that refuses to travel to another process."""

    __slots__ = ()

    def __reduce__(self):
        raise TypeError("this grasp cannot be pickled")


def run(grasps, **kw):
    kw.setdefault("metrics", METRICS)
    return evaluate_many(grasps, **{**KW, **kw})


def serial_reference(grasps, metrics=METRICS, **kw):
    """The plain loop: metric dicts of each grasp, evaluated here one after the other."""
    return [closure_metrics.evaluate(g, metrics=metrics, **(kw or KW)) for g in grasps]


# =============================================================== grasps
def random_grasps(n, seed=0, k=4):
    """n random 3D grasps of k hard contacts on the unit sphere, normals tilted off -p.

    The tilt makes some of them fail closure, so rows hold both zeros and positive
    margins; friction varies per grasp so that a grasp is recognisable by it.
    """
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        p = rng.normal(size=(k, 3))
        p /= np.linalg.norm(p, axis=1, keepdims=True)
        nrm = -p + 0.6 * rng.normal(size=(k, 3))
        out.append(ContactSet(p, nrm, friction=0.3 + 0.4 * rng.random()))
    return out


def planar_grasps(n, seed=1):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        t = np.sort(rng.uniform(0, 2 * np.pi, 3))
        p = np.stack([np.cos(t), np.sin(t)], axis=1)
        out.append(ContactSet(p, -p, friction=0.5, center=[0.0, 0.0], scale=1.0))
    return out


def is_error(message, start=""):
    """An error cell: "SomeError: message" (starting with `start` when given)."""
    return isinstance(message, str) and re.match(r"\w+: .", message) and message.startswith(start)


def assert_rows_match(rows, reference, names, skip=()):
    """rows[i] holds exactly the reference numbers (NaN-aware), index i and no error."""
    assert len(rows) == len(reference)
    for i, (row, ref) in enumerate(zip(rows, reference)):
        assert row["index"] == i
        if i in skip:
            continue
        assert row["error"] is None, row
        for m in names:
            same = row[m] == ref[m] or (math.isnan(row[m]) and math.isnan(ref[m]))
            assert same, (i, m, row, ref)


@pytest.fixture(scope="module")
def grasps():
    return random_grasps(60)


@pytest.fixture(scope="module")
def reference(grasps):
    return serial_reference(grasps)


@pytest.fixture(scope="module")
def pool():
    with ProcessPoolExecutor(2) as ex:
        yield ex


@pytest.fixture(scope="module")
def dask_executor():
    distributed = pytest.importorskip(
        "distributed", reason="dask[distributed] is an optional extra; install it to test batch "
                              "evaluation on a Dask cluster")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    client = distributed.Client(cluster)
    try:
        yield client.get_executor()
    finally:
        client.close()
        cluster.close()


# =============================================================== same numbers as the loop
def test_reference_has_both_kinds(reference):
    # the fixture really mixes closed and open grasps, or the comparisons prove little
    values = np.array([r["margin"] for r in reference])
    assert (values == 0).any() and (values > 0).any()


def test_serial_matches_loop(grasps, reference):
    rows = run(grasps)
    assert_rows_match(rows, reference, METRICS)
    assert list(rows[0]) == ["index", *METRICS, "error"]


def test_process_pool_matches_serial(grasps, reference, pool):
    rows = run(grasps, executor=pool)
    assert_rows_match(rows, reference, METRICS)


@pytest.mark.parametrize("chunksize", [1, 7, 1000])
def test_chunk_sizes_do_not_change_the_answer(grasps, reference, pool, chunksize):
    rows = run(grasps[:25], executor=pool, chunksize=chunksize)
    assert_rows_match(rows, reference[:25], METRICS)


def test_dask_cluster_matches_serial(grasps, reference, dask_executor):
    assert worker_count(dask_executor) == 2
    rows = run(grasps, executor=dask_executor)
    assert_rows_match(rows, reference, METRICS)


def test_dask_cluster_reports_a_broken_grasp(grasps, reference, dask_executor):
    bad = list(grasps[:20])
    bad[9] = "not a grasp"
    rows = run(bad, executor=dask_executor, chunksize=4)
    assert_rows_match(rows, reference[:20], METRICS, skip={9})
    assert is_error(rows[9]["error"])


def test_lp_metrics_with_array_inputs_on_pool_and_dask(grasps, pool, dask_executor):
    # task_vertices and wrench (numpy arrays) go to the workers with every chunk
    ref = serial_reference(grasps[:20], LP_METRICS, **LP_KW)
    for ex in (None, pool, dask_executor):
        rows = evaluate_many(grasps[:20], LP_METRICS, executor=ex, chunksize=3, **LP_KW)
        assert_rows_match(rows, ref, LP_METRICS)


def test_default_metrics_are_those_of_closure_metrics(grasps):
    rows = evaluate_many(grasps[:3])
    assert list(rows[0]) == ["index", *closure_metrics.DEFAULT_METRICS, "error"]
    ref = [closure_metrics.evaluate(g) for g in grasps[:3]]
    assert_rows_match(rows, ref, closure_metrics.DEFAULT_METRICS)


def test_default_process_pool_and_int_shortcut(grasps, reference):
    # process_pool() uses DEFAULT_START_METHOD ("forkserver" on Linux); executor=2 makes
    # one inside the call and shuts it down
    assert batch.DEFAULT_START_METHOD == "forkserver"
    with process_pool(2) as ex:
        assert ex._mp_context.get_start_method() == "forkserver"
        assert_rows_match(run(grasps[:30], executor=ex), reference[:30], METRICS)
    assert_rows_match(run(grasps[:30], executor=2), reference[:30], METRICS)


def test_thread_pool_matches_serial(grasps, reference):
    with ThreadPoolExecutor(2) as ex:
        assert_rows_match(run(grasps[:30], executor=ex), reference[:30], METRICS)


def test_input_order_is_kept(grasps, reference, pool):
    # reversed input → reversed rows; and a generator works as well as a list
    rows = run((g for g in reversed(grasps)), executor=pool, chunksize=3)
    assert_rows_match(rows, reference[::-1], METRICS)


def test_work_is_spread_over_the_workers(grasps, pool):
    rows = evaluate_many(grasps[:40], evaluate=pid_evaluate, executor=pool, chunksize=2)
    pids = {r["pid"] for r in rows}
    assert os.getpid() not in pids and 1 <= len(pids) <= 2


def test_mixed_dimensions_and_reference_points(pool):
    # planar grasps carrying center/scale between spatial ones: chunks that cannot be
    # packed into one set of arrays travel as objects, with the same answer
    gs = random_grasps(6, seed=5) + planar_grasps(6) + random_grasps(6, seed=6)
    ref = serial_reference(gs)
    assert_rows_match(run(gs, executor=pool, chunksize=5), ref, METRICS)
    assert_rows_match(run(gs, executor=pool, chunksize=6), ref, METRICS)


# =============================================================== failures stay in their row
@pytest.mark.parametrize("where", ["serial", "pool"])
def test_broken_grasp_in_the_middle(grasps, reference, pool, where):
    bad = list(grasps[:30])
    bad[13] = "not a grasp"              # evaluation raises TypeError
    bad[14] = None
    rows = run(bad, executor=pool if where == "pool" else None, chunksize=4)
    assert_rows_match(rows, reference[:30], METRICS, skip={13, 14})
    for i in (13, 14):
        assert is_error(rows[i]["error"], "ValueError: contacts must be a ContactSet"), rows[i]
        assert all(math.isnan(rows[i][m]) for m in METRICS)
        assert rows[i]["index"] == i


def test_grasp_that_cannot_be_pickled_fails_alone(grasps, reference, pool):
    # the chunk holding it fails as a whole (pickling happens in the pool's feeder);
    # its grasps are retried one per task, so only the guilty one is reported
    bad = list(grasps[:20])
    g = grasps[5]
    bad[5] = Unpicklable._from_arrays(g.points, g.normals, g.friction, g.torsion, g.model_codes)
    rows = run(bad, executor=pool, chunksize=8)
    assert_rows_match(rows, reference[:20], METRICS, skip={5})
    assert "cannot be pickled" in rows[5]["error"]


def test_evaluator_errors_and_bad_return_values():
    gs = random_grasps(5, seed=3)
    rows = evaluate_many(gs, evaluate=own_evaluate, metrics=("margin", "nonsense"))
    assert all(r["error"] == "ValueError: metrics: unknown 'nonsense'" for r in rows)
    assert all(math.isnan(r["margin"]) and math.isnan(r["nonsense"]) for r in rows)
    rows = evaluate_many(gs, evaluate=lambda c: 1.0)
    assert all(r["error"].startswith("TypeError: the evaluator must return a dict") for r in rows)
    assert list(rows[0]) == ["index", "error"]


def test_worker_crash_is_reported_per_grasp():
    # a worker dies (os._exit) on grasp 12: the pool breaks; every grasp of the chunk
    # that was running, and of chunks not yet done, carries the BrokenProcessPool
    # error; rows finished before the crash keep their numbers
    gs = random_grasps(40, seed=2)
    gs[12] = gs[12].with_friction(0.123)
    ref = [own_evaluate(g) for g in gs[:12]] + [None] + [own_evaluate(g) for g in gs[13:]]
    with ProcessPoolExecutor(2) as ex:
        rows = evaluate_many(gs, metrics=("margin",), evaluate=crashing_evaluate, executor=ex,
                             chunksize=4)
    assert len(rows) == 40 and [r["index"] for r in rows] == list(range(40))
    assert rows[12]["error"].startswith("BrokenProcessPool")
    for i in range(12, 16):                      # the chunk that held the crash
        assert rows[i]["error"].startswith("BrokenProcessPool") and math.isnan(rows[i]["margin"])
    for i, r in enumerate(rows):
        if r["error"] is None:
            assert r["margin"] == ref[i]["margin"]
        else:
            assert r["error"].startswith("BrokenProcessPool"), r


def test_everything_after_a_broken_pool_is_reported():
    gs = random_grasps(6, seed=4)
    ex = ProcessPoolExecutor(1)
    ex.submit(os._exit, 1)
    import time
    time.sleep(0.5)
    rows = evaluate_many(gs, metrics=("margin",), evaluate=own_evaluate, executor=ex,
                         chunksize=2)
    ex.shutdown()
    assert [r["index"] for r in rows] == list(range(6))
    assert all(r["error"].startswith("BrokenProcessPool") for r in rows)


# =============================================================== progress, empty input
def test_progress_bar_on_stderr(grasps, capsys):
    rows = run(grasps[:20], progress=True)
    err = capsys.readouterr().err
    assert len(rows) == 20 and "evaluate_many" in err and "20/20" in err


def test_progress_bar_on_a_pool(grasps, pool, capsys):
    run(grasps[:20], executor=pool, chunksize=5, progress=True)
    assert "20/20" in capsys.readouterr().err


def test_progress_without_tqdm(grasps, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)  # import tqdm.auto → ImportError
    run(grasps[:5], progress=True)
    assert "evaluate_many: 5/5 grasps" in capsys.readouterr().err


def test_no_progress_by_default_on_small_or_piped_runs(grasps, capsys):
    run(grasps[:5])
    run(grasps[:5], progress=False)
    assert capsys.readouterr().err == ""


def test_progress_by_default_on_long_runs_at_a_terminal(capsys, monkeypatch):
    # progress=None: a bar only above PROGRESS_THRESHOLD grasps and when stderr is a tty
    g = random_grasps(1)[0]
    monkeypatch.setattr(batch, "_stderr_is_tty", lambda: True)
    evaluate_many([g] * batch.PROGRESS_THRESHOLD, evaluate=pid_evaluate)
    assert capsys.readouterr().err == ""
    evaluate_many([g] * (batch.PROGRESS_THRESHOLD + 1), evaluate=pid_evaluate)
    long_run = batch.PROGRESS_THRESHOLD + 1
    assert f"{long_run}/{long_run}" in capsys.readouterr().err
    monkeypatch.setattr(batch, "_stderr_is_tty", lambda: False)
    evaluate_many([g] * (batch.PROGRESS_THRESHOLD + 1), evaluate=pid_evaluate)
    assert capsys.readouterr().err == ""


def test_empty_input(pool):
    assert run([]) == []
    assert run([], executor=pool) == []
    assert run(iter(())) == []
    table = to_arrays([])
    assert table["index"].shape == (0,) and table["error"].shape == (0,)


# =============================================================== tables
def test_to_arrays(grasps, reference):
    bad = list(grasps[:10])
    bad[3] = 42
    table = to_arrays(run(bad))
    assert list(table) == ["index", *METRICS, "error"]
    np.testing.assert_array_equal(table["index"], np.arange(10))
    assert table["index"].dtype == np.int64 and table["error"].dtype == object
    for m in METRICS:
        assert table[m].dtype == float
        expected = np.array([r[m] for r in reference[:10]])
        expected[3] = np.nan
        np.testing.assert_array_equal(table[m], expected)
    assert is_error(table["error"][3]) and table["error"][0] is None


def test_rows_pickle_and_are_plain(grasps):
    rows = run(grasps[:3])
    assert pickle.loads(pickle.dumps(rows)) == rows


# =============================================================== chunks and workers
def test_default_chunksize():
    # ceil(n / (4 workers·chunks)), clipped to [1, 100]
    assert default_chunksize(10_000, 2) == 100
    assert default_chunksize(200, 2) == 25
    assert default_chunksize(20, 2) == 3
    assert default_chunksize(1, 8) == 1
    assert default_chunksize(5, 0) == 2


def test_worker_count(pool):
    assert worker_count(None) == 1
    assert worker_count(pool) == 2
    with ThreadPoolExecutor(3) as ex:
        assert worker_count(ex) == 3


def test_packed_chunk_round_trip():
    # what travels for a chunk of ContactSets: concatenated arrays, rebuilt read-only
    gs = random_grasps(3) + [ContactSet(np.eye(3), -np.eye(3), friction=[0.1, 0.2, 0.3],
                                        model="soft", torsion=0.05, center=[0, 0, 0.1], scale=2.0)]
    packed = batch.workers.pack_chunk(gs)
    assert isinstance(packed, tuple)
    back = batch.workers.unpack_chunk(pickle.loads(pickle.dumps(packed)))
    assert len(back) == 4
    for a, b in zip(gs, back):
        for attr in ("points", "normals", "friction", "torsion", "model_codes"):
            np.testing.assert_array_equal(getattr(a, attr), getattr(b, attr))
            assert not getattr(b, attr).flags.writeable
        assert a.scale == b.scale
        assert (a.center is None and b.center is None) or np.array_equal(a.center, b.center)
    assert batch.workers.pack_chunk(gs + ["x"])[-1] == "x"   # not all ContactSets: sent as is
    assert batch.workers.pack_chunk(gs + planar_grasps(1))[-1].dim == 2


def test_contact_set_pickles():
    # ContactSet has __slots__; it must survive pickling for executors that send objects
    g = ContactSet(np.eye(3), -np.eye(3), friction=0.4, center=[0, 0, 0], scale=1.5)
    h = pickle.loads(pickle.dumps(g))
    for attr in ("points", "normals", "friction", "torsion", "model_codes", "center"):
        np.testing.assert_array_equal(getattr(g, attr), getattr(h, attr))
    assert h.scale == 1.5


# =============================================================== bad input
@pytest.mark.parametrize("grasps_arg", [5, None, 3.0, "grasps", {"a": 1}])
def test_grasps_not_iterable(grasps_arg):
    with pytest.raises(ValueError, match="grasps"):
        evaluate_many(grasps_arg, evaluate=own_evaluate)


def test_single_contact_set_is_refused():
    with pytest.raises(ValueError, match="grasps.*single ContactSet"):
        evaluate_many(random_grasps(1)[0], evaluate=own_evaluate)


@pytest.mark.parametrize("chunksize", [0, -3, 2.5, True, "10"])
def test_bad_chunksize(chunksize):
    with pytest.raises(ValueError, match="chunksize"):
        evaluate_many(random_grasps(2), evaluate=own_evaluate, chunksize=chunksize)


def test_chunksize_accepts_numpy_ints(grasps, reference):
    assert_rows_match(run(grasps[:5], chunksize=np.int64(2)), reference[:5], METRICS)


@pytest.mark.parametrize("kw, name", [
    ({"executor": "pool"}, "executor"),
    ({"executor": 0}, "executor"),
    ({"progress": "yes"}, "progress"),
    ({"evaluate": 3}, "evaluate"),
    ({"no_such_option": 1}, "no_such_option"),
    ({"metrics": 7}, "metrics"),
])
def test_bad_arguments_name_themselves(kw, name):
    kw.setdefault("evaluate", own_evaluate)
    with pytest.raises(ValueError, match=name):
        evaluate_many(random_grasps(2), **kw)


def test_unknown_metric_or_missing_input_raises_before_any_work(pool):
    gs = random_grasps(2)
    with pytest.raises(ValueError, match="metrics: unknown.*epsilom"):
        evaluate_many(gs, metrics=("epsilom",), executor=pool)
    with pytest.raises(ValueError, match="task_vertices"):
        evaluate_many(gs, metrics=("task_resistance",))
    with pytest.raises(ValueError, match="wrench"):
        evaluate_many(gs, metrics=("min_force_for",))


def test_all_rows_failing_keep_the_metric_columns():
    rows = run(["a", "b"])
    assert [list(r) for r in rows] == [["index", *METRICS, "error"]] * 2
    assert all(is_error(r["error"], "ValueError: contacts must be a ContactSet") for r in rows)


def test_unpicklable_evaluator_on_a_process_pool(pool):
    with pytest.raises(ValueError, match="evaluate must be picklable"):
        evaluate_many(random_grasps(2), evaluate=lambda c, **kw: {}, executor=pool)


def test_forkserver_workers_start_with_the_compiled_kernel():
    # the server preloads closure.batch.warm_kernels: workers forked from it hold the kernel
    # before their first grasp, instead of importing numba and reading its cache each
    from closure import kernels

    methods = __import__("multiprocessing").get_all_start_methods()
    if not kernels.enabled() or "forkserver" not in methods:
        pytest.skip("needs numba and the forkserver start method")
    assert "closure.batch.warm_kernels" in batch.workers.preload_modules()
    with process_pool(2, start_method="forkserver") as ex:
        assert ex.submit(kernel_loaded_before_any_grasp).result(timeout=120)
