"""REPORT.md and its plots from the results CSV.

Runtimes are compared by shifted geometric mean over the instances of a
family (qpbenchmark; Mittelmann's benchmarks use the same statistic):

    sgm(t) = exp(mean(log(tᵢ + δ))) − δ,   δ = 10 ms,

with a failed run charged the time limit, normalised so that the best
backend of the family and setting is 1.0. Every backend of a table is
compared over the same instances (those it was run on, in every table of a
family). Performance profiles (Dolan and Moré, 2002) plot, per backend, the
fraction of instances it solves within a factor θ of the fastest backend.
The tables are sorted and formatted the same way every time, so two reports
diff line by line; only the header says when and where.
"""

from __future__ import annotations

import json
import math
import os
import platform
import re
from collections import defaultdict
from datetime import UTC, datetime
from importlib import metadata

import numpy as np

from .families import FAMILIES
from .results import ResultsFile
from .settings import SETTINGS, native_table

SHIFT = 0.010
PACKAGES = ("numpy", "scipy", "clarabel", "highspy", "osqp", "scs", "qpsolvers", "daqp",
            "piqp", "proxsuite", "quadprog", "cvxpy")


def shifted_geometric_mean(values, shift=SHIFT):
    """exp(mean(log(v + shift))) − shift (nan for no values)."""
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return math.nan
    return float(np.exp(np.mean(np.log(v + shift))) - shift)


def charged_runtime(row):
    """The runtime a row counts for: its wall time when it succeeded, else the time limit."""
    limit = row["time_limit"] if row["time_limit"] == row["time_limit"] else 10.0
    if row["success"] and row["runtime"] == row["runtime"]:
        return min(row["runtime"], limit)
    return limit


def performance_profile(times, thetas):
    """ρ_b(θ) = |{p : t_pb ≤ θ · min_b t_pb}| / |P| for each column b of `times`
    (rows p; inf where b failed)."""
    best = np.min(times, axis=1, keepdims=True)
    ratio = times / best
    return np.array([[float(np.mean(ratio[:, j] <= th)) for th in thetas]
                     for j in range(times.shape[1])])


def reason_kind(reason):
    """A failure reason without its numbers: "primal residual 2e-05 > 1e-06" → "primal residual"."""
    kind = re.sub(r"\s*\(.*", "", reason or "")
    kind = re.sub(r"\s*[-+]?\d[\d.]*(e[-+]?\d+)?\s*>.*$", "", kind)
    return re.sub(r"\d+", "N", kind).strip() or "—"


def _machine():
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    memory = ""
    try:
        with open("/proc/meminfo") as fh:
            kb = int(fh.readline().split()[1])
        memory = f", {kb / 2**20:.0f} GiB"
    except (OSError, ValueError, IndexError):
        pass
    return (f"{cpu}, {os.cpu_count()} cores{memory}; {platform.system()} {platform.release()}; "
            f"Python {platform.python_version()}")


def _versions():
    out = []
    for name in PACKAGES:
        try:
            out.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            pass
    return ", ".join(out)


def _table(header, rows):
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join(":---" if i == 0 else "---:" for i in range(len(header))) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _ms(seconds):
    return "—" if not seconds == seconds else f"{seconds * 1e3:.3g}"


def _group(rows, *names):
    out = defaultdict(list)
    for r in rows:
        out[tuple(r[n] for n in names)].append(r)
    return out


