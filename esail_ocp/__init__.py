"""esail_ocp: trajectory design for a low-performance electric solar wind sail.

Implements and extends Quarta & Mengali, "Trajectory Approximation for
Low-Performance Electric Sail with Constant Thrust Angle": the CasADi model of
Eqs. (2)-(4), the analytic constant-pitch approximation of Eqs. (5)-(13), a
high-accuracy propagator, and an Ipopt minimum-time rendezvous solver.

The wings, lowest first (a wing imports only those before it):

- :mod:`esail_ocp.constants`, :mod:`esail_ocp.validation`: SI constants, the canonical-unit adapter, checks;
- :mod:`esail_ocp.dynamics`: the model, Eqs. (5)-(13), the propagator;
- :mod:`esail_ocp.collocation`: generic LGR collocation (no E-sail code);
- :mod:`esail_ocp.mintime`: the minimum-time problem, solver and result;
- :mod:`esail_ocp.studies`: parameter studies;
- :mod:`esail_ocp.paper`: the paper's reproduction;
- :mod:`esail_ocp.cli`: the ``esail-ocp`` command.

The named problems and studies (:mod:`esail_ocp.problems`) are found by name
through :mod:`esail_ocp.registry`.
"""

from esail_ocp.mintime import Collocation, InitialGuess, MinTimeResult, Transfer, solve_min_time
from esail_ocp.registry import get_problem, get_study
from esail_ocp.studies import Study, read_summary, run_study

__version__ = "0.1.0"

__all__ = ["Collocation", "InitialGuess", "MinTimeResult", "Study", "Transfer", "__version__", "get_problem",
           "get_study", "read_summary", "run_study", "solve_min_time"]
