"""The flat record of one minimum-time result: one schema for ``esail-ocp solve`` and the study tables.

:data:`RESULT_COLUMNS` names every scalar a result is reported by (units in
the names) with a one-line description; :func:`result_record` fills them from
a result but for the constant-pitch group, a propagation that
:func:`constant_pitch_comparison` computes when called.  The CLI writes both
(``<name>_record.json``); a study case record (:func:`esail_ocp.studies.records.case_record`)
is both plus the study's own columns (case identity, continuation, provenance).

The record reads its result by attribute name only (``flight_time``,
``verification.miss_radius``, ...), with NaN or None for what a result lacks,
so that any object shaped like :class:`~esail_ocp.mintime.result.MinTimeResult`
(a test fake, another solver) gives a record; it never imports the studies.

References
----------
Quarta & Mengali, "Trajectory Approximation for Low-Performance Electric Sail
with Constant Thrust Angle": Eq. (5) (thrust time of a bang-coast optimum),
Eqs. (5)-(6) (constant-pitch flight time to a radius) and the flyby times of
"Numerical Simulations".
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from functools import lru_cache
from typing import Any

from esail_ocp.constants import AU, DAY, MM_PER_S2

__all__ = ["RESULT_COLUMNS", "constant_pitch_comparison", "eq5_holds", "problem_record", "result_record"]

RESULT_COLUMNS: dict[str, str] = {
    # the problem solved
    "problem": "name of the transfer",
    "initial_radius_au": "r_0, radius of the departure circle [AU]",
    "target_radius_au": "r_f, radius of the target circle [AU]",
    "a_c_mm_s2": "characteristic acceleration a_c [mm/s^2], Eq. (1)",
    "alpha_max_deg": "largest pitch angle alpha_max [deg]",
    "target_phase_deg": "target body's polar angle at departure [deg]; empty for a circle-to-circle transfer",
    "coasting": "whether the throttle may switch off (false: thrust all the time)",
    # outcome
    "status": "'ok', 'failed' (Ipopt did not converge), 'unverified' (the re-integration misses the target) "
              "or, in a study, 'error' (the solver raised)",
    "reason": "why the status is not 'ok' (empty when it is)",
    "solver_status": "Ipopt's return status of the last solve",
    # minimum-time optimum
    "t_f_days": "minimum flight time t_f [days]",
    "thrust_time_days": "total time on thrust arcs [days]",
    "thrust_time_eq5_days": "thrust time of Eq. (5), circle to circle at |alpha| = alpha_max [days]",
    "thrust_ratio_eq5": "thrust time over the Eq. (5) thrust time (1 on a bang-coast optimum at the pitch limit)",
    "coast_fraction": "1 - thrust time / t_f",
    "coast_arcs": "number of coast arcs",
    "switch_times_days": "interior arc boundaries [days] (';'-separated in a CSV)",
    "revolutions": "(theta_f - theta_0) / 2 pi",
    "singular_arcs": "number of singular arcs (interior throttle; a departure from bang-coast, so Eq. (5) fails)",
    "singular_time_days": "total time on singular arcs [days]",
    # constant pitch alpha = +-alpha_max to the target radius: Eqs. (5)-(6) against propagation
    "pitch_angle_deg": "the constant pitch +-alpha_max, signed by the transfer (raising or lowering) [deg]",
    "t_constant_pitch_analytic_days": "flight time to the target radius at constant pitch, Eqs. (5)-(6) [days]",
    "t_constant_pitch_numerical_days": "the same by propagation of Eqs. (2)-(4) to the first crossing [days]",
    "constant_pitch_relative_error": "(analytic - numerical) / numerical constant-pitch flight time",
    "constant_pitch_note": "why a constant-pitch value is missing (empty otherwise)",
    # re-integration of the optimum
    "verification_ok": "the re-integrated trajectory meets the target within the tolerances",
    "miss_radius_m": "|r(t_f) - r_f| of the re-integration [m]",
    "miss_radial_velocity_m_s": "|r_dot(t_f)| of the re-integration [m/s]",
    "miss_angular_momentum_m2_s": "|h(t_f) - sqrt(mu r_f)| of the re-integration [m^2/s]",
    # cost
    "iterations": "Ipopt iterations over all solves",
    "wall_time_s": "wall-clock time of the solve [s] (depends on the machine's load)",
}
"""Columns of the record of one result, in order, with a one-line description each; units in the names."""


def eq5_holds(record: Mapping[str, Any], tolerance: float) -> bool | None:
    """Whether Eq. (5) holds for the record of a verified optimum: ``|thrust_ratio_eq5 - 1| <= tolerance`` on a
    bang-coast optimum; a singular arc is a departure from bang-coast, so it fails there.  None when the ratio
    is not a finite number (or a record of another form: ``singular_arcs`` missing is read as none)."""
    ratio = record.get("thrust_ratio_eq5")
    if isinstance(ratio, str):
        try:
            ratio = float(ratio)
        except ValueError:
            return None
    if not isinstance(ratio, (int, float)) or not math.isfinite(ratio):
        return None
    singular = record.get("singular_arcs") or 0
    return abs(ratio - 1.0) <= tolerance and not int(float(singular))


def _label(value: float) -> float:
    """A parameter in display units without the last-bit noise of the conversion (0.06116, not 0.06116000000000001)."""
    return float(f"{value:.12g}")


def _get(obj: Any, name: str, default: Any = math.nan) -> Any:
    value = getattr(obj, name, default)
    return default if value is None else value


def _direction(problem: Any) -> float:
    return 1.0 if problem.target_radius > problem.initial_radius else -1.0


@lru_cache(maxsize=4096)
def _constant_pitch(a_c: float, pitch: float, r0: float, rf: float, alpha_max: float) -> tuple[float, float, str]:
    notes = []
    analytic = math.nan
    try:
        from esail_ocp.dynamics.analytic import flight_time_to_radius

        analytic = float(flight_time_to_radius(rf, a_c, pitch, initial_radius=r0, alpha_max=alpha_max))
    except Exception as exc:  # beyond Eq. (13)'s t*
        notes.append(f"analytic: {type(exc).__name__}: {exc}")
    numerical = math.nan
    try:
        from esail_ocp.dynamics.propagate import flyby_time

        numerical = flyby_time(rf, a_c, pitch, initial_radius=r0)
    except Exception as exc:
        notes.append(f"propagation: {type(exc).__name__}: {exc}")
    return analytic, numerical, "; ".join(notes)


def constant_pitch_comparison(problem: Any) -> dict[str, Any]:
    """Flight time to the target radius at constant pitch alpha = +-alpha_max.

    The sign of the pitch follows the transfer (raising or lowering).  The
    analytic value inverts Eqs. (5)-(6); the numerical one propagates
    Eqs. (2)-(4) to the first crossing of the target radius.  Cached per
    problem physics, so that a study pays each propagation once.

    Returns
    -------
    dict
        ``pitch_angle_deg``, ``t_constant_pitch_analytic_days``,
        ``t_constant_pitch_numerical_days``, ``constant_pitch_relative_error``
        ((analytic - numerical) / numerical) and ``constant_pitch_note`` (why a
        value is missing, empty otherwise).

    References
    ----------
    Quarta & Mengali, Eqs. (5)-(6); flyby times of "Numerical Simulations"
    (Mars: 1521 days analytic, 1603 days numerical).
    """
    law = problem.thrust  # the Eq. (1) sail equivalent to the law's best constant pitch (Eq. 1's: itself)
    pitch = _direction(problem) * law.best_pitch
    a_c, cone = (float(v) for v in law.equivalent_constant_pitch(pitch, problem.characteristic_acceleration))
    limit = abs(cone)
    analytic, numerical, note = _constant_pitch(a_c, cone, problem.initial_radius, problem.target_radius, limit)
    return {
        "pitch_angle_deg": math.degrees(pitch),
        "t_constant_pitch_analytic_days": analytic / DAY,
        "t_constant_pitch_numerical_days": numerical / DAY,
        "constant_pitch_relative_error": (analytic - numerical) / numerical,
        "constant_pitch_note": note,
    }


def problem_record(problem: Any) -> dict[str, Any]:
    """Every column of :data:`RESULT_COLUMNS`: the problem's filled in, the solve's and the constant pitch's None.

    The record of a case whose solver gave no result at all.
    """
    p = problem
    record: dict[str, Any] = dict.fromkeys(RESULT_COLUMNS)
    record.update(
        problem=p.name, initial_radius_au=_label(p.initial_radius / AU), target_radius_au=_label(p.target_radius / AU),
        a_c_mm_s2=_label(p.characteristic_acceleration / MM_PER_S2), alpha_max_deg=_label(math.degrees(p.alpha_max)),
        target_phase_deg=None if p.target_phase is None else _label(math.degrees(p.target_phase)),
        coasting=bool(p.coasting),
    )
    return record


def _status(result: Any) -> tuple[str, str]:
    verification = getattr(result, "verification", None)
    if not bool(_get(result, "success", False)):
        return "failed", str(_get(result, "message", "solver did not converge"))
    if verification is None:
        return "unverified", "no verification"
    if not bool(_get(verification, "ok", False)):
        return "unverified", str(_get(verification, "message", "not verified"))
    return "ok", ""


def result_record(result: Any, problem: Any = None) -> dict[str, Any]:
    """The flat record of one result: the keys of :data:`RESULT_COLUMNS`, in order, the constant pitch's None.

    Parameters
    ----------
    result : MinTimeResult or alike
        Read by attribute name; a missing attribute gives NaN (None for counts).
    problem : Transfer, optional
        The problem solved; ``result.problem`` by default.

    Returns
    -------
    dict
        Plain Python scalars (float, int, bool, str, None) and one list
        (``switch_times_days``); days, AU, mm/s^2 and deg where the key says so.
    """
    record = problem_record(result.problem if problem is None else problem)
    verification = getattr(result, "verification", None)
    status, reason = _status(result)
    t_f = float(_get(result, "flight_time"))
    thrust = float(_get(result, "thrust_time"))
    eq5 = float(_get(result, "thrust_time_eq5"))
    iterations = _get(result, "iterations", None)
    coast_arcs = _get(result, "coast_arcs", None)
    singular_arcs = _get(result, "singular_arcs", 0)
    record.update(
        status=status, reason=reason, solver_status=str(_get(result, "status", "")),
        t_f_days=t_f / DAY, thrust_time_days=thrust / DAY, thrust_time_eq5_days=eq5 / DAY,
        thrust_ratio_eq5=thrust / eq5 if eq5 else math.nan,
        coast_fraction=1.0 - thrust / t_f if t_f else math.nan,
        coast_arcs=None if coast_arcs is None else int(coast_arcs),
        singular_arcs=int(singular_arcs), singular_time_days=float(_get(result, "singular_time", 0.0)) / DAY,
        switch_times_days=[float(t) / DAY for t in _get(result, "switch_times", ())],
        revolutions=float(_get(result, "revolutions")),
        verification_ok=verification is not None and bool(_get(verification, "ok", False)),
        miss_radius_m=float(_get(verification, "miss_radius")),
        miss_radial_velocity_m_s=float(_get(verification, "miss_radial_velocity")),
        miss_angular_momentum_m2_s=float(_get(verification, "miss_angular_momentum")),
        iterations=None if iterations is None else int(iterations),
        wall_time_s=float(_get(result, "wall_time")),
    )
    return record
