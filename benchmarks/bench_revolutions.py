"""Seconds per case against revolutions (1 to ~60) and against mesh size (not a test; run it and read the tables).

    python benchmarks/bench_revolutions.py            # both tables (a few minutes)
    python benchmarks/bench_revolutions.py --quick    # the short transfers and the mesh table only
    python benchmarks/bench_revolutions.py --record results/benchmarks/revolutions.json
    python benchmarks/bench_revolutions.py --build   # NLP construction against nodes only (about a minute)
    python benchmarks/bench_revolutions.py --build --record results/benchmarks/build.json
    python benchmarks/bench_revolutions.py --barrier # the first mesh's barrier on long spirals, both ways

Revolutions: circle-to-circle transfers from 1 AU to Mars, Venus and Mercury at
smaller and smaller a_c and alpha_max, each solved cold (the default pipeline,
the analytic guess).  Mesh size: Earth-Mars on one uniform mesh of N x 4 LGR
(no refinement, no structure).  Each row splits the wall time into NLP
construction, Ipopt and the rest (verification, mesh error, assembly), from the
per-process solver cache's counters, and gives the Ipopt cost per node and
iteration (linear in the nodes if that column is flat).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import esail_ocp.collocation.nlp as nlp  # noqa: E402
from esail_ocp.constants import AU, DAY, MM_PER_S2  # noqa: E402
from esail_ocp.mintime.problem import Collocation  # noqa: E402
from esail_ocp.mintime.solver import solve_min_time  # noqa: E402
from esail_ocp.problems import EARTH_MARS, EARTH_VENUS  # noqa: E402

MERCURY = EARTH_MARS.with_overrides(name="earth-mercury", target_radius=0.387 * AU)
CASES = [  # (problem, a_c [mm/s^2], alpha_max [deg]); measured from ~1 to ~60 revolutions
    (EARTH_MARS, 1.0, 30), (EARTH_MARS, 0.3, 30), (EARTH_MARS, 0.1, 30), (EARTH_VENUS, 0.1, 30),
    (EARTH_MARS, 0.05, 20), (MERCURY, 0.1, 30), (EARTH_VENUS, 0.05, 10), (MERCURY, 0.05, 20), (MERCURY, 0.05, 10),
]
QUICK = 4


def _timed(problem, options=None):
    c = nlp.SOLVER_CACHE
    b0, s0 = c.build_seconds, c.solve_seconds
    tic = time.perf_counter()
    r = solve_min_time(problem, options)
    wall = time.perf_counter() - tic
    return r, wall, c.build_seconds - b0, c.solve_seconds - s0


ROWS: list[dict] = []


def _row(label, r, wall, build, ipopt):
    last = r.stages[-1]
    node_it = sum(s.nodes * s.iterations for s in r.stages)
    ROWS.append({"case": label, "revolutions": r.revolutions, "t_f_days": r.flight_time / DAY, "nodes": last.nodes,
                 "iterations": r.iterations, "wall_s": wall, "build_s": build, "ipopt_s": ipopt,
                 "us_per_node_iteration": 1e6 * ipopt / max(node_it, 1),
                 "verified": bool(r.success and r.verification.ok)})
    print(f"{label:28s} {r.revolutions:6.1f} {r.flight_time / DAY:9.1f} {last.nodes:6d} {r.iterations:6d} "
          f"{wall:8.2f} {build:7.2f} {ipopt:7.2f} {wall - build - ipopt:6.2f} "
          f"{1e6 * ipopt / max(node_it, 1):9.2f} {str(r.success and r.verification.ok):>8s}", flush=True)


def _header(first):
    print(f"{first:28s} {'rev':>6s} {'t_f [d]':>9s} {'nodes':>6s} {'it':>6s} {'wall [s]':>8s} {'build':>7s} "
          f"{'Ipopt':>7s} {'rest':>6s} {'us/node/it':>9s} {'verified':>8s}")


def revolutions(quick: bool) -> None:
    print("== seconds per case against revolutions (cold, default pipeline) ==")
    _header("case")
    for problem, a_c, alpha in CASES[:QUICK] if quick else CASES:
        p = problem.with_overrides(characteristic_acceleration=a_c * MM_PER_S2, alpha_max=math.radians(alpha))
        _row(f"{problem.name} {a_c:g} mm/s^2 {alpha:g} deg", *_timed(p))


def mesh_size() -> None:
    print("\n== seconds per case against mesh size (Earth-Mars, one uniform N x 4 mesh, no refinement) ==")
    _header("mesh")
    for n in (20, 40, 80, 160, 320):
        o = Collocation(intervals=n, max_refinements=0, refine_structure=False)
        _row(f"{n} x 4", *_timed(EARTH_MARS, o))


def build_scaling() -> None:
    """NLP construction and one Ipopt iteration on uniform meshes of 100 to 3200 intervals x 4, with the
    Jacobian and Hessian assembled node by node and with CasADi's derivatives of the whole graph."""
    import esail_ocp.mintime.attempt as attempt
    from esail_ocp.collocation.transcription import Mesh
    from esail_ocp.mintime.guess import analytic_guess, eq5_thrust_time

    print("\n== NLP construction against nodes (Earth-Mars, one uniform N x 4 mesh, one Ipopt iteration) ==")
    print(f"{'intervals':>9s} {'nodes':>6s} {'assembled: build [s]':>21s} {'1st iteration [s]':>17s} "
          f"{'CasADi graph: build [s]':>23s} {'1st iteration [s]':>17s}")
    guess = analytic_guess(EARTH_MARS)
    options = Collocation(max_iterations=1)
    saved = nlp._ASSEMBLED, dict(attempt._MUMPS)
    try:
        for n in (100, 200, 400, 800, 1600, 3200):
            mesh, row = Mesh.uniform(n, 4), []
            for assembled in (True, False):
                nlp._ASSEMBLED = assembled
                attempt._MUMPS.clear()
                attempt._MUMPS.update(saved[1] if assembled else {})
                nlp.SOLVER_CACHE.clear()
                tic = time.perf_counter()
                attempt.solve_phases(EARTH_MARS, options, ("sector",), (mesh,), guess, (0.0,), (float(guess.t[-1]),),
                                     None, eq5_thrust_time(EARTH_MARS))
                wall = time.perf_counter() - tic
                build = nlp.SOLVER_CACHE.build_seconds
                row += [build, wall - build]
            print(f"{n:9d} {mesh.n_nodes:6d} {row[0]:21.2f} {row[1]:17.2f} {row[2]:23.2f} {row[3]:17.2f}", flush=True)
            ROWS.append({"intervals": n, "nodes": mesh.n_nodes, "assembled_build_s": row[0],
                         "assembled_first_iteration_s": row[1], "graph_build_s": row[2],
                         "graph_first_iteration_s": row[3]})
    finally:
        nlp._ASSEMBLED = saved[0]
        attempt._MUMPS.clear()
        attempt._MUMPS.update(saved[1])
        nlp.SOLVER_CACHE.clear()


