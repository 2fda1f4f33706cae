"""A study over departure dates: the date axis, its records' date columns, its lines and its figure (a fake
solver: the machinery, not the optimum)."""

from __future__ import annotations

import math

import matplotlib
import pytest

from esail_ocp.constants import DAY, MM_PER_S2
from esail_ocp.problems.rendezvous import EARTH_MARS_RENDEZVOUS
from esail_ocp.problems.studies import LAUNCH_WINDOW_MARS, LAUNCH_WINDOW_VENUS, WINDOW_DATES
from esail_ocp.studies import Study, run_study
from esail_ocp.studies.refine import Refinement
from esail_ocp.studies.relax import relaxation_pairs

matplotlib.use("Agg")


class _Result:
    def __init__(self, problem, warm):
        self.problem = problem
        self.success = True
        self.status = "Solve_Succeeded"
        self.message = ""
        # a launch window's shape: t_f falls and rises with the date
        self.flight_time = (600.0 + 100.0 * math.sin(problem.departure_jd / 120.0)) * DAY
        self.thrust_time = 0.9 * self.flight_time
        self.thrust_time_eq5 = 0.8 * self.flight_time
        self.iterations = 10 if warm is not None else 30
        self.wall_time = 1e-3
        self.verification = type("V", (), {"ok": True, "message": ""})()

    @property
    def arrival_date(self) -> str:
        from esail_ocp.ephemeris import iso_date
        return iso_date(self.problem.departure_jd + self.flight_time / DAY, "minute")


def _solve(problem, warm_start):
    return _Result(problem, warm_start)


@pytest.fixture()
def window(tmp_path):
    study = Study("w", EARTH_MARS_RENDEZVOUS.with_overrides(characteristic_acceleration=1.0 * MM_PER_S2),
                  axes={"departure_date": WINDOW_DATES[:6]}, continuation_axis="departure_date", descending=False,
                  chain_length=3)
    return run_study(study, tmp_path, solve_case=_solve, executor="serial", progress=False)


def test_the_records_carry_the_dates(window):
    records = sorted(window.records, key=lambda r: r["departure_jd"])
    assert [r["departure_date"] for r in records] == list(WINDOW_DATES[:6])
    for r in records:
        assert r["arrival_date"] > r["departure_date"]
        assert math.isclose(r["departure_jd"] + r["t_f_days"], _jd(r["arrival_date"]), abs_tol=1e-3)
    # chronological chains of three, each after the first warm-started from the previous date
    assert [r["chain_position"] for r in records] == [0, 1, 2, 0, 1, 2]


def _jd(iso: str) -> float:
    from esail_ocp.ephemeris import parse_date
    return parse_date(iso)


def test_the_relaxation_sees_one_line_along_the_dates(window):
    pairs = relaxation_pairs(window.records, ["departure_date"], Refinement(indicators=(), cross_solve=False))
    # the chain starts (no warm neighbour inside their chain) have a neighbour across the cut to try
    targets = {t["departure_date"] for _, t, _ in pairs}
    assert WINDOW_DATES[3] in targets or WINDOW_DATES[0] in targets


def test_a_window_gets_the_figure_of_t_f_against_the_date(window, tmp_path):
    from esail_ocp.analysis import write_study_figures
    assert [p.name for p in write_study_figures(window.records, tmp_path)] == ["flight_time_vs_departure.png"]


def test_the_shipped_windows():
    for study in (LAUNCH_WINDOW_MARS, LAUNCH_WINDOW_VENUS):
        cases = study.cases()
        assert len(cases) == 2 * len(WINDOW_DATES) >= 60
        dates = sorted({c.problem.departure_date for c in cases})
        assert dates[0] == "2028-01-01" and dates[-1] == "2033-12-10"  # six years, 70 days apart
        assert {c.problem.characteristic_acceleration for c in cases} == {0.1 * MM_PER_S2, 1.0 * MM_PER_S2}


def test_a_bad_date_on_the_axis_names_it():
    with pytest.raises(ValueError, match=r"departure_date\[1\] = '2030-13-01'"):
        Study("bad", EARTH_MARS_RENDEZVOUS, axes={"departure_date": ("2030-01-01", "2030-13-01")})
