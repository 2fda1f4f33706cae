"""Two-dimensional maps of a study: a_c against the target radius, or against alpha_max.

A study that sweeps a_c and a second axis (``eq5-map-radius``, ``eq5-map-alpha``)
is drawn as maps over the (a_c, y) plane, one panel per base problem: a design
chart of t_f, the thrust ratio to Eq. (5) with the region where Eq. (5) holds
outlined, the coast fraction and the revolutions.  Each cell is one case of the
grid; a failed or unverified case is drawn as such (hatched) and never
interpolated over: contour lines stop at it.  The data of every map is written
beside the figures as ``map.csv``, one row per cell, and where Eq. (5) holds
along each row of a map as ``eq5_rows.csv`` (:func:`eq5_rows`).

References
----------
Quarta & Mengali, Eq. (5): the thrust time of a bang-coast optimum at |alpha| = alpha_max.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from esail_ocp.analysis.plot import save_png
from esail_ocp.constants import DAY, YEAR
from esail_ocp.mintime.record import eq5_holds
from esail_ocp.studies.records import csv_cell, is_finite
from esail_ocp.studies.refine import Refinement
from esail_ocp.studies.store import atomic_write_text

__all__ = ["EQ5_ROW_COLUMNS", "EQ5_TOLERANCE", "MAP_CSV_COLUMNS", "MAP_MIN_ROWS", "MAP_Y_COLUMNS", "MapGrid",
           "eq5_rows", "map_axis", "map_grids", "plot_coast_fraction_map", "plot_flight_time_map",
           "plot_revolutions_map", "plot_thrust_ratio_map", "write_eq5_rows", "write_map_csv", "write_map_figures"]

MAP_Y_COLUMNS: tuple[str, ...] = ("target_radius_au", "alpha_max_deg")
"""Record columns that can be the second axis of a map (a_c is always the first)."""

MAP_MIN_ROWS = 4
"""Values of the second axis from which a study's figures are maps rather than one line per value."""

EQ5_TOLERANCE = Refinement.ratio_tolerance
"""Eq. (5) holds in a cell when ``|thrust_ratio_eq5 - 1| <= EQ5_TOLERANCE`` (the tolerance of the
band table, :class:`esail_ocp.studies.refine.Refinement`: four orders above the solver's noise)."""

MAP_CSV_COLUMNS: tuple[str, ...] = (
    "problem", "a_c_mm_s2", "y_column", "y", "status", "t_f_days", "t_f_years", "thrust_ratio_eq5", "eq5_holds",
    "coast_fraction", "coast_arcs", "revolutions", "case_id", "optima_found", "eq5_optima_disagree",
)
"""Columns of ``map.csv``: one row per cell; the values are empty where the case is not ``ok``.

Each cell shows the shortest optimum the run found; ``optima_found`` counts the distinct ones and
``eq5_optima_disagree`` flags a cell whose known optima disagree on the Eq. (5) verdict
(:mod:`esail_ocp.studies.optima`; empty for a record written before they were kept)."""

_DAYS_PER_YEAR = YEAR / DAY
_STATUSES = ("ok", "unverified", "failed", "missing")


