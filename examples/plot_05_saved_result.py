"""
Reading a saved result
======================

``esail-ocp solve earth-mars`` writes ``results/solve/earth-mars.json``;
:meth:`MinTimeResult.save <esail_ocp.MinTimeResult.save>` writes the same from
Python.  :meth:`MinTimeResult.load <esail_ocp.MinTimeResult.load>` gives back the
whole result, exactly (a JSON round trip): summary, arcs, costates, verification, and everything
the plots need, without solving again.
"""

from pathlib import Path

from esail_ocp import MinTimeResult
from esail_ocp.constants import DAY


def find_saved(relative: str = "results/solve/earth-mars.json") -> Path | None:
    """The committed result, looked for from the working folder upwards."""
    for folder in (Path.cwd(), *Path.cwd().parents):
        if (folder / relative).is_file():
            return folder / relative
    return None


path = find_saved()
if path is None:  # outside a clone of the repository: solve it once (about a second)
    from esail_ocp import get_problem, solve_min_time

    path = solve_min_time(get_problem("earth-mars")).save(Path.cwd() / "earth-mars.json")
result = MinTimeResult.load(path)
print(result.summary())

# %%
# The flat record (one row of a study's table) and the switch times:
record = result.to_record()
print({key: record[key] for key in list(record)[:8]})
print("switch times [d]:", [round(t / DAY, 3) for t in result.switch_times])

# %%
from esail_ocp.mintime.plot import plot_trajectory

fig, ax = plot_trajectory(result)
fig
