"""Benchmark of the minimum-time solver (not a test; run it and read the table).

    python benchmarks/bench_mintime.py            # timings, control forms, convergence
    python benchmarks/bench_mintime.py --quick    # timings only
    python benchmarks/bench_mintime.py --profile  # only where the time goes (fresh processes)
    python benchmarks/bench_mintime.py --profile --record results/benchmarks/mintime.json

Reports, for Earth-Mars (a_c = 0.1 mm/s^2, alpha_max = 30 deg):

* cold start to a verified, structure-refined optimum (the default pipeline),
  wall time (best and median of ``--repeat`` runs) and Ipopt iterations per solve;
* a plain single-mesh solve (40 x 4 LGR, no refinement, no structure);
* the two control parametrisations on single meshes of 20-60 intervals;
* the convergence of t_f on finer multi-phase meshes.

The paper's values: 1782 days flight, 1617 days thrusting (Quarta & Mengali).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from esail_ocp.constants import DAY, MM_PER_S2  # noqa: E402
from esail_ocp.mintime.problem import Collocation  # noqa: E402
from esail_ocp.mintime.solver import solve_min_time  # noqa: E402
from esail_ocp.problems import EARTH_MARS, EARTH_VENUS  # noqa: E402


def _timed(problem, options=None, repeat=1):
    walls, result = [], None
    for _ in range(repeat):
        tic = time.perf_counter()
        result = solve_min_time(problem, options)
        walls.append(time.perf_counter() - tic)
    return result, walls


def _nlp_time(result) -> float:
    return sum(s.wall_time for s in result.stages)


def pipeline(repeat: int) -> None:
    print(f"== cold start to verified structure-refined optimum (best / median of {repeat}) ==")
    print(f"{'problem':14s} {'t_f [d]':>11s} {'thrust [d]':>11s} {'Eq.5 [d]':>10s} {'miss r [m]':>10s} "
          f"{'verified':>8s} {'Ipopt it':>8s} {'best [s]':>8s} {'median [s]':>10s} {'NLPs [s]':>8s}  "
          "iterations per solve")
    for problem in (EARTH_MARS, EARTH_VENUS, EARTH_MARS.with_overrides(characteristic_acceleration=0.2 * MM_PER_S2)):
        r, walls = _timed(problem, repeat=repeat)
        label = problem.name + ("" if problem.characteristic_acceleration == 1e-4 else
                                f" ac={problem.characteristic_acceleration / MM_PER_S2:g}")
        per = " + ".join(f"{s.iterations}" for s in r.stages)
        print(f"{label:14s} {r.flight_time / DAY:11.2f} {r.thrust_time / DAY:11.2f} {r.thrust_time_eq5 / DAY:10.2f} "
              f"{r.verification.miss_radius:10.2e} {str(r.verification.ok):>8s} {r.iterations:8d} "
              f"{min(walls):8.2f} {statistics.median(walls):10.2f} {_nlp_time(r):8.2f}  {per} "
              f"({', '.join(s.name for s in r.stages)})")
    plain = Collocation(refine_structure=False, max_refinements=0)
    r, walls = _timed(EARTH_MARS, plain, repeat=repeat)
    print(f"{'plain 40x4':14s} {r.flight_time / DAY:11.2f} {r.thrust_time / DAY:11.2f} {r.thrust_time_eq5 / DAY:10.2f} "
          f"{r.verification.miss_radius:10.2e} {str(r.verification.ok):>8s} {r.iterations:8d} "
          f"{min(walls):8.2f} {statistics.median(walls):10.2f} {_nlp_time(r):8.2f}  single mesh, switches inside "
          "intervals (wall includes re-integrating its node-wise control)")
    print("NLPs [s]: NLP construction + Ipopt + mesh error estimate of the last run; the rest of the wall time is "
          "the verification and the result assembly")


_PROFILE = r"""
import sys, time
t0 = time.perf_counter()
import casadi as ca
import json
import esail_ocp.collocation.nlp as nlp
import esail_ocp.mintime.attempt as attempt
import esail_ocp.mintime.solver as solver
from esail_ocp.problems import get_problem
from esail_ocp.mintime.solver import solve_min_time
if sys.argv[1] == "before":  # the formulation before issue 9: SX, every NLP built
    nlp._SYM, nlp.SOLVER_CACHE.maxsize, nlp._ASSEMBLED, attempt._MUMPS = ca.SX, 0, False, {}
if sys.argv[1] == "graph":  # issue 9's first round: MX, cached, CasADi's derivatives of the whole graph
    nlp._ASSEMBLED, attempt._MUMPS = False, {}
spent = [0.0]
verify = solver.verify_controls
def timed(*a, **k):
    tic = time.perf_counter()
    try:
        return verify(*a, **k)
    finally:
        spent[0] += time.perf_counter() - tic
