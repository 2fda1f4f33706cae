"""Minimum-time circle-to-circle rendezvous: the problem, the Ipopt pipeline, the result.

The entry point is :func:`solve_min_time`; the problem is a :class:`Transfer`,
the numerics a :class:`Collocation`, the answer a :class:`MinTimeResult`.
"""

from esail_ocp.mintime.guess import InitialGuess, analytic_guess, linear_guess
from esail_ocp.mintime.problem import Collocation, Heuristics, Transfer
from esail_ocp.mintime.result import MinTimeResult, Stage
from esail_ocp.mintime.solver import solve_min_time

__all__ = ["Collocation", "Heuristics", "InitialGuess", "MinTimeResult", "Stage", "Transfer", "analytic_guess",
           "linear_guess", "solve_min_time"]
