"""The physics of the thrust laws of :mod:`esail_ocp.mintime.controls`: Eq. (1) and the Huo-Mengali-Quarta (2018)
model, through the interface of :mod:`esail_ocp.dynamics.thrust`.

Reference values: Huo, Mengali & Quarta (2018), a = tau/2 [r_hat + (r_hat . n) n]; cone angle at most
asin(1/3) = 19.47 deg, reached at tan(alpha_n) = sqrt(2); for tau = 1 the tip of a runs over the circle of
centre (3/4, 0) and radius 1/4.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from esail_ocp.constants import AU, DAY, MM_PER_S2
from esail_ocp.dynamics import analytic
from esail_ocp.dynamics.propagate import circular_state, flyby_time, propagate_constant_pitch
from esail_ocp.mintime.controls import thrust_law
from esail_ocp.mintime.controls.huo2018 import HUO_MAX_CONE_ANGLE, Huo2018, _hull_path
from esail_ocp.mintime.controls.ideal import Ideal

HUO = Huo2018()
A_C = 0.1 * MM_PER_S2


@pytest.mark.parametrize("deg", [-90.0, -60.0, -45.0, -10.0, 0.0, 15.0, 30.0, 45.0, 54.7356, 70.0, 90.0])
@pytest.mark.parametrize("tau", [1.0, 0.3])
def test_huo_acceleration_is_the_geometric_formula(deg, tau):
    a_n = math.radians(deg)
    r_hat, n = np.array([1.0, 0.0]), np.array([math.cos(a_n), math.sin(a_n)])
    vector = 0.5 * tau * (r_hat + (r_hat @ n) * n)  # Huo et al. (2018), in units of a_c r_earth / r
    u = HUO.acceleration(a_n, tau)
    np.testing.assert_allclose(u, vector, atol=1e-15)
    np.testing.assert_allclose(u, [tau * (1 + math.cos(a_n) ** 2) / 2, tau * math.sin(a_n) * math.cos(a_n) / 2],
                               atol=1e-15)
    assert HUO.magnitude(a_n) == pytest.approx(math.sqrt(1 + 3 * math.cos(a_n) ** 2) / 2, abs=1e-15)


def test_huo_cone_angle_peaks_at_19_47_deg_for_tan_sqrt2():
    a_n = np.linspace(0.0, 0.5 * math.pi, 200001)
    cone = HUO.cone_angle(a_n)
    k = int(np.argmax(cone))
    assert math.degrees(cone[k]) == pytest.approx(19.4712, abs=1e-4)  # asin(1/3)
    assert math.tan(a_n[k]) == pytest.approx(math.sqrt(2.0), abs=1e-4)
    assert HUO.cone_angle(math.atan(math.sqrt(2.0))) == pytest.approx(HUO_MAX_CONE_ANGLE, abs=1e-15)
    np.testing.assert_allclose(np.tan(cone), np.sin(a_n) * np.cos(a_n) / (1 + np.cos(a_n) ** 2), atol=1e-15)


def test_huo_full_voltage_tip_runs_over_the_circle():
    a_n = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 181)
    u = HUO.acceleration(a_n)
    np.testing.assert_allclose(np.hypot(u[:, 0] - 0.75, u[:, 1]), 0.25, atol=1e-15)
    np.testing.assert_allclose(np.arctan2(u[:, 1], u[:, 0] - 0.75), 2 * a_n, atol=1e-12)


def _in_hull(u: np.ndarray) -> np.ndarray:
    """The convex hull of the origin and the disk of centre (3/4, 0), radius 1/4, from its definition:
    u = s p with p in the disk and s in [0, 1] (the hull of a convex set and a point)."""
    rho, alpha = np.hypot(u[:, 0], u[:, 1]), np.arctan2(u[:, 1], u[:, 0])
    disc = 9 * np.cos(alpha) ** 2 - 8  # the ray meets the circle iff >= 0
    far = 0.25 * (3 * np.cos(alpha) + np.sqrt(np.maximum(disc, 0.0)))
    return (rho == 0) | ((disc >= 0) & (np.cos(alpha) > 0) & (rho <= far))


def test_huo_reachable_set_is_the_hull_of_the_origin_and_the_disk():
    rng = np.random.default_rng(7)
    u = rng.uniform([-0.1, -0.3], [1.1, 0.3], size=(20000, 2))
    inside = _in_hull(u)
    assert 0.2 < inside.mean() < 0.8
    pitch, tau = HUO.pitch_throttle(u[inside])
    assert np.all(tau <= 1 + 1e-12) and np.all(tau >= 0)
    np.testing.assert_allclose(HUO.acceleration(pitch, np.minimum(tau, 1.0)), u[inside], atol=1e-12)
    assert np.all(np.abs(pitch) <= math.atan(math.sqrt(2)) + 1e-12)  # the outer arc
    # outside: more than full voltage, or a direction beyond the 19.47 deg cone
    _, tau_out = HUO.pitch_throttle(u[~inside & (u[:, 0] > 0)])
    cone = np.abs(np.arctan2(u[~inside & (u[:, 0] > 0), 1], u[~inside & (u[:, 0] > 0), 0]))
    assert np.all((tau_out > 1 - 1e-12) | (cone > HUO_MAX_CONE_ANGLE - 1e-12))
    # the NLP's second-order-cone form: u is in the hull iff |u - tau c| <= tau / 4 for some tau in [0, 1]
    n = 4001
    g = _hull_path(1).map(n)
    x = np.tile([1.0, 0.0, 0.0, 1.0], (n, 1)).T
    taus = np.linspace(0.0, 1.0, n)
    cone = np.abs(np.arctan2(u[:, 1], u[:, 0]))
    _, tau_outer = HUO.pitch_throttle(u)
    clear_in = inside & (tau_outer < 1 - 2e-3) & (cone < HUO_MAX_CONE_ANGLE - 2e-3)
    clear_out = ~inside & ((tau_outer > 1 + 2e-3) | (cone > HUO_MAX_CONE_ANGLE + 2e-3) | (u[:, 0] < 0))
    for k in np.nonzero(clear_in | clear_out)[0][:300]:
        v = np.vstack([np.full(n, u[k, 0]), np.full(n, u[k, 1]), taus])
        assert (np.asarray(g(x, v, 0.0)).max(axis=0).min() <= 0.0) == bool(clear_in[k])


@pytest.mark.parametrize("law", [Ideal(), Ideal(math.radians(20)), HUO])
def test_switching_is_the_largest_projection_on_the_full_throttle_set(law):
    rng = np.random.default_rng(3)
    q = rng.normal(size=(200, 2))
    grid = np.linspace(-law.pitch_limit, law.pitch_limit, 20001)
    u = law.acceleration(grid)
    s, pitch = law.switching(q[:, 0], q[:, 1])
    brute = (q @ u.T).max(axis=1)
    np.testing.assert_allclose(s, brute, atol=1e-8)
    np.testing.assert_allclose(np.einsum("ij,ij->i", q, law.acceleration(pitch)), s, atol=1e-12)


def test_ideal_is_eq1():
    law = Ideal()
    np.testing.assert_array_equal(law.acceleration(0.3, 0.5), 0.5 * np.array([math.cos(0.3), math.sin(0.3)]))
    assert law.best_pitch == law.max_cone_angle == math.radians(30)


def test_equivalent_constant_pitch_of_huo():
    a_c, alpha = HUO.equivalent_constant_pitch(math.radians(45), A_C)
    assert a_c == pytest.approx(A_C * math.sqrt(10) / 4, rel=1e-15)
    assert alpha == pytest.approx(math.atan(1 / 3), rel=1e-15)
    assert a_c * math.sin(alpha) == pytest.approx(A_C / 4, rel=1e-14)  # the Eq. (5) rate, its largest
    ideal = Ideal().equivalent_constant_pitch(math.radians(30), A_C)
    assert ideal[0] == A_C and ideal[1] == pytest.approx(math.radians(30))


@pytest.mark.parametrize("deg", [45.0, 30.0, 60.0, -45.0])
def test_huo_constant_pitch_propagation_is_the_equivalent_eq1_sail(deg):
    """At a constant sail pitch the Huo sail flies exactly like the Eq. (1) sail of the mapping."""
    a_n = math.radians(deg)
    t = np.linspace(0.0, 800 * DAY, 9)
    huo = propagate_constant_pitch(A_C, a_n, t, thrust_model=HUO)
    a_eff, alpha_eff = (float(v) for v in HUO.equivalent_constant_pitch(a_n, A_C))
    eq1 = propagate_constant_pitch(a_eff, alpha_eff, t)
    np.testing.assert_allclose(huo.states, eq1.states, rtol=1e-9, atol=1e-3)


def test_huo_eq5_thrust_time_against_propagation():
    """Eqs. (5)-(6) at the best constant sail pitch (45 deg) against propagation to the Mars radius, as for the
    paper's model (1521 d analytic against 1603 d numerical at 30 deg: -5 %)."""
    rf = 1.524 * AU
    a_eff, alpha_eff = (float(v) for v in HUO.equivalent_constant_pitch(math.radians(45), A_C))
    t5 = float(analytic.thrust_time_circle_to_circle(AU, rf, a_eff, alpha_eff, alpha_max=alpha_eff))
    ideal_t5 = float(analytic.thrust_time_circle_to_circle(AU, rf, A_C, math.radians(30)))
    assert t5 / ideal_t5 == pytest.approx(2.0, rel=1e-12)  # u_theta 1/4 against sin(30 deg) = 1/2
    assert float(HUO.best_pitch_thrust_time(AU, rf, A_C)) == pytest.approx(t5, rel=1e-14)
    assert float(Ideal().best_pitch_thrust_time(AU, rf, A_C)) / DAY == pytest.approx(1617, abs=0.5)  # the paper
    analytic_flyby = float(analytic.flight_time_to_radius(rf, a_eff, alpha_eff, alpha_max=alpha_eff))
    numerical = flyby_time(rf, A_C, math.radians(45), thrust_model=HUO)
    assert abs(analytic_flyby - numerical) / numerical < 0.06
    assert numerical == pytest.approx(flyby_time(rf, a_eff, alpha_eff), rel=1e-9)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="thrust_model must be one of"):
        thrust_law("huo2019")
    with pytest.raises(ValueError, match="does not take alpha_max"):
        thrust_law("huo2018", alpha_max=0.3)
    with pytest.raises(ValueError, match="sail_pitch"):
        HUO.acceleration(2.0)
    with pytest.raises(ValueError, match="throttle"):
        HUO.acceleration(0.3, 1.5)
    with pytest.raises(ValueError, match="alpha_max"):
        Ideal(2.0)
    with pytest.raises(ValueError, match="u must have shape"):
        HUO.pitch_throttle(np.zeros(3))
    x0 = circular_state(AU)
    with pytest.raises(TypeError, match="thrust_model"):  # a name: the dynamics take the law object
        propagate_constant_pitch(A_C, 0.3, [0.0, DAY], x0, thrust_model="nope")