@dataclass(frozen=True)
class MapGrid:
    """The cells of one panel: a_c (columns) against ``y_column`` (rows).

    Attributes
    ----------
    label : str
        The base problem of the panel.
    y_column : str
        The record column of the rows (one of :data:`MAP_Y_COLUMNS`).
    a_c : numpy.ndarray
        Sorted a_c values [mm/s^2], shape (nx,).
    y : numpy.ndarray
        Sorted values of ``y_column``, shape (ny,).
    status : numpy.ndarray of str
        Shape (ny, nx): ``ok``, ``unverified``, ``failed`` (failed or error) or ``missing``.
    records : numpy.ndarray of object
        Shape (ny, nx): the record of each cell, or None.
    """

    label: str
    y_column: str
    a_c: np.ndarray
    y: np.ndarray
    status: np.ndarray
    records: np.ndarray

    def values(self, column: str) -> np.ndarray:
        """``column`` of every ``ok`` cell as float, NaN elsewhere (shape (ny, nx))."""
        out = np.full(self.status.shape, np.nan)
        for (i, j), record in np.ndenumerate(self.records):
            if self.status[i, j] == "ok":
                if is_finite(record.get(column)):
                    out[i, j] = record[column]
        return out

    def disagreements(self) -> np.ndarray:
        """True at every ``ok`` cell whose known optima disagree on the Eq. (5) verdict (shape (ny, nx))."""
        out = np.zeros(self.status.shape, dtype=bool)
        for (i, j), record in np.ndenumerate(self.records):
            out[i, j] = self.status[i, j] == "ok" and bool(record.get("eq5_optima_disagree"))
        return out

    def counts(self) -> dict[str, int]:
        """Cells per status."""
        return {s: int(np.count_nonzero(self.status == s)) for s in _STATUSES}


def _status(record: Mapping[str, Any]) -> str:
    status = record.get("status")
    if status in ("ok", "unverified"):
        return str(status)
    return "failed"


def map_axis(records: Sequence[Mapping[str, Any]]) -> str | None:
    """The second axis of a map study (a column of :data:`MAP_Y_COLUMNS` that varies with a_c), or None."""
    by_problem: dict[Any, list[Mapping[str, Any]]] = {}
    for r in records:
        by_problem.setdefault(r.get("problem"), []).append(r)
    for column in MAP_Y_COLUMNS:
        for group in by_problem.values():
            if len({r.get(column) for r in group}) > 1 and len({r.get("a_c_mm_s2") for r in group}) > 1:
                return column
    return None


def map_grids(records: Iterable[Mapping[str, Any]], y_column: str) -> list[MapGrid]:
    """One :class:`MapGrid` per base problem, over every a_c and ``y_column`` value its records have.

    The axes are the values found in the records: a finished study has a record (ok or not)
    for every case of its grid, so no column or row is missing there.

    Refined cases (``refinement_round`` > 0, off the grid) are left out: a cell is one grid case.
    """
    if y_column not in MAP_Y_COLUMNS:
        raise ValueError(f"y_column must be one of {MAP_Y_COLUMNS}, got {y_column!r}")
    groups: dict[str, list[Mapping[str, Any]]] = {}
    for r in records:
        if not r.get("refinement_round") and r.get("a_c_mm_s2") is not None and r.get(y_column) is not None:
            groups.setdefault(str(r.get("problem")), []).append(r)
    grids = []
    for label, group in groups.items():
        a_c = np.array(sorted({float(r["a_c_mm_s2"]) for r in group}))
        y = np.array(sorted({float(r[y_column]) for r in group}))
        status = np.full((len(y), len(a_c)), "missing", dtype=object)
        cells = np.full((len(y), len(a_c)), None, dtype=object)
        col = {v: j for j, v in enumerate(a_c)}
        row = {v: i for i, v in enumerate(y)}
        for r in group:
            i, j = row[float(r[y_column])], col[float(r["a_c_mm_s2"])]
            status[i, j], cells[i, j] = _status(r), r
        grids.append(MapGrid(label, y_column, a_c, y, status.astype(str), cells))
    return grids


# --------------------------------------------------------------------------- drawing


def _edges(values: np.ndarray, log: bool) -> np.ndarray:
    """Cell edges around sorted centres: midpoints (geometric if ``log``), the ends mirrored."""
    v = np.log(values) if log else np.asarray(values, dtype=float)
    if len(v) == 1:
        e = np.array([v[0] - 0.5, v[0] + 0.5]) if not log else np.array([v[0] - 0.05, v[0] + 0.05])
    else:
        mid = 0.5 * (v[1:] + v[:-1])
        e = np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])
    return np.exp(e) if log else e


def _y_log(grid: MapGrid) -> bool:
    return grid.y_column == "target_radius_au"


