"""The record of a study case and the resumable store: one JSON record per case, a CSV summary.

Layout of a study folder::

    study.json               the study definition (informative; not read back)
    summary.csv              one row per finished case, in case order
    cases/<case_id>.json     the record of one case
    cases/<case_id>.warm.pkl the solved result, kept as warm start for a restart

Every file is written to a temporary file in the same folder and moved into
place with :func:`os.replace`, which is atomic on POSIX and Windows: a study
killed at any instant (``kill -9``) leaves either the old or the new file,
never a torn one.  The CSV is regenerated from the records, so it can never
hold a duplicated or partial row; records are keyed by a hash of the case's
physics and numerics (see :func:`esail_ocp.studies.run.Study.cases`), so a restart,
or a run over a changed grid, reuses exactly the cases that were solved.

The ``.warm.pkl`` files are a local cache of the full solution, used only to
warm-start the neighbour of a finished case after a restart; losing them costs
a cold start, never a wrong record.  They are pickles: load only folders you
wrote yourself.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import pickle
import tempfile
from collections.abc import Iterable, Mapping
from functools import lru_cache
from pathlib import Path
from typing import Any

from esail_ocp.constants import AU, DAY, MM_PER_S2

__all__ = [
    "RECORD_COLUMNS", "ResultStore", "atomic_write_bytes", "atomic_write_text", "case_record",
    "constant_pitch_comparison", "read_summary",
]

RECORD_COLUMNS: tuple[str, ...] = (
    # identity and continuation
    "study", "index", "case_id", "problem", "chain", "chain_position", "warm_start_from", "start",
    # parameters of the case
    "initial_radius_au", "target_radius_au", "a_c_mm_s2", "alpha_max_deg", "target_phase_deg", "coasting",
    # outcome
    "status", "reason", "solver_status",
    # minimum-time optimum
    "t_f_days", "t_f_other_days", "thrust_time_days", "thrust_time_eq5_days", "thrust_ratio_eq5", "coast_fraction",
    "coast_arcs", "switch_times_days", "revolutions",
    # constant pitch alpha = +-alpha_max to the target radius: Eqs. (5)-(6) against propagation
    "pitch_angle_deg", "t_constant_pitch_analytic_days", "t_constant_pitch_numerical_days",
    "constant_pitch_relative_error", "constant_pitch_note",
    # re-integration of the optimum
    "verification_ok", "miss_radius_m", "miss_radial_velocity_m_s", "miss_angular_momentum_m2_s",
    # cost
    "iterations", "wall_time_s", "solver",
)
"""Columns of the summary table, in order; also the keys of every case record.

Units are in the names.  ``warm_start_from``: case id of the solved neighbour
offered as guess ("" for a cold start); ``start``: which solve the record keeps
("warm" or "cold"; see ``Study.compare_cold``, with which ``t_f_other_days`` is
the t_f of the other solve and ``iterations``/``wall_time_s`` count both);
``status``: "ok", "failed" (Ipopt did not converge), "unverified" (the
re-integration misses the target) or "error" (the solver raised), with
``reason``; ``thrust_ratio_eq5``: thrust time over the Eq. (5) thrust time;
``coast_fraction``: 1 - thrust time / t_f; ``pitch_angle_deg`` and the
``*constant_pitch*`` columns: flight time to the target radius at constant
pitch +-alpha_max, Eqs. (5)-(6) against propagation of Eqs. (2)-(4), relative
error (analytic - numerical) / numerical.
"""

TIMING_COLUMNS: tuple[str, ...] = ("wall_time_s",)
"""Columns that depend on the machine's load rather than on the case."""


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _current_umask()