def _family_section(family, rows, settings_names):
    by = _group(rows, "settings", "backend")
    backends = sorted({r["backend"] for r in rows})
    problems = sorted({r["problem"] for r in rows})
    sizes = sorted({r["size"] for r in rows})
    header = ["backend"]
    for s in settings_names:
        header += [f"{s}: success %", f"{s}: runtime (shm)"]
    header += ["fails first at size (default)"]
    sgm = {}
    complete = {}
    for s in settings_names:
        for b in backends:
            got = {r["problem"]: r for r in by.get((s, b), [])}
            complete[s, b] = len(got) == len(problems)
            if got:
                sgm[s, b] = shifted_geometric_mean([charged_runtime(got[p]) for p in sorted(got)])
    best = {s: min((sgm[s, b] for b in backends if (s, b) in sgm and complete[s, b]),
                   default=math.nan) for s in settings_names}
    table = []
    for b in backends:
        line = [f"`{b}`"]
        for s in settings_names:
            got = by.get((s, b), [])
            if not got:
                line += ["—", "—"]
                continue
            rate = 100.0 * sum(r["success"] for r in got) / len(got)
            ratio = sgm[s, b] / best[s] if best[s] == best[s] and best[s] > 0 else math.nan
            mark = "" if complete[s, b] else " (partial)"
            line += [f"{rate:.1f}", f"{ratio:.1f}{mark}"]
        fails = sorted(r["size"] for r in by.get(("default", b), []) if not r["success"])
        line.append(str(fails[0]) if fails else "—")
        table.append(line)
    kind = rows[0]["kind"]
    f = FAMILIES.get(family)
    title = f"### {family} ({kind}; sizes {', '.join(map(str, sizes))}; {len(problems)} instances)"
    best_line = ", ".join(f"{s} {_ms(best[s])} ms" for s in settings_names if best[s] == best[s])
    doc = f" {f.question} question." if f else ""
    return "\n".join([title, "", f"Best shifted geometric mean runtime: {best_line}.{doc}", "",
                      _table(header, table), ""])


def _family_scores(rows, settings_names):
    """{(family, setting): [(success %, sgm s, backend)]}, over complete backends only."""
    out = {}
    for (family,), frows in _group(rows, "family").items():
        problems = {r["problem"] for r in frows}
        for s in settings_names:
            scores = []
            for (b,), brows in _group([r for r in frows if r["settings"] == s],
                                      "backend").items():
                if {r["problem"] for r in brows} != problems:
                    continue
                rate = 100.0 * sum(r["success"] for r in brows) / len(brows)
                scores.append((rate, shifted_geometric_mean(
                    [charged_runtime(r) for r in sorted(brows, key=lambda r: r["problem"])]), b))
            out[family, s] = scores
    return out


def _summary_section(rows, settings_names):
    scores = _family_scores(rows, settings_names)
    table = []
    for family in sorted({f for f, _ in scores}):
        line = [family]
        for s in settings_names:
            got = scores.get((family, s), [])
            if not got:
                line.append("—")
                continue
            rate, sgm, b = min(got, key=lambda t: (-t[0], t[1], t[2]))
            line.append(f"`{b}` ({rate:.0f}%, {_ms(sgm)} ms)")
        table.append(line)
    return "\n".join([
        "## The pick per family", "",
        "Per family and setting, the backend with the highest success rate, then the lowest "
        "shifted geometric mean runtime (in parentheses).", "",
        _table(["family"] + list(settings_names), table), ""])


def _claims_section(rows, settings_names):
    by = _group(rows, "backend", "settings")
    backends = sorted({r["backend"] for r in rows})
    header = ["backend"] + [f"{s}: claims validated" for s in settings_names] + \
             ["validated without a claim (all settings)"]
    table = []
    for b in backends:
        line = [f"`{b}`"]
        unclaimed = 0
        for s in settings_names:
            got = by.get((b, s), [])
            claimed = [r for r in got if r["found"]]
            unclaimed += sum(1 for r in got if r["success"] and not r["found"])
            if claimed:
                right = sum(r["success"] for r in claimed)
                line.append(f"{right}/{len(claimed)} ({100.0 * right / len(claimed):.1f}%)")
            else:
                line.append("—")
        line.append(str(unclaimed))
        table.append(line)
    return "\n".join([
        "## How often a backend's own \"solved\" was right", "",
        "A claim is a status of optimal, infeasible or unbounded; it is right when the run "
        "passed validation (residuals or certificate, decision, time). \"Validated without a "
        "claim\": runs whose status said inaccurate or a limit but whose answer passed anyway.",
        "", _table(header, table), ""])


