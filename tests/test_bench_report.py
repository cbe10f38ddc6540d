"""benchmarks.harness.report: the statistics, and a report from a CSV."""

import math

import numpy as np
import pytest

from benchmarks.harness.report import (
    charged_runtime,
    performance_profile,
    shifted_geometric_mean,
    write_report,
)
from benchmarks.harness.results import ResultsFile


def test_shifted_geometric_mean():
    # times 0 s and 0.03 s with shift 0.01: exp(mean(log 0.01, log 0.04)) − 0.01
    # = sqrt(0.01 · 0.04) − 0.01 = 0.02 − 0.01 = 0.01
    assert shifted_geometric_mean([0.0, 0.03], shift=0.01) == pytest.approx(0.01)
    assert shifted_geometric_mean([0.5] * 3) == pytest.approx(0.5)
    assert math.isnan(shifted_geometric_mean([]))


def test_failures_are_charged_the_time_limit():
    ok = dict(success=True, runtime=0.2, time_limit=10.0)
    assert charged_runtime(ok) == 0.2
    assert charged_runtime(dict(ok, success=False)) == 10.0
    assert charged_runtime(dict(ok, success=False, runtime=math.inf)) == 10.0


def test_performance_profile():
    # problem 1: a 1 s, b 2 s; problem 2: a failed, b 1 s.
    # a: ratio 1 on p1, ∞ on p2 → ρ_a(1) = ρ_a(3) = 1/2
    # b: ratios 2 and 1 → ρ_b(1) = 1/2, ρ_b(3) = 1
    times = np.array([[1.0, 2.0], [np.inf, 1.0]])
    np.testing.assert_allclose(performance_profile(times, [1.0, 3.0]),
                               [[0.5, 0.5], [0.5, 1.0]])


def _row(problem, backend, runtime, success, size=4):
    return dict(problem=problem, family="fc_spatial_m8", size=size, seed=0, kind="LP",
                backend=backend, settings="default", time_limit=10.0, runtime=runtime,
                success=success, found=True, reason="" if success else "primal residual 1 > 0",
                resolve_time=runtime / 2, resolve_success=success)


def test_a_report_from_a_csv(tmp_path):
    path = tmp_path / "results.csv"
    store = ResultsFile(path)
    for p, size in (("fc_spatial_m8/4/0", 4), ("fc_spatial_m8/64/0", 64)):
        store.append(_row(p, "fast", 0.001, True, size))
        store.append(_row(p, "slow", 0.1, size == 4, size))
    out = write_report(path)
    assert out == str(tmp_path / "REPORT.md")
    text = open(out).read()
    # fast: sgm = 1 ms. slow: runs 0.1 s and a failure charged 10 s:
    # sqrt(0.11 · 10.01) − 0.01 = 1.0393 s → 1.0393 / 0.001 = 1039.3
    assert "| `fast` | 100.0 | 1.0 | — |" in text
    assert "| `slow` | 50.0 | 1039.3 | 64 |" in text
    assert "Machine:" in text and "## Why runs failed" in text
    assert (tmp_path / "plots" / "runtime_fc_spatial_m8.png").exists()
    assert (tmp_path / "plots" / "profile_default.png").exists()


def test_an_empty_csv_is_an_error(tmp_path):
    with pytest.raises(ValueError, match="results"):
        write_report(tmp_path / "none.csv")


def test_failure_reasons_are_grouped_without_their_numbers():
    from benchmarks.harness.report import reason_kind

    assert reason_kind("primal residual 2.3e-05 > 1e-06") == "primal residual"
    assert reason_kind("duality gap 1.0e-06 > 1e-06") == "duality gap"
    assert reason_kind("over the time limit (12.3 s)") == "over the time limit"
    assert reason_kind("timed out at size 256") == "timed out at size N"
    assert reason_kind("decision 'closed' ≠ reference 'not closed'") == \
        "decision 'closed' ≠ reference 'not closed'"
    assert reason_kind("") == "—"
