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

from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from esail_ocp.collocation.nlp import Solution
from esail_ocp.dynamics.thrust import ThrustModel
from esail_ocp.mintime.problem import Heuristics

__all__ = ["node_costates", "switching_function", "hamiltonian", "sign_violations", "SingularCheck",
           "singular_checks"]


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


@dataclass(frozen=True)
class SingularCheck:
    """The minimum principle on one singular arc: S vanishes along it, H = -1, the throttle interior.

    Attributes
    ----------
    start, end : float
        The arc [s].
    switching : float
        ``max |S| / max|S|`` over the arc's inner nodes (the scale: the whole trajectory's switching function).
    hamiltonian : float
        ``max |H + 1|`` over the arc's nodes.
    throttle_min, throttle_max : float
        The throttle's range over the arc's nodes.
    ok : bool
        ``switching <= Heuristics.singular_switching`` and ``hamiltonian <= Heuristics.singular_hamiltonian``.
    """

    start: float
    end: float
    switching: float
    hamiltonian: float
    throttle_min: float
    throttle_max: float
    ok: bool

    def describe(self) -> str:
        """One line: the arc in days and the three figures."""
        return (f"singular arc {self.start / 86400.0:.3f}-{self.end / 86400.0:.3f} d: max|S|/max|S| "
                f"{self.switching:.1e}, max|H+1| {self.hamiltonian:.1e}, throttle [{self.throttle_min:.3f}, "
                f"{self.throttle_max:.3f}] {'ok' if self.ok else 'FAILS'}")


def singular_checks(arcs: Sequence, t: np.ndarray, switching: np.ndarray, hamiltonian_values: np.ndarray,
                    throttle: np.ndarray, heuristics: Heuristics | None = None) -> tuple[SingularCheck, ...]:
    """A :class:`SingularCheck` for each singular arc of ``arcs`` (kind ``"singular"``), from the node values.

    ``t`` [s], ``switching`` (canonical S), ``hamiltonian_values`` and ``throttle`` at the nodes.  The inner
    nodes are those strictly inside the arc: a junction node carries the neighbouring arc's control.
    """
    h = Heuristics() if heuristics is None else heuristics
    s, ham, eta = (np.asarray(v, dtype=float) for v in (switching, hamiltonian_values, throttle))
    scale = float(np.max(np.abs(s))) if s.size else 0.0
    out = []
    for arc in arcs:
        if arc.kind != "singular":
            continue
        inner = (t > arc.start) & (t < arc.end)
        if not inner.any() or not scale > 0.0:
            out.append(SingularCheck(arc.start, arc.end, float("nan"), float("nan"), float("nan"), float("nan"),
                                     False))
            continue
        s_rel = float(np.max(np.abs(s[inner])) / scale)
        h_err = float(np.max(np.abs(ham[inner] + 1.0)))
        ok = s_rel <= h.singular_switching and h_err <= h.singular_hamiltonian
        out.append(SingularCheck(arc.start, arc.end, s_rel, h_err, float(eta[inner].min()), float(eta[inner].max()),
                                 bool(ok)))
    return tuple(out)
