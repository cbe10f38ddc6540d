"""The benchmark run: every (instance, backend, settings), in a child process, into the CSV."""

from __future__ import annotations

import fnmatch
import json
import math
import os
import sys
import time
from dataclasses import replace
from datetime import UTC, datetime

import solvers

from .families import FAMILIES
from .results import ResultsFile, key
from .settings import SETTINGS, Settings, backend_options
from .validation import decision_of, validate
from .worker import Worker, solve_task

#: backends left out unless named: "cvxpy" is cvxpy choosing its own solver,
#: the same run as one of the cvxpy:SOLVER backends
ALIASES = ("cvxpy",)
FAILED_BY_TIME = ("killed", "time_limit")
#: seconds per solve of a --quick run
QUICK_TIME_LIMIT = 2.0


def backends_for(kind, patterns=None):
    """Installed backends for a program class, filtered by glob patterns."""
    names = [b for b, kinds in solvers.available_backends().items()
             if kind in {k.value for k in kinds}]
    if patterns:
        return [b for b in names if any(fnmatch.fnmatch(b, p) for p in patterns)]
    return [b for b in names if b not in ALIASES]


def reference_of(instance):
    """The reference answer: status, optimal value and decision.

    The value comes from Clarabel (HiGHS for a MILP), validated at 1e-7; the
    decision from the closure API itself where the instance has one (with its
    own re-checked certificate), else from that solve.
    """
    program = instance.program
    order = ("highs", "scipy") if program.kind.value == "MILP" else ("clarabel", "highs", "scs")
    check = Settings("reference", None, 1e-7, 1e-7, math.inf)
    for backend in order:
        try:
            sol = solvers.solve(program, backend)
        except solvers.SolverError:
            continue
        if sol.status.is_optimal and sol.x is not None:
            ref = dict(status="optimal", objective=float(sol.objective),
                       decision=decision_of(instance.question, program, sol.x, False, 1e-7,
                                            instance.full_rank))
        elif sol.status.is_infeasible:
            ref = dict(status="infeasible", objective=math.nan,
                       decision=decision_of(instance.question, program, None, True, 0.0))
        else:
            continue
        answer = dict(status=sol.status.value, x=sol.x, y=sol.y, runtime=0.0)
        if not validate(instance, ref, answer, check)["success"]:
            continue
        if instance.reference is not None:
            ref["decision"] = instance.reference()
        return ref
    raise RuntimeError(f"no reference answer for {instance.name}")


class _Progress:
    def __init__(self, total, enabled):
        self.bar = None
        if enabled:
            try:
                from tqdm import tqdm

                self.bar = tqdm(total=total, unit="run", file=sys.stderr, dynamic_ncols=True)
            except ImportError:
                self.bar = None
        self.total, self.done, self.enabled = total, 0, enabled

    def step(self, label):
        self.done += 1
        if self.bar is not None:
            self.bar.set_description(label[:48])
            self.bar.update(1)
        elif self.enabled:
            print(f"\r[{self.done}/{self.total}] {label[:60]:60s}", end="", file=sys.stderr)

    def close(self):
        if self.bar is not None:
            self.bar.close()
        elif self.enabled:
            print(file=sys.stderr)


def plan(families=None, settings=None, backends=None, quick=False, sizes=None):
    """The runs to make: (family, instances, settings names, backends) per family."""
    chosen = families or list(FAMILIES)
    unknown = [f for f in chosen if f not in FAMILIES]
    if unknown:
        raise ValueError(f"families: unknown {unknown}; known: {sorted(FAMILIES)}")
    names = settings or (["default"] if quick else list(SETTINGS))
    bad = [s for s in names if s not in SETTINGS]
    if bad:
        raise ValueError(f"settings: unknown {bad}; known: {list(SETTINGS)}")
    if backends:
        installed = list(solvers.available_backends())
        unmatched = [p for p in backends if not any(fnmatch.fnmatch(b, p) for b in installed)]
        if unmatched:
            raise ValueError(f"backends: no installed backend matches {unmatched}; "
                             f"installed: {', '.join(installed)}")
    out = []
    for name in chosen:
        family = FAMILIES[name]
        out.append((family, list(family.instances(quick=quick, sizes=sizes)), names,
                    backends_for(family.kind, backends)))
    return out


