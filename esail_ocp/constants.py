"""Physical constants (SI) and the canonical unit system used inside the model.

The public API of :mod:`esail_ocp` is in SI units (metres, seconds, radians).
Inside the CasADi model and the NLP everything is expressed in canonical
units, in which the length unit is one astronomical unit and the Sun's
gravitational parameter is one.  The conversion lives here and nowhere else.

References
----------
Quarta, A. A. and Mengali, G., "Trajectory Approximation for Low-Performance
Electric Sail with Constant Thrust Angle", Journal of Guidance, Control, and
Dynamics (Engineering Note).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

AU: float = 149_597_870_700.0
"""Astronomical unit [m] (IAU 2012 Resolution B2, exact). Also the paper's r_earth."""

MU_SUN: float = 1.32712440018e20
"""Sun's gravitational parameter mu_sun [m^3/s^2]."""

DAY: float = 86_400.0
"""One day [s]."""

YEAR: float = 365.25 * DAY
"""One Julian year [s]."""

MM_PER_S2: float = 1.0e-3
"""One mm/s^2 in m/s^2 (the paper quotes characteristic accelerations in mm/s^2)."""

MARS_RADIUS: float = 1.524 * AU
"""Mars orbit radius of the paper's flyby and rendezvous examples [m]."""

VENUS_RADIUS: float = 0.723 * AU
"""Venus orbit radius of the paper's flyby example [m]."""

ALPHA_MAX_DEFAULT: float = math.radians(30.0)
"""Largest sail pitch angle of the current E-sail design [rad] (paper, after Eq. 1)."""


@dataclass(frozen=True)
class CanonicalUnits:
    """Canonical units with length unit ``length`` and gravitational parameter one.

    Parameters
    ----------
    length : float
        Length unit [m]; one astronomical unit by default.
    mu : float
        Gravitational parameter [m^3/s^2] that becomes one.

    Notes
    -----
    The time unit is ``sqrt(length**3 / mu)`` (one year / 2 pi for the Sun and
    1 AU), the velocity unit ``sqrt(mu / length)`` (the circular speed at 1 AU),
    the acceleration unit ``mu / length**2`` (the solar gravity at 1 AU), and the
    angular-momentum unit ``sqrt(mu * length)``.
    """

    length: float = AU
    mu: float = MU_SUN

    @property
    def time(self) -> float:
        """Time unit [s]."""
        return math.sqrt(self.length**3 / self.mu)

    @property
    def velocity(self) -> float:
        """Velocity unit [m/s]."""
        return math.sqrt(self.mu / self.length)

    @property
    def acceleration(self) -> float:
        """Acceleration unit [m/s^2]."""
        return self.mu / self.length**2

    @property
    def angular_momentum(self) -> float:
        """Angular-momentum unit [m^2/s]."""
        return math.sqrt(self.mu * self.length)

    def state_scale(self) -> tuple[float, float, float, float]:
        """SI value of one canonical unit of each state (r, theta, r_dot, h)."""
        return (self.length, 1.0, self.velocity, self.angular_momentum)

    def state_to_si(self, states):
        """Canonical states ``(..., 4)`` (r, theta, r_dot, h) as an SI array; the one state conversion."""
        import numpy as np  # local: the constants stay importable without numpy

        return np.asarray(states, dtype=float) * np.array(self.state_scale())

    def state_from_si(self, states):
        """SI states ``(..., 4)`` (r [m], theta, r_dot [m/s], h [m^2/s]) as a canonical array."""
        import numpy as np

        return np.asarray(states, dtype=float) / np.array(self.state_scale())


SUN_AU = CanonicalUnits()
"""The canonical units used throughout the package (length 1 AU, mu_sun = 1)."""
