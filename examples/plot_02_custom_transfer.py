"""
A transfer of your own
======================

A :class:`~esail_ocp.Transfer` holds the physics (radii, characteristic
acceleration, pitch limit, coasting, phasing), a :class:`~esail_ocp.Collocation`
the numerics.  Both are frozen dataclasses that check themselves and name the bad field.

Here: a faster sail (:math:`a_c = 0.3\\,\\mathrm{mm/s^2}`) with a tighter pitch limit
(:math:`25^\\circ`) to an orbit at 1.3 AU, on a coarser mesh, and then the same transfer at a
different :math:`a_c`, warm-started from the first answer.
"""

import numpy as np

from esail_ocp import Collocation, Transfer, solve_min_time
from esail_ocp.constants import AU, DAY, MM_PER_S2
from esail_ocp.dynamics import analytic

transfer = Transfer(
    name="earth-1.3au",
    initial_radius=1.0 * AU,
    target_radius=1.3 * AU,
    characteristic_acceleration=0.3 * MM_PER_S2,
    alpha_max=np.radians(25.0),
)
options = Collocation(intervals=30, degree=4)
result = solve_min_time(transfer, options)
print(result.summary())

# %%
# Eq. (5) with :math:`h = \sqrt{\mu r}` at both ends gives the thrust time of a bang-coast optimum
# at :math:`|\alpha| = \alpha_{\max}`; the ratio tells whether this transfer has that structure.
eq5 = analytic.thrust_time_circle_to_circle(transfer.initial_radius, transfer.target_radius,
                                            transfer.characteristic_acceleration, transfer.alpha_max)
print(f"thrust time {result.thrust_time / DAY:.2f} d, Eq. (5) {eq5 / DAY:.2f} d, "
      f"ratio {result.thrust_time / eq5:.5f}")

# %%
# Bad input is refused before any solve, naming the field and its range:
try:
    Transfer(target_radius=1.3 * AU, characteristic_acceleration=-1.0)
except ValueError as err:
    print("ValueError:", err)

# %%
# Warm start
# ----------
# Any earlier result can start the next solve (``initial_guess``); along a sweep this is
# continuation, which is what the studies do.
slower = solve_min_time(transfer.with_overrides(characteristic_acceleration=0.25 * MM_PER_S2), options,
                        initial_guess=result)
print(f"a_c = 0.25 mm/s^2: t_f = {slower.flight_time / DAY:.2f} d "
      f"({slower.iterations} Ipopt iterations, warm) against {result.flight_time / DAY:.2f} d at 0.3")

from esail_ocp.mintime.plot import plot_trajectory

fig, ax = plot_trajectory(slower)
fig
