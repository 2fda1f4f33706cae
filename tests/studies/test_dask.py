"""The Dask path of run_study, against a LocalCluster that the test starts itself.

Skipped when the optional extra is not installed (``pip install .[dask]``).
"""

from __future__ import annotations

import pytest

distributed = pytest.importorskip("distributed", reason="Dask distributed not installed: pip install '.[dask]'")

from esail_ocp.studies.run import run_study  # noqa: E402
from tests import _fakes  # noqa: E402


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as c:
        yield c


@pytest.fixture(scope="module")
def tcp_cluster():
    """Workers in this process, but a scheduler on a TCP port: what ``--scheduler`` accepts (no inproc://)."""
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                  dashboard_address=":0") as c:
        yield c


def test_dask_client_gives_the_serial_table(tmp_path, cluster):
    study = _fakes.small_study()
    serial = run_study(study, tmp_path / "serial", solve_case=_fakes.fake_solve, executor="serial",
                       progress=False)
    with distributed.Client(cluster) as client:
        dask = run_study(study, tmp_path / "dask", solve_case=_fakes.fake_solve, executor=client, progress=False)
        assert client.status == "running"  # a client handed in is left open
    assert dask.solved_now == 12 and dask.count("ok") == 12
    assert (tmp_path / "serial" / "summary.csv").read_text() == (tmp_path / "dask" / "summary.csv").read_text()
    assert serial.records == dask.records


def test_dask_scheduler_address_and_resume(tmp_path, cluster):
    study = _fakes.small_study()
    first = run_study(study.with_overrides(axes={"characteristic_acceleration": _fakes.ac_values(0.05, 0.08, 0.1)}),
                      tmp_path, solve_case=_fakes.fake_solve, executor=cluster.scheduler_address,
                      progress=False)
    assert first.solved_now == 6
    rest = run_study(study, tmp_path, solve_case=_fakes.fake_solve, executor=cluster.scheduler_address,
                     progress=False)
    assert rest.solved_now == 6 and rest.complete and rest.count("ok") == 12


def test_dask_failures_are_recorded(tmp_path, cluster):
    from esail_ocp.studies.run import Study

    study = Study("f", "earth-mars",
                  axes={"characteristic_acceleration": _fakes.ac_values(0.5, 0.4, 0.3, 0.2)}, chain_length=2)
    with distributed.Client(cluster) as client:
        result = run_study(study, tmp_path, solve_case=_fakes.fake_solve, executor=client, progress=False)
    assert [r["status"] for r in result.records] == ["ok", "error", "failed", "ok"]


def test_cli_scheduler_option(tmp_path, tcp_cluster, capsys):
    import argparse

    from esail_ocp.cli import study as study_cli

    parser = argparse.ArgumentParser()
    study_cli.add_arguments(parser)
    args = parser.parse_args(["ac-sweep", "--ac", "0.1", "0.2", "--out", str(tmp_path), "--no-progress",
                              "--scheduler", tcp_cluster.scheduler_address,
                              "--solver", f"{_fakes.fake_solve.__module__}:fake_solve"])
    assert study_cli.main(args) == 0
    assert "4/4 cases, 4 ok" in capsys.readouterr().out
