"""The Huo-Mengali-Quarta (2018) thrust law and its control sets.

``a = tau (1/2) [r_hat + (r_hat . n) n]`` with ``n`` the normal of the sail nominal plane at sail pitch
``alpha_n`` from the Sun-spacecraft line and ``tau`` in [0, 1] the switching parameter (tether voltage), so
``u_r = tau (1 + cos^2 alpha_n)/2``, ``u_theta = tau sin(alpha_n) cos(alpha_n)/2``.  At ``tau = 1`` the tip of
``u`` runs over the circle of centre (3/4, 0), radius 1/4, so the reachable set is the convex hull of the origin
and that disk; the cone angle peaks at asin(1/3) = 19.47 deg for ``tan(alpha_n) = sqrt(2)``.  A constant sail
pitch flies like the Eq. (1) sail ``a_c_eff = a_c sqrt(1 + 3 cos^2 alpha_n) / 2``,
``tan(alpha_eff) = sin(alpha_n) cos(alpha_n) / (1 + cos^2 alpha_n)``: an Eq. (5) rate largest at 45 deg
(Earth-Mars, 0.1 mm/s^2: 3233.6 days, twice the 1616.8 days of Eq. (1) at 30 deg).

Three forms of the free-throttle set were measured on Earth-Mars
(``benchmarks/bench_huo_forms.py``; the README of ``results/huo2018`` has the table):

* ``"huo-hull"``: ``v = (u_r, u_theta, tau)``, ``u = v[:2]`` in the convex
  hull of the origin and the disk of centre (3/4, 0), radius 1/4, written as the
  second-order cone ``|u - tau (3/4, 0)| <= tau / 4`` (squared:
  ``|u|^2 - (3/2) tau u_r + tau^2 / 2 <= 0``), ``0 <= tau <= 1``, plus the
  (redundant) linear cone ``|u_theta| <= u_r tan(19.47 deg)``.  Convex, but the
  cone's apex, where the coast arcs sit, is a degenerate point of the squared
  constraint;
* ``"huo-cone"``: the same variables with the smoothed cone
  ``sqrt(|u - tau c|^2 + eps^2) - eps <= tau / 4`` (smooth and exact at the apex, a disk shrunk by ~eps);
* ``"huo-pitch"``: ``v = (alpha_n, tau)``, ``u = tau (1 + cos^2 alpha_n, sin alpha_n cos alpha_n) / 2``:
  the physical controls, smooth but nonconvex;
* ``"huo-thrust"``: ``v = (alpha_n,)`` at ``tau = 1``, the thrust arcs of the multi-phase re-solve.

The free role (``"sector"``, the default ``Collocation.control_form``) and the pitch role are flown by
``"huo-pitch"``, the thrust role by ``"huo-thrust"``; ``"huo-hull"`` and ``"huo-cone"`` are chosen by name.

Why ``"huo-pitch"``: all three forms converge to the same optimum from every guess tried
(Earth-Mars and Earth-Venus, the analytic spiral stretched 0.9-2 x T5: 0 failures in 36 runs), but
``huo-pitch`` needs about half the Ipopt iterations (pipeline mean 46 / 49 against 107 / 86 for
``huo-hull`` and 98 / 101 for ``huo-cone``), and its first mesh is unbiased (``huo-cone``'s is 0.18 d
short on Earth-Mars, its disk being shrunk by eps).  The degenerate apex of ``huo-hull`` does not
break Ipopt but slows it.  Unlike Eq. (1), where the (alpha, throttle) form stalls in spurious local
optima, the Huo thrust is a smooth function of the sail pitch over its whole range, with no bound on
the pitch active on the optimum.

References
----------
Huo, M., Mengali, G. and Quarta, A. A., "Electric Sail Thrust Model from a
Geometrical Perspective", J. Guidance, Control, and Dynamics 41(3), 2018,
doi:10.2514/1.G003169; Quarta & Mengali, Eqs. (2)-(4).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from esail_ocp.collocation.nlp import Phase
from esail_ocp.collocation.transcription import Mesh
from esail_ocp.dynamics.model import N_STATES
from esail_ocp.mintime.controls.base import Coast, ControlSet, Role, ThrustLaw

if TYPE_CHECKING:
    from esail_ocp.mintime.problem import Transfer

__all__ = ["Huo2018", "HuoHull", "HuoCone", "CONE_SMOOTHING", "HuoPitch", "HuoThrust", "HUO_MAX_CONE_ANGLE",
           "HUO_PEAK_CONE_PITCH"]

HUO_MAX_CONE_ANGLE: float = math.asin(1.0 / 3.0)
"""Largest thrust cone angle of the Huo model, asin(1/3) = 19.47 deg: the tangent from the origin to the
circle of centre 3/4 and radius 1/4 [rad]."""
HUO_PEAK_CONE_PITCH: float = math.atan(math.sqrt(2.0))
"""Sail pitch angle of the largest cone angle, tan(alpha_n) = sqrt(2), 54.74 deg [rad]."""


def _huo_u(v, tau):
    """``u`` of the sail pitches ``v[:, 0]`` (an array: ``(m, 2)``) or ``v[0]`` (a CasADi column) at ``tau``."""
    if isinstance(v, np.ndarray):
        c, s = np.cos(v[:, 0]), np.sin(v[:, 0])
        return np.column_stack([0.5 * tau * (1.0 + c * c), 0.5 * tau * s * c])
    c, s = ca.cos(v[0]), ca.sin(v[0])
    return ca.vertcat(0.5 * tau * (1.0 + c * c), 0.5 * tau * s * c)


def _guess_pitch_tau(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sail pitch and tau of a guess's model controls; where tau is zero, the best pitch of the guess's sense."""
    pitch, tau = _LAW.pitch_throttle(u)
    sense = -1.0 if np.sum(u[:, 1]) < 0.0 else 1.0
    return np.where(np.isfinite(pitch), pitch, sense * _LAW.best_pitch), np.clip(tau, 0.0, 1.0)


