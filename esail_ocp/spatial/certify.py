"""Trust in a three-dimensional optimum: several starts, and a finer mesh.

A converged NLP is a local optimum.  :func:`solve_from_starts` solves one transfer from five guesses that
differ in flight time, departure longitude and out-of-plane thrust and keeps the shortest verified optimum;
:func:`mesh_convergence` re-solves an optimum's arc structure on meshes twice as fine at a tenth of the mesh
tolerance and reports how far t_f moved.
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
from esail_ocp.spatial.solver import DEFAULT_SPATIAL_NUMERICS, resolve_structure, solve_orbit_transfer

__all__ = ["default_starts", "MultiStart", "solve_from_starts", "mesh_convergence"]


def default_starts(problem: OrbitTransfer) -> dict[str, SpatialGuess]:
    """Five lifted spirals (:func:`~esail_ocp.spatial.guess.spiral_guess`) that differ in every free choice.

    ``(scale, departure shift [deg], out-of-plane share)`` of the guessed flight time, of the departure longitude
    (for a free departure position only) and of the perpendicular thrust given to the normal direction:
    ``spiral`` (1, 0, 0), ``long`` (1.25, 120, 0.5), ``short`` (0.85, 240, 0.8), ``opposite`` (1, 180, 0.3) and
    ``slow`` (1.5, 60, 0).
    """
    free = problem.departure_longitude is None
    choices = {"spiral": (1.0, 0.0, 0.0), "long": (1.25, 120.0, 0.5), "short": (0.85, 240.0, 0.8),
               "opposite": (1.0, 180.0, 0.3), "slow": (1.5, 60.0, 0.0)}
    return {name: spiral_guess(problem, scale=scale, start_longitude=math.radians(shift) if free else None,
                               out_of_plane=share)
            for name, (scale, shift, share) in choices.items()}


@dataclass(frozen=True)
class MultiStart:
    """The results of one transfer from several starts; ``best`` is the shortest verified one (or the first).

    ``spread_days`` is the range of t_f [d] over the verified results (NaN with fewer than two);
    :meth:`reaching` counts the verified results within a tolerance of the best.
    """

    best: OrbitTransferResult
    results: dict[str, OrbitTransferResult]

    @property
    def verified(self) -> dict[str, OrbitTransferResult]:
        """The verified results, by start."""
        return {k: r for k, r in self.results.items() if r.verified}

    def reaching(self, tolerance_days: float = 1e-3) -> int:
        """Verified results whose t_f is within ``tolerance_days`` of the best's."""
        return sum(abs(r.flight_time_days - self.best.flight_time_days) <= tolerance_days
                   for r in self.verified.values())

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
    """Re-solve ``result``'s arc structure (:func:`~esail_ocp.spatial.solver.resolve_structure`) on twice the
    phase intervals per revolution at a tenth of its mesh tolerance.

    Returns the finer result and ``|t_f(fine) - t_f|`` [d].
    """
    numerics = result.numerics if result.numerics is not None else DEFAULT_SPATIAL_NUMERICS
    heur = numerics.heuristics
    finer = dataclasses.replace(
        numerics, mesh_tolerance=numerics.mesh_tolerance / 10.0,
        heuristics=dataclasses.replace(heur, phase_intervals_per_revolution=2 * heur.phase_intervals_per_revolution))
    fine = resolve_structure(result, finer)
    return fine, abs(fine.flight_time - result.flight_time) / DAY
