"""The study store: warm-start caches through the result's JSON round trip (no pickle), atomic files."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from esail_ocp.mintime.result import MinTimeResult
from esail_ocp.studies import store as store_module
from esail_ocp.studies.run import run_study
from esail_ocp.studies.store import JSONWarmStart, ResultStore, atomic_write
from tests._fakes import FakeResult, fake_solve, small_study, summary_text

REPO = Path(__file__).resolve().parents[2]
EARTH_MARS_RESULT = REPO / "results" / "solve" / "earth-mars.json"


def test_the_store_does_not_use_pickle():
    source = Path(store_module.__file__).read_text()
    assert "pickle" not in source


def test_a_min_time_result_round_trips_exactly_through_the_warm_start_cache(tmp_path):
    result = MinTimeResult.load(EARTH_MARS_RESULT)
    store = ResultStore(tmp_path)  # MinTimeResult JSON by default
    store.write_record({"case_id": "c1"}, result)
    assert store.warm_start_path("c1").name == "c1.warm.json"
    assert sorted(p.name for p in (tmp_path / "cases").iterdir()) == ["c1.json", "c1.warm.json"]
    back = store.load_solution("c1")
    assert isinstance(back, MinTimeResult)
    for name in ("t", "states", "controls", "pitch_angle", "throttle"):
        assert np.array_equal(getattr(back, name), getattr(result, name), equal_nan=True)
    assert back.problem == result.problem and back.arcs == result.arcs and back.summary() == result.summary()
    assert set(store.load_records()) == {"c1"}  # the cache is not mistaken for a record


def test_a_solution_without_the_json_round_trip_only_loses_the_warm_start(tmp_path):
    store = ResultStore(tmp_path)  # expects MinTimeResult; a FakeResult is not cached
    fake = fake_solve(small_study().cases()[0].problem, None)
    store.write_record({"case_id": "c1", "status": "ok"}, fake)
    assert not store.warm_start_path("c1").exists() and store.load_solution("c1") is None
    assert set(store.load_records()) == {"c1"}
    with_codec = ResultStore(tmp_path / "fake", JSONWarmStart(FakeResult))
    with_codec.write_record({"case_id": "c1"}, fake)
    assert with_codec.load_solution("c1") == fake


def test_an_unreadable_cache_gives_a_cold_start_and_the_same_table(tmp_path):
    study = small_study()
    run_study(study, tmp_path / "ref", solve_case=fake_solve, executor="serial", progress=False)
    part = ResultStore(tmp_path / "part", JSONWarmStart(FakeResult))
    reference = ResultStore(tmp_path / "ref", JSONWarmStart(FakeResult))
    records = reference.load_records()
    firsts = [r for r in records.values() if r["chain_position"] == 0]
    for r in firsts:  # as if killed after the first case of every chain, with torn or foreign caches
        part.write_record(r, reference.load_solution(r["case_id"]))
    part.warm_start_path(firsts[0]["case_id"]).write_text('{"format": "tests.FakeResult/1", "succ')
    part.warm_start_path(firsts[1]["case_id"]).write_text('{"format": "esail_ocp.MinTimeResult/1"}')
    assert part.load_solution(firsts[0]["case_id"]) is None and part.load_solution(firsts[1]["case_id"]) is None
    resumed = run_study(study, tmp_path / "part", solve_case=fake_solve, executor="serial", progress=False)
    assert resumed.solved_now == 8 and resumed.count("ok") == 12
    cold_again = {r["case_id"] for r in resumed.records if r["chain_position"] == 1 and r["warm_start_from"] == ""}
    broken = {firsts[0]["case_id"], firsts[1]["case_id"]}
    assert len(cold_again) == 2  # the neighbours of the two broken caches started cold ...
    assert not broken & {r["warm_start_from"] for r in resumed.records}
    intact = [r for r in resumed.records if r["chain_position"] > 0 and r["case_id"] not in cold_again]
    assert intact and all(r["iterations"] == 8 for r in intact)  # ... the others warm, as without the kill
    assert summary_text(tmp_path / "part").count("\n") == summary_text(tmp_path / "ref").count("\n")


def test_a_failed_case_leaves_no_cache_behind(tmp_path):
    store = ResultStore(tmp_path, JSONWarmStart(FakeResult))
    fake = fake_solve(small_study().cases()[0].problem, None)
    store.write_record({"case_id": "c1", "status": "ok"}, fake)
    assert store.warm_start_path("c1").exists()
    store.write_record({"case_id": "c1", "status": "failed"}, None)  # solved again, now without a solution
    assert not store.warm_start_path("c1").exists()


def test_atomic_write_leaves_the_old_file_when_the_writer_fails(tmp_path):
    path = tmp_path / "f.json"
    path.write_text("old")

    def broken(tmp: Path) -> None:
        tmp.write_text("half")
        raise RuntimeError("killed")

    try:
        atomic_write(path, broken)
    except RuntimeError:
        pass
    assert path.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["f.json"]
