"""Tests of closure.cli: `closure demo` and `closure backends`."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from closure import cli, examples

ROOT = Path(__file__).resolve().parents[1]

# The closed column each catalog grasp must show, derived in test_analysis.py:
EXPECTED = {
    "square, 2 antipodal, mu=0.5": "yes",      # margin 1/4 for any μ > 0
    "square, 2 antipodal, mu=0": "no",         # rank 1
    "rectangle, 4 frictionless": "yes",        # null vector (1, 1, 1, 1)
    "rectangle, 4 misplaced": "no",            # normals concurrent at (.5, .5)
    "triangle, 3 frictionless": "no",          # 3 < d_w + 1 generators
    "disc, 6 frictionless": "no",              # no torque about the centre
    "cube, 7 frictionless": "yes",             # null vector (1,1,1,1,1,1,2), margin 1/8
    "cube, 6 frictionless": "no",              # 6 < d_w + 1 generators
    "sphere, 3 hard mu=0.5 (SOCP)": "yes",     # margin 1/3
    "sphere, 3 hard mu=0.5 (8 edges)": "yes",  # margin 1/24
    "box, 2 hard mu=0.5": "no",                # torque about the x axis, rank 5
    "box, 2 soft mu=0.5 gamma=0.1": "yes",     # margin 1/2
}


def run_demo(capsys, *extra):
    assert cli.main(["demo", *extra]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    header = re.split(r"\s{2,}", lines[0].strip())
    assert header == ["grasp", "dim", "k", "cone", "closed", "margin", "solver", "ms"]
    assert set(lines[1]) == {"-"}
    rows = {}
    for line in lines[2:]:
        if not line.strip():
            break
        cells = re.split(r"\s{2,}", line.strip())
        assert len(cells) == len(header), line
        rows[cells[0]] = dict(zip(header, cells))
    return rows, out


def test_catalog_names_match_expectations():
    assert [name for name, _, _ in examples.catalog()] == list(EXPECTED)


def test_demo_prints_one_row_per_catalog_grasp(capsys):
    rows, _ = run_demo(capsys)
    assert list(rows) == [name for name, _, _ in examples.catalog()]
    for name, contacts, cone in examples.catalog():
        row = rows[name]
        assert row["dim"] == f"{contacts.dim}D"
        assert row["k"] == str(len(contacts))
        assert row["cone"] == str(cone)
        assert float(row["ms"]) >= 0.0
        assert row["solver"]


@pytest.mark.parametrize("name", list(EXPECTED))
def test_demo_closed_column(capsys, name):
    rows, _ = run_demo(capsys)
    assert rows[name]["closed"] == EXPECTED[name], (name, rows[name])


def test_demo_margins_of_derived_cases(capsys):
    rows, _ = run_demo(capsys)
    assert float(rows["square, 2 antipodal, mu=0.5"]["margin"]) == pytest.approx(0.25, abs=1e-4)
    assert float(rows["rectangle, 4 frictionless"]["margin"]) == pytest.approx(0.25, abs=1e-4)
    assert float(rows["sphere, 3 hard mu=0.5 (SOCP)"]["margin"]) == pytest.approx(1 / 3, abs=1e-3)
    assert float(rows["sphere, 3 hard mu=0.5 (8 edges)"]["margin"]) == pytest.approx(1 / 24,
                                                                                     abs=1e-4)
    assert float(rows["box, 2 soft mu=0.5 gamma=0.1"]["margin"]) == pytest.approx(0.5, abs=1e-3)
    assert float(rows["cube, 7 frictionless"]["margin"]) == pytest.approx(1 / 8, abs=1e-4)
    assert rows["disc, 6 frictionless"]["margin"] == "nan"
    assert rows["disc, 6 frictionless"]["solver"] == "rank"


def test_demo_with_named_solver(capsys):
    rows, _ = run_demo(capsys, "--solver", "clarabel")
    assert rows["sphere, 3 hard mu=0.5 (SOCP)"]["solver"] == "clarabel"
    assert rows["sphere, 3 hard mu=0.5 (8 edges)"]["solver"] == "clarabel"


def test_backends_lists_clarabel(capsys):
    assert cli.main(["backends"]) == 0
    out = capsys.readouterr().out
    names = [line.split()[0] for line in out.splitlines() if line.strip()]
    assert "clarabel" in names
    clarabel = next(line for line in out.splitlines() if line.split()[0] == "clarabel")
    assert "LP" in clarabel and "SOCP" in clarabel


def test_no_command_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main([])
    assert exc.value.code != 0


def test_module_runs_as_a_script():
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.run([sys.executable, "-m", "closure.cli", "demo", "--solver", "clarabel"],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "sphere, 3 hard mu=0.5 (SOCP)" in proc.stdout


def test_demo_with_an_unknown_solver_exits_2_and_lists_the_installed_backends():
    # a typo must not print a table of "n/a" rows with status 0
    out = subprocess.run([sys.executable, "-m", "closure.cli", "demo", "--solver", "nope"],
                         capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 2
    assert "--solver" in out.stderr and "installed" in out.stderr and "clarabel" in out.stderr
    assert out.stdout == ""
