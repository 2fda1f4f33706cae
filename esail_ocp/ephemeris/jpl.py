"""The planets from a JPL Development Ephemeris (DE421, DE440, ...), read by jplephem: the reference ERFA is measured
against.

:class:`JplBody` reads either a JPL SPK kernel (a ``.bsp`` file, e.g. ``de421.bsp`` or ``de440s.bsp`` from
https://ssd.jpl.nasa.gov/ftp/eph/planets/bsp/) with :class:`jplephem.spk.SPK`, or, without a kernel, the old
``de421`` package of PyPI through jplephem's legacy :class:`jplephem.ephem.Ephemeris`.  Neither jplephem nor an
ephemeris is a requirement of the package: they are imported when a :class:`JplBody` is made.

A JPL ephemeris gives barycentric positions [km] and velocities [km/day] in the ICRF (equatorial axes) at TDB
Julian dates.  The heliocentric state is the body's minus the Sun's, turned to the ecliptic J2000 frame of
:mod:`esail_ocp.orbits` by the obliquity rotation of :mod:`esail_ocp.ephemeris.bodies` (the frame JPL calls
"ecliptic and mean equinox of J2000": the ICRF rotated about its x axis by 84381.448").

- SPK kernel: the Sun is segment 0 -> 10, a planet its system barycentre 0 -> 1..8, plus the planet's centre
  (barycentre -> 199, 299, 399, 499, ...) where the kernel has that segment (DE kernels have it for Mercury,
  Venus, the Earth and Mars; Mercury's and Venus' barycentres are the planets).  The Earth needs 0 -> 3
  (Earth-Moon barycentre) and 3 -> 399.  Dates covered by several segments of one pair (DE441's two halves)
  use the segment that covers each date.
- ``de421`` package: the planets are system barycentres relative to the Solar-System barycentre, the Moon is
  geocentric, and the Earth is ``earthmoon - moon / (1 + EMRAT)`` (jplephem 1.x's documented recipe; EMRAT is
  the Earth/Moon mass ratio of the ephemeris).

References
----------
Folkner, W. M., Williams, J. G. and Boggs, D. H., "The Planetary and Lunar Ephemeris DE 421", IPN Progress
Report 42-178 (2009); Acton, C. H., NAIF SPK Required Reading (the SPK type 2 and 3 segments); Rhodes, B.,
jplephem, https://github.com/brandon-rhodes/python-jplephem.
"""

from __future__ import annotations

import functools
import os
from typing import Any

import casadi as ca
import numpy as np
import numpy.typing as npt

from esail_ocp.constants import DAY
from esail_ocp.ephemeris.bodies import Body, _equatorial_to_ecliptic, fit

__all__ = ["JplBody", "JPL_BODIES"]

JPL_BODIES = {"mercury": 1, "venus": 2, "earth": 3, "mars": 4, "jupiter": 5, "saturn": 6, "uranus": 7,
              "neptune": 8}
"""The bodies of :class:`JplBody` and their NAIF barycentre numbers (the Earth's is the Earth-Moon barycentre)."""

_KM = 1000.0
_KM_PER_DAY = 1000.0 / DAY
_INSTALL = ("pip install jplephem de421 (the 27 MB DE421 package, 1900-2200), or give kernel= the path of a JPL "
            "SPK file such as de421.bsp or de440s.bsp (https://ssd.jpl.nasa.gov/ftp/eph/planets/bsp/)")


class JplBody(Body):
    """A planet (or the Earth) from a JPL ephemeris (module docstring).

    Parameters
    ----------
    name : str
        Lower-case name: mercury, venus, earth, mars, jupiter, saturn, uranus or neptune (:data:`JPL_BODIES`).
    kernel : str or os.PathLike or None
        Path of a JPL SPK ``.bsp`` file, or None for the ``de421`` package of PyPI.

    Raises
    ------
    ValueError
        For an unknown name (listing the known ones), a ``kernel`` that is no file or no SPK, or a kernel without
        the segments of the body (listing those it has).
    ImportError
        If jplephem (or, without a kernel, the ``de421`` package) is not installed; the message says what to
        install.
    """

    def __init__(self, name: str, kernel: str | os.PathLike[str] | None = None) -> None:
        key = str(name).lower()
        if key not in JPL_BODIES:
            raise ValueError(f"body must be one of {sorted(JPL_BODIES)}, got {name!r}")
        self.name = key
        self.kernel = None if kernel is None else os.path.abspath(os.fspath(kernel))
        self._reader = _spk_reader(self.kernel) if self.kernel is not None else _legacy_reader()
        self.first_jd, self.last_jd = self._reader.coverage(key)

    def state(self, jd: npt.ArrayLike) -> np.ndarray:
        jd = np.asarray(jd, dtype=float)
        if jd.size:
            self.check_dates("date", float(np.min(jd)), float(np.max(jd)))
        flat = jd.ravel()
        whole = np.floor(flat)
        pos, vel = self._reader.heliocentric(self.name, whole, flat - whole)  # km, km/day, ICRF, shape (3, n)
        out = np.concatenate([_equatorial_to_ecliptic(pos.T) * _KM, _equatorial_to_ecliptic(vel.T) * _KM_PER_DAY],
                             axis=-1)
        return out.reshape(*jd.shape, 6)

    def canonical_function(self, first_jd: float, last_jd: float) -> ca.Function:
        return fit(self, first_jd, last_jd).function

    def __repr__(self) -> str:
        return f"JplBody({self.name!r}, kernel={self.kernel!r})"