_Y_LABELS = {"target_radius_au": "target orbit radius r_f [AU]", "alpha_max_deg": "pitch limit alpha_max [deg]"}
_BODIES = {"Mercury": 0.387, "Venus": 0.723, "Earth": 1.0, "Mars": 1.524, "Jupiter": 5.2}


def _panels(grids: Sequence[MapGrid], title: str):
    import matplotlib.pyplot as plt

    n = len(grids)
    fig, axes = plt.subplots(1, n, figsize=(6.8 * n, 5.4), layout="constrained", squeeze=False, sharey=True)
    fig.suptitle(title)
    return fig, list(axes[0])


def _frame(ax, grid: MapGrid) -> tuple[np.ndarray, np.ndarray]:
    """Axes scales, labels, body markers; returns the cell edges (x, y)."""
    xe, ye = _edges(grid.a_c, True), _edges(grid.y, _y_log(grid))
    ax.set_xscale("log")
    if _y_log(grid):
        ax.set_yscale("log")
        for name, r in _BODIES.items():
            if ye[0] <= r <= ye[-1]:
                ax.axhline(r, color="0.35", lw=0.6, ls=":")
                ax.annotate(name, (xe[-1], r), xytext=(3, 0), textcoords="offset points", va="center",
                            fontsize=8, color="0.25", annotation_clip=False)
        from matplotlib.ticker import NullFormatter

        ax.set_yticks([0.4, 0.5, 0.7, 1.0, 1.5, 2, 3, 5])
        ax.set_yticklabels(["0.4", "0.5", "0.7", "1", "1.5", "2", "3", "5"])
        ax.yaxis.set_minor_formatter(NullFormatter())
    ax.set_xlim(xe[0], xe[-1])
    ax.set_ylim(ye[0], ye[-1])
    ax.set_xlabel("characteristic acceleration a_c [mm/s^2]")
    ax.set_ylabel(_Y_LABELS[grid.y_column])
    ax.set_title(grid.label)
    return xe, ye


def _not_ok(ax, grid: MapGrid, xe: np.ndarray, ye: np.ndarray) -> list:
    """Hatch the cells that are not ok (unverified: '//', failed or missing: 'xx'); returns legend handles."""
    from matplotlib.patches import Patch, Rectangle

    styles = {"unverified": ("////", "0.55", "unverified (re-integration misses the target)"),
              "failed": ("xxxx", "0.3", "failed (solver or budget)"),
              "missing": ("....", "0.7", "not solved yet")}
    handles = []
    for status, (hatch, colour, text) in styles.items():
        cells = np.argwhere(grid.status == status)
        for i, j in cells:
            ax.add_patch(Rectangle((xe[j], ye[i]), xe[j + 1] - xe[j], ye[i + 1] - ye[i], facecolor="white",
                                   edgecolor=colour, hatch=hatch, lw=0.0))
        if len(cells):
            handles.append(Patch(facecolor="white", edgecolor=colour, hatch=hatch, label=f"{text}: {len(cells)}"))
    return handles


def _legend(fig, handles: list) -> None:
    if handles:
        fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 2), fontsize=8,
                   frameon=False)


def _contour_lines(ax, grid: MapGrid, z: np.ndarray, levels: Sequence[float], fmt) -> None:
    """Labelled contour lines of ``z`` through the cell centres; NaN cells (not ok) break them."""
    finite = np.isfinite(z)
    if finite.sum() < 4:
        return
    inside = [v for v in levels if np.nanmin(z) < v < np.nanmax(z)]
    if not inside:
        return
    cs = ax.contour(grid.a_c, grid.y, np.ma.masked_invalid(z), levels=inside, colors="k", linewidths=0.7)
    ax.clabel(cs, fmt=fmt, fontsize=7, inline=True)


