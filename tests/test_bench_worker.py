"""benchmarks.harness.worker: a backend that raises, hangs or dies is a recorded failure."""

import numpy as np
import pytest

from benchmarks.harness import worker as worker_module
from benchmarks.harness.worker import Worker
from closure import ContactSet
from closure.export import force_closure_program

import bench_fakes

PROGRAM = force_closure_program(ContactSet([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], friction=0.5))


def task(backend="clarabel", sibling=None):
    return dict(program=PROGRAM, backend=backend, options={}, sibling=sibling)


def test_a_real_solve_comes_back_with_its_timings():
    with Worker() as w:
        answer = w.run(task(sibling=PROGRAM), time_limit=10)
    assert answer["status"] == "optimal" and answer["runtime"] > 0
    assert answer["resolve_status"] == "optimal" and answer["resolve_time"] > 0
    np.testing.assert_allclose(answer["x"], answer["resolve_x"], atol=1e-7)


def test_a_raising_backend_is_an_error_with_its_message():
    with Worker(bench_fakes.raising) as w:
        answer = w.run(task(), time_limit=10)
    assert answer["status"] == "error" and "the solver broke" in answer["error"]


def test_a_hanging_backend_is_killed_after_its_time_limit(monkeypatch):
    monkeypatch.setattr(worker_module, "GRACE", 0.5)
    with Worker(bench_fakes.hanging) as w:
        answer = w.run(task(), time_limit=0.5)
    assert answer["status"] == "killed" and answer["runtime"] == float("inf")


def test_a_dying_backend_is_a_crash_and_the_next_task_gets_a_new_process():
    with Worker(bench_fakes.crash_once_then_solve) as w:
        crashed = w.run(task("crash"), time_limit=10)
        after = w.run(task(), time_limit=10)
    assert crashed["status"] == "crashed" and "exit code 3" in crashed["error"]
    assert after["status"] == "optimal"


@pytest.mark.parametrize("solve", [bench_fakes.raising, bench_fakes.crashing])
def test_failures_do_not_leave_processes_behind(solve):
    w = Worker(solve)
    w.run(task(), time_limit=10)
    w.stop()
    assert w._proc is None
