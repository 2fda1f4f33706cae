"""Rendezvous with the planets themselves at a date, and the circular coplanar check of the phased transfer.

Each is a :class:`~esail_ocp.rendezvous.problem.Rendezvous` solved by
:func:`esail_ocp.rendezvous.solve_rendezvous` (``esail-ocp solve earth-mars --depart 2030-01-01`` builds the
same from the command line).  The planets come from ERFA (offline); the circles are
:class:`~esail_ocp.orbits.Orbit` bodies with their mean longitudes, a Kepler ephemeris.

References
----------
Quarta, A. A. and Mengali, G., "Trajectory Approximation for Low-Performance Electric Sail with Constant
Thrust Angle": a_c = 0.1 mm/s^2, alpha_max = 30 deg.
"""

from __future__ import annotations

from esail_ocp.orbits import Orbit
from esail_ocp.rendezvous.problem import Rendezvous

from .transfers import EARTH_MARS_PHASED, PAPER_CHARACTERISTIC_ACCELERATION

__all__ = ["EARTH_MARS_RENDEZVOUS", "EARTH_VENUS_RENDEZVOUS", "EARTH_MARS_CIRCLES_RENDEZVOUS", "RENDEZVOUS",
           "circles_rendezvous"]

EARTH_MARS_RENDEZVOUS = Rendezvous(name="earth-mars-rendezvous", departure_body="earth", target_body="mars",
                                   departure_date="2030-01-01",
                                   characteristic_acceleration=PAPER_CHARACTERISTIC_ACCELERATION)
"""Earth to Mars itself (ERFA), leaving on 2030-01-01 (TDB) at the paper's a_c and alpha_max."""

EARTH_VENUS_RENDEZVOUS = EARTH_MARS_RENDEZVOUS.with_overrides(name="earth-venus-rendezvous", target_body="venus")
"""Earth to Venus itself (ERFA), leaving on 2030-01-01 (TDB)."""


def circles_rendezvous(transfer=EARTH_MARS_PHASED, date: str = "2000-01-01T12:00") -> Rendezvous:
    """The rendezvous of a planar phased :class:`~esail_ocp.mintime.problem.Transfer` between bodies on its
    circles: the departure body at mean longitude 0 and the target at ``target_phase`` on ``date`` (their
    common epoch), both in the ecliptic plane."""
    def circle(name: str, radius: float, longitude: float) -> Orbit:
        return Orbit(semi_major_axis=radius, eccentricity=0.0, inclination=0.0, raan=0.0,
                     argument_of_perihelion=0.0, epoch=date, name=name, mean_longitude=longitude)
    return Rendezvous(name=f"{transfer.name}-circles", departure_body=circle("departure-circle",
                                                                            transfer.initial_radius, 0.0),
                      target_body=circle("target-circle", transfer.target_radius, transfer.target_phase),
                      departure_date=date, characteristic_acceleration=transfer.characteristic_acceleration,
                      alpha_max=transfer.alpha_max, coasting=transfer.coasting)


EARTH_MARS_CIRCLES_RENDEZVOUS = circles_rendezvous()
"""``earth-mars-phased`` (Mars 60 deg ahead) as a rendezvous of bodies on the two circles: it must give the
planar phased solver's t_f."""

RENDEZVOUS: dict[str, Rendezvous] = {r.name: r for r in (EARTH_MARS_RENDEZVOUS, EARTH_VENUS_RENDEZVOUS,
                                                          EARTH_MARS_CIRCLES_RENDEZVOUS)}
"""The named rendezvous, by name."""
