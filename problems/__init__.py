"""Named problems of the E-sail study: the planar :class:`esail_ocp.mintime.problem.Transfer` instances and the
three-dimensional :class:`esail_ocp.spatial.problem.OrbitTransfer` instances (names ending in ``-orbit``)."""

from .orbit_transfers import EARTH_JUPITER_ORBIT, EARTH_MARS_ORBIT, EARTH_MERCURY_ORBIT, EARTH_VENUS_ORBIT
from .transfers import EARTH_MARS, EARTH_MARS_PHASED, EARTH_VENUS, PROBLEMS, get_problem

__all__ = ["EARTH_JUPITER_ORBIT", "EARTH_MARS", "EARTH_MARS_ORBIT", "EARTH_MARS_PHASED", "EARTH_MERCURY_ORBIT",
           "EARTH_VENUS", "EARTH_VENUS_ORBIT", "PROBLEMS", "get_problem"]
