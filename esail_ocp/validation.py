"""Input checks shared by the public functions: each names the parameter and its range."""

from __future__ import annotations

import numpy as np

from esail_ocp.constants import ALPHA_MAX_DEFAULT, MM_PER_S2


def check_positive(name: str, value, unit: str):
    """Return ``value`` if every element is finite and > 0, else raise ValueError naming it."""
    arr = np.asarray(value, dtype=float)
    if arr.size == 0 or not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        bad = arr[~(np.isfinite(arr) & (arr > 0))] if arr.size else arr
        shown = bad.ravel()[0] if bad.size else "an empty array"
        raise ValueError(f"{name} must be finite and > 0 {unit}, allowed range (0, inf); got {shown}")
    return value


def check_characteristic_acceleration(value) -> float:
    """Validate a characteristic acceleration a_c [m/s^2]: finite and positive."""
    arr = np.asarray(value, dtype=float)
    if arr.size == 0 or not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        shown = arr.ravel()[0] if arr.size else "an empty array"
        raise ValueError(
            "characteristic_acceleration must be > 0 m/s^2 (allowed range (0, inf); "
            f"0.1 mm/s^2 = 1e-4 m/s^2 in the paper); got {shown} m/s^2"
            + (f" = {float(shown) / MM_PER_S2:g} mm/s^2" if arr.size else "")
        )
    return value


def check_pitch_angle(value, alpha_max: float = ALPHA_MAX_DEFAULT, allow_zero: bool = True):
    """Validate a pitch angle alpha [rad] against ``|alpha| <= alpha_max``.

    ``allow_zero=False`` also rejects alpha = 0, where Eq. (10) divides by tan(alpha).
    """
    arr = np.asarray(value, dtype=float)
    limit = np.degrees(alpha_max)
    if not np.all(np.isfinite(arr)) or np.any(np.abs(arr) > alpha_max * (1 + 1e-12)):
        worst = arr.ravel()[np.argmax(np.where(np.isfinite(arr), np.abs(arr), np.inf).ravel())]
        raise ValueError(
            f"pitch_angle must lie in [-{limit:g}, {limit:g}] deg (alpha_max); got {np.degrees(worst):.6g} deg"
        )
    if not allow_zero and np.any(arr == 0.0):
        raise ValueError(
            f"pitch_angle must be nonzero, in [-{limit:g}, 0) or (0, {limit:g}] deg: Eq. (10) divides by "
            "tan(alpha), and with alpha = 0 the angular momentum stays constant (no spiral)"
        )
    return value
