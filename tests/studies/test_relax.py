"""The relaxation of a study (Refinement.relax): re-solves from neighbours until the fixed point, with fake solvers.

:func:`branch_solve` has two branches of local optima: the ordinary one (Eq. (5) holds, one coast arc) and a
shorter one (50 days less, Eq. (5) fails, two coast arcs), reached only at one seed cell or from a start on
it.  Continuation from a cold start never finds the shorter branch away from the seed; the relaxation must
carry it to every cell.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest

from esail_ocp.constants import DAY, MM_PER_S2
from esail_ocp.problems.transfers import EARTH_MARS
from esail_ocp.studies import Study, read_summary, run_study
from esail_ocp.studies.refine import Refinement
from esail_ocp.studies.relax import relaxation_pairs, result_key
from tests._fakes import FakeResult, ac_values, fake_solve

REPO = Path(__file__).resolve().parents[2]

SEED = (0.11 * MM_PER_S2, math.radians(25.0))
"""branch_solve finds the shorter branch here from any start."""
SHORTER = 50.0
"""[days] How much shorter the second branch is."""

CALLS: list[tuple[float, float]] = []
"""(a_c, alpha_max) of every branch_solve call in this process (serial executor)."""


def branch_solve(problem, warm_start):
    """fake_solve (with Eq. (5) holding) with a second, shorter branch reached at SEED or from a start on it."""
    CALLS.append((problem.characteristic_acceleration, problem.alpha_max))
    result = fake_solve(problem, warm_start)
    result = replace(result, thrust_time=result.thrust_time_eq5)
    seed = math.isclose(problem.characteristic_acceleration, SEED[0]) and math.isclose(problem.alpha_max, SEED[1])
    if seed or (warm_start is not None and warm_start.coast_arcs == 2):
        return replace(result, flight_time=result.flight_time - SHORTER * DAY, thrust_time=result.thrust_time * 1.05,
                       coast_arcs=2)
    return result


branch_solve.result_type = FakeResult


def _study(**refine) -> Study:
    return Study("relax", EARTH_MARS,
                 axes={"characteristic_acceleration": ac_values(0.1, 0.105, 0.11, 0.115, 0.12),
                       "alpha_max": tuple(math.radians(d) for d in (20.0, 25.0, 30.0))},
                 refine=Refinement(indicators=(), cross_solve=False, relax=True, **refine))


def _ordinary_t_f(record) -> float:
    """t_f of the ordinary branch at a record's case [days]."""
    problem = EARTH_MARS.with_overrides(characteristic_acceleration=record["a_c_mm_s2"] * MM_PER_S2,
                                        alpha_max=math.radians(record["alpha_max_deg"]))
    return fake_solve(problem, None).flight_time / DAY


def test_the_relaxation_carries_the_shorter_branch_to_every_case_and_stops_at_its_fixed_point(tmp_path):
    result = run_study(_study(), tmp_path, solve_case=branch_solve, executor="serial", progress=False)
    assert len(result.records) == 15 and all(r["status"] == "ok" for r in result.records)
    for r in result.records:  # every case on the shorter branch
        assert r["coast_arcs"] == 2 and r["t_f_days"] == pytest.approx(_ordinary_t_f(r) - SHORTER, abs=1e-6)
    stats = result.relaxation
    # the seed and the two cases continued from it (smaller a_c, same alpha_max) start on the shorter branch
    improved = [r for r in result.records if r["t_f_before_repair_days"] is not None]
    assert stats["fixed_point"] and stats["improved"] == len(improved) == 12 and stats["passes"] >= 2
    assert all(r["t_f_before_repair_days"] - r["t_f_days"] == pytest.approx(SHORTER, abs=1e-6) for r in improved)
    assert stats["largest_improvement_days"] == pytest.approx(SHORTER, abs=1e-6)
    assert set(result.stage_times) == {"grid", "refinement", "relaxation"}
    # the fixed point: no neighbour start along either axis improves any case by more than relax_tolerance
    by_cell = {(r["a_c_mm_s2"], r["alpha_max_deg"]): r for r in result.records}
    acs, alphas = sorted({k[0] for k in by_cell}), sorted({k[1] for k in by_cell})
    for (a, b), r in by_cell.items():
        i, j = acs.index(a), alphas.index(b)
        for ni, nj in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
            if 0 <= ni < len(acs) and 0 <= nj < len(alphas):
                start = FakeResult.load(tmp_path / "cases" / f"{by_cell[acs[ni], alphas[nj]]['case_id']}.warm.json")
                again = branch_solve(EARTH_MARS.with_overrides(characteristic_acceleration=a * MM_PER_S2,
                                                               alpha_max=math.radians(b)), start)
                assert again.flight_time / DAY >= r["t_f_days"] - 1e-3