def barrier() -> None:
    """First-mesh iterations and t_f with ``Heuristics.long_spiral_mu_init`` and with Ipopt's ordinary barrier."""
    print("\n== the first mesh's barrier (cold, default pipeline): long-spiral mu_init against Ipopt's 0.1 ==")
    print(f"{'case':28s} {'rev':>6s} {'mesh 0 it':>9s} {'ordinary':>9s} {'wall [s]':>8s} {'ordinary':>9s} "
          f"{'t_f [d]':>12s} {'ordinary':>12s}")
    ordinary = Collocation(heuristics={"long_spiral_revolutions": 1e9})
    for problem, a_c, alpha in CASES:
        p = problem.with_overrides(characteristic_acceleration=a_c * MM_PER_S2, alpha_max=math.radians(alpha))
        (r, wall, _, _), (o, wall_o, _, _) = _timed(p), _timed(p, ordinary)
        print(f"{problem.name + f' {a_c:g} mm/s^2 {alpha:g} deg':28s} {r.revolutions:6.1f} "
              f"{r.stages[0].iterations:9d} {o.stages[0].iterations:9d} {wall:8.2f} {wall_o:9.2f} "
              f"{r.flight_time / DAY:12.4f} {o.flight_time / DAY:12.4f}", flush=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--record", help="write the rows to this JSON file (for scripts/write_speed_table.py)")
    parser.add_argument("--build", action="store_true", help="only the NLP construction against nodes")
    parser.add_argument("--barrier", action="store_true", help="only the first mesh's barrier, both ways")
    args = parser.parse_args()
    if args.barrier:
        barrier()
        return 0
    if args.build:
        build_scaling()
    else:
        revolutions(args.quick)
        mesh_size()
    if args.record:
        import json

        Path(args.record).parent.mkdir(parents=True, exist_ok=True)
        name = "bench_revolutions.py" + (" --quick" if args.quick else "") + (" --build" if args.build else "")
        Path(args.record).write_text(json.dumps({"benchmark": name, "date": time.strftime("%Y-%m-%d"), "rows": ROWS},
                                                indent=1) + "\n")
    print("nodes: of the last Ipopt solve; us/node/it: Ipopt seconds over the sum of nodes x iterations of all solves")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
