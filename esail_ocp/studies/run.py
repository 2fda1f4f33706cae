"""Scripted studies: parameter sweeps with warm-started continuation.

A :class:`Study` is a base transfer (or several) plus the axes to sweep: the
characteristic acceleration, the target radius, the pitch limit alpha_max and,
for a phased rendezvous, the target's initial phase angle.  :func:`run_study`
solves every case, each warm-started from the nearest solved neighbour along
the sweep, on any executor, and writes each finished case at once to a
resumable store (:mod:`esail_ocp.studies.store`).

The case solver is injectable: any picklable top-level callable
``solve_case(problem, warm_start) -> result`` whose result has the attributes
of :class:`esail_ocp.mintime.result.MinTimeResult` (``success``, ``flight_time``,
``thrust_time``, ...).  :class:`MinTimeSolver` wraps the Ipopt solver.

Parallelism is over continuation *chains*: the cases of one line of the grid
(all axes fixed but the continuation axis) are cut into chains of at most
``Study.chain_length`` consecutive cases; a chain runs in sweep order, its
first case cold, and distinct chains run at the same time.  The cut depends on
the study only, never on the executor or the number of workers, so the numbers
are the same whichever runs them.

References
----------
Quarta & Mengali, "Trajectory Approximation for Low-Performance Electric Sail
with Constant Thrust Angle": Eq. (5) (thrust time of a bang-coast optimum) and
Eqs. (5)-(6) (constant-pitch flight time to a radius).
"""

from __future__ import annotations

import concurrent.futures as cf
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from esail_ocp.studies.definition import AXES, Case, Study
from esail_ocp.studies.executors import ProgressBar, SerialExecutor, resolve_executor
from esail_ocp.studies.store import ResultStore, case_record, constant_pitch_comparison

__all__ = [
    "AXES", "Case", "MinTimeSolver", "ProgressBar", "SerialExecutor", "Study", "StudyExecutionError",
    "StudyResult", "constant_pitch_comparison", "run_study",
]

SolveCase = Callable[[Any, Any], Any]

_SUMMARY_EVERY_CASE = 500
"""Up to this many cases the summary table is rewritten after every case ..."""
_SUMMARY_INTERVAL = 5.0
"""... beyond, at most every so many seconds [s] (and always at the end)."""


class StudyExecutionError(RuntimeError):
    """The executor itself failed (lost worker, broken pool); finished cases are kept."""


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

    def __call__(self, problem: Any, warm_start: Any = None) -> Any:
        from esail_ocp.mintime.solver import solve_min_time

        return solve_min_time(problem, self.options, initial_guess=warm_start)

    def __str__(self) -> str:
        return "esail_ocp.mintime.solve_min_time"


def _solver_id(solver: Any) -> str:
    if isinstance(solver, MinTimeSolver):
        return str(solver)
    module = getattr(solver, "__module__", None) or type(solver).__module__
    name = getattr(solver, "__qualname__", None) or type(solver).__qualname__
    return f"{module}.{name}"


# --------------------------------------------------------------------------- worker task


def _solve_once(solve_case: SolveCase, study_name: str, case: Case, guess: Any, source: str,
                solver_id: str) -> tuple[dict[str, Any], Any]:
    start = time.perf_counter()
    try:
        result, error = solve_case(case.problem, guess), None
    except Exception as exc:
        result, error = None, f"{type(exc).__name__}: {exc}"
    wall = time.perf_counter() - start
    try:
        record = case_record(study_name, case, result, error, wall, source, solver_id)
    except Exception as exc:  # a malformed result is a failure of the case, not of the study
        record = case_record(study_name, case, None, f"bad result: {type(exc).__name__}: {exc}", wall, source,
                             solver_id)
    record["start"] = "cold" if guess is None else "warm"
    return record, (result if record["status"] == "ok" else None)


def _run_case(solve_case: SolveCase, study_name: str, case: Case, warm_start: Any, warm_start_from: str,
              solver_id: str, compare_cold: bool = False) -> tuple[dict[str, Any], Any]:
    """Worker task: solve one case; never raises for a failure of the case itself.

    With ``compare_cold`` a warm-started case is solved cold as well and the
    lower t_f is kept; ``iterations`` and ``wall_time_s`` then count both solves.
    """
    record, solution = _solve_once(solve_case, study_name, case, warm_start, warm_start_from, solver_id)
    if not compare_cold or warm_start is None:
        return record, solution
    cold, cold_solution = _solve_once(solve_case, study_name, case, None, warm_start_from, solver_id)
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


@dataclass(frozen=True)
class StudyResult:
    """What :func:`run_study` leaves: the records, in case order, and the files."""

    study: Study
    directory: Path
    records: tuple[dict[str, Any], ...]
    solved_now: int
    figures: tuple[Path, ...] = ()

    @property
    def summary_path(self) -> Path:
        """The CSV summary table."""
        return self.directory / "summary.csv"

    def count(self, status: str) -> int:
        """Number of cases with the given status ('ok', 'failed', 'unverified', 'error')."""
        return sum(1 for r in self.records if r.get("status") == status)

    @property
    def complete(self) -> bool:
        """True if every case of the study has a record."""
        return len(self.records) == len(self.study.cases())

    def column(self, name: str) -> list[Any]:
        """One column of the table, in case order."""
        return [r.get(name) for r in self.records]

    def summary(self) -> str:
        """A few lines a person can read."""
        ok = self.count("ok")
        bad = {s: self.count(s) for s in ("failed", "unverified", "error") if self.count(s)}
        lines = [f"study {self.study.name}: {len(self.records)}/{len(self.study.cases())} cases, {ok} ok"
                 + (", " + ", ".join(f"{n} {s}" for s, n in bad.items()) if bad else "")
                 + f" ({self.solved_now} solved in this run)", f"table: {self.summary_path}"]
        lines += [f"figure: {p}" for p in self.figures]
        return "\n".join(lines)


