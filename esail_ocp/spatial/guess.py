"""Initial guesses of the three-dimensional NLP: the planar spiral lifted to the changing orbit.

The guess flies the departure orbit's elements into the target's linearly in the angular momentum
``h = sqrt(p)`` (a transverse thrust ``a_c sin(alpha_max)`` changes h at a constant rate, Eq. (4), whatever
the orbit), the other four elements linearly in time, and the true longitude by the Kepler rate of the
interpolated orbit.  Its flight time is that rate's thrust time with the plane and eccentricity changes
added in quadrature (:func:`guess_flight_time`).  All quantities are canonical (AU, mu_sun = 1).

References
----------
Quarta & Mengali, Eqs. (4)-(5) (h changes at the rate a_c sin(alpha) under a constant pitch).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from esail_ocp.constants import SUN_AU
from esail_ocp.spatial.problem import OrbitTransfer

__all__ = ["SpatialGuess", "guess_flight_time", "spiral_guess", "orbit_change"]


@dataclass(frozen=True)
class SpatialGuess:
    """A guessed trajectory, canonical: times ``t (n,)``, equinoctial states ``states (n, 6)``, controls
    ``controls (n, 3)`` = (u_r, u_t, u_n)."""

    t: np.ndarray
    states: np.ndarray
    controls: np.ndarray

    @property
    def flight_time(self) -> float:
        """Last time of the guess (canonical)."""
        return float(self.t[-1])


def orbit_change(problem: OrbitTransfer) -> tuple[float, float, float]:
    """``(delta h, delta i, delta e)``: the change of sqrt(p), the angle between the orbit normals [rad] and the
    length of the eccentricity-vector change, canonical."""
    dep, tgt = problem.departure_mee(), problem.target_mee()
    normals = [_normal(m[3], m[4]) for m in (dep, tgt)]
    delta_i = math.acos(float(np.clip(np.dot(*normals), -1.0, 1.0)))
    e_vectors = [_e_vector(m) for m in (dep, tgt)]
    return math.sqrt(tgt[0]) - math.sqrt(dep[0]), delta_i, float(np.linalg.norm(e_vectors[1] - e_vectors[0]))


def _normal(h: float, k: float) -> np.ndarray:
    s2 = 1.0 + h * h + k * k
    return np.array([2.0 * k, -2.0 * h, 1.0 - h * h - k * k]) / s2


def _e_vector(mee: np.ndarray) -> np.ndarray:
    _, f, g, h, k = mee
    s2 = 1.0 + h * h + k * k
    f_hat = np.array([1.0 - k * k + h * h, 2.0 * k * h, -2.0 * k]) / s2
    g_hat = np.array([2.0 * k * h, 1.0 + k * k - h * h, 2.0 * h]) / s2
    return f * f_hat + g * g_hat


def _transverse(problem: OrbitTransfer) -> float:
    """The largest transverse thrust at constant pitch, in units of a_c r_E / r: sin(alpha_max) under Eq. (1),
    1/4 under Huo 2018 (sail pitch 45 deg)."""
    return float(abs(problem.thrust.acceleration(problem.thrust.best_pitch)[1]))


def guess_flight_time(problem: OrbitTransfer) -> float:
    """The guess's flight time (canonical): ``sqrt(dh^2 + (pi/2 h di)^2 + (pi/4 h de)^2) / (a_c sin(alpha_max))``.

    ``dh / (a_c sin alpha)`` is Eq. (5)'s thrust time of a coplanar circle-to-circle transfer; the plane change
    ``di`` costs ``pi/2 h di`` and the eccentricity change ``de`` about ``pi/4 h de`` of the same velocity
    budget under an out-of-plane (transverse) thrust whose sign follows the orbit, at the mean h.
    """
    a_c = problem.characteristic_acceleration / SUN_AU.acceleration
    dh, di, de = orbit_change(problem)
    h_mean = 0.5 * (math.sqrt(problem.departure_mee()[0]) + math.sqrt(problem.target_mee()[0]))
    budget = math.sqrt(dh**2 + (0.5 * math.pi * h_mean * di) ** 2 + (0.25 * math.pi * h_mean * de) ** 2)
    return budget / (a_c * _transverse(problem))


def spiral_guess(problem: OrbitTransfer, scale: float = 1.0, start_longitude: float | None = None,
                 out_of_plane: float = 0.0, nodes: int = 2000) -> SpatialGuess:
    """The lifted spiral (module docstring) over ``scale`` times :func:`guess_flight_time`.

    Parameters
    ----------
    problem : OrbitTransfer
    scale : float
        Multiple of the guessed flight time, > 0.
    start_longitude : float or None
        True longitude at departure [rad]; the problem's ``departure_longitude``, else 0.
    out_of_plane : float
        Share in [0, 1] of the perpendicular thrust given to the normal direction, its sign following
        ``cos`` of the argument of latitude (as a plane change asks); 0 thrusts in the orbit plane.
    nodes : int
        Samples of the guess.
    """
    if not scale > 0.0:
        raise ValueError(f"scale must be > 0, got {scale!r}")
    if not 0.0 <= out_of_plane <= 1.0:
        raise ValueError(f"out_of_plane must be in [0, 1], got {out_of_plane!r}")
    t_f = scale * guess_flight_time(problem)
    dep, tgt = problem.departure_mee(), problem.target_mee()
    tau = np.linspace(0.0, 1.0, nodes)
    sqrt_p = math.sqrt(dep[0]) + tau * (math.sqrt(tgt[0]) - math.sqrt(dep[0]))
    elems = dep[1:] + tau[:, None] * (tgt[1:] - dep[1:])
    p = sqrt_p**2
    f, g = elems[:, 0], elems[:, 1]
    l0 = problem.departure_longitude if start_longitude is None and problem.departure_longitude is not None \
        else (0.0 if start_longitude is None else start_longitude)
    # integrate L' = w^2 / p^(3/2) by fixed-point passes of the trapezoid rule (w depends on L)
    t = tau * t_f
    L = l0 + t / dep[0] ** 1.5
    for _ in range(30):
        rate = (1.0 + f * np.cos(L) + g * np.sin(L)) ** 2 / p**1.5
        new = l0 + np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
        if np.max(np.abs(new - L)) < 1e-10:
            L = new
            break
        L = new
    states = np.column_stack([p, elems, L])
    sign = 1.0 if tgt[0] >= dep[0] else -1.0
    c, s = (float(abs(v)) for v in problem.thrust.acceleration(problem.thrust.best_pitch))
    # argument of latitude from the node line: L - Omega of the interpolated orbit
    raan = np.arctan2(elems[:, 3], elems[:, 2])
    normal_sign = np.sign(np.cos(L - raan))
    u_n = s * out_of_plane * normal_sign * np.sign(problem.target.inclination - problem.departure.inclination + 1e-300)
    u_t = sign * np.sqrt(np.maximum(s * s - u_n**2, 0.0))
    controls = np.column_stack([np.full_like(t, c), u_t, u_n])
    return SpatialGuess(t, states, controls)
