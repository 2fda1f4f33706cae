"""Measure the package's ephemerides against JPL's DE421: ERFA (``ErfaBody``), Standish's J2000 mean elements on a
Kepler orbit (``KeplerBody(planet(name))``) and the B-spline fit the NLP evaluates (``EphemerisFit``).

Writes ``results/ephemeris/accuracy.json`` (every number, with its sampling) and the table of
``results/ephemeris/README.md`` between ``<!-- ephemeris-table:begin -->`` and ``<!-- ephemeris-table:end -->``::

    python scripts/ephemeris_accuracy.py                      # DE421 from the de421 package (pip install de421)
    python scripts/ephemeris_accuracy.py --kernel de421.bsp   # or from a JPL SPK file

All positions are heliocentric, ecliptic J2000, at TDB dates.  The comparisons sample 2025-01-01 to 2050-01-01
every 5 days; the fits are built over 2028-01-01 to 2036-01-01 and measure themselves against ERFA at the
midpoints between their samples (:func:`esail_ocp.ephemeris.fit`).  The Standish "earth" is the Earth-Moon
barycentre, compared here with the Earth (4700 km apart at most).
"""

from __future__ import annotations

import argparse
import json
import math
import re
from importlib.metadata import version
from pathlib import Path

import numpy as np

from esail_ocp.ephemeris import ErfaBody, JplBody, KeplerBody, fit, iso_date, parse_date
from esail_ocp.orbits import planet

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "results" / "ephemeris"
BEGIN, END = "<!-- ephemeris-table:begin -->", "<!-- ephemeris-table:end -->"
BODIES = ("earth", "venus", "mars", "mercury", "jupiter")
COMPARE = ("2025-01-01", "2050-01-01", 5.0)
FIT = ("2028-01-01", "2036-01-01")
MAS = 180.0 / math.pi * 3600.0e3


def _best_rotation(reference: np.ndarray, other: np.ndarray) -> tuple[np.ndarray, float]:
    """The small rotation w [rad] (ecliptic axes) that best takes ``other`` to ``reference`` (least squares,
    ``reference - other = w x other``), and the largest residual [m] once it is removed: a frame offset shows as
    a w common to every body and a residual much below the difference."""
    x, y, z = other[:, 0], other[:, 1], other[:, 2]
    zero = np.zeros_like(x)
    # w x r = (wy z - wz y, wz x - wx z, wx y - wy x), linear in w
    a = np.stack([np.stack([zero, z, -y], axis=-1), np.stack([-z, zero, x], axis=-1),
                  np.stack([y, -x, zero], axis=-1)], axis=1).reshape(-1, 3)
    d = (reference - other).ravel()
    w, *_ = np.linalg.lstsq(a, d, rcond=None)
    residual = np.linalg.norm((d - a @ w).reshape(-1, 3), axis=1)
    return w, float(np.max(residual))


def _difference(reference: np.ndarray, other: np.ndarray, jd: np.ndarray) -> dict:
    position = np.linalg.norm(reference[:, :3] - other[:, :3], axis=1) / 1e3
    velocity = np.linalg.norm(reference[:, 3:] - other[:, 3:], axis=1)
    return {"max_km": float(position.max()), "median_km": float(np.median(position)),
            "date_of_max": iso_date(float(jd[int(np.argmax(position))])),
            "at_2030_01_01_km": float(np.interp(parse_date("2030-01-01"), jd, position)),
            "max_velocity_m_s": float(velocity.max()), "median_velocity_m_s": float(np.median(velocity))}


def measure(kernel: str | None) -> dict:
    first, last, step = COMPARE
    jd = parse_date(first) + step * np.arange(int(round((parse_date(last) - parse_date(first)) / step)) + 1)
    fit_first, fit_last = (parse_date(d) for d in FIT)
    bodies = {}
    for name in BODIES:
        de = JplBody(name, kernel)
        reference = de.state(jd)
        erfa_state = ErfaBody(name).state(jd)
        kepler_state = KeplerBody(planet(name)).state(jd)
        w, residual = _best_rotation(reference[:, :3], erfa_state[:, :3])
        f = fit(ErfaBody(name), fit_first, fit_last)
        bodies[name] = {
            "erfa_vs_de421": _difference(reference, erfa_state, jd)
            | {"best_rotation_mas": [float(v * MAS) for v in w], "max_km_after_best_rotation": residual / 1e3},
            "kepler_standish_vs_de421": _difference(reference, kepler_state, jd),
            "fit_vs_erfa": {"step_days": f.step_days, "max_position_error_km": f.max_position_error / 1e3,
                            "max_velocity_error_m_s": f.max_velocity_error},
        }
    de = JplBody("earth", kernel)
    return {
        "generated_by": "scripts/ephemeris_accuracy.py",
        "frame": "heliocentric (body minus Sun), ecliptic J2000: equatorial axes rotated by 84381.448 arcsec",
        "reference": {"ephemeris": "DE421", "read_from": kernel or "the de421 package through jplephem.ephem",
                      "coverage": [iso_date(de.first_jd), iso_date(de.last_jd)]},
        "comparison_sampling": {"first": first, "last": last, "step_days": step, "samples": int(jd.size),
                                "time_scale": "TDB"},
        "fit_sampling": {"first": FIT[0], "last": FIT[1], "source": "ErfaBody",
                         "error_measured_at": "the midpoints between the fit's samples inside its range"},
        "best_rotation_note": "w [mas, ecliptic axes] minimising |DE421 - (ERFA + w x ERFA)| over the comparison "
                              "sampling; the IAU 2000 frame bias ICRS -> J2000 mean equator is about 23 mas",
        "versions": {name: version(name) for name in ("pyerfa", "jplephem", "casadi", "astropy")},
        "bodies": bodies,
    }


def _km(value: float) -> str:
    """Whole kilometres with thousands separators, or three digits below 100 km."""
    return f"{value:,.0f}" if value >= 100.0 else f"{value:.3g}"


def table(data: dict) -> str:
    rows = ["| body | ERFA vs DE421, max [km] | ERFA vs DE421, median [km] | Kepler (Standish J2000) vs DE421, "
            "max [km] | fit error, max [km] | fit error, max [m/s] |",
            "|---|---:|---:|---:|---:|---:|"]
    for name, b in data["bodies"].items():
        e, k, f = b["erfa_vs_de421"], b["kepler_standish_vs_de421"], b["fit_vs_erfa"]
        rows.append(f"| {name} | {_km(e['max_km'])} | {_km(e['median_km'])} | {_km(k['max_km'])} | "
                    f"{f['max_position_error_km']:.2g} | {f['max_velocity_error_m_s']:.2g} |")
    return "\n".join(rows)


def write_readme(text: str) -> None:
    path = OUT / "README.md"
    old = path.read_text() if path.exists() else ""
    if BEGIN not in old or END not in old:
        raise SystemExit(f"{path} must exist with the markers {BEGIN} and {END} (the table goes between them)")
    new = re.sub(re.escape(BEGIN) + ".*?" + re.escape(END), lambda _: f"{BEGIN}\n{text}\n{END}", old, flags=re.S)
    path.write_text(new)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--kernel", help="a JPL SPK file with DE421 (default: the de421 package)")
    args = parser.parse_args()
    data = measure(args.kernel)
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "accuracy.json").write_text(json.dumps(data, indent=2) + "\n")
    text = table(data)
    write_readme(text)
    print(text)


if __name__ == "__main__":
    main()
