"""Ctrl-C, SIGTERM and kill -9 on real solves: exit codes, response times, what is left on disk.

    python benchmarks/interrupts.py solve   [--tries 10]   # SIGINT to `esail-ocp solve` at staggered delays
    python benchmarks/interrupts.py study   [--tries 10]   # SIGINT to `esail-ocp study --serial`, then resume
    python benchmarks/interrupts.py pool    [--tries 10]   # the same with a pool of two worker processes
    python benchmarks/interrupts.py term    [--tries 3]    # SIGTERM to `esail-ocp solve`
    python benchmarks/interrupts.py orphans [--tries 3]    # kill -9 of a process-pool study's main process, resume

The signal goes to the whole process group, as a terminal's Ctrl-C does.  A try passes when
the exit status is 130 (143 for SIGTERM) within 10 s of the signal, stderr ends with one
line naming the interrupt and holds no traceback, the interrupted solve wrote nothing, and
(study) the resumed table equals an uninterrupted one.  Prints one line per try and a
summary; exits 1 if any try failed.
"""

from __future__ import annotations

import argparse
import csv
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SOLVE = ["solve", "earth-mars", "--ac", "0.03", "--intervals", "300", "--degree", "6", "--no-plots"]
"""About 10 s on one core: long enough to land the signal in the import, the build, Ipopt and the verification."""

STUDY = ["study", "ac-sweep", "--ac", "0.08:0.12:4", "--no-plots", "--no-progress"]
"""Eight short cases (two bases x four a_c), a few seconds each."""

RESPONSE_LIMIT = 10.0
"""Seconds from the signal to the exit for a try to pass."""


