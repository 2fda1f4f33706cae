"""The control sets of the three-dimensional minimum-time NLP: the thrust cone of Eq. (1), by arc kind.

The model control is the acceleration ``u = (u_r, u_t, u_n)`` in units of ``a_c r_E / r``
(:mod:`esail_ocp.dynamics.spatial`).  Four sets fly the phases:

* :class:`Cone`: ``v = u`` in the convex cone ``u_r >= 0``, ``|u| <= 1``,
  ``u_t^2 + u_n^2 <= u_r^2 tan^2(alpha_max)``: the free throttle of the single-phase solve;
* :class:`ConeSingular`: the same on one arc of the multi-phase solve, a singular arc;
* :class:`ConeThrust`: full throttle, ``v = (u_t, u_n)`` in the disc of radius ``sin(alpha_max)``,
  ``u_r = sqrt(1 - u_t^2 - u_n^2)``: a thrust arc, with no singular direction at zero pitch (a pitch and
  clock angle pair has one);
* :class:`SpatialCoast`: ``u = 0``.

The Huo, Mengali & Quarta (2018) law flies :class:`HuoNormal`, :class:`HuoSingular` and :class:`HuoThrust`,
parametrised by the sail normal (the planar ``huo-pitch`` form, measured the fastest of three in the plane,
turned about the Sun line).  :data:`SPATIAL_LAWS` maps each law to its sets and its primer maximisation.

Every number of the problem enters as the NLP parameter ``p = (a_c, tan(alpha_max))`` (canonical), so one built
NLP serves every a_c and alpha_max.
"""

from __future__ import annotations

import math
from typing import ClassVar

import casadi as ca
import numpy as np

from esail_ocp.collocation.nlp import Phase
from esail_ocp.collocation.transcription import Mesh
from esail_ocp.constants import SUN_AU
from esail_ocp.dynamics.spatial import N_SPATIAL_CONTROLS, N_SPATIAL_STATES, cartesian_ode, mee_ode
from esail_ocp.spatial.problem import OrbitTransfer

__all__ = ["COORDINATES", "SpatialControlSet", "Cone", "ConeSingular", "ConeThrust", "SpatialCoast", "HuoNormal",
           "HuoSingular", "HuoThrust", "SpatialLaw", "IdealCone", "HuoSphere", "SPATIAL_LAWS"]

COORDINATES = {"mee": mee_ode, "cartesian": cartesian_ode}
"""The state coordinates of the NLP: modified equinoctial elements or Cartesian position and velocity."""

P_A_C, P_TAN_ALPHA = 0, 1


