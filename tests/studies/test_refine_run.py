"""run_study with Study.refine: bisection rounds as ordinary, resumable, executor-independent records."""

from __future__ import annotations

import math

import pytest

from esail_ocp.analysis.bands import eq5_bands
from esail_ocp.constants import MM_PER_S2
from esail_ocp.studies import Study, read_summary, run_study
from esail_ocp.studies.refine import Refinement
from tests._fakes import BAND_AC, ac_values, band_solve, summary_text


def _study(**kw) -> Study:
    return Study("band", "earth-mars",
                 axes={"characteristic_acceleration": ac_values(0.1, 0.15, 0.2, 0.25, 0.32, 0.35)},
                 chain_length=3, refine=Refinement(width=1e-3 * MM_PER_S2), **kw)


def test_refined_study_brackets_the_band_edges(tmp_path):
    study = _study()
    result = run_study(study, tmp_path, solve_case=band_solve, executor="serial", progress=False)
    assert result.complete and len(result.records) > len(study.cases())
    assert {r["refinement_round"] for r in result.records} >= {0, 1, 2, 3, 4, 5}
    rows = read_summary(tmp_path)
    assert len(rows) == len(result.records) and all(r["status"] == "ok" for r in rows)
    (band,) = eq5_bands(rows, study.refine)
    for edge, truth in ((band.lower, BAND_AC[0]), (band.upper, BAND_AC[1])):
        assert abs(edge.inside - edge.outside) <= 1e-3 * (1 + 1e-9)
        assert min(edge.inside, edge.outside) <= truth / MM_PER_S2 <= max(edge.inside, edge.outside)
    refined = [r for r in rows if r["refinement_round"] > 0]
    assert all(r["start"] == "warm" and r["warm_start_from"] for r in refined)


def test_refinement_does_not_depend_on_the_executor_and_resumes(tmp_path):
    study = _study()
    serial = run_study(study, tmp_path / "serial", solve_case=band_solve, executor="serial", progress=False)
    pool = run_study(study, tmp_path / "pool", solve_case=band_solve, workers=2, progress=False)
    assert summary_text(tmp_path / "serial") == summary_text(tmp_path / "pool")
    again = run_study(study, tmp_path / "pool", solve_case=band_solve, workers=2, progress=False)
    assert again.solved_now == 0 and len(again.records) == len(serial.records) == len(pool.records)


def test_refine_must_name_a_given_axis():
    with pytest.raises(ValueError, match="refine.axis"):
        Study("x", "earth-mars",
              axes={"characteristic_acceleration": ac_values(0.1, 0.2)}, refine=Refinement(axis="alpha_max"))
    with pytest.raises(ValueError, match="refine must be"):
        Study("x", "earth-mars", axes={"characteristic_acceleration": ac_values(0.1, 0.2)}, refine="yes")


def test_monotonicity_repair_finds_and_fixes_an_injected_bad_case(tmp_path):
    from esail_ocp.studies.refine import monotonicity_violations
    from tests._fakes import BAD_AC, monotone_bad_solve

    study = Study("mono", "earth-mars",
                  axes={"characteristic_acceleration": ac_values(0.1, 0.15, 0.2, 0.25, 0.28, 0.32)},
                  chain_length=6, refine=Refinement(width=1e-3 * MM_PER_S2))
    plain = run_study(study.with_overrides(refine=Refinement(width=1e-3 * MM_PER_S2, repair_monotone=False)),
                      tmp_path / "plain", solve_case=monotone_bad_solve, executor="serial", progress=False)
    (pair,) = monotonicity_violations(plain.records)
    assert pair[1]["a_c_mm_s2"] == pytest.approx(BAD_AC / MM_PER_S2)
    fixed = run_study(study, tmp_path / "fixed", solve_case=monotone_bad_solve, executor="serial", progress=False)
    assert fixed.repaired == 1 and monotonicity_violations(fixed.records) == []
    (row,) = [r for r in read_summary(tmp_path / "fixed") if r["t_f_before_repair_days"] is not None]
    assert row["t_f_before_repair_days"] - row["t_f_days"] == pytest.approx(300.0)


def test_band_table_is_written_with_the_figures(tmp_path):
    from esail_ocp.analysis import write_study_outputs

    result = run_study(_study(), tmp_path, solve_case=band_solve, executor="serial", progress=False)
    assert not (tmp_path / "eq5_bands.md").exists()  # the run writes the records and the table only
    written = write_study_outputs(result)
    table = (tmp_path / "eq5_bands.md").read_text()
    assert "| earth-mars | 30.0 | 0.187" in table and "0.241" in table
    assert tmp_path / "eq5_bands.csv" in written


@pytest.mark.parametrize("cross", [True, False])
def test_cross_solve_puts_the_edge_where_the_two_branches_cross(tmp_path, cross):
    from tests._fakes import crossing_solve

    refinement = Refinement(width=1e-3 * MM_PER_S2, cross_solve=cross, repair_monotone=False)
    study = _study().with_overrides(refine=refinement)
    result = run_study(study, tmp_path, solve_case=crossing_solve, executor="serial", progress=False)
    (band,) = eq5_bands(result.records, refinement)
    brackets = min(band.upper.inside, band.upper.outside) <= BAND_AC[1] / MM_PER_S2 <= max(band.upper.inside,
                                                                                           band.upper.outside)
    assert brackets is cross  # without the cross-solve the edge sits where the wrong branch ends
    assert (result.repaired > 0) is cross


