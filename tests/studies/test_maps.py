"""Two-dimensional studies: repairs without bisection, monotonicity along alpha_max, and the maps."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from esail_ocp.analysis import write_study_figures
from esail_ocp.analysis.maps import map_axis, map_grids, write_map_figures
from esail_ocp.constants import AU, DAY
from esail_ocp.studies import Study, run_study
from esail_ocp.studies.refine import Refinement, monotonicity_violations
from tests._fakes import ALPHA_BAD, FAIL_AC, ac_values, alpha_bad_solve, fake_solve

REPAIRS_ONLY = Refinement(indicators=(), cross_solve=False)


def _alpha_study(refine=REPAIRS_ONLY) -> Study:
    return Study("amap", "earth-mars",
                 axes={"characteristic_acceleration": ac_values(0.1, 0.15, 0.2),
                       "alpha_max": tuple(math.radians(d) for d in (20.0, 25.0, 30.0))},
                 refine=refine)


def test_repairs_only_refinement_adds_no_case_and_repairs_along_alpha_max(tmp_path):
    plain = run_study(_alpha_study(refine=None), tmp_path / "plain", solve_case=alpha_bad_solve, executor="serial",
                      progress=False)
    (pair,) = monotonicity_violations(plain.records, axis="alpha_max")
    assert pair[1]["alpha_max_deg"] == pytest.approx(25.0) and pair[0]["alpha_max_deg"] == pytest.approx(20.0)
    assert monotonicity_violations(plain.records) == []  # along a_c the bad case is still below its neighbour
    fixed = run_study(_alpha_study(), tmp_path / "fixed", solve_case=alpha_bad_solve, executor="serial",
                      progress=False)
    assert len(fixed.records) == 9 and all(r["refinement_round"] == 0 for r in fixed.records)
    assert fixed.repaired == 1 and monotonicity_violations(fixed.records, axis="alpha_max") == []
    (row,) = [r for r in fixed.records if r.get("t_f_before_repair_days")]
    assert (row["a_c_mm_s2"], row["alpha_max_deg"]) == pytest.approx((ALPHA_BAD[0] * 1e3, 25.0))
    assert row["t_f_before_repair_days"] - row["t_f_days"] == pytest.approx(300.0)


def test_monotonicity_axis_is_checked():
    with pytest.raises(ValueError, match="axis must be one of"):
        monotonicity_violations([], axis="target_radius")


def test_maps_draw_every_cell_and_mark_the_failed_one(tmp_path):
    study = Study("rmap", "earth-mars",
                  axes={"characteristic_acceleration": ac_values(0.1, 0.2, FAIL_AC * 1e3, 0.5),
                        "target_radius": tuple(r * AU for r in (0.72, 1.3, 1.524, 2.0))},
                  refine=REPAIRS_ONLY)
    result = run_study(study, tmp_path, solve_case=fake_solve, executor="serial", progress=False)
    figures = write_study_figures(result.records, tmp_path)
    assert map_axis(result.records) == "target_radius_au"
    (grid,) = map_grids(result.records, "target_radius_au")
    assert grid.status.shape == (4, 4) and grid.counts() == {"ok": 12, "unverified": 0, "failed": 4, "missing": 0}
    t_f = grid.values("t_f_days")
    assert np.isnan(t_f[:, 2]).all() and np.isfinite(np.delete(t_f, 2, axis=1)).all()
    names = {p.name for p in figures}
    assert {"map.csv", "map_flight_time.png", "map_thrust_ratio.png", "map_coast_fraction.png",
            "map_revolutions.png"} <= names and "flight_time_vs_ac.png" not in names
    rows = list(csv.DictReader((tmp_path / "map.csv").open()))
    assert len(rows) == 16
    failed = [r for r in rows if r["status"] == "failed"]
    assert len(failed) == 4 and all(r["t_f_days"] == "" and r["eq5_holds"] == "" for r in failed)
    ok = next(r for r in rows if r["status"] == "ok")
    record = next(r for r in result.records if r["case_id"] == ok["case_id"])
    assert float(ok["t_f_days"]) == record["t_f_days"]
    assert float(ok["t_f_years"]) == pytest.approx(record["t_f_days"] * DAY / (365.25 * DAY))


def test_a_one_axis_study_gets_lines_not_maps(tmp_path):
    study = Study("line", "earth-mars", axes={"characteristic_acceleration": ac_values(0.1, 0.2, 0.5)})
    result = run_study(study, tmp_path, solve_case=fake_solve, executor="serial", progress=False)
    assert map_axis(result.records) is None and write_map_figures(result.records, tmp_path) == []
    assert "flight_time_vs_ac.png" in {p.name for p in write_study_figures(result.records, tmp_path)}


def test_eq5_rows_say_where_eq5_fails_along_each_row(tmp_path):
    from esail_ocp.analysis.maps import eq5_rows
    from tests._fakes import band_solve

    study = Study("rows", "earth-mars",
                  axes={"characteristic_acceleration": ac_values(0.1, 0.19, 0.2, FAIL_AC * 1e3, 0.5),
                        "target_radius": tuple(r * AU for r in (1.3, 1.524))},
                  refine=REPAIRS_ONLY)
    result = run_study(study, tmp_path, solve_case=band_solve, executor="serial", progress=False)
    assert write_map_figures(result.records, tmp_path)  # two rows: lines by default, maps when asked
    rows = eq5_rows(map_grids(result.records, "target_radius_au"))
    assert [r["y"] for r in rows] == [1.3, 1.524]
    for row in rows:  # band_solve: Eq. (5) fails inside (0.1873, 0.2411) mm/s^2; 0.3 mm/s^2 fails to solve
        assert (row["ok"], row["failed"], row["eq5_holds"]) == (4, 1, 2)
        assert row["holds_below_mm_s2"] == pytest.approx(0.19) and row["fails_at_mm_s2"] == "0.19-0.2"
        assert row["largest_ratio"] == pytest.approx(1.02)
    assert (tmp_path / "eq5_rows.csv").read_text().count("\n") == 3


def test_failed_and_unverified_cases_are_re_solved_from_their_verified_neighbours(tmp_path):
    from tests._fakes import FLAKY_AC, REFUSED_AC, flaky_solve

    study = Study("flaky", "earth-mars",
                  axes={"characteristic_acceleration": ac_values(0.06, 0.08, 0.1, 0.15, 0.2, 0.25)},
                  chain_length=6, refine=REPAIRS_ONLY)
    plain = run_study(study.with_overrides(refine=Refinement(indicators=(), cross_solve=False, repair_failed=False)),
                      tmp_path / "plain", solve_case=flaky_solve, executor="serial", progress=False)
    status = {round(r["a_c_mm_s2"], 4): r["status"] for r in plain.records}
    assert status[FLAKY_AC * 1e3] == "unverified" and status[REFUSED_AC * 1e3] == "error"
    fixed = run_study(study, tmp_path / "fixed", solve_case=flaky_solve, executor="serial", progress=False)
    by_ac = {round(r["a_c_mm_s2"], 4): r for r in fixed.records}
    repaired = by_ac[round(FLAKY_AC * 1e3, 4)]
    assert repaired["status"] == "ok" and repaired["status_before_repair"] == "unverified"
    assert repaired["warm_start_from"] == by_ac[0.1]["case_id"]  # the weaker neighbour's solution
    refused = by_ac[round(REFUSED_AC * 1e3, 4)]
    assert refused["status"] == "error" and refused["status_before_repair"] is None
    assert fixed.repaired == 1
    again = run_study(study, tmp_path / "fixed", solve_case=flaky_solve, executor="serial", progress=False)
    assert again.solved_now == 0  # the neighbour solves are remembered across runs
