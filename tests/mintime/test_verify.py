"""Verification by re-integration, the piecewise control, costates and the switching function (pmp.py)."""

import math

import numpy as np
import pytest

from esail_ocp.constants import AU, DAY, SUN_AU
from esail_ocp.mintime.pmp import switching_function
from esail_ocp.mintime.solver import solve_min_time
from esail_ocp.mintime.structure import Arc, detect_arcs
from esail_ocp.mintime.verify import piecewise_controls, verify_controls
from esail_ocp.problems import EARTH_MARS

ALPHA = math.radians(30.0)


@pytest.fixture(params=["earth_mars", "earth_venus"])
def result(request):
    return request.getfixturevalue(request.param)  # the session's reference solves (conftest.py)


def test_reintegrated_optimum_meets_the_target(result):
    v = result.verification
    assert v.ok, v.message
    # the bar: 1e-6 AU in radius, the same fraction of the canonical units in r_dot and h
    assert v.miss_radius < 1e-6 * AU
    assert v.miss_radial_velocity < 1e-6 * SUN_AU.velocity
    assert v.miss_angular_momentum < 1e-6 * SUN_AU.angular_momentum
    # a bang-coast solution with refined switch times does far better than the bar
    assert v.miss_radius < 1e-8 * AU
    assert v.pieces == len(result.arcs)


def test_verification_catches_a_wrong_switch_time(result):
    # moving one switch by a day must be seen: the check is not vacuous
    arcs = list(result.arcs)
    a, b = arcs[0], arcs[1]
    arcs[0] = Arc(a.kind, a.start, a.end + DAY, a.pitch_angle, a.pitch_min, a.pitch_max, a.throttle_min)
    arcs[1] = Arc(b.kind, b.start + DAY, b.end, b.pitch_angle, b.pitch_min, b.pitch_max, b.throttle_min)
    v = verify_controls(result.problem, result.t, result.controls, tuple(arcs), result.flight_time,
                        result.options.verify_tolerance)
    assert not v.ok and "EXCEEDS" in v.message
    assert v.miss_radius > 100 * result.verification.miss_radius


def test_piecewise_controls_of_bang_coast_arcs():
    arcs = (Arc("thrust", 0.0, 10.0, ALPHA, ALPHA, ALPHA, 1.0), Arc("coast", 10.0, 12.0),
            Arc("thrust", 12.0, 20.0, ALPHA, ALPHA, ALPHA, 1.0))
    t = np.linspace(0, 20, 21)
    times, u = piecewise_controls(t, np.zeros((21, 2)), arcs)
    assert list(times) == [0.0, 10.0, 12.0, 20.0]
    assert np.allclose(u, [[math.cos(ALPHA), math.sin(ALPHA)], [0, 0], [math.cos(ALPHA), math.sin(ALPHA)]])


def test_piecewise_controls_of_a_varying_arc_use_the_control_function():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    controls = np.array([[1.0, 0.0], [0.9, 0.1], [0.8, 0.2], [0.8, 0.2]])
    arcs = (Arc("thrust", 0.0, 3.0, 0.1, 0.0, 0.3, 0.8),)
    times, u = piecewise_controls(t, controls, arcs, control_at=lambda s: np.column_stack([s / 3, 0 * s]), substeps=4)
    assert times.size == 13 and np.allclose(np.diff(times), 0.25)
    assert np.allclose(u[:, 0], 0.5 * (times[1:] + times[:-1]) / 3)


def test_detect_arcs_places_switches_between_nodes():
    t = np.arange(8.0)
    throttle = np.array([1, 1, 1, 0, 0, 1, 1, 1.0])
    pitch = np.where(throttle > 0, ALPHA, np.nan)
    arcs = detect_arcs(t, throttle, pitch)
    assert [a.kind for a in arcs] == ["thrust", "coast", "thrust"]
    assert [a.end for a in arcs] == [2.5, 4.5, 7.0]
    assert arcs[0].pitch_angle == pytest.approx(ALPHA) and arcs[1].pitch_angle is None


def test_switching_function_cases():
    x = np.array([[1.0, 0.0, 0.0, 1.0]] * 4)
    lam = np.array([
        [0, 0, -1.0, 0.0],   # primer radial outward: alpha* = 0, thrust
        [0, 0, -1.0, -10.0],  # mostly tangential: alpha* clipped at +alpha_max, thrust
        [0, 0, -1.0, 10.0],   # tangential the other way: -alpha_max, thrust
        [0, 0, 1.0, 0.0],    # primer points sunward: coast
    ])
    s, alpha = switching_function(x, lam, 0.01, ALPHA)
    assert np.allclose(alpha, [0.0, ALPHA, -ALPHA, ALPHA]) or np.allclose(alpha[:3], [0.0, ALPHA, -ALPHA])
    assert s[0] == pytest.approx(0.01) and s[1] > 0 and s[2] > 0 and s[3] < 0
    assert s[1] == pytest.approx(0.01 * (math.cos(ALPHA) + 10 * math.sin(ALPHA)))


def test_switching_function_agrees_with_the_optimal_pitch(result):
    # on thrust arcs the costates ask for the pitch the NLP chose
    a_c = result.problem.characteristic_acceleration / SUN_AU.acceleration
    x = SUN_AU.state_from_si(result.states)
    _, alpha = switching_function(x, result.costates_canonical, a_c, result.problem.alpha_max)
    on = result.throttle > 0.5
    assert np.allclose(alpha[on], result.pitch_angle[on], atol=1e-6)


def test_varying_pitch_arc_is_reintegrated_exactly():
    # a_c = 0.2 mm/s^2 to Mars is not bang-coast at |alpha| = alpha_max: measured, the first thrust arc sweeps
    # its pitch from +30 to -30 deg just before the coast; its thrust time is 2.75 % above Eq. (5)
    r = solve_min_time(EARTH_MARS.with_overrides(characteristic_acceleration=0.2e-3))
    assert r.success and r.verification.ok, r.summary()
    first = r.arcs[0]
    assert first.kind == "thrust" and first.pitch_min < -0.9 * ALPHA and first.pitch_max > 0.9 * ALPHA
    assert r.thrust_time > 1.01 * r.thrust_time_eq5
    # the sweep is integrated under the collocation control itself, not a hold: few pieces, a small miss
    assert r.verification.pieces < 100 and r.verification.miss_radius < 1e-7 * AU
    # and the sweep is what the costates ask for (alpha* of the switching function)
    a_c = r.problem.characteristic_acceleration / SUN_AU.acceleration
    _, alpha = switching_function(SUN_AU.state_from_si(r.states), r.costates_canonical, a_c, r.problem.alpha_max)
    on = r.throttle > 0.5
    assert np.allclose(alpha[on], r.pitch_angle[on], atol=1e-4)
