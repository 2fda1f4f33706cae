"""The node-by-node Jacobian and Hessian (esail_ocp.collocation.derivatives) against CasADi's own.

Each NLP is built twice, once with the assembled derivatives and once with CasADi differentiating the whole
MX graph, and Ipopt's oracle functions of both are evaluated at random points: every entry, structural zeros
included, must agree to rounding.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

import esail_ocp.collocation.nlp as nlp
from esail_ocp.collocation.cache import SolverCache
from esail_ocp.collocation.transcription import Mesh
from esail_ocp.constants import MM_PER_S2
from esail_ocp.mintime import attempt
from esail_ocp.problems import EARTH_MARS, get_problem
from tests.collocation.test_bryson_ho import MASS_FLOW, T_FINAL, THRUST, _ode, _unit_disc


def _esail(problem, kinds, meshes, durations):
    sets = [problem.thrust.control_set(k) for k in kinds]
    params = sets[0].parameters(problem)
    bounds = [(0.5 * d, 2.0 * d) for d in durations]
    n_final = 4 if problem.phased else 3
    tf = ca.SX.sym("tf")
    objective = ca.Function("J", [ca.SX.sym("xf", 4), tf], [tf])
    return dict(phases=[c.phase(problem, m, b) for c, m, b in zip(sets, meshes, bounds)], parameters=params,
                initial_state=[1.0, 0.0, 0.0, 1.0], state_lower=attempt._STATE_LOWER,
                state_upper=attempt._STATE_UPPER, final=attempt._final_constraint(problem.phased),
                final_lower=np.zeros(n_final), final_upper=np.zeros(n_final), objective=objective,
                final_parameters=attempt._final_parameters(problem, 1 if problem.phased else None))


def _bryson_ho():
    from esail_ocp.collocation.nlp import Phase

    xf, tf = ca.SX.sym("xf", 4), ca.SX.sym("tf")
    final = ca.Function("final", [xf, tf], [ca.vertcat(xf[1], xf[2] - 1 / ca.sqrt(xf[0]))])
    objective = ca.Function("J", [xf, tf], [-xf[0] + tf**2 * xf[3]])  # a cross term in (x_f, t_f) on purpose
    phase = Phase(_ode(), Mesh.uniform(5, 3), (-1.0, -1.0), (1.0, 1.0), _unit_disc(), (-np.inf,), (1.0,),
                  duration_lower=T_FINAL, duration_upper=T_FINAL)
    return dict(phases=[phase, phase], parameters=[THRUST, MASS_FLOW], initial_state=[1.0, 0.0, 1.0, 1.0],
                state_lower=[0.5, -2, 0.1, 0.1], state_upper=[3, 2, 2, 1.5], final=final, final_lower=[0, 0],
                final_upper=[0, 0], objective=objective)


CASES = {
    "single phase, sector": lambda: _esail(EARTH_MARS, ("sector",), (Mesh((0, 0.3, 1), (3, 5)),), (3.0,)),
    "thrust-coast-thrust, phased": lambda: _esail(
        get_problem("earth-mars-phased"), ("thrust", "coast", "thrust"),
        (Mesh.uniform(3, 4), Mesh.uniform(2, 3), Mesh((0, 0.5, 1), (4, 6))), (2.0, 0.5, 1.5)),
    "huo2018 sector": lambda: _esail(EARTH_MARS.with_overrides(thrust_model="huo2018"), ("sector",),
                                     (Mesh.uniform(4, 4),), (3.0,)),
    "pitch and throttle, no coasting": lambda: _esail(
        EARTH_MARS.with_overrides(coasting=False, alpha_max=math.radians(20),
                                  characteristic_acceleration=0.3 * MM_PER_S2),
        ("pitch",), (Mesh.uniform(3, 5),), (2.0,)),
    "Bryson-Ho, two phases, objective on x_f and t_f": _bryson_ho,
    "thrust, smoothed singular sector, coast": lambda: _smoothed(_esail(
        EARTH_MARS, ("thrust", "sector", "coast"), (Mesh.uniform(2, 3), Mesh((0, 0.4, 1), (3, 4)),
                                                    Mesh.uniform(2, 3)), (1.0, 2.0, 0.5)), 1, 0.37),
}


def _smoothed(kwargs, phase, weight):
    """The case with ``control_smoothing = weight`` on one phase (the regularisation of a singular arc)."""
    from dataclasses import replace

    kwargs["phases"][phase] = replace(kwargs["phases"][phase], control_smoothing=weight)
    return kwargs


def _oracles(kwargs, assembled: bool, monkeypatch):
    monkeypatch.setattr(nlp, "_ASSEMBLED", assembled)
    ocp = nlp.MultiPhaseCollocation(**kwargs, cache=SolverCache(0))
    solver = ocp._built.solver
    return ocp, solver.get_function("nlp_jac_g"), solver.get_function("nlp_hess_l")


@pytest.mark.parametrize("name", list(CASES))
def test_assembled_derivatives_equal_casadis(name, monkeypatch):
    kwargs = CASES[name]()
    ocp, jac_mine, hess_mine = _oracles(kwargs, True, monkeypatch)
    _, jac_ref, hess_ref = _oracles(kwargs, False, monkeypatch)
    rng = np.random.default_rng(0)
    p = ocp._p
    for _ in range(3):
        w = ocp._lbw + (np.minimum(ocp._ubw, 5.0) - ocp._lbw) * rng.random(ocp.n_variables)
        w = np.where(np.isfinite(w), w, 1.0)
        lam_f, lam_g = rng.normal(), rng.normal(size=ocp.n_constraints)
        g_mine, j_mine = jac_mine(w, p)
        g_ref, j_ref = jac_ref(w, p)
        np.testing.assert_allclose(np.asarray(g_mine), np.asarray(g_ref), rtol=1e-12, atol=1e-12)
        j_mine, j_ref = np.asarray(ca.densify(j_mine)), np.asarray(ca.densify(j_ref))
        np.testing.assert_allclose(j_mine, j_ref, rtol=1e-11, atol=1e-11 * np.abs(j_ref).max())
        h_mine = np.asarray(ca.densify(hess_mine(w, p, lam_f, lam_g)))
        h_ref = np.asarray(ca.densify(hess_ref(w, p, lam_f, lam_g)))
        assert np.all(np.tril(h_mine, -1) == 0.0)  # upper triangle only, as Ipopt reads it
        np.testing.assert_allclose(h_mine, h_ref, rtol=1e-11, atol=1e-11 * np.abs(h_ref).max())


def test_assembled_and_casadi_derivatives_give_the_same_optimum(monkeypatch):
    from esail_ocp.mintime.solver import solve_min_time

    monkeypatch.setattr(nlp, "SOLVER_CACHE", SolverCache(0))
    results = {}
    for assembled in (True, False):
        monkeypatch.setattr(nlp, "_ASSEMBLED", assembled)
        results[assembled] = solve_min_time(EARTH_MARS)
    assert results[True].success and results[False].success
    assert abs(results[True].flight_time - results[False].flight_time) < 1e-6 * 86400.0
    assert [s.iterations for s in results[True].stages] == [s.iterations for s in results[False].stages]
