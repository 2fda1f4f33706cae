"""The minimum principle on a three-dimensional solution: primer vector, switching function, Hamiltonian.

With the LGR costates ``lambda`` (:func:`esail_ocp.mintime.pmp.node_costates`) and the control matrix
``B = d f / d u`` of the model (linear in u), the primer vector is ``q = -B^T lambda`` in the
radial-transverse-normal frame.  The Hamiltonian ``H = lambda . f`` is smallest for the full-throttle control
``u*`` that maximises ``q . u`` (:meth:`~esail_ocp.spatial.controls.SpatialLaw.best`; under Eq. (1) the
direction at pitch ``min(angle(q, i_r), alpha_max)`` in the clock direction of ``q``'s perpendicular part),
flown where the switching function ``S = q . u*`` is positive, with zero throttle where it is negative.
On a minimum-time extremal ``H = -1``.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from esail_ocp.collocation.nlp import Solution
from esail_ocp.mintime.pmp import node_costates
from esail_ocp.spatial.controls import COORDINATES, SPATIAL_LAWS, SpatialControlSet
from esail_ocp.spatial.problem import OrbitTransfer

__all__ = ["SpatialPMP", "primer_check"]


@dataclass(frozen=True)
class SpatialPMP:
    """The minimum-principle figures of a solution.

    Attributes
    ----------
    switching : ndarray (n,)
        S at every node (canonical); positive asks for thrust.
    hamiltonian : ndarray (n,)
        H at every node (NaN at a phase's end node, where the control is not defined).
    hamiltonian_error : float
        ``max |H - H*|``, H* = ``hamiltonian_value``.
    sign_mismatches : int
        Nodes where the throttle and the sign of S disagree by more than ``switching_clear`` of ``max|S|``.
    direction_error : float
        Largest angle [rad] between the thrust direction and the one the primer asks for, on full-throttle nodes.
    worst_sign : float
        The largest wrong-sign ``|S| / max|S|`` of a mismatched node (0 without one).
    singular_switching, singular_hamiltonian : float
        On the inner nodes of the singular arcs (0 without one): the largest ``|S| / max|S|`` (S vanishes on a
        singular arc) and the largest ``|H - H*|``.
    hamiltonian_value : float
        H*, the value H holds on an optimal solution: -1 for a fixed target; ``-1 - nu_f . dg/dt_f`` for a moving
        one (:meth:`esail_ocp.spatial.solver.Ends.hamiltonian`).
    """

    switching: np.ndarray
    hamiltonian: np.ndarray
    hamiltonian_error: float
    sign_mismatches: int
    direction_error: float
    worst_sign: float = 0.0
    singular_switching: float = 0.0
    singular_hamiltonian: float = 0.0
    hamiltonian_value: float = -1.0


def primer_check(solution: Solution, sets: list[SpatialControlSet], problem: OrbitTransfer, coordinates: str,
                 switching_clear: float, hamiltonian: float = -1.0) -> SpatialPMP:
    """The :class:`SpatialPMP` of ``solution`` (canonical, its phases flown by ``sets``); ``hamiltonian`` is the
    value H must hold (-1 for a fixed target; a moving target's transversality shifts it:
    :meth:`esail_ocp.spatial.solver.Ends.hamiltonian`)."""
    lam = node_costates(solution)
    x, u, a_c = ca.SX.sym("x", 6), ca.SX.sym("u", 3), ca.SX.sym("a_c")
    f = COORDINATES[coordinates]()(x, u, a_c)
    control_matrix = ca.Function("B", [x, a_c], [ca.jacobian(f, u)])
    rhs = ca.Function("f", [x, u, a_c], [f])
    a_c_value = SpatialControlSet.parameters(problem)[0]
    law = SPATIAL_LAWS[problem.thrust_model]
    states = np.vstack([ph.states for ph in solution.phases])
    controls = np.vstack([np.vstack([(cs.model_controls(ph.controls) if cs.n_controls
                                      else np.zeros((ph.controls.shape[0], 3))),
                                     np.full((1, 3), np.nan)]) for ph, cs in zip(solution.phases, sets)])
    n = states.shape[0]
    b = np.asarray(control_matrix.map(n)(states.T, a_c_value)).reshape(6, n, 3).transpose(1, 0, 2)
    q = -np.einsum("nij,ni->nj", b, lam)
    s = law.switching(q, problem)
    t_f = sum(ph.duration for ph in solution.phases)
    # a phase the solve shrank to nothing moves nothing: its controls and costates are undetermined
    vanished = np.concatenate([np.full(ph.mesh.n_nodes, ph.duration <= 1e-6 * t_f) for ph in solution.phases])
    defined = ~np.isnan(controls[:, 0]) & ~vanished
    filled = np.where(defined[:, None], controls, 0.0)
    fx = np.asarray(rhs.map(n)(states.T, filled.T, a_c_value)).T
    h = np.where(defined, np.sum(lam * fx, axis=1), np.nan)
    throttle = law.throttle(filled)
    singular = np.concatenate([np.r_[False, np.full(ph.mesh.n_nodes - 2, cs.arc_kind == "singular"), False]
                               for ph, cs in zip(solution.phases, sets)])
    scale = max(float(np.max(np.abs(s))), 1e-300)
    thrusting = defined & (throttle > 0.5) & ~singular
    coasting = defined & (throttle < 0.5) & ~singular
    clear = switching_clear * scale
    wrong = (thrusting & (s < -clear)) | (coasting & (s > clear))
    mismatches = int(np.sum(wrong))
    worst = float(np.max(np.abs(s[wrong])) / scale) if mismatches else 0.0
    wanted = law.best(q, problem)  # the full-throttle control the primer asks for
    full = thrusting & (throttle > 1.0 - 1e-6)
    cosines = np.sum(wanted[full] * filled[full], axis=1) / (
        np.linalg.norm(wanted[full], axis=1) * np.linalg.norm(filled[full], axis=1))
    direction = float(np.max(np.arccos(np.clip(cosines, -1.0, 1.0)))) if np.any(full) else 0.0
    inner = singular & defined
    return SpatialPMP(s, h, float(np.nanmax(np.abs(h - hamiltonian))) if np.any(defined) else float("nan"),
                      mismatches, direction, worst, float(np.max(np.abs(s[inner])) / scale) if np.any(inner) else 0.0,
                      float(np.max(np.abs(h[inner] - hamiltonian))) if np.any(inner) else 0.0, float(hamiltonian))