def plot_flight_time_map(grids: Sequence[MapGrid]):
    """Design chart: the minimum t_f over the (a_c, y) plane, colour in years, contours in days.

    Returns
    -------
    (matplotlib.figure.Figure, list of Axes)
    """
    from matplotlib.colors import LogNorm

    fig, axes = _panels(grids, "Minimum rendezvous time t_f (colour: years; lines: days)")
    t = [g.values("t_f_days") / _DAYS_PER_YEAR for g in grids]
    finite = np.concatenate([v[np.isfinite(v)] for v in t]) if t else np.array([])
    norm = LogNorm(vmin=finite.min(), vmax=finite.max()) if finite.size else None
    handles: list = []
    mesh = None
    for ax, grid, years in zip(axes, grids, t):
        xe, ye = _frame(ax, grid)
        mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(years), norm=norm, cmap="viridis", shading="flat")
        _contour_lines(ax, grid, years * _DAYS_PER_YEAR, (200, 300, 500, 700, 1000, 1500, 2000, 3000, 5000, 7000,
                                                          10000, 15000, 20000, 30000), lambda v: f"{v:g} d")
        handles = _not_ok(ax, grid, xe, ye) or handles
    if mesh is not None:
        fig.colorbar(mesh, ax=axes, label="t_f [years]")
    _legend(fig, handles)
    return fig, axes


def plot_thrust_ratio_map(grids: Sequence[MapGrid], tolerance: float = EQ5_TOLERANCE):
    """The thrust time over the Eq. (5) thrust time, |ratio - 1| in log colour, the Eq. (5) region outlined.

    Cells with ``|ratio - 1| <= tolerance`` are where the optimum is bang-coast at
    |alpha| = alpha_max with the thrust time of Eq. (5); the thick line runs along the
    cell edges between them and the verified cells where it fails.
    """
    from matplotlib.colors import LogNorm
    from matplotlib.lines import Line2D

    fig, axes = _panels(grids, f"Where Eq. (5) holds: thrust time / Eq. (5) (outlined: |ratio - 1| <= {tolerance:g})")
    norm = LogNorm(vmin=1e-9, vmax=1.0)
    mesh = None
    handles: list = [Line2D([], [], color="k", lw=2.0, label="edge of the Eq. (5) region")]
    marker = dict(ls="", marker="o", ms=3, mfc="none", mec="tab:cyan", mew=0.8)
    disagreeing = sum(int(g.disagreements().sum()) for g in grids)
    if disagreeing:  # the verdict shown rests on the shortest optimum found; another optimum's disagrees
        handles.append(Line2D([], [], label=f"optima disagree on Eq. (5): {disagreeing}", **marker))
    not_ok: list = []
    for ax, grid in zip(axes, grids):
        xe, ye = _frame(ax, grid)
        dev = np.abs(grid.values("thrust_ratio_eq5") - 1.0)
        mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(np.clip(dev, 1e-9, 1.0)), norm=norm, cmap="magma_r",
                             shading="flat")
        _outline(ax, np.where(np.isfinite(dev), dev <= tolerance, np.nan), xe, ye)
        cells = np.argwhere(grid.disagreements())
        if len(cells):
            ax.plot(grid.a_c[cells[:, 1]], grid.y[cells[:, 0]], **marker)
        not_ok = _not_ok(ax, grid, xe, ye) or not_ok
    if mesh is not None:
        fig.colorbar(mesh, ax=axes, label="|thrust time / Eq. (5) thrust time - 1|")
    _legend(fig, handles + not_ok)
    return fig, axes


def _outline(ax, inside: np.ndarray, xe: np.ndarray, ye: np.ndarray) -> None:
    """Draw the cell edges between neighbouring cells of which one is ``inside`` (1) and the other not (0).

    Cells that are NaN (not ok) have no verdict: no edge is drawn against them.
    """
    from matplotlib.collections import LineCollection

    segments = []
    ny, nx = inside.shape
    for i in range(ny):
        for j in range(nx):
            if j + 1 < nx and np.isfinite(inside[i, j] + inside[i, j + 1]) and inside[i, j] != inside[i, j + 1]:
                segments.append([(xe[j + 1], ye[i]), (xe[j + 1], ye[i + 1])])
            if i + 1 < ny and np.isfinite(inside[i, j] + inside[i + 1, j]) and inside[i, j] != inside[i + 1, j]:
                segments.append([(xe[j], ye[i + 1]), (xe[j + 1], ye[i + 1])])
    if segments:
        ax.add_collection(LineCollection(segments, colors="k", linewidths=1.6))


