"""The control sets of the minimum-time NLP under the Huo-Mengali-Quarta (2018) thrust law.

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

:func:`phase_kinds` maps the law-neutral names the pipeline uses (``"sector"``,
``"pitch"``, ``"thrust"``, ``"coast"``) to the sets of the problem's thrust law;
``"sector"``, the default ``Collocation.control_form``, becomes :data:`HUO_DEFAULT_FORM`.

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
Geometrical Perspective", JGCD 41(3), 2018; Quarta & Mengali, Eqs. (2)-(4).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import casadi as ca
import numpy as np

from esail_ocp.collocation.nlp import Phase
from esail_ocp.collocation.transcription import Mesh
from esail_ocp.dynamics.model import N_STATES
from esail_ocp.dynamics.thrust import HUO_MAX_CONE_ANGLE, Huo2018
from esail_ocp.mintime.controls import CONTROL_SETS, ControlSet
from esail_ocp.mintime.problem import Transfer

__all__ = ["HuoHull", "HuoCone", "CONE_SMOOTHING", "HuoPitch", "HuoThrust", "HUO_SETS", "HUO_DEFAULT_FORM",
           "phase_kinds"]

_LAW = Huo2018()


def _huo_u(alpha_n, tau):
    c, s = ca.cos(alpha_n), ca.sin(alpha_n)
    return ca.vertcat(0.5 * tau * (1.0 + c * c), 0.5 * tau * s * c)


def _huo_u_np(alpha_n: np.ndarray, tau: np.ndarray) -> np.ndarray:
    c, s = np.cos(alpha_n), np.sin(alpha_n)
    return np.column_stack([0.5 * tau * (1.0 + c * c), 0.5 * tau * s * c])


def _guess_pitch_tau(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sail pitch and tau of a guess's model controls; where tau is zero, the best pitch of the guess's sense."""
    pitch, tau = _LAW.pitch_throttle(u)
    sense = -1.0 if np.sum(u[:, 1]) < 0.0 else 1.0
    return np.where(np.isfinite(pitch), pitch, sense * _LAW.best_pitch), np.clip(tau, 0.0, 1.0)


class _Huo(ControlSet):
    """Shared by the Huo sets: the law's inverse gives the sail pitch and tau of a model control."""

    thrust_model = "huo2018"

    def pitch_throttle(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sail pitch alpha_n [rad] (NaN at zero tau) and tau of model controls ``u (n, 2)``."""
        return _LAW.pitch_throttle(u)


class HuoHull(_Huo):
    """``v = (u_r, u_theta, tau)``: the second-order-cone form of the convex hull of the origin and the disk."""

    name = "huo-hull"
    n_controls = 3

    def model_controls(self, v):
        if isinstance(v, np.ndarray):
            return v[:, :2]
        return v[:2]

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
        if isinstance(v, np.ndarray):
            return _huo_u_np(v[:, 0], v[:, 1])
        return _huo_u(v[0], v[1])

    def decision_controls(self, u: np.ndarray) -> np.ndarray:
        return np.column_stack(_guess_pitch_tau(u))

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        tau_lower = 0.0 if problem.coasting else 1.0
        a = 0.5 * math.pi
        return Phase(self.ode(), mesh, (-a, tau_lower), (a, 1.0), duration_lower=bounds[0], duration_upper=bounds[1])


class HuoThrust(_Huo):
    """``v = (alpha_n,)`` at tau = 1: a thrust arc."""

    name = "huo-thrust"
    n_controls = 1
    arc_kind = "thrust"

    def model_controls(self, v):
        if isinstance(v, np.ndarray):
            return _huo_u_np(v[:, 0], np.ones(v.shape[0]))
        return _huo_u(v[0], 1.0)

    def decision_controls(self, u: np.ndarray) -> np.ndarray:
        return _guess_pitch_tau(u)[0][:, None]

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        a = 0.5 * math.pi
        return Phase(self.ode(), mesh, (-a,), (a,), duration_lower=bounds[0], duration_upper=bounds[1])


HUO_SETS: dict[str, type[ControlSet]] = {"huo-hull": HuoHull, "huo-cone": HuoCone, "huo-pitch": HuoPitch,
                                         "huo-thrust": HuoThrust}
"""The Huo sets, added to :data:`esail_ocp.mintime.controls.CONTROL_SETS`."""
CONTROL_SETS.update(HUO_SETS)

HUO_DEFAULT_FORM = "huo-pitch"
"""The free-throttle set a ``"sector"`` (default) ``Collocation.control_form`` becomes under huo2018."""

_HUO_KINDS = {"sector": HUO_DEFAULT_FORM, "pitch": "huo-pitch", "thrust": "huo-thrust"}


def phase_kinds(problem: Transfer, kinds: Sequence[str]) -> tuple[str, ...]:
    """The control sets of ``kinds`` (keys of ``CONTROL_SETS``) under the problem's thrust law.

    Under ``"ideal"`` the names are kept; under ``"huo2018"`` the law-neutral
    ``"sector"``/``"pitch"``/``"thrust"`` become the Huo sets (``"coast"`` is
    the same under both).

    Raises
    ------
    ValueError
        For a set of another law than the problem's (e.g. ``"huo-hull"`` under ``"ideal"``), naming both.
    """
    out = []
    for k in kinds:
        if problem.thrust_model == "huo2018":
            k = _HUO_KINDS.get(k, k)
        law = getattr(CONTROL_SETS.get(k), "thrust_model", None)
        if law is not None and law != problem.thrust_model:
            raise ValueError(f"control set {k!r} belongs to thrust_model {law!r}, not {problem.thrust_model!r}")
        out.append(k)
    return tuple(out)
