"""Compare the solver of this checkout with the committed reference results.

A restructuring must not change a number: this re-solves the reference cases
(``results/solve/*_record.json``) and, with ``--studies``, re-runs the shipped
studies into a temporary folder and compares them case by case with their
``results/studies/*/summary.csv``.  The reference is read from git at
``--reference`` (by default ``aa72211``, the last commit before the round-2
restructuring), so that regenerated result files do not become their own
reference.

Usage::

    python benchmarks/compare_reference.py                  # the three reference solves (~5 s)
    python benchmarks/compare_reference.py --studies        # and the shipped studies (minutes)
    python benchmarks/compare_reference.py --studies ac-sweep --workers 2

Exit status 0 when every case agrees: the same status, number of coast arcs,
verification and t_f within ``--tolerance-days`` (1e-5 d by default).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from esail_ocp.constants import DAY, MM_PER_S2
from esail_ocp.mintime import solve_min_time
from esail_ocp.problems import get_problem
from esail_ocp.problems.studies import get_study
from esail_ocp.studies import read_summary, run_study

REPO = Path(__file__).resolve().parents[1]
REFERENCE_SOLVES = {  # committed record -> the problem that produced it
    "results/solve/earth-mars_record.json": ("earth-mars", None),
    "results/solve/earth-venus_record.json": ("earth-venus", None),
    "results/solve/ac0.2/earth-mars_ac0.2_alpha30_rf1.524_record.json": ("earth-mars", 0.2),
}
SHIPPED_STUDIES = ("ac-sweep", "alpha-max", "phased-mars")
REFERENCE = "aa72211"


def committed_text(path: str, reference: str) -> str:
    """The text of ``path`` at git revision ``reference``."""
    return subprocess.run(["git", "show", f"{reference}:{path}"], cwd=REPO, check=True, capture_output=True,
                          text=True).stdout


def compare_solves(tolerance_days: float, reference: str) -> bool:
    """Re-solve the reference cases; print one row each; True if all agree."""
    print("| case | t_f committed [d] | t_f now [d] | difference [d] | coast arcs | verified | iterations | agrees |")
    print("|---|---|---|---|---|---|---|---|")
    good = True
    for path, (name, a_c) in REFERENCE_SOLVES.items():
        committed = json.loads(committed_text(path, reference))
        committed_ok = committed.get("verification_ok", committed.get("verified"))
        committed_tf = committed.get("flight_time_days", committed.get("t_f_days"))  # round 1 / later records
        problem = get_problem(name)
        if a_c is not None:
            problem = problem.with_overrides(characteristic_acceleration=a_c * MM_PER_S2)
        result = solve_min_time(problem)
        t_now = result.flight_time / DAY
        diff = t_now - committed_tf
        agrees = (abs(diff) <= tolerance_days and result.coast_arcs == committed["coast_arcs"]
                  and result.verification.ok == committed_ok and result.success)
        good &= agrees
        print(f"| {Path(path).stem} | {committed_tf:.6f} | {t_now:.6f} | {diff:+.1e} | "
              f"{committed['coast_arcs']} / {result.coast_arcs} | {committed_ok} / "
              f"{result.verification.ok} | {committed.get('iterations')} / {result.iterations} | "
              f"{'yes' if agrees else '**no**'} |")
    return good


def _key(row: dict) -> tuple:
    return (row["problem"], row["a_c_mm_s2"], row["alpha_max_deg"], row["target_radius_au"], row["target_phase_deg"])


def compare_study(name: str, workers: int, tolerance_days: float, reference: str) -> bool:
    """Re-run a shipped study from scratch; compare with its committed table; True if all agree."""
    with tempfile.TemporaryDirectory() as old:
        path = Path(old) / "summary.csv"
        path.write_text(committed_text(f"results/studies/{name}/summary.csv", reference))
        committed = {_key(r): r for r in read_summary(path)}
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        run = run_study(get_study(name), tmp, workers=workers, resume=False, progress=False)
        wall = time.perf_counter() - start
        rows = read_summary(tmp)
    worst, mismatched = 0.0, []
    for row in rows:
        old = committed.get(_key(row))
        if old is None:
            mismatched.append(f"{_key(row)}: not in the committed table")
            continue
        same = (row["status"] == old["status"] and row["coast_arcs"] == old["coast_arcs"]
                and row["verification_ok"] == old["verification_ok"])
        if row["t_f_days"] is not None and old["t_f_days"] is not None:
            diff = abs(row["t_f_days"] - old["t_f_days"])
            worst = max(worst, diff)
            same &= diff <= tolerance_days
        else:
            same &= row["t_f_days"] is None and old["t_f_days"] is None
        if not same:
            mismatched.append(f"{_key(row)}: {old['status']} {old['t_f_days']} d, {old['coast_arcs']} coasts -> "
                              f"{row['status']} {row['t_f_days']} d, {row['coast_arcs']} coasts")
    committed_wall = sum(r["wall_time_s"] or 0.0 for r in committed.values())
    print(f"| {name} | {len(rows)} | {run.count('ok')} | {worst:.2e} | {len(mismatched)} | {wall:.1f} s "
          f"| {committed_wall:.1f} s |")
    for line in mismatched:
        print(f"|   {line} |||||||")
    return not mismatched and len(rows) == len(committed)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--studies", nargs="*", default=None, metavar="NAME",
                        help=f"also re-run shipped studies (default all: {', '.join(SHIPPED_STUDIES)})")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--tolerance-days", type=float, default=1e-5)
    parser.add_argument("--reference", default=REFERENCE, help=f"git revision of the reference (default {REFERENCE})")
    args = parser.parse_args(argv)
    good = compare_solves(args.tolerance_days, args.reference)
    if args.studies is not None:
        print()
        print("| study | cases | ok | largest t_f difference [d] | mismatched | wall now | sum of committed "
              "case wall times |")
        print("|---|---|---|---|---|---|---|")
        for name in args.studies or SHIPPED_STUDIES:
            good &= compare_study(name, args.workers, args.tolerance_days, args.reference)
    print("\nall agree" if good else "\nDIFFERENCES FOUND", file=sys.stderr)
    return 0 if good else 1


if __name__ == "__main__":
    raise SystemExit(main())
