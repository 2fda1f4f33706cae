"""The paper's cases computed: Figs. 1-4 data and every number the note states.

This module computes; :mod:`esail_ocp.paper.figures` draws; :mod:`esail_ocp.paper.reproduce`
writes the files.  All inputs and outputs are SI.

References
----------
Quarta & Mengali, section "Numerical Simulations" and Figs. 1-4.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from esail_ocp.constants import AU, DAY, MARS_RADIUS, MM_PER_S2, MU_SUN, VENUS_RADIUS, YEAR
from esail_ocp.dynamics import analytic
from esail_ocp.dynamics.propagate import Trajectory, flyby_time, propagate_constant_pitch
from esail_ocp.problems.transfers import PAPER_CHARACTERISTIC_ACCELERATION  # a_c of Figs. 1-3 and the flybys

PAPER_PITCH_ANGLE = np.radians(30.0)
"""alpha = alpha_max of Figs. 1-3 [rad]."""
PAPER_SPAN = 10.0 * YEAR
"""The ten-year interval of Figs. 1-4 [s]."""
FIG4_PITCH_DEG = (30.0, 20.0, 10.0, 1.0)
"""|alpha| values of Fig. 4 [deg]."""


def numerical_energy(traj: Trajectory) -> np.ndarray:
    """Specific energy of the osculating orbit along a propagated trajectory [J/kg]."""
    return 0.5 * (traj.r_dot**2 + (traj.h / traj.r) ** 2) - MU_SUN / traj.r


def numerical_eccentricity(traj: Trajectory) -> np.ndarray:
    """Osculating eccentricity along a propagated trajectory: sqrt(1 + 2 E h^2 / mu^2)."""
    return np.sqrt(np.maximum(1.0 + 2.0 * numerical_energy(traj) * traj.h**2 / MU_SUN**2, 0.0))


@dataclass(frozen=True)
class SpiralComparison:
    """Numerical and analytic constant-pitch trajectories over the same times (Figs. 1-3)."""

    characteristic_acceleration: float
    pitch_angle: float
    numerical: Trajectory
    analytic: analytic.AnalyticTrajectory


def spiral_comparison(
    characteristic_acceleration: float = PAPER_CHARACTERISTIC_ACCELERATION,
    pitch_angle: float = PAPER_PITCH_ANGLE,
    span: float = PAPER_SPAN,
    samples: int = 3653,
) -> SpiralComparison:
    """Propagate and evaluate the analytic spiral from a circular 1 AU orbit (Figs. 1-3)."""
    t = np.linspace(0.0, span, samples)
    return SpiralComparison(
        characteristic_acceleration,
        pitch_angle,
        propagate_constant_pitch(characteristic_acceleration, pitch_angle, t),
        analytic.analytic_trajectory(t, characteristic_acceleration, pitch_angle),
    )


def max_radial_error(
    characteristic_acceleration: float,
    pitch_angle: float,
    span: float = PAPER_SPAN,
    samples_per_day: float = 2.0,
) -> float:
    """Largest relative radial error rho = |r_num(theta) - r(theta)| / r_num(theta) over ``span`` (Fig. 4).

    The two trajectories are compared at the same polar angle theta: the
    numerical one is sampled in time, and the analytic radius at each numerical
    theta is read off the parametric curve (r(chi), theta(chi)) of Eqs. (8) and
    (10), which is monotonic in theta for alpha != 0.

    References
    ----------
    Quarta & Mengali, definition of rho and Fig. 4.
    """
    t = np.linspace(0.0, span, int(span / DAY * samples_per_day) + 1)
    num = propagate_constant_pitch(characteristic_acceleration, pitch_angle, t)
    h0 = np.sqrt(MU_SUN * AU)
    # The analytic curve must cover every numerical theta; it runs a little behind or ahead in theta,
    # so it is evaluated past ``span`` as far as needed (and never past t*).
    h_end = analytic.angular_momentum(1.5 * span, characteristic_acceleration, pitch_angle, h0)
    if pitch_angle > 0:
        h_end = min(h_end, 0.999 * analytic.critical_angular_momentum(characteristic_acceleration, pitch_angle))
    h = np.linspace(h0, max(h_end, 0.05 * h0), 20 * t.size)
    theta_a = analytic.polar_angle(h, characteristic_acceleration, pitch_angle, h0)
    r_a = analytic.radius_from_angular_momentum(h, characteristic_acceleration, pitch_angle)
    if num.theta.max() > theta_a.max():
        raise RuntimeError("analytic curve does not cover the numerical polar angles; extend its span")
    r_at_theta = np.interp(num.theta, theta_a, r_a)
    return float(np.max(np.abs(num.r - r_at_theta) / num.r))


@dataclass(frozen=True)
class RadialErrorGrid:
    """Fig. 4: max rho over a grid of a_c [m/s^2] and pitch angles [rad]; ``rho[i, j]`` at (alpha_i, a_c_j)."""

    characteristic_accelerations: np.ndarray
    pitch_angles: np.ndarray
    rho: np.ndarray


def radial_error_grid(
    characteristic_accelerations=None, pitch_angles_deg=None, span: float = PAPER_SPAN
) -> RadialErrorGrid:
    """Max relative radial error over the Fig. 4 grid (default: 10 a_c values x 8 angles)."""
    if characteristic_accelerations is None:
        characteristic_accelerations = np.linspace(0.01, 0.1, 10) * MM_PER_S2
    if pitch_angles_deg is None:
        pitch_angles_deg = [s * a for s in (1, -1) for a in FIG4_PITCH_DEG]
    acs = np.asarray(characteristic_accelerations, dtype=float)
    alphas = np.radians(np.asarray(pitch_angles_deg, dtype=float))
    rho = np.array([[max_radial_error(ac, al, span) for ac in acs] for al in alphas])
    return RadialErrorGrid(acs, alphas, rho)


@dataclass(frozen=True)
class PaperNumber:
    """One number the paper states, beside this package's value."""

    key: str
    quantity: str
    paper: float | None
    ours: float | None
    unit: str
    tolerance: float | None
    note: str = ""

    @property
    def difference(self) -> float | None:
        """ours - paper, or None if either is missing."""
        return None if self.paper is None or self.ours is None else self.ours - self.paper

    @property
    def agrees(self) -> bool | None:
        """Whether |ours - paper| <= tolerance (None where there is nothing to compare)."""
        d = self.difference
        return None if d is None or self.tolerance is None else abs(d) <= self.tolerance


