"""The minimum principle on a collocation solution: costates, switching function, Hamiltonian, violations.

The costates are the LGR estimates from the NLP multipliers
(:class:`esail_ocp.collocation.nlp.PhaseSolution`); the switching function they
imply says where the necessary conditions want thrust (positive) and coasting
(negative), and the Hamiltonian is constant -1 along a minimum-time extremal.
Everything here is canonical (AU, mu_sun = 1).

References
----------
Quarta & Mengali, Eqs. (2)-(4); Pontryagin's minimum principle.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from esail_ocp.collocation.nlp import Solution
from esail_ocp.dynamics.thrust import ThrustModel
from esail_ocp.mintime.problem import Heuristics

__all__ = ["node_costates", "switching_function", "hamiltonian", "sign_violations"]


def node_costates(solution: Solution) -> np.ndarray:
    """Costates at every node of every phase, phases concatenated (canonical), shape (n, 4).

    A phase's end node takes the next phase's first costate, and the last one
    the final costate of the transversality condition, so the rows line up with
    the node times (a phase boundary appears twice).
    """
    phases = solution.phases
    lam = []
    for j, ph in enumerate(phases):
        end = phases[j + 1].costates[:1] if j + 1 < len(phases) else solution.final_costate[None, :]
        lam.append(np.vstack([ph.costates, end]))
    return np.vstack(lam)


def switching_function(states_canonical: np.ndarray, costates: np.ndarray, a_c: float,
                       alpha_max: float, thrust: ThrustModel | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Switching function and the pitch angle the costates ask for.

    With ``H = lambda . f`` minimised by the control, the control enters
    ``H`` as ``a_c (lambda_rdot u_r / r + lambda_h u_theta)`` (Eqs. 3-4).  Over
    the admissible sector the best full-throttle direction is the pitch angle
    nearest to the direction of ``-(lambda_rdot / r, lambda_h)`` within
    ``[-alpha_max, alpha_max]``, and thrusting pays iff

        S = -a_c (lambda_rdot cos(alpha*) / r + lambda_h sin(alpha*)) > 0.

    Parameters
    ----------
    states_canonical : (n, 4) ndarray
    costates : (n, 4) ndarray
        Costates in canonical units.
    a_c : float
        Characteristic acceleration, canonical.
    alpha_max : float
        [rad].
    thrust : ThrustModel, optional
        The thrust law (``Transfer.thrust``); Eq. (1) with ``alpha_max`` by default.  Under
        ``huo2018`` the maximum of ``q . u`` over the disk of centre (3/4, 0), radius 1/4 is
        ``3 q_r / 4 + |q| / 4``, at sail pitch ``atan2(q_t, q_r) / 2``
        (:meth:`esail_ocp.dynamics.thrust.ThrustModel.switching`).

    Returns
    -------
    S : (n,) ndarray
        Switching function (canonical): thrust where S > 0, coast where S < 0.
    alpha_star : (n,) ndarray
        Sail pitch angle [rad] that minimises H on a thrust arc.

    References
    ----------
    Quarta & Mengali, Eqs. (3)-(4); Pontryagin's minimum principle.
    """
    x = np.asarray(states_canonical, dtype=float)
    lam = np.asarray(costates, dtype=float)
    q_r, q_t = -lam[:, 2] / x[:, 0], -lam[:, 3]
    if thrust is not None:
        s, alpha_star = thrust.switching(q_r, q_t)
        return a_c * s, alpha_star
    alpha_star = np.clip(np.arctan2(q_t, q_r), -alpha_max, alpha_max)
    s = a_c * (q_r * np.cos(alpha_star) + q_t * np.sin(alpha_star))
    return s, alpha_star


def hamiltonian(states_canonical: np.ndarray, costates: np.ndarray, controls: np.ndarray, a_c: float,
                ode: ca.Function) -> np.ndarray:
    """``H = lambda . f(x, u)`` at the nodes (canonical).

    ``ode`` is the model ``(x, u, a_c) -> x_dot`` (:func:`esail_ocp.dynamics.model.esail_ode`).  H is -1 along
    a minimum-time extremal written in Mayer form (``J = t_f``, free final time).
    """
    f = ode.map(len(states_canonical))
    xdot = np.asarray(f(np.asarray(states_canonical).T, np.asarray(controls).T, a_c)).T
    return np.sum(np.asarray(costates) * xdot, axis=1)


def sign_violations(switching: np.ndarray, throttle: np.ndarray, heuristics: Heuristics | None = None) -> int:
    """Nodes where the sign of the switching function contradicts the throttle.

    Nodes with ``|S| <= heuristics.switching_clear * max|S|`` sit at a switch
    and are not counted; a node thrusts when its throttle exceeds
    ``heuristics.throttle_on``.  Zero on a bang-coast extremal of the minimum
    principle (thrust iff S > 0).
    """
    h = Heuristics() if heuristics is None else heuristics
    s = np.asarray(switching, dtype=float)
    clear = np.abs(s) > h.switching_clear * np.max(np.abs(s))
    return int(np.sum((s[clear] > 0) != (np.asarray(throttle)[clear] > h.throttle_on)))
