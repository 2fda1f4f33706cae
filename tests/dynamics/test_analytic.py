import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from esail_ocp.constants import AU, DAY, MM_PER_S2, MU_SUN, YEAR
from esail_ocp.dynamics import analytic as an

AC = 0.1 * MM_PER_S2
ALPHA = np.radians(30)
H0 = np.sqrt(MU_SUN * AU)


def test_critical_time_matches_paper():
    # Quarta & Mengali, after Eq. (13): t* >= 59.2 years for a_c = 0.1 mm/s^2, alpha = 30 deg, r0 = 1 AU
    assert an.critical_time(AC, ALPHA) / YEAR == pytest.approx(59.2, abs=0.05)


def test_critical_time_is_where_chi_vanishes_and_decreases_with_ac_and_alpha():
    t_star = an.critical_time(AC, ALPHA)
    h_star = an.angular_momentum(t_star, AC, ALPHA, H0)
    assert an.chi(h_star * (1 - 1e-15), AC, ALPHA) == pytest.approx(0.0, abs=1e-12)
    # Paper: "t* is a decreasing function of both a_c and alpha"
    assert an.critical_time(2 * AC, ALPHA) < t_star
    assert an.critical_time(AC, np.radians(20)) > t_star


@settings(max_examples=40, deadline=None)
@given(r0_au=st.floats(0.3, 5.0), alpha_deg=st.floats(-30, 30).filter(lambda a: abs(a) > 1e-3))
def test_small_ac_limit_recovers_the_circular_orbit(r0_au, alpha_deg):
    # Paper, after Eq. (6) and Eq. (12): as a_c -> 0, r -> r0 = h0^2/mu and E -> -mu/(2 r0)
    r0 = r0_au * AU
    h0 = np.sqrt(MU_SUN * r0)
    alpha = np.radians(alpha_deg)
    for ac in (1e-9, 1e-12):
        assert an.radius_from_angular_momentum(h0, ac, alpha) == pytest.approx(r0, rel=1e-6 * ac / 1e-9)
        assert an.osculating_energy(h0, ac, alpha) == pytest.approx(-MU_SUN / (2 * r0), rel=1e-6 * ac / 1e-9)
        assert an.eccentricity(h0, ac, alpha) < 1e-4


def test_energy_equation_12_is_the_energy_of_the_analytic_velocity():
    h = np.linspace(H0, 1.3 * H0, 50)
    r = an.radius_from_angular_momentum(h, AC, ALPHA)
    v2 = an.radial_velocity(h, AC, ALPHA) ** 2 + an.circumferential_velocity(h, AC, ALPHA) ** 2
    np.testing.assert_allclose(an.osculating_energy(h, AC, ALPHA), v2 / 2 - MU_SUN / r, rtol=1e-12)


def test_radial_velocity_is_the_time_derivative_of_eq_6():
    t = np.linspace(0.1, 8, 40) * YEAR
    dt = 1e3
    r = lambda tt: an.radius_from_angular_momentum(an.angular_momentum(tt, AC, ALPHA, H0), AC, ALPHA)  # noqa: E731
    finite_difference = (r(t + dt) - r(t - dt)) / (2 * dt)
    h = an.angular_momentum(t, AC, ALPHA, H0)
    np.testing.assert_allclose(an.radial_velocity(h, AC, ALPHA), finite_difference, rtol=1e-6)


@pytest.mark.parametrize("alpha_deg", [30, 10, 1, -1, -20, -30])
def test_polar_angle_satisfies_eq_2_on_the_spiral(alpha_deg):
    # d theta / dt = h / r^2 (Eq. 2) with r from Eq. (6): checks Eqs. (9)-(11) against Eq. (2)
    alpha = np.radians(alpha_deg)
    t = np.linspace(0.2, 5, 25) * YEAR
    dt = 600.0
    theta = lambda tt: an.polar_angle(an.angular_momentum(tt, AC, alpha, H0), AC, alpha, H0)  # noqa: E731
    h = an.angular_momentum(t, AC, alpha, H0)
    rate = h / an.radius_from_angular_momentum(h, AC, alpha) ** 2
    np.testing.assert_allclose((theta(t + dt) - theta(t - dt)) / (2 * dt), rate, rtol=1e-6)
    assert an.polar_angle(H0, AC, alpha, H0) == 0.0


