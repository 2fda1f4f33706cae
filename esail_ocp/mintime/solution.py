"""The last stage of the pipeline: from an Ipopt solve of the E-sail phases to a :class:`MinTimeResult`.

Unpacks the phase solutions by name, reads the thrust/coast arcs
(:mod:`esail_ocp.mintime.structure`), the costates, switching function and
Hamiltonian (:mod:`esail_ocp.mintime.pmp`), converts to SI, and runs the
verification by re-integration (:mod:`esail_ocp.mintime.verify`).

References
----------
Quarta & Mengali, Eqs. (1)-(5).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np

from esail_ocp.constants import SUN_AU
from esail_ocp.dynamics.model import esail_ode
from esail_ocp.mintime.attempt import Attempt, node_data
from esail_ocp.mintime.guess import eq5_thrust_time
from esail_ocp.mintime.interpolant import ControlInterpolant
from esail_ocp.mintime.pmp import hamiltonian, switching_function
from esail_ocp.mintime.problem import Collocation, Transfer
from esail_ocp.mintime.result import MinTimeResult, Stage
from esail_ocp.mintime.structure import arcs_of, switch_times_of
from esail_ocp.mintime.verify import Verification, verify_controls

__all__ = ["assemble"]


def assemble(problem: Transfer, options: Collocation, att: Attempt, stages: Sequence[Stage], tic: float,
             converged: bool, message: str) -> MinTimeResult:
    """Build the :class:`MinTimeResult` of an attempt, with verification, costates and structure.

    ``converged`` says whether the attempt may be presented as an optimum; if not, it is
    reported with ``success=False`` and not re-integrated.  ``tic`` is the
    :func:`time.perf_counter` at the start of the solve.
    """
    sol = att.solution
    t5 = eq5_thrust_time(problem)
    success = bool(converged and sol.success)
    iterations = sum(s.iterations for s in stages)
    if not sol.phases:
        return _no_solution(problem, options, sol.status, message, t5, iterations, tic, stages)
    a_c = problem.characteristic_acceleration / SUN_AU.acceleration
    t, x, u, lam, _ = node_data(att)
    pitch, throttle = problem.thrust.pitch_throttle(u)
    arcs = arcs_of(att, options.heuristics)
    flight_time = float(t[-1])
    s_fun, _ = switching_function(x, lam, a_c, problem.alpha_max, thrust=problem.thrust)
    ham = hamiltonian(x, lam, u, a_c, esail_ode())
    control_at = ControlInterpolant.from_attempt(att)
    nan = float("nan")
    if not success:  # an unconverged iterate is no optimum to verify
        ver = Verification(nan, nan, nan, None, False, "not verified: Ipopt did not converge")
    else:
        try:
            ver = verify_controls(problem, t, u, arcs, flight_time, options.verify_tolerance, control_at,
                                  control_at.breaks)
        except Exception as exc:  # a propagator failure must not hide the NLP outcome
            ver = Verification(nan, nan, nan, None, False, f"re-integration failed: {exc}")
    if success and not ver.ok:
        message = f"{message}; verification FAILED" if message else "verification FAILED"
    return MinTimeResult(
        success=success, status=sol.status, message=message, problem=problem, options=options,
        flight_time=flight_time, t=t, states=SUN_AU.state_to_si(x), controls=u, pitch_angle=pitch,
        throttle=throttle, costates_canonical=lam, switching_function_canonical=s_fun, hamiltonian=ham,
        arcs=arcs, thrust_time=float(sum(a.duration for a in arcs if a.kind == "thrust")), thrust_time_eq5=t5,
        switch_times=switch_times_of(arcs), coast_arcs=sum(a.kind == "coast" for a in arcs),
        revolutions=float((x[-1, 1] - x[0, 1]) / (2.0 * math.pi)), verification=ver, iterations=iterations,
        wall_time=time.perf_counter() - tic, max_mesh_error=att.max_error, stages=tuple(stages),
        control_interpolant=control_at,
    )


def _no_solution(problem: Transfer, options: Collocation, status: str, message: str, t5: float, iterations: int,
                 tic: float, stages: Sequence[Stage]) -> MinTimeResult:
    """The result of a solve that returned no iterate at all (NaN and empty arrays)."""
    nan = float("nan")
    empty = np.zeros((0,))
    ver = Verification(nan, nan, nan, None, False, "no solution to verify")
    return MinTimeResult(
        False, status, message, problem, options, nan, empty, np.zeros((0, 4)), np.zeros((0, 2)), empty,
        empty, np.zeros((0, 4)), empty, empty, (), nan, t5, (), 0, nan, ver,
        iterations, time.perf_counter() - tic, nan, tuple(stages),
    )
