"""The best departure date in a window: the rendezvous solved at sampled dates, then the best bracket narrowed.

The flight time of a rendezvous against its departure date is a sequence of smooth branches (one per phasing
revolution) that cross, so a single NLP with the date free would find the local optimum of the branch its
guess is on.  :func:`best_departure` samples the window instead (each date warm-started from the previous one
and solved cold from the phase-matched starts, the shorter verified optimum kept), then narrows the bracket
about the best sampled date by golden-section steps, each solve warm-started from the best one found.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from esail_ocp.ephemeris import iso_date
from esail_ocp.mintime.problem import Collocation
from esail_ocp.rendezvous.problem import Rendezvous
from esail_ocp.rendezvous.result import RendezvousResult
from esail_ocp.rendezvous.solver import shifted_guess, solve_rendezvous
from esail_ocp.validation import Int, Real

__all__ = ["DepartureWindow", "best_departure"]

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


@dataclass(frozen=True)
class DepartureWindow:
    """What :func:`best_departure` found.

    Attributes
    ----------
    best : RendezvousResult
        The shortest verified rendezvous found in the window (its problem's ``departure_date`` the best date).
    samples : tuple of RendezvousResult
        Every solve, sampled dates then the golden-section steps, in the order solved.
    """

    best: RendezvousResult
    samples: tuple[RendezvousResult, ...]

    def table(self) -> list[tuple[str, float, bool]]:
        """``(departure date, t_f [d], verified)`` of every solve, by date."""
        rows = [(r.departure_date, r.flight_time_days, r.verified) for r in self.samples]
        return sorted(rows)

    def summary(self) -> str:
        """One line per solve, then the best."""
        lines = [f"  {d}: t_f = {t:.3f} d{'' if ok else ' (not verified)'}" for d, t, ok in self.table()]
        return "\n".join([f"departure window: {len(self.samples)} solves", *lines,
                          f"best: depart {self.best.departure_date}, arrive {self.best.arrival_date}, "
                          f"t_f = {self.best.flight_time_days:.3f} d"])


def _solve(problem: Rendezvous, numerics, warm: RendezvousResult | None, starts: int,
           log: Callable[[str], None]) -> RendezvousResult:
    """Warm from ``warm`` (turned to this date) and cold from ``starts`` phase-matched spirals; the shorter
    verified one."""
    results = [solve_rendezvous(problem, numerics, starts=starts)] if starts else []
    if warm is not None and warm.success:
        results.append(solve_rendezvous(problem, numerics, guess=shifted_guess(warm, problem)))
    best = min(results, key=lambda r: (not r.verified, r.flight_time if math.isfinite(r.flight_time) else math.inf))
    log(f"  {problem.departure_date}: t_f = {best.flight_time_days:.3f} d"
        + ("" if best.verified else f" (not verified: {best.message})"))
    return best


def best_departure(problem: Rendezvous, window_days: float, step_days: float = 30.0,
                   tolerance_days: float = 1.0, numerics: Collocation | None = None, starts: int = 2,
                   log: Callable[[str], None] | None = None) -> DepartureWindow:
    """The departure date in ``[problem.departure_date, + window_days]`` of the shortest verified rendezvous.

    Parameters
    ----------
    problem : Rendezvous
        Its ``departure_date`` opens the window.
    window_days : float
        Length of the window [d], in (0, 4000].
    step_days : float
        Spacing of the sampled dates [d], in (0, window_days].
    tolerance_days : float
        The golden-section steps stop when the bracket about the best date is narrower than this [d], > 0.
    numerics : Collocation, optional
        As :func:`~esail_ocp.rendezvous.solve_rendezvous`.
    starts : int
        Phase-matched starts of each cold solve, >= 1.
    log : callable, optional
        One line per date.

    Returns
    -------
    DepartureWindow

    Raises
    ------
    ValueError
        Naming the parameter: a window or step outside its range, a window that leaves the ephemeris; or when
        no sampled date gives a verified rendezvous (every sample is in the message).
    """
    window_days = Real(0.0, 4000.0, "d", lo_open=True).scalar("window_days", window_days)
    step_days = Real(0.0, window_days, "d", lo_open=True).scalar("step_days", step_days)
    tolerance_days = Real(0.0, unit="d", lo_open=True).scalar("tolerance_days", tolerance_days)
    starts = Int(1, 10).check("starts", starts)
    if not isinstance(problem, Rendezvous):
        raise TypeError(f"problem must be a Rendezvous, got {type(problem).__name__}")
    first = problem.departure_jd
    for body in (problem.departure, problem.target):
        body.check_dates("the window's end (departure_date + window_days)", first + window_days)
    log = log or (lambda line: None)
    n = int(math.floor(window_days / step_days + 1e-9)) + 1
    offsets = np.linspace(0.0, step_days * (n - 1), n)
    if window_days - offsets[-1] > 1e-6:
        offsets = np.append(offsets, window_days)

    def at(offset: float) -> Rendezvous:
        return problem.with_overrides(departure_date=iso_date(first + offset, "minute"))

    samples: list[RendezvousResult] = []
    warm = None
    for offset in offsets:
        warm = _solve(at(float(offset)), numerics, warm, starts, log)
        samples.append(warm)
    verified = [k for k, r in enumerate(samples) if r.verified]
    if not verified:
        raise ValueError("no departure date of the window gives a verified rendezvous: "
                         + "; ".join(f"{r.departure_date}: {r.message}" for r in samples))
    k = min(verified, key=lambda i: samples[i].flight_time)
    best = samples[k]
    lo = offsets[max(k - 1, 0)]
    hi = offsets[min(k + 1, len(offsets) - 1)]
    known = {float(offsets[i]): samples[i] for i in range(len(offsets))}

    def value(offset: float) -> RendezvousResult:
        nonlocal best
        if offset not in known:
            known[offset] = _solve(at(offset), numerics, best, 0, log)
            samples.append(known[offset])
        r = known[offset]
        if r.verified and r.flight_time < best.flight_time:
            best = r
        return r

    def t_f(offset: float) -> float:
        r = value(offset)
        return r.flight_time if r.verified else math.inf

    a, b = lo + (1.0 - _GOLDEN) * (hi - lo), lo + _GOLDEN * (hi - lo)
    fa, fb = t_f(a), t_f(b)
    while hi - lo > tolerance_days:
        if fa <= fb:
            hi, b, fb = b, a, fa
            a = lo + (1.0 - _GOLDEN) * (hi - lo)
            fa = t_f(a)
        else:
            lo, a, fa = a, b, fb
            b = lo + _GOLDEN * (hi - lo)
            fb = t_f(b)
    return DepartureWindow(best, tuple(samples))
