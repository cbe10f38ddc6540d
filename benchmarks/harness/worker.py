"""Solves in a child process, so that a crash or a hang of one backend is only a failure.

`Worker` keeps one child process (multiprocessing, "spawn": nothing of the
parent's solver state is inherited) and sends it one task at a time. A task
that does not answer within its wall-clock limit gets the child killed and
is recorded as ``killed``; a child that dies is recorded as
``crashed``; an exception inside the solve is recorded as ``error`` with its
message. The next task starts a new child.
"""

from __future__ import annotations

import math
import multiprocessing as mp
import time
import traceback

import numpy as np

#: backends this process has solved with once (imports, first-call set-up), before timing
_WARM = set()

#: the largest program (columns) solved untimed to warm a backend up
WARM_UP_SIZE = 2000

#: seconds a child gets beyond the task's time limit, at least (start-up, translation);
#: otherwise half the limit
GRACE = 1.0


def solve_task(task):
    """Cold solve, then (with a sibling) a re-solve of new data on a prepared solver.

    ``task``: program, backend, options, sibling (a program of the same
    structure, or None; re-solved only when the cold solve claimed an
    answer). A backend's first task in this process is solved once untimed
    first when it is small (imports and first-call set-up are not its cost). Returns plain data:
    status, x, y, objective, runtime
    (wall seconds of `solvers.solve`), build_time, solve_time, iterations;
    and resolve_status, resolve_x, resolve_y, resolve_time when re-solved.
    """
    import solvers

    program, backend, options = task["program"], task["backend"], task["options"]
    if backend not in _WARM and program.n <= WARM_UP_SIZE:
        solvers.solve(program, backend, **options)
        _WARM.add(backend)
    start = time.perf_counter()
    sol = solvers.solve(program, backend, **options)
    out = dict(runtime=time.perf_counter() - start, **_plain(sol))
    sibling = task.get("sibling")
    if sibling is not None and sol.status.value in ("optimal", "infeasible", "unbounded"):
        try:
            prepared = solvers.prepare(program, backend, **options)
            prepared.solve()
            start = time.perf_counter()
            again = prepared.solve(q=sibling.q, A=sibling.A, b=sibling.b, P=sibling.P)
        except (ValueError, solvers.SolverError) as exc:
            out.update(resolve_status="error", resolve_time=math.nan,
                       resolve_error=f"{type(exc).__name__}: {exc}"[:300])
            return out
        out["resolve_time"] = time.perf_counter() - start
        out.update({f"resolve_{k}": v for k, v in _plain(again).items()
                    if k in ("status", "x", "y")})
    return out


def _plain(sol):
    return dict(status=sol.status.value, x=_array(sol.x), y=_array(sol.y),
                objective=float(sol.objective), build_time=float(sol.build_time),
                solve_time=float(sol.solve_time), iterations=sol.iterations)


def _array(v):
    return None if v is None else np.asarray(v, dtype=float)


def _serve(conn, solve):
    while True:
        try:
            task = conn.recv()
        except EOFError:
            return
        if task is None:
            return
        try:
            answer = solve(task)
        except BaseException as exc:  # a backend's failure of any kind is data
            answer = dict(status="error", error=f"{type(exc).__name__}: {exc}"[:500],
                          traceback=traceback.format_exc(limit=3))
        conn.send(answer)


class Worker:
    """One child process answering tasks with ``solve`` (a picklable function)."""

    def __init__(self, solve=solve_task, context="spawn"):
        self.solve, self._ctx = solve, mp.get_context(context)
        self._proc = self._conn = None

    def _start(self):
        parent, child = self._ctx.Pipe()
        self._proc = self._ctx.Process(target=_serve, args=(child, self.solve), daemon=True)
        self._proc.start()
        child.close()
        self._conn = parent

    def run(self, task, time_limit):
        """The answer to `task`, or a failure record after 1.5 × time_limit seconds.

        (At least GRACE seconds more than the time limit.)
        """
        if self._proc is None or not self._proc.is_alive():
            self._start()
        wall = time_limit + max(GRACE, 0.5 * time_limit)
        start = time.perf_counter()
        try:
            self._conn.send(task)
            if self._conn.poll(wall):
                return self._conn.recv()
            self.stop(kill=True)
            return dict(status="killed", runtime=math.inf,
                        error=f"no answer within {wall:g} s: killed")
        except (EOFError, BrokenPipeError, ConnectionResetError, OSError):
            self._proc.join(timeout=5)
            code = self._proc.exitcode
            self.stop(kill=True)
            return dict(status="crashed", runtime=time.perf_counter() - start,
                        error=f"the solver process died (exit code {code})")

    def stop(self, kill=False):
        if self._proc is None:
            return
        if kill:
            self._proc.kill()
        else:
            try:
                self._conn.send(None)
            except (BrokenPipeError, OSError):
                pass
        self._proc.join(timeout=5)
        if self._proc.is_alive():
            self._proc.kill()
            self._proc.join()
        self._conn.close()
        self._proc = self._conn = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()