def _resolve_section(rows):
    by = _group([r for r in rows if r["settings"] == "default"], "backend")
    header = ["backend", "runs", "cold solve (shm ms)", "re-solve (shm ms)", "speed-up",
              "re-solves validated %"]
    table = []
    for (b,) in sorted(by):
        got = [r for r in by[b,] if r["success"] and r["resolve_time"] == r["resolve_time"]]
        if not got:
            continue
        cold = shifted_geometric_mean([r["runtime"] for r in got])
        warm = shifted_geometric_mean([r["resolve_time"] for r in got])
        ok = 100.0 * sum(r["resolve_success"] for r in got) / len(got)
        table.append([f"`{b}`", len(got), _ms(cold), _ms(warm),
                      f"{cold / warm:.2f}" if warm > 0 else "—", f"{ok:.1f}"])
    return "\n".join([
        "## Re-solving one structure with new numbers (default settings)", "",
        "`solvers.prepare(program, backend)` on an instance, one untimed solve, then the timed "
        "`solve(q=, A=, b=, P=)` with the data of the next instance of the same family and size "
        "(same sparsity pattern). Over the runs whose cold solve succeeded.", "",
        _table(header, table), ""])


def _style(backend, index):
    """Line style by route: direct solid, qpsolvers dashed, cvxpy dotted; colour by index."""
    route = backend.partition(":")[0]
    dash = {"qpsolvers": "--", "cvxpy": ":"}.get(route, "-")
    return dict(linestyle=dash, color=f"C{index % 10}", marker="os^dv<>"[index % 7])