def test_polar_angle_stable_form_equals_eq_10_as_printed():
    h = np.linspace(H0, 1.5 * H0, 20)
    chi, chi0 = an.chi(h, AC, ALPHA), an.chi(H0, AC, ALPHA)
    printed = (an.auxiliary_function(chi0) - an.auxiliary_function(chi)) / (2 * np.tan(ALPHA))  # Eq. (10)
    np.testing.assert_allclose(an.polar_angle(h, AC, ALPHA, H0), printed, rtol=1e-9, atol=1e-9)


def test_auxiliary_function_matches_eq_11_as_printed():
    x = np.linspace(0.05, 0.95, 10)
    s = np.sqrt(x)
    printed = 2 * (1 + s) / (1 - x) + np.log((1 - x) * (1 - s) / (1 + s))  # Eq. (11)
    np.testing.assert_allclose(an.auxiliary_function(x), printed, rtol=1e-13)


@settings(max_examples=40, deadline=None)
@given(ac_mm=st.floats(0.01, 1.0), alpha_deg=st.floats(1, 30), target_au=st.floats(1.1, 3.0))
def test_flight_time_inverts_eqs_5_and_6(ac_mm, alpha_deg, target_au):
    ac, alpha, rf = ac_mm * MM_PER_S2, np.radians(alpha_deg), target_au * AU
    try:
        tf = an.flight_time_to_radius(rf, ac, alpha)
    except ValueError as exc:
        assert "radius" in str(exc)
        return
    h = an.angular_momentum(tf, ac, alpha, H0)
    assert an.radius_from_angular_momentum(h, ac, alpha) == pytest.approx(rf, rel=1e-10)


def test_thrust_time_eq5_earth_mars():
    # Quarta & Mengali: Earth-Mars minimum-time transfer thrusts for 1617 days, the value of Eq. (5)
    assert an.thrust_time_circle_to_circle(AU, 1.524 * AU, AC) / DAY == pytest.approx(1617, abs=1.0)
    # the sign of alpha follows the direction of the transfer; the time is the same for both signs
    assert an.thrust_time_circle_to_circle(AU, 0.723 * AU, AC, -ALPHA) == an.thrust_time_circle_to_circle(
        AU, 0.723 * AU, AC, ALPHA)


@pytest.mark.parametrize(
    "call, words",
    [
        (lambda: an.angular_momentum(0.0, -1e-4, ALPHA, H0), ["characteristic_acceleration", "(0, 1) m/s^2"]),
        (lambda: an.angular_momentum(0.0, 0.0, ALPHA, H0), ["characteristic_acceleration"]),
        (lambda: an.radius_from_angular_momentum(H0, AC, np.radians(31)), ["pitch_angle", "30"]),
        (lambda: an.polar_angle(H0, AC, 0.0, H0), ["pitch_angle", "nonzero", "tan"]),
        (lambda: an.analytic_trajectory([0, 60 * YEAR], AC, ALPHA), ["t*", "Eq. 13"]),
        (lambda: an.radius_from_angular_momentum(3 * H0 * 10, AC, ALPHA), ["critical angular momentum"]),
        (lambda: an.flight_time_to_radius(-1.0, AC, ALPHA), ["target_radius", "> 0"]),
        (lambda: an.flight_time_to_radius(0.7 * AU, AC, ALPHA), ["target_radius", "above"]),
        (lambda: an.flight_time_to_radius(40 * AU, AC, ALPHA), ["largest radius"]),
        (lambda: an.flight_time_to_radius(1.5 * AU, AC, -ALPHA), ["below"]),
        (lambda: an.critical_time(AC, -ALPHA), ["pitch_angle", "(0, 30] deg"]),
        (lambda: an.thrust_time_circle_to_circle(AU, AU, AC), ["target_radius", "differ"]),
        (lambda: an.angular_momentum(-1.0, AC, ALPHA, H0), ["t must be >= 0"]),
    ],
)
def test_bad_input_names_the_parameter(call, words):
    with pytest.raises(ValueError) as info:
        call()
    for word in words:
        assert word in str(info.value)


def test_custom_alpha_max_is_honoured():
    assert an.radius_from_angular_momentum(H0, AC, np.radians(40), alpha_max=np.radians(45)) > AU
    with pytest.raises(ValueError, match="45"):
        an.radius_from_angular_momentum(H0, AC, np.radians(50), alpha_max=np.radians(45))


def test_vectorised_over_a_million_points():
    # speed is measured in benchmarks/bench_foundation.py, not here
    t = np.linspace(0, 10 * YEAR, 1_000_000)
    traj = an.analytic_trajectory(t, AC, ALPHA)
    assert traj.r.shape == t.shape and np.all(np.isfinite(traj.theta)) and np.all(np.diff(traj.theta) > 0)
