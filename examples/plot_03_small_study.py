"""
A small parameter study
=======================

A :class:`~esail_ocp.Study` is a base transfer plus the axes to sweep, checked
when it is built, before any solve.  :func:`~esail_ocp.run_study` solves the cases
along each continuation chain, each warm-started from its solved neighbour, and writes every
finished case at once (a JSON record, and ``summary.csv`` rewritten from the records).  Run again
on the same folder, it skips what is done: a study that was killed resumes where it stopped.

Four values of :math:`a_c` to Mars, in this process (``executor="serial"``), into a temporary
folder.
"""

import tempfile
from pathlib import Path

import numpy as np

from esail_ocp import Study, read_summary, run_study
from esail_ocp.constants import MM_PER_S2

study = Study(
    name="mars-ac-demo",
    problem="earth-mars",
    axes={"characteristic_acceleration": np.array([0.3, 0.35, 0.4, 0.45]) * MM_PER_S2},
    description="Earth-Mars, four a_c values",
)
print(f"{len(study.cases())} cases")

out = Path(tempfile.mkdtemp()) / study.name
result = run_study(study, out, executor="serial", progress=False)
print(result.summary())

# %%
# The table
# ---------
# One row per case, in case order (``summary.csv``); the same rows come back from
# :func:`~esail_ocp.read_summary`.
for row in read_summary(out / "summary.csv"):
    print(f"a_c = {float(row['a_c_mm_s2']):.2f} mm/s^2: t_f = {float(row['t_f_days']):7.2f} d, "
          f"thrust time / Eq. (5) = {float(row['thrust_ratio_eq5']):.6f}, {row['status']}, {row['start']} start")

# %%
# Resuming
# --------
# The same call on the same folder finds every case recorded and solves nothing.
again = run_study(study, out, executor="serial", progress=False)
print(f"solved now: {again.solved_now} of {len(again.records)}")

# %%
# A figure of the study
# ---------------------
from esail_ocp.analysis.plot import plot_flight_time_vs_ac

fig, ax = plot_flight_time_vs_ac(result.records)
fig
