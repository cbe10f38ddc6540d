"""benchmarks.harness.results: the CSV round trip, last row wins, drop."""

import math

from benchmarks.harness.results import COLUMNS, ResultsFile


def row(problem, backend="clarabel", runtime=0.5, success=True):
    return dict(problem=problem, family="f", size=4, seed=0, kind="LP", backend=backend,
                settings="default", runtime=runtime, success=success, found=True,
                primal_residual=math.nan)


def test_rows_round_trip_with_types(tmp_path):
    store = ResultsFile(tmp_path / "sub" / "r.csv")
    store.append(row("a"))
    store.append(row("b", runtime=math.inf, success=False))
    got = {r["problem"]: r for r in store.rows()}
    assert got["a"]["runtime"] == 0.5 and got["a"]["success"] is True
    assert got["b"]["runtime"] == math.inf and got["b"]["success"] is False
    assert math.isnan(got["a"]["primal_residual"]) and got["a"]["size"] == 4
    header = (tmp_path / "sub" / "r.csv").read_text().splitlines()[0]
    assert header.split(",") == list(COLUMNS)


def test_the_last_row_of_a_key_wins_and_drop_removes_keys(tmp_path):
    store = ResultsFile(tmp_path / "r.csv")
    store.append(row("a", runtime=1.0))
    store.append(row("a", runtime=2.0))
    store.append(row("a", backend="highs"))
    assert {(r["backend"], r["runtime"]) for r in store.rows()} == {("clarabel", 2.0),
                                                                     ("highs", 0.5)}
    store.drop({("a", "clarabel", "default")})
    assert store.keys() == {("a", "highs", "default")}