def _scalar_map(grids: Sequence[MapGrid], column: str, title: str, label: str, cmap: str, log: bool,
                levels: Sequence[float], fmt):
    from matplotlib.colors import LogNorm, Normalize

    fig, axes = _panels(grids, title)
    z = [g.values(column) for g in grids]
    finite = np.concatenate([v[np.isfinite(v)] for v in z]) if z else np.array([])
    if log:
        finite = finite[finite > 0]
    norm = None
    if finite.size:
        norm = LogNorm(finite.min(), finite.max()) if log else Normalize(finite.min(), finite.max())
    mesh = None
    handles: list = []
    for ax, grid, values in zip(axes, grids, z):
        xe, ye = _frame(ax, grid)
        shown = np.where(values > 0, values, np.nan) if log else values
        mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(shown), norm=norm, cmap=cmap, shading="flat")
        _contour_lines(ax, grid, values, levels, fmt)
        handles = _not_ok(ax, grid, xe, ye) or handles
    if mesh is not None:
        fig.colorbar(mesh, ax=axes, label=label)
    _legend(fig, handles)
    return fig, axes


def plot_coast_fraction_map(grids: Sequence[MapGrid]):
    """The fraction of t_f spent coasting over the (a_c, y) plane."""
    # no contour lines: the fraction oscillates from cell to cell with where in its last revolution the spiral
    # arrives, and lines through that would be noise
    return _scalar_map(grids, "coast_fraction", "Coast fraction of the minimum-time transfer", "coast time / t_f",
                       "cividis", False, (), lambda v: f"{v:g}")


def plot_revolutions_map(grids: Sequence[MapGrid]):
    """The revolutions about the Sun over the (a_c, y) plane (log colour)."""
    return _scalar_map(grids, "revolutions", "Revolutions about the Sun of the minimum-time transfer",
                       "revolutions", "plasma", True, (1, 2, 3, 5, 10, 20, 50), lambda v: f"{v:g} rev")


# --------------------------------------------------------------------------- where Eq. (5) holds, per row


EQ5_ROW_COLUMNS: tuple[str, ...] = (
    "problem", "y_column", "y", "cells", "ok", "unverified", "failed", "eq5_holds", "holds_below_mm_s2",
    "fails_at_mm_s2", "largest_ratio", "largest_ratio_at_mm_s2", "eq5_optima_disagree",
)
"""Columns of ``eq5_rows.csv``: one row of a map (fixed target radius or alpha_max) each.

``holds_below_mm_s2`` is the first sampled a_c (from below) where Eq. (5) fails, empty if it holds at
every verified sample; ``fails_at_mm_s2`` lists the runs of sampled a_c where it fails (``lo-hi`` each,
``;``-separated), a run broken by a cell that is not ok; ``eq5_optima_disagree`` counts the verified cells
whose known optima disagree on the Eq. (5) verdict (the row's verdict there rests on the shortest found)."""


