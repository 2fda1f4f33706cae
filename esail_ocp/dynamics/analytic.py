"""The analytic constant-pitch approximation of Quarta & Mengali, Eqs. (5)-(13).

Pure, vectorised functions: numpy arrays in, arrays out, SI units throughout
(metres, seconds, radians).  The approximation sets r_ddot = 0 in Eq. (3) for a
spacecraft that starts on a circular orbit and keeps a constant pitch angle
alpha; the trajectory is then parametric in the angular momentum h (or in the
auxiliary variable chi of Eq. 7).

Every public function checks its input once (the kernels it calls, ``_chi``, ``_radius``, ..., do not again)
and raises ValueError naming the parameter and its range rather than returning NaN: a_c outside (0, 1) m/s^2,
|alpha| > alpha_max, alpha = 0 where Eq. (10) divides by tan(alpha), non-positive radii; an angular momentum
past the critical one (t > t*, Eq. 13, where Eq. 6 has no real root) or a target radius the spiral never
reaches raises :class:`BeyondCriticalTime`, a ValueError.

The module is longer than the house's 400 lines on purpose: it is the paper's
Eqs. (5)-(13) in order, one function per equation with its check and its
cancellation-free form, and reads best as one piece beside the paper.

References
----------
Quarta, A. A. and Mengali, G., "Trajectory Approximation for Low-Performance
Electric Sail with Constant Thrust Angle", Eqs. (5)-(13).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from esail_ocp.constants import ALPHA_MAX_DEFAULT, AU, MU_SUN, YEAR
from esail_ocp.validation import (
    ANGLE,
    ANGULAR_MOMENTUM,
    CHARACTERISTIC_ACCELERATION,
    RADIUS,
    SMALL_FRACTION,
    check_finite,
    check_pitch_angle,
)

R_EARTH = AU
"""Reference distance r_earth = 1 AU of Eq. (1) [m]."""

CHI_ROUNDOFF = 1e-12
"""chi at or below this is h = h* to round-off (1 - h/h* ~ 5e-13), where r_dot = ... / sqrt(chi) is unbounded:
:func:`radial_velocity` raises there rather than return a number dominated by round-off (2e11 m/s)."""


class BeyondCriticalTime(ValueError):
    """The spiral asked for at or past t* of Eq. (13), where Eq. (6) has no real root (h >= h*, r beyond its reach)."""


def _radial_coefficient(characteristic_acceleration, pitch_angle):
    """k = a_c r_earth cos(alpha) [m^2/s^2], the radial thrust term of Eq. (3) times r."""
    return characteristic_acceleration * R_EARTH * np.cos(pitch_angle)


def _check(characteristic_acceleration, pitch_angle, alpha_max, allow_zero=True):
    CHARACTERISTIC_ACCELERATION.array("characteristic_acceleration", characteristic_acceleration)
    check_pitch_angle(pitch_angle, alpha_max, allow_zero=allow_zero)


def angular_momentum(t, characteristic_acceleration, pitch_angle, h0, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Angular momentum under constant pitch, Eq. (5): h = h0 + a_c r_earth sin(alpha) t.

    Parameters
    ----------
    t : array_like
        Time since the sail was switched on [s], >= 0.
    characteristic_acceleration : float or array_like
        a_c [m/s^2], > 0.
    pitch_angle : float or array_like
        alpha [rad], in [-alpha_max, alpha_max].
    h0 : float or array_like
        Initial angular momentum [m^2/s], > 0.
    alpha_max : float
        Largest admissible |alpha| [rad]; 30 deg by default.

    Returns
    -------
    numpy.ndarray
        h [m^2/s].  Exact for any orbit (Eq. 4 integrated).

    References
    ----------
    Quarta & Mengali, Eq. (5).
    """
    _check(characteristic_acceleration, pitch_angle, alpha_max)
    ANGULAR_MOMENTUM.array("h0", h0)
    return _angular_momentum(check_finite("t", t, "s"), characteristic_acceleration, pitch_angle, h0)


