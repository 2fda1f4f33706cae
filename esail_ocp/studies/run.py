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
``thrust_time``, ...).  :class:`MinTimeSolver` wraps the Ipopt solver.  Two
optional attributes of the solver are read: ``result_type`` (a class with
``save(path)`` and a ``load(path)`` classmethod, MinTimeResult by default),
whose JSON round trip keeps the warm-start caches of a restart, and
``source_modules`` (the modules hashed into ``solver_source_hash``, the
module defining the solver by default; see :mod:`esail_ocp.studies.provenance`).

Parallelism is over continuation *chains*: the cases of one line of the grid
(all axes fixed but the continuation axis) are cut into chains of consecutive
cases of near-equal estimated work (about ``Study.chain_length`` cases each,
:mod:`esail_ocp.studies.balance`); a chain runs in sweep order, its first case
cold, and distinct chains run at the same time, the one with the most
estimated work left first.  The cut depends on the study only, never on the
executor or the number of workers, so the numbers are the same whichever runs
them.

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
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from esail_ocp.mintime.record import constant_pitch_comparison
from esail_ocp.studies.adaptive import AdaptiveRounds
from esail_ocp.studies.balance import case_cost
from esail_ocp.studies.definition import AXES, Case, Study
from esail_ocp.studies.executors import ProgressBar, SerialExecutor, resolve_executor, usable_cores
from esail_ocp.studies.provenance import solver_source_hash
from esail_ocp.studies.store import JSONWarmStart, ResultStore
from esail_ocp.studies.tasks import MinTimeSolver, SolveCase, _Provenance, _run_case, _solver_id

__all__ = [
    "AXES", "Case", "MinTimeSolver", "ProgressBar", "SerialExecutor", "Study", "StudyExecutionError",
    "StudyResult", "constant_pitch_comparison", "run_study",
]

_SUMMARY_EVERY_CASE = 500
"""Up to this many cases the summary table is rewritten after every case ..."""
_SUMMARY_INTERVAL = 5.0
"""... beyond, at most every so many seconds [s] (and always at the end)."""


class StudyExecutionError(RuntimeError):
    """The executor itself failed (lost worker, broken pool); finished cases are kept."""


