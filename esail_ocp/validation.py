"""Input checks shared by the public functions: each names the parameter and its range.

Every check converts its input once, rejects a wrong type with ``TypeError`` and a
wrong value (NaN, inf, out of range, wrong shape) with ``ValueError``, and the
message always names the argument, its unit and its allowed range, and shows the
offending element (with its index for an array), never a neighbouring valid one.
"""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np

from esail_ocp.constants import ALPHA_MAX_DEFAULT, MM_PER_S2, MU_SUN

__all__ = [
    "IPOPT_LINEAR_SOLVERS", "MAX_CHARACTERISTIC_ACCELERATION", "MAX_OUTPUT_TIMES", "MAX_PROPAGATION_REVOLUTIONS",
    "SPEED_OF_LIGHT",
    "as_real_array", "check_characteristic_acceleration", "check_finite", "check_pitch_angle", "check_positive",
    "check_propagation_span", "check_real_scalar", "check_state", "check_times", "check_tolerance", "lookup",
    "orbital_period",
]

T = TypeVar("T")

IPOPT_LINEAR_SOLVERS = ("mumps", "ma27", "ma57", "ma77", "ma86", "ma97", "pardiso", "pardisomkl", "spral", "wsmp",
                        "custom")
"""Values Ipopt 3.14 accepts for ``linear_solver``: any other makes CasADi raise when the NLP is built."""

SPEED_OF_LIGHT = 299_792_458.0
"""[m/s]: a state moving faster is a unit error (and overflows the integration), not a trajectory."""

MAX_OUTPUT_TIMES = 10_000_000
"""Largest number of output times of one propagation: 10^7 states are 320 MB, beyond any figure or table."""

MAX_PROPAGATION_REVOLUTIONS = 2_000.0
"""Largest propagation span, in periods of the initial orbit: at tolerance 1e-12 CVODES takes a few
hundred steps per revolution, so this bounds one call to well under a minute (the paper's longest
transfer is a few revolutions; a 100-year flyby horizon at 1 AU is 100)."""


def _shown(value) -> str:
    return f"{value:.6g}" if isinstance(value, float) else repr(value)


def as_real_array(name: str, value, unit: str = "") -> np.ndarray:
    """``value`` as a float array; TypeError naming ``name`` if it is not real numbers.

    Booleans, strings, complex numbers, None and ragged sequences are rejected:
    ``True`` silently taken as 1 m/s^2 is the kind of error this guards against.
    """
    unit_text = f" [{unit}]" if unit else ""
    if value is None or isinstance(value, (bool, np.bool_, str, bytes, complex, np.complexfloating)):
        raise TypeError(f"{name} must be a real number or an array of real numbers{unit_text}; "
                        f"got {type(value).__name__} {value!r}")
    try:
        arr = np.asarray(value)
    except ValueError as exc:  # ragged nested sequences
        raise TypeError(f"{name} must be a real number or a rectangular array of real numbers{unit_text}; "
                        f"got {type(value).__name__} ({exc})") from None
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be a real number or an array of real numbers{unit_text}; "
                        f"got {type(value).__name__} of dtype {arr.dtype}")
    return arr.astype(float, copy=False)


def _bad_element(arr: np.ndarray, bad: np.ndarray) -> str:
    """``'nan'`` or ``'-3 at index (2,)'``: the first offending element of ``arr``."""
    flat = np.flatnonzero(bad)
    first = int(flat[0])
    value = float(arr.ravel()[first])
    if arr.ndim == 0:
        return f"{value:.6g}"
    index = np.unravel_index(first, arr.shape)
    where = index[0] if len(index) == 1 else tuple(int(i) for i in index)
    more = f" ({flat.size} bad elements)" if flat.size > 1 else ""
    return f"{value:.6g} at index {where}{more}"


def check_finite(name: str, value, unit: str = "") -> np.ndarray:
    """``value`` as a float array with every element finite; else ValueError naming the bad element."""
    arr = as_real_array(name, value, unit)
    bad = ~np.isfinite(arr)
    if np.any(bad):
        unit_text = f" [{unit}]" if unit else ""
        raise ValueError(f"{name} must be finite{unit_text}, allowed range (-inf, inf) without NaN; "
                         f"got {_bad_element(arr, bad)}")
    return arr