def _fsync_dir(directory: Path) -> None:
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:  # not possible on every platform (Windows)
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temporary file, fsync, os.replace)."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes it private; results are ordinary files
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    _fsync_dir(path.parent)
    return path


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def _json_safe(value: Any) -> Any:
    """Replace non-finite floats by None (strict JSON has no NaN) and tuples by lists."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if isinstance(value, Mapping):
        return {k: _json_safe(v) for k, v in value.items()}
    return value


def _csv_cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    if isinstance(value, (list, tuple)):
        return ";".join(_csv_cell(v) for v in value)
    return str(value)


class ResultStore:
    """The folder of one study: atomic per-case records and the CSV summary.

    Parameters
    ----------
    directory : path-like
        Study folder; created if missing.
    """

    def __init__(self, directory: str | os.PathLike) -> None:
        self.directory = Path(directory)
        self.cases_dir = self.directory / "cases"
        self.cases_dir.mkdir(parents=True, exist_ok=True)
        self.summary_path = self.directory / "summary.csv"
        self._lock_fd: int | None = None

    def lock(self) -> None:
        """Take the folder for this process, or raise RuntimeError if another run holds it.

        A POSIX record lock (``lockf``) on ``.lock``: the system releases it
        when the holder dies, even by ``kill -9``, so a killed study never
        leaves a stale lock, and forked pool workers do not inherit it.  (No
        locking where ``fcntl`` is missing, i.e. on Windows.)
        """
        try:
            import fcntl
        except ImportError:
            fcntl = None
        path = self.directory / ".lock"
        while True:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
            if fcntl is None:
                break
            try:
                fcntl.lockf(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                raise RuntimeError(
                    f"another run is writing to {self.directory}; wait for it or use another folder"
                ) from None
            try:  # the holder before us may have removed the file after we opened it: lock the new one
                if os.stat(path).st_ino == os.fstat(fd).st_ino:
                    break
            except FileNotFoundError:
                pass
            os.close(fd)
        self._lock_fd = fd
        self._remove_stale_temporaries()  # safe now: no other writer

    def unlock(self) -> None:
        """Release the folder (and remove the lock file, which a killed run leaves behind harmlessly)."""
        if self._lock_fd is not None:
            try:
                os.unlink(self.directory / ".lock")
            except OSError:
                pass
            os.close(self._lock_fd)
            self._lock_fd = None

    def __enter__(self) -> ResultStore:
        self.lock()
        return self

    def __exit__(self, *exc: object) -> None:
        self.unlock()

    def _remove_stale_temporaries(self) -> None:
        # Left behind only by a process killed between mkstemp and os.replace.
        for folder in (self.directory, self.cases_dir):
            for tmp in folder.glob(".*.tmp"):
                try:
                    tmp.unlink()
                except OSError:
                    pass

    def record_path(self, case_id: str) -> Path:
        """Path of the JSON record of a case."""
        return self.cases_dir / f"{case_id}.json"

    def warm_start_path(self, case_id: str) -> Path:
        """Path of the pickled solution of a case (warm-start cache)."""
        return self.cases_dir / f"{case_id}.warm.pkl"

    def load_records(self) -> dict[str, dict[str, Any]]:
        """All readable case records, by case id (unreadable files are ignored)."""
        records: dict[str, dict[str, Any]] = {}
        for path in sorted(self.cases_dir.glob("*.json")):
            try:
                record = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                continue  # cannot happen with atomic writes; a hand-edited file is re-solved
            if isinstance(record, dict) and record.get("case_id") == path.stem:
                records[path.stem] = record
        return records

    def write_record(self, record: Mapping[str, Any], solution: Any = None) -> Path:
        """Write one case record (and its solution, if any) atomically.

        The solution is written first, so that a record never points at a
        missing warm start because of a kill between the two writes.
        """
        case_id = record["case_id"]
        if solution is not None:
            try:
                payload = pickle.dumps(solution, protocol=pickle.HIGHEST_PROTOCOL)
            except Exception:  # an unpicklable result only loses the warm start
                payload = None
            if payload is not None:
                atomic_write_bytes(self.warm_start_path(case_id), payload)
        text = json.dumps(_json_safe(dict(record)), indent=1, allow_nan=False)
        return atomic_write_text(self.record_path(case_id), text + "\n")

    def load_solution(self, case_id: str) -> Any:
        """The pickled solution of a case, or None if missing or unreadable."""
        try:
            return pickle.loads(self.warm_start_path(case_id).read_bytes())
        except Exception:
            return None

    def write_summary(self, records: Iterable[Mapping[str, Any]]) -> Path:
        """Regenerate ``summary.csv`` atomically from ``records`` (already in order)."""
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(RECORD_COLUMNS)
        for record in records:
            writer.writerow([_csv_cell(record.get(column)) for column in RECORD_COLUMNS])
        return atomic_write_text(self.summary_path, buffer.getvalue())

    def write_definition(self, definition: Mapping[str, Any]) -> Path:
        """Write ``study.json``, the definition of the study that last ran here."""
        text = json.dumps(_json_safe(dict(definition)), indent=1)
        return atomic_write_text(self.directory / "study.json", text + "\n")


def _parse_cell(column: str, text: str) -> Any:
    if column == "switch_times_days":
        return [float(v) for v in text.split(";")] if text else []
    if text == "":
        return None
    if text in ("true", "false"):
        return text == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def read_summary(path: str | os.PathLike) -> list[dict[str, Any]]:
    """Read a ``summary.csv`` (or the folder holding it) back into records.

    Numbers come back as int or float, ``true``/``false`` as bool, empty cells
    as None and the switching times as a list of floats [days].
    """
    path = Path(path)
    if path.is_dir():
        path = path / "summary.csv"
    with open(path, newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    return [{column: _parse_cell(column, value) for column, value in row.items()} for row in rows]


# --------------------------------------------------------------------------- records


def _direction(problem: Any) -> float:
    return 1.0 if problem.target_radius > problem.initial_radius else -1.0


@lru_cache(maxsize=4096)
def _constant_pitch(a_c: float, pitch: float, r0: float, rf: float, alpha_max: float) -> tuple[float, float, str]:
    notes = []
    analytic = math.nan
    try:
        from esail_ocp.dynamics.analytic import flight_time_to_radius

        analytic = float(flight_time_to_radius(rf, a_c, pitch, initial_radius=r0, alpha_max=alpha_max))
    except Exception as exc:  # beyond Eq. (13)'s t*, or analytic.py missing
        notes.append(f"analytic: {type(exc).__name__}: {exc}")
    numerical = math.nan
    try:
        from esail_ocp.dynamics.propagate import flyby_time

        numerical = flyby_time(rf, a_c, pitch, initial_radius=r0)
    except Exception as exc:
        notes.append(f"propagation: {type(exc).__name__}: {exc}")
    return analytic, numerical, "; ".join(notes)


def constant_pitch_comparison(problem: Any) -> dict[str, Any]:
    """Flight time to the target radius at constant pitch alpha = +-alpha_max.

    The sign of the pitch follows the transfer (raising or lowering).  The
    analytic value inverts Eqs. (5)-(6); the numerical one propagates
    Eqs. (2)-(4) to the first crossing of the target radius.

    Returns
    -------
    dict
        ``pitch_angle_deg``, ``t_constant_pitch_analytic_days``,
        ``t_constant_pitch_numerical_days``, ``constant_pitch_relative_error``
        ((analytic - numerical) / numerical) and ``constant_pitch_note`` (why a
        value is missing, empty otherwise).

    References
    ----------
    Quarta & Mengali, Eqs. (5)-(6); flyby times of "Numerical Simulations"
    (Mars: 1521 days analytic, 1603 days numerical).
    """
    pitch = _direction(problem) * problem.alpha_max
    analytic, numerical, note = _constant_pitch(
        problem.characteristic_acceleration, pitch, problem.initial_radius, problem.target_radius, problem.alpha_max
    )
    return {
        "pitch_angle_deg": math.degrees(pitch),
        "t_constant_pitch_analytic_days": analytic / DAY,
        "t_constant_pitch_numerical_days": numerical / DAY,
        "constant_pitch_relative_error": (analytic - numerical) / numerical,
        "constant_pitch_note": note,
    }


def _label(value: float) -> float:
    """A parameter in display units without the last-bit noise of the conversion (0.06116, not 0.06116000000000001)."""
    return float(f"{value:.12g}")


def _get(obj: Any, name: str, default: Any = math.nan) -> Any:
    value = getattr(obj, name, default)
    return default if value is None else value


def case_record(study_name: str, case: Any, result: Any, error: str | None, wall_time: float,
                warm_start_from: str, solver_id: str) -> dict[str, Any]:
    """The flat record of one finished (or failed) case; keys as :data:`RECORD_COLUMNS`."""
    p = case.problem
    record: dict[str, Any] = {
        "study": study_name, "index": case.index, "case_id": case.case_id, "problem": p.name,
        "chain": case.chain, "chain_position": case.chain_position, "warm_start_from": warm_start_from,
        "initial_radius_au": _label(p.initial_radius / AU), "target_radius_au": _label(p.target_radius / AU),
        "a_c_mm_s2": _label(p.characteristic_acceleration / MM_PER_S2),
        "alpha_max_deg": _label(math.degrees(p.alpha_max)),
        "target_phase_deg": None if p.target_phase is None else _label(math.degrees(p.target_phase)),
        "coasting": bool(p.coasting), "solver": solver_id,
    }
    record.update(constant_pitch_comparison(p))
    if result is None:
        record.update(status="error", reason=error or "solver returned None", wall_time_s=wall_time)
        return {**{c: None for c in RECORD_COLUMNS}, **record}
    verification = getattr(result, "verification", None)
    success = bool(_get(result, "success", False))
    verified = bool(_get(verification, "ok", False)) if verification is not None else False
    if not success:
        status, reason = "failed", str(_get(result, "message", "solver did not converge"))
    elif not verified:
        status = "unverified"
        reason = "no verification" if verification is None else str(_get(verification, "message", "not verified"))
    else:
        status, reason = "ok", ""
    t_f = float(_get(result, "flight_time"))
    thrust = float(_get(result, "thrust_time"))
    eq5 = float(_get(result, "thrust_time_eq5"))
    iterations = _get(result, "iterations", None)
    record.update(
        status=status, reason=reason, solver_status=str(_get(result, "status", "")),
        t_f_days=t_f / DAY, thrust_time_days=thrust / DAY, thrust_time_eq5_days=eq5 / DAY,
        thrust_ratio_eq5=thrust / eq5 if eq5 else math.nan,
        coast_fraction=1.0 - thrust / t_f if t_f else math.nan,
        coast_arcs=_get(result, "coast_arcs", None),
        switch_times_days=[float(t) / DAY for t in _get(result, "switch_times", ())],
        revolutions=float(_get(result, "revolutions")),
        verification_ok=verified,
        miss_radius_m=float(_get(verification, "miss_radius")),
        miss_radial_velocity_m_s=float(_get(verification, "miss_radial_velocity")),
        miss_angular_momentum_m2_s=float(_get(verification, "miss_angular_momentum")),
        iterations=None if iterations is None else int(iterations),
        wall_time_s=float(_get(result, "wall_time", wall_time)),
    )
    return {**{c: None for c in RECORD_COLUMNS}, **record}
