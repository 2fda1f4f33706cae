"""Heliocentric orbital elements: the :class:`Orbit`, the modified equinoctial elements, the planets at J2000.

An :class:`Orbit` is a closed (elliptic) heliocentric orbit given by its classical elements, in SI units
(metres, radians), validated like every dataclass of the package: an error names the field and its allowed
range.  The free functions convert between the modified equinoctial elements (MEE) ``(p, f, g, h, k, L)`` and
the Cartesian state ``(x, y, z, vx, vy, vz)``; they are vectorised over leading axes and take the gravitational
parameter ``mu`` as an argument, so they work in any consistent units: SI with ``mu = MU_SUN`` (the default),
or the canonical units of :mod:`esail_ocp.constants` (lengths in AU, ``mu = 1``).

The modified equinoctial elements (Walker, Ireland & Owens 1985) are

.. math::

    p = a (1 - e^2), \\quad f = e \\cos(\\omega + \\Omega), \\quad g = e \\sin(\\omega + \\Omega), \\quad
    h = \\tan(i/2) \\cos\\Omega, \\quad k = \\tan(i/2) \\sin\\Omega, \\quad L = \\Omega + \\omega + \\nu,

non-singular for circular and equatorial orbits and singular only for a retrograde equatorial orbit
(i = 180 deg, where tan(i/2) is infinite): :class:`Orbit` therefore takes inclinations in [0, 180) deg, and
:func:`cartesian_to_mee` rejects a state whose angular momentum points exactly along -z.

The frame is the heliocentric ecliptic frame of J2000 (x towards the vernal equinox, z along the ecliptic
pole).  Pure numpy: nothing here builds a CasADi expression.

References
----------
Walker, M. J. H., Ireland, B. and Owens, J., "A set of modified equinoctial orbit elements", Celestial Mechanics
36, 409-419 (1985).

Betts, J. T., *Practical Methods for Optimal Control and Estimation Using Nonlinear Programming*, 2nd ed., SIAM
(2010), Sec. 6.3 (the MEE to Cartesian conversion and the equinoctial frame).

Standish, E. M., "Keplerian Elements for Approximate Positions of the Major Planets", JPL Solar System
Dynamics, Table 1 (mean elements at J2000, valid 1800 AD - 2050 AD),
https://ssd.jpl.nasa.gov/planets/approx_pos.html (the values of :data:`PLANETS`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt

from esail_ocp.constants import AU, MU_SUN
from esail_ocp.validation import POSITIVE, RADIUS, Real, Spec, Text, Validated, as_real_array, lookup

__all__ = [
    "ECCENTRICITY", "INCLINATION", "MAX_APHELION", "ORBIT_ANGLE", "PLANETS", "SUN_RADIUS", "Orbit", "cartesian_to_mee",
    "keplerian_from_mee", "mee_from_keplerian", "mee_to_cartesian", "orbit_from_cartesian", "planet",
]

SUN_RADIUS = 6.957e8
"""Nominal solar radius [m] (IAU 2015 Resolution B3): no orbit has its perihelion inside the Sun.
(:data:`esail_ocp.mintime.budget.SUN_RADIUS` has the same value; it is repeated here so that this wing does
not import the minimum-time one.)"""

MAX_APHELION = 1000.0 * AU
"""Largest aphelion [m]: far beyond the heliopause (~120 AU), where the solar wind ends (the value of
:data:`esail_ocp.mintime.budget.MAX_RADIUS`)."""

_DEG = ("deg", math.pi / 180.0)
_TWO_PI = 2.0 * math.pi
ECCENTRICITY = Real(0.0, 1.0, hi_open=True, note="e >= 1 is not a closed orbit")
"""Eccentricity of an :class:`Orbit`, in [0, 1)."""
INCLINATION = Real(0.0, math.pi, "rad", hi_open=True, shown=_DEG,
                   note="i = 180 deg, retrograde equatorial, is the singularity of the equinoctial elements")
"""Inclination of an :class:`Orbit` [rad], in [0, pi)."""
ORBIT_ANGLE = Real(-_TWO_PI, _TWO_PI, "rad", shown=_DEG,
                   note="beyond 2 pi is almost certainly an angle in degrees where radians are expected")
"""A node, perihelion or mean-longitude angle of an :class:`Orbit` [rad], in [-2 pi, 2 pi]."""

_FINITE = Real()
_MU = POSITIVE


def _wrap(angle):
    """``angle`` [rad] wrapped to (-pi, pi] (a float or an array)."""
    wrapped = np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), _TWO_PI)
    return float(wrapped) if np.ndim(wrapped) == 0 else wrapped


def _vectors(name: str, value: npt.ArrayLike, what: str) -> np.ndarray:
    """``value`` as a finite float array of shape (..., 6); TypeError/ValueError naming ``name``."""
    arr = as_real_array(name, value)
    if arr.ndim == 0 or arr.shape[-1] != 6:
        raise ValueError(f"{name} must have shape (..., 6): {what}; got shape {arr.shape}")
    return _FINITE.array(name, arr)


def mee_from_keplerian(elements: npt.ArrayLike) -> np.ndarray:
    """Modified equinoctial elements from the classical ones.

    Parameters
    ----------
    elements : array_like, shape (..., 6)
        ``(a, e, i, raan, argp, nu)``: semi-major axis (any length unit), eccentricity, inclination, right
        ascension of the ascending node, argument of perihelion and true anomaly [rad].

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        ``(p, f, g, h, k, L)``, ``p`` in the unit of ``a`` and ``L = raan + argp + nu`` [rad] (not wrapped).

    Notes
    -----
    Any conic but the parabola (where ``a`` is infinite) is accepted: a hyperbola has ``a < 0`` and ``e > 1``.
    """
    arr = _vectors("elements", elements, "(a, e, i, raan, argp, nu)")
    a, e, i, raan, argp, nu = np.moveaxis(arr, -1, 0)
    varpi = raan + argp
    tan_half = np.tan(i / 2.0)
    return np.stack([a * (1.0 - e * e), e * np.cos(varpi), e * np.sin(varpi), tan_half * np.cos(raan),
                     tan_half * np.sin(raan), varpi + nu], axis=-1)


def keplerian_from_mee(mee6: npt.ArrayLike) -> np.ndarray:
    """Classical elements from the modified equinoctial ones (the inverse of :func:`mee_from_keplerian`).

    Parameters
    ----------
    mee6 : array_like, shape (..., 6)
        ``(p, f, g, h, k, L)``, ``p > 0`` in any length unit, ``L`` [rad].

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        ``(a, e, i, raan, argp, nu)``: ``a = p / (1 - e^2)`` in the unit of ``p`` (negative for a hyperbola,
        infinite for a parabola), ``e = sqrt(f^2 + g^2)``, ``i = 2 atan(sqrt(h^2 + k^2))`` in [0, pi), and the
        angles ``raan``, ``argp``, ``nu`` [rad] in (-pi, pi].

    Notes
    -----
    Where an angle is undefined it is set to zero and the next one absorbs it: ``raan = 0`` for an equatorial
    orbit (h = k = 0), ``argp = -raan`` for a circular one (f = g = 0, the longitude of perihelion taken as 0),
    so that ``raan + argp + nu = L`` always holds (modulo 2 pi).
    """
    arr = _vectors("mee6", mee6, "(p, f, g, h, k, L)")
    p, f, g, h, k, L = np.moveaxis(arr, -1, 0)
    Real(0.0, lo_open=True).array("mee6[..., 0], the semi-latus rectum p,", p)
    e2 = f * f + g * g
    with np.errstate(divide="ignore"):
        a = p / (1.0 - e2)
    raan = np.arctan2(k, h)
    varpi = np.arctan2(g, f)
    return np.stack([a, np.sqrt(e2), 2.0 * np.arctan(np.hypot(h, k)), raan, _wrap(varpi - raan),
                     _wrap(L - varpi)], axis=-1)


def mee_to_cartesian(mee6: npt.ArrayLike, mu: float = MU_SUN) -> np.ndarray:
    """Cartesian state from the modified equinoctial elements (Betts 2010, Sec. 6.3).

    Parameters
    ----------
    mee6 : array_like, shape (..., 6)
        ``(p, f, g, h, k, L)``: semi-latus rectum ``p > 0`` (any length unit), the four dimensionless elements
        and the true longitude ``L`` [rad].
    mu : float
        Gravitational parameter in the units of the state: [m^3/s^2] for ``p`` in metres (the Sun's by
        default), 1 in canonical units.

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        ``(x, y, z, vx, vy, vz)``: position in the unit of ``p``, velocity in ``sqrt(mu / p)`` units (m/s in SI).

    Raises
    ------
    ValueError
        For a non-finite element, ``p <= 0``, ``mu <= 0``, or a true longitude that no point of the conic has
        (``1 + f cos L + g sin L <= 0``, beyond the asymptotes of a hyperbola).
    """
    arr = _vectors("mee6", mee6, "(p, f, g, h, k, L)")
    mu = _MU.scalar("mu", mu)
    p, f, g, h, k, L = np.moveaxis(arr, -1, 0)
    Real(0.0, lo_open=True).array("mee6[..., 0], the semi-latus rectum p,", p)
    cos_l, sin_l = np.cos(L), np.sin(L)
    w = 1.0 + f * cos_l + g * sin_l
    if np.any(w <= 0.0):
        raise ValueError("mee6: 1 + f cos L + g sin L must be > 0 (a point of the conic); got "
                         f"{float(np.min(w)):.6g}: L is beyond the asymptotes of a hyperbola (f^2 + g^2 > 1)")
    alpha2 = h * h - k * k
    s2 = 1.0 + h * h + k * k
    hk2 = 2.0 * h * k
    r_s2 = p / w / s2
    v_s2 = np.sqrt(mu / p) / s2
    cos_f, sin_g = cos_l + f, sin_l + g
    return np.stack([
        r_s2 * ((1.0 + alpha2) * cos_l + hk2 * sin_l),
        r_s2 * ((1.0 - alpha2) * sin_l + hk2 * cos_l),
        2.0 * r_s2 * (h * sin_l - k * cos_l),
        -v_s2 * ((1.0 + alpha2) * sin_g - hk2 * cos_f),
        -v_s2 * (hk2 * sin_g - (1.0 - alpha2) * cos_f),
        2.0 * v_s2 * (h * cos_f + k * sin_g),
    ], axis=-1)


def cartesian_to_mee(state6: npt.ArrayLike, mu: float = MU_SUN) -> np.ndarray:
    """Modified equinoctial elements of a Cartesian state (the osculating elements; Walker et al. 1985).

    Parameters
    ----------
    state6 : array_like, shape (..., 6)
        ``(x, y, z, vx, vy, vz)`` in any consistent units (m and m/s by default).
    mu : float
        Gravitational parameter in the units of the state ([m^3/s^2] in SI, the Sun's by default; 1 in
        canonical units).

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        ``(p, f, g, h, k, L)``, ``p`` in the state's length unit, ``L`` [rad] in (-pi, pi].

    Raises
    ------
    ValueError
        For a non-finite component, ``mu <= 0``, a state at the origin or with no angular momentum (rectilinear
        motion), or a retrograde equatorial orbit (angular momentum along -z, i = 180 deg), where ``h`` and
        ``k`` are infinite.

    Notes
    -----
    Any conic is converted (a hyperbolic state gives ``f^2 + g^2 > 1``).  Close to i = 180 deg the elements
    ``h`` and ``k`` grow as 1 / (pi - i) and lose accuracy accordingly.
    """
    arr = _vectors("state6", state6, "(x, y, z, vx, vy, vz)")
    mu = _MU.scalar("mu", mu)
    r, v = arr[..., :3], arr[..., 3:]
    r_norm = np.linalg.norm(r, axis=-1)
    h_vec = np.cross(r, v)
    h_norm = np.linalg.norm(h_vec, axis=-1)
    if np.any(r_norm == 0.0) or np.any(h_norm == 0.0):
        raise ValueError("state6 must have a nonzero position and a velocity not along it (angular momentum "
                         "|r x v| > 0): rectilinear motion has no equinoctial elements")
    h_hat = h_vec / h_norm[..., None]
    denominator = 1.0 + h_hat[..., 2]
    if np.any(denominator <= 0.0):
        raise ValueError("state6: the angular momentum points along -z (a retrograde equatorial orbit, i = 180 "
                         "deg), where the modified equinoctial elements h = tan(i/2) cos(raan) and k are infinite")
    h = -h_hat[..., 1] / denominator
    k = h_hat[..., 0] / denominator
    s2 = 1.0 + h * h + k * k
    f_hat = np.stack([1.0 - k * k + h * h, 2.0 * h * k, -2.0 * k], axis=-1) / s2[..., None]
    g_hat = np.stack([2.0 * h * k, 1.0 + k * k - h * h, 2.0 * h], axis=-1) / s2[..., None]
    e_vec = np.cross(v, h_vec) / mu - r / r_norm[..., None]
    L = np.arctan2(np.sum(r * g_hat, axis=-1), np.sum(r * f_hat, axis=-1))
    L = np.where(L == -np.pi, np.pi, L)
    return np.stack([h_norm * h_norm / mu, np.sum(e_vec * f_hat, axis=-1), np.sum(e_vec * g_hat, axis=-1), h, k, L],
                    axis=-1)


@dataclass(frozen=True)
class Orbit(Validated):
    """A closed heliocentric orbit: its classical elements, in SI units.

    Parameters
    ----------
    semi_major_axis : float
        a [m], > 0; the perihelion a(1 - e) must lie outside the Sun (:data:`SUN_RADIUS`) and the aphelion
        a(1 + e) within :data:`MAX_APHELION` (1000 AU).
    eccentricity : float
        e, in [0, 1).
    inclination : float
        i [rad] to the ecliptic of J2000, in [0, pi): i = pi (retrograde equatorial) is the singularity of the
        modified equinoctial elements.
    raan : float
        Longitude of the ascending node Omega [rad], in [-2 pi, 2 pi].
    argument_of_perihelion : float
        omega [rad], in [-2 pi, 2 pi].
    epoch : str
        Label of the epoch of the elements (free text, non-empty): ``"J2000"``, ``"osculating"``, a date.
    name : str
        Label used in messages and summaries.
    mean_longitude : float or None
        Mean longitude Omega + omega + M [rad] at the epoch, in [-2 pi, 2 pi], which places the body on its
        orbit; None if only the orbit is meant.

    Raises
    ------
    ValueError
        Naming the field and its allowed range.

    Notes
    -----
    The ranges of the angles reject a value in degrees where radians are expected (anything beyond 2 pi).  An
    orbit is heliocentric: its :attr:`period` and :meth:`state` use :data:`esail_ocp.constants.MU_SUN`.
    """

    semi_major_axis: float
    eccentricity: float = 0.0
    inclination: float = 0.0
    raan: float = 0.0
    argument_of_perihelion: float = 0.0
    epoch: str = "J2000"
    name: str = "orbit"
    mean_longitude: float | None = None

    FIELDS: ClassVar[dict[str, Spec]] = {
        "semi_major_axis": RADIUS, "eccentricity": ECCENTRICITY, "inclination": INCLINATION, "raan": ORBIT_ANGLE,
        "argument_of_perihelion": ORBIT_ANGLE, "epoch": Text(), "name": Text(),
        "mean_longitude": dataclasses.replace(ORBIT_ANGLE, optional=True),
    }

    def __post_init__(self) -> None:
        super().__post_init__()
        fields = (f"semi_major_axis = {self.semi_major_axis:.6g} m = {self.semi_major_axis / AU:.6g} AU, "
                  f"eccentricity = {self.eccentricity:.6g}")
        if not self.perihelion > SUN_RADIUS:
            raise ValueError(f"Orbit {self.name!r}: perihelion a(1 - e) = {self.perihelion / AU:.6g} AU is inside the "
                             f"Sun (radius {SUN_RADIUS / AU:.3g} AU): semi_major_axis/eccentricity; got {fields}")
        if not self.aphelion < MAX_APHELION:
            raise ValueError(f"Orbit {self.name!r}: aphelion a(1 + e) = {self.aphelion / AU:.6g} AU is beyond "
                             f"{MAX_APHELION / AU:g} AU (MAX_APHELION, past the heliopause): "
                             f"semi_major_axis/eccentricity; got {fields}")

    @classmethod
    def circular(cls, radius: float, name: str = "circular", inclination: float = 0.0, raan: float = 0.0) -> Orbit:
        """A circular orbit of the given radius [m] (in the ecliptic unless ``inclination`` [rad] is given)."""
        return cls(semi_major_axis=radius, inclination=inclination, raan=raan, name=name)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Orbit:
        """Inverse of :meth:`to_dict`; ValueError naming an unknown or a missing key."""
        known = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(data) - set(known))
        if unknown:
            raise ValueError(f"Orbit.from_dict: unknown keys {unknown}; known keys: {', '.join(known)}")
        if "semi_major_axis" not in data:
            raise ValueError("Orbit.from_dict: the key 'semi_major_axis' [m] is required")
        return cls(**data)

    # ------------------------------------------------------------------ derived sizes
    @property
    def perihelion(self) -> float:
        """Perihelion distance a(1 - e) [m]."""
        return self.semi_major_axis * (1.0 - self.eccentricity)

    @property
    def aphelion(self) -> float:
        """Aphelion distance a(1 + e) [m]."""
        return self.semi_major_axis * (1.0 + self.eccentricity)

    @property
    def semi_latus_rectum(self) -> float:
        """p = a(1 - e^2) [m]."""
        return self.semi_major_axis * (1.0 - self.eccentricity**2)

    @property
    def period(self) -> float:
        """Orbital period 2 pi sqrt(a^3 / mu_sun) [s]."""
        a = self.semi_major_axis
        return _TWO_PI * a * math.sqrt(a / MU_SUN)

    @property
    def longitude_of_perihelion(self) -> float:
        """varpi = raan + argument_of_perihelion [rad] (not wrapped)."""
        return self.raan + self.argument_of_perihelion

    @property
    def is_circular(self) -> bool:
        """True if the eccentricity is exactly zero."""
        return self.eccentricity == 0.0

    @property
    def is_planar(self) -> bool:
        """True if the inclination is exactly zero (the orbit lies in the ecliptic)."""
        return self.inclination == 0.0

    # ------------------------------------------------------------------ elements and states
    def mee(self, length_unit: float = 1.0) -> np.ndarray:
        """The five modified equinoctial elements ``(p, f, g, h, k)`` (Walker et al. 1985).

        Parameters
        ----------
        length_unit : float
            Unit of ``p`` [m]: metres by default, :data:`esail_ocp.constants.AU` for canonical units.

        Returns
        -------
        numpy.ndarray, shape (5,)
            ``p = a(1 - e^2)``, ``f = e cos(argp + raan)``, ``g = e sin(argp + raan)``,
            ``h = tan(i/2) cos(raan)``, ``k = tan(i/2) sin(raan)``.
        """
        length_unit = POSITIVE.scalar("length_unit", length_unit)
        mee = mee_from_keplerian([self.semi_major_axis, self.eccentricity, self.inclination, self.raan,
                                  self.argument_of_perihelion, 0.0])[:5]
        mee[0] /= length_unit
        return mee

    def true_longitude_at(self, true_anomaly: npt.ArrayLike) -> float | np.ndarray:
        """True longitude L = raan + argp + nu [rad] at the true anomaly nu [rad] (not wrapped)."""
        nu = _FINITE.array("true_anomaly", true_anomaly)
        L = self.longitude_of_perihelion + nu
        return float(L) if L.ndim == 0 else L

    def state(self, true_longitude: npt.ArrayLike, mu: float = MU_SUN, length_unit: float = 1.0) -> np.ndarray:
        """Cartesian state on the orbit at the true longitude L (heliocentric ecliptic J2000 frame).

        Parameters
        ----------
        true_longitude : float or array_like
            L = raan + argp + nu [rad], any finite values (an array of any shape).
        mu, length_unit : float
            Units of the state returned: SI by default (positions in m, velocities in m/s); ``mu = 1`` and
            ``length_unit = AU`` give the canonical units of :data:`esail_ocp.constants.SUN_AU`.

        Returns
        -------
        numpy.ndarray, shape (..., 6)
            ``(x, y, z, vx, vy, vz)``, one row per true longitude.
        """
        L = _FINITE.array("true_longitude", true_longitude)
        mee = np.broadcast_to(self.mee(length_unit), (*L.shape, 5))
        return mee_to_cartesian(np.concatenate([mee, L[..., None]], axis=-1), mu)

    def __str__(self) -> str:
        deg = 180.0 / math.pi
        return (f"Orbit {self.name!r}: a = {self.semi_major_axis / AU:.4f} AU, e = {self.eccentricity:.4f}, "
                f"i = {self.inclination * deg:.3f} deg, raan = {self.raan * deg % 360.0:.4g} deg, "
                f"argp = {self.argument_of_perihelion * deg % 360.0:.4g} deg ({self.epoch})")


def orbit_from_cartesian(state6: npt.ArrayLike, mu: float = MU_SUN, name: str = "orbit",
                         length_unit: float = 1.0) -> Orbit:
    """The osculating :class:`Orbit` of one Cartesian state (epoch label ``"osculating"``).

    Parameters
    ----------
    state6 : array_like, shape (6,)
        ``(x, y, z, vx, vy, vz)``, heliocentric ecliptic J2000 frame, in the units that ``mu`` and
        ``length_unit`` describe (m and m/s by default).
    mu : float
        Gravitational parameter in the state's units: the Sun's [m^3/s^2] in SI, 1 in canonical units.
    name : str
        Name of the orbit.
    length_unit : float
        The state's length unit [m]: 1 for metres, :data:`esail_ocp.constants.AU` for canonical units.

    Returns
    -------
    Orbit
        Its ``mean_longitude`` is the body's at the state's instant, so the orbit also places the body.

    Raises
    ------
    ValueError
        For a state that is not on a closed orbit (e >= 1), an orbit the :class:`Orbit` ranges reject, or any
        reason of :func:`cartesian_to_mee`.
    """
    arr = as_real_array("state6", state6)
    if arr.shape != (6,):
        raise ValueError(f"state6 must have shape (6,): (x, y, z, vx, vy, vz); got shape {arr.shape}")
    length_unit = POSITIVE.scalar("length_unit", length_unit)
    mee = cartesian_to_mee(arr, mu)
    a, e, i, raan, argp, nu = keplerian_from_mee(mee)
    if not e < 1.0:
        raise ValueError(f"state6 is not on a closed orbit: eccentricity {e:.6g} >= 1 (specific energy >= 0)")
    ecc_anomaly = 2.0 * math.atan2(math.sqrt(1.0 - e) * math.sin(nu / 2.0), math.sqrt(1.0 + e) * math.cos(nu / 2.0))
    mean_anomaly = ecc_anomaly - e * math.sin(ecc_anomaly)
    return Orbit(semi_major_axis=float(a) * length_unit, eccentricity=float(e), inclination=float(i),
                 raan=float(raan), argument_of_perihelion=float(argp), epoch="osculating", name=name,
                 mean_longitude=_wrap(raan + argp + mean_anomaly))


def _standish(name: str, a_au: float, e: float, i_deg: float, mean_longitude_deg: float, varpi_deg: float,
              node_deg: float) -> Orbit:
    """An orbit of Standish's Table 1 (a [AU], angles [deg]); argp = varpi - Omega."""
    if i_deg < 0.0:  # i < 0 with node Omega is the same orbit as -i with node Omega + 180 deg (varpi unchanged)
        i_deg, node_deg = -i_deg, node_deg + 180.0
    return Orbit(semi_major_axis=a_au * AU, eccentricity=e, inclination=math.radians(i_deg),
                 raan=math.radians(node_deg), argument_of_perihelion=math.radians(varpi_deg - node_deg),
                 epoch="J2000", name=name, mean_longitude=math.radians(mean_longitude_deg))


