"""Threads share one process's CasADi objects: the package serialises its solves, so a threaded executor works."""

from __future__ import annotations

import concurrent.futures as cf

from esail_ocp.constants import MM_PER_S2
from esail_ocp.problems import EARTH_MARS
from esail_ocp.studies import Study, run_study


def test_a_real_study_on_two_threads_gives_the_serial_table(tmp_path):
    # two threads solving at once corrupted the heap before interrupts.CASADI_LOCK (an abort, not an exception)
    study = Study("threads", EARTH_MARS, axes={"characteristic_acceleration": (0.3 * MM_PER_S2, 0.5 * MM_PER_S2)},
                  chain_length=1)
    with cf.ThreadPoolExecutor(2) as pool:
        threaded = run_study(study, tmp_path / "threads", executor=pool, progress=False)
    serial = run_study(study, tmp_path / "serial", executor="serial", progress=False)
    assert threaded.count("ok") == serial.count("ok") == 2
    assert threaded.column("t_f_days") == serial.column("t_f_days")
