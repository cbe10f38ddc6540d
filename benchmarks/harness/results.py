"""The results CSV: one row per (problem, backend, settings), appended as it is measured.

Rows are written and flushed one at a time, so an interrupted run keeps
everything it finished; a rerun skips the keys the file has (``--rerun``
drops them first). Reading keeps the last row of a key.
"""

from __future__ import annotations

import csv
import math
import os

COLUMNS = (
    "problem", "family", "size", "seed", "kind", "backend", "settings",
    "time_limit", "status", "found", "success", "reason",
    "runtime", "build_time", "solve_time", "iterations",
    "primal_residual", "dual_residual", "duality_gap",
    "decision", "reference_decision", "agrees",
    "resolve_time", "resolve_status", "resolve_success",
    "missing_options", "error",
)
FLOATS = ("time_limit", "runtime", "build_time", "solve_time", "primal_residual", "dual_residual",
          "duality_gap", "resolve_time")
BOOLS = ("found", "success", "agrees", "resolve_success")


def key(row):
    return (row["problem"], row["backend"], row["settings"])


def _text(value):
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    if value is None:
        return ""
    return str(value)


def _parse(row):
    out = dict(row)
    for name in FLOATS:
        out[name] = float(row[name]) if row.get(name) not in (None, "") else math.nan
    for name in BOOLS:
        out[name] = row.get(name) == "True"
    out["size"] = int(row["size"])
    return out


class ResultsFile:
    """The CSV at `path` (created with its header when missing)."""

    def __init__(self, path):
        self.path = os.fspath(path)

    def rows(self):
        """Parsed rows, the last of each key."""
        if not os.path.exists(self.path):
            return []
        with open(self.path, newline="") as fh:
            latest = {key(r): _parse(r) for r in csv.DictReader(fh)}
        return list(latest.values())

    def keys(self):
        return {key(r) for r in self.rows()}

    def drop(self, keys):
        """Rewrite the file without the rows of these keys."""
        keys = set(keys)
        if not os.path.exists(self.path) or not keys:
            return
        with open(self.path, newline="") as fh:
            kept = [r for r in csv.DictReader(fh) if key(r) not in keys]
        tmp = self.path + ".tmp"
        with open(tmp, "w", newline="") as fh:
            writer = csv.DictWriter(fh, COLUMNS)
            writer.writeheader()
            writer.writerows(kept)
        os.replace(tmp, self.path)

    def append(self, row):
        """Write one row now (header first if the file is new)."""
        new = not os.path.exists(self.path) or os.path.getsize(self.path) == 0
        os.makedirs(os.path.dirname(self.path) or ".", exist_ok=True)
        with open(self.path, "a", newline="") as fh:
            writer = csv.DictWriter(fh, COLUMNS, extrasaction="ignore")
            if new:
                writer.writeheader()
            writer.writerow({c: _text(row.get(c)) for c in COLUMNS})
            fh.flush()