class SpatialControlSet:
    """A control parametrisation of one phase of the three-dimensional NLP (see the module docstring)."""

    name: ClassVar[str] = ""
    n_controls: ClassVar[int] = 0
    arc_kind: ClassVar[str | None] = None
    """``"thrust"``, ``"coast"``, ``"singular"`` or None for the free throttle of the single-phase solve."""

    def __init__(self, coordinates: str = "mee") -> None:
        if coordinates not in COORDINATES:
            raise ValueError(f"coordinates must be one of {tuple(COORDINATES)}, got {coordinates!r}")
        self.coordinates = coordinates

    @staticmethod
    def parameters(problem: OrbitTransfer) -> np.ndarray:
        """``p = (a_c, tan(alpha_max))``, a_c canonical."""
        return np.array([problem.characteristic_acceleration / SUN_AU.acceleration, math.tan(problem.alpha_max)])

    def model_controls(self, v):
        """``u (3,)`` of decision controls ``v`` (a CasADi column), or ``(m, 3)`` of an ``(m, n_controls)`` array."""
        raise NotImplementedError

    def decision_controls(self, u: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        """Decision controls ``(m, n_controls)`` closest to model controls ``u (m, 3)`` (for a guess)."""
        raise NotImplementedError

    def phase(self, problem: OrbitTransfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        """The NLP phase on ``mesh`` with canonical duration bounds ``bounds``."""
        raise NotImplementedError

    def ode(self) -> ca.Function:
        """``(x, v, p) -> x_dot`` in this set's coordinates."""
        x = ca.SX.sym("x", N_SPATIAL_STATES)
        v = ca.SX.sym("v", self.n_controls)
        p = ca.SX.sym("p", 2)
        model = COORDINATES[self.coordinates]()
        label = self.name.replace("-", "_")
        return ca.Function(f"spatial_{self.coordinates}_{label}", [x, v, p],
                           [model(x, self.model_controls(v), p[P_A_C])])

    def rhs(self, parameters: np.ndarray):
        """Vectorised ``f(x (n, 6), v (n, n_controls)) -> (n, 6)`` at ``parameters`` (for the mesh error)."""
        ode = self.ode()
        p = np.asarray(parameters, dtype=float)

        def rhs(x: np.ndarray, v: np.ndarray) -> np.ndarray:
            f = ode.map(x.shape[0])
            return np.asarray(f(x.T, v.T if v.shape[1] else ca.DM.zeros(0, x.shape[0]), p)).T

        return rhs


def _cone_path() -> ca.Function:
    """``(|u|^2, u_t^2 + u_n^2 - tan^2 u_r^2, +-u_t - tan u_r, +-u_n - tan u_r)`` (tan of alpha_max): with
    ``u_r >= 0``, the convex cone.

    The four linear constraints are implied by the quadratic one; they are there because at ``u = 0`` (a coast)
    the quadratic one's gradient vanishes and theirs do not.  Measured on the circular Earth-Mars transfer
    (161 and 177 nodes): 155-202 Ipopt iterations with them, 259-300 without (``benchmarks/bench_spatial.py``
    has the comparison of the coordinate sets).
    """
    x = ca.SX.sym("x", N_SPATIAL_STATES)
    v = ca.SX.sym("v", N_SPATIAL_CONTROLS)
    p = ca.SX.sym("p", 2)
    tan_a = p[P_TAN_ALPHA]
    g = ca.vertcat(ca.sumsqr(v), v[1] ** 2 + v[2] ** 2 - tan_a**2 * v[0] ** 2,
                   v[1] - tan_a * v[0], -v[1] - tan_a * v[0], v[2] - tan_a * v[0], -v[2] - tan_a * v[0])
    return ca.Function("cone", [x, v, p], [g])


_CONE_UPPER = (1.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def _disc_path() -> ca.Function:
    x = ca.SX.sym("x", N_SPATIAL_STATES)
    v = ca.SX.sym("v", 2)
    p = ca.SX.sym("p", 2)
    tan_a = p[P_TAN_ALPHA]
    return ca.Function("disc", [x, v, p], [ca.sumsqr(v) - tan_a**2 / (1.0 + tan_a**2)])  # sin^2(alpha_max)


def _into_cone(u: np.ndarray, alpha_max: float, full: bool) -> np.ndarray:
    """``u (m, 3)`` moved into the cone (pitch clipped to alpha_max) and the unit ball (or onto its surface)."""
    u = np.array(u, dtype=float, copy=True)
    norm = np.linalg.norm(u, axis=1)
    perp = np.hypot(u[:, 1], u[:, 2])
    pitch = np.minimum(np.arctan2(perp, np.maximum(u[:, 0], 0.0)), alpha_max)
    with np.errstate(invalid="ignore", divide="ignore"):
        direction = np.where(perp[:, None] > 0, u[:, 1:] / perp[:, None], 0.0)
    tau = np.ones_like(norm) if full else np.clip(norm, 0.0, 1.0)
    return np.column_stack([tau * np.cos(pitch), (tau * np.sin(pitch))[:, None] * direction])


class Cone(SpatialControlSet):
    """``v = (u_r, u_t, u_n)`` in the thrust cone with a throttle (the single-phase solve)."""

    name = "cone"
    n_controls = 3

    def model_controls(self, v):
        return v

    def decision_controls(self, u: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        return _into_cone(u, problem.alpha_max, full=not problem.coasting)

    def phase(self, problem: OrbitTransfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        s = math.sin(problem.alpha_max)
        return Phase(self.ode(), mesh, (0.0, -s, -s), (1.0, s, s), _cone_path(),
                     (0.0 if problem.coasting else 1.0,) + (-np.inf,) * 5, _CONE_UPPER,
                     duration_lower=bounds[0], duration_upper=bounds[1])


class ConeSingular(Cone):
    """The cone on a singular arc of the multi-phase solve: free throttle, smoothed (``control_smoothing``)."""

    name = "cone-singular"
    arc_kind = "singular"
    smoothing: ClassVar[float] = 1e-4
    """Weight of the control smoothing (``Phase.control_smoothing``), canonical.  Ten times the planar
    ``Heuristics.singular_smoothing``: measured on Earth's orbit to Jupiter's at 1 mm/s^2 (a 1567-day singular
    arc), at 1e-5 the singular phase's throttle chatters between 0 and 1 from node to node and the re-integration
    misses p by 2.7e7 m; at 1e-4 the throttle falls smoothly from 0.30 to 0.12 and the optimum verifies
    (``results/spatial``)."""

    def phase(self, problem: OrbitTransfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        base = super().phase(problem, mesh, bounds)
        return Phase(base.ode, mesh, base.control_lower, base.control_upper, base.path, (0.0,) + (-np.inf,) * 5,
                     base.path_upper, bounds[0], bounds[1], control_smoothing=self.smoothing)


class ConeThrust(SpatialControlSet):
    """Full throttle, ``v = (u_t, u_n)``, ``u_r = sqrt(1 - |v|^2)``, ``|v| <= sin(alpha_max)``: a thrust arc."""

    name = "cone-thrust"
    n_controls = 2
    arc_kind = "thrust"

    def model_controls(self, v):
        if isinstance(v, np.ndarray):
            return np.column_stack([np.sqrt(np.clip(1.0 - np.sum(v**2, axis=1), 0.0, 1.0)), v])
        return ca.vertcat(ca.sqrt(1.0 - ca.sumsqr(v)), v)

    def decision_controls(self, u: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        return _into_cone(u, problem.alpha_max, full=True)[:, 1:]

    def phase(self, problem: OrbitTransfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        s = math.sin(problem.alpha_max)
        return Phase(self.ode(), mesh, (-s, -s), (s, s), _disc_path(), (-np.inf,), (0.0,),
                     duration_lower=bounds[0], duration_upper=bounds[1])


class SpatialCoast(SpatialControlSet):
    """``u = 0``: a coast arc."""

    name = "coast"
    n_controls = 0
    arc_kind = "coast"

    def model_controls(self, v):
        return np.zeros((v.shape[0], 3)) if isinstance(v, np.ndarray) else ca.DM.zeros(3)

    def decision_controls(self, u: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        return np.zeros((u.shape[0], 0))

    def phase(self, problem: OrbitTransfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        return Phase(self.ode(), mesh, duration_lower=bounds[0], duration_upper=bounds[1])




# ---- the Huo-Mengali-Quarta (2018) law in three dimensions ------------------------------------------------
#
# a = tau a_c (r_E / r) / 2 [i_r + (i_r . n) n], n the sail normal (n_r >= 0: n and -n thrust alike).  In the
# radial-transverse-normal frame u = tau / 2 (1 + n_r^2, n_r n_t, n_r n_n): at tau = 1 the sphere of centre
# (3/4, 0, 0) and radius 1/4, the planar law's circle (esail_ocp.mintime.controls.huo2018) turned about i_r.

HUO_MAX_TILT = math.tan(math.radians(80.0))
"""Bound of each component of ``w = n_perp / n_r``, the sail normal's tilt (tan of the sail pitch times the clock
direction): a pitch up to 80 deg along either axis.  Thrust is best below the 54.7 deg of the largest cone
angle, so the bound is never active on an optimum."""


def _huo_u(w, tau):
    """``u = tau / 2 (1 + n_r^2, n_r n_perp)`` of the tilt ``w = n_perp / n_r`` (numpy ``(m, 2)`` or CasADi):
    ``n_r^2 = 1 / (1 + |w|^2)``, ``n_r n_perp = w / (1 + |w|^2)``, smooth for every w."""
    if isinstance(w, np.ndarray):
        d = 1.0 + np.sum(w**2, axis=1)
        return 0.5 * tau[:, None] * np.column_stack([1.0 + 1.0 / d, w / d[:, None]])
    d = 1.0 + ca.sumsqr(w)
    return 0.5 * tau * ca.vertcat(1.0 + 1.0 / d, w / d)


def _huo_normal(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The tilt ``w (m, 2)`` and tau of model controls ``u (m, 3)`` (the outer sphere's inverse)."""
    u = np.asarray(u, dtype=float)
    norm = np.linalg.norm(u, axis=1)
    perp = np.hypot(u[:, 1], u[:, 2])
    cone = np.arctan2(perp, np.maximum(u[:, 0], 0.0))
    cos_a = np.cos(np.minimum(cone, math.asin(1.0 / 3.0)))
    rho = 0.25 * (3.0 * cos_a + np.sqrt(np.maximum(9.0 * cos_a**2 - 8.0, 0.0)))  # the ray meets the sphere
    tau = np.clip(np.where(norm > 0.0, norm / rho, 0.0), 0.0, 1.0)
    pitch = 0.5 * np.arctan2(rho * np.sin(cone), rho * cos_a - 0.75)
    pitch = np.where(norm > 1e-9, pitch, 0.25 * math.pi)  # no thrust: the best transverse pitch
    with np.errstate(invalid="ignore", divide="ignore"):
        direction = np.where(perp[:, None] > 0, u[:, 1:] / perp[:, None], np.array([1.0, 0.0]))
    return np.clip(np.tan(pitch)[:, None] * direction, -HUO_MAX_TILT, HUO_MAX_TILT), tau


class HuoNormal(SpatialControlSet):
    """Huo 2018 with a throttle: ``v = (w_t, w_n, tau)``, the sail normal's tilt ``w = n_perp / n_r`` and tau."""

    name = "huo-normal"
    n_controls = 3

    def model_controls(self, v):
        if isinstance(v, np.ndarray):
            return _huo_u(v[:, :2], v[:, 2])
        return _huo_u(v[:2], v[2])

    def decision_controls(self, u: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        n_perp, tau = _huo_normal(u)
        return np.column_stack([n_perp, tau if problem.coasting else np.ones_like(tau)])

    def phase(self, problem: OrbitTransfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        m = HUO_MAX_TILT
        return Phase(self.ode(), mesh, (-m, -m, 0.0 if problem.coasting else 1.0), (m, m, 1.0),
                     duration_lower=bounds[0], duration_upper=bounds[1])


class HuoSingular(HuoNormal):
    """:class:`HuoNormal` on a singular arc of the multi-phase solve (smoothed, as :class:`ConeSingular`)."""

    name = "huo-singular"
    arc_kind = "singular"

    def phase(self, problem: OrbitTransfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        base = super().phase(problem, mesh, bounds)
        return Phase(base.ode, mesh, base.control_lower[:2] + (0.0,), base.control_upper,
                     duration_lower=bounds[0], duration_upper=bounds[1], control_smoothing=ConeSingular.smoothing)


class HuoThrust(SpatialControlSet):
    """Huo 2018 at tau = 1, ``v = (w_t, w_n)``: a thrust arc."""

    name = "huo-thrust"
    n_controls = 2
    arc_kind = "thrust"

    def model_controls(self, v):
        if isinstance(v, np.ndarray):
            return _huo_u(v, np.ones(v.shape[0]))
        return _huo_u(v, 1.0)

    def decision_controls(self, u: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        return _huo_normal(u)[0]

    def phase(self, problem: OrbitTransfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        m = HUO_MAX_TILT
        return Phase(self.ode(), mesh, (-m, -m), (m, m), duration_lower=bounds[0], duration_upper=bounds[1])


# ---- the laws: their sets, and what the minimum principle asks of each ------------------------------------


class SpatialLaw:
    """A thrust law of the three-dimensional solver: its control set per arc kind and its primer maximisation.

    ``switching(q)`` is ``max q . u`` over the law's full-throttle set and ``best(q)`` the ``u`` that attains
    it, for primer vectors ``q (n, 3)``.
    """

    free: ClassVar[type[SpatialControlSet]]
    sets: ClassVar[dict[str, type[SpatialControlSet]]]

    def switching(self, q: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        """``S = max q . u`` over the full-throttle set, for primer vectors ``q (n, 3)``."""
        raise NotImplementedError

    def best(self, q: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        """The full-throttle ``u (n, 3)`` that attains :meth:`switching`."""
        raise NotImplementedError

    def throttle(self, u: np.ndarray) -> np.ndarray:
        """The throttle (tau) of model controls ``u (m, 3)``."""
        raise NotImplementedError

    def guess_controls(self, problem: OrbitTransfer) -> tuple[float, float]:
        """``(u_r, u_perp)`` of the spiral guess: the law's best constant pitch for the transverse thrust."""
        u = problem.thrust.acceleration(problem.thrust.best_pitch)
        return float(u[0]), float(abs(u[1]))


class IdealCone(SpatialLaw):
    """Eq. (1) with the cone: ``u*`` at pitch ``min(angle(q, i_r), alpha_max)`` in the clock direction of q."""

    free = Cone
    sets = {"thrust": ConeThrust, "coast": SpatialCoast, "singular": ConeSingular}

    def best(self, q: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        """Pitch ``min(angle(q, i_r), alpha_max)`` in the clock direction of ``q``'s perpendicular part."""
        q_perp = np.hypot(q[:, 1], q[:, 2])
        alpha = np.clip(np.arctan2(q_perp, q[:, 0]), 0.0, problem.alpha_max)
        with np.errstate(invalid="ignore", divide="ignore"):
            clock = np.where(q_perp[:, None] > 0, q[:, 1:] / q_perp[:, None], 0.0)
        return np.column_stack([np.cos(alpha), np.sin(alpha)[:, None] * clock])

    def switching(self, q: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        """``q . u*`` at :meth:`best`."""
        return np.sum(q * self.best(q, problem), axis=1)

    def throttle(self, u: np.ndarray) -> np.ndarray:
        """``|u|``."""
        return np.linalg.norm(u, axis=1)


class HuoSphere(SpatialLaw):
    """Huo 2018: ``max q . u`` over the sphere ``(3/4, 0, 0) + (1/4) e`` is ``3 q_r / 4 + |q| / 4``, at
    ``e = q / |q|``."""

    free = HuoNormal
    sets = {"thrust": HuoThrust, "coast": SpatialCoast, "singular": HuoSingular}

    def best(self, q: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        """The sphere's point in the direction of ``q`` from its centre."""
        norm = np.maximum(np.linalg.norm(q, axis=1, keepdims=True), 1e-300)
        return np.array([0.75, 0.0, 0.0]) + 0.25 * q / norm

    def switching(self, q: np.ndarray, problem: OrbitTransfer) -> np.ndarray:
        """``3 q_r / 4 + |q| / 4``."""
        return 0.75 * q[:, 0] + 0.25 * np.linalg.norm(q, axis=1)

    def throttle(self, u: np.ndarray) -> np.ndarray:
        """tau of the outer sphere through ``u``'s direction."""
        return _huo_normal(u)[1]


SPATIAL_LAWS: dict[str, SpatialLaw] = {"ideal": IdealCone(), "huo2018": HuoSphere()}
"""The thrust laws of the three-dimensional solver, by ``OrbitTransfer.thrust_model``."""
