"""Where two runs of a study disagree: the cells whose t_f or Eq. (5) verdict changed between two commits.

    python scripts/compare_runs.py eq5-map-radius 5cfbff7 --out results/studies/eq5-map-radius/other_optima.csv

Reads ``results/studies/NAME/summary.csv`` as committed at ``REV`` (git) and as it is in the working tree,
matches the cases by their physics, and writes one row per case verified in both whose t_f differs by more
than ``--threshold`` days: both t_f, both thrust ratios and Eq. (5) verdicts, both coast-arc counts, and
which run found the shorter transfer.  The summary line says how many cases are shorter in each run and
how many verdicts flipped, and how many of the flips come with the longer t_f (the verdict of an optimum
that the other run beat).  A minimum-time NLP over tens of revolutions is multi-modal: this is the
evidence of how far the map's verdicts rest on the local optimum the solver happened to find.
"""

from __future__ import annotations

import argparse
import csv
import io
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from esail_ocp.studies.maps import EQ5_TOLERANCE  # noqa: E402
from esail_ocp.studies.records import PHYSICS_COLUMNS as PHYSICS  # noqa: E402


def _rows(text: str) -> dict[tuple, dict]:
    return {tuple(r[k] for k in PHYSICS): r for r in csv.DictReader(io.StringIO(text)) if r["status"] == "ok"}


def _holds(r: dict) -> bool:
    return abs(float(r["thrust_ratio_eq5"]) - 1.0) <= EQ5_TOLERANCE


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study")
    parser.add_argument("rev", help="the git revision of the other run")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--threshold", type=float, default=0.01, help="days (default 0.01)")
    args = parser.parse_args(argv)
    path = f"results/studies/{args.study}/summary.csv"
    before = _rows(subprocess.run(["git", "show", f"{args.rev}:{path}"], cwd=REPO, check=True, capture_output=True,
                                  text=True).stdout)
    now = _rows((REPO / path).read_text())
    out: list[dict] = []
    for key in sorted(set(before) & set(now), key=lambda k: (k[0], float(k[2] or 0), float(k[1]))):
        b, n = before[key], now[key]
        d = float(n["t_f_days"]) - float(b["t_f_days"])
        if abs(d) > args.threshold:
            out.append({**dict(zip(PHYSICS, key)), "t_f_now_days": n["t_f_days"], f"t_f_{args.rev}_days": b["t_f_days"],
                        "difference_days": f"{d:.6g}", "shorter_in": "now" if d < 0 else args.rev,
                        "ratio_now": n["thrust_ratio_eq5"], f"ratio_{args.rev}": b["thrust_ratio_eq5"],
                        "eq5_holds_now": _holds(n), f"eq5_holds_{args.rev}": _holds(b),
                        "coast_arcs_now": n["coast_arcs"], f"coast_arcs_{args.rev}": b["coast_arcs"],
                        "revolutions_now": n["revolutions"],
                        # the verdicts differ and the run that says "holds" has the longer t_f
                        "holds_rests_on_longer": _holds(n) != _holds(b) and (d < 0) != _holds(n)})
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with args.out.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(out[0]) if out else list(PHYSICS))
        writer.writeheader()
        writer.writerows(out)
    flips = [r for r in out if r["eq5_holds_now"] != r[f"eq5_holds_{args.rev}"]]
    flips_on_longer = [r for r in out if r["holds_rests_on_longer"]]
    print(f"{args.study}: {len(set(before) & set(now))} cases verified in both runs; {len(out)} differ by more than "
          f"{args.threshold:g} d ({sum(r['shorter_in'] == 'now' for r in out)} shorter now, "
          f"{sum(r['shorter_in'] != 'now' for r in out)} shorter in {args.rev}); the Eq. (5) verdict differs in "
          f"{len(flips)} ({sum(r['eq5_holds_now'] for r in flips)} hold now, "
          f"{sum(not r['eq5_holds_now'] for r in flips)} held in {args.rev}); in {len(flips_on_longer)} of those the "
          f"run that says 'holds' has the longer t_f; written to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
