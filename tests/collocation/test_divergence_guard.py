"""The dual-infeasibility limit of a solve: it stops the solve it is given to, and only that one."""

import casadi as ca
import numpy as np

from esail_ocp.collocation.nlp import DIVERGED, MultiPhaseCollocation, Phase, PhaseGuess, SolverCache
from esail_ocp.collocation.transcription import Mesh
from tests.collocation.test_bryson_ho import MASS_FLOW, T_FINAL, THRUST, _ode, _unit_disc


def _bryson_ho(cache: SolverCache):
    xf, tf = ca.SX.sym("xf", 4), ca.SX.sym("tf")
    final = ca.Function("final", [xf, tf], [ca.vertcat(xf[1], xf[2] - 1 / ca.sqrt(xf[0]))])
    objective = ca.Function("J", [xf, tf], [-xf[0]])
    mesh = Mesh.uniform(10, 4)
    phase = Phase(_ode(), mesh, (-1.0, -1.0), (1.0, 1.0), _unit_disc(), (-np.inf,), (1.0,),
                  duration_lower=T_FINAL, duration_upper=T_FINAL)
    ocp = MultiPhaseCollocation([phase], [THRUST, MASS_FLOW], [1.0, 0.0, 1.0, 1.0], [0.5, -2, 0.1, 0.1],
                                [3, 2, 2, 1.5], final, [0, 0], [0, 0], objective, {"tol": 1e-10}, cache=cache)
    tau = mesh.nodes()
    states = np.column_stack([1 + 0.5 * tau, 0 * tau, 1 / np.sqrt(1 + 0.5 * tau), 1 - MASS_FLOW * T_FINAL * tau])
    return ocp, [PhaseGuess(states, np.tile([0.0, 1.0], (mesh.n_nodes - 1, 1)), T_FINAL)]


def test_a_solve_past_its_dual_infeasibility_limit_stops_and_says_so():
    cache = SolverCache(2)
    ocp, guess = _bryson_ho(cache)
    free = ocp.solve(guess)
    assert free.success and free.iterations > 3
    stopped = ocp.solve(guess, dual_infeasibility_limit=1e-30)  # any iterate's inf_du passes it
    assert not stopped.success and stopped.status == DIVERGED and stopped.iterations <= 1
    # the limit belongs to that call only: the same cached NLP then solves as before, bit for bit
    again = ocp.solve(guess)
    assert cache.misses == 1 and again.success and again.iterations == free.iterations
    assert np.array_equal(again.phases[0].states, free.phases[0].states)


def test_a_limit_never_reached_changes_nothing():
    ocp, guess = _bryson_ho(SolverCache(2))
    free = ocp.solve(guess)
    limited = ocp.solve(guess, dual_infeasibility_limit=1e6)
    assert limited.success and limited.status == free.status and limited.iterations == free.iterations
    assert np.array_equal(limited.phases[0].states, free.phases[0].states)
    assert limited.objective == free.objective
