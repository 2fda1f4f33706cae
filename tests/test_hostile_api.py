"""Hostile input to the public API of esail_ocp.dynamics: a table of bad calls, and hypothesis.

Every call must raise ValueError or TypeError (never hang, never return NaN), the message
must name the argument, and no call may take more than a few seconds.
"""

import math
import os
import time
import tracemalloc

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from esail_ocp.constants import AU, MU_SUN, YEAR
from esail_ocp.dynamics import analytic as an
from esail_ocp.dynamics.model import controls_to_pitch, pitch_controls
from esail_ocp.dynamics.propagate import (
    circular_state,
    flyby_time,
    propagate_constant_pitch,
    propagate_piecewise,
    to_canonical_state,
    to_si_state,
)
from esail_ocp.mintime.controls import thrust_law

AC = 1e-4  # 0.1 mm/s^2, the paper's a_c
HUO2018 = thrust_law("huo2018")
ALPHA = math.radians(30.0)  # the paper's alpha_max
X0 = circular_state(AU)
H0 = math.sqrt(MU_SUN * AU)
NAN, INF = float("nan"), float("inf")
EXAMPLES = int(os.environ.get("ESAIL_OCP_FUZZ_EXAMPLES", "0"))
"""0: a fixed (derandomised) set of hypothesis examples; N: explore N random examples per test."""
TIME_LIMIT = 3.0  # [s] per call
MEMORY_LIMIT = 50 * 2**20  # [bytes] of Python/numpy allocations per call

