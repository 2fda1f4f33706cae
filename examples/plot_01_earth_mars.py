"""
Earth-Mars minimum-time rendezvous
==================================

The paper's headline case: an E-sail with characteristic acceleration
:math:`a_c = 0.1\\,\\mathrm{mm/s^2}` and pitch limit :math:`\\alpha_{\\max} = 30^\\circ` goes from
Earth's circular orbit (1 AU) to Mars' (1.524 AU) in minimum time.  Quarta & Mengali give
1782 days, 1617 of them thrusting, which is the thrust time of Eq. (5).

:func:`~esail_ocp.solve_min_time` returns a frozen
:class:`~esail_ocp.MinTimeResult`: it never raises on a numerical failure, so
check ``success`` (Ipopt converged) and ``verification.ok`` (the optimum re-integrated at 1e-12
meets Mars' orbit) before trusting it.
"""

# %%
# Solve
# -----
# The named problems come from :func:`esail_ocp.get_problem`; the default numerics
# (:class:`~esail_ocp.Collocation`) are those of the README's table.
from esail_ocp import get_problem, solve_min_time
from esail_ocp.constants import DAY

problem = get_problem("earth-mars")
result = solve_min_time(problem)
print(result.summary())

# %%
# The numbers
# -----------
# SI everywhere: times in seconds, radii in metres, angles in radians.
print(f"converged and verified: {result.success and result.verification.ok}")
print(f"flight time {result.flight_time / DAY:.2f} d, thrust time {result.thrust_time / DAY:.2f} d")
print(f"thrust time / Eq. (5): {result.thrust_ratio:.6f}")

# %%
# The trajectory
# --------------
# Thrust arcs solid, coast arcs dashed; the parking and target orbits in thin grey.
from esail_ocp.mintime.plot import plot_states_controls, plot_switching_function, plot_trajectory

fig, ax = plot_trajectory(result)
fig

# %%
# States and controls against time
# --------------------------------
fig, axes = plot_states_controls(result)
fig

# %%
# The switching function
# ----------------------
# From the costates of the NLP multipliers: the necessary conditions ask for thrust where it is
# positive and for coasting where it is negative, which is what the throttle does.
fig, axes = plot_switching_function(result)
fig