def _import_jplephem() -> Any:
    try:
        import jplephem
    except ImportError:
        raise ImportError(f"JplBody reads JPL ephemerides with jplephem, which is not installed: {_INSTALL}") \
            from None
    return jplephem


class _SpkReader:
    """Barycentric states from the segments of an SPK kernel, each pair's segments in date order."""

    def __init__(self, path: str) -> None:
        _import_jplephem()
        from jplephem.spk import SPK

        if not os.path.isfile(path):
            raise ValueError(f"kernel must be the path of a JPL SPK .bsp file (such as de421.bsp, "
                             f"https://ssd.jpl.nasa.gov/ftp/eph/planets/bsp/), got {path!r}, which is no file")
        try:
            self.spk = SPK.open(path)
        except (ValueError, OSError) as exc:
            raise ValueError(f"kernel {path!r} is not a JPL SPK file that jplephem reads: {exc}") from None
        self.path = path
        self.pairs: dict[tuple[int, int], list[Any]] = {}
        for segment in self.spk.segments:
            self.pairs.setdefault((segment.center, segment.target), []).append(segment)
        for segments in self.pairs.values():
            segments.sort(key=lambda s: s.start_jd)

    def chain(self, name: str) -> list[tuple[int, int, float]]:
        """The ``(center, target, sign)`` segments whose sum is the heliocentric state of ``name``."""
        bary = JPL_BODIES[name]
        chain = [(0, 10, -1.0), (0, bary, 1.0)]
        if (bary, 100 * bary + 99) in self.pairs:
            chain.append((bary, 100 * bary + 99, 1.0))
        elif name == "earth":
            chain.append((3, 399, 1.0))  # missing: reported by coverage()
        return chain

    def coverage(self, name: str) -> tuple[float, float]:
        chain = self.chain(name)
        missing = [pair[:2] for pair in chain if pair[:2] not in self.pairs]
        if missing:
            have = ", ".join(f"{c}->{t}" for c, t in sorted(self.pairs))
            need = ", ".join(f"{c}->{t}" for c, t, _ in chain)
            raise ValueError(f"kernel {self.path!r} has no segment {', '.join(f'{c}->{t}' for c, t in missing)}: "
                             f"the {name} needs {need} (NAIF centre->target); it has {have}")
        first = max(self.pairs[pair[:2]][0].start_jd for pair in chain)
        last = min(self.pairs[pair[:2]][-1].end_jd for pair in chain)
        return float(first), float(last)

    def heliocentric(self, name: str, whole: np.ndarray, fraction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        pos = np.zeros((3, whole.size))
        vel = np.zeros((3, whole.size))
        for center, target, sign in self.chain(name):
            segments = self.pairs[(center, target)]
            # the segment of each date: the last one starting before it (a date on a boundary takes the later)
            starts = np.array([s.start_jd for s in segments])
            which = np.clip(np.searchsorted(starts, whole + fraction, side="right") - 1, 0, len(segments) - 1)
            for i in np.unique(which):
                rows = which == i
                p, v = segments[i].compute_and_differentiate(whole[rows], fraction[rows])
                pos[:, rows] += sign * p
                vel[:, rows] += sign * v
        return pos, vel


class _LegacyReader:
    """Barycentric states from the ``de421`` package through jplephem's legacy ``Ephemeris``."""

    def __init__(self) -> None:
        _import_jplephem()
        try:
            from jplephem.ephem import Ephemeris
        except ImportError:
            raise ImportError("this jplephem has no legacy jplephem.ephem module, which reads the de421 package: "
                              "give kernel= the path of a JPL SPK file such as de421.bsp "
                              "(https://ssd.jpl.nasa.gov/ftp/eph/planets/bsp/)") from None
        try:
            import de421
        except ImportError:
            raise ImportError(f"JplBody without a kernel reads the de421 package, which is not installed: "
                              f"{_INSTALL}") from None
        self.ephemeris = Ephemeris(de421)

    def coverage(self, name: str) -> tuple[float, float]:
        return float(self.ephemeris.jalpha), float(self.ephemeris.jomega)

    def _barycentric(self, name: str, whole: np.ndarray, fraction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        p, v = self.ephemeris.position_and_velocity(name, whole, fraction)
        return np.asarray(p, dtype=float), np.asarray(v, dtype=float)

    def heliocentric(self, name: str, whole: np.ndarray, fraction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        sun_p, sun_v = self._barycentric("sun", whole, fraction)
        if name == "earth":
            emb_p, emb_v = self._barycentric("earthmoon", whole, fraction)
            moon_p, moon_v = self._barycentric("moon", whole, fraction)  # geocentric Moon
            share = self.ephemeris.earth_share  # 1 / (1 + EMRAT)
            p, v = emb_p - share * moon_p, emb_v - share * moon_v
        else:
            p, v = self._barycentric(name, whole, fraction)
        return p - sun_p, v - sun_v


@functools.lru_cache(maxsize=8)
def _spk_reader(path: str) -> _SpkReader:
    return _SpkReader(path)


@functools.lru_cache(maxsize=1)
def _legacy_reader() -> _LegacyReader:
    return _LegacyReader()

