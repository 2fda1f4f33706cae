"""Re-run every shipped study with the current solver, replace the committed tables, and write the findings.

    python scripts/rerun_studies.py --work /tmp/rerun            # all eleven (about 90 min on 2 cores)
    python scripts/rerun_studies.py --work /tmp/rerun ac-sweep   # only some

Each study is solved into ``WORK/NAME`` by ``benchmarks/bench_maps.py``, which times it on a process pool of
two workers, compares it case by case with the committed ``results/studies/NAME`` and appends both to
``results/studies/wall_times.jsonl``; then the folder replaces the committed one.  Afterwards the reference
solves, the reproduction and the huo2018 report are written again, and every findings script runs.  Run it
on an otherwise idle machine: the wall times are recorded.  When the solver changes, the findings rest on
these tables, so they must be regenerated (house rule).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
STUDIES = ("ac-sweep", "alpha-max", "phased-mars", "thrust-models", "eq5-bands", "eq5-map-alpha", "eq5-map-radius",
           "real-orbits", "circle-orbits", "launch-window-mars", "launch-window-venus")
AFTER = (
    [sys.executable, "-m", "esail_ocp", "solve", "earth-mars"],
    [sys.executable, "-m", "esail_ocp", "solve", "earth-venus"],
    [sys.executable, "-m", "esail_ocp", "solve", "earth-mars", "--ac", "0.2", "--out", "results/solve/ac0.2"],
    [sys.executable, "-m", "esail_ocp", "reproduce"],
    [sys.executable, "benchmarks/huo2018_report.py"],
    [sys.executable, "benchmarks/thrust_models_findings.py"],
    [sys.executable, "scripts/explain_eq5_bands.py"],
    # the optima of earlier committed runs of the same studies (issue 18: before the singular arcs and the
    # relaxation, 5cfbff7 and 8af83c7; e53d5234, the last table before them)
    *([sys.executable, "scripts/compare_runs.py", name, "5cfbff7", "8af83c7", "e53d5234",
       "--out", f"results/studies/{name}/other_optima.csv"]
      for name in ("eq5-bands", "eq5-map-alpha", "eq5-map-radius")),
    [sys.executable, "scripts/write_findings.py"],
    [sys.executable, "scripts/spatial_tables.py"],  # the certified three-dimensional optima, then their tables
    [sys.executable, "scripts/ephemeris_accuracy.py"],
    [sys.executable, "scripts/launch_window_tables.py"],  # the circles, the neighbour audit, the window tables
    [sys.executable, "benchmarks/compare_reference.py"],
    [sys.executable, "scripts/write_speed_table.py"],
)


def _run(cmd: list[str]) -> None:
    print("$", " ".join(cmd), flush=True)
    subprocess.run(cmd, cwd=REPO, check=True, stdout=subprocess.DEVNULL if "write_findings" in cmd[-1] else None)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("studies", nargs="*", default=list(STUDIES), help="names (default: all shipped studies)")
    parser.add_argument("--work", type=Path, required=True, help="a scratch folder for the fresh runs")
    args = parser.parse_args(argv)
    unknown = sorted(set(args.studies) - set(STUDIES))
    if unknown:
        parser.error(f"unknown studies {unknown}; shipped: {', '.join(STUDIES)}")
    for name in args.studies:
        fresh = args.work / name
        if fresh.exists():
            shutil.rmtree(fresh)
        _run([sys.executable, "benchmarks/bench_maps.py", name, "--out", str(fresh), "--compare",
              f"results/studies/{name}", "--record", "results/studies/wall_times.jsonl"])
        committed = REPO / "results" / "studies" / name
        shutil.rmtree(committed)
        shutil.copytree(fresh, committed)
    for cmd in AFTER:
        _run(cmd)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