def _default_sigint() -> None:
    """A terminal's SIGINT disposition for the child, even when this script runs in a shell's background."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "esail_ocp", *args]


def _signal_run(argv: list[str], delay: float, signum: int, count_children: bool = False):
    """Start ``argv`` in its own process group, send ``signum`` to the group after ``delay`` s.

    Returns ``(exit code, seconds from the signal to the exit, stderr)``, and with
    ``count_children`` also the children seen before the signal that are still alive 1 s after the exit.
    """
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=_default_sigint)
    time.sleep(delay)
    children = _children(proc.pid) if count_children else []
    sent = time.monotonic()
    try:
        os.killpg(proc.pid, signum)
    except ProcessLookupError:
        pass  # it finished before the signal
    try:
        _, err = proc.communicate(timeout=60)
        response = time.monotonic() - sent
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        _, err = proc.communicate()
        response = float("inf")
    if not count_children:
        return proc.returncode, response, err
    time.sleep(1.0)
    left = [c for c in children if _alive(c)]
    for c in left:
        os.kill(c, signal.SIGKILL)
    return proc.returncode, response, err, left


def _verdict(code: int, response: float, err: str, expected: int) -> tuple[bool, str]:
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    last = lines[-1] if lines else ""
    if code == 0:
        return True, "finished before the signal"
    named = "interrupted" in last or "terminated" in last
    ok = code == expected and response < RESPONSE_LIMIT and "Traceback" not in err and named
    # the progress bar of a study may precede the message; nothing else may
    extra = [ln for ln in lines[:-1] if not ln.startswith(("study ", "ac-sweep ["))]
    ok = ok and not extra
    return ok, last + (f"  [+{len(extra)} other stderr lines: {extra[-1][:80]!r}]" if extra else "")


def run_solve(tries: int, signum: int = signal.SIGINT) -> bool:
    expected = 130 if signum == signal.SIGINT else 143
    passed = 0
    for k in range(tries):
        delay = 1.0 + 0.8 * k
        with tempfile.TemporaryDirectory() as out:
            code, response, err = _signal_run(_cli(*SOLVE, "--out", out), delay, signum)
            written = sorted(p.name for p in Path(out).iterdir())
        ok, last = _verdict(code, response, err, expected)
        ok = ok and (code == 0 or not written)
        passed += ok
        print(f"try {k + 1:2d}: signal at {delay:4.1f} s -> exit {code} after {response:5.2f} s, "
              f"files {written or 'none'}: {'PASS' if ok else 'FAIL'}  | {last}")
    print(f"{passed}/{tries} passed ({signal.Signals(signum).name} to esail-ocp solve)")
    return passed == tries


_VARYING = ("wall_time_s", "iterations")
"""Columns that differ between two identical runs (timing), or by where a resumed chain restarts (Ipopt's count)."""


def _table(folder: Path) -> list[dict[str, str]]:
    """The summary table without the columns that legitimately vary between runs."""
    with open(folder / "summary.csv", newline="") as fh:
        return [{k: v for k, v in row.items() if k not in _VARYING} for row in csv.DictReader(fh)]


def run_study(tries: int, pool: bool = False) -> bool:
    """SIGINT to a study (``--serial``, or a pool of two workers), then the same command to resume."""
    mode = ["--workers", "2"] if pool else ["--serial"]
    with tempfile.TemporaryDirectory() as tmp:
        ref = Path(tmp) / "reference"
        tic = time.monotonic()
        subprocess.run(_cli(*STUDY, "--serial", "--out", str(ref)), check=True, capture_output=True)
        duration = time.monotonic() - tic
        reference = _table(ref)
        passed = 0
        for k in range(tries):
            folder = Path(tmp) / f"try{k}"
            delay = duration * (0.05 + 0.85 * k / max(tries - 1, 1))  # spread over the whole run
            code, response, err, left = _signal_run(_cli(*STUDY, *mode, "--out", str(folder)), delay, signal.SIGINT,
                                                    count_children=True)
            ok, last = _verdict(code, response, err, 130)
            stored = len(list((folder / "cases").glob("*.json"))) if (folder / "cases").exists() else 0
            resumed = subprocess.run(_cli(*STUDY, *mode, "--out", str(folder)), capture_output=True)
            table = _table(folder)
            same = resumed.returncode in (0, 1) and table == reference
            if not same:
                diff = sorted({k for a, b in zip(table, reference) for k in a if a.get(k) != b.get(k)})
                rows = [(a["case_id"][:8], {k: (a.get(k), b.get(k)) for k in diff if a.get(k) != b.get(k)})
                        for a, b in zip(table, reference) if a != b]
                print(f"   rows {len(table)} vs {len(reference)}; differing: {rows}")
            ok = ok and same and not left
            passed += ok
            print(f"try {k + 1:2d}: SIGINT at {delay:4.1f} s -> exit {code} after {response:5.2f} s, "
                  f"{stored} files stored, {len(left)} workers left; resumed table "
                  f"{'identical' if same else 'DIFFERENT'}: "
                  f"{'PASS' if ok else 'FAIL'}  | {last}")
        print(f"{passed}/{tries} passed (SIGINT to esail-ocp study {' '.join(mode)}, then resume)")
        return passed == tries


def _children(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie is dead
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except OSError:
        return False


def run_orphans(tries: int) -> bool:
    """kill -9 of a two-worker study's main process: no worker left behind, and the resumed table is identical."""
    passed = 0
    with tempfile.TemporaryDirectory() as tmp:
        ref = Path(tmp) / "reference"
        subprocess.run(_cli(*STUDY, "--workers", "2", "--out", str(ref)), check=True, capture_output=True)
        reference = _table(ref)
        for k in range(tries):
            out = Path(tmp) / f"try{k}"
            proc = subprocess.Popen(_cli(*STUDY, "--workers", "2", "--out", str(out)), stdout=subprocess.DEVNULL,
                                    stderr=subprocess.DEVNULL, start_new_session=True, preexec_fn=_default_sigint)
            workers: list[int] = []
            deadline = time.monotonic() + 20
            while time.monotonic() < deadline and len(workers) < 2:
                time.sleep(0.2)
                workers = _children(proc.pid)
            time.sleep(1.0 + 0.5 * k)
            proc.kill()
            proc.wait()
            time.sleep(2.0)
            left = [w for w in workers if _alive(w)]
            for w in left:
                os.kill(w, signal.SIGKILL)
            stored = len(list((out / "cases").glob("*.json"))) if (out / "cases").exists() else 0
            resumed = subprocess.run(_cli(*STUDY, "--workers", "2", "--out", str(out)), capture_output=True)
            same = resumed.returncode in (0, 1) and _table(out) == reference
            ok = bool(workers) and not left and same
            passed += ok
            print(f"try {k + 1:2d}: kill -9 of the main process with {len(workers)} workers -> {len(left)} alive "
                  f"2 s later, {stored} files stored; resumed table {'identical' if same else 'DIFFERENT'}: "
                  f"{'PASS' if ok else 'FAIL'}")
    print(f"{passed}/{tries} passed (kill -9: no orphaned pool workers, nothing finished lost)")
    return passed == tries


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("mode", choices=("solve", "study", "pool", "term", "orphans"))
    parser.add_argument("--tries", type=int)
    args = parser.parse_args()
    tries = args.tries or (10 if args.mode in ("solve", "study", "pool") else 3)
    runs = {"solve": lambda: run_solve(tries), "term": lambda: run_solve(tries, signal.SIGTERM),
            "study": lambda: run_study(tries), "pool": lambda: run_study(tries, pool=True),
            "orphans": lambda: run_orphans(tries)}
    return 0 if runs[args.mode]() else 1


if __name__ == "__main__":
    sys.exit(main())