PLANETS: dict[str, Orbit] = {
    # Standish, Table 1: a [AU], e, I [deg], L [deg], long.peri. varpi [deg], long.node Omega [deg]
    "mercury": _standish("mercury", 0.38709927, 0.20563593, 7.00497902, 252.25032350, 77.45779628, 48.33076593),
    "venus": _standish("venus", 0.72333566, 0.00677672, 3.39467605, 181.97909950, 131.60246718, 76.67984255),
    # the Earth-Moon barycentre; the table's I = -0.00001531 deg with Omega = 0 is stored as the same orbit,
    # I = +0.00001531 deg with Omega = 180 deg (and argp = varpi - 180 deg)
    "earth": _standish("earth", 1.00000261, 0.01671123, -0.00001531, 100.46457166, 102.93768193, 0.0),
    "mars": _standish("mars", 1.52371034, 0.09339410, 1.84969142, -4.55343205, -23.94362959, 49.55953891),
    "jupiter": _standish("jupiter", 5.20288700, 0.04838624, 1.30439695, 34.39644051, 14.72847983, 100.47390909),
}
"""Mean orbital elements at J2000 of the planets to Jupiter (Earth: the Earth-Moon barycentre), from Standish's
Table 1 (1800 AD - 2050 AD), keyed by lower-case name; each has its ``mean_longitude`` at J2000."""


def planet(name: str) -> Orbit:
    """The J2000 mean orbit of a planet of :data:`PLANETS`, by name (case-insensitive).

    Raises
    ------
    ValueError
        If the name is unknown; the message lists the known planets.
    """
    return lookup(PLANETS, name, "planet")