@dataclass(frozen=True)
class StudyResult:
    """What :func:`run_study` leaves: the records, in case order, and the files."""

    study: Study
    directory: Path
    records: tuple[dict[str, Any], ...]
    solved_now: int
    figures: tuple[Path, ...] = ()
    stale: int = 0
    """Stored records found on resume from another solver source (or from before the hash was recorded)."""
    resume_stale: bool = True
    """Whether those were kept (True) or solved again (False)."""
    repaired: int = 0
    """Cases that a re-solve from a neighbour improved (Study.refine): cross-solves and monotonicity repairs."""

    @property
    def summary_path(self) -> Path:
        """The CSV summary table."""
        return self.directory / "summary.csv"

    def count(self, status: str) -> int:
        """Number of cases with the given status ('ok', 'failed', 'unverified', 'error')."""
        return sum(1 for r in self.records if r.get("status") == status)

    @property
    def complete(self) -> bool:
        """True if every case of the study's grid has a record (refined cases come on top)."""
        return {c.case_id for c in self.study.cases()} <= {r.get("case_id") for r in self.records}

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
        if self.stale:
            lines.append(f"{self.stale} stored cases were solved by another solver source: "
                         + ("kept (resume_stale=False solves them again)" if self.resume_stale else "solved again"))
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
    resume_stale: bool = True,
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
        ``"tcp://HOST:PORT"`` (a client is opened and closed here).  A local pool lives for the whole
        call (grid and refinement rounds): its workers keep their solver caches; the chains with the most
        estimated work go first.
        The numbers do not depend on the executor (a cached NLP answers bit for bit as a fresh one).
    workers : int, optional
        Size of the local process pool; all cores by default.
    resume : bool
        Skip the cases already recorded in ``out_dir`` by the same solver.
    retry_failed : bool
        With ``resume``, solve again the recorded cases that did not succeed.
    resume_stale : bool
        With ``resume``, keep the recorded cases whose ``solver_source_hash``
        differs from the current solver's (or is missing: folders written
        before it was recorded).  They are never reused silently: they are
        counted in :attr:`StudyResult.stale`, named in its summary and a
        warning is issued; their rows keep the old hash and package version.
        Keeping them is the default because the hash covers every character
        of the solver's source, comments included, so most changes leave the
        numbers as they were, while solving a study again costs hours and
        would also discard the committed tables; pass ``False`` to solve the
        stale cases again after a change that matters.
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
    provenance = _Provenance(_solver_id(solver), solver_source_hash(solver))
    directory = Path(out_dir) if out_dir is not None else Path("results") / "studies" / study.name
    store = ResultStore(directory, JSONWarmStart(getattr(solver, "result_type", None)))
    with store:
        run = _StudyRun(study, store, solver, provenance, progress)
        known = store.load_records() if resume else {}
        run.attempted = store.load_attempts() if resume else set()
        stale = run.reuse(known, retry_failed, resume_stale)
        close = lambda: None  # noqa: E731
        if study.refine is not None and executor in (None, "process"):
            # one long-lived pool for the grid and every refinement round: its workers keep their solver caches
            executor, close = resolve_executor(executor, workers, max(len(run.chains), workers or usable_cores()))
        try:
            solved_now = run.solve_pending(executor, workers)
            repaired = 0
            if study.refine is not None:  # the refined cases a stopped run stored, back in their rows
                run.adopt_refined(known, retry_failed, resume_stale)
            for _ in range(study.refine.passes if study.refine is not None else 0):
                # bisect, then let the two sides of every structure change compete; repeat while that helps
                solved_now += run.refine(executor, workers, known, retry_failed, resume_stale)
                improved = run.cross_solve(executor, workers) if study.refine.cross_solve else 0
                if study.refine.repair_monotone:
                    improved += run.repair_monotone(executor, workers)
                if study.refine.repair_failed:
                    improved += run.repair_failed(executor, workers)
                repaired += improved
                if not improved:
                    break
        finally:
            close()
        solved_now += run.neighbour_solves
        stale += run.adopted_stale
        records = tuple(run.ordered())
        figures: tuple[Path, ...] = ()
        if plots and records:
            from esail_ocp.studies.plot import write_study_figures

            figures = tuple(write_study_figures(list(records), store.directory))
        if study.refine is not None and study.refine.axis == "characteristic_acceleration" and records:
            from esail_ocp.studies.bands import write_band_table

            figures += tuple(write_band_table(records, study.refine, store.directory))
    return StudyResult(study=study, directory=store.directory, records=records, solved_now=solved_now,
                       figures=figures, stale=stale, resume_stale=resume_stale, repaired=repaired)


