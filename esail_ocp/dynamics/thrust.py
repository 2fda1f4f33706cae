"""The physics of a thrust law: the sail pitch and throttle to the model control ``u``, and back.

A thrust law maps the sail attitude (a pitch angle) and a throttle to the model control ``u = (u_r, u_theta)``
of :mod:`esail_ocp.dynamics.model`, the propulsive acceleration in units of ``a_c r_earth / r``.  Eqs. (2)-(4)
are linear in ``u``, so the model, the propagator and the NLP need nothing else from a law than this map, its
inverse, its reachable set and, for the minimum principle, the largest projection of that set on a direction:
:class:`ThrustModel`.  The laws (Eq. (1), Huo et al. 2018) subclass it with their NLP control sets, one module
each, in :mod:`esail_ocp.mintime.controls`, whose registry names them.

References
----------
Quarta, A. A. and Mengali, G., "Trajectory Approximation for Low-Performance
Electric Sail with Constant Thrust Angle", Eqs. (1) and (5)-(13).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from esail_ocp.validation import CHARACTERISTIC_ACCELERATION, THROTTLE, check_finite, pitch_range

__all__ = ["ThrustModel"]


class ThrustModel:
    """A thrust law's physics: sail pitch angle and throttle to the model control ``u`` and back.

    Attributes ``name`` (its registry key), ``parameters`` (the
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

    @property
    def circumferential_rate(self) -> float:
        """``u_theta`` at the best pitch and full throttle: Eq. (5)'s ``dh/dt`` in units of ``a_c r_earth``."""
        return float(self.acceleration(self.best_pitch)[..., 1])

    def cone_angle(self, sail_pitch) -> np.ndarray:
        """Thrust cone angle [rad] (angle of ``u`` from the radial direction) at a sail pitch."""
        u = self.acceleration(sail_pitch)
        return np.arctan2(u[..., 1], u[..., 0])

    def magnitude(self, sail_pitch) -> np.ndarray:
        """``|u|`` at full throttle: the acceleration in units of a_c r_earth / r."""
        u = self.acceleration(sail_pitch)
        return np.hypot(u[..., 0], u[..., 1])

    def equivalent_constant_pitch(self, sail_pitch, characteristic_acceleration) -> tuple[np.ndarray, np.ndarray]:
        """The Eq. (1) sail that flies like this law held at a constant sail pitch: ``(a_c_eff, alpha_eff)``.

        At a constant sail pitch and full throttle every law gives a thrust of constant magnitude ``|u|`` and
        constant cone angle, so Eqs. (5)-(13) apply with ``a_c_eff = a_c |u|`` and ``alpha`` the cone angle.

        Parameters
        ----------
        sail_pitch : float or array_like
            Sail pitch [rad] within the law's range.
        characteristic_acceleration : float or array_like
            a_c [m/s^2], > 0.

        Returns
        -------
        (a_c_eff [m/s^2], alpha_eff [rad]) : ndarrays

        References
        ----------
        Quarta & Mengali, Eqs. (1) and (5)-(13).
        """
        a_c = self._checked_acceleration(characteristic_acceleration)
        u = self.acceleration(sail_pitch)
        return a_c * np.hypot(u[..., 0], u[..., 1]), np.arctan2(u[..., 1], u[..., 0])

    def best_pitch_thrust_time(self, initial_radius, target_radius, characteristic_acceleration):
        """Eq. (5)'s thrust time [s] of a circle-to-circle transfer at :attr:`best_pitch`, where h changes at the
        constant rate ``a_c_eff r_earth sin(alpha_eff)`` of :meth:`equivalent_constant_pitch` (Quarta & Mengali,
        Eq. 5 and the minimum-time paragraph)."""
        from esail_ocp.dynamics.analytic import thrust_time_circle_to_circle

        a_eff, alpha = self.equivalent_constant_pitch(self.best_pitch, characteristic_acceleration)
        return thrust_time_circle_to_circle(initial_radius, target_radius, a_eff, alpha,
                                            alpha_max=float(np.max(alpha)))

    def _checked_pitch(self, sail_pitch) -> np.ndarray:
        # an NLP optimum sits on its bound to Ipopt's tolerance
        return pitch_range(self.pitch_limit * (1 + 1e-6), open_ends=False).array("sail_pitch", sail_pitch, empty=True)

    @staticmethod
    def _checked_acceleration(characteristic_acceleration) -> np.ndarray:
        return CHARACTERISTIC_ACCELERATION.array("characteristic_acceleration", characteristic_acceleration)

    @staticmethod
    def _checked_throttle(throttle) -> np.ndarray:
        return THROTTLE.array("throttle", throttle, empty=True)

    @staticmethod
    def _checked_controls(u) -> np.ndarray:
        u = check_finite("u", u)
        if u.ndim == 0 or u.shape[-1] != 2:
            raise ValueError(f"u must have shape (..., 2): (u_r, u_theta) along the last axis; got shape {u.shape}")
        return u

    def __eq__(self, other) -> bool:
        return type(self) is type(other) and vars(self) == vars(other)

    def __hash__(self) -> int:
        return hash((type(self).__name__, tuple(sorted(vars(self).items()))))

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in vars(self).items() if k in self.parameters)
        return f"{type(self).__name__}({args})"
