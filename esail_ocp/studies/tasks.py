"""The worker side of a study: the case solver and the task that solves one case.

Everything here runs in a worker (a process of a pool, a Dask worker, or in
the calling process for ``executor="serial"``): it must be picklable and
must never raise for a failure of the case itself, only for one of the
executor.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

from esail_ocp.interrupts import raise_if_interrupted
from esail_ocp.studies.definition import Case
from esail_ocp.studies.records import case_record

__all__ = ["MinTimeSolver", "Provenance", "SolveCase", "run_case", "solver_id"]

SolveCase = Callable[[Any, Any], Any]
"""``solve_case(problem, warm_start) -> result`` with the attributes of a MinTimeResult."""


# --------------------------------------------------------------------------- solvers


@dataclass(frozen=True)
class MinTimeSolver:
    """The Ipopt minimum-time solver as a picklable ``solve_case``.

    Parameters
    ----------
    options : Collocation, optional
        Numerical options passed to :func:`esail_ocp.mintime.solver.solve_min_time`.
    """

    options: Any = None
    source_modules: ClassVar[tuple[str, ...]] = ("esail_ocp.mintime", "esail_ocp.collocation", "esail_ocp.dynamics")
    """The code of the solver: what its ``solver_source_hash`` covers."""

    def __call__(self, problem: Any, warm_start: Any = None) -> Any:
        from esail_ocp.mintime.solver import solve_min_time

        return solve_min_time(problem, self.options, initial_guess=warm_start)

    def __str__(self) -> str:
        return "esail_ocp.mintime.solve_min_time"


def solver_id(solver: Any) -> str:
    """The ``solver`` column of a record: ``module.name`` of the case solver."""
    if isinstance(solver, MinTimeSolver):
        return str(solver)
    module = getattr(solver, "__module__", None) or type(solver).__module__
    name = getattr(solver, "__qualname__", None) or type(solver).__qualname__
    return f"{module}.{name}"


# --------------------------------------------------------------------------- worker task


@dataclass(frozen=True)
class Provenance:
    """Which solver a record comes from: ``solver`` and ``solver_source_hash``."""

    solver_id: str
    source_hash: str


def _solve_once(solve_case: SolveCase, study_name: str, case: Case, guess: Any, source: str,
                solver: Provenance) -> tuple[dict[str, Any], Any]:
    start = time.perf_counter()
    try:
        result, error = solve_case(case.problem, guess), None
    except Exception as exc:
        raise_if_interrupted()  # a Ctrl-C turned into an error by CasADi is no failure of the case
        result, error = None, f"{type(exc).__name__}: {exc}"
    raise_if_interrupted()  # nor is a verification it broke: no record for an interrupted case
    wall = time.perf_counter() - start
    try:
        record = case_record(study_name, case, result, error, wall, source, solver.solver_id, solver.source_hash)
    except Exception as exc:  # a malformed result is a failure of the case, not of the study
        record = case_record(study_name, case, None, f"bad result: {type(exc).__name__}: {exc}", wall, source,
                             solver.solver_id, solver.source_hash)
    record["start"] = "cold" if guess is None else "warm"
    return record, (result if record["status"] == "ok" else None)


def run_case(solve_case: SolveCase, study_name: str, case: Case, warm_start: Any, warm_start_from: str,
              solver: Provenance, compare_cold: bool = False) -> tuple[dict[str, Any], Any]:
    """Worker task: solve one case; never raises for a failure of the case itself.

    With ``compare_cold`` a warm-started case is solved cold as well and the
    lower t_f is kept; ``iterations`` and ``wall_time_s`` then count both solves.
    """
    record, solution = _solve_once(solve_case, study_name, case, warm_start, warm_start_from, solver)
    if not compare_cold or warm_start is None:
        return record, solution
    cold, cold_solution = _solve_once(solve_case, study_name, case, None, warm_start_from, solver)
    # a margin, so that round-off never flips the choice between equal optima
    cold_wins = cold["status"] == "ok" and (
        record["status"] != "ok" or cold["t_f_days"] < record["t_f_days"] * (1.0 - 1e-9))
    chosen, other = (cold, record) if cold_wins else (record, cold)
    chosen = {
        **chosen,
        "t_f_other_days": other["t_f_days"] if other["status"] == "ok" else None,
        "iterations": (chosen["iterations"] or 0) + (other["iterations"] or 0),
        "wall_time_s": chosen["wall_time_s"] + other["wall_time_s"],
    }
    return chosen, (cold_solution if cold_wins else solution)
