"""One flat record of a result: the schema shared by ``esail-ocp solve`` and the study tables.

The real-solver checks use the committed Earth-Mars result (results/solve/earth-mars.json,
solved by the final solver) instead of a new solve, so that they run in milliseconds.
"""

from __future__ import annotations

import argparse
import ast
import json
import math
from pathlib import Path

import pytest

import esail_ocp
from esail_ocp.mintime.record import RESULT_COLUMNS, constant_pitch_comparison, result_record
from esail_ocp.mintime.result import MinTimeResult
from esail_ocp.studies.definition import Study
from esail_ocp.studies.records import CASE_COLUMNS, RECORD_COLUMNS, read_summary
from esail_ocp.studies.run import run_study

REPO = Path(__file__).resolve().parents[2]
EARTH_MARS_RESULT = REPO / "results" / "solve" / "earth-mars.json"
COMMITTED_TABLES = sorted((REPO / "results" / "studies").glob("*/summary.csv"))


def load_earth_mars(problem, warm_start):
    """A case solver that answers with the committed Earth-Mars optimum (picklable, top level)."""
    return MinTimeResult.load(EARTH_MARS_RESULT)


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    if a is None and isinstance(b, float) and math.isnan(b) or b is None and isinstance(a, float) and math.isnan(a):
        return True  # strict JSON (the study record) has no NaN: it stores null
    if a == "" and b is None:
        return True  # an empty text cell of the CSV reads back as None
    return a == b


def test_record_columns_are_the_case_columns_and_the_result_columns_once_each():
    assert len(RECORD_COLUMNS) == len(set(RECORD_COLUMNS))
    assert set(RECORD_COLUMNS) == set(CASE_COLUMNS) | set(RESULT_COLUMNS)
    assert not set(CASE_COLUMNS) & set(RESULT_COLUMNS)
    for name, description in {**CASE_COLUMNS, **RESULT_COLUMNS}.items():
        assert description.strip() and "\n" not in description, name
    assert RECORD_COLUMNS[-10:-5] == ("package_version", "solver_source_hash", "refinement_round",
                                      "t_f_before_repair_days", "status_before_repair")
    assert RECORD_COLUMNS[-5:-3] == ("optima_found", "eq5_optima_disagree")
    assert RECORD_COLUMNS[-3:] == ("departure_date", "departure_jd", "arrival_date")


@pytest.mark.parametrize("table", COMMITTED_TABLES, ids=lambda p: p.parent.name)
def test_committed_tables_keep_their_header_and_read_back(table):
    header = table.read_text().splitlines()[0].split(",")
    # tables written before the provenance, refinement, repair, optima and date columns existed have the header
    # without them
    assert tuple(header) in (RECORD_COLUMNS, RECORD_COLUMNS[:-3], RECORD_COLUMNS[:-5], RECORD_COLUMNS[:-6],
                             RECORD_COLUMNS[:-10])
    rows = read_summary(table)
    assert rows and all(r["status"] in ("ok", "unverified", "failed", "error") for r in rows)
    ok = [r for r in rows if r["status"] == "ok"]
    assert len(ok) >= 0.9 * len(rows) and all(isinstance(r["switch_times_days"], list) for r in ok)
    assert all(isinstance(r["case_id"], str) and isinstance(r["t_f_days"], float) for r in ok)


def test_result_record_has_every_column_in_order_with_plain_values():
    result = MinTimeResult.load(EARTH_MARS_RESULT)
    record = result.to_record()
    assert list(record) == list(RESULT_COLUMNS)
    assert record == result_record(result)
    record.update(constant_pitch_comparison(result.problem))  # the propagation: an explicit call, not to_record's
    assert list(record) == list(RESULT_COLUMNS)
    for name, value in record.items():
        assert value is None or type(value) in (bool, int, float, str, list), name
    assert record["t_f_days"] == pytest.approx(1782.2, abs=0.1)  # Quarta & Mengali, Earth-Mars: 1782 days
    assert record["thrust_time_days"] == pytest.approx(1617, abs=0.5)  # paper: 1617 days of thrust
    assert record["t_constant_pitch_numerical_days"] == pytest.approx(1603, abs=1)  # paper: 1603 days
    assert record["status"] == "ok" and record["verification_ok"] is True and record["target_phase_deg"] is None


def test_cli_record_and_study_record_of_one_result_agree(tmp_path, monkeypatch, capsys):
    from esail_ocp.cli import solve as solve_cli
    from esail_ocp.mintime import solver

    result = MinTimeResult.load(EARTH_MARS_RESULT)
    monkeypatch.setattr(solver, "solve_min_time", lambda problem, options, **kw: result)
    parser = argparse.ArgumentParser()
    solve_cli.add_arguments(parser)
    assert solve_cli.main(parser.parse_args(["earth-mars", "--out", str(tmp_path / "cli"), "--no-plots"])) == 0
    capsys.readouterr()
    cli = json.loads((tmp_path / "cli" / "earth-mars_record.json").read_text())

    study = Study("one", "earth-mars",
                  axes={"characteristic_acceleration": (result.problem.characteristic_acceleration,)})
    run = run_study(study, tmp_path / "study", solve_case=load_earth_mars, executor="serial", progress=False)
    (stored,) = run.records
    from_json = json.loads((tmp_path / "study" / "cases" / f"{stored['case_id']}.json").read_text())
    (from_csv,) = read_summary(tmp_path / "study")
    shared = set(cli) & set(stored)
    assert shared == set(RESULT_COLUMNS) == set(cli)  # the CLI record is the result record, nothing else
    for name in shared:
        for study_record in (stored, from_json, from_csv):
            assert _same(cli[name], study_record[name]), (name, cli[name], study_record[name])
    assert stored["package_version"] == esail_ocp.__version__


def _function_lengths(path: Path) -> dict[str, int]:
    tree = ast.parse(path.read_text())
    return {node.name: node.end_lineno - node.lineno + 1 for node in ast.walk(tree)
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))}


@pytest.mark.parametrize("module", ["records", "store", "provenance", "run", "tasks", "refine", "definition", "relax",
                                    "optima"])
def test_study_modules_stay_small(module):
    path = REPO / "esail_ocp" / "studies" / f"{module}.py"
    assert len(path.read_text().splitlines()) <= 400
    docstring_heavy = {"run_study"}  # its numpydoc is most of it
    assert {n: k for n, k in _function_lengths(path).items() if k > 60 and n not in docstring_heavy} == {}
