"""The three-dimensional orbit-to-orbit transfers from Earth to the planets, findable by name.

Each is an :class:`~esail_ocp.spatial.problem.OrbitTransfer` from Earth's mean J2000 orbit to the planet's
(Standish's elements, :data:`esail_ocp.orbits.PLANETS`: eccentric and inclined), with the paper's
a_c = 0.1 mm/s^2 and alpha_max = 30 deg, the departure position on Earth's orbit free and the arrival
anywhere on the target orbit (an orbit transfer, not a rendezvous with the planet).  They are solved by
:func:`esail_ocp.spatial.solve_orbit_transfer` (``esail-ocp solve earth-mars-orbit``).

References
----------
Quarta, A. A. and Mengali, G., "Trajectory Approximation for Low-Performance Electric Sail with Constant
Thrust Angle": a_c = 0.1 mm/s^2, alpha_max = 30 deg (Numerical Simulations).
Standish, E. M., "Keplerian Elements for Approximate Positions of the Major Planets", Table 1.
"""

from __future__ import annotations

import math

from esail_ocp.constants import MM_PER_S2
from esail_ocp.orbits import planet
from esail_ocp.spatial.problem import OrbitTransfer

__all__ = ["EARTH_JUPITER_ORBIT", "EARTH_MARS_ORBIT", "EARTH_MERCURY_ORBIT", "EARTH_VENUS_ORBIT",
           "ORBIT_CHARACTERISTIC_ACCELERATION", "ORBIT_TRANSFERS"]

ORBIT_CHARACTERISTIC_ACCELERATION = 0.1 * MM_PER_S2
"""a_c [m/s^2] of the named orbit transfers: the paper's 0.1 mm/s^2 (as the planar transfers')."""

_ALPHA_MAX = math.radians(30.0)


def _from_earth(body: str) -> OrbitTransfer:
    return OrbitTransfer(name=f"earth-{body}-orbit", departure=planet("earth"), target=planet(body),
                         characteristic_acceleration=ORBIT_CHARACTERISTIC_ACCELERATION, alpha_max=_ALPHA_MAX,
                         coasting=True, departure_longitude=None)


EARTH_MERCURY_ORBIT = _from_earth("mercury")
"""Earth's J2000 orbit to Mercury's (0.387 AU, e = 0.206, i = 7.0 deg)."""
EARTH_VENUS_ORBIT = _from_earth("venus")
"""Earth's J2000 orbit to Venus's (0.723 AU, e = 0.0068, i = 3.39 deg)."""
EARTH_MARS_ORBIT = _from_earth("mars")
"""Earth's J2000 orbit to Mars's (1.524 AU, e = 0.093, i = 1.85 deg)."""
EARTH_JUPITER_ORBIT = _from_earth("jupiter")
"""Earth's J2000 orbit to Jupiter's (5.203 AU, e = 0.048, i = 1.30 deg): the longest of the four."""

ORBIT_TRANSFERS: dict[str, OrbitTransfer] = {
    p.name: p for p in (EARTH_MERCURY_ORBIT, EARTH_VENUS_ORBIT, EARTH_MARS_ORBIT, EARTH_JUPITER_ORBIT)}
"""All named orbit transfers, by name (part of :data:`esail_ocp.problems.PROBLEMS`)."""
