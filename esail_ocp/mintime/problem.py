"""Problem and numerics definitions of the minimum-time E-sail rendezvous.

Physics and numerics are kept apart: a :class:`Transfer` says *what* is
solved (radii, characteristic acceleration, pitch limit, coasting, phasing),
a :class:`Collocation` says *how* (mesh, degree, tolerances).  Both are frozen
dataclasses that validate themselves and name the offending field and its
allowed range.

All values are SI (metres, seconds, radians).

References
----------
Quarta, A. A. and Mengali, G., "Trajectory Approximation for Low-Performance
Electric Sail with Constant Thrust Angle", Eq. (1) (pitch limit) and the
minimum-time rendezvous discussion after Fig. 3.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import asdict, dataclass, replace
from typing import Any

from esail_ocp.constants import ALPHA_MAX_DEFAULT, AU, MM_PER_S2
from esail_ocp.mintime.controls import DEFAULT_THRUST_LAW, THRUST_LAWS, ThrustLaw, free_forms
from esail_ocp.validation import IPOPT_LINEAR_SOLVERS

__all__ = ["Transfer", "Collocation", "Heuristics"]


def _finite(name: str, value: Any) -> float:
    if isinstance(value, bool):  # True is not 1 m/s^2
        raise ValueError(f"{name} must be a real number, got {value!r}")
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


def _integer(name: str, value: Any, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int,)) and not (
        isinstance(value, float) and value.is_integer()
    ):
        raise ValueError(f"{name} must be an integer in [{low}, {high}], got {value!r}")
    value = int(value)
    if not low <= value <= high:
        raise ValueError(f"{name} must be an integer in [{low}, {high}], got {value}")
    return value


@dataclass(frozen=True)
class Transfer:
    """A coplanar circle-to-circle minimum-time rendezvous of an E-sail.

    Parameters
    ----------
    name : str
        Label used in summaries and file names.
    initial_radius : float
        Radius of the circular parking orbit r_0 [m], > 0.
    target_radius : float
        Radius of the circular target orbit [m], > 0 and different from
        ``initial_radius``.  Required (the ``None`` default only keeps the
        field order of the paper: r_0 before the target).
    characteristic_acceleration : float
        a_c [m/s^2], > 0: the largest propulsive acceleration at 1 AU, Eq. (1).
    alpha_max : float
        Largest sail pitch angle [rad], in (0, pi/2); 30 deg by default
        (paper, after Eq. 1).
    coasting : bool
        Whether the thrust may be switched off (throttle in [0, 1]); if False
        the throttle is fixed to one and only the pitch angle is free.
    target_phase : float or None
        Polar angle [rad] of the target body at departure, measured like theta.
        ``None`` asks only for the target orbit (the paper's problem); a value
        asks to meet the body on its circular orbit (phased rendezvous).
    thrust_model : str
        The thrust law, a key of :data:`esail_ocp.mintime.controls.THRUST_LAWS`:
        ``"ideal"`` (Eq. 1 with ``alpha_max``, the default) or ``"huo2018"``
        (Huo, Mengali & Quarta 2018, sail pitch and tether voltage).  A field
        that is a parameter of another law only (``alpha_max``) must keep its
        default.

    Raises
    ------
    ValueError
        Naming the field and its allowed range.

    References
    ----------
    Quarta & Mengali, Eq. (1) and the minimum-time rendezvous paragraph.
    """

    name: str = "custom"
    initial_radius: float = AU
    target_radius: float | None = None
    characteristic_acceleration: float = 0.1 * MM_PER_S2
    alpha_max: float = ALPHA_MAX_DEFAULT
    coasting: bool = True
    target_phase: float | None = None
    thrust_model: str = DEFAULT_THRUST_LAW

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731
        if self.target_radius is None:
            raise ValueError("target_radius is required: radius of the target circular orbit [m], > 0")
        for field in ("initial_radius", "target_radius"):
            value = _finite(field, getattr(self, field))
            if value <= 0.0:
                raise ValueError(f"{field} must be > 0 m, got {value!r}")
            set_(field, value)
        if math.isclose(self.initial_radius, self.target_radius, rel_tol=1e-9):
            raise ValueError(
                "target_radius must differ from initial_radius "
                f"(both {self.initial_radius!r} m): nothing to transfer"
            )
        a_c = _finite("characteristic_acceleration", self.characteristic_acceleration)
        if a_c <= 0.0:
            raise ValueError(f"characteristic_acceleration must be > 0 m/s^2, got {a_c!r}")
        set_("characteristic_acceleration", a_c)
        alpha = _finite("alpha_max", self.alpha_max)
        if not 0.0 < alpha < 0.5 * math.pi:
            raise ValueError(
                f"alpha_max must be in (0, 90) deg i.e. (0, {0.5 * math.pi:.6f}) rad, "
                f"got {alpha!r} rad = {math.degrees(alpha):.6g} deg"
            )
        set_("alpha_max", alpha)
        if not isinstance(self.coasting, bool):
            raise ValueError(f"coasting must be True or False, got {self.coasting!r}")
        if self.target_phase is not None:
            set_("target_phase", _finite("target_phase", self.target_phase))
        if self.thrust_model not in THRUST_LAWS:
            raise ValueError(f"thrust_model must be one of {tuple(THRUST_LAWS)}, got {self.thrust_model!r}")
        takes = THRUST_LAWS[self.thrust_model].parameters
        for law, cls in THRUST_LAWS.items():
            for field in sorted(set(cls.parameters) - set(takes)):
                if getattr(self, field) != _FIELD_DEFAULTS[field]:
                    raise ValueError(f"{field} is a parameter of the {law!r} thrust model; thrust_model "
                                     f"{self.thrust_model!r} does not take it: leave {field} at its default, "
                                     f"got {getattr(self, field)!r}")

    @property
    def thrust(self) -> ThrustLaw:
        """The thrust law object of ``thrust_model`` with this transfer's parameters."""
        cls = THRUST_LAWS[self.thrust_model]
        return cls(**{k: getattr(self, k) for k in cls.parameters})

    @property
    def raising(self) -> bool:
        """True for an orbit raising (target outside the parking orbit)."""
        return self.target_radius > self.initial_radius

    @property
    def phased(self) -> bool:
        """True if the target body's position is prescribed (phased rendezvous)."""
        return self.target_phase is not None

    def with_overrides(self, **changes: Any) -> Transfer:
        """A copy with some fields replaced (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """Plain dictionary of the fields (JSON-serialisable)."""
        return asdict(self)


_FIELD_DEFAULTS = {f.name: f.default for f in dataclasses.fields(Transfer)}


@dataclass(frozen=True)
class Heuristics:
    """Every threshold the minimum-time pipeline decides by, each with the reason for its value.

    The pipeline of :mod:`esail_ocp.mintime.solver` reads its thresholds from
    here and nowhere else; a :class:`Collocation` carries one (the defaults) and
    the result records it with the options.

    Parameters
    ----------
    short_arc_fraction : float
        An arc shorter than this fraction of t_f may be dropped when a multi-phase re-solve fails: such an arc
        is usually a single-mesh artefact, in (0, 1).
    min_gain : float
        An inserted arc must shorten t_f by more than this fraction, else the dip of the switching function was
        noise of the costate estimate, in [0, 1).
    duration_bound_factor : float
        Upper bound of the single-phase t_f as a multiple of max(guess t_f, Eq. 5 thrust time): loose enough
        never to be active, tight enough to keep Ipopt out of absurd iterates, > 1.
    arc_freedom_relative, arc_freedom_total : float
        A multi-phase arc duration d may move by ``relative d + total t_f``: the phase meshes were sized for
        the detected durations, and an arc that grows several-fold on a coarse mesh buys a spurious gain, >= 0.
    bound_tolerance : float
        Fraction of its trust region within which a duration counts as on its bound, in (0, 1).
    warm_max_iter : int
        Ipopt iterations of a warm-started multi-phase re-solve: it converges in tens of iterations or not at all.
    continuation_max_iter : int
        Iterations of a continuation attempt: a neighbour's structure that persists re-solves in <= 21 on the
        a_c sweeps (15 % steps); failed attempts spent 26-60 at 60.
    continuation_warm_barrier : bool
        Start a continuation attempt with the warm-start barrier (``mu_init`` 1e-6, bound push 1e-9) rather
        than Ipopt's ordinary one, although the neighbour's optimum is infeasible here.  Off by default
        (``benchmarks/bench_continuation.py``): on two a_c lines of 40 per decade (Earth-Mars, Earth-Venus) it
        keeps the neighbour's structure more often (63 of 78 warm cases against 58) and cuts the Ipopt
        iterations by 23 %, with the same t_f everywhere; on three lines of the radius map (0.387, 1.524 and
        3.3 AU, 35 a_c 10.6 % apart) it cuts them by 11 % but keeps, at 3.3 AU and 0.438 mm/s^2, a 3-arc
        extremal 40.2 d slower than the 5-arc optimum the ordinary barrier's full solve finds.
    continuation_dual_limit : float
        Dual infeasibility (Ipopt's ``inf_du``) beyond which a continuation attempt is abandoned for the full
        solve.  On three a_c lines (20 and 40 per decade of Earth-Mars, 40 of Earth-Venus; 98 warm cases) every
        kept attempt stayed below 27, while the attempts whose multipliers diverged passed 1e4 by their 12th
        iteration and, had they run on to ``continuation_max_iter``, spent 2.0-2.4 s in MUMPS on
        ill-conditioned KKT matrices (0.05-0.1 s for an ordinary attempt; ``benchmarks/bench_continuation.py``
        compares runs without it).
    continuation_after_fallback : bool
        Try a neighbour's arc structure even when the neighbour's own continuation attempt failed (its stages
        show a ``warm phases`` solve followed by the full pipeline).  On by default.  Off, such a case runs
        the full pipeline from the same guess without the attempt (structure changes come in runs, so the
        attempt mostly fails): about 5 % faster on the lines of ``benchmarks/bench_continuation.py``, with
        the same t_f there, but on the shipped radius map two far cells (4.149 AU at 0.2221 mm/s^2, 4.645 AU
        at 0.3317 mm/s^2) then landed on local optima 100 and 136 d longer than the attempt finds.
    continuation_recentres : int
        Re-centrings of a continuation attempt that converges with an arc on its trust-region bound: the arcs
        of a neighbour move by more than the trust region.
    structure_retries : int
        Short arcs dropped (one per retry) after a failed multi-phase re-solve.
    max_insertions : int
        Rounds of inserting the arcs the switching function asks for.
    max_collapses : int
        Re-meshes after vanished arcs that do not count against ``Collocation.phase_refinements``.
    long_spiral_revolutions, long_spiral_mu_init : float
        The first mesh of a guess with at least ``long_spiral_revolutions`` revolutions starts Ipopt's barrier
        at ``long_spiral_mu_init`` instead of Ipopt's 0.1: the analytic spiral of a long transfer is close
        to its optimum, and the ordinary barrier spends most of its iterations walking back to it.  Measured
        (``benchmarks/bench_revolutions.py --barrier``): at 9.7-44 revolutions the first mesh took 36-45
        iterations instead of 79-146, to the same t_f; below 5 revolutions the effect is mixed (Earth-Mars
        at 0.1 mm/s^2: 108 instead of 64), so short transfers keep the ordinary barrier, and so does the
        straight-line guess beyond Eq. (13)'s critical angular momentum, which is far from the optimum (a_c =
        0.3 mm/s^2 to 5.2 AU at 10 deg failed to verify with it).  Revolutions > 0, mu in (0, 1].
    intervals_per_revolution : int
        Least first-mesh intervals per revolution of the guess: a coarse first mesh of a many-revolution
        transfer wastes Ipopt iterations (Earth-Mars, 3.4 rev, is unaffected).
    phase_intervals_per_revolution : int
        The same for the multi-phase re-solve, whose arcs carry the whole accuracy.
    max_arcs : int
        More arcs than this means a chattering or singular throttle, not bang-coast: no multi-phase re-solve.
    throttle_on : float
        Throttle above which a node is on a thrust arc (the bang-coast throttle is 0 or 1), in (0, 1).
    switching_clear : float
        ``|S| / max|S|`` below which a node sits at a switch and the sign of S is not read, in [0, 1).
    insertion_threshold : float
        ``S / max|S|`` of the wrong sign beyond which an arc is inserted: above the noise of the LGR costate
        estimate (``|H + 1|`` ~ 1e-4), in (0, 1).
    vanished_arc_fraction : float
        A phase shorter than this fraction of t_f is an arc the re-solve shrank to nothing, in [0, 1).

    Raises
    ------
    ValueError
        Naming the field and its allowed range.
    """

    short_arc_fraction: float = 0.02
    min_gain: float = 1e-8
    duration_bound_factor: float = 20.0
    arc_freedom_relative: float = 0.25
    arc_freedom_total: float = 0.02
    bound_tolerance: float = 1e-6
    warm_max_iter: int = 400
    continuation_max_iter: int = 30
    continuation_warm_barrier: bool = False
    continuation_dual_limit: float = 1e4
    continuation_after_fallback: bool = True
    continuation_recentres: int = 2
    structure_retries: int = 2
    max_insertions: int = 2
    max_collapses: int = 4
    long_spiral_revolutions: float = 5.0
    long_spiral_mu_init: float = 1e-3
    intervals_per_revolution: int = 6
    phase_intervals_per_revolution: int = 12
    max_arcs: int = 100
    throttle_on: float = 0.5
    switching_clear: float = 1e-3
    insertion_threshold: float = 2e-4
    vanished_arc_fraction: float = 1e-9

    def __post_init__(self) -> None:
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731
        for name in ("continuation_warm_barrier", "continuation_after_fallback"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be True or False, got {getattr(self, name)!r}")
        for name, (low, high) in _HEURISTIC_COUNTS.items():
            set_(name, _integer(name, getattr(self, name), low, high))
        for name, (low, low_open, high, high_open) in _HEURISTIC_REALS.items():
            value = _finite(name, getattr(self, name))
            if (value <= low if low_open else value < low) or (value >= high if high_open else value > high):
                raise ValueError(f"{name} must be in {'(' if low_open else '['}{low}, {high}{')' if high_open else ']'}"
                                 f", got {value!r}")
            set_(name, value)

    def to_dict(self) -> dict[str, Any]:
        """Plain dictionary of the fields (JSON-serialisable)."""
        return asdict(self)


_HEURISTIC_COUNTS = {"warm_max_iter": (1, 100000), "continuation_max_iter": (1, 100000),
                     "continuation_recentres": (0, 100), "structure_retries": (0, 100), "max_insertions": (0, 100),
                     "max_collapses": (0, 100), "intervals_per_revolution": (0, 1000),
                     "phase_intervals_per_revolution": (0, 1000), "max_arcs": (1, 100000)}
_HEURISTIC_REALS = {  # name: (low, low open, high, high open)
    "short_arc_fraction": (0.0, True, 1.0, True), "min_gain": (0.0, False, 1.0, True),
    "duration_bound_factor": (1.0, True, math.inf, True), "arc_freedom_relative": (0.0, False, math.inf, True),
    "arc_freedom_total": (0.0, False, math.inf, True), "continuation_dual_limit": (0.0, True, math.inf, True),
    "bound_tolerance": (0.0, True, 1.0, True),
    "throttle_on": (0.0, True, 1.0, True), "switching_clear": (0.0, False, 1.0, True),
    "insertion_threshold": (0.0, True, 1.0, True), "vanished_arc_fraction": (0.0, False, 1.0, True),
    "long_spiral_revolutions": (0.0, True, math.inf, True), "long_spiral_mu_init": (0.0, True, 1.0, False),
}


@dataclass(frozen=True)
class Collocation:
    """Numerical options of the minimum-time solver.

    Parameters
    ----------
    intervals : int
        Number of mesh intervals of the first (uniform) mesh, in [2, 2000];
        the solver raises it to 6 per revolution of the initial guess.
    degree : int
        Legendre-Gauss-Radau points per interval, in [1, 12].
    mesh_tolerance : float
        Target of the relative per-interval error estimate, in (0, 1).
    max_refinements : int
        Largest number of mesh refinements of the single-phase solve, in [0, 20].
    phase_refinements : int
        Largest number of mesh refinements of the multi-phase re-solve, in [0, 20].
    ipopt_tol : float
        Ipopt ``tol``, in (0, 1e-2].
    max_iterations : int
        Ipopt ``max_iter`` per solve, in [1, 100000].
    refine_structure : bool
        After the mesh refinement, detect the thrust/coast arcs and re-solve
        with one phase per arc and free switch times.
    phase_intervals : int
        Intervals of the multi-phase solve (shared among the arcs by duration),
        in [2, 2000]; raised to 12 per revolution.
    control_form : str
        The single-phase control set: ``"sector"`` (the law's free-throttle set; under Eq. (1) the convex
        acceleration-vector sector), ``"pitch"`` (pitch angle and throttle) or a free-throttle set by name
        (:func:`esail_ocp.mintime.controls.free_forms`).
    verify_tolerance : float
        Largest accepted final radius miss of the re-integration [m], > 0; the
        radial-velocity and angular-momentum tolerances are the equivalent
        canonical values (same fraction of the 1 AU units).
    linear_solver : str
        Ipopt linear solver (``"mumps"`` is always available).
    verbose : bool
        Let Ipopt print its iterations.
    heuristics : Heuristics
        The thresholds of the pipeline (a dictionary of its fields is accepted).

    Raises
    ------
    ValueError
        Naming the field and its allowed range.
    """

    intervals: int = 40
    degree: int = 4
    mesh_tolerance: float = 1e-7
    max_refinements: int = 1
    phase_refinements: int = 3
    ipopt_tol: float = 1e-10
    max_iterations: int = 3000
    refine_structure: bool = True
    phase_intervals: int = 60
    control_form: str = "sector"
    verify_tolerance: float = 1e-6 * AU
    linear_solver: str = "mumps"
    verbose: bool = False
    heuristics: Heuristics = dataclasses.field(default_factory=Heuristics)

    def __post_init__(self) -> None:
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731
        if isinstance(self.heuristics, dict):  # from to_dict() or a JSON record
            set_("heuristics", Heuristics(**self.heuristics))
        if not isinstance(self.heuristics, Heuristics):
            raise ValueError(f"heuristics must be an esail_ocp.mintime.problem.Heuristics, "
                             f"got {type(self.heuristics).__name__}")
        set_("intervals", _integer("intervals", self.intervals, 2, 2000))
        set_("degree", _integer("degree", self.degree, 1, 12))
        set_("max_refinements", _integer("max_refinements", self.max_refinements, 0, 20))
        set_("phase_refinements", _integer("phase_refinements", self.phase_refinements, 0, 20))
        set_("max_iterations", _integer("max_iterations", self.max_iterations, 1, 100000))
        set_("phase_intervals", _integer("phase_intervals", self.phase_intervals, 2, 2000))
        tol = _finite("mesh_tolerance", self.mesh_tolerance)
        if not 0.0 < tol < 1.0:
            raise ValueError(f"mesh_tolerance must be in (0, 1), got {tol!r}")
        set_("mesh_tolerance", tol)
        tol = _finite("ipopt_tol", self.ipopt_tol)
        if not 0.0 < tol <= 1e-2:
            raise ValueError(f"ipopt_tol must be in (0, 1e-2], got {tol!r}")
        set_("ipopt_tol", tol)
        tol = _finite("verify_tolerance", self.verify_tolerance)
        if tol <= 0.0:
            raise ValueError(f"verify_tolerance must be > 0 m, got {tol!r}")
        set_("verify_tolerance", tol)
        forms = free_forms()
        if self.control_form not in forms:
            raise ValueError(f"control_form must be one of {forms}, got {self.control_form!r}")
        for field in ("refine_structure", "verbose"):
            if not isinstance(getattr(self, field), bool):
                raise ValueError(f"{field} must be True or False, got {getattr(self, field)!r}")
        if self.linear_solver not in IPOPT_LINEAR_SOLVERS:
            raise ValueError(f"linear_solver must be one of Ipopt's {IPOPT_LINEAR_SOLVERS}, got {self.linear_solver!r}")

    def with_overrides(self, **changes: Any) -> Collocation:
        """A copy with some fields replaced (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """Plain dictionary of the fields (JSON-serialisable)."""
        return asdict(self)