def paper_numbers() -> list[PaperNumber]:
    """Every number of the note computed by the analytic model and the propagator.

    The minimum-time rows are added by :func:`esail_ocp.paper.reproduce.minimum_time_numbers`.
    """
    ac, alpha = PAPER_CHARACTERISTIC_ACCELERATION, PAPER_PITCH_ANGLE
    t_star = float(analytic.critical_time(ac, alpha)) / YEAR
    mars_num = flyby_time(MARS_RADIUS, ac, alpha) / DAY
    mars_ana = float(analytic.flight_time_to_radius(MARS_RADIUS, ac, alpha)) / DAY
    venus_num = flyby_time(VENUS_RADIUS, ac, -alpha) / DAY
    venus_ana = float(analytic.flight_time_to_radius(VENUS_RADIUS, ac, -alpha)) / DAY
    thrust = float(analytic.thrust_time_circle_to_circle(AU, MARS_RADIUS, ac, alpha)) / DAY
    return [
        PaperNumber("t_star", "critical time t*, Eq. (13), a_c = 0.1 mm/s^2, alpha = 30 deg", 59.2, t_star,
                    "years", 0.05, "paper: t* >= 59.2 years"),
        PaperNumber("mars_flyby_numerical", "Mars flyby (1.524 AU, +30 deg), numerical", 1603, mars_num, "days", 1.0),
        PaperNumber("mars_flyby_analytic", "Mars flyby (1.524 AU, +30 deg), Eqs. (5)-(6)", 1521, mars_ana, "days", 1.0),
        PaperNumber("mars_flyby_difference", "Mars flyby, analytic vs numerical", 5.0,
                    100 * abs(mars_num - mars_ana) / mars_num, "%", 0.5, "paper: '5% only'"),
        PaperNumber("venus_flyby_numerical", "Venus flyby (0.723 AU, -30 deg), numerical", 1061, venus_num,
                    "days", 1.0),
        PaperNumber("venus_flyby_analytic", "Venus flyby (0.723 AU, -30 deg), Eqs. (5)-(6)", 1063, venus_ana,
                    "days", 1.0),
        PaperNumber("earth_mars_thrust_time_eq5", "Earth-Mars thrust time, Eq. (5) with h = sqrt(mu r)", 1617,
                    thrust, "days", 1.0),
    ]
