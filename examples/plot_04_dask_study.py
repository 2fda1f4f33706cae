"""
A study on a Dask cluster
=========================

``run_study(..., executor=client)`` takes a ``distributed.Client``: the continuation chains
become Dask tasks, and each finished case is still written at once by this process, so a lost
worker costs only its chain.  On a real cluster the client connects to the scheduler
(``Client("tcp://HOST:8786")``, or ``esail-ocp study NAME --scheduler tcp://HOST:8786`` from the
shell); here a :class:`~distributed.LocalCluster` of two in-process workers stands in for it.

Needs the ``dask`` extra: ``pip install ".[dask]"``.
"""

import tempfile
from pathlib import Path

import numpy as np
from distributed import Client, LocalCluster

from esail_ocp import Study, run_study
from esail_ocp.constants import MM_PER_S2

# chain_length=1 makes every case its own chain (solved cold), so the three cases run side by side.
study = Study(
    name="venus-ac-dask",
    problem="earth-venus",
    axes={"characteristic_acceleration": np.array([0.3, 0.4, 0.5]) * MM_PER_S2},
    chain_length=1,
)
out = Path(tempfile.mkdtemp()) / study.name

with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster, \
        Client(cluster) as client:
    print(f"{len(client.scheduler_info()['workers'])} workers")
    result = run_study(study, out, executor=client, progress=False)

print(result.summary())
for record in result.records:
    print(f"a_c = {record['a_c_mm_s2']:.2f} mm/s^2: t_f = {record['t_f_days']:.2f} d ({record['status']})")