def run_study(
    study: Study,
    out_dir: str | os.PathLike | None = None,
    *,
    solve_case: SolveCase | None = None,
    executor: Any = None,
    workers: int | None = None,
    resume: bool = True,
    retry_failed: bool = False,
    progress: bool | Any = True,
    plots: bool = True,
) -> StudyResult:
    """Solve every case of a study, writing each result as soon as it is known.

    Parameters
    ----------
    study : Study
        The sweep (already validated by its constructor).
    out_dir : path-like, optional
        Study folder; ``results/studies/<study.name>`` by default.
    solve_case : callable, optional
        Picklable ``solve_case(problem, warm_start) -> result``; by default
        :class:`MinTimeSolver` with ``study.options``.
    executor : optional
        ``None`` (a local process pool on all cores, or in-process if there is
        only one chain or ``workers=1``), ``"serial"``, ``"process"``, any
        :class:`concurrent.futures.Executor` (left open), a
        ``distributed.Client`` (left open), or a Dask scheduler address
        ``"tcp://HOST:PORT"`` (a client is opened and closed here).
    workers : int, optional
        Size of the local process pool; all cores by default.
    resume : bool
        Skip the cases already recorded in ``out_dir`` by the same solver.
    retry_failed : bool
        With ``resume``, solve again the recorded cases that did not succeed.
    progress : bool or file
        Draw a progress bar on stderr (or on the given stream).
    plots : bool
        Write the study's figures beside the table at the end.

    Returns
    -------
    StudyResult

    Raises
    ------
    StudyExecutionError
        If the executor itself fails (a worker process dies, the scheduler is
        lost); every case finished before is stored.
    RuntimeError
        If another run is writing to the same folder.
    """
    solver = MinTimeSolver(study.options) if solve_case is None else solve_case
    solver_id = _solver_id(solver)
    store = ResultStore(Path(out_dir) if out_dir is not None else Path("results") / "studies" / study.name)
    with store:
        return _run_locked(study, store, solver, solver_id, executor, workers, resume, retry_failed, progress, plots)


def _run_locked(study: Study, store: ResultStore, solver: SolveCase, solver_id: str, executor: Any,
                workers: int | None, resume: bool, retry_failed: bool, progress: bool | Any,
                plots: bool) -> StudyResult:
    cases = study.cases()
    chains = study.chains()
    store.write_definition({**study.to_dict(), "solver": solver_id})
    known = store.load_records() if resume else {}
    records: dict[str, dict[str, Any]] = {}
    for c in cases:
        r = known.get(c.case_id)
        if r is not None and r.get("solver") == solver_id and (r.get("status") == "ok" or not retry_failed):
            records[c.case_id] = {**r, "index": c.index, "study": study.name, "chain": c.chain,
                                  "chain_position": c.chain_position}

    def ordered() -> list[dict[str, Any]]:
        return [records[c.case_id] for c in cases if c.case_id in records]

    store.write_summary(ordered())
    bar = None
    if progress:
        bar = ProgressBar(len(cases), len(records), label=study.name, stream=None if progress is True else progress)
        bar.draw()
    position = [0] * len(chains)
    warm: list[tuple[str, Any]] = [("", None)] * len(chains)
    in_flight: dict[cf.Future, int] = {}
    open_chains = sum(1 for chain in chains if any(c.case_id not in records for c in chain))
    pool, close = resolve_executor(executor, workers, open_chains)
    solved_now = 0
    last_summary = time.monotonic()

    def submit_next(k: int) -> None:
        chain = chains[k]
        while position[k] < len(chain) and chain[position[k]].case_id in records:
            done = records[chain[position[k]].case_id]
            if done.get("status") == "ok":  # nearest solved neighbour of the next pending case
                solution = store.load_solution(done["case_id"])
                if solution is not None:
                    warm[k] = (done["case_id"], solution)
            position[k] += 1
        if position[k] < len(chain):
            case = chain[position[k]]
            source, guess = warm[k]
            future = pool.submit(_run_case, solver, study.name, case, guess, source, solver_id, study.compare_cold)
            in_flight[future] = k

    try:
        for k in range(len(chains)):
            submit_next(k)
        while in_flight:
            finished, _ = cf.wait(list(in_flight), return_when=cf.FIRST_COMPLETED)
            for future in finished:
                k = in_flight.pop(future)
                try:
                    record, solution = future.result()
                except Exception as exc:
                    raise StudyExecutionError(
                        f"study {study.name!r}: the executor failed: {type(exc).__name__}: {exc}"
                    ) from exc
                store.write_record(record, solution)
                records[record["case_id"]] = record
                solved_now += 1
                # the table is derived from the records; for big studies rewriting it is throttled
                if len(cases) <= _SUMMARY_EVERY_CASE or time.monotonic() - last_summary > _SUMMARY_INTERVAL:
                    store.write_summary(ordered())
                    last_summary = time.monotonic()
                if solution is not None:
                    warm[k] = (record["case_id"], solution)
                position[k] += 1
                if bar is not None:
                    bar.update(record["status"] == "ok")
                submit_next(k)
    finally:
        for future in in_flight:
            future.cancel()
        close()
        store.write_summary(ordered())
        if bar is not None:
            bar.close()
    figures: tuple[Path, ...] = ()
    if plots and records:
        from esail_ocp.studies.plot import write_study_figures

        figures = tuple(write_study_figures(ordered(), store.directory))
    return StudyResult(study=study, directory=store.directory, records=tuple(ordered()), solved_now=solved_now,
                       figures=figures)
