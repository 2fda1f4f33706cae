"""Minimum time under the Huo-Mengali-Quarta (2018) thrust law: the problem field, the control sets, the solve.

Reference values are this package's (no published huo2018 minimum times exist):
Earth-Mars, a_c = 0.1 mm/s^2, huo2018: t_f = 3329.39 d (``results/huo2018/README.md``).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from esail_ocp.constants import DAY, MM_PER_S2
from esail_ocp.mintime import solve_min_time
from esail_ocp.mintime.controls import control_set, free_forms
from esail_ocp.mintime.guess import analytic_guess, eq5_thrust_time
from esail_ocp.mintime.pmp import sign_violations
from esail_ocp.mintime.problem import Collocation, Transfer
from esail_ocp.problems import get_problem

MARS = get_problem("earth-mars")
HUO_MARS = MARS.with_overrides(thrust_model="huo2018")
HUO_MARS_DAYS = 3329.39  # this package, results/huo2018: huo2018 Earth-Mars, a_c = 0.1 mm/s^2


def test_transfer_names_a_bad_thrust_model_or_parameter():
    with pytest.raises(ValueError, match="thrust_model must be one of"):
        MARS.with_overrides(thrust_model="huo")
    with pytest.raises(ValueError, match="alpha_max is a parameter of the 'ideal' thrust model"):
        MARS.with_overrides(thrust_model="huo2018", alpha_max=math.radians(20))
    assert MARS.thrust.name == "ideal" and MARS.thrust.alpha_max == MARS.alpha_max
    assert HUO_MARS.thrust.name == "huo2018"
    assert Transfer(**HUO_MARS.to_dict()) == HUO_MARS


def test_phase_kinds_follow_the_law():
    def kinds(problem, roles):
        return problem.thrust.phase_kinds(roles)

    assert kinds(MARS, ("sector", "thrust", "coast")) == ("sector", "thrust", "coast")
    assert kinds(HUO_MARS, ("sector", "pitch", "thrust", "coast")) == ("huo-pitch", "huo-pitch", "huo-thrust", "coast")
    with pytest.raises(ValueError, match="'huo-hull' is not one of thrust_model 'ideal'"):
        kinds(MARS, ("huo-hull",))
    assert {"huo-hull", "huo-pitch"} <= set(free_forms()) and control_set("huo-thrust").name == "huo-thrust"
    Collocation(control_form="huo-hull")  # a free-throttle set of the registry


@pytest.mark.parametrize("name", ["huo-hull", "huo-cone", "huo-pitch", "huo-thrust"])
def test_huo_sets_round_trip_a_guess(name):
    cs = control_set(name)
    guess = analytic_guess(HUO_MARS, 1.2 * eq5_thrust_time(HUO_MARS))
    u = guess.controls[:5]
    np.testing.assert_allclose(cs.model_controls(cs.decision_controls(u)), u if cs.arc_kind is None else
                               u / np.hypot(u[:, 0], u[:, 1])[:, None] * np.hypot(*cs.model_controls(
                                   cs.decision_controls(u))[0]), atol=1e-12)
    pitch, tau = cs.pitch_throttle(u)
    assert np.allclose(pitch, math.radians(45)) and np.allclose(tau, 1 / 1.2)
    # the CasADi and numpy forms agree
    v = cs.decision_controls(u)
    col = np.asarray(cs.model_controls(ca.DM(v[0]))).ravel()
    assert np.allclose(col, cs.model_controls(v)[0])


def test_huo_eq5_thrust_time_is_twice_the_ideal():
    assert eq5_thrust_time(HUO_MARS) == pytest.approx(2 * eq5_thrust_time(MARS), rel=1e-12)
    assert eq5_thrust_time(HUO_MARS) / DAY == pytest.approx(3233.62, abs=0.01)


def test_huo_earth_mars_is_converged_verified_and_bang_coast():
    r = solve_min_time(HUO_MARS)
    assert r.success and r.verification.ok, r.message
    assert r.flight_time / DAY == pytest.approx(HUO_MARS_DAYS, abs=0.01)
    assert r.coast_arcs == 1
    assert sign_violations(r.switching_function_canonical, r.throttle) == 0
    thrust = [a for a in r.arcs if a.kind == "thrust"]
    # not a constant sail pitch: it sweeps from ~35 deg towards the 54.7 deg of the largest cone angle
    assert math.degrees(thrust[0].pitch_max - thrust[0].pitch_min) > 15
    assert math.degrees(max(a.pitch_max for a in thrust)) < 54.74 + 0.01


@pytest.mark.slow
@pytest.mark.parametrize("scale", [0.9, 1.1, 1.3, 1.6, 2.0])
def test_huo_earth_mars_same_optimum_from_other_guesses(scale):
    r = solve_min_time(HUO_MARS, initial_guess=analytic_guess(HUO_MARS, scale * eq5_thrust_time(HUO_MARS)))
    assert r.success and r.verification.ok, r.message
    assert r.flight_time / DAY == pytest.approx(HUO_MARS_DAYS, abs=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["earth-mars", "earth-venus"])
def test_huo_finer_mesh_changes_tf_by_less_than_0_01_day(name):
    problem = get_problem(name).with_overrides(thrust_model="huo2018")
    base = solve_min_time(problem)
    fine = solve_min_time(problem, Collocation(intervals=80, phase_intervals=120, degree=5))
    assert base.success and fine.success and base.verification.ok and fine.verification.ok
    assert abs(fine.flight_time - base.flight_time) / DAY < 0.01


@pytest.mark.slow
def test_huo_lower_ac_still_solves():
    problem = HUO_MARS.with_overrides(characteristic_acceleration=0.2 * MM_PER_S2)
    r = solve_min_time(problem)
    assert r.success and r.verification.ok, r.message
