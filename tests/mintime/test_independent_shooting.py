"""Cross-method check: the LGR minimum-time optimum against an independent transcription.

A plain direct multiple shooting (RK4, uniform grid, CasADi Opti), written here
from the model alone and sharing nothing with esail_ocp.mintime.solver but the ODE,
must find the same minimum time to within its own (first-order, switch-smearing)
discretisation error.
"""

import casadi as ca
import numpy as np
import pytest

from esail_ocp.constants import DAY, SUN_AU
from esail_ocp.dynamics.model import esail_ode
from esail_ocp.mintime.solver import solve_min_time
from esail_ocp.problems.transfers import get_problem


def multiple_shooting_min_time(target_au: float, ac_canonical: float, alpha_max: float, n: int, t_guess: float):
    f = esail_ode()
    opti = ca.Opti()
    x = opti.variable(4, n + 1)
    u = opti.variable(2, n)
    t_f = opti.variable()
    h = t_f / n / 4
    for k in range(n):
        xk = x[:, k]
        for _ in range(4):
            k1 = f(xk, u[:, k], ac_canonical)
            k2 = f(xk + h / 2 * k1, u[:, k], ac_canonical)
            k3 = f(xk + h / 2 * k2, u[:, k], ac_canonical)
            k4 = f(xk + h * k3, u[:, k], ac_canonical)
            xk = xk + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        opti.subject_to(x[:, k + 1] == xk)
    opti.subject_to(x[:, 0] == ca.DM([1, 0, 0, 1]))
    opti.subject_to(ca.vertcat(x[0, n], x[2, n], x[3, n]) == ca.DM([target_au, 0, np.sqrt(target_au)]))
    tan_max = np.tan(alpha_max)
    opti.subject_to(u[0, :] >= 0)
    opti.subject_to(u[0, :] ** 2 + u[1, :] ** 2 <= 1)
    opti.subject_to(u[1, :] <= u[0, :] * tan_max)
    opti.subject_to(-u[1, :] <= u[0, :] * tan_max)
    opti.subject_to(t_f >= 0.1)
    opti.minimize(t_f)
    s = np.linspace(0, 1, n + 1)
    sign = 1.0 if target_au > 1 else -1.0
    opti.set_initial(t_f, t_guess)
    opti.set_initial(x[0, :], 1 + (target_au - 1) * s)
    opti.set_initial(x[1, :], s * t_guess / ((1 + target_au) / 2) ** 1.5)
    opti.set_initial(x[3, :], np.sqrt(1 + (target_au - 1) * s))
    opti.set_initial(u[0, :], np.cos(alpha_max))
    opti.set_initial(u[1, :], sign * np.sin(alpha_max))
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes", "max_iter": 3000, "tol": 1e-10})
    sol = opti.solve()
    return sol.value(t_f)


@pytest.mark.slow
@pytest.mark.parametrize("name, t_guess_days", [("earth-mars", 1800.0), ("earth-venus", 1100.0)])
def test_lgr_optimum_matches_independent_multiple_shooting(name, t_guess_days):
    problem = get_problem(name)
    result = solve_min_time(problem)
    assert result.success and result.verification.ok
    t_ms = multiple_shooting_min_time(
        problem.target_radius / SUN_AU.length,
        problem.characteristic_acceleration / SUN_AU.acceleration,
        problem.alpha_max,
        n=300,
        t_guess=t_guess_days * DAY / SUN_AU.time,
    ) * SUN_AU.time
    # 300 uniform RK4 intervals of ~6 days each smear the four switches; measured: Earth-Mars
    # 1782.31 d (n = 300) and 1782.24 d (n = 800) against the LGR 1782.23 d.
    assert abs(t_ms - result.flight_time) / DAY < 0.25