def run(path, families=None, settings=None, backends=None, quick=False, rerun=False,
        time_limit=None, sizes=None, resolve=True, progress=True, solve=solve_task):
    """Measure every missing row and append it to the CSV at `path`.

    Returns the number of rows written. A backend that timed out at one size
    of a family is not run at larger sizes (those rows are failures with
    status "skipped", charged the time limit like any failure).
    """
    store = ResultsFile(path)
    work = plan(families, settings, backends, quick, sizes)
    wanted = {(inst.name, b, s) for _, insts, names, bs in work for inst in insts
              for b in bs for s in names}
    if rerun:
        store.drop(wanted)
    done = {key(r): r for r in store.rows()}
    bar = _Progress(sum(1 for k in wanted if k not in done), progress)
    written = 0
    started = time.time()
    with Worker(solve) as worker:
        for family, instances, names, backends_ in work:
            refs = _References(instances)
            for setting in names:
                cfg = SETTINGS[setting]
                cfg = replace(cfg, time_limit=float(
                    time_limit or (QUICK_TIME_LIMIT if quick else cfg.time_limit)))
                for backend in backends_:
                    timed_out_at = None
                    for inst in instances:
                        row = done.get((inst.name, backend, setting))
                        if row is None:
                            row = _measure(worker, family, inst, backend, cfg, refs, resolve,
                                           timed_out_at)
                            store.append(row)
                            written += 1
                            bar.step(f"{family.name} {backend} {setting}")
                        if timed_out_at is None and (row["status"] in FAILED_BY_TIME
                                                     or row["runtime"] > cfg.time_limit):
                            timed_out_at = inst.size
    bar.close()
    _log_run(path, started, written)
    return written


class _References(dict):
    """Reference answers of a family's instances, computed when first needed."""

    def __init__(self, instances):
        super().__init__()
        self.by_size = {}
        for inst in instances:
            self.by_size.setdefault(inst.size, []).append(inst)

    def of(self, inst):
        if inst.name not in self:
            self[inst.name] = reference_of(inst)
        return self[inst.name]

    def sibling(self, inst):
        """The next seed of the same size (same pattern), or None."""
        same = self.by_size[inst.size]
        return None if len(same) < 2 else same[(same.index(inst) + 1) % len(same)]


def _measure(worker, family, inst, backend, cfg, refs, resolve, timed_out_at):
    """One row: run the task in the worker (unless skipped) and validate it."""
    ref = refs.of(inst)
    options, missing = backend_options(backend, family.kind, cfg, cfg.time_limit)
    row = dict(problem=inst.name, family=inst.family, size=inst.size, seed=inst.seed,
               kind=inst.program.kind.value, backend=backend, settings=cfg.name,
               reference_decision=ref["decision"], time_limit=cfg.time_limit,
               missing_options=" ".join(missing))
    if timed_out_at is not None and inst.size > timed_out_at:
        row.update(status="skipped", runtime=math.inf, found=False, success=False,
                   reason=f"timed out at size {timed_out_at}")
        return row
    sibling = refs.sibling(inst) if resolve else None
    answer = worker.run(dict(program=inst.program, backend=backend, options=options,
                             sibling=None if sibling is None else sibling.program),
                        cfg.time_limit)
    row.update(status=answer.get("status", ""), runtime=answer.get("runtime", math.nan),
               build_time=answer.get("build_time"), solve_time=answer.get("solve_time"),
               iterations=answer.get("iterations"), error=answer.get("error", ""))
    row.update(validate(inst, ref, answer, cfg))
    if sibling is not None and "resolve_status" in answer:
        again = validate(sibling, refs.of(sibling), dict(
            status=answer["resolve_status"], x=answer.get("resolve_x"),
            y=answer.get("resolve_y"), runtime=answer["resolve_time"]), cfg)
        if answer.get("resolve_error"):
            row["error"] = (row["error"] + " re-solve: " + answer["resolve_error"]).strip()
        row.update(resolve_time=answer["resolve_time"], resolve_status=answer["resolve_status"],
                   resolve_success=again["success"])
    return row


def _log_run(path, started, written):
    log = os.path.splitext(os.fspath(path))[0] + ".runs.json"
    runs = []
    if os.path.exists(log):
        with open(log) as fh:
            runs = json.load(fh)
    runs.append(dict(command="python -m benchmarks " + " ".join(sys.argv[1:]),
                     started=datetime.fromtimestamp(started, UTC).isoformat(
                         timespec="seconds"),
                     seconds=round(time.time() - started, 1), rows=written))
    with open(log, "w") as fh:
        json.dump(runs, fh, indent=1)
