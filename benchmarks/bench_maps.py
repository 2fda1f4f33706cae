"""Wall time of a shipped study on a local process pool or a Dask LocalCluster, and its agreement with a reference.

    python benchmarks/bench_maps.py eq5-map-alpha --out /tmp/pool                      # 2 worker processes
    python benchmarks/bench_maps.py eq5-map-alpha --out /tmp/dask --dask               # LocalCluster, 2 workers
    python benchmarks/bench_maps.py eq5-map-alpha --out /tmp/dask --dask --compare results/studies/eq5-map-alpha

Not a test: it solves the whole study (thousands of cases, tens of minutes) into a fresh folder and prints
the wall time, the cases solved, their outcome and, with ``--compare``, the largest difference of t_f, of the
thrust ratio and of the coast-arc count against another run of the same study (the numbers must not depend
on the executor).  The wall time is split into the run's stages (``grid``: the cases; ``refinement``:
bisection, cross-solves and repairs; ``relaxation``: Refinement.relax) and the writing of the outputs; for a
relaxed study it prints the relaxation's solves, passes, improvements, largest improvement and whether it
reached its fixed point.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from esail_ocp.analysis import write_study_outputs  # noqa: E402
from esail_ocp.problems.studies import get_study  # noqa: E402
from esail_ocp.studies import read_summary, run_study  # noqa: E402
from esail_ocp.studies.records import PHYSICS_COLUMNS  # noqa: E402


def _physics(record: dict) -> tuple:
    return tuple(record[k] for k in PHYSICS_COLUMNS)


def compare(rows: list[dict], reference: Path) -> str:
    """One line: how the table differs from the reference folder's, case by case (by their physics)."""
    ref = {_physics(r): r for r in read_summary(reference)}
    common = [r for r in rows if _physics(r) in ref]
    status = sum(r["status"] != ref[_physics(r)]["status"] for r in common)
    both = [(r, ref[_physics(r)]) for r in common if r["status"] == "ok" == ref[_physics(r)]["status"]]
    d_tf = max((abs(a["t_f_days"] - b["t_f_days"]) for a, b in both), default=math.nan)
    d_ratio = max((abs(a["thrust_ratio_eq5"] - b["thrust_ratio_eq5"]) for a, b in both), default=math.nan)
    arcs = sum(a["coast_arcs"] != b["coast_arcs"] for a, b in both)
    only = len(rows) - len(common) + len(ref) - len(common)
    faster = sum(a["t_f_days"] < b["t_f_days"] - 1e-5 for a, b in both)
    slower = sum(a["t_f_days"] > b["t_f_days"] + 1e-5 for a, b in both)
    return (f"against {reference}: {len(common)} common cases, {only} in one table only, {status} of another "
            f"status; largest |dt_f| {d_tf:.3g} d, |d ratio| {d_ratio:.3g}, {arcs} with other coast arcs; "
            f"t_f more than 1e-5 d shorter in {faster}, longer in {slower}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study")
    parser.add_argument("--out", required=True, type=Path, help="a fresh output folder")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--dask", action="store_true", help="on a dask.distributed LocalCluster (processes)")
    parser.add_argument("--compare", type=Path, help="a folder of the same study to compare the table with")
    parser.add_argument("--record", type=Path, help="append the measurement as one JSON line to this file "
                        "(results/studies/wall_times.jsonl is what scripts/write_findings.py quotes)")
    args = parser.parse_args()
    study = get_study(args.study)
    executor, cluster = None, None
    if args.dask:
        from dask.distributed import Client, LocalCluster

        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        executor = Client(cluster)
    tic = time.perf_counter()
    try:
        result = run_study(study, args.out, executor=executor, workers=args.workers, progress=True)
        ran = time.perf_counter()
        write_study_outputs(result)  # the figures and band table, as esail-ocp study writes them
        outputs = time.perf_counter() - ran
    finally:
        if cluster is not None:
            executor.close()
            cluster.close()
    wall = time.perf_counter() - tic
    rows = list(result.records)
    counts = {s: sum(r["status"] == s for r in rows) for s in sorted({r["status"] for r in rows})}
    solve_sum = sum(r["wall_time_s"] or 0.0 for r in rows)
    where = "Dask LocalCluster" if args.dask else "process pool"
    print(f"{study.name}: {len(rows)} cases ({counts}), {result.solved_now} solved now, {result.repaired} repaired, "
          f"on a {where} of {args.workers} workers: wall {wall:.1f} s (sum of case solve times {solve_sum:.1f} s)")
    stages = {name: round(seconds, 1) for name, seconds in result.stage_times.items()} | {"outputs": round(outputs, 1)}
    print("  stages [s]: " + ", ".join(f"{name} {seconds:.1f}" for name, seconds in stages.items()))
    relaxation = dict(result.relaxation) if result.relaxation is not None else None
    if relaxation is not None:
        print(f"  relaxation: {relaxation['solves']} solves in {relaxation['passes']} passes, {relaxation['improved']} "
              f"improved, largest improvement {relaxation['largest_improvement_days']:.4g} d, fixed point "
              f"{'reached' if relaxation['fixed_point'] else 'NOT reached'}")
    line = compare(rows, args.compare) if args.compare else ""
    if line:
        print(line)
    if args.record and args.record.exists() and relaxation is not None:
        before = [e for e in map(json.loads, args.record.read_text().splitlines())
                  if e.get("study") == study.name and e.get("workers") == args.workers and not e.get("relaxation")]
        if before:
            print(f"  {wall / before[-1]['wall_s']:.2f} times the last recorded run without the relaxation "
                  f"({before[-1]['wall_s']} s, {before[-1]['date']}; the budget is 1.5)")
    if args.record:
        entry = {"study": study.name, "executor": where, "workers": args.workers, "wall_s": round(wall, 1),
                 "cases": len(rows), "solved_now": result.solved_now, "repaired": result.repaired,
                 "statuses": counts, "sum_of_case_solve_times_s": round(solve_sum, 1), "stages_s": stages,
                 "relaxation": relaxation, "date": time.strftime("%Y-%m-%d"), "comparison": line}
        with args.record.open("a") as f:
            f.write(json.dumps(entry) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
