"""Named problems of the E-sail study, as :class:`esail_ocp.mintime.problem.Transfer` instances."""

from .transfers import EARTH_MARS, EARTH_MARS_PHASED, EARTH_VENUS, PROBLEMS, get_problem

__all__ = ["EARTH_MARS", "EARTH_MARS_PHASED", "EARTH_VENUS", "PROBLEMS", "get_problem"]
