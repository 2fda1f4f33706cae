"""What every thrust law of the minimum-time NLP is made of: its control sets by role, and the law base class.

A phase of the NLP flies one control set: its decision controls ``v``, their
bounds and path constraints, the model control ``u`` (Eqs. 2-4) they produce,
how a guess is mapped onto them, and the vectorised right-hand side used by the
mesh error estimate.  A :class:`ThrustLaw` is the physics of
:class:`esail_ocp.dynamics.thrust.ThrustModel` plus the sets that fly each
:class:`Role`, plus what the pipeline's reports need of it.  The coast set,
``u = 0``, is the same under every law.  All quantities are canonical (AU,
mu_sun = 1).

References
----------
Quarta & Mengali, Eqs. (1)-(4).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, ClassVar

import casadi as ca
import numpy as np

from esail_ocp.collocation.nlp import Phase, PhaseGuess
from esail_ocp.collocation.transcription import Mesh
from esail_ocp.constants import SUN_AU
from esail_ocp.dynamics.model import N_CONTROLS, N_STATES, controls_to_pitch, esail_ode
from esail_ocp.dynamics.thrust import ThrustModel

if TYPE_CHECKING:
    from esail_ocp.mintime.guess import GuessLike
    from esail_ocp.mintime.problem import Transfer

__all__ = ["P_A_C", "P_TAN_ALPHA", "Role", "ControlSet", "Coast", "ThrustLaw"]

P_A_C, P_TAN_ALPHA = 0, 1
"""Indices in the NLP parameter vector ``p`` (:meth:`ControlSet.parameters`): canonical a_c, tan(alpha_max)."""


class Role(str, enum.Enum):
    """What a phase's control set does.  The values are the law-neutral names the pipeline passes (and
    ``Collocation.control_form`` takes); the free role is named after Eq. (1)'s convex sector, the default."""

    FREE = "sector"  # free throttle: the single-phase solve
    PITCH = "pitch"  # free throttle, written as the sail pitch and the throttle
    THRUST = "thrust"  # full throttle: a thrust arc of the multi-phase solve
    COAST = "coast"  # no thrust: a coast arc
    SINGULAR = "singular"  # free throttle on one arc of the multi-phase solve: a singular arc


class ControlSet:
    """A control parametrisation of one NLP phase.

    To add one, subclass, set :attr:`name`, :attr:`n_controls` and :attr:`arc_kind`, and implement
    :meth:`model_controls` (on a CasADi column and on an ``(m, n_controls)`` array),
    :meth:`decision_controls` (its inverse, for a guess) and :meth:`phase` (the bounds and path
    constraints); then list it in its law's :attr:`ThrustLaw.sets` or :attr:`ThrustLaw.forms`.
    :meth:`ode`, :meth:`rhs` and :meth:`phase_guess` follow from these.

    Every number of the problem enters the NLP as its parameter ``p`` (so a built NLP is reused across
    problems, :class:`esail_ocp.collocation.nlp.SolverCache`): :meth:`parameters` gives its values,
    ``(a_c, tan(alpha_max))`` canonical by default; a thrust model with constants of its own raises
    :attr:`n_parameters` and appends them (the phases of one NLP share the parameter vector of its first
    phase's set).  The functions of :meth:`phase` read ``p`` rather than baking the numbers in (a baked-in
    number is still correct, but that NLP is rebuilt for every problem); bounds (control bounds, duration
    bounds) are numbers of the phase, passed at solve time.
    """

    name: ClassVar[str] = ""
    """Its name, unique over the laws of :data:`esail_ocp.mintime.controls.THRUST_LAWS`."""
    n_controls: ClassVar[int] = 0
    """Decision controls per node."""
    arc_kind: ClassVar[str | None] = None
    """The arc a phase of this set is (``"thrust"``, ``"coast"`` or ``"singular"``: a free throttle on one arc of
    the multi-phase solve), or None when its throttle is free and the arcs are detected from it
    (:func:`esail_ocp.mintime.structure.arcs_of`)."""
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
        """Sail pitch [rad] (NaN where the throttle is, to 1e-6, zero) and throttle of model controls ``u (m, 2)``
        under this set's thrust law (Eq. 1 here; a set of another law overrides it)."""
        pitch, throttle = controls_to_pitch(u)
        return np.where(throttle > 1e-6, pitch, np.nan), throttle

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


class Coast(ControlSet):
    """No control, ``u = 0``: a coast arc."""

    name = "coast"
    n_controls = 0
    arc_kind = "coast"

    def model_controls(self, v: ca.SX | ca.DM | np.ndarray) -> ca.SX | ca.DM | np.ndarray:
        return np.zeros((v.shape[0], N_CONTROLS)) if isinstance(v, np.ndarray) else ca.DM.zeros(N_CONTROLS)

    def decision_controls(self, u: np.ndarray) -> np.ndarray:
        return np.zeros((u.shape[0], 0))

    def phase(self, problem: Transfer, mesh: Mesh, bounds: tuple[float, float]) -> Phase:
        return Phase(self.ode(), mesh, duration_lower=bounds[0], duration_upper=bounds[1])


class ThrustLaw(ThrustModel):
    """A thrust law of the minimum-time problem: its physics (:class:`~esail_ocp.dynamics.thrust.ThrustModel`),
    the control sets that fly each :class:`Role`, and what the reports say of it.  A new law is a subclass in a
    module of its own that implements the physics and sets :attr:`sets`, plus one line in
    :data:`esail_ocp.mintime.controls.THRUST_LAWS`."""

    sets: ClassVar[Mapping[Role, type[ControlSet]]] = {Role.COAST: Coast}
    """The control set of each role (coast is :class:`Coast` under every law); a role left out is refused."""
    forms: ClassVar[tuple[type[ControlSet], ...]] = ()
    """Further free-throttle sets, chosen by name through ``Collocation.control_form``."""

    @property
    def plot_pitch_limit(self) -> float:
        """The sail pitch [rad] drawn as the limit in the figures: :attr:`pitch_limit` unless a law says."""
        return self.pitch_limit

    def label(self) -> str:
        """The law in a result's summary line."""
        return f"thrust model {self.name}"

    @classmethod
    def control_sets(cls) -> tuple[type[ControlSet], ...]:
        """Every set of the law, each once: by role, then the further forms."""
        return tuple(dict.fromkeys((*cls.sets.values(), *cls.forms)))

    def phase_kinds(self, kinds: Sequence[str]) -> tuple[str, ...]:
        """The names of the sets that fly ``kinds`` (roles or set names) under this law (:meth:`control_set`)."""
        return tuple(self.control_set(k).name for k in kinds)

    def control_set(self, kind: str) -> ControlSet:
        """The set that flies ``kind`` under this law: a :class:`Role` value or the name of one of its sets.

        Raises
        ------
        ValueError
            For a role or a set the law does not have, naming both.
        """
        try:
            cls = self.sets.get(Role(kind))
        except ValueError:  # not a role: the name of one of its sets
            cls = next((c for c in self.control_sets() if c.name == kind), None)
        if cls is None:
            own = tuple(c.name for c in self.control_sets())
            raise ValueError(f"control set {kind!r} is not one of thrust_model {self.name!r}'s {own}")
        return cls()

