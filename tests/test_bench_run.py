"""benchmarks.harness.run: rows are appended, resumed, and failures never stop a run."""

import csv

import pytest

from benchmarks.harness.families import FAMILIES
from benchmarks.harness.results import ResultsFile
from benchmarks.harness.run import backends_for, plan, reference_of, run

import bench_fakes

ONE = dict(families=["fc_spatial_m8"], settings=["default"], quick=True, sizes=[4],
           progress=False)


def test_a_run_writes_one_validated_row_per_instance(tmp_path):
    path = tmp_path / "r.csv"
    assert run(path, backends=["clarabel", "highs"], **ONE) == 4   # 2 seeds × 2 backends
    rows = ResultsFile(path).rows()
    assert {r["backend"] for r in rows} == {"clarabel", "highs"}
    assert all(r["success"] and r["agrees"] and r["found"] for r in rows)
    assert all(r["resolve_success"] and r["resolve_time"] > 0 for r in rows)
    assert (tmp_path / "r.runs.json").exists()


def test_a_rerun_skips_the_rows_it_has_unless_asked(tmp_path, monkeypatch):
    path = tmp_path / "r.csv"
    marks = tmp_path / "calls.txt"
    monkeypatch.setenv("BENCH_COUNT", str(marks))
    assert run(path, backends=["clarabel"], solve=bench_fakes.counting, **ONE) == 2
    assert run(path, backends=["clarabel"], solve=bench_fakes.counting, **ONE) == 0
    assert marks.read_text().splitlines() == ["clarabel"] * 2
    assert run(path, backends=["clarabel"], solve=bench_fakes.counting, rerun=True, **ONE) == 2
    assert len(marks.read_text().splitlines()) == 4
    with open(path) as fh:
        assert len(list(csv.DictReader(fh))) == 2      # rerun replaced, did not duplicate


@pytest.mark.parametrize("solve, status", [(bench_fakes.raising, "error"),
                                           (bench_fakes.crashing, "crashed")])
def test_a_failing_backend_is_recorded_and_the_run_goes_on(tmp_path, solve, status):
    path = tmp_path / "r.csv"
    assert run(path, backends=["clarabel"], solve=solve, **ONE) == 2
    rows = ResultsFile(path).rows()
    assert [r["status"] for r in rows] == [status, status]
    assert not any(r["success"] for r in rows)


def test_a_corrupted_answer_claiming_success_is_a_failure(tmp_path):
    path = tmp_path / "r.csv"
    run(path, backends=["clarabel"], solve=bench_fakes.corrupting, **ONE)
    rows = ResultsFile(path).rows()
    assert all(r["status"] == "optimal" and r["found"] for r in rows)
    assert not any(r["success"] for r in rows)
    assert all("primal residual" in r["reason"] for r in rows)


def test_a_hang_skips_the_larger_sizes_of_that_backend(tmp_path, monkeypatch):
    from benchmarks.harness import worker

    monkeypatch.setattr(worker, "GRACE", 0.2)
    path = tmp_path / "r.csv"
    run(path, families=["fc_spatial_m8"], settings=["default"], quick=True, sizes=[4, 16],
        backends=["clarabel"], solve=bench_fakes.hanging, time_limit=0.3, progress=False)
    rows = sorted(ResultsFile(path).rows(), key=lambda r: r["problem"])
    by_size = {r["size"]: r["status"] for r in rows}
    assert by_size == {4: "killed", 16: "skipped"}


def test_the_plan_names_bad_arguments():
    with pytest.raises(ValueError, match="families"):
        plan(["no such family"])
    with pytest.raises(ValueError, match="settings"):
        plan(["fc_spatial_m8"], ["extreme"])
    with pytest.raises(ValueError, match="backends: no installed backend matches"):
        plan(["fc_spatial_m8"], backends=["no-such-solver*"])


def test_backends_follow_the_program_class():
    assert "clarabel" in backends_for("SOCP") and "highs" not in backends_for("SOCP")
    assert backends_for("MILP", ["highs"]) == ["highs"]
    assert "cvxpy" not in backends_for("LP")           # an alias of a cvxpy:SOLVER run


def test_the_reference_decision_is_the_closure_apis():
    inst = next(FAMILIES["fc_planar_frictionless"].instances(quick=True, sizes=[4]))
    ref = reference_of(inst)
    assert ref["status"] in ("optimal", "infeasible")
    assert ref["decision"] == inst.reference()
