"""Scripted studies: parameter sweeps with warm-started continuation.

A :class:`Study` is a base transfer (or several) plus the axes to sweep: the
characteristic acceleration, the target radius, the pitch limit alpha_max and,
for a phased rendezvous, the target's initial phase angle.  :func:`run_study`
solves every case, each warm-started from the nearest solved neighbour along
the sweep, on any executor, and writes each finished case at once to a
resumable store (:mod:`esail_ocp.store`).

The case solver is injectable: any picklable top-level callable
``solve_case(problem, warm_start) -> result`` whose result has the attributes
of :class:`esail_ocp.mintime.MinTimeResult` (``success``, ``flight_time``,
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
import hashlib
import itertools
import json
import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field, is_dataclass, replace
from pathlib import Path
from typing import Any

from .store import ResultStore, case_record, constant_pitch_comparison

__all__ = [
    "AXES", "Case", "MinTimeSolver", "ProgressBar", "SerialExecutor", "Study", "StudyExecutionError",
    "StudyResult", "constant_pitch_comparison", "run_study",
]

AXES: tuple[str, ...] = ("characteristic_acceleration", "target_radius", "alpha_max", "target_phase")
"""Sweepable fields of :class:`esail_ocp.problem.Transfer`, in grid order."""

SolveCase = Callable[[Any, Any], Any]

_SUMMARY_EVERY_CASE = 500
"""Up to this many cases the summary table is rewritten after every case ..."""
_SUMMARY_INTERVAL = 5.0
"""... beyond, at most every so many seconds [s] (and always at the end)."""


class StudyExecutionError(RuntimeError):
    """The executor itself failed (lost worker, broken pool); finished cases are kept."""


# --------------------------------------------------------------------------- definition


def _axis_values(name: str, values: Any) -> tuple[float, ...] | None:
    if values is None:
        return None
    if isinstance(values, (int, float)):
        values = (values,)
    try:
        values = tuple(values)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of numbers or None, got {values!r}") from None
    if not values:
        raise ValueError(f"{name}: the axis is empty; give at least one value or None to keep the base value")
    out = []
    for k, v in enumerate(values):
        try:
            v = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"{name}[{k}] must be a real number, got {v!r}") from None
        if not math.isfinite(v):
            raise ValueError(f"{name}[{k}] must be finite, got {v!r}")
        out.append(v)
    if len(set(out)) != len(out):
        raise ValueError(f"{name} has repeated values {out}; each case must be distinct")
    return tuple(out)


def _resolve_problem(problem: Any) -> Any:
    if isinstance(problem, str):
        from problems.transfers import get_problem

        try:
            return get_problem(problem)
        except ValueError as exc:
            raise ValueError(f"problem: {exc}") from None
    if not hasattr(problem, "with_overrides"):
        raise ValueError(f"problem must be a problem name or a Transfer, got {problem!r}")
    return problem


@dataclass(frozen=True)
class Case:
    """One solve of a study.

    Attributes
    ----------
    index : int
        Position in the study's case order (row of the summary table).
    case_id : str
        Hash of the case's physics and numerics: the key of its stored record.
    problem : Transfer
        The transfer to solve.
    chain, chain_position : int
        Continuation chain and position in it (0 = cold start).
    """

    index: int
    case_id: str
    problem: Any
    chain: int = 0
    chain_position: int = 0


@dataclass(frozen=True)
class Study:
    """A parameter sweep of the minimum-time transfer.

    Parameters
    ----------
    name : str
        Label of the study; also its default output folder name.
    problem : str, Transfer, or sequence of them
        Base transfer(s), by name (see :mod:`problems.transfers`) or as
        objects.  Several base problems are an outermost axis (for instance
        Earth-Mars and Earth-Venus over the same a_c grid).
    characteristic_acceleration : sequence of float, optional
        a_c values [m/s^2], each > 0.
    target_radius : sequence of float, optional
        Target orbit radii [m].
    alpha_max : sequence of float, optional
        Pitch limits [rad], each in (0, 90) deg.
    target_phase : sequence of float, optional
        Initial phase angles of the target body [rad] (phased rendezvous).
    product : {"grid", "zip"}
        ``"grid"``: every combination of the given axes; ``"zip"``: the axes
        taken together, element by element (all of the same length).
    continuation_axis : str, optional
        Axis along which each case warm-starts from its solved neighbour; by
        default the longest given axis.
    descending : bool
        Run each chain from the largest value of the continuation axis down
        (the default: for a_c, from the short easy transfers to the long
        many-revolution ones).
    chain_length : int
        Largest number of cases in one continuation chain; longer lines of the
        grid are cut into near-equal chains that run in parallel (1: every
        case cold).
    compare_cold : bool
        Solve every warm-started case cold as well and keep the lower t_f (and
        continue the chain from it).  Continuation follows one branch of local
        optima, past the point where another branch becomes better (the
        phasing revolution count of a phased rendezvous, say); this takes the
        better of the two at twice the cost.
    options : Collocation, optional
        Numerical options handed to the solver (part of each case's key).
    description : str
        One line for humans.

    Raises
    ------
    ValueError
        Before any solve, naming the bad field: an empty axis, an invalid
        value (for instance a negative a_c), an unknown problem name, axes of
        different lengths with ``product="zip"``, or any case that the
        transfer itself rejects.
    """

    name: str
    problem: Any
    characteristic_acceleration: Sequence[float] | None = None
    target_radius: Sequence[float] | None = None
    alpha_max: Sequence[float] | None = None
    target_phase: Sequence[float] | None = None
    product: str = "grid"
    continuation_axis: str | None = None
    descending: bool = True
    chain_length: int = 10
    compare_cold: bool = False
    options: Any = None
    description: str = ""
    _cases: tuple = field(default=(), init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731
        if not isinstance(self.name, str) or not self.name.strip() or "/" in self.name:
            raise ValueError(f"name must be a non-empty string without '/', got {self.name!r}")
        problems = self.problem if isinstance(self.problem, (list, tuple)) else (self.problem,)
        if not problems:
            raise ValueError("problem: the list of base problems is empty")
        resolved = tuple(_resolve_problem(p) for p in problems)
        set_("problem", resolved if len(resolved) > 1 else resolved[0])
        for axis in AXES:
            set_(axis, _axis_values(axis, getattr(self, axis)))
        if self.characteristic_acceleration is not None:
            for k, a_c in enumerate(self.characteristic_acceleration):
                if a_c <= 0.0:
                    raise ValueError(f"characteristic_acceleration[{k}] must be > 0 m/s^2, got {a_c!r}")
        if self.target_radius is not None:
            for k, r in enumerate(self.target_radius):
                if r <= 0.0:
                    raise ValueError(f"target_radius[{k}] must be > 0 m, got {r!r}")
        if self.alpha_max is not None:
            for k, a in enumerate(self.alpha_max):
                if not 0.0 < a < 0.5 * math.pi:
                    raise ValueError(f"alpha_max[{k}] must be in (0, 90) deg, got {math.degrees(a):.6g} deg")
        if self.product not in ("grid", "zip"):
            raise ValueError(f"product must be 'grid' or 'zip', got {self.product!r}")
        given = self.axes
        if self.product == "zip":
            lengths = {axis: len(values) for axis, values in given.items()}
            if len(set(lengths.values())) > 1:
                raise ValueError(f"product='zip' needs axes of one length, got lengths {lengths}")
        if self.continuation_axis is not None and self.continuation_axis not in given:
            raise ValueError(
                f"continuation_axis must be one of the given axes {tuple(given)}, got {self.continuation_axis!r}"
            )
        if isinstance(self.chain_length, bool) or not isinstance(self.chain_length, int) or self.chain_length < 1:
            raise ValueError(f"chain_length must be an integer >= 1, got {self.chain_length!r}")
        if not isinstance(self.compare_cold, bool):
            raise ValueError(f"compare_cold must be True or False, got {self.compare_cold!r}")
        set_("_cases", self._build_cases())

    # -- axes and cases

    @property
    def base_problems(self) -> tuple[Any, ...]:
        """The base transfer(s) as a tuple."""
        return self.problem if isinstance(self.problem, tuple) else (self.problem,)

    @property
    def axes(self) -> dict[str, tuple[float, ...]]:
        """The given (non-None) axes, by field name."""
        return {axis: getattr(self, axis) for axis in AXES if getattr(self, axis) is not None}

    @property
    def sweep_axis(self) -> str | None:
        """The continuation axis (given, or the longest given axis)."""
        given = self.axes
        if self.continuation_axis is not None or not given:
            return self.continuation_axis
        return max(given, key=lambda axis: len(given[axis]))  # first of the longest, in AXES order

    def _build_cases(self) -> tuple[Case, ...]:
        given = self.axes
        names = tuple(given)
        if self.product == "zip":
            combos = list(zip(*given.values())) if given else [()]
        else:
            combos = list(itertools.product(*given.values()))
        cases = []
        base_of: list[int] = []
        for b, base in enumerate(self.base_problems):
            for values in combos:
                overrides = dict(zip(names, values))
                try:
                    transfer = base.with_overrides(**overrides)
                except ValueError as exc:
                    shown = ", ".join(f"{k}={v:.6g}" for k, v in overrides.items())
                    raise ValueError(f"study {self.name!r}, case {len(cases)} ({base.name}; {shown}): {exc}") from None
                cases.append(Case(index=len(cases), case_id=_case_key(transfer, self.options), problem=transfer))
                base_of.append(b)
        if len({c.case_id for c in cases}) != len(cases):
            raise ValueError(f"study {self.name!r} defines the same case twice; check the axes and base problems")
        return self._assign_chains(cases, base_of)

    def _assign_chains(self, cases: list[Case], base_of: list[int]) -> tuple[Case, ...]:
        axis = self.sweep_axis
        if axis is None:
            return tuple(replace(c, chain=k) for k, c in enumerate(cases))
        others = [a for a in self.axes if a != axis]
        lines: dict[tuple, list[Case]] = {}
        for c in cases:
            if self.product == "zip":  # one line per base problem: the zipped order
                key: tuple = (base_of[c.index],)
            else:
                key = (base_of[c.index],) + tuple(getattr(c.problem, a) for a in others)
            lines.setdefault(key, []).append(c)
        out: dict[int, Case] = {}
        chain = 0
        for line in lines.values():
            line.sort(key=lambda c: getattr(c.problem, axis), reverse=self.descending)
            pieces = math.ceil(len(line) / self.chain_length)
            bounds = [round(k * len(line) / pieces) for k in range(pieces + 1)]
            for a, b in zip(bounds[:-1], bounds[1:]):
                for position, c in enumerate(line[a:b]):
                    out[c.index] = replace(c, chain=chain, chain_position=position)
                chain += 1
        return tuple(out[k] for k in range(len(cases)))

    def cases(self) -> tuple[Case, ...]:
        """All cases, in table order (base problem, then the axes in :data:`AXES` order)."""
        return self._cases

    def chains(self) -> tuple[tuple[Case, ...], ...]:
        """The continuation chains, each in solve order."""
        chains: dict[int, list[Case]] = {}
        for c in self._cases:
            chains.setdefault(c.chain, []).append(c)
        return tuple(tuple(sorted(v, key=lambda c: c.chain_position)) for _, v in sorted(chains.items()))

    def with_overrides(self, **changes: Any) -> Study:
        """A copy with some fields replaced (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly definition (SI units)."""
        return {
            "name": self.name,
            "description": self.description,
            "problem": [_asdict(p) for p in self.base_problems],
            **{axis: list(values) for axis, values in self.axes.items()},
            "product": self.product,
            "continuation_axis": self.sweep_axis,
            "descending": self.descending,
            "chain_length": self.chain_length,
            "compare_cold": self.compare_cold,
            "options": _asdict(self.options),
            "cases": len(self._cases),
            "chains": len(self.chains()),
        }


def _asdict(obj: Any) -> Any:
    if obj is None:
        return None
    if is_dataclass(obj) and not isinstance(obj, type):
        return asdict(obj)
    return repr(obj)


def _case_key(problem: Any, options: Any) -> str:
    """Hash of the physics and the effective numerics of a case: the key of its record.

    ``options=None`` is hashed as the solver's default ``Collocation()``, so that
    records solved under old defaults are not taken for new ones.
    """
    if options is None:
        from .problem import Collocation

        options = Collocation()
    payload = json.dumps({"problem": _asdict(problem), "options": _asdict(options)}, sort_keys=True, default=repr)
    return "c" + hashlib.sha1(payload.encode()).hexdigest()[:12]


# --------------------------------------------------------------------------- solvers


@dataclass(frozen=True)
class MinTimeSolver:
    """The Ipopt minimum-time solver as a picklable ``solve_case``.

    Parameters
    ----------
    options : Collocation, optional
        Numerical options passed to :func:`esail_ocp.mintime.solve_min_time`.
    """

    options: Any = None

    def __call__(self, problem: Any, warm_start: Any = None) -> Any:
        from .mintime import solve_min_time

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


# --------------------------------------------------------------------------- execution


class SerialExecutor(cf.Executor):
    """Runs each task in the calling process when it is submitted."""

    def submit(self, fn, /, *args, **kwargs):  # noqa: D102
        future: cf.Future = cf.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:
            future.set_exception(exc)
        return future


def _usable_cores() -> int:
    """Cores this process may run on (the affinity mask, which a container or taskset narrows)."""
    try:
        return len(os.sched_getaffinity(0)) or 1
    except AttributeError:  # not on every platform
        return os.cpu_count() or 1


def _is_dask_client(obj: Any) -> bool:
    return type(obj).__module__.startswith("distributed") and hasattr(obj, "get_executor")


def _resolve_executor(executor: Any, workers: int | None, n_chains: int):
    """``(concurrent.futures.Executor, close)`` for the ``executor`` argument of :func:`run_study`."""
    if isinstance(executor, cf.Executor):
        return executor, lambda: None
    if _is_dask_client(executor):
        return executor.get_executor(pure=False), lambda: None
    if isinstance(executor, str) and "://" in executor:
        try:
            from distributed import Client
        except ImportError:
            raise ImportError("a Dask scheduler needs the optional extra: pip install 'esail-ocp[dask]'") from None
        client = Client(executor)
        return client.get_executor(pure=False), client.close
    if executor == "serial":
        return SerialExecutor(), lambda: None
    if executor in (None, "process"):
        if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
            raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
        n = min(workers or _usable_cores(), n_chains)
        if n <= 1 and executor is None:
            return SerialExecutor(), lambda: None
        pool = cf.ProcessPoolExecutor(max_workers=max(n, 1))
        return pool, lambda: pool.shutdown(wait=True, cancel_futures=True)
    raise ValueError(
        "executor must be None, 'serial', 'process', a concurrent.futures.Executor, "
        f"a distributed.Client or a scheduler address 'tcp://HOST:PORT'; got {executor!r}"
    )


class ProgressBar:
    """A one-line progress bar with an ETA, on stderr by default.

    On a terminal the line is redrawn in place; elsewhere (a log file, CI)
    one line is printed per finished case.
    """

    def __init__(self, total: int, done: int = 0, label: str = "", stream: Any = None, width: int = 28) -> None:
        self.total, self.done, self.label, self.width = total, done, label, width
        self.stream = sys.stderr if stream is None else stream
        self.failed = 0
        self._start_done = done
        self._start = time.monotonic()
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())

    @staticmethod
    def _clock(seconds: float) -> str:
        if not math.isfinite(seconds):
            return "--:--"
        seconds = int(round(seconds))
        return f"{seconds // 3600:d}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"

    def line(self) -> str:
        """The current progress line."""
        fraction = self.done / self.total if self.total else 1.0
        filled = int(round(self.width * fraction))
        elapsed = time.monotonic() - self._start
        new = self.done - self._start_done
        eta = elapsed / new * (self.total - self.done) if new else math.inf
        failed = f" {self.failed} failed" if self.failed else ""
        return (f"{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total} "
                f"{100 * fraction:3.0f}%{failed} elapsed {self._clock(elapsed)} eta {self._clock(eta)}")

    def update(self, ok: bool = True) -> None:
        """Count one finished case and redraw."""
        self.done += 1
        self.failed += 0 if ok else 1
        self.draw()

    def draw(self) -> None:
        """Write the line (in place on a terminal)."""
        self.stream.write(("\r" + self.line()) if self._tty else (self.line() + "\n"))
        self.stream.flush()

    def close(self) -> None:
        """End the line."""
        if self._tty:
            self.stream.write("\n")
            self.stream.flush()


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
    pool, close = _resolve_executor(executor, workers, open_chains)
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
        from .study_plot import write_study_figures

        figures = tuple(write_study_figures(ordered(), store.directory))
    return StudyResult(study=study, directory=store.directory, records=tuple(ordered()), solved_now=solved_now,
                       figures=figures)