def _angular_momentum(t, characteristic_acceleration, pitch_angle, h0):
    if np.any(t < 0.0):
        raise ValueError(f"t must be >= 0 s (time since the sail was switched on); got {t.min():g} s")
    h = h0 + characteristic_acceleration * R_EARTH * np.sin(pitch_angle) * t
    if not np.all(np.isfinite(h)):
        raise ValueError(f"t must be small enough for h to stay finite (Eq. 5); got t up to {np.max(t):.6g} s")
    return h


def chi(h, characteristic_acceleration, pitch_angle, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Auxiliary variable of Eq. (7): chi = 1 - 4 a_c r_earth h^2 cos(alpha) / mu^2.

    Raises ValueError where chi < 0, that is past the critical time t* of Eq. (13).

    References
    ----------
    Quarta & Mengali, Eq. (7).
    """
    _check(characteristic_acceleration, pitch_angle, alpha_max)
    ANGULAR_MOMENTUM.array("h", h)
    return _chi(h, characteristic_acceleration, pitch_angle)


def _chi(h, characteristic_acceleration, pitch_angle):
    h = np.asarray(h, dtype=float)
    value = 1.0 - 4.0 * _radial_coefficient(characteristic_acceleration, pitch_angle) * h**2 / MU_SUN**2
    if np.any(value < 0.0):
        h_crit = _critical_angular_momentum(characteristic_acceleration, pitch_angle)
        raise BeyondCriticalTime(
            f"h must lie in (0, {np.min(h_crit):.9g}] m^2/s, the critical angular momentum "
            "mu / (2 sqrt(a_c r_earth cos alpha)) where Eq. (6) stops having a real root "
            f"(t > t*, Eq. 13); got h = {np.max(h):.9g} m^2/s"
        )
    return value


def critical_angular_momentum(characteristic_acceleration, pitch_angle, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Angular momentum at which chi = 0 [m^2/s]: mu / (2 sqrt(a_c r_earth cos alpha)), Eqs. (7), (13)."""
    _check(characteristic_acceleration, pitch_angle, alpha_max)
    return _critical_angular_momentum(characteristic_acceleration, pitch_angle)


def _critical_angular_momentum(characteristic_acceleration, pitch_angle):
    return MU_SUN / (2.0 * np.sqrt(_radial_coefficient(characteristic_acceleration, pitch_angle)))


def radius_from_angular_momentum(h, characteristic_acceleration, pitch_angle, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Sun-spacecraft distance on the r_ddot = 0 spiral, Eqs. (6) and (8).

    Parameters
    ----------
    h : array_like
        Angular momentum [m^2/s], in (0, h*].
    characteristic_acceleration, pitch_angle, alpha_max
        As in :func:`angular_momentum`.

    Returns
    -------
    numpy.ndarray
        r [m] = mu / (2 a_c r_earth cos alpha) (1 - sqrt(chi)).

    Notes
    -----
    Written as ``2 h^2 / (mu (1 + sqrt(chi)))``, algebraically identical to
    Eq. (8), which avoids the cancellation of ``1 - sqrt(chi)`` when a_c is small
    and tends to h^2 / mu = r0 as a_c -> 0.

    References
    ----------
    Quarta & Mengali, Eqs. (6) and (8).
    """
    return _radius(h, chi(h, characteristic_acceleration, pitch_angle, alpha_max=alpha_max))


def _radius(h, x):
    h = np.asarray(h, dtype=float)
    return 2.0 * h**2 / (MU_SUN * (1.0 + np.sqrt(x)))


def auxiliary_function(chi_value):
    """F(chi) of Eq. (11), for chi in [0, 1).

    References
    ----------
    Quarta & Mengali, Eq. (11).
    """
    x = SMALL_FRACTION.array("chi_value", chi_value, empty=True)
    s = np.sqrt(x)
    # ln[(1 - chi)(1 - sqrt chi)/(1 + sqrt chi)] = ln[(1 - sqrt chi)^2], since 1 - chi = (1 - s)(1 + s);
    # 1 - sqrt(chi) = (1 - chi) / (1 + sqrt(chi)) keeps it accurate as chi -> 1.
    one_minus_s = (1.0 - x) / (1.0 + s)
    return 2.0 * (1.0 + s) / (1.0 - x) + 2.0 * np.log(one_minus_s)


def polar_angle(h, characteristic_acceleration, pitch_angle, h0, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Polar angle on the spiral, Eqs. (10)-(11): theta = (F(chi0) - F(chi)) / (2 tan alpha).

    Parameters
    ----------
    h : array_like
        Angular momentum [m^2/s].
    characteristic_acceleration : float
        a_c [m/s^2], > 0.
    pitch_angle : float
        alpha [rad], nonzero, in [-alpha_max, alpha_max].
    h0 : float
        Initial angular momentum [m^2/s]; theta = 0 there.

    Returns
    -------
    numpy.ndarray
        theta [rad], unwrapped.

    Notes
    -----
    F(chi) is large (about 4 / (1 - chi)) and nearly equal at chi and chi0 when a_c is
    small, so the difference F(chi0) - F(chi) is evaluated in a form that does not
    subtract two large numbers:  with s = sqrt(chi), 2(1 + s)/(1 - chi) = 2/(1 - s),
    and the difference of the first terms is 2 (s0 - s) / ((1 - s0)(1 - s)).

    References
    ----------
    Quarta & Mengali, Eqs. (9)-(11).
    """
    _check(characteristic_acceleration, pitch_angle, alpha_max, allow_zero=False)
    ANGULAR_MOMENTUM.array("h0", h0)
    ANGULAR_MOMENTUM.array("h", h)
    return _polar_angle(h, _chi(h, characteristic_acceleration, pitch_angle), h0,
                        _chi(h0, characteristic_acceleration, pitch_angle), characteristic_acceleration, pitch_angle)


def _polar_angle(h, x, h0, x0, characteristic_acceleration, pitch_angle):
    s, s0 = np.sqrt(x), np.sqrt(x0)
    k = _radial_coefficient(characteristic_acceleration, pitch_angle)
    h = np.asarray(h, dtype=float)
    # 1 - chi = 4 k h^2 / mu^2 taken directly, not as 1 - chi: for a tiny a_c, 1 - chi rounds to 0 and the log
    # below would be log(0).  (1 - chi) = (1 - s)(1 + s), so s0 - s = (chi0 - chi) / (s0 + s), and
    # chi0 - chi = 4 k (h^2 - h0^2) / mu^2.
    one_minus_s = 4.0 * k * h**2 / MU_SUN**2 / (1.0 + s)
    one_minus_s0 = 4.0 * k * np.asarray(h0, dtype=float) ** 2 / MU_SUN**2 / (1.0 + s0)
    d_chi = 4.0 * k * (h - h0) * (h + h0) / MU_SUN**2
    d_s = np.divide(d_chi, s0 + s, out=np.zeros(np.broadcast(d_chi, s).shape), where=(s0 + s) > 0)
    diff_first = 2.0 * (d_s / one_minus_s0) / one_minus_s  # divided in turn: the product underflows for tiny a_c
    diff_log = 2.0 * (np.log(one_minus_s0) - np.log(one_minus_s))
    return (diff_first + diff_log) / (2.0 * np.tan(pitch_angle))


def radial_velocity(h, characteristic_acceleration, pitch_angle, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Analytic radial velocity, dr/dt = (dr/dh)(dh/dt) from Eqs. (4) and (6) [m/s].

    r_dot = 2 h a_c r_earth sin(alpha) / (mu sqrt(chi)): the dashed radial curve
    of the paper's Fig. 2.  Its square over two is the first term of Eq. (12).

    References
    ----------
    Quarta & Mengali, Eqs. (4), (6), (12) and Fig. 2.
    """
    return _radial_velocity(h, chi(h, characteristic_acceleration, pitch_angle, alpha_max=alpha_max),
                            characteristic_acceleration, pitch_angle)


def _radial_velocity(h, x, characteristic_acceleration, pitch_angle):
    h = np.asarray(h, dtype=float)
    if np.any(x <= CHI_ROUNDOFF):
        h_crit = _critical_angular_momentum(characteristic_acceleration, pitch_angle)
        raise BeyondCriticalTime(
            f"h must lie in (0, h*) with h* = {np.min(h_crit):.9g} m^2/s, strictly below the critical angular "
            f"momentum: r_dot is unbounded at chi = 0 (t = t*, Eq. 13); got h = {np.max(h):.9g} m^2/s, "
            f"chi = {np.min(x):.3g} <= CHI_ROUNDOFF = {CHI_ROUNDOFF:g}"
        )
    return 2.0 * h * characteristic_acceleration * R_EARTH * np.sin(pitch_angle) / (MU_SUN * np.sqrt(x))


def circumferential_velocity(h, characteristic_acceleration, pitch_angle, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Analytic circumferential velocity h / r with r from Eq. (6) [m/s] (Fig. 2, dashed)."""
    h = np.asarray(h, dtype=float)
    return h / radius_from_angular_momentum(h, characteristic_acceleration, pitch_angle, alpha_max=alpha_max)


def osculating_energy(h, characteristic_acceleration, pitch_angle, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Specific mechanical energy of the osculating orbit, Eq. (12) [J/kg].

    References
    ----------
    Quarta & Mengali, Eq. (12).
    """
    x = chi(h, characteristic_acceleration, pitch_angle, alpha_max=alpha_max)
    return _energy(h, x, _radius(h, x), characteristic_acceleration, pitch_angle)


def _energy(h, x, r, characteristic_acceleration, pitch_angle):
    h = np.asarray(h, dtype=float)
    a_c = characteristic_acceleration
    # mu^2 - 4 a_c r_earth h^2 cos(alpha) = mu^2 chi.
    kinetic_radial = 2.0 * h**2 * a_c**2 * R_EARTH**2 * np.sin(pitch_angle) ** 2 / (MU_SUN**2 * x)
    return kinetic_radial + h**2 / (2.0 * r**2) - MU_SUN / r


def semimajor_axis(h, characteristic_acceleration, pitch_angle, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Osculating semimajor axis a = -mu / (2 E), E from Eq. (12) [m]."""
    return -MU_SUN / (2.0 * osculating_energy(h, characteristic_acceleration, pitch_angle, alpha_max=alpha_max))


def eccentricity(h, characteristic_acceleration, pitch_angle, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Osculating eccentricity e = sqrt(1 + 2 E h^2 / mu^2), E from Eq. (12).

    The paper prints the formula with a minus sign; with E < 0 on a bound orbit
    the standard relation e^2 = 1 + 2 E h^2 / mu^2 is the one that gives e = 0 on
    a circle (E = -mu / (2 r0), h^2 = mu r0), so it is used here.
    """
    energy = osculating_energy(h, characteristic_acceleration, pitch_angle, alpha_max=alpha_max)
    h = np.asarray(h, dtype=float)
    return np.sqrt(np.maximum(1.0 + 2.0 * energy * h**2 / MU_SUN**2, 0.0))


def critical_time(characteristic_acceleration, pitch_angle, h0=None, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Critical time t* of Eq. (13) [s], past which Eq. (6) has no real root.

    Parameters
    ----------
    characteristic_acceleration : float or array_like
        a_c [m/s^2], > 0.
    pitch_angle : float or array_like
        alpha [rad], in (0, alpha_max]: only an orbit raising has a critical time.
    h0 : float, optional
        Initial angular momentum [m^2/s]; sqrt(mu * 1 AU) by default (r0 = r_earth).

    Returns
    -------
    numpy.ndarray
        t* [s].

    References
    ----------
    Quarta & Mengali, Eq. (13): t* >= 59.2 years for a_c <= 0.1 mm/s^2, alpha <= 30 deg.
    """
    _check(characteristic_acceleration, pitch_angle, alpha_max)
    if np.any(np.asarray(pitch_angle) <= 0.0):
        limit = np.degrees(alpha_max)
        raise ValueError(
            f"pitch_angle must lie in (0, {limit:g}] deg for Eq. (13): an orbit lowering (alpha < 0) "
            "has no critical time"
        )
    h0 = np.sqrt(MU_SUN * AU) if h0 is None else ANGULAR_MOMENTUM.array("h0", h0)
    return _critical_time(characteristic_acceleration, pitch_angle, h0)


def _critical_time(characteristic_acceleration, pitch_angle, h0):
    h_crit = _critical_angular_momentum(characteristic_acceleration, pitch_angle)
    beyond = np.asarray(h0) >= h_crit
    if np.any(beyond):
        raise BeyondCriticalTime(
            f"h0 must lie in (0, h*) with h* = {np.min(h_crit):.9g} m^2/s, the critical angular momentum of "
            f"Eq. (13): the spiral is already past t*; got h0 = {np.max(h0):.9g} m^2/s"
        )
    with np.errstate(divide="ignore"):  # a_c r_earth sin(alpha) underflows for an absurdly small a_c: t* = inf
        return (h_crit - h0) / (characteristic_acceleration * R_EARTH * np.sin(pitch_angle))


def angular_momentum_at_radius(radius, characteristic_acceleration, pitch_angle, *, alpha_max=ALPHA_MAX_DEFAULT):
    """Invert Eq. (6): the angular momentum at which the spiral has radius ``radius`` [m^2/s].

    From Eq. (8), sqrt(chi) = 1 - 2 k r / mu with k = a_c r_earth cos(alpha), so
    h^2 = mu r (1 - k r / mu).  Radii beyond mu / (2 k), the spiral's radius at t*,
    are never reached.
    """
    _check(characteristic_acceleration, pitch_angle, alpha_max)
    r = RADIUS.array("radius", radius)
    k = _radial_coefficient(characteristic_acceleration, pitch_angle)
    r_crit = MU_SUN / (2.0 * k)
    if np.any(r > r_crit):
        raise BeyondCriticalTime(
            f"radius must be <= {np.min(r_crit) / AU:.6g} AU, the largest radius of the constant-pitch spiral "
            f"(reached at t*, Eq. 13); got {np.max(r) / AU:.6g} AU"
        )
    return np.sqrt(MU_SUN * r * (1.0 - k * r / MU_SUN))


def flight_time_to_radius(
    target_radius, characteristic_acceleration, pitch_angle, initial_radius=AU, *, alpha_max=ALPHA_MAX_DEFAULT
):
    """Analytic flight time to a given radius on the constant-pitch spiral, Eqs. (5)-(6) inverted [s].

    Parameters
    ----------
    target_radius : array_like
        Radius to reach [m]; above the start for alpha > 0, below it for alpha < 0.
    characteristic_acceleration : float
        a_c [m/s^2], > 0.
    pitch_angle : float
        alpha [rad], nonzero, in [-alpha_max, alpha_max].
    initial_radius : float
        Radius of the circular parking orbit [m]; 1 AU by default.

    Returns
    -------
    numpy.ndarray
        Flight time [s] from h0 = sqrt(mu r0) to the h of :func:`angular_momentum_at_radius`.

    Raises
    ------
    ValueError
        If the target lies on the wrong side of the start for the sign of alpha,
        inside the small offset of Eq. (6) at t = 0, or beyond the spiral's reach.

    References
    ----------
    Quarta & Mengali, Eqs. (5)-(6); Mars flyby 1521 days, Venus flyby 1063 days.
    """
    _check(characteristic_acceleration, pitch_angle, alpha_max, allow_zero=False)
    r0 = RADIUS.array("initial_radius", initial_radius)
    rf = RADIUS.array("target_radius", target_radius)
    h0 = np.sqrt(MU_SUN * r0)
    r_start = _radius(h0, _chi(h0, characteristic_acceleration, pitch_angle))
    raising = np.asarray(pitch_angle) > 0
    wrong_side = np.where(raising, rf < r_start, rf > r_start)
    if np.any(wrong_side):
        direction = "above" if np.all(raising) else "below"
        raise ValueError(
            f"target_radius must lie {direction} the spiral's starting radius {np.min(r_start) / AU:.9g} AU "
            f"for pitch_angle = {np.degrees(pitch_angle)} deg (alpha > 0 raises the orbit, alpha < 0 lowers it); "
            f"got {rf.ravel()[np.argmax(wrong_side.ravel())] / AU:.9g} AU"
        )
    h = angular_momentum_at_radius(rf, characteristic_acceleration, pitch_angle, alpha_max=alpha_max)
    return (h - h0) / (characteristic_acceleration * R_EARTH * np.sin(pitch_angle))


def thrust_time_circle_to_circle(
    initial_radius, target_radius, characteristic_acceleration, pitch_angle=ALPHA_MAX_DEFAULT,
    *, alpha_max=ALPHA_MAX_DEFAULT,
):
    """Thrust time of a circle-to-circle transfer from Eq. (5) with h = sqrt(mu r) at the target [s].

    A minimum-time transfer thrusts at |alpha| = alpha_max on every propelled arc,
    so the angular momentum must change by |sqrt(mu rf) - sqrt(mu r0)| at the rate
    a_c r_earth sin(alpha_max).  Only |pitch_angle| is used: its sign follows the
    direction of the transfer.

    Returns
    -------
    numpy.ndarray
        Thrust time [s], > 0.  Earth-Mars (1.524 AU), a_c = 0.1 mm/s^2, 30 deg: 1617 days.

    References
    ----------
    Quarta & Mengali, Eq. (5) and the last paragraph of "Numerical Simulations".
    """
    CHARACTERISTIC_ACCELERATION.array("characteristic_acceleration", characteristic_acceleration)
    check_pitch_angle(pitch_angle, alpha_max, allow_zero=False)
    r0 = RADIUS.array("initial_radius", initial_radius)
    rf = RADIUS.array("target_radius", target_radius)
    if np.any(r0 == rf):
        raise ValueError("target_radius must differ from initial_radius: there is no transfer to make")
    dh = np.abs(np.sqrt(MU_SUN * rf) - np.sqrt(MU_SUN * r0))
    return dh / (characteristic_acceleration * R_EARTH * np.sin(np.abs(pitch_angle)))


@dataclass(frozen=True)
class AnalyticTrajectory:
    """The analytic constant-pitch trajectory sampled at times ``t`` (SI units).

    Build it with :func:`analytic_trajectory`.  Attributes are arrays over ``t``:
    ``h`` (Eq. 5), ``chi`` (Eq. 7), ``r`` (Eq. 8), ``theta`` (Eq. 10), ``r_dot`` and
    ``v_theta`` (Fig. 2), ``energy`` (Eq. 12), ``semimajor_axis``, ``eccentricity``.
    """

    t: np.ndarray
    h: np.ndarray
    chi: np.ndarray
    r: np.ndarray
    theta: np.ndarray
    r_dot: np.ndarray
    v_theta: np.ndarray
    energy: np.ndarray
    semimajor_axis: np.ndarray
    eccentricity: np.ndarray


def analytic_trajectory(
    t, characteristic_acceleration, pitch_angle, initial_radius=AU, *, alpha_max=ALPHA_MAX_DEFAULT
) -> AnalyticTrajectory:
    """Evaluate Eqs. (5)-(12) along the times ``t`` [s] from a circular orbit of radius ``initial_radius``.

    Raises :class:`BeyondCriticalTime` naming ``t`` if any time exceeds the critical time t* of Eq. (13).
    """
    characteristic_acceleration = CHARACTERISTIC_ACCELERATION.scalar("characteristic_acceleration",
                                                                     characteristic_acceleration)
    pitch_angle = ANGLE.scalar("pitch_angle", pitch_angle)
    check_pitch_angle(pitch_angle, alpha_max, allow_zero=False)
    initial_radius = RADIUS.scalar("initial_radius", initial_radius)
    h0 = np.sqrt(MU_SUN * initial_radius)
    t = check_finite("t", t, "s")
    if pitch_angle > 0:
        t_star = _critical_time(characteristic_acceleration, pitch_angle, h0)
        if np.any(t >= t_star):
            raise BeyondCriticalTime(
                f"t must be < t* = {t_star:.6g} s = {t_star / YEAR:.4g} years (Eq. 13), where Eq. (6) has "
                f"no real root; got t = {np.max(t):.6g} s"
            )
    args = (characteristic_acceleration, pitch_angle)
    h = ANGULAR_MOMENTUM.array("h", _angular_momentum(t, *args, h0))  # a lowering spiral may run out of h
    x = _chi(h, *args)
    r = _radius(h, x)
    energy = _energy(h, x, r, *args)
    return AnalyticTrajectory(
        t=t,
        h=h,
        chi=x,
        r=r,
        theta=_polar_angle(h, x, h0, _chi(h0, *args), *args),
        r_dot=_radial_velocity(h, x, *args),
        v_theta=h / r,
        energy=energy,
        semimajor_axis=-MU_SUN / (2.0 * energy),
        eccentricity=np.sqrt(np.maximum(1.0 + 2.0 * energy * h**2 / MU_SUN**2, 0.0)),
    )
