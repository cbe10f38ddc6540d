"""Stand-in solve functions for the benchmark harness tests (run in its child process)."""

import os
import time

from benchmarks.harness.worker import solve_task


def raising(task):
    raise RuntimeError("the solver broke")


def hanging(task):
    time.sleep(60)


def crashing(task):
    os._exit(3)


def crash_once_then_solve(task):
    """Crashes on the backend name "crash", solves otherwise."""
    if task["backend"] == "crash":
        os._exit(3)
    return solve_task(dict(task, backend="clarabel"))


def corrupting(task):
    """A real answer whose x is shifted, still claiming to be optimal."""
    answer = solve_task(task)
    answer["x"] = answer["x"] + 0.1
    return answer


def counting(task):
    """A real answer that also leaves a mark in the file named by $BENCH_COUNT."""
    with open(os.environ["BENCH_COUNT"], "a") as fh:
        fh.write(task["backend"] + "\n")
    return solve_task(task)
