"""The ``esail-ocp solve`` sub-command: outputs and exit codes."""

import argparse
import json

import pytest

from esail_ocp.cli import solve as solve_cli
from esail_ocp.mintime.result import MinTimeResult


def _run(argv):
    parser = argparse.ArgumentParser()
    solve_cli.add_arguments(parser)
    return solve_cli.main(parser.parse_args(argv))


def test_solve_writes_result_record_and_figures(tmp_path, capsys):
    code = _run(["earth-venus", "--out", str(tmp_path), "--intervals", "30"])
    out = capsys.readouterr().out
    assert code == 0
    assert "flight time" in out and "verification     ok" in out
    result = MinTimeResult.load(tmp_path / "earth-venus.json")
    assert result.success and result.verification.ok
    record = json.loads((tmp_path / "earth-venus_record.json").read_text())
    assert record["t_f_days"] == pytest.approx(result.flight_time / 86400.0)
    for suffix in ("trajectory", "states", "switching"):
        assert (tmp_path / f"earth-venus_{suffix}.png").stat().st_size > 1000


def test_overrides_change_the_problem_and_the_file_name(tmp_path):
    assert _run(["earth-venus", "--ac", "0.2", "--out", str(tmp_path), "--no-plots"]) == 0
    (path,) = [p for p in tmp_path.glob("earth-venus_ac0.2*.json") if not p.name.endswith("_record.json")]
    assert MinTimeResult.load(path).problem.characteristic_acceleration == pytest.approx(0.2e-3)


def test_bad_input_exits_2_with_the_parameter_named(tmp_path, capsys):
    assert _run(["earth-mars", "--alpha-max", "95", "--out", str(tmp_path)]) == 2
    assert "alpha_max" in capsys.readouterr().err
    assert _run(["earth-pluto", "--out", str(tmp_path)]) == 2
    assert "earth-mars" in capsys.readouterr().err


def test_ipopt_failure_exits_nonzero(tmp_path, capsys, monkeypatch):
    real = solve_cli._build

    def starved(args):
        problem, options = real(args)
        return problem, options.with_overrides(max_iterations=3)

    monkeypatch.setattr(solve_cli, "_build", starved)
    assert _run(["earth-mars", "--out", str(tmp_path), "--no-plots"]) == 1
    assert "no optimum" in capsys.readouterr().err


def test_warm_start_from_a_saved_result(tmp_path, capsys):
    assert _run(["earth-venus", "--out", str(tmp_path / "a"), "--no-plots"]) == 0
    capsys.readouterr()
    saved = tmp_path / "a" / "earth-venus.json"
    assert _run(["earth-venus", "--initial-guess", str(saved), "--out", str(tmp_path / "b"), "--no-plots"]) == 0
    assert "structure of the initial guess kept" in capsys.readouterr().out
    assert _run(["earth-venus", "--initial-guess", str(tmp_path / "missing.json"), "--out", str(tmp_path)]) == 2