def _plots(rows, outdir, settings_names):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    os.makedirs(outdir, exist_ok=True)
    made = []
    for family, frows in sorted(_group(rows, "family").items()):
        frows = [r for r in frows if r["settings"] == "default"]
        if not frows:
            continue
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for i, ((b,), brows) in enumerate(sorted(_group(frows, "backend").items())):
            sizes = sorted({r["size"] for r in brows})
            med = [float(np.median([charged_runtime(r) for r in brows if r["size"] == s]))
                   for s in sizes]
            ax.plot(sizes, med, label=b, markersize=4, **_style(b, i))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("size (contacts, candidates or bodies)")
        ax.set_ylabel("runtime s (median over seeds; failures = time limit)")
        ax.set_title(f"{family[0]} (default settings)")
        ax.legend(fontsize=6, ncol=2)
        fig.tight_layout()
        name = f"runtime_{family[0]}.png"
        fig.savefig(os.path.join(outdir, name), dpi=90)
        plt.close(fig)
        made.append(name)
    thetas = np.logspace(0, 3, 200)
    for s in settings_names:
        srows = [r for r in rows if r["settings"] == s]
        kinds = sorted({r["kind"] for r in srows})
        if not kinds:
            continue
        cols = min(3, len(kinds))
        rows_ = -(-len(kinds) // cols)
        fig, axes = plt.subplots(rows_, cols, figsize=(5.5 * cols, 4.2 * rows_), squeeze=False)
        for ax in axes.flat[len(kinds):]:
            ax.set_visible(False)
        for ax, kind in zip(axes.flat, kinds):
            krows = [r for r in srows if r["kind"] == kind]
            backends = sorted({r["backend"] for r in krows})
            problems = sorted({r["problem"] for r in krows})
            index = {(r["problem"], r["backend"]): r for r in krows}
            times = np.array([[charged_runtime(index[p, b]) if (p, b) in index
                               and index[p, b]["success"] else np.inf for b in backends]
                              for p in problems])
            keep = np.isfinite(times).any(axis=1)
            if not keep.any():
                continue
            prof = performance_profile(times[keep], thetas)
            for j, b in enumerate(backends):
                style = _style(b, j)
                style.pop("marker")
                ax.step(thetas, prof[j], where="post", label=b, **style)
            ax.set_xscale("log")
            ax.set_ylim(0, 1.02)
            ax.set_xlabel("θ (within θ × the fastest)")
            ax.set_title(f"{kind}, {s} ({int(keep.sum())} instances)")
            ax.legend(fontsize=5)
            ax.set_ylabel("fraction of instances solved")
        fig.tight_layout()
        name = f"profile_{s}.png"
        fig.savefig(os.path.join(outdir, name), dpi=90)
        plt.close(fig)
        made.append(name)
    return made


def default_out(path):
    folder, base = os.path.split(os.fspath(path))
    stem = os.path.splitext(base)[0]
    return os.path.join(folder, "REPORT.md" if stem == "results" else f"{stem}_REPORT.md")


def write_report(path, out=None):
    """Write the report of the CSV at `path` (and PNG plots beside it); returns its path."""
    rows = ResultsFile(path).rows()
    if not rows:
        raise ValueError(f"results: {path} has no rows; run `python -m benchmarks run` first")
    out = out or default_out(path)
    folder = os.path.dirname(out) or "."
    settings_names = [s for s in SETTINGS if any(r["settings"] == s for r in rows)]
    plot_dir = os.path.join(folder, "plots" if os.path.basename(out) == "REPORT.md"
                            else os.path.splitext(os.path.basename(out))[0] + "_plots")
    plots = _plots(rows, plot_dir, settings_names)
    log = os.path.splitext(os.fspath(path))[0] + ".runs.json"
    runs = json.load(open(log)) if os.path.exists(log) else []
    backends = sorted({r["backend"] for r in rows})
    now = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    parts = [
        "# Solver comparison over the closure programs", "",
        f"- Date: {now}",
        f"- Machine: {_machine()}",
        f"- Versions: {_versions()}",
        f"- Results: `{os.path.basename(path)}`, {len(rows)} runs over "
        f"{len({r['problem'] for r in rows})} instances, {len(backends)} backends",
    ]
    for run in runs:
        parts.append(f"- Made by `{run['command']}` (started {run['started']}, "
                     f"{run['seconds']:.0f} s, {run['rows']} rows)")
    parts += ["", "Regenerate with `python -m benchmarks report`. What the columns mean: "
              "benchmarks/README.md, \"Solver comparison\".", "", "## Settings", ""]
    parts.append(_table(["setting", "asked tolerance", "validated at", "closure decision τ",
                         "time limit s"],
                        [[s.name, "solver defaults" if s.tol is None else f"{s.tol:g}",
                          f"{s.eps:g}", f"{s.decision_tol:g}", f"{s.time_limit:g}"]
                         for s in SETTINGS.values() if s.name in settings_names]))
    parts += ["", "How the common options reach each solver (`solvers.options`):", "",
              _table(["backend", "option", "solver's own names"], native_table(backends)), ""]
    parts.append(_summary_section(rows, settings_names))
    parts += ["## Results by family", "",
              "Success rate: the share of runs that passed validation. Runtime (shm): shifted "
              "geometric mean of the wall time of `solvers.solve` (translation and solve), "
              "failures charged the time limit, best complete backend = 1.0; \"partial\": the "
              "backend was not run on every instance. \"fails first at size\": the smallest "
              "size with a failed run at default settings.", ""]
    for (family,), frows in sorted(_group(rows, "family").items()):
        parts.append(_family_section(family, frows, settings_names))
    parts.append(_claims_section(rows, settings_names))
    if any(r["resolve_time"] == r["resolve_time"] for r in rows):
        parts.append(_resolve_section(rows))
    reasons = defaultdict(int)
    for r in rows:
        if not r["success"]:
            reasons[r["backend"], reason_kind(r["reason"])] += 1
    parts += ["## Why runs failed", "",
              _table(["backend", "reason", "runs"],
                     [[f"`{b}`", why or "—", n] for (b, why), n in sorted(reasons.items())]), ""]
    if plots:
        parts += ["## Plots", ""]
        rel = os.path.basename(plot_dir)
        parts += [f"![{p}]({rel}/{p})" for p in plots]
        parts.append("")
    with open(out, "w") as fh:
        fh.write("\n".join(parts))
    return out
