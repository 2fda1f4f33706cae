"""Where runs of a study disagree: the cells whose t_f or Eq. (5) verdict differ from earlier commits' runs.

    python scripts/compare_runs.py eq5-map-radius 5cfbff7 8af83c7 --out results/studies/eq5-map-radius/other_optima.csv

Reads ``results/studies/NAME/summary.csv`` as committed at each ``REV`` (git) and as it is in the working
tree, matches the cases by their physics, and writes one row per case verified now whose t_f differs from
that of some earlier run (verified there too) by more than ``--threshold`` days: t_f now and in every run,
the shortest known t_f and the run that found it, the Eq. (5) verdict now and at the shortest, the coast
arcs now and at the shortest.  ``holds_rests_on_longer`` marks a verdict shown now that differs from the
verdict of a shorter optimum found by another run.  The summary line counts the cases shorter now and
shorter in an earlier run, the verdicts that differ between runs, and those resting on a longer optimum.
A minimum-time NLP over tens of revolutions is multi-modal: this is the evidence of how far the map's
verdicts rest on the local optimum the solver happened to find.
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

from esail_ocp.analysis.maps import EQ5_TOLERANCE  # noqa: E402
from esail_ocp.mintime.record import eq5_holds  # noqa: E402
from esail_ocp.studies.records import PHYSICS_COLUMNS as PHYSICS  # noqa: E402


def _rows(text: str) -> dict[tuple, dict]:
    return {tuple(r[k] for k in PHYSICS): r for r in csv.DictReader(io.StringIO(text)) if r["status"] == "ok"}


def _holds(r: dict) -> bool:
    return bool(eq5_holds(r, EQ5_TOLERANCE))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study")
    parser.add_argument("revs", nargs="+", metavar="REV", help="git revisions of the earlier runs, oldest first")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--threshold", type=float, default=0.01, help="days (default 0.01)")
    args = parser.parse_args(argv)
    path = f"results/studies/{args.study}/summary.csv"
    runs = {rev: _rows(subprocess.run(["git", "show", f"{rev}:{path}"], cwd=REPO, check=True, capture_output=True,
                                      text=True).stdout) for rev in args.revs}
    now = _rows((REPO / path).read_text())
    common = [k for k in now if any(k in run for run in runs.values())]
    out: list[dict] = []
    for key in sorted(common, key=lambda k: (k[0], float(k[2] or 0), float(k[1]))):
        n = now[key]
        t_now = float(n["t_f_days"])
        others = {rev: run[key] for rev, run in runs.items() if key in run}
        differences = [float(r["t_f_days"]) - t_now for r in others.values()]
        if max(abs(d) for d in differences) <= args.threshold:
            continue
        best_rev, best = min(others.items(), key=lambda item: float(item[1]["t_f_days"]))
        if float(best["t_f_days"]) >= t_now - args.threshold:
            best_rev, best = "now", n
        verdicts = {_holds(r) for r in (n, *others.values())}
        out.append({**dict(zip(PHYSICS, key)), "t_f_now_days": n["t_f_days"],
                    **{f"t_f_{rev}_days": others[rev]["t_f_days"] if rev in others else "" for rev in args.revs},
                    "t_f_shortest_days": best["t_f_days"], "shortest_in": best_rev,
                    "largest_difference_days": f"{max(differences, key=abs):.6g}",
                    "ratio_now": n["thrust_ratio_eq5"], "ratio_shortest": best["thrust_ratio_eq5"],
                    "eq5_holds_now": _holds(n), "eq5_holds_shortest": _holds(best),
                    "verdicts_differ": len(verdicts) > 1,
                    "coast_arcs_now": n["coast_arcs"], "coast_arcs_shortest": best["coast_arcs"],
                    "revolutions_now": n["revolutions"],
                    # a shorter optimum found by another run gives the other verdict
                    "holds_rests_on_longer": best_rev != "now" and _holds(n) != _holds(best)})
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with args.out.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(out[0]) if out else list(PHYSICS))
        writer.writeheader()
        writer.writerows(out)
    print(f"{args.study}: {len(common)} cases verified now and in an earlier run ({', '.join(args.revs)}); "
          f"{len(out)} differ from one by more than {args.threshold:g} d "
          f"({sum(r['shortest_in'] == 'now' for r in out)} shortest now, "
          f"{sum(r['shortest_in'] != 'now' for r in out)} shorter in an earlier run); the Eq. (5) verdict differs "
          f"between runs in {sum(r['verdicts_differ'] for r in out)}; in {sum(r['holds_rests_on_longer'] for r in out)}"
          f" the verdict shown now is not that of the shortest optimum known; written to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
