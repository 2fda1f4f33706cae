"""Package version and solver source hash in each case record; stale records on resume."""

from __future__ import annotations

import hashlib
import importlib
import json
import sys
from pathlib import Path

import pytest

import esail_ocp
from esail_ocp.studies import provenance
from esail_ocp.studies.records import read_summary
from esail_ocp.studies.run import MinTimeSolver, run_study
from tests._fakes import fake_solve, small_study


def _run(study, directory, **kw):
    return run_study(study, directory, solve_case=fake_solve, executor="serial", progress=False, **kw)


def _edit_records(directory: Path, change) -> None:
    for path in (directory / "cases").glob("*.json"):
        if not path.name.endswith(".warm.json"):
            record = json.loads(path.read_text())
            change(record)
            path.write_text(json.dumps(record))


def test_every_record_names_the_package_version_and_the_solver_source(tmp_path):
    result = _run(small_study(), tmp_path)
    expected = provenance.solver_source_hash(fake_solve)
    assert len(expected) == 64 and int(expected, 16) >= 0
    assert {r["package_version"] for r in result.records} == {esail_ocp.__version__}
    assert {r["solver_source_hash"] for r in result.records} == {expected}
    back = read_summary(tmp_path)
    assert {r["package_version"] for r in back} == {esail_ocp.__version__}  # text, even if it looks like a number
    assert {r["solver_source_hash"] for r in back} == {expected}
    assert result.stale == 0 and "another solver source" not in result.summary()


def test_the_fake_solver_is_hashed_by_its_module_and_the_ipopt_solver_by_three_wings():
    assert provenance.solver_source_modules(fake_solve) == ("tests._fakes",)
    assert provenance.solver_source_modules(MinTimeSolver()) == (
        "esail_ocp.mintime", "esail_ocp.collocation", "esail_ocp.dynamics")
    ipopt = provenance.solver_source_hash(MinTimeSolver())
    assert ipopt != provenance.solver_source_hash(fake_solve)
    assert ipopt == provenance.solver_source_hash(MinTimeSolver(options="other numerics"))  # the code, not the options


def test_the_hash_is_of_the_source_text_and_computed_once_per_process(tmp_path, monkeypatch):
    package = tmp_path / "hashme"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "core.py").write_text("X = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    importlib.invalidate_caches()
    first = provenance.module_source_hash(("hashme",))
    digest = hashlib.sha256()
    digest.update(b"module hashme\0")
    for relative, text in (("hashme/__init__.py", b""), ("hashme/core.py", b"X = 1\n")):
        digest.update(relative.encode() + b"\0" + text + b"\0")
    assert first == digest.hexdigest()  # independent recomputation of the documented scheme
    (package / "core.py").write_text("X = 2\n")
    assert provenance.module_source_hash(("hashme",)) == first  # cached: once per process
    provenance.module_source_hash.cache_clear()
    assert provenance.module_source_hash(("hashme",)) != first  # a new process sees the new code
    sys.modules.pop("hashme", None)


def test_records_from_another_solver_source_are_reported_and_kept_by_default(tmp_path):
    study = small_study()
    _run(study, tmp_path)
    victims = {c.case_id for c in study.cases()[:3]}
    _edit_records(tmp_path, lambda r: r.update(solver_source_hash="0" * 64) if r["case_id"] in victims else None)
    with pytest.warns(UserWarning, match="3 stored cases .* another solver source"):
        kept = _run(study, tmp_path)
    assert kept.stale == 3 and kept.solved_now == 0
    assert "3 stored cases were solved by another solver source: kept" in kept.summary()
    assert sum(r["solver_source_hash"] == "0" * 64 for r in kept.records) == 3  # the rows say which code made them

    resolved = _run(study, tmp_path, resume_stale=False)
    assert resolved.stale == 3 and resolved.solved_now == 3 and "solved again" in resolved.summary()
    assert {r["solver_source_hash"] for r in resolved.records} == {provenance.solver_source_hash(fake_solve)}
    assert _run(study, tmp_path).stale == 0  # now all current


def test_records_of_older_folders_without_the_fields_are_stale(tmp_path):
    study = small_study()
    reference = _run(study, tmp_path / "ref")
    _run(study, tmp_path)
    _edit_records(tmp_path, lambda r: [r.pop("package_version"), r.pop("solver_source_hash")])
    with pytest.warns(UserWarning, match="12 stored cases"):
        assert _run(study, tmp_path).stale == 12
    again = _run(study, tmp_path, resume_stale=False)
    assert again.stale == 12 and again.solved_now == 12
    assert [r["t_f_days"] for r in again.records] == [r["t_f_days"] for r in reference.records]


def test_a_changed_solver_source_makes_every_record_stale(tmp_path, monkeypatch):
    study = small_study()
    _run(study, tmp_path)
    from esail_ocp.studies import run as run_module

    monkeypatch.setattr(run_module, "solver_source_hash", lambda solver: "f" * 64)  # as after an edit of _fakes.py
    result = _run(study, tmp_path, resume_stale=False)
    assert result.stale == 12 and result.solved_now == 12
    assert {r["solver_source_hash"] for r in result.records} == {"f" * 64}