solver.verify_controls = timed
problem = get_problem("earth-mars")
imports = time.perf_counter() - t0
for label in ("cold", "second"):
    c = nlp.SOLVER_CACHE
    b0, s0, h0, m0, spent[0] = c.build_seconds, c.solve_seconds, c.hits, c.misses, 0.0
    tic = time.perf_counter()
    r = solve_min_time(problem)
    wall = time.perf_counter() - tic
    build, ipopt = c.build_seconds - b0, c.solve_seconds - s0
    print(f"{sys.argv[1]:>6s} {label:>6s} {wall:7.3f} {build:9.3f} {ipopt:7.3f} {spent[0]:7.3f} "
          f"{wall - build - ipopt - spent[0]:6.3f} {c.hits - h0:3d}/{c.misses - m0:<3d} {r.iterations:5d} "
          f"{r.flight_time / 86400:.9f} {r.verification.ok} (imports {imports:.2f} s)", flush=True)
    print("JSON " + json.dumps({"formulation": sys.argv[1], "solve": label, "wall_s": wall, "build_s": build,
                                "ipopt_s": ipopt, "verify_s": spent[0], "hits": c.hits - h0, "misses": c.misses - m0,
                                "iterations": r.iterations, "t_f_days": r.flight_time / 86400,
                                "verified": bool(r.verification.ok)}), flush=True)
"""


def profile(repeat: int, record: str | None = None) -> None:
    """Earth-Mars cold in a fresh process, then again in the same process: where the time goes.

    With ``record``, the best (least wall time) of the ``repeat`` runs of each formulation and solve is
    written there as JSON, for ``scripts/write_findings.py``'s speed table.
    """
    import json
    import subprocess

    print(f"\n== where the time goes: Earth-Mars, fresh process each ({repeat} runs per formulation) ==")
    print("before = SX NLPs, none kept (the formulation before issue 9); graph = MX NLPs, parametric, cached, "
          "CasADi's derivatives of the whole graph; after = the same with the Jacobian and Hessian assembled node by "
          "node and MUMPS ordering by QAMD")
    print(f"{'':>6s} {'solve':>6s} {'wall[s]':>7s} {'build[s]':>9s} {'Ipopt':>7s} {'verify':>7s} {'rest':>6s} "
          f"{'hit/miss':>8s} {'it':>5s} {'t_f [d]':>14s} verified")
    best: dict[str, dict] = {}
    for _ in range(repeat):
        for which in ("before", "graph", "after"):
            out = subprocess.run([sys.executable, "-c", _PROFILE, which], check=True, capture_output=True, text=True)
            for line in out.stdout.splitlines():
                if line.startswith("JSON "):
                    row = json.loads(line[5:])
                    key = f"{row['formulation']} {row['solve']}"
                    if key not in best or row["wall_s"] < best[key]["wall_s"]:
                        best[key] = row
                else:
                    print(line, flush=True)
    if record:
        Path(record).parent.mkdir(parents=True, exist_ok=True)
        Path(record).write_text(json.dumps({"benchmark": "bench_mintime.py --profile", "repeat": repeat,
                                            "date": time.strftime("%Y-%m-%d"), "best": best}, indent=1) + "\n")
        print(f"best of {repeat} written to {record}")


def control_forms() -> None:
    print("\n== control parametrisation, Earth-Mars, single mesh of N x 4 LGR (analytic guess) ==")
    print(f"{'N':>4s} {'sector t_f [d]':>15s} {'it':>5s} {'pitch/throttle t_f [d]':>23s} {'it':>5s}")
    for n in (20, 30, 40, 50, 60):
        row = []
        for form in ("sector", "pitch"):
            r = solve_min_time(EARTH_MARS, Collocation(intervals=n, max_refinements=0, refine_structure=False,
                                                       control_form=form))
            row += [r.flight_time / DAY, r.iterations, r.success]
        print(f"{n:4d} {row[0]:15.3f} {row[1]:5d} {row[3]:23.3f} {row[4]:5d}")


def convergence() -> None:
    print("\n== convergence of the structure-refined Earth-Mars optimum ==")
    print(f"{'intervals':>9s} {'degree':>6s} {'phase int.':>10s} {'t_f [d]':>12s} {'thrust/Eq.5':>12s} "
          f"{'mesh err':>9s} {'miss r [m]':>10s} {'wall [s]':>8s}")
    for kw in ({}, {"degree": 5, "phase_intervals": 120}, {"intervals": 80, "degree": 6, "phase_intervals": 200,
                                                          "mesh_tolerance": 1e-9}):
        o = Collocation(**kw)
        r = solve_min_time(EARTH_MARS, o)
        print(f"{o.intervals:9d} {o.degree:6d} {o.phase_intervals:10d} {r.flight_time / DAY:12.5f} "
              f"{r.thrust_ratio:12.8f} {r.max_mesh_error:9.1e} {r.verification.miss_radius:10.2e} {r.wall_time:8.2f}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--profile", action="store_true", help="only the fresh-process profile")
    parser.add_argument("--record", help="write the profile's best runs to this JSON file")
    args = parser.parse_args()
    profile(args.repeat, args.record)
    if args.profile:
        return 0
    pipeline(args.repeat)
    if not args.quick:
        control_forms()
        convergence()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