class _StudyRun(AdaptiveRounds):
    """The cases of one run on a locked store: what is reused, what is solved, in which order."""

    def __init__(self, study: Study, store: ResultStore, solver: SolveCase, provenance: _Provenance,
                 progress: bool | Any) -> None:
        self.study, self.store, self.solver, self.provenance, self.progress = study, store, solver, provenance, progress
        self.cases = list(study.cases())
        self.chains = list(study.chains())
        self.records: dict[str, dict[str, Any]] = {}
        self.position = [0] * len(self.chains)
        self.warm: list[tuple[str, Any]] = [("", None)] * len(self.chains)
        self.in_flight: dict[cf.Future, int] = {}
        self.bar: ProgressBar | None = None
        self.attempted: set[str] = set()
        store.write_definition({**study.to_dict(), "solver": provenance.solver_id})

    def ordered(self) -> list[dict[str, Any]]:
        """The records known so far, in case order."""
        return [self.records[c.case_id] for c in self.cases if c.case_id in self.records]

    def reuse(self, known: dict[str, dict[str, Any]], retry_failed: bool, resume_stale: bool) -> int:
        """Take the stored records that need no new solve; returns the number of stale ones found."""
        stale = sum(self._reuse(c, known, retry_failed, resume_stale) for c in self.cases)
        if stale and resume_stale:
            warnings.warn(f"study {self.study.name!r}: {stale} stored cases in {self.store.directory} were solved by "
                          "another solver source (solver_source_hash differs or is missing) and are kept; "
                          "run_study(..., resume_stale=False) solves them again", stacklevel=3)
        self.store.write_summary(self.ordered())
        return stale

    def _reuse(self, c: Case, known: dict[str, dict[str, Any]], retry_failed: bool, resume_stale: bool) -> bool:
        """Take the stored record of case ``c`` if it needs no new solve; True if it is stale."""
        r = known.get(c.case_id)
        if r is None or r.get("solver") != self.provenance.solver_id:
            return False
        if r.get("status") != "ok" and retry_failed:
            return False
        stale = r.get("solver_source_hash") != self.provenance.source_hash
        if stale and not resume_stale:
            return True
        self.records[c.case_id] = {**r, "index": c.index, "study": self.study.name, "chain": c.chain,
                                   "chain_position": c.chain_position, "refinement_round": c.refinement_round}
        return stale

    def solve_pending(self, executor: Any, workers: int | None) -> int:
        """Solve every case without a record, chains in parallel; returns how many were solved."""
        if self.progress:
            stream = None if self.progress is True else self.progress
            self.bar = ProgressBar(len(self.cases), len(self.records), label=self.study.name, stream=stream)
            self.bar.draw()
        open_chains = sum(1 for chain in self.chains if any(c.case_id not in self.records for c in chain))
        pool, close = resolve_executor(executor, workers, open_chains)
        solved_now = 0
        last_summary = time.monotonic()
        try:
            # the open chain with the most estimated work first, so that the last to finish is not also the last
            # to start
            pending = [sum(case_cost(c.problem) for c in chain if c.case_id not in self.records)
                       for chain in self.chains]
            for k in sorted(range(len(self.chains)), key=lambda k: -pending[k]):
                self._submit_next(pool, k)
            while self.in_flight:
                finished, _ = cf.wait(list(self.in_flight), return_when=cf.FIRST_COMPLETED)
                for future in finished:
                    self._collect(future)
                    solved_now += 1
                    # the table is derived from the records; for big studies rewriting it is throttled
                    if len(self.cases) <= _SUMMARY_EVERY_CASE or time.monotonic() - last_summary > _SUMMARY_INTERVAL:
                        self.store.write_summary(self.ordered())
                        last_summary = time.monotonic()
                    self._submit_next(pool, self.in_flight.pop(future))
        finally:
            for future in self.in_flight:
                future.cancel()
            close()
            self.store.write_summary(self.ordered())
            if self.bar is not None:
                self.bar.close()
        return solved_now

    def _submit_next(self, pool: cf.Executor, k: int) -> None:
        """Submit the next case of chain ``k`` without a record, warm-started from its nearest solved neighbour."""
        chain = self.chains[k]
        while self.position[k] < len(chain) and chain[self.position[k]].case_id in self.records:
            done = self.records[chain[self.position[k]].case_id]
            if done.get("status") == "ok":
                solution = self.store.load_solution(done["case_id"])
                if solution is not None:
                    self.warm[k] = (done["case_id"], solution)
            self.position[k] += 1
        if self.position[k] < len(chain):
            source, guess = self.warm[k]
            future = pool.submit(_run_case, self.solver, self.study.name, chain[self.position[k]], guess, source,
                                 self.provenance, self.study.compare_cold)
            self.in_flight[future] = k

    def _collect(self, future: cf.Future) -> None:
        """Store the record of a finished case and move its chain on (the future stays in flight)."""
        k = self.in_flight[future]
        try:
            record, solution = future.result()
        except Exception as exc:
            raise StudyExecutionError(
                f"study {self.study.name!r}: the executor failed: {type(exc).__name__}: {exc}"
            ) from exc
        self.store.write_record(record, solution)
        self.records[record["case_id"]] = record
        if solution is not None:
            self.warm[k] = (record["case_id"], solution)
        self.position[k] += 1
        if self.bar is not None:
            self.bar.update(record["status"] == "ok")
