"""Wall time of a 20-case a_c sweep for Earth-Mars with 1 and 2 workers.

Usage::

    python benchmarks/bench_study.py                 # 1 and 2 workers
    python benchmarks/bench_study.py --cold          # also all cases cold (no continuation)
    python benchmarks/bench_study.py --workers 1 2 --cases 20 --ac 0.1 1.0
    python benchmarks/bench_study.py --cold --record results/benchmarks/study.json

Each run solves every case from scratch (``resume=False``) in its own
temporary folder.  One worker runs in this process; more run in a local
process pool.  The sweep is cut into continuation chains of
about ``--chain-length`` cases (10 by default: two chains, one per core) of
near-equal estimated work (:mod:`esail_ocp.studies.balance`), the same for
every worker count, so every run computes the same numbers.  The one-worker
runs (in this process) also print where the time goes: NLP construction, Ipopt
and the rest (verification, mesh error, records), and the solver cache's hits
and misses.  Targets (issue 9, on an otherwise idle 2-core machine):
continuation on two workers <= 3 s wall, >= 1.5 times faster than all cold on
two workers; two workers >= 1.8 times faster than one.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import esail_ocp.collocation.nlp as nlp  # noqa: E402
from esail_ocp.constants import MM_PER_S2  # noqa: E402
from esail_ocp.studies.run import Study, run_study  # noqa: E402


def bench(study: Study, workers: int, label: str) -> dict:
    cache = nlp.SOLVER_CACHE
    before = cache.stats()
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        result = run_study(study, tmp, workers=workers, resume=False, progress=False)
        wall = time.perf_counter() - start
    after = cache.stats()
    profile = {}
    if workers == 1:  # solved in this process: its solver cache saw every NLP
        build, ipopt = (after[k] - before[k] for k in ("build_seconds", "solve_seconds"))
        hits, misses = (after[k] - before[k] for k in ("hits", "misses"))
        profile = {"build_s": build, "ipopt_s": ipopt, "hits": hits, "misses": misses}
        print(f"  {label}, 1 worker: {wall:.2f} s wall = NLP construction {build:.2f} s + Ipopt {ipopt:.2f} s + "
              f"verification and the rest {wall - build - ipopt:.2f} s; solver cache {hits} hits / {misses} misses",
              flush=True)
    records = result.records
    warm = [r for r in records if r["chain_position"] > 0]
    cold = [r for r in records if r["chain_position"] == 0]
    return {
        "label": label, "workers": workers, "wall": wall, "ok": result.count("ok"), "cases": len(records),
        "iterations": sum(r["iterations"] or 0 for r in records),
        "iter_cold": np.mean([r["iterations"] or 0 for r in cold]) if cold else float("nan"),
        "iter_warm": np.mean([r["iterations"] or 0 for r in warm]) if warm else float("nan"),
        "case_wall": sum(r["wall_time_s"] or 0 for r in records),
        "t_f": [r["t_f_days"] for r in records],
        **profile,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cases", type=int, default=20)
    parser.add_argument("--ac", nargs=2, type=float, default=(0.1, 1.0), metavar=("LOW", "HIGH"),
                        help="a_c range [mm/s^2], log-spaced (default 0.1 1.0)")
    parser.add_argument("--workers", nargs="+", type=int, default=[1, 2])
    parser.add_argument("--chain-length", type=int, default=10)
    parser.add_argument("--cold", action="store_true", help="also run every case cold (chain length 1)")
    parser.add_argument("--record", help="write the runs to this JSON file (for scripts/write_speed_table.py)")
    args = parser.parse_args(argv)
    acs = tuple(float(v) * MM_PER_S2 for v in np.geomspace(args.ac[0], args.ac[1], args.cases))
    study = Study("bench-ac-sweep", "earth-mars",
                  axes={"characteristic_acceleration": acs}, chain_length=args.chain_length)
    print(f"{args.cases}-case Earth-Mars a_c sweep, {args.ac[0]:g}..{args.ac[1]:g} mm/s^2 (log-spaced), "
          f"{len(study.chains())} continuation chains of <= {args.chain_length}", flush=True)
    rows = [bench(study, w, "continuation") for w in args.workers]
    if args.cold:
        rows.append(bench(study.with_overrides(chain_length=1), max(args.workers), "all cold"))
        if max(args.workers) > 1:
            rows.append(bench(study.with_overrides(chain_length=1), 1, "all cold"))
    base = rows[0]["wall"]
    print(f"{'run':>13s} {'workers':>7s} {'wall [s]':>9s} {'speed-up':>8s} {'ok':>6s} {'sum case [s]':>12s} "
          f"{'Ipopt it':>8s} {'it/cold':>7s} {'it/warm':>7s}")
    for r in rows:
        print(f"{r['label']:>13s} {r['workers']:7d} {r['wall']:9.1f} {base / r['wall']:8.2f} "
              f"{r['ok']:>3d}/{r['cases']:<2d} {r['case_wall']:12.1f} {r['iterations']:8d} "
              f"{r['iter_cold']:7.0f} {r['iter_warm']:7.0f}")
    same = all(np.allclose(r["t_f"], rows[0]["t_f"], rtol=0, atol=0, equal_nan=True) for r in rows[: len(args.workers)])
    print(f"identical t_f across worker counts: {same}")
    if args.cold:
        diff = np.nanmax(np.abs(np.array(rows[-1]["t_f"]) - np.array(rows[0]["t_f"])))
        print(f"largest |t_f(cold) - t_f(continuation)|: {diff:.3g} days")
    if args.record:
        import json

        Path(args.record).parent.mkdir(parents=True, exist_ok=True)
        Path(args.record).write_text(json.dumps({
            "benchmark": "bench_study.py" + (" --cold" if args.cold else ""), "cases": args.cases,
            "ac_mm_s2": list(args.ac), "chains": len(study.chains()), "date": time.strftime("%Y-%m-%d"),
            "same_t_f_across_workers": bool(same),
            "runs": [{k: v for k, v in r.items() if k != "t_f"} for r in rows]}, indent=1) + "\n")
        print(f"written to {args.record}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
