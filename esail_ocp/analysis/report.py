"""What is written beside a study's table after its run: the figures and, along a_c, the Eq. (5) band table.

``esail-ocp study`` calls :func:`write_study_outputs` once :func:`esail_ocp.studies.run.run_study`
has returned; the run itself writes only the records and the table.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from esail_ocp.analysis.bands import write_band_table
from esail_ocp.analysis.maps import MAP_MIN_ROWS, map_axis, write_map_figures
from esail_ocp.analysis.plot import write_line_figures

__all__ = ["write_study_figures", "write_study_outputs"]


def write_study_figures(records: Sequence[dict[str, Any]], directory: str | os.PathLike, dpi: int = 120) -> list[Path]:
    """Write the figures that the study's swept axes call for, as PNG in ``directory``.

    A study over a_c and a second axis (target radius or alpha_max) of at least
    :data:`~esail_ocp.analysis.maps.MAP_MIN_ROWS` values gets the maps of
    :func:`~esail_ocp.analysis.maps.write_map_figures` (and their CSV) instead of
    the lines of :func:`~esail_ocp.analysis.plot.write_line_figures`.

    Returns
    -------
    list of pathlib.Path
        The files written (none if no case is ok).
    """
    records = list(records)
    if not any(r.get("status") == "ok" for r in records):
        return []
    y_column = map_axis(records)
    if y_column is not None and len({r.get(y_column) for r in records}) >= MAP_MIN_ROWS:
        return write_map_figures(records, directory, dpi)  # a_c against a second axis: maps, not many lines
    return write_line_figures(records, directory, dpi)


def write_study_outputs(result: Any, plots: bool = True) -> list[Path]:
    """The figures (with ``plots``) and, for a study refined along a_c, the band table, beside the table (not for
    a study of rendezvous at dates: the bands are of the circle-to-circle Eq. 5).

    Parameters
    ----------
    result : StudyResult
        What :func:`esail_ocp.studies.run.run_study` returned.
    plots : bool
        Write the figures (the band table is written either way).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    records, refine = list(result.records), result.study.refine
    paths = write_study_figures(records, result.directory) if plots and records else []
    dated = any(r.get("departure_jd") is not None for r in records)  # a rendezvous: Eq. (5) is about circles
    if refine is not None and refine.axis == "characteristic_acceleration" and records and not dated:
        paths += write_band_table(records, refine, result.directory)
    return paths
