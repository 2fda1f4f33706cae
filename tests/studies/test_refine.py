"""The refinement planner brackets a step of a known function to the requested width."""

from __future__ import annotations

import math

import pytest

from esail_ocp.analysis.bands import eq5_bands
from esail_ocp.studies.refine import Refinement, disagreeing_pairs, plan_round

EDGES = (0.1873, 0.2411)  # mm/s^2: Eq. (5) fails strictly between them in the synthetic records


def _record(a_c_mm_s2: float, status: str = "ok") -> dict:
    inside = EDGES[0] < a_c_mm_s2 < EDGES[1]
    return {"problem": "earth-mars", "initial_radius_au": 1.0, "target_radius_au": 1.524, "alpha_max_deg": 30.0,
            "target_phase_deg": None, "a_c_mm_s2": a_c_mm_s2, "status": status,
            "thrust_ratio_eq5": 1.02 + 0.01 * (a_c_mm_s2 - EDGES[0]) if inside else 1.0 + 1e-8,
            "coast_arcs": 1 if inside else 2, "revolutions": 2.5, "t_f_days": 1000.0 / a_c_mm_s2}


def _refine(values, refinement):
    records = [_record(v) for v in values]
    rounds = 0
    while True:
        plan = plan_round(records, refinement)
        if not plan:
            return records, rounds
        rounds += 1
        assert rounds <= refinement.max_rounds
        records += [_record(value / 1e-3) for _, value in plan]


def test_bisection_brackets_both_edges_to_the_width():
    refinement = Refinement(width=1e-6, indicators=("eq5", "coast_arcs"))
    records, rounds = _refine([0.15, 0.2, 0.25, 0.3], refinement)
    (band,) = eq5_bands(records, refinement)
    for edge, truth in ((band.lower, EDGES[0]), (band.upper, EDGES[1])):
        assert abs(edge.inside - edge.outside) <= 1e-3 * (1 + 1e-9)  # bracket of 0.001 mm/s^2
        assert min(edge.inside, edge.outside) <= truth <= max(edge.inside, edge.outside)
        assert abs(edge.location - truth) <= 0.0005 + 1e-12
    assert band.largest_ratio > 1.02 and EDGES[0] < band.at < EDGES[1]
    assert rounds <= 6  # 0.05 mm/s^2 halved to 0.001: six rounds


def test_agreeing_neighbours_and_failed_cases_are_not_refined():
    refinement = Refinement()
    assert plan_round([_record(v) for v in (0.1, 0.12, 0.14)], refinement) == []
    records = [_record(0.15), _record(0.2, status="failed"), _record(0.3)]
    assert disagreeing_pairs(records, refinement) == []


def test_the_plan_does_not_depend_on_record_order():
    refinement = Refinement()
    records = [_record(v) for v in (0.15, 0.2, 0.25, 0.3, 0.35)]
    forward = [(a["a_c_mm_s2"], v) for a, v in plan_round(records, refinement)]
    backward = [(a["a_c_mm_s2"], v) for a, v in plan_round(records[::-1], refinement)]
    assert forward == backward and len(forward) == 2


def test_a_kink_in_the_flight_time_is_bracketed_by_the_slope_indicator():
    refinement = Refinement(indicators=("slope",), slope_tolerance=0.2, width=1e-6)

    def record(v):
        return dict(_record(v), t_f_days=100.0 * v if v < 0.22 else 22.0 + 400.0 * (v - 0.22))

    records = [record(v) for v in (0.1, 0.15, 0.2, 0.25, 0.3, 0.35)]
    for _ in range(refinement.max_rounds):
        plan = plan_round(records, refinement)
        if not plan:
            break
        records += [record(value / 1e-3) for _, value in plan]
    assert plan == []
    values = sorted(r["a_c_mm_s2"] for r in records)
    below = max(v for v in values if v <= 0.22)
    above = min(v for v in values if v > 0.22)
    assert above - below <= 1e-3 + 1e-12 and len(records) < 30


@pytest.mark.parametrize("kwargs, name", [
    (dict(axis="pitch"), "refine.axis"), (dict(indicators=("nope",)), "refine.indicators"),
    (dict(width=-1.0), "refine.width"), (dict(width=math.nan), "refine.width"),
    (dict(ratio_tolerance=0.0), "refine.ratio_tolerance"), (dict(max_rounds=0), "refine.max_rounds"),
])
def test_bad_refinement_names_the_field(kwargs, name):
    with pytest.raises(ValueError, match=name.replace(".", r"\.")):
        Refinement(**kwargs)


def test_a_failed_midpoint_is_stepped_over_and_the_pair_split_elsewhere():
    refinement = Refinement(width=1e-6)
    records = [_record(0.15), _record(0.185, status="unverified"), _record(0.22)]
    (pair,) = disagreeing_pairs(records, refinement)
    assert (pair[0]["a_c_mm_s2"], pair[1]["a_c_mm_s2"]) == (0.15, 0.22)
    ((_, value),) = plan_round(records, refinement)
    assert value == pytest.approx((0.15 + 0.07 / 3.0) * 1e-3)  # halfway is taken by the failed case