BAD_CALLS = [
    # --- hangs before: NaN / inf output or switch times inside CVODES
    (lambda: propagate_constant_pitch(AC, ALPHA, [0.0, NAN]), ValueError, ["t_eval", "finite", "nan"]),
    (lambda: propagate_constant_pitch(AC, ALPHA, [0.0, INF]), ValueError, ["t_eval", "finite"]),
    (lambda: propagate_constant_pitch(AC, ALPHA, [NAN]), ValueError, ["t_eval"]),
    (lambda: propagate_piecewise(AC, [0.0, NAN], [[1.0, 0.0]], X0), ValueError, ["switch_times", "nan"]),
    (lambda: propagate_piecewise(AC, [0.0, INF], [[1.0, 0.0]], X0), ValueError, ["switch_times"]),
    (lambda: propagate_piecewise(AC, [0.0, 1e6], [[1.0, 0.0]], X0, [0.0, NAN]), ValueError, ["t_eval", "nan"]),
    (lambda: propagate_piecewise(AC, [0.0, 1e6], [[1.0, 0.0]], X0, [INF]), ValueError, ["t_eval"]),
    # --- spans that would run for minutes
    (lambda: propagate_constant_pitch(AC, ALPHA, [0.0, 1e30]), ValueError, ["t_eval", "MAX_PROPAGATION_REVOLUTIONS"]),
    (lambda: propagate_piecewise(AC, [0.0, 1e12], [[1.0, 0.0]], circular_state(0.01 * AU)), ValueError,
     ["switch_times", "MAX_PROPAGATION_REVOLUTIONS"]),
    # --- wrong types
    (lambda: propagate_constant_pitch("0.1", ALPHA, [0, 1]), TypeError, ["characteristic_acceleration"]),
    (lambda: propagate_constant_pitch(True, ALPHA, [0, 1]), TypeError, ["characteristic_acceleration"]),
    (lambda: propagate_constant_pitch(AC, None, [0, 1]), TypeError, ["pitch_angle"]),
    (lambda: propagate_constant_pitch(AC, ALPHA, "soon"), TypeError, ["t_eval"]),
    (lambda: propagate_constant_pitch(AC, ALPHA, [0, 1], initial_state="x"), TypeError, ["initial_state"]),
    (lambda: propagate_piecewise(AC, [0, 1], [[1.0, 0.0]], [[1.0, 2.0], [3.0]]), TypeError, ["initial_state"]),
    (lambda: propagate_piecewise(AC, [0, 1], [[1j, 0.0]], X0), TypeError, ["controls"]),
    (lambda: an.angular_momentum([1.0], AC, ALPHA, "h"), TypeError, ["h0"]),
    (lambda: an.critical_time(AC, ALPHA, h0=True), TypeError, ["h0"]),
    # --- wrong shapes
    (lambda: propagate_constant_pitch(AC, ALPHA, [0, 1], initial_state=X0[:3]), ValueError,
     ["initial_state", "shape (4,)"]),
    (lambda: propagate_piecewise(AC, [0, 1], [[1.0, 0.0]], np.ones((2, 4))), ValueError, ["initial_state", "(4,)"]),
    (lambda: propagate_constant_pitch(AC, np.array([0.1, 0.2]), [0, 1]), ValueError, ["pitch_angle", "single"]),
    (lambda: propagate_constant_pitch(np.array([AC, AC]), ALPHA, [0, 1]), ValueError,
     ["characteristic_acceleration"]),
    (lambda: an.analytic_trajectory([0.0, 1.0], AC, np.array([0.1, 0.2])), ValueError, ["pitch_angle", "single"]),
    (lambda: propagate_piecewise(AC, [[0, 1]], [[1.0, 0.0]], X0), ValueError, ["switch_times", "1-D"]),
    (lambda: propagate_piecewise(AC, [0, 1], [[1.0, 0.0, 0.0]], X0), ValueError, ["controls", "shape"]),
    (lambda: to_canonical_state([1.0, 2.0, 3.0]), ValueError, ["state_si", "(..., 4)"]),
    (lambda: to_si_state(np.ones((3, 5))), ValueError, ["state_canonical"]),
    (lambda: controls_to_pitch([1.0, 0.0, 0.0]), ValueError, ["u", "(..., 2)"]),
    # --- NaN and out-of-range values, the bad element named
    (lambda: propagate_constant_pitch(AC, NAN, [0, 1]), ValueError, ["pitch_angle"]),
    (lambda: propagate_constant_pitch(AC, ALPHA, [0, 1], initial_state=[-AU, 0, 0, H0]), ValueError,
     ["initial_state", "radius", "> 0"]),
    (lambda: propagate_constant_pitch(AC, ALPHA, [0, 1], initial_state=[AU, NAN, 0, H0]), ValueError,
     ["initial_state", "index 1"]),
    (lambda: propagate_constant_pitch(AC, ALPHA, [0, YEAR], stop_radius=NAN), ValueError, ["stop_radius"]),
    (lambda: propagate_constant_pitch(AC, ALPHA, [0, 1], initial_state=[AU, 0, 1e303, H0]), ValueError,
     ["initial_state", "speed of light"]),
    (lambda: propagate_constant_pitch(AC, ALPHA, [0, 1], initial_state=[1.0, 0, 0, H0]), ValueError,
     ["initial_state", "h / r", "speed of light"]),
    (lambda: propagate_constant_pitch(AC, ALPHA, [-1.0, 1.0]), ValueError, ["t_eval", ">= 0"]),
    (lambda: propagate_piecewise(AC, [0, 1], [[NAN, 0.0]], X0), ValueError, ["controls", "nan"]),
    (lambda: propagate_piecewise(AC, [0, 1], [[1.0, 0.0]], X0, rtol=NAN), ValueError, ["rtol"]),
    (lambda: propagate_piecewise(AC, [0, 1], [[1.0, 0.0]], X0, atol=0.0), ValueError, ["atol"]),
    (lambda: circular_state(NAN), ValueError, ["radius"]),
    (lambda: circular_state(-AU), ValueError, ["radius", "> 0"]),
    (lambda: flyby_time(NAN, AC, ALPHA), ValueError, ["target_radius"]),
    (lambda: flyby_time(1.524 * AU, AC, ALPHA, initial_radius=-AU), ValueError, ["initial_radius"]),
    (lambda: an.angular_momentum([0.0, NAN], AC, ALPHA, H0), ValueError, ["t", "nan", "index 1"]),
    (lambda: an.angular_momentum([0.0, INF], AC, ALPHA, H0), ValueError, ["t", "inf"]),
    (lambda: an.analytic_trajectory([0.0, NAN], AC, ALPHA), ValueError, ["t"]),
    (lambda: an.chi([H0, NAN], AC, ALPHA), ValueError, ["h", "index 1"]),
    (lambda: an.angular_momentum([1.0], np.array([AC, NAN, AC]), ALPHA, H0), ValueError,
     ["characteristic_acceleration", "nan at index 1"]),
    (lambda: an.angular_momentum([1.0], np.array([AC, -AC]), ALPHA, H0), ValueError,
     ["characteristic_acceleration", "-0.0001 at index 1"]),
    (lambda: an.angular_momentum([1.0], AC, np.array([0.1, 2.0]), H0), ValueError, ["pitch_angle", "index 1"]),
    (lambda: an.auxiliary_function(NAN), ValueError, ["chi_value"]),
    (lambda: an.polar_angle(H0, AC, ALPHA, h0=NAN), ValueError, ["h0"]),
    (lambda: an.critical_angular_momentum(AC, ALPHA, alpha_max=NAN), ValueError, ["alpha_max"]),
    (lambda: an.thrust_time_circle_to_circle(AU, INF, AC), ValueError, ["target_radius"]),
    (lambda: an.flight_time_to_radius(NAN, AC, ALPHA), ValueError, ["target_radius"]),
    (lambda: pitch_controls(NAN), ValueError, ["pitch_angle"]),
    (lambda: pitch_controls(0.1, 2.0), ValueError, ["throttle", "[0, 1]"]),
    (lambda: pitch_controls(np.zeros(3), np.ones(2)), ValueError, ["pitch_angle", "throttle", "broadcast"]),
    # --- thrust laws (mintime/controls)
    (lambda: thrust_law("ideal").acceleration(NAN), ValueError, ["sail_pitch", "nan"]),
    (lambda: thrust_law("huo2018").acceleration(0.3, NAN), ValueError, ["throttle"]),
    (lambda: thrust_law("huo2018").acceleration("x"), TypeError, ["sail_pitch"]),
    (lambda: thrust_law("foo"), ValueError, ["thrust_model", "ideal"]),
    (lambda: HUO2018.best_pitch_thrust_time(AU, 1.5 * AU, True), TypeError, ["characteristic_acceleration"]),
    (lambda: HUO2018.best_pitch_thrust_time(-AU, 1.5 * AU, AC), ValueError, ["initial_radius", "> 0"]),
    # --- the edges of the analytic model: errors, not a negative time or 2e11 m/s
    (lambda: an.critical_time(AC, ALPHA, h0=2.0 * an.critical_angular_momentum(AC, ALPHA)), ValueError,
     ["h0", "h*"]),
    (lambda: an.critical_time(AC, ALPHA, h0=an.critical_angular_momentum(AC, ALPHA)), ValueError, ["h0"]),
    (lambda: an.radial_velocity(an.critical_angular_momentum(AC, ALPHA), AC, ALPHA), ValueError,
     ["h", "critical"]),
]