def test_the_relaxation_does_not_depend_on_the_executor(tmp_path):
    from tests._fakes import summary_text

    serial = run_study(_study(), tmp_path / "serial", solve_case=branch_solve, executor="serial", progress=False)
    pool = run_study(_study(), tmp_path / "pool", solve_case=branch_solve, workers=2, progress=False)
    assert summary_text(tmp_path / "serial") == summary_text(tmp_path / "pool")
    assert serial.relaxation == pool.relaxation
    assert "relaxation: " in pool.summary() and "fixed point reached; 12 cases" in pool.summary()


def test_the_relaxation_prunes_continued_from_and_tried_pairs(tmp_path):
    CALLS.clear()
    result = run_study(_study(), tmp_path, solve_case=branch_solve, executor="serial", progress=False)
    grid = len(result.study.cases())
    relaxation_calls = len(CALLS) - grid
    assert relaxation_calls == result.relaxation["solves"] == result.solved_now - grid
    # fewer than every (neighbour, case) pair of every pass: 22 neighbour pairs, both ways, per pass
    assert relaxation_calls < 44 * result.relaxation["passes"]
    records = read_summary(tmp_path)
    tried = set((tmp_path / "neighbour_attempts.txt").read_text().split())
    axes = ("characteristic_acceleration", "alpha_max")
    for source, target, _ in relaxation_pairs(records, axes, result.study.refine):
        assert f"{result_key(source)}>{result_key(target)}" in tried  # nothing left: the fixed point


def _record(case_id, a_c, t_f, *, warm="", before=None, rev=1.0, status="ok"):
    return {"case_id": case_id, "problem": "p", "initial_radius_au": 1.0, "a_c_mm_s2": a_c, "target_radius_au": 1.5,
            "alpha_max_deg": 30.0, "target_phase_deg": None, "status": status, "t_f_days": t_f, "revolutions": rev,
            "warm_start_from": warm, "status_before_repair": before}


def test_relaxation_pairs_follow_the_stated_rule():
    axes = ("characteristic_acceleration",)
    refinement = Refinement(relax=True, relax_revolutions=5.0)
    # a convex line: no bump, nothing changed; only its two ends are tried from their one neighbour
    line = [_record(f"c{k}", 0.1 + 0.01 * k, 1000.0 / (1 + 0.1 * k)) for k in range(5)]
    assert [(s["case_id"], t["case_id"], how) for s, t, how in relaxation_pairs(line, axes, refinement)] == [
        ("c1", "c0", "edge"), ("c3", "c4", "edge")]
    # ... unless an end's result was itself continued from that neighbour: nothing new to try
    line[0]["warm_start_from"], line[4]["warm_start_from"] = "c1", "c3"
    assert relaxation_pairs(line, axes, refinement) == []
    # c2 above the chord of c1 and c3: both are its sources, except c3, which c2 was continued from
    bumped = [dict(r) for r in line]
    bumped[2].update(t_f_days=bumped[2]["t_f_days"] + 10.0, warm_start_from="c3")
    assert [(s["case_id"], t["case_id"], how) for s, t, how in relaxation_pairs(bumped, axes, refinement)] == [
        ("c1", "c2", "bump")]
    # with many revolutions also the neighbours two steps away (c0, c4)
    bumped[2]["revolutions"] = 7.0
    assert {(s["case_id"], how) for s, _, how in relaxation_pairs(bumped, axes, refinement)} == {
        ("c1", "bump"), ("c0", "two steps"), ("c4", "two steps")}
    # a case a re-solve changed is tried on both its neighbours, even the one continued from it
    changed = [dict(r) for r in line]
    changed[3].update(status_before_repair="ok")
    changed[4].update(warm_start_from="c3")
    assert {(s["case_id"], t["case_id"], how) for s, t, how in relaxation_pairs(changed, axes, refinement)} == {
        ("c3", "c2", "changed"), ("c3", "c4", "changed")}
    # an unverified neighbour is no source and no target
    changed[2]["status"] = "unverified"
    assert {t["case_id"] for _, t, _ in relaxation_pairs(changed, axes, refinement)} == {"c4"}


