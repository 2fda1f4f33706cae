"""Trust in a three-dimensional optimum: several starts, and a finer mesh.

A converged NLP is a local optimum.  :func:`solve_from_starts` solves one transfer from several guesses that
differ in flight time, departure longitude and out-of-plane thrust and keeps the shortest verified optimum;
:func:`mesh_convergence` re-solves an optimum on meshes twice as fine at a tenth of the mesh tolerance and
reports how far t_f moved.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

from esail_ocp.constants import DAY
from esail_ocp.mintime.problem import Collocation
from esail_ocp.spatial.guess import SpatialGuess, spiral_guess
from esail_ocp.spatial.problem import OrbitTransfer
from esail_ocp.spatial.result import OrbitTransferResult
from esail_ocp.spatial.solver import DEFAULT_SPATIAL_NUMERICS, solve_orbit_transfer

__all__ = ["default_starts", "MultiStart", "solve_from_starts", "mesh_convergence"]


def default_starts(problem: OrbitTransfer) -> dict[str, SpatialGuess]:
    """Three lifted spirals (:func:`~esail_ocp.spatial.guess.spiral_guess`) that differ in every free choice.

    ``"spiral"``: the guessed flight time, in-plane thrust; ``"long"``: 1.25 times it, half the perpendicular
    thrust out of the plane, and (for a free departure position) a departure 120 deg further on; ``"short"``:
    0.85 times it, 0.8 of the perpendicular thrust out of the plane, a departure 240 deg further on.
    """
    l0 = problem.departure_longitude
    shifted = (lambda d: None) if l0 is not None else (lambda d: math.radians(d))
    return {
        "spiral": spiral_guess(problem),
        "long": spiral_guess(problem, scale=1.25, start_longitude=shifted(120.0), out_of_plane=0.5),
        "short": spiral_guess(problem, scale=0.85, start_longitude=shifted(240.0), out_of_plane=0.8),
    }


@dataclass(frozen=True)
class MultiStart:
    """The results of one transfer from several starts; ``best`` is the shortest verified one (or the first).

    ``spread_days`` is the range of t_f [d] over the verified results (NaN with fewer than two).
    """

    best: OrbitTransferResult
    results: dict[str, OrbitTransferResult]

    @property
    def verified(self) -> dict[str, OrbitTransferResult]:
        """The verified results, by start."""
        return {k: r for k, r in self.results.items() if r.verified}

    @property
    def spread_days(self) -> float:
        """Range of t_f [d] over the verified results (NaN with fewer than two)."""
        times = [r.flight_time_days for r in self.verified.values()]
        return max(times) - min(times) if len(times) > 1 else float("nan")


def solve_from_starts(problem: OrbitTransfer, numerics: Collocation | None = None,
                      starts: dict[str, SpatialGuess] | None = None, coordinates: str = "mee",
                      log: Callable[[str], None] | None = None) -> MultiStart:
    """Solve ``problem`` from each of ``starts`` (:func:`default_starts` by default); keep the shortest verified."""
    starts = default_starts(problem) if starts is None else starts
    if not starts:
        raise ValueError("starts must name at least one guess")
    results = {name: solve_orbit_transfer(problem, numerics, guess, coordinates, log) for name, guess in starts.items()}
    verified = [r for r in results.values() if r.verified]
    best = min(verified, key=lambda r: r.flight_time) if verified else next(iter(results.values()))
    return MultiStart(best, results)


def mesh_convergence(result: OrbitTransferResult) -> tuple[OrbitTransferResult, float]:
    """Re-solve ``result`` from itself on twice the intervals per revolution at a tenth of its mesh tolerance.

    Returns the finer result and ``|t_f(fine) - t_f|`` [d].
    """
    numerics = result.numerics if result.numerics is not None else DEFAULT_SPATIAL_NUMERICS
    heur = numerics.heuristics
    finer = dataclasses.replace(
        numerics, intervals=2 * numerics.intervals, mesh_tolerance=numerics.mesh_tolerance / 10.0,
        heuristics=dataclasses.replace(heur, intervals_per_revolution=2 * heur.intervals_per_revolution,
                                       phase_intervals_per_revolution=2 * heur.phase_intervals_per_revolution))
    fine = solve_orbit_transfer(result.problem, finer, result, result.coordinates)
    return fine, abs(fine.flight_time - result.flight_time) / DAY
