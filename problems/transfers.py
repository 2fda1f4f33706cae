"""The circle-to-circle transfers of Quarta & Mengali, findable by name.

References
----------
Quarta, A. A. and Mengali, G., "Trajectory Approximation for Low-Performance
Electric Sail with Constant Thrust Angle": Mars at 1.524 AU, Venus at
0.723 AU, a_c = 0.1 mm/s^2, alpha_max = 30 deg (Numerical Simulations).
"""

from __future__ import annotations

import math

from esail_ocp.constants import AU, MARS_RADIUS, MM_PER_S2, VENUS_RADIUS
from esail_ocp.mintime.problem import Transfer
from esail_ocp.validation import lookup

__all__ = ["EARTH_MARS", "EARTH_VENUS", "EARTH_MARS_PHASED", "PROBLEMS", "get_problem"]

PAPER_CHARACTERISTIC_ACCELERATION = 0.1 * MM_PER_S2
"""The paper's a_c [m/s^2]: its rendezvous, Figs. 1-3 and the flyby examples."""

EARTH_MARS = Transfer(name="earth-mars", initial_radius=AU, target_radius=MARS_RADIUS,
                      characteristic_acceleration=PAPER_CHARACTERISTIC_ACCELERATION)
"""The paper's minimum-time Earth-Mars rendezvous: 1782 days, 1617 days thrusting."""
EARTH_VENUS = Transfer(name="earth-venus", initial_radius=AU, target_radius=VENUS_RADIUS,
                       characteristic_acceleration=PAPER_CHARACTERISTIC_ACCELERATION)
"""Earth-Venus rendezvous with the paper's a_c (orbit lowering, alpha = -alpha_max; no value in the paper)."""
EARTH_MARS_PHASED = EARTH_MARS.with_overrides(name="earth-mars-phased", target_phase=math.radians(60.0))
"""Earth-Mars meeting Mars itself, Mars 60 deg ahead of the spacecraft at departure (illustrative)."""

PROBLEMS: dict[str, Transfer] = {p.name: p for p in (EARTH_MARS, EARTH_VENUS, EARTH_MARS_PHASED)}
"""All named transfers, by name."""


def get_problem(name: str) -> Transfer:
    """The named transfer (case-insensitive; ``_`` and ``-`` are interchangeable).

    Raises
    ------
    ValueError
        If no problem has that name; the message lists the known names.
    """
    return lookup(PROBLEMS, name, "problem")