def test_a_finished_refined_study_run_again_solves_nothing(tmp_path):
    from tests._fakes import crossing_solve

    # the wrong branch moves the edge by one bisection step per pass: enough passes to finish in one run
    study = _study().with_overrides(refine=Refinement(width=1e-3 * MM_PER_S2, passes=10))
    first = run_study(study, tmp_path, solve_case=crossing_solve, executor="serial", progress=False)
    assert first.repaired > 0 and (tmp_path / "neighbour_attempts.txt").exists()
    table = summary_text(tmp_path)
    again = run_study(study, tmp_path, solve_case=crossing_solve, executor="serial", progress=False)
    assert first.solved_now > len(first.records)  # the neighbour re-solves count too
    assert again.solved_now == 0 and again.repaired == 0 and summary_text(tmp_path) == table


def test_a_real_band_edge_lies_between_two_verified_cases(tmp_path):  # about 3 s
    # the lower edge of the Mars band near 0.186 mm/s^2 (results/studies/eq5-bands)
    from esail_ocp.problems import EARTH_MARS

    refinement = Refinement(width=2e-3 * MM_PER_S2, indicators=("eq5",))
    study = Study("edge", EARTH_MARS, axes={"characteristic_acceleration": ac_values(0.17, 0.2)}, refine=refinement)
    result = run_study(study, tmp_path, workers=1, progress=False)
    (band,) = eq5_bands(result.records, refinement)
    by_ac = {r["a_c_mm_s2"]: r for r in result.records}
    outside, inside = by_ac[band.lower.outside], by_ac[band.lower.inside]
    assert outside["status"] == inside["status"] == "ok" and outside["verification_ok"] and inside["verification_ok"]
    assert abs(outside["thrust_ratio_eq5"] - 1.0) < 1e-6 and inside["thrust_ratio_eq5"] > 1.0 + 1e-4
    assert abs(band.lower.inside - band.lower.outside) <= 2e-3 * (1 + 1e-9)
    assert 0.180 < band.lower.location < 0.192


_KILL_REFINED = """
import sys
sys.path[:0] = [{repo!r}]
from esail_ocp.constants import MM_PER_S2
from esail_ocp.studies.refine import Refinement
from tests._fakes import crossing_solve
from tests.studies.test_refine_run import _study
study = _study().with_overrides(refine=Refinement(width=1e-3 * MM_PER_S2, passes=10))
from esail_ocp.studies import run_study
run_study(study, {out!r}, solve_case=crossing_solve, workers=2, progress=False)
"""


def _outcome(directory):
    rows = read_summary(directory)
    return sorted((r["a_c_mm_s2"], r["status"], round(r["t_f_days"], 9), r["coast_arcs"]) for r in rows)


@pytest.mark.parametrize("kill_after", [9, 14])
def test_a_refined_study_killed_with_kill_9_resumes_to_the_same_cases(tmp_path, kill_after):
    import os
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    from tests._fakes import crossing_solve

    repo = Path(__file__).resolve().parents[2]
    study = _study().with_overrides(refine=Refinement(width=1e-3 * MM_PER_S2, passes=10))
    run_study(study, tmp_path / "reference", solve_case=crossing_solve, executor="serial", progress=False)
    out = tmp_path / "killed"
    env = {**os.environ, "ESAIL_FAKE_DELAY": "0.1"}
    proc = subprocess.Popen([sys.executable, "-c", _KILL_REFINED.format(repo=str(repo), out=str(out))], env=env,
                            stderr=subprocess.PIPE, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None:
            if sum(1 for p in (out / "cases").glob("*.json") if not p.name.endswith(".warm.json")) >= kill_after:
                break
            time.sleep(0.02)
        assert proc.poll() is None, proc.stderr.read().decode()
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    resumed = run_study(study, out, solve_case=crossing_solve, workers=2, progress=False)
    assert resumed.solved_now > 0
    # the same cases and numbers; the bookkeeping columns (row order, refinement_round, the warm-start source of
    # a case planned in another round than the uninterrupted run planned it) may differ
    assert _outcome(out) == _outcome(tmp_path / "reference")


WARM_FAILS_AC = 0.2 * MM_PER_S2
"""warm_fails_solve misses the target at this a_c from every warm start, and verifies from a cold one."""


def warm_fails_solve(problem, warm_start):
    from dataclasses import replace

    from tests._fakes import fake_solve

    result = fake_solve(problem, warm_start)
    if math.isclose(problem.characteristic_acceleration, WARM_FAILS_AC) and warm_start is not None:
        return replace(result, verification=replace(result.verification, ok=False))
    return result


def test_a_case_no_neighbour_start_verifies_is_repaired_from_its_cold_start(tmp_path):
    from tests._fakes import FakeResult

    warm_fails_solve.result_type = FakeResult  # (a top-level function: picklable for any executor)
    study = Study("cold", "earth-mars", axes={"characteristic_acceleration": ac_values(0.1, 0.15, 0.2, 0.25)},
                  chain_length=4, refine=Refinement(width=1e-3 * MM_PER_S2, repair_monotone=False))
    first = run_study(study, tmp_path, solve_case=warm_fails_solve, executor="serial", progress=False)
    (row,) = [r for r in first.records if r["status_before_repair"] is not None]
    assert row["a_c_mm_s2"] == pytest.approx(0.2) and row["status"] == "ok"
    assert row["status_before_repair"] == "unverified" and row["start"] == "cold"  # the kept solve's start
    again = run_study(study, tmp_path, solve_case=warm_fails_solve, executor="serial", progress=False)
    assert again.solved_now == 0  # the cold start was tried and kept: nothing left to solve
