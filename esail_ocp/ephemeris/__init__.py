"""Dates and ephemerides: where the planets are at a date, offline, as numpy and as CasADi expressions.

:mod:`~esail_ocp.ephemeris.dates` reads ISO dates (TDB) through astropy.time; :mod:`~esail_ocp.ephemeris.bodies`
gives a planet's heliocentric state from ERFA (no download) or a body's on a Kepler orbit, in the ecliptic
J2000 frame of :mod:`esail_ocp.orbits`; :mod:`~esail_ocp.ephemeris.jpl` the same from a JPL ephemeris (DE421 and
later, read by the optional jplephem).
"""

from esail_ocp.ephemeris.bodies import (
    ERFA_BODIES,
    OBLIQUITY_J2000,
    Body,
    EphemerisFit,
    ErfaBody,
    KeplerBody,
    body,
    fit,
    mee_to_cartesian_expr,
)
from esail_ocp.ephemeris.dates import J2000_JD, DateLike, canonical_time, iso_date, jd_from_canonical, parse_date
from esail_ocp.ephemeris.jpl import JPL_BODIES, JplBody

__all__ = [
    "ERFA_BODIES", "JPL_BODIES", "OBLIQUITY_J2000", "Body", "EphemerisFit", "ErfaBody", "JplBody", "KeplerBody", "body",
    "fit",
    "mee_to_cartesian_expr", "J2000_JD", "DateLike", "canonical_time", "iso_date", "jd_from_canonical", "parse_date",
]