@pytest.mark.parametrize("call, error, words", BAD_CALLS, ids=[f"bad{k}" for k in range(len(BAD_CALLS))])
def test_bad_call_raises_naming_the_argument_promptly(call, error, words):
    tracemalloc.start()
    tic = time.perf_counter()
    try:
        with pytest.raises(error) as info:
            call()
        elapsed = time.perf_counter() - tic
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert elapsed < TIME_LIMIT
    assert peak < MEMORY_LIMIT
    message = str(info.value)
    for word in words:
        assert word in message, f"{word!r} not in {message!r}"


def test_radial_velocity_just_below_the_critical_momentum_is_finite():
    h_star = float(an.critical_angular_momentum(AC, ALPHA))
    r_dot = an.radial_velocity(h_star * (1 - 1e-6), AC, ALPHA)
    assert np.isfinite(r_dot) and 0 < r_dot < 1e8  # m/s: large near t* (1/sqrt(chi)), far from the 2e11 of round-off


finite_or_not = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=64),
    st.sampled_from([NAN, INF, -INF, 0.0, -1.0, 1e300, -1e-300]),
)


@settings(max_examples=EXAMPLES or 60, derandomize=not EXAMPLES, deadline=2000,
          suppress_health_check=[HealthCheck.too_slow])
@given(t_bad=finite_or_not, where=st.integers(0, 3))
def test_propagation_with_any_output_time_raises_or_returns_finite_states(t_bad, where):
    times = [0.0, 1e5, 2e5, 3e5]
    times[where] = t_bad
    tic = time.perf_counter()
    try:
        traj = propagate_constant_pitch(AC, ALPHA, times)
    except ValueError as exc:
        assert "t_eval" in str(exc)
    else:
        assert np.all(np.isfinite(traj.states))
    assert time.perf_counter() - tic < TIME_LIMIT


@settings(max_examples=EXAMPLES or 60, derandomize=not EXAMPLES, deadline=2000)
@given(a_c=finite_or_not, alpha=finite_or_not, t=finite_or_not)
def test_analytic_functions_raise_or_return_finite(a_c, alpha, t):
    for fn in (lambda: an.angular_momentum(t, a_c, alpha, H0),
               lambda: an.analytic_trajectory([0.0, t] if t > 0 else [0.0], a_c, alpha)):
        try:
            out = fn()
        except (ValueError, TypeError) as exc:
            assert any(name in str(exc) for name in ("characteristic_acceleration", "pitch_angle", "t ", "t must",
                                                     "alpha_max"))
        else:
            values = [out.r, out.theta, out.r_dot, out.h] if hasattr(out, "r") else [out]
            assert all(np.all(np.isfinite(v)) for v in values)


@settings(max_examples=EXAMPLES or 40, derandomize=not EXAMPLES, deadline=2000)
@given(state=st.lists(finite_or_not, min_size=4, max_size=4))
def test_any_initial_state_raises_or_propagates_finite(state):
    try:
        traj = propagate_piecewise(AC, [0.0, 1e5], [[1.0, 0.0]], state)
    except ValueError as exc:
        assert "initial_state" in str(exc) or "switch_times" in str(exc)
    except RuntimeError:  # CVODES itself gave up (e.g. r = 1e-300 m): reported, not hung, not NaN
        pass
    else:
        assert np.all(np.isfinite(traj.states))