def test_every_distinct_optimum_is_kept_and_a_disagreeing_verdict_is_flagged(tmp_path):
    from esail_ocp.analysis.bands import optima_disagreement_text
    from esail_ocp.analysis.maps import eq5_rows, map_grids, write_map_csv

    result = run_study(_study(), tmp_path, solve_case=branch_solve, executor="serial", progress=False)
    for r in result.records:
        stored = json.loads((tmp_path / "cases" / f"{r['case_id']}.json").read_text())
        optima = stored["optima"]
        assert [e["t_f_days"] for e in optima] == sorted(e["t_f_days"] for e in optima)
        assert optima[0]["t_f_days"] == r["t_f_days"] and optima[0]["coast_arcs"] == 2  # the table shows the shortest
        assert set(optima[0]) == {"t_f_days", "thrust_ratio_eq5", "eq5_holds", "coast_arcs", "revolutions", "from"}
        if r["t_f_before_repair_days"] is None:  # the seed and the cases continued from it: one branch found
            assert r["optima_found"] == 1 and not r["eq5_optima_disagree"]
            continue
        assert r["optima_found"] == 2 and r["eq5_optima_disagree"]
        assert [e["eq5_holds"] for e in optima] == [False, True]
        assert optima[1]["from"].startswith("continuation") or optima[1]["from"] == "cold"
        assert optima[0]["from"].split()[0] in ("bump", "changed", "two steps", "edge")
    rows = read_summary(tmp_path)
    assert sum(r["eq5_optima_disagree"] for r in rows) == 12
    grids = map_grids(rows, "alpha_max_deg")
    cells = read_summary(write_map_csv(grids, tmp_path / "map.csv"))
    assert sum(c["eq5_optima_disagree"] is True for c in cells) == 12
    assert {c["optima_found"] for c in cells} == {1, 2}
    assert sum(r["eq5_optima_disagree"] for r in eq5_rows(grids)) == 12
    assert "12 of the 15 verified cases" in optima_disagreement_text(rows)


def test_a_relaxed_study_run_again_makes_no_solver_call(tmp_path):
    run_study(_study(), tmp_path, solve_case=branch_solve, executor="serial", progress=False)
    table = (tmp_path / "summary.csv").read_text()
    CALLS.clear()
    again = run_study(_study(), tmp_path, solve_case=branch_solve, executor="serial", progress=False)
    assert CALLS == [] and again.solved_now == 0 and again.relaxation["solves"] == 0
    assert again.relaxation["fixed_point"] and (tmp_path / "summary.csv").read_text() == table


@pytest.mark.parametrize("field, value", [("relax_tolerance", 0.0), ("relax_bump", -1.0), ("relax_passes", 0),
                                          ("relax", "yes"), ("relax_revolutions", float("nan"))])
def test_relaxation_settings_are_validated_naming_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        Refinement(**{field: value})


_KILL_RELAXED = """
import sys
sys.path[:0] = [{repo!r}]
from tests.studies.test_relax import _study, branch_solve
from esail_ocp.studies import run_study
run_study(_study(), {out!r}, solve_case=branch_solve, workers=2, progress=False)
"""


def _outcome(directory):
    rows = read_summary(directory)
    return sorted((r["a_c_mm_s2"], r["alpha_max_deg"], r["status"], round(r["t_f_days"], 9), r["coast_arcs"],
                   r["optima_found"], r["eq5_optima_disagree"]) for r in rows)


def test_a_study_killed_between_relaxation_solves_resumes_to_the_same_fixed_point(tmp_path):
    reference = run_study(_study(), tmp_path / "reference", solve_case=branch_solve, executor="serial", progress=False)
    out = tmp_path / "killed"
    attempts = out / "neighbour_attempts.txt"
    proc = subprocess.Popen([sys.executable, "-c", _KILL_RELAXED.format(repo=str(REPO), out=str(out))],
                            env={**os.environ, "ESAIL_FAKE_DELAY": "0.05"}, stderr=subprocess.PIPE,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None:
            if attempts.exists() and len(attempts.read_text().split()) >= 4:
                break  # inside the relaxation, some re-solves stored, more to come
            time.sleep(0.01)
        assert proc.poll() is None, proc.stderr.read().decode()
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    resumed = run_study(_study(), out, solve_case=branch_solve, workers=2, progress=False)
    assert resumed.solved_now > 0 and resumed.relaxation["fixed_point"]
    assert resumed.solved_now < reference.solved_now - len(reference.study.cases())  # the grid is not solved again
    assert _outcome(out) == _outcome(tmp_path / "reference")  # and the same fixed point is reached
