"""Where Eq. (5) holds along a_c: the bands, their table, and the smoothness of t_f inside a structure.

:func:`eq5_bands` finds, in the records of a refined study
(:class:`esail_ocp.studies.refine.Refinement`), every interval of the axis where
the thrust time leaves Eq. (5), each edge bracketed by two verified cases;
:func:`write_band_table` writes them as a table (Markdown and CSV).
:func:`continuity_jumps` finds where t_f is not smooth in a_c although the
structure of the optimum does not change.

References
----------
Quarta & Mengali, Eq. (5) and the minimum-time rendezvous paragraph.
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from esail_ocp.mintime.record import eq5_holds
from esail_ocp.studies.records import is_finite
from esail_ocp.studies.refine import Refinement, lines
from esail_ocp.studies.store import atomic_write_text

__all__ = ["BAND_COLUMNS", "CONTINUITY_TOLERANCE", "Band", "BandEdge", "band_rows", "continuity_jumps", "edge_text",
           "eq5_bands", "write_band_table"]


@dataclass(frozen=True)
class BandEdge:
    """An edge of a band, bracketed by two solved cases (axis values in the record column's unit)."""

    outside: float
    inside: float

    @property
    def location(self) -> float:
        """The midpoint of the bracket."""
        return 0.5 * (self.outside + self.inside)

    @property
    def half_width(self) -> float:
        """Half the bracket: the edge lies within ``location +- half_width``."""
        return 0.5 * abs(self.inside - self.outside)


@dataclass(frozen=True)
class Band:
    """A contiguous interval of the axis where Eq. (5) fails (the thrust ratio leaves 1).

    ``lower`` / ``upper`` are None where the band reaches the end of the sampled range.
    """

    line: tuple
    lower: BandEdge | None
    upper: BandEdge | None
    cases: int
    largest_ratio: float
    at: float
    problem: str = ""
    alpha_max_deg: float = math.nan
    target_radius_au: float = math.nan


def eq5_bands(records: Iterable[Mapping[str, Any]], refinement: Refinement) -> list[Band]:
    """Every interval of the refined axis where ``|thrust_ratio_eq5 - 1| > ratio_tolerance``, per line.

    Only verified (``ok``) cases count; an edge is bracketed by the last case
    where Eq. (5) holds and the first where it fails (or the reverse).
    """
    bands = []
    for key, line in lines(records, refinement).items():
        ok = [r for r in line if r.get("status") == "ok" and is_finite(r.get("thrust_ratio_eq5"))]
        column = refinement.column
        k = 0
        while k < len(ok):
            if eq5_holds(ok[k], refinement.ratio_tolerance):
                k += 1
                continue
            start = k
            while k < len(ok) and not eq5_holds(ok[k], refinement.ratio_tolerance):
                k += 1
            inside = ok[start:k]
            worst = max(inside, key=lambda r: r["thrust_ratio_eq5"])
            lower = BandEdge(ok[start - 1][column], ok[start][column]) if start > 0 else None
            upper = BandEdge(ok[k][column], ok[k - 1][column]) if k < len(ok) else None
            bands.append(Band(key, lower, upper, len(inside), float(worst["thrust_ratio_eq5"]), float(worst[column]),
                              str(worst.get("problem")), worst.get("alpha_max_deg", math.nan),
                              worst.get("target_radius_au", math.nan)))
    return bands


BAND_COLUMNS: tuple[str, ...] = (
    "problem", "alpha_max_deg", "target_radius_au", "lower_edge_mm_s2", "lower_edge_pm_mm_s2",
    "upper_edge_mm_s2", "upper_edge_pm_mm_s2", "cases_inside", "largest_ratio", "largest_ratio_at_mm_s2",
)
"""Columns of ``eq5_bands.csv``: an edge is ``location +- half bracket``; empty where the band reaches the end of
the sampled range."""


def _edge(edge: Any) -> tuple[float | None, float | None]:
    return (None, None) if edge is None else (edge.location, edge.half_width)


def band_rows(records: Iterable[Mapping[str, Any]], refinement: Refinement) -> list[dict[str, Any]]:
    """One row per band of :func:`eq5_bands`, keys :data:`BAND_COLUMNS`."""
    records = list(records)
    rows = []
    for band in eq5_bands(records, refinement):
        lower, lower_pm = _edge(band.lower)
        upper, upper_pm = _edge(band.upper)
        rows.append({
            "problem": band.problem, "alpha_max_deg": band.alpha_max_deg,
            "target_radius_au": band.target_radius_au, "lower_edge_mm_s2": lower,
            "lower_edge_pm_mm_s2": lower_pm, "upper_edge_mm_s2": upper, "upper_edge_pm_mm_s2": upper_pm,
            "cases_inside": band.cases, "largest_ratio": band.largest_ratio, "largest_ratio_at_mm_s2": band.at,
        })
    return rows


def _cell(value: Any, digits: int = 4) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


def write_band_table(records: Iterable[Mapping[str, Any]], refinement: Refinement,
                     directory: str | os.PathLike) -> list[Path]:
    """Write ``eq5_bands.md`` and ``eq5_bands.csv`` in ``directory``; returns the paths.

    Only meaningful for a refinement along a_c (``refinement.column == "a_c_mm_s2"``).
    """
    directory = Path(directory)
    records = list(records)
    rows = band_rows(records, refinement)
    ok = sum(1 for r in records if r.get("status") == "ok")
    lines_md = [
        f"Bands of a_c where the thrust time leaves Eq. (5) by more than {refinement.ratio_tolerance:g} "
        f"(relative), from {ok} verified cases; each edge is the midpoint of a bracket of two verified cases, "
        f"one on each side (+- half the bracket). Written by esail_ocp.analysis.bands.write_band_table."
        + optima_disagreement_text(records),
        "",
        "| problem | alpha_max [deg] | lower edge [mm/s^2] | upper edge [mm/s^2] | cases inside | largest ratio "
        "| at a_c [mm/s^2] |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lower = "(below the range)" if r["lower_edge_mm_s2"] is None else \
            f"{r['lower_edge_mm_s2']:.4f} +- {r['lower_edge_pm_mm_s2']:.4f}"
        upper = "(above the range)" if r["upper_edge_mm_s2"] is None else \
            f"{r['upper_edge_mm_s2']:.4f} +- {r['upper_edge_pm_mm_s2']:.4f}"
        lines_md.append(f"| {r['problem']} | {_cell(r['alpha_max_deg'], 1)} | {lower} | {upper} | "
                        f"{r['cases_inside']} | {r['largest_ratio']:.5f} | {r['largest_ratio_at_mm_s2']:.4f} |")
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(BAND_COLUMNS)
    for r in rows:
        writer.writerow(["" if r[c] is None else (repr(r[c]) if isinstance(r[c], float) else r[c])
                         for c in BAND_COLUMNS])
    display = io.StringIO()  # the same table rounded for reading (the docs include it)
    writer = csv.writer(display, lineterminator="\n")
    writer.writerow(["target", "Eq. (5) fails from [mm/s^2]", "to [mm/s^2]", "cases inside", "largest ratio",
                     "at a_c [mm/s^2]"])
    for r in rows:
        writer.writerow([r["problem"], edge_text(r["lower_edge_mm_s2"], r["lower_edge_pm_mm_s2"], "(below)"),
                         edge_text(r["upper_edge_mm_s2"], r["upper_edge_pm_mm_s2"], "(end of range)"),
                         r["cases_inside"], f"{r['largest_ratio']:.4f}", f"{r['largest_ratio_at_mm_s2']:.4f}"])
    return [atomic_write_text(directory / "eq5_bands.md", "\n".join(lines_md) + "\n"),
            atomic_write_text(directory / "eq5_bands.csv", buffer.getvalue()),
            atomic_write_text(directory / "eq5_bands_display.csv", display.getvalue())]


def optima_disagreement_text(records: Iterable[Mapping[str, Any]]) -> str:
    """A sentence counting the verified cases whose known optima disagree on Eq. (5); empty if none were kept."""
    records = [r for r in records if r.get("status") == "ok" and r.get("optima_found") is not None]
    if not records:
        return ""
    n = sum(1 for r in records if r.get("eq5_optima_disagree"))
    return (f" Each case shows the shortest of the optima found for it; {n} of the {len(records)} verified cases "
            "with their optima kept have optima that disagree on whether Eq. (5) holds (eq5_optima_disagree).")


def edge_text(value: float | None, pm: float | None, missing: str) -> str:
    """A band edge as ``location ± half bracket`` [mm/s^2], or ``missing`` where the band reaches the range's end."""
    return missing if value is None else f"{value:.4f} ± {pm:.4f}"


CONTINUITY_TOLERANCE = 0.5
"""Relative change of the log-log slope d ln t_f / d ln a_c between neighbouring secants that counts as a
jump: on a grid 10 % apart in a_c a jump of t_f by ~4 % or more (t_f ~ a_c^-0.9 gives slopes near -0.9)."""


def continuity_jumps(records: Iterable[Mapping[str, Any]], tolerance: float = CONTINUITY_TOLERANCE,
                     ) -> list[tuple[Mapping[str, Any], Mapping[str, Any], Mapping[str, Any], float]]:
    """Triples of verified neighbours along a_c with one structure whose t_f is not smooth.

    For three neighbours ``a, b, c`` of a line (all ``ok``, the same number of coast arcs and of
    whole revolutions, the same verdict on Eq. (5) at ``Refinement.ratio_tolerance``), the log-log
    secant slopes of t_f over ``a-b`` and ``b-c`` must agree to ``tolerance`` (relative to the larger):
    where the structure does not change, t_f should be a smooth function of a_c.  Returns
    ``(a, b, c, relative change)`` for each triple that does not.
    """
    refinement = Refinement(axis="characteristic_acceleration")
    out = []
    for line in lines(records, refinement).values():
        ok = [r for r in line if r.get("status") == "ok" and isinstance(r.get("t_f_days"), float)
              and isinstance(r.get("thrust_ratio_eq5"), float)]

        def holds(x: Mapping[str, Any]) -> bool:
            return bool(eq5_holds(x, refinement.ratio_tolerance))

        def same(x: Mapping[str, Any], y: Mapping[str, Any]) -> bool:
            return (x.get("coast_arcs") == y.get("coast_arcs")
                    and math.floor(x.get("revolutions") or 0.0) == math.floor(y.get("revolutions") or 0.0)
                    and holds(x) == holds(y))

        for a, b, c in zip(ok[:-2], ok[1:-1], ok[2:]):
            if not (same(a, b) and same(b, c)):
                continue
            s1 = math.log(b["t_f_days"] / a["t_f_days"]) / math.log(b["a_c_mm_s2"] / a["a_c_mm_s2"])
            s2 = math.log(c["t_f_days"] / b["t_f_days"]) / math.log(c["a_c_mm_s2"] / b["a_c_mm_s2"])
            change = abs(s1 - s2) / max(abs(s1), abs(s2), 1e-12)
            if change > tolerance:
                out.append((a, b, c, change))
    return out

