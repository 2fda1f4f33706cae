"""Initial guesses of the minimum-time NLP: the analytic constant-pitch spiral and a crude linear one.

References
----------
Quarta & Mengali, Eqs. (5)-(10) (the spiral) and Eq. (5) with h = sqrt(mu r)
(the circle-to-circle thrust time).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Protocol

import numpy as np

from esail_ocp.constants import SUN_AU
from esail_ocp.dynamics import analytic
from esail_ocp.mintime.problem import Transfer

__all__ = ["InitialGuess", "analytic_guess", "linear_guess", "eq5_thrust_time", "time_scaled", "GuessLike"]


def eq5_thrust_time(problem: Transfer) -> float:
    """Thrust time of the circle-to-circle transfer from Eq. (5), h = sqrt(mu r), at the thrust law's best
    constant sail pitch (:meth:`~esail_ocp.dynamics.thrust.ThrustModel.best_pitch_thrust_time`) [s]."""
    return float(problem.thrust.best_pitch_thrust_time(problem.initial_radius, problem.target_radius,
                                                       problem.characteristic_acceleration))


def _best_pitch(problem: Transfer) -> float:
    """The law's best constant sail pitch, signed by the transfer (negative for a lowering)."""
    return (1.0 if problem.raising else -1.0) * problem.thrust.best_pitch


class GuessLike(Protocol):
    """Anything a solve can start from: SI node times ``t`` [s], ``states (n, 4)`` and ``controls (n, 2)``."""

    t: np.ndarray
    states: np.ndarray
    controls: np.ndarray


@dataclass(frozen=True)
class InitialGuess:
    """A guessed trajectory (SI): times ``t`` [s], ``states (n, 4)``, ``controls (n, 2)`` = (u_r, u_theta).

    Any object with these three attributes works as a guess, in particular a
    :class:`~esail_ocp.mintime.result.MinTimeResult` (warm start).
    """

    t: np.ndarray
    states: np.ndarray
    controls: np.ndarray

    @property
    def flight_time(self) -> float:
        """Last time of the guess [s]."""
        return float(self.t[-1])


def analytic_guess(problem: Transfer, flight_time: float | None = None, samples: int = 400) -> InitialGuess:
    """The constant-pitch spiral of Eqs. (5)-(10), stretched to ``flight_time``.

    The spiral at ``alpha = +alpha_max`` (raising) or ``-alpha_max`` (lowering)
    reaches the target angular momentum after the Eq. (5) thrust time T5;
    for a longer ``flight_time`` the spiral is slowed down uniformly with a
    throttle ``T5 / flight_time`` (so Eq. 4 still holds on average).  A target beyond t* of Eq. (13),
    where the spiral has no real radius, raises :class:`~esail_ocp.dynamics.analytic.BeyondCriticalTime`.

    Parameters
    ----------
    problem : Transfer
    flight_time : float, optional
        Guessed t_f [s]; T5 by default.
    samples : int
        Number of samples of the guess.

    References
    ----------
    Quarta & Mengali, Eqs. (5), (6), (10) and Fig. 2.
    """
    a_c, alpha = (float(v) for v in problem.thrust.equivalent_constant_pitch(
        _best_pitch(problem), problem.characteristic_acceleration))  # (a_c, +-alpha_max) under Eq. (1)
    t5 = eq5_thrust_time(problem)
    t_f = t5 if flight_time is None else float(flight_time)
    if not t_f > 0:
        raise ValueError(f"flight_time must be > 0 s, got {flight_time!r}")
    s = np.linspace(0.0, 1.0, samples)
    spiral = analytic.analytic_trajectory(s * t5, a_c, alpha, problem.initial_radius, alpha_max=abs(alpha))
    throttle = min(1.0, t5 / t_f)
    states = np.column_stack([spiral.r, spiral.theta, spiral.r_dot * (t5 / t_f), spiral.h])
    controls = np.tile(problem.thrust.acceleration(_best_pitch(problem), throttle), (samples, 1))
    return InitialGuess(s * t_f, states, controls)


def linear_guess(problem: Transfer, flight_time: float, revolutions: float | None = None,
                 samples: int = 50) -> InitialGuess:
    """A crude guess: r and theta linear in time, circular speed, constant pitch.

    ``revolutions`` defaults to the mean of the two circular mean motions
    times ``flight_time``.
    """
    t = np.linspace(0.0, float(flight_time), samples)
    s = t / t[-1]
    r0, rf = problem.initial_radius, problem.target_radius
    if revolutions is None:
        n_mean = 0.5 * (math.sqrt(SUN_AU.mu / r0**3) + math.sqrt(SUN_AU.mu / rf**3))
        revolutions = n_mean * flight_time / (2.0 * math.pi)
    r = r0 + (rf - r0) * s
    states = np.column_stack([r, 2.0 * math.pi * revolutions * s, np.full_like(s, (rf - r0) / t[-1]),
                              np.sqrt(SUN_AU.mu * r)])
    controls = np.tile(problem.thrust.acceleration(_best_pitch(problem)), (samples, 1))
    return InitialGuess(t, states, controls)


def time_scaled(guess: GuessLike, problem: Transfer) -> GuessLike:
    """A neighbour's result (another a_c) stretched in time by the ratio of the Eq. (5) thrust times.

    ``guess`` is a converged :class:`~esail_ocp.mintime.result.MinTimeResult` (or
    anything with ``t``, ``states``, ``controls``, ``arcs`` and ``problem``); it is
    returned unchanged if it solved ``problem`` itself or the ratio is undefined.

    Eq. (5)'s thrust time is inversely proportional to a_c, so this is exact
    for the total thrust time of a bang-coast optimum at |alpha| = alpha_max
    and only a first guess for the coast arcs.  ``r_dot`` is scaled with it.
    """
    old = getattr(guess, "problem", None)
    if not isinstance(old, Transfer) or old == problem:
        return guess
    ratio = eq5_thrust_time(problem) / eq5_thrust_time(old)  # both validated transfers: no error to catch
    if not (math.isfinite(ratio) and ratio > 0.0):
        return guess
    states = np.array(guess.states, dtype=float)
    states[:, 2] /= ratio
    arcs = tuple(dataclasses.replace(a, start=a.start * ratio, end=a.end * ratio) for a in guess.arcs)
    return SimpleNamespace(t=np.asarray(guess.t, dtype=float) * ratio, states=states, controls=guess.controls,
                           arcs=arcs, success=True, problem=old)
