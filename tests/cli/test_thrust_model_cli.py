"""``--thrust-model`` of ``esail-ocp solve`` and ``esail-ocp study``."""

from __future__ import annotations

import argparse
import json

from esail_ocp.cli import solve as solve_cli
from esail_ocp.cli import study as study_cli


def _parse(module, argv):
    parser = argparse.ArgumentParser()
    module.add_arguments(parser)
    return parser.parse_args(argv)


def test_solve_huo2018_writes_its_files(tmp_path):
    code = solve_cli.main(_parse(solve_cli, ["earth-venus", "--thrust-model", "huo2018", "--out", str(tmp_path),
                                             "--no-plots"]))
    assert code == 0
    record = json.loads((tmp_path / "earth-venus_huo2018_record.json").read_text())
    assert record["status"] == "ok" and abs(record["t_f_days"] - 2067.815) < 0.01  # results/huo2018


def test_solve_bad_thrust_model_or_parameter_exits_2_naming_it(tmp_path, capsys):
    assert solve_cli.main(_parse(solve_cli, ["earth-mars", "--thrust-model", "huo", "--out", str(tmp_path)])) == 2
    assert "thrust_model must be one of" in capsys.readouterr().err
    argv = ["earth-mars", "--thrust-model", "huo2018", "--alpha-max", "20", "--out", str(tmp_path)]
    assert solve_cli.main(_parse(solve_cli, argv)) == 2
    assert "alpha_max" in capsys.readouterr().err


def test_study_thrust_model_makes_the_law_an_axis():
    study = study_cli._study_from_args(_parse(study_cli, ["ac-sweep", "--thrust-model", "ideal", "huo2018",
                                                          "--ac", "0.1", "0.2"]))
    assert [p.name for p in study.base_problems] == ["earth-mars", "earth-mars-huo2018", "earth-venus",
                                                     "earth-venus-huo2018"]
    assert len(study.cases()) == 8
    assert {c.problem.thrust_model for c in study.cases()} == {"ideal", "huo2018"}
