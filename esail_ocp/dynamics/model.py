"""The CasADi symbolic model of the E-sail heliocentric planar motion, Eqs. (1)-(4).

There is exactly one model in the package; the propagator, the analytic
initial guess and the optimal-control transcription all evaluate it.

State ``x = (r, theta, r_dot, h)`` in canonical units (AU, mu_sun = 1):
Sun-spacecraft distance, polar angle, radial velocity and angular momentum.

Control ``u = (u_r, u_theta)``: the propulsive acceleration of Eq. (1) in units
of ``a_c r_earth / r``.  A thrust arc at pitch angle alpha with throttle
``eta`` in [0, 1] is ``u = eta (cos alpha, sin alpha)``; a coast arc is
``u = (0, 0)``.  Written this way the admissible set (``u_r >= 0``,
``|u| <= 1``, ``|u_theta| <= u_r tan(alpha_max)``) is a convex circular sector,
which is what the minimum-time NLP uses.  Eqs. (2)-(4) are linear in ``u``, so
another thrust law (:mod:`esail_ocp.dynamics.thrust`, e.g. Huo, Mengali &
Quarta 2018) changes only the map from the sail attitude to ``u`` and its
admissible set, not this model.

Parameter ``a_c``: the characteristic acceleration, in canonical units
(solar gravity at 1 AU, 5.93 mm/s^2).

References
----------
Quarta, A. A. and Mengali, G., "Trajectory Approximation for Low-Performance
Electric Sail with Constant Thrust Angle", Eqs. (1)-(4).
"""

from __future__ import annotations

from functools import cache

import casadi as ca
import numpy as np

from esail_ocp.validation import THROTTLE, as_real_array, check_finite

STATE_NAMES: tuple[str, ...] = ("r", "theta", "r_dot", "h")
CONTROL_NAMES: tuple[str, ...] = ("u_r", "u_theta")
N_STATES = len(STATE_NAMES)
N_CONTROLS = len(CONTROL_NAMES)


@cache
def esail_ode() -> ca.Function:
    """Right-hand side of Eqs. (2)-(4) as a CasADi function.

    Returns
    -------
    casadi.Function
        ``esail_ode(x[4], u[2], a_c) -> x_dot[4]`` in canonical units, with
        ``x = (r, theta, r_dot, h)`` and ``u = (u_r, u_theta)`` as in the module
        docstring.  Inputs are named ``x``, ``u``, ``a_c``; the output ``x_dot``.

    References
    ----------
    Quarta & Mengali, Eqs. (1)-(4).
    """
    x = ca.SX.sym("x", N_STATES)
    u = ca.SX.sym("u", N_CONTROLS)
    a_c = ca.SX.sym("a_c")
    r, _theta, r_dot, h = x[0], x[1], x[2], x[3]
    theta_dot = h / r**2  # Eq. (2)
    r_ddot = -1.0 / r**2 + h**2 / r**3 + a_c * u[0] / r  # Eq. (3), r_earth = 1 AU = 1
    h_dot = a_c * u[1]  # Eq. (4)
    x_dot = ca.vertcat(r_dot, theta_dot, r_ddot, h_dot)
    return ca.Function("esail_ode", [x, u, a_c], [x_dot], ["x", "u", "a_c"], ["x_dot"])


def pitch_controls(pitch_angle, throttle=1.0) -> np.ndarray:
    """Control vector ``u`` of the model for a pitch angle and a throttle.

    Parameters
    ----------
    pitch_angle : float or array_like
        Sail pitch angle alpha [rad], Eq. (1).
    throttle : float or array_like
        Thrust factor in [0, 1]: 1 on a thrust arc, 0 on a coast arc.

    Returns
    -------
    numpy.ndarray
        ``(..., 2)`` array ``throttle * (cos alpha, sin alpha)``.
    """
    alpha = check_finite("pitch_angle", pitch_angle, "rad")
    eta = THROTTLE.array("throttle", throttle, empty=True)
    try:
        np.broadcast_shapes(alpha.shape, eta.shape)
    except ValueError:
        raise ValueError(f"pitch_angle (shape {alpha.shape}) and throttle (shape {eta.shape}) must broadcast "
                         "to one shape") from None
    return np.stack(np.broadcast_arrays(eta * np.cos(alpha), eta * np.sin(alpha)), axis=-1)


def controls_to_pitch(u) -> tuple[np.ndarray, np.ndarray]:
    """Invert :func:`pitch_controls`: pitch angle [rad] and throttle from ``u``.

    Where the throttle is zero the pitch angle is undefined and returned as NaN.
    """
    u = as_real_array("u", u)  # NaN passes through: an unconverged iterate is still unpacked
    if u.ndim == 0 or u.shape[-1] != N_CONTROLS:
        raise ValueError(f"u must have shape (..., 2): (u_r, u_theta) along the last axis; got shape {u.shape}")
    throttle = np.hypot(u[..., 0], u[..., 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        alpha = np.where(throttle > 0.0, np.arctan2(u[..., 1], u[..., 0]), np.nan)
    return alpha, throttle
