import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from esail_ocp.dynamics.model import controls_to_pitch, esail_ode, pitch_controls


def reference_rhs(x, u, a_c):
    """Eqs. (2)-(4) written out by hand, canonical units (mu = 1, r_earth = 1)."""
    r, _, r_dot, h = x
    return np.array([r_dot, h / r**2, -1 / r**2 + h**2 / r**3 + a_c * u[0] / r, a_c * u[1]])


@settings(max_examples=50, deadline=None)
@given(
    r=st.floats(0.2, 5.0), theta=st.floats(-10, 10), r_dot=st.floats(-0.5, 0.5), h=st.floats(0.1, 3.0),
    alpha=st.floats(-np.pi / 6, np.pi / 6), throttle=st.floats(0, 1), a_c=st.floats(0, 0.2),
)
def test_model_matches_equations_2_to_4(r, theta, r_dot, h, alpha, throttle, a_c):
    x = np.array([r, theta, r_dot, h])
    u = pitch_controls(alpha, throttle)
    got = np.asarray(esail_ode()(x, u, a_c)).ravel()
    # to rounding: r_ddot is a difference of terms up to 1/r^2 = 25 that cancel near a circular orbit (gravity
    # against h^2/r^3), so its error bound is a few ulps of the terms, not of the difference
    # (hypothesis found r = 0.2, h = 0.4453125: 7.1e-15 = 2 ulp(25) from the hand-written order)
    terms = np.array([abs(r_dot), abs(h) / r**2, 1 / r**2 + h**2 / r**3 + a_c / r, a_c])
    assert np.all(np.abs(got - reference_rhs(x, u, a_c)) <= 4 * np.finfo(float).eps * terms + 1e-15)


def test_pitch_controls_round_trip():
    alpha = np.radians(np.linspace(-30, 30, 13))
    a, eta = controls_to_pitch(pitch_controls(alpha, 0.7))
    np.testing.assert_allclose(a, alpha, atol=1e-15)
    np.testing.assert_allclose(eta, 0.7)
    a0, eta0 = controls_to_pitch(pitch_controls(0.3, 0.0))
    assert np.isnan(a0) and eta0 == 0.0
