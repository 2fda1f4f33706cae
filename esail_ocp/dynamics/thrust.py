"""Thrust laws of the E-sail: the paper's Eq. (1) and the Huo-Mengali-Quarta (2018) geometric model.

A thrust law maps the sail attitude (a pitch angle) and a throttle to the model
control ``u = (u_r, u_theta)`` of :mod:`esail_ocp.dynamics.model`, the
propulsive acceleration in units of ``a_c r_earth / r``.  Eqs. (2)-(4) are
linear in ``u``, so the model, the propagator and the NLP need nothing else
from a law than this map, its inverse, its reachable set and, for the minimum
principle, the largest projection of that set on a direction.

* :class:`Ideal` (``"ideal"``): Eq. (1), ``u = eta (cos alpha, sin alpha)``,
  ``|alpha| <= alpha_max``; the pitch angle *is* the thrust cone angle.  Its
  reachable set is the circular sector of radius 1 and half-angle alpha_max.
* :class:`Huo2018` (``"huo2018"``): ``a = tau (1/2) [r_hat + (r_hat . n) n]``
  with ``n`` the normal of the sail nominal plane at sail pitch ``alpha_n``
  from the Sun-spacecraft line and ``tau`` in [0, 1] the switching parameter
  (tether voltage), so ``u_r = tau (1 + cos^2 alpha_n)/2`` and
  ``u_theta = tau sin(alpha_n) cos(alpha_n)/2``.  For ``tau = 1`` the tip of
  ``u`` runs over the circle of centre (3/4, 0) and radius 1/4 (at the angle
  ``2 alpha_n`` from its centre), so the reachable set is the convex hull of
  the origin and that disk; the cone angle peaks at asin(1/3) = 19.47 deg for
  ``tan(alpha_n) = sqrt(2)``.

To add a law: subclass :class:`ThrustModel`, implement :meth:`~ThrustModel.acceleration`,
:meth:`~ThrustModel.pitch_throttle` and :meth:`~ThrustModel.switching`, set the
class attributes, and add it to :data:`THRUST_MODELS`.

References
----------
Quarta, A. A. and Mengali, G., "Trajectory Approximation for Low-Performance
Electric Sail with Constant Thrust Angle", Eq. (1).
Huo, M., Mengali, G. and Quarta, A. A., "Electric Sail Thrust Model from a
Geometrical Perspective", J. Guidance, Control, and Dynamics 41(3), 2018,
doi:10.2514/1.G003169 (a = tau a_c (r_earth/r) [r_hat + (r_hat . n) n] / 2).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from esail_ocp.constants import ALPHA_MAX_DEFAULT
from esail_ocp.validation import check_finite

__all__ = ["ThrustModel", "Ideal", "Huo2018", "THRUST_MODELS", "thrust_model", "equivalent_constant_pitch",
           "best_pitch_thrust_time", "HUO_MAX_CONE_ANGLE", "HUO_PEAK_CONE_PITCH"]

HUO_MAX_CONE_ANGLE: float = math.asin(1.0 / 3.0)
"""Largest thrust cone angle of the Huo model, asin(1/3) = 19.47 deg: the tangent from the origin to the
circle of centre 3/4 and radius 1/4 [rad]."""
HUO_PEAK_CONE_PITCH: float = math.atan(math.sqrt(2.0))
"""Sail pitch angle of the largest cone angle, tan(alpha_n) = sqrt(2), 54.74 deg [rad]."""


class ThrustModel:
    """A thrust law: sail pitch angle and throttle to the model control ``u`` and back.

    Attributes ``name`` (key of :data:`THRUST_MODELS`), ``parameters`` (the
    :class:`~esail_ocp.mintime.problem.Transfer` fields it reads),
    ``pitch_limit`` (largest |sail pitch| [rad]), ``max_cone_angle`` (largest
    |thrust cone angle| [rad]) and ``best_pitch`` (the sail pitch [rad], >= 0,
    that maximises the circumferential acceleration: the constant pitch of the
    Eq. (5) thrust time).
    """

    name: ClassVar[str] = ""
    parameters: ClassVar[tuple[str, ...]] = ()
    pitch_limit: float
    max_cone_angle: float
    best_pitch: float

    def acceleration(self, sail_pitch, throttle=1.0) -> np.ndarray:
        """Model control ``u (..., 2)`` [units of a_c r_earth / r] at a sail pitch [rad] and throttle in [0, 1]."""
        raise NotImplementedError

    def pitch_throttle(self, u) -> tuple[np.ndarray, np.ndarray]:
        """Sail pitch [rad] and throttle of model controls ``u (..., 2)``; the pitch is NaN where the throttle is
        (numerically, <= 1e-6) zero.  The inverse of :meth:`acceleration` on the reachable set."""
        raise NotImplementedError

    def switching(self, q_r, q_t) -> tuple[np.ndarray, np.ndarray]:
        """``max q . u`` over the full-throttle controls, and the sail pitch [rad] that attains it.

        With ``q = -(lambda_rdot / r, lambda_h)`` the Hamiltonian's control term
        is ``-a_c q . u`` (Eqs. 3-4), so ``a_c`` times this maximum is the
        switching function: thrust where it is positive.
        """
        raise NotImplementedError

    def cone_angle(self, sail_pitch) -> np.ndarray:
        """Thrust cone angle [rad] (angle of ``u`` from the radial direction) at a sail pitch."""
        u = self.acceleration(sail_pitch)
        return np.arctan2(u[..., 1], u[..., 0])

    def magnitude(self, sail_pitch) -> np.ndarray:
        """``|u|`` at full throttle: the acceleration in units of a_c r_earth / r."""
        u = self.acceleration(sail_pitch)
        return np.hypot(u[..., 0], u[..., 1])

    def __eq__(self, other) -> bool:
        return type(self) is type(other) and vars(self) == vars(other)

    def __hash__(self) -> int:
        return hash((type(self).__name__, tuple(sorted(vars(self).items()))))

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in vars(self).items() if k in self.parameters)
        return f"{type(self).__name__}({args})"


def _pitch_array(sail_pitch, limit: float) -> np.ndarray:
    a = check_finite("sail_pitch", sail_pitch, "rad")
    bad = np.abs(a) > limit * (1 + 1e-6)  # an NLP optimum sits on its bound to Ipopt's tolerance
    if np.any(bad):
        raise ValueError(f"sail_pitch must lie in [-{math.degrees(limit):g}, {math.degrees(limit):g}] deg; got "
                         f"{math.degrees(float(a[bad].ravel()[0])):.6g} deg")
    return a


def _throttle_array(throttle) -> np.ndarray:
    eta = check_finite("throttle", throttle)
    if np.any((eta < 0.0) | (eta > 1.0)):
        raise ValueError(f"throttle must lie in [0, 1]; got {eta[(eta < 0.0) | (eta > 1.0)].ravel()[0]:.6g}")
    return eta


def _controls(u) -> np.ndarray:
    u = check_finite("u", u)
    if u.ndim == 0 or u.shape[-1] != 2:
        raise ValueError(f"u must have shape (..., 2): (u_r, u_theta) along the last axis; got shape {u.shape}")
    return u


class Ideal(ThrustModel):
    """Eq. (1): ``u = eta (cos alpha, sin alpha)``, ``|alpha| <= alpha_max``; pitch and cone angle coincide.

    Parameters
    ----------
    alpha_max : float
        Largest pitch angle [rad], in (0, pi/2); 30 deg by default (paper, after Eq. 1).
    """

    name = "ideal"
    parameters = ("alpha_max",)

    def __init__(self, alpha_max: float = ALPHA_MAX_DEFAULT) -> None:
        alpha_max = float(alpha_max)
        if not 0.0 < alpha_max < 0.5 * math.pi:
            raise ValueError(f"alpha_max must be in (0, 90) deg, got {math.degrees(alpha_max):.6g} deg")
        self.alpha_max = alpha_max
        self.pitch_limit = self.max_cone_angle = self.best_pitch = alpha_max

    def acceleration(self, sail_pitch, throttle=1.0) -> np.ndarray:
        a = _pitch_array(sail_pitch, self.alpha_max)
        eta = _throttle_array(throttle)
        return np.stack(np.broadcast_arrays(eta * np.cos(a), eta * np.sin(a)), axis=-1)

    def pitch_throttle(self, u) -> tuple[np.ndarray, np.ndarray]:
        u = _controls(u)
        throttle = np.hypot(u[..., 0], u[..., 1])
        with np.errstate(invalid="ignore"):
            pitch = np.where(throttle > 1e-6, np.arctan2(u[..., 1], u[..., 0]), np.nan)
        return pitch, throttle

    def switching(self, q_r, q_t) -> tuple[np.ndarray, np.ndarray]:
        q_r, q_t = np.asarray(q_r, dtype=float), np.asarray(q_t, dtype=float)
        alpha_star = np.clip(np.arctan2(q_t, q_r), -self.alpha_max, self.alpha_max)
        return q_r * np.cos(alpha_star) + q_t * np.sin(alpha_star), alpha_star


class Huo2018(ThrustModel):
    """Huo, Mengali & Quarta (2018): ``u = tau/2 (1 + cos^2 alpha_n, sin alpha_n cos alpha_n)``.

    The sail pitch ``alpha_n`` (of the nominal plane's normal from the
    Sun-spacecraft line) ranges over [-90, 90] deg and ``tau`` over [0, 1].  The
    model takes no parameter: its cone angle is bounded by the geometry,
    ``|alpha| <= asin(1/3) = 19.47 deg`` (:data:`HUO_MAX_CONE_ANGLE`).

    References
    ----------
    Huo, Mengali & Quarta (2018), the thrust vector in the orbital frame.
    """

    name = "huo2018"
    parameters = ()

    def __init__(self) -> None:
        self.pitch_limit = 0.5 * math.pi
        self.max_cone_angle = HUO_MAX_CONE_ANGLE
        self.best_pitch = 0.25 * math.pi  # max of sin(a) cos(a)/2: u_theta = 1/4, u_r = 3/4

    def acceleration(self, sail_pitch, throttle=1.0) -> np.ndarray:
        a = _pitch_array(sail_pitch, self.pitch_limit)
        tau = _throttle_array(throttle)
        c, s = np.cos(a), np.sin(a)
        return np.stack(np.broadcast_arrays(0.5 * tau * (1.0 + c * c), 0.5 * tau * s * c), axis=-1)

    def pitch_throttle(self, u) -> tuple[np.ndarray, np.ndarray]:
        """The outer-arc inverse: of the two sail pitches that thrust along ``u``'s direction, the one of larger
        acceleration (``|alpha_n| <= 54.74 deg``), with ``tau = |u| / rho``, ``rho`` its acceleration.

        The ray at cone angle ``alpha`` meets the circle where
        ``rho^2 - (3/2) rho cos(alpha) + 1/2 = 0``; the far root is
        ``rho = (3 cos(alpha) + sqrt(9 cos^2(alpha) - 8)) / 4`` (a direction outside the cone, round-off of an
        NLP iterate, is taken at the tangent point).
        """
        u = _controls(u)
        norm = np.hypot(u[..., 0], u[..., 1])
        alpha = np.arctan2(u[..., 1], u[..., 0])
        cos_a = np.cos(alpha)
        rho = 0.25 * (3.0 * cos_a + np.sqrt(np.maximum(9.0 * cos_a**2 - 8.0, 0.0)))
        with np.errstate(invalid="ignore", divide="ignore"):
            tau = np.where(norm > 0.0, norm / np.where(rho > 0.0, rho, 1.0), 0.0)
            pitch = 0.5 * np.arctan2(rho * np.sin(alpha), rho * cos_a - 0.75)
        return np.where(tau > 1e-6, pitch, np.nan), tau

    def switching(self, q_r, q_t) -> tuple[np.ndarray, np.ndarray]:
        """``max q . u`` over the circle ``(3/4, 0) + (1/4)(cos 2 alpha_n, sin 2 alpha_n)`` is
        ``3 q_r / 4 + |q| / 4``, at ``2 alpha_n = atan2(q_t, q_r)``."""
        q_r, q_t = np.asarray(q_r, dtype=float), np.asarray(q_t, dtype=float)
        return 0.75 * q_r + 0.25 * np.hypot(q_r, q_t), 0.5 * np.arctan2(q_t, q_r)


THRUST_MODELS: dict[str, type[ThrustModel]] = {"ideal": Ideal, "huo2018": Huo2018}
"""Thrust laws by name: ``Transfer.thrust_model`` and ``esail-ocp solve --thrust-model`` are keys of this."""


def thrust_model(name: str, **parameters: float) -> ThrustModel:
    """The law registered under ``name``, built with ``parameters`` (only the ones it takes).

    Raises
    ------
    ValueError
        For an unknown name (listing the known ones) or a parameter the law does not take (naming it).
    """
    try:
        cls = THRUST_MODELS[name]
    except (KeyError, TypeError):
        raise ValueError(f"thrust_model must be one of {tuple(THRUST_MODELS)}, got {name!r}") from None
    extra = sorted(set(parameters) - set(cls.parameters))
    if extra:
        takes = ", ".join(cls.parameters) or "no parameter"
        raise ValueError(f"thrust model {name!r} does not take {', '.join(extra)} (it takes {takes})")
    return cls(**parameters)


def equivalent_constant_pitch(model: ThrustModel | str, sail_pitch, characteristic_acceleration):
    """The Eq. (1) sail that flies like ``model`` held at a constant sail pitch: ``(a_c_eff, alpha_eff)``.

    At a constant sail pitch and full throttle every law gives a thrust of
    constant magnitude ``|u|`` (in units of a_c r_earth / r) and constant cone
    angle, so Eqs. (5)-(13) apply with ``a_c_eff = a_c |u|`` and ``alpha`` the
    cone angle.  For ``huo2018``: ``a_c_eff = a_c sqrt(1 + 3 cos^2 alpha_n) / 2``,
    ``tan(alpha_eff) = sin(alpha_n) cos(alpha_n) / (1 + cos^2 alpha_n)``, so the
    Eq. (5) rate ``a_c_eff sin(alpha_eff) = a_c sin(alpha_n) cos(alpha_n) / 2``.

    Parameters
    ----------
    model : ThrustModel or str
        The law (a name of :data:`THRUST_MODELS` builds it with its defaults).
    sail_pitch : float or array_like
        Sail pitch [rad] within the law's range.
    characteristic_acceleration : float or array_like
        a_c [m/s^2], > 0.

    Returns
    -------
    (a_c_eff [m/s^2], alpha_eff [rad]) : ndarrays

    References
    ----------
    Quarta & Mengali, Eqs. (1) and (5)-(13); Huo, Mengali & Quarta (2018).
    """
    law = thrust_model(model) if isinstance(model, str) else model
    a_c = check_finite("characteristic_acceleration", characteristic_acceleration, "m/s^2")
    if np.any(a_c <= 0.0):
        raise ValueError(f"characteristic_acceleration must be > 0 m/s^2, got {a_c[a_c <= 0.0].ravel()[0]!r}")
    u = law.acceleration(sail_pitch)
    return a_c * np.hypot(u[..., 0], u[..., 1]), np.arctan2(u[..., 1], u[..., 0])


def best_pitch_thrust_time(model: ThrustModel | str, initial_radius, target_radius, characteristic_acceleration):
    """Eq. (5)-type thrust time of a circle-to-circle transfer at the law's best constant sail pitch [s].

    The sail pitch that maximises the circumferential acceleration (``model.best_pitch``: alpha_max for
    ``ideal``, 45 deg for ``huo2018``, where ``u_theta = 1/4``) changes h at the constant rate
    ``a_c_eff r_earth sin(alpha_eff)`` (:func:`equivalent_constant_pitch`), so the thrust time to the target's
    circular angular momentum is Eq. (5) solved for t.  Huo2018 Earth-Mars, a_c = 0.1 mm/s^2: 3233.6 days,
    twice the 1616.8 days of Eq. (1) at 30 deg.

    References
    ----------
    Quarta & Mengali, Eq. (5) and the minimum-time paragraph; Huo, Mengali & Quarta (2018).
    """
    from esail_ocp.dynamics.analytic import thrust_time_circle_to_circle

    law = thrust_model(model) if isinstance(model, str) else model
    a_eff, alpha = equivalent_constant_pitch(law, law.best_pitch, characteristic_acceleration)
    return thrust_time_circle_to_circle(initial_radius, target_radius, a_eff, alpha, alpha_max=float(np.max(alpha)))
