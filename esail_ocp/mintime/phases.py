"""The E-sail phases of the minimum-time NLP: control parametrisations, dynamics, constraints.

Four phase kinds share the model of :mod:`esail_ocp.dynamics.model`:

* ``free``: decision control ``v = u = (u_r, u_theta)`` in the convex sector
  ``u_r >= 0``, ``|u| <= 1``, ``|u_theta| <= u_r tan(alpha_max)`` (Eq. 1 with a
  throttle); the default of the single-phase solve;
* ``free-pitch``: ``v = (alpha, throttle)``, ``u = throttle (cos alpha, sin alpha)``;
  measured to stall in spurious local optima (benchmarks/bench_mintime.py);
* ``thrust``: ``v = (alpha,)`` at full throttle, a thrust arc of the multi-phase solve;
* ``coast``: no control, ``u = 0``.

All quantities are canonical (AU, mu_sun = 1).

References
----------
Quarta & Mengali, Eqs. (1)-(4).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import casadi as ca
import numpy as np

from esail_ocp.collocation.nlp import Phase, PhaseGuess
from esail_ocp.collocation.transcription import Mesh
from esail_ocp.constants import SUN_AU
from esail_ocp.dynamics.model import N_CONTROLS, N_STATES, controls_to_pitch, esail_ode
from esail_ocp.mintime.problem import Transfer

__all__ = ["FREE", "FREE_PITCH", "THRUST", "COAST", "model_controls", "phase_ode", "make_phase",
           "final_constraint", "to_phase_guess", "vectorised_rhs", "STATE_SCALE"]

FREE, FREE_PITCH, THRUST, COAST = "free", "free-pitch", "thrust", "coast"
STATE_SCALE = np.array(SUN_AU.state_scale())
"""SI value of one canonical unit of each state (r, theta, r_dot, h)."""

def model_controls(kind: str, v):
    """Model control ``u = throttle (cos alpha, sin alpha)`` from a phase's decision controls ``v``.

    Works on a CasADi column ``v`` or on an ``(m, nv)`` numpy array.
    """
    if isinstance(v, np.ndarray):
        if kind in (FREE, COAST):
            return v if kind == FREE else np.zeros((v.shape[0], N_CONTROLS))
        alpha = v[:, 0]
        eta = v[:, 1] if kind == FREE_PITCH else np.ones_like(alpha)
        return np.column_stack([eta * np.cos(alpha), eta * np.sin(alpha)])
    if kind == FREE:
        return v
    if kind == COAST:
        return ca.DM.zeros(N_CONTROLS)
    eta = v[1] if kind == FREE_PITCH else 1.0
    return ca.vertcat(eta * ca.cos(v[0]), eta * ca.sin(v[0]))


def phase_ode(kind: str) -> ca.Function:
    """``(x, v, a_c) -> x_dot`` for the decision controls ``v`` of a phase kind.

    ``free``: v = (u_r, u_theta) in the convex sector; ``free-pitch``: v = (alpha,
    throttle); ``thrust``: v = (alpha,) at full throttle; ``coast``: no control.
    """
    x = ca.SX.sym("x", N_STATES)
    a_c = ca.SX.sym("a_c")
    v = ca.SX.sym("v", {COAST: 0, THRUST: 1}.get(kind, 2))
    return ca.Function(f"esail_{kind.replace('-', '_')}", [x, v, a_c], [esail_ode()(x, model_controls(kind, v), a_c)])


def _sector_path(alpha_max: float) -> ca.Function:
    """(|u|^2, u_theta - u_r tan(alpha_max), -u_theta - u_r tan(alpha_max)): the convex sector."""
    x = ca.SX.sym("x", N_STATES)
    v = ca.SX.sym("v", N_CONTROLS)
    a_c = ca.SX.sym("a_c")
    tan_a = math.tan(alpha_max)
    g = ca.vertcat(v[0] ** 2 + v[1] ** 2, v[1] - tan_a * v[0], -v[1] - tan_a * v[0])
    return ca.Function("sector", [x, v, a_c], [g])


def make_phase(problem: Transfer, mesh: Mesh, kind: str, bounds: tuple[float, float]) -> Phase:
    a = problem.alpha_max
    eta_lower = 0.0 if problem.coasting else 1.0
    if kind == COAST:
        return Phase(phase_ode(COAST), mesh, duration_lower=bounds[0], duration_upper=bounds[1])
    if kind == THRUST:
        return Phase(phase_ode(THRUST), mesh, (-a,), (a,), duration_lower=bounds[0], duration_upper=bounds[1])
    if kind == FREE_PITCH:
        return Phase(phase_ode(FREE_PITCH), mesh, (-a, eta_lower), (a, 1.0),
                     duration_lower=bounds[0], duration_upper=bounds[1])
    s = math.sin(a)
    return Phase(
        phase_ode(FREE), mesh, (0.0, -s), (1.0, s), _sector_path(a),
        (eta_lower**2 if not problem.coasting else -np.inf, -np.inf, -np.inf), (1.0, 0.0, 0.0),
        duration_lower=bounds[0], duration_upper=bounds[1],
    )


def final_constraint(problem: Transfer, phase_turns: int | None) -> tuple[ca.Function, int]:
    xf = ca.SX.sym("xf", N_STATES)
    tf = ca.SX.sym("tf")
    rf = problem.target_radius / SUN_AU.length
    g = [xf[0] - rf, xf[2], xf[3] - math.sqrt(rf)]
    if problem.phased:
        # theta_f = target body's polar angle + 2 pi k, with k fixed by the guess
        g.append(xf[1] - rf**-1.5 * tf - problem.target_phase - 2.0 * math.pi * phase_turns)
    return ca.Function("final", [xf, tf], [ca.vertcat(*g)]), len(g)


def to_phase_guess(guess, start: float, duration: float, mesh: Mesh, kind: str) -> PhaseGuess:
    """Sample a guess (SI) on a phase's nodes and convert to canonical decision variables."""
    t_nodes = start + duration * mesh.nodes()
    t_g = np.asarray(guess.t, dtype=float)
    x = np.column_stack([np.interp(t_nodes, t_g, np.asarray(guess.states)[:, j]) for j in range(N_STATES)])
    u = np.column_stack([np.interp(t_nodes[:-1], t_g, np.asarray(guess.controls)[:, j]) for j in range(2)])
    return PhaseGuess(x / STATE_SCALE, _decision_controls(kind, u), duration / SUN_AU.time)


def _decision_controls(kind: str, u: np.ndarray) -> np.ndarray:
    """Inverse of :func:`model_controls` for a guess (pitch of a zero thrust taken as the throttle-weighted default)."""
    if kind == FREE:
        return u
    if kind == COAST:
        return np.zeros((u.shape[0], 0))
    alpha, eta = controls_to_pitch(u)
    alpha = np.where(np.isfinite(alpha), alpha, 0.0)
    return alpha[:, None] if kind == THRUST else np.column_stack([alpha, eta])


def vectorised_rhs(kind: str, a_c: float) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    ode = phase_ode(kind)

    def rhs(x: np.ndarray, v: np.ndarray) -> np.ndarray:
        f = ode.map(x.shape[0])
        return np.asarray(f(x.T, v.T if v.shape[1] else ca.DM.zeros(0, x.shape[0]), a_c)).T

    return rhs
