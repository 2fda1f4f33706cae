"""The minimum-time rendezvous of an E-sail with a body at a date (a planet from its ephemeris, or a body on a
Kepler orbit): the three-dimensional pipeline of :mod:`esail_ocp.spatial` between moving ends."""

from esail_ocp.rendezvous.problem import Rendezvous
from esail_ocp.rendezvous.result import RendezvousResult
from esail_ocp.rendezvous.solver import RendezvousSolver, phase_matched_guesses, solve_rendezvous
from esail_ocp.rendezvous.window import DepartureWindow, best_departure

__all__ = ["DepartureWindow", "Rendezvous", "RendezvousResult", "RendezvousSolver", "best_departure",
           "phase_matched_guesses", "solve_rendezvous"]