def check_positive(name: str, value, unit: str):
    """Return ``value`` if every element is finite and > 0, else raise ValueError naming it."""
    arr = as_real_array(name, value, unit)
    if arr.size == 0:
        raise ValueError(f"{name} must be finite and > 0 {unit}, allowed range (0, inf); got an empty array")
    bad = ~(np.isfinite(arr) & (arr > 0.0))
    if np.any(bad):
        raise ValueError(f"{name} must be finite and > 0 {unit}, allowed range (0, inf); got {_bad_element(arr, bad)}")
    return value


def check_real_scalar(name: str, value, unit: str = "", low: float = -math.inf, high: float = math.inf,
                      *, low_open: bool = False, high_open: bool = False) -> float:
    """A finite real scalar in [low, high] (ends open on request) as a float; names ``name`` otherwise."""
    arr = as_real_array(name, value, unit)
    left, right = "(" if low_open or low == -math.inf else "[", ")" if high_open or high == math.inf else "]"
    allowed = f"{left}{low:g}, {high:g}{right}" + (f" {unit}" if unit else "")
    if arr.ndim != 0 and arr.size != 1:
        raise ValueError(f"{name} must be a single real number in {allowed}; got an array of shape {arr.shape}")
    x = float(arr.reshape(()))
    inside = math.isfinite(x) and (low < x if low_open else low <= x) and (x < high if high_open else x <= high)
    if not inside:
        if high == math.inf and low > -math.inf:
            bound = f" and {'>' if low_open else '>='} {low:g}" + (f" {unit}" if unit else "")
            raise ValueError(f"{name} must be finite{bound}, allowed range {allowed}; got {x:.6g}")
        raise ValueError(f"{name} must be a finite number in {allowed}; got {x:.6g}")
    return x


def check_tolerance(name: str, value) -> float:
    """An integrator tolerance: a finite number in (0, 1)."""
    return check_real_scalar(name, value, "", 0.0, 1.0, low_open=True, high_open=True)


MAX_CHARACTERISTIC_ACCELERATION = 1.0
"""Largest a_c [m/s^2]: 10^4 times the paper's 0.1 mm/s^2 and 170 times the Sun's gravity at 1 AU; more is a unit
error (mm/s^2 given as m/s^2), and near 1e297 m/s^2 a_c r_earth overflows."""


def check_characteristic_acceleration(value) -> float:
    """Validate a characteristic acceleration a_c [m/s^2]: in (0, 1) m/s^2 (the bad element is shown)."""
    arr = as_real_array("characteristic_acceleration", value, "m/s^2")
    bad = ~(np.isfinite(arr) & (arr > 0.0) & (arr < MAX_CHARACTERISTIC_ACCELERATION))
    if arr.size == 0 or np.any(bad):
        if arr.size:
            first = float(arr.ravel()[np.flatnonzero(bad)[0]])
            shown = f"{_bad_element(arr, bad)} m/s^2 = {first / MM_PER_S2:g} mm/s^2"
        else:
            shown = "an empty array"
        raise ValueError(
            "characteristic_acceleration must be > 0 m/s^2 (allowed range (0, 1) m/s^2, "
            f"MAX_CHARACTERISTIC_ACCELERATION; 0.1 mm/s^2 = 1e-4 m/s^2 in the paper); got {shown}"
        )
    return value


def check_pitch_angle(value, alpha_max: float = ALPHA_MAX_DEFAULT, allow_zero: bool = True):
    """Validate a pitch angle alpha [rad] against ``|alpha| <= alpha_max``.

    ``allow_zero=False`` also rejects alpha = 0, where Eq. (10) divides by tan(alpha).
    """
    alpha_max = check_real_scalar("alpha_max", alpha_max, "rad", 0.0, math.pi / 2, low_open=True, high_open=True)
    arr = as_real_array("pitch_angle", value, "rad")
    limit = np.degrees(alpha_max)
    bad = ~(np.isfinite(arr) & (np.abs(arr) <= alpha_max * (1 + 1e-12)))
    if arr.size == 0 or np.any(bad):
        shown = "an empty array" if arr.size == 0 else _bad_element(np.degrees(arr), bad)
        raise ValueError(
            f"pitch_angle must lie in [-{limit:g}, {limit:g}] deg (alpha_max); got {shown} deg"
        )
    if not allow_zero and np.any(arr == 0.0):
        raise ValueError(
            f"pitch_angle must be nonzero, in [-{limit:g}, 0) or (0, {limit:g}] deg: Eq. (10) divides by "
            "tan(alpha), and with alpha = 0 the angular momentum stays constant (no spiral)"
        )
    return value


