"""The control sets of the minimum-time NLP, one class each, and their registry.

A phase of the NLP flies one control set: its decision controls ``v``, their
bounds and path constraints, the model control ``u = throttle (cos alpha,
sin alpha)`` they produce (Eq. 1), how a guess is mapped onto them, and the
vectorised right-hand side used by the mesh error estimate.  Four are defined:

* ``"sector"``: ``v = u = (u_r, u_theta)`` in the convex sector ``u_r >= 0``,
  ``|u| <= 1``, ``|u_theta| <= u_r tan(alpha_max)`` (Eq. 1 with a throttle); the
  default of the single-phase solve;
* ``"pitch"``: ``v = (alpha, throttle)``; measured to stall in spurious local
  optima (``benchmarks/bench_mintime.py``);
* ``"thrust"``: ``v = (alpha,)`` at full throttle, a thrust arc of the multi-phase solve;
* ``"coast"``: no control, ``u = 0``.

``Collocation.control_form`` names the single-phase set by its key in
:data:`CONTROL_SETS`.  All quantities are canonical (AU, mu_sun = 1).

References
----------
Quarta & Mengali, Eqs. (1)-(4).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import ClassVar

import casadi as ca
import numpy as np

from esail_ocp.collocation.nlp import Phase, PhaseGuess
from esail_ocp.collocation.transcription import Mesh
from esail_ocp.constants import SUN_AU
from esail_ocp.dynamics.model import N_CONTROLS, N_STATES, controls_to_pitch, esail_ode
from esail_ocp.mintime.guess import GuessLike
from esail_ocp.mintime.problem import Transfer

__all__ = ["P_A_C", "P_TAN_ALPHA", "ControlSet", "Sector", "PitchThrottle", "FullThrust", "Coast", "CONTROL_SETS",
           "control_set", "pitch_throttle"]

P_A_C, P_TAN_ALPHA = 0, 1
"""Indices in the NLP parameter vector ``p`` (:meth:`ControlSet.parameters`): canonical a_c, tan(alpha_max)."""


class ControlSet:
    """A control parametrisation of one NLP phase.

    To add one (a new thrust model), subclass, set :attr:`name`,
    :attr:`n_controls` and :attr:`arc_kind`, and implement :meth:`model_controls` (on a CasADi
    column and on an ``(m, n_controls)`` array), :meth:`decision_controls` (its
    inverse, for a guess) and :meth:`phase` (the bounds and path constraints);
    then add the class to :data:`CONTROL_SETS` under its name.  :meth:`ode`,
    :meth:`rhs` and :meth:`phase_guess` follow from these.

    Every number of the problem enters the NLP as its parameter ``p`` (so a
    built NLP is reused across problems, :class:`esail_ocp.collocation.nlp.SolverCache`):
    :meth:`parameters` gives its values, ``(a_c, tan(alpha_max))`` canonical by
    default; a thrust model with constants of its own raises
    :attr:`n_parameters` and appends them (the phases of one NLP share the
    parameter vector of its first phase's set).  The functions of
    :meth:`phase` read ``p`` rather than baking the numbers in as constants
    (a baked-in number is still correct, but that NLP is rebuilt for every
    problem); bounds (control bounds, duration bounds) are numbers of the
    phase, passed at solve time.
    """

    name: ClassVar[str] = ""
    """Key in :data:`CONTROL_SETS`."""
    n_controls: ClassVar[int] = 0
    """Decision controls per node."""
    arc_kind: ClassVar[str | None] = None
    """The arc a phase of this set is (``"thrust"`` or ``"coast"``), or None when its throttle is free and the
    arcs are detected from it (:func:`esail_ocp.mintime.structure.arcs_of`)."""
    n_parameters: ClassVar[int] = 2
    """Length of the NLP parameter vector ``p`` of :meth:`parameters` that :meth:`ode` and the path take."""

    def parameters(self, problem: Transfer) -> np.ndarray:
        """Values of ``p`` for ``problem``: ``(a_c, tan(alpha_max))``, a_c canonical (index :data:`P_A_C`)."""
        return np.array([problem.characteristic_acceleration / SUN_AU.acceleration, math.tan(problem.alpha_max)])

    def model_controls(self, v: ca.SX | ca.DM | np.ndarray) -> ca.SX | ca.DM | np.ndarray:
        """Model control ``u = throttle (cos alpha, sin alpha)`` of the decision controls ``v``.

        ``v`` is a CasADi column (returns a column) or an ``(m, n_controls)`` array (returns ``(m, 2)``).
        """
        raise NotImplementedError

    def decision_controls(self, u: np.ndarray) -> np.ndarray:
        """Decision controls ``(m, n_controls)`` closest to the model controls ``u (m, 2)`` of a guess."""
        raise NotImplementedError

    def pitch_throttle(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sail pitch [rad] (NaN at zero throttle) and throttle of model controls ``u (m, 2)`` under this set's
        thrust law (Eq. 1 here; a set of another law overrides it)."""
        return pitch_throttle(u)

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        """The NLP phase on ``mesh`` with canonical duration bounds ``bounds``."""
        raise NotImplementedError

    def ode(self) -> ca.Function:
        """``(x, v, p) -> x_dot`` (Eqs. 2-4) for the decision controls ``v`` and the parameters ``p``."""
        x = ca.SX.sym("x", N_STATES)
        p = ca.SX.sym("p", self.n_parameters)
        v = ca.SX.sym("v", self.n_controls)
        label = "".join(c if c.isalnum() else "_" for c in self.name)  # CasADi names: letters, digits, '_'
        return ca.Function(f"esail_{label}", [x, v, p], [esail_ode()(x, self.model_controls(v), p[P_A_C])])

    def rhs(self, parameters: float | np.ndarray) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
        """Vectorised ``f(x (n, 4), v (n, n_controls)) -> (n, 4)`` at the parameters ``p`` of :meth:`parameters`
        (a float is the canonical a_c; the other entries are not read by the ODE of the built-in sets)."""
        ode = self.ode()
        p = np.atleast_1d(np.asarray(parameters, dtype=float))
        p = np.concatenate([p, np.zeros(self.n_parameters - p.size)]) if p.size < self.n_parameters else p

        def rhs(x: np.ndarray, v: np.ndarray) -> np.ndarray:
            f = ode.map(x.shape[0])
            return np.asarray(f(x.T, v.T if v.shape[1] else ca.DM.zeros(0, x.shape[0]), p)).T

        return rhs

    def phase_guess(self, guess: GuessLike, start: float, duration: float, mesh: Mesh) -> PhaseGuess:
        """Sample an SI guess (``t``, ``states``, ``controls``) on the phase nodes, in canonical decision variables.

        ``start`` and ``duration`` are in seconds.
        """
        t_nodes = start + duration * mesh.nodes()
        t_g = np.asarray(guess.t, dtype=float)
        x = np.column_stack([np.interp(t_nodes, t_g, np.asarray(guess.states)[:, j]) for j in range(N_STATES)])
        u = np.column_stack([np.interp(t_nodes[:-1], t_g, np.asarray(guess.controls)[:, j]) for j in range(2)])
        return PhaseGuess(SUN_AU.state_from_si(x), self.decision_controls(u), duration / SUN_AU.time)

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


def _guess_pitch(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    alpha, eta = controls_to_pitch(u)
    return np.where(np.isfinite(alpha), alpha, 0.0), eta  # the pitch of a zero thrust: along the radius


class Sector(ControlSet):
    """``v = (u_r, u_theta)`` in the convex sector of Eq. (1) with a throttle.

    ``u_r >= 0``, ``|u| <= 1``, ``|u_theta| <= u_r tan(alpha_max)``.
    """

    name = "sector"
    n_controls = 2

    def model_controls(self, v: ca.SX | ca.DM | np.ndarray) -> ca.SX | ca.DM | np.ndarray:
        return v

    def decision_controls(self, u: np.ndarray) -> np.ndarray:
        return u

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        a = problem.alpha_max
        eta_lower = 0.0 if problem.coasting else 1.0
        s = math.sin(a)
        return Phase(
            self.ode(), mesh, (0.0, -s), (1.0, s), _sector_path(self.n_parameters),
            (eta_lower**2 if not problem.coasting else -np.inf, -np.inf, -np.inf), (1.0, 0.0, 0.0),
            duration_lower=bounds[0], duration_upper=bounds[1],
        )


def _sector_path(n_parameters: int) -> ca.Function:
    """(|u|^2, u_theta - u_r tan(alpha_max), -u_theta - u_r tan(alpha_max)): the convex sector; tan(alpha_max)
    is ``p[P_TAN_ALPHA]``."""
    x = ca.SX.sym("x", N_STATES)
    v = ca.SX.sym("v", N_CONTROLS)
    p = ca.SX.sym("p", n_parameters)
    tan_a = p[P_TAN_ALPHA]
    g = ca.vertcat(v[0] ** 2 + v[1] ** 2, v[1] - tan_a * v[0], -v[1] - tan_a * v[0])
    return ca.Function("sector", [x, v, p], [g])


def _throttled(alpha, eta):
    """``u = eta (cos alpha, sin alpha)`` (Eq. 1 with a throttle), on numpy columns or CasADi scalars."""
    if isinstance(alpha, np.ndarray):
        return np.column_stack([eta * np.cos(alpha), eta * np.sin(alpha)])
    return ca.vertcat(eta * ca.cos(alpha), eta * ca.sin(alpha))


class PitchThrottle(ControlSet):
    """``v = (alpha, throttle)``, ``u = throttle (cos alpha, sin alpha)``, alpha in [-alpha_max, alpha_max]."""

    name = "pitch"
    n_controls = 2

    def model_controls(self, v: ca.SX | ca.DM | np.ndarray) -> ca.SX | ca.DM | np.ndarray:
        if isinstance(v, np.ndarray):
            return _throttled(v[:, 0], v[:, 1])
        return _throttled(v[0], v[1])

    def decision_controls(self, u: np.ndarray) -> np.ndarray:
        return np.column_stack(_guess_pitch(u))

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        a = problem.alpha_max
        eta_lower = 0.0 if problem.coasting else 1.0
        return Phase(self.ode(), mesh, (-a, eta_lower), (a, 1.0), duration_lower=bounds[0], duration_upper=bounds[1])


class FullThrust(ControlSet):
    """``v = (alpha,)`` at full throttle: a thrust arc."""

    name = "thrust"
    n_controls = 1
    arc_kind = "thrust"

    def model_controls(self, v: ca.SX | ca.DM | np.ndarray) -> ca.SX | ca.DM | np.ndarray:
        if isinstance(v, np.ndarray):
            return _throttled(v[:, 0], np.ones_like(v[:, 0]))
        return _throttled(v[0], 1.0)

    def decision_controls(self, u: np.ndarray) -> np.ndarray:
        return _guess_pitch(u)[0][:, None]

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        a = problem.alpha_max
        return Phase(self.ode(), mesh, (-a,), (a,), duration_lower=bounds[0], duration_upper=bounds[1])


class Coast(ControlSet):
    """No control, ``u = 0``: a coast arc."""

    name = "coast"
    n_controls = 0
    arc_kind = "coast"

    def model_controls(self, v: ca.SX | ca.DM | np.ndarray) -> ca.SX | ca.DM | np.ndarray:
        if isinstance(v, np.ndarray):
            return np.zeros((v.shape[0], N_CONTROLS))
        return ca.DM.zeros(N_CONTROLS)

    def decision_controls(self, u: np.ndarray) -> np.ndarray:
        return np.zeros((u.shape[0], 0))

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        return Phase(self.ode(), mesh, duration_lower=bounds[0], duration_upper=bounds[1])


CONTROL_SETS: dict[str, type[ControlSet]] = {
    "sector": Sector, "pitch": PitchThrottle, "thrust": FullThrust, "coast": Coast,
}
"""Control sets by name; ``Collocation.control_form`` and the arc kinds are keys of this."""


def control_set(name: str) -> ControlSet:
    """The control set registered under ``name`` in :data:`CONTROL_SETS`.

    Raises
    ------
    ValueError
        For an unknown name, listing the known ones.
    """
    try:
        return CONTROL_SETS[name]()
    except KeyError:
        raise ValueError(f"control set must be one of {tuple(CONTROL_SETS)}, got {name!r}") from None


def pitch_throttle(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pitch angle [rad] and throttle of model controls ``u (n, 2)``; the pitch is NaN where the throttle is
    (numerically, <= 1e-6) zero, since the pitch of no thrust is meaningless."""
    pitch, throttle = controls_to_pitch(u)
    pitch = np.where(throttle > 1e-6, pitch, np.nan)
    return pitch, throttle

from esail_ocp.mintime import controls_huo as _controls_huo  # noqa: E402,F401  registers the huo2018 sets