def eq5_rows(grids: Sequence[MapGrid], tolerance: float = EQ5_TOLERANCE) -> list[dict[str, Any]]:
    """Where Eq. (5) holds along a_c in every row of the maps, at the grid's resolution."""
    rows = []
    for grid in grids:
        ratio = grid.values("thrust_ratio_eq5")
        for i, y in enumerate(grid.y):
            fails = [j for j in range(len(grid.a_c)) if np.isfinite(ratio[i, j])
                     and not eq5_holds(grid.records[i, j], tolerance)]
            runs: list[list[int]] = []
            for j in fails:
                if runs and runs[-1][-1] == j - 1:
                    runs[-1].append(j)
                else:
                    runs.append([j])
            finite = np.isfinite(ratio[i])
            worst = int(np.nanargmax(ratio[i])) if finite.any() else None
            counts = {s: int(np.count_nonzero(grid.status[i] == s)) for s in _STATUSES}
            rows.append({
                "problem": grid.label, "y_column": grid.y_column, "y": float(y), "cells": len(grid.a_c),
                "ok": counts["ok"], "unverified": counts["unverified"], "failed": counts["failed"] + counts["missing"],
                "eq5_holds": int(finite.sum()) - len(fails),
                "holds_below_mm_s2": float(grid.a_c[fails[0]]) if fails else None,
                "fails_at_mm_s2": "; ".join(f"{grid.a_c[r[0]]:.4g}-{grid.a_c[r[-1]]:.4g}" if len(r) > 1
                                            else f"{grid.a_c[r[0]]:.4g}" for r in runs),
                "largest_ratio": None if worst is None else float(ratio[i, worst]),
                "largest_ratio_at_mm_s2": None if worst is None else float(grid.a_c[worst]),
                "eq5_optima_disagree": int(np.count_nonzero(grid.disagreements()[i])),
            })
    return rows


def write_eq5_rows(grids: Sequence[MapGrid], path: str | os.PathLike, tolerance: float = EQ5_TOLERANCE) -> Path:
    """:func:`eq5_rows` as CSV (:data:`EQ5_ROW_COLUMNS`); returns the path."""
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=EQ5_ROW_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for row in eq5_rows(grids, tolerance):
        writer.writerow({k: csv_cell(v) for k, v in row.items()})
    path = Path(path)
    atomic_write_text(path, out.getvalue())
    return path


# --------------------------------------------------------------------------- files


def write_map_csv(grids: Sequence[MapGrid], path: str | os.PathLike, tolerance: float = EQ5_TOLERANCE) -> Path:
    """The cells of every panel as CSV (:data:`MAP_CSV_COLUMNS`), row by row; returns the path."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(MAP_CSV_COLUMNS)
    for grid in grids:
        for i, y in enumerate(grid.y):
            for j, a_c in enumerate(grid.a_c):
                r = grid.records[i, j] or {}
                shown = r if grid.status[i, j] == "ok" else {}
                get = shown.get
                ratio, t_f = get("thrust_ratio_eq5"), get("t_f_days")
                holds = None if ratio is None else eq5_holds(shown, tolerance)
                writer.writerow([csv_cell(v) for v in (
                    grid.label, float(a_c), grid.y_column, float(y), grid.status[i, j], t_f,
                    None if t_f is None else t_f / _DAYS_PER_YEAR, ratio, holds, get("coast_fraction"),
                    get("coast_arcs"), get("revolutions"), r.get("case_id"), get("optima_found"),
                    get("eq5_optima_disagree"))])
    path = Path(path)
    atomic_write_text(path, out.getvalue())
    return path


def write_map_figures(records: Sequence[Mapping[str, Any]], directory: str | os.PathLike,
                      dpi: int = 120) -> list[Path]:
    """The four maps as PNG, ``map.csv`` and ``eq5_rows.csv`` in ``directory``, if the records form a map.

    Returns
    -------
    list of pathlib.Path
        The files written (none if the records are not a map: no second axis varies with a_c).
    """
    y_column = map_axis(records)
    if y_column is None:
        return []
    grids = map_grids(records, y_column)
    directory = Path(directory)
    paths = [write_map_csv(grids, directory / "map.csv"), write_eq5_rows(grids, directory / "eq5_rows.csv")]
    for name, plot in (("map_flight_time", plot_flight_time_map), ("map_thrust_ratio", plot_thrust_ratio_map),
                       ("map_coast_fraction", plot_coast_fraction_map), ("map_revolutions", plot_revolutions_map)):
        paths.append(save_png(plot(grids)[0], directory, name, dpi))
    return paths