class _Huo(ControlSet):
    """Shared by the Huo sets: the law's inverse gives the sail pitch and tau of a model control."""

    def pitch_throttle(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sail pitch alpha_n [rad] (NaN at zero tau) and tau of model controls ``u (n, 2)``."""
        return _LAW.pitch_throttle(u)


class HuoHull(_Huo):
    """``v = (u_r, u_theta, tau)``: the second-order-cone form of the convex hull of the origin and the disk."""

    name = "huo-hull"
    n_controls = 3

    def model_controls(self, v):
        return v[:, :2] if isinstance(v, np.ndarray) else v[:2]

    def decision_controls(self, u: np.ndarray) -> np.ndarray:
        _, tau = _LAW.pitch_throttle(u)
        return np.column_stack([u, np.clip(tau, 0.0, 1.0)])

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        tau_lower = 0.0 if problem.coasting else 1.0
        return Phase(self.ode(), mesh, (0.0, -0.25, tau_lower), (1.0, 0.25, 1.0),
                     _hull_path(self.n_parameters),
                     (-np.inf, -np.inf, -np.inf), (0.0, 0.0, 0.0),
                     duration_lower=bounds[0], duration_upper=bounds[1])


def _hull_path(n_parameters: int) -> ca.Function:
    """(|u - tau c|^2 - (tau/4)^2, u_theta - u_r tan(19.47 deg), -u_theta - u_r tan(19.47 deg)), all <= 0.

    The constants are the law's own (no problem number), so they are part of the function, not of ``p``."""
    x = ca.SX.sym("x", N_STATES)
    v = ca.SX.sym("v", 3)
    a_c = ca.SX.sym("p", n_parameters)
    tan_a = math.tan(HUO_MAX_CONE_ANGLE)
    g = ca.vertcat(v[0] ** 2 + v[1] ** 2 - 1.5 * v[2] * v[0] + 0.5 * v[2] ** 2,
                   v[1] - tan_a * v[0], -v[1] - tan_a * v[0])
    return ca.Function("huo_hull", [x, v, a_c], [g])


class HuoCone(HuoHull):
    """``v = (u_r, u_theta, tau)`` with the smoothed cone ``sqrt(|u - tau c|^2 + eps^2) - eps <= tau / 4``.

    Convex and smooth at the apex (exact there: ``tau = 0`` forces ``u = 0``), at the price of a disk
    shrunk by about ``eps`` (:data:`CONE_SMOOTHING`) at full voltage: a bias of the optimum, measured.
    """

    name = "huo-cone"

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        tau_lower = 0.0 if problem.coasting else 1.0
        return Phase(self.ode(), mesh, (0.0, -0.25, tau_lower), (1.0, 0.25, 1.0),
                     _cone_path(self.n_parameters), (-np.inf,), (0.0,),
                     duration_lower=bounds[0], duration_upper=bounds[1])


CONE_SMOOTHING = 1e-5
"""eps of :class:`HuoCone` (canonical acceleration units of a_c r_earth / r)."""


def _cone_path(n_parameters: int) -> ca.Function:
    x = ca.SX.sym("x", N_STATES)
    v = ca.SX.sym("v", 3)
    p = ca.SX.sym("p", n_parameters)
    eps = CONE_SMOOTHING
    g = ca.sqrt((v[0] - 0.75 * v[2]) ** 2 + v[1] ** 2 + eps**2) - eps - 0.25 * v[2]
    return ca.Function("huo_cone", [x, v, p], [g])


class HuoPitch(_Huo):
    """``v = (alpha_n, tau)``, alpha_n in [-90, 90] deg, tau in [0, 1]."""

    name = "huo-pitch"
    n_controls = 2

    def model_controls(self, v):
        return _huo_u(v, v[:, 1] if isinstance(v, np.ndarray) else v[1])

    def decision_controls(self, u: np.ndarray) -> np.ndarray:
        return np.column_stack(_guess_pitch_tau(u))

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        tau_lower = 0.0 if problem.coasting else 1.0
        a = 0.5 * math.pi
        return Phase(self.ode(), mesh, (-a, tau_lower), (a, 1.0), duration_lower=bounds[0], duration_upper=bounds[1])


class HuoSingular(HuoPitch):
    """``v = (alpha_n, tau)`` on a singular arc of the multi-phase solve (``Heuristics.singular_smoothing``
    regularises it)."""

    name = "huo-singular"
    arc_kind = "singular"


class HuoThrust(_Huo):
    """``v = (alpha_n,)`` at tau = 1: a thrust arc."""

    name = "huo-thrust"
    n_controls = 1
    arc_kind = "thrust"

    def model_controls(self, v):
        return _huo_u(v, np.ones(v.shape[0]) if isinstance(v, np.ndarray) else 1.0)

    def decision_controls(self, u: np.ndarray) -> np.ndarray:
        return _guess_pitch_tau(u)[0][:, None]

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        a = 0.5 * math.pi
        return Phase(self.ode(), mesh, (-a,), (a,), duration_lower=bounds[0], duration_upper=bounds[1])


class Huo2018(ThrustLaw):
    """Huo, Mengali & Quarta (2018): ``u = tau/2 (1 + cos^2 alpha_n, sin alpha_n cos alpha_n)``, alpha_n in
    [-90, 90] deg, tau in [0, 1].  No parameter: the geometry bounds the cone angle by asin(1/3) = 19.47 deg."""

    name = "huo2018"
    parameters = ()
    sets = {Role.FREE: HuoPitch, Role.PITCH: HuoPitch, Role.THRUST: HuoThrust, Role.COAST: Coast,
            Role.SINGULAR: HuoSingular}
    forms = (HuoHull, HuoCone)
    plot_pitch_limit = HUO_PEAK_CONE_PITCH

    def __init__(self) -> None:
        self.pitch_limit = 0.5 * math.pi
        self.max_cone_angle = HUO_MAX_CONE_ANGLE
        self.best_pitch = 0.25 * math.pi  # max of sin(a) cos(a)/2: u_theta = 1/4, u_r = 3/4

    def acceleration(self, sail_pitch, throttle=1.0) -> np.ndarray:
        a = self._checked_pitch(sail_pitch)
        tau = self._checked_throttle(throttle)
        c, s = np.cos(a), np.sin(a)
        return np.stack(np.broadcast_arrays(0.5 * tau * (1.0 + c * c), 0.5 * tau * s * c), axis=-1)

    def pitch_throttle(self, u) -> tuple[np.ndarray, np.ndarray]:
        """The outer-arc inverse: of the two sail pitches that thrust along ``u``'s direction, the one of larger
        acceleration (``|alpha_n| <= 54.74 deg``), with ``tau = |u| / rho``, ``rho`` its acceleration.

        The ray at cone angle ``alpha`` meets the circle where
        ``rho^2 - (3/2) rho cos(alpha) + 1/2 = 0``; the far root is
        ``rho = (3 cos(alpha) + sqrt(9 cos^2(alpha) - 8)) / 4`` (a direction outside the cone, round-off of an
        NLP iterate, is taken at the tangent point).
        """
        u = self._checked_controls(u)
        norm = np.hypot(u[..., 0], u[..., 1])
        alpha = np.arctan2(u[..., 1], u[..., 0])
        cos_a = np.cos(alpha)
        rho = 0.25 * (3.0 * cos_a + np.sqrt(np.maximum(9.0 * cos_a**2 - 8.0, 0.0)))
        with np.errstate(invalid="ignore", divide="ignore"):
            tau = np.where(norm > 0.0, norm / np.where(rho > 0.0, rho, 1.0), 0.0)
            pitch = 0.5 * np.arctan2(rho * np.sin(alpha), rho * cos_a - 0.75)
        return np.where(tau > 1e-6, pitch, np.nan), tau

    def switching(self, q_r, q_t) -> tuple[np.ndarray, np.ndarray]:
        """``max q . u`` over the circle ``(3/4, 0) + (1/4)(cos 2 alpha_n, sin 2 alpha_n)`` is
        ``3 q_r / 4 + |q| / 4``, at ``2 alpha_n = atan2(q_t, q_r)``."""
        q_r, q_t = np.asarray(q_r, dtype=float), np.asarray(q_t, dtype=float)
        return 0.75 * q_r + 0.25 * np.hypot(q_r, q_t), 0.5 * np.arctan2(q_t, q_r)


_LAW = Huo2018()
