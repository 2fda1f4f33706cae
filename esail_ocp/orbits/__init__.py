"""Heliocentric orbits in three dimensions: classical and modified equinoctial elements, Cartesian states, and
the planets' mean orbits at J2000 (pure numpy, SI units at the public API).
"""

from esail_ocp.orbits.elements import (
    ECCENTRICITY,
    INCLINATION,
    MAX_APHELION,
    ORBIT_ANGLE,
    PLANETS,
    SUN_RADIUS,
    Orbit,
    cartesian_to_mee,
    keplerian_from_mee,
    mee_from_keplerian,
    mee_to_cartesian,
    orbit_from_cartesian,
    planet,
)

__all__ = [
    "ECCENTRICITY", "INCLINATION", "MAX_APHELION", "ORBIT_ANGLE", "PLANETS", "SUN_RADIUS", "Orbit", "cartesian_to_mee",
    "keplerian_from_mee", "mee_from_keplerian", "mee_to_cartesian", "orbit_from_cartesian", "planet",
]