def check_times(name: str, value, *, nonnegative: bool = False, increasing: bool = True, min_size: int = 1,
                max_size: int = MAX_OUTPUT_TIMES) -> np.ndarray:
    """A 1-D array of finite times [s], strictly increasing by default; names ``name`` otherwise.

    The size is checked before anything is allocated from it, and NaN or inf are
    rejected: a NaN output time sends CVODES into an endless loop.
    """
    arr = np.atleast_1d(as_real_array(name, value, "s"))
    if arr.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array of times [s]; got shape {arr.shape}")
    if not min_size <= arr.size <= max_size:
        raise ValueError(f"{name} must hold between {min_size} and {max_size} times [s]; got {arr.size}")
    check_finite(name, arr, "s")
    if nonnegative and np.any(arr < 0.0):
        raise ValueError(f"{name} must be >= 0 s, allowed range [0, inf); got {_bad_element(arr, arr < 0.0)} s")
    if increasing and arr.size > 1:
        steps = np.diff(arr) <= 0.0
        if np.any(steps):
            k = int(np.flatnonzero(steps)[0])
            raise ValueError(f"{name} must be strictly increasing [s]; element {k + 1} = {arr[k + 1]:.9g} "
                             f"does not exceed element {k} = {arr[k]:.9g}")
    return arr


def check_state(name: str, value) -> np.ndarray:
    """An SI state ``(r [m], theta [rad], r_dot [m/s], h [m^2/s])``: shape (4,), finite, r > 0.

    A radius of at most a few thousand metres (1.524 where 1.524 AU was meant) is
    accepted here: the dynamics are defined there; :mod:`esail_ocp.mintime.budget`
    rejects such transfers as physically meaningless.
    """
    arr = as_real_array(name, value)
    if arr.shape != (4,):
        raise ValueError(f"{name} must have shape (4,): (r [m], theta [rad], r_dot [m/s], h [m^2/s]); "
                         f"got shape {arr.shape}")
    check_finite(name, arr)
    if not arr[0] > 0.0:
        raise ValueError(f"{name}: the radius r = {name}[0] must be > 0 m, allowed range (0, inf); "
                         f"got {arr[0]:.6g} m")
    for label, speed in (("the radial velocity r_dot = " + name + "[2]", abs(arr[2])),
                         ("the circumferential velocity h / r = " + name + "[3] / " + name + "[0]",
                          abs(arr[3]) / arr[0])):
        if not speed < SPEED_OF_LIGHT:
            raise ValueError(f"{name}: {label} must be below the speed of light, allowed range "
                             f"(-{SPEED_OF_LIGHT:.6g}, {SPEED_OF_LIGHT:.6g}) m/s; got {speed:.6g} m/s")
    return arr


def orbital_period(radius: float) -> float:
    """Period of a circular heliocentric orbit of the given radius [s] (used to bound propagation spans)."""
    radius = float(radius)
    return 2.0 * math.pi * radius * math.sqrt(radius / MU_SUN)  # r^1.5 written so as not to overflow


def check_propagation_span(span: float, radius: float, name: str = "switch_times") -> None:
    """Reject a propagation longer than :data:`MAX_PROPAGATION_REVOLUTIONS` periods of the start orbit."""
    period = orbital_period(radius)
    revolutions = span / period if period > 0.0 else math.inf
    if revolutions > MAX_PROPAGATION_REVOLUTIONS:
        raise ValueError(
            f"{name} spans {span:.6g} s = {revolutions:.3g} periods of the initial orbit; at most "
            f"MAX_PROPAGATION_REVOLUTIONS = {MAX_PROPAGATION_REVOLUTIONS:g} are integrated in one call"
        )


def lookup(registry: dict[str, T], name: str, kind: str) -> T:
    """``registry[name]`` (a named problem, study or thrust law), case-insensitive with ``_`` and ``-`` interchangeable.

    Raises
    ------
    ValueError
        If nothing has that name; the message lists the known names of this ``kind``.
    """
    key = str(name).strip().lower().replace("_", "-")
    try:
        return registry[key]
    except KeyError:
        plural = "studies" if kind == "study" else kind + "s"
        raise ValueError(f"unknown {kind} {name!r}; known {plural}: {', '.join(sorted(registry))}") from None
