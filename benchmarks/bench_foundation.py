"""Speed of the foundation: the Fig. 4 grid and the analytic functions.

Targets (issue 2): the whole Fig. 4 grid (10 a_c values x 8 pitch angles, ten-year
integrations at 1e-12) in under 10 s on a 2-core machine; the analytic functions
over 10^6 points in well under a second.  Run:  python benchmarks/bench_foundation.py
(``--record results/benchmarks/foundation.json`` also writes the rows, for ``scripts/write_speed_table.py``).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from esail_ocp.constants import MM_PER_S2, YEAR
from esail_ocp.dynamics import analytic
from esail_ocp.dynamics.propagate import _normalised_integrator, propagate_constant_pitch
from esail_ocp.paper.cases import PAPER_SPAN, radial_error_grid


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - start)
    return min(times), out


def measure() -> list[tuple[str, float]]:
    ac, alpha = 0.1 * MM_PER_S2, np.radians(30)
    t = np.linspace(0.0, 10 * YEAR, 1_000_000)
    rows = []
    seconds, _ = best_of(lambda: analytic.analytic_trajectory(t, ac, alpha))
    rows.append(("analytic_trajectory, all of Eqs. (5)-(12), 1e6 times", seconds))
    h = analytic.angular_momentum(t, ac, alpha, analytic.np.sqrt(analytic.MU_SUN * analytic.AU))
    seconds, _ = best_of(lambda: analytic.radius_from_angular_momentum(h, ac, alpha))
    rows.append(("radius_from_angular_momentum, Eq. (6), 1e6 points", seconds))
    seconds, _ = best_of(lambda: analytic.polar_angle(h, ac, alpha, h[0]))
    rows.append(("polar_angle, Eqs. (10)-(11), 1e6 points", seconds))
    t10 = np.linspace(0.0, PAPER_SPAN, 7306)
    seconds, _ = best_of(lambda: propagate_constant_pitch(ac, alpha, t10))
    rows.append(("one ten-year propagation at 1e-12, 7306 outputs", seconds))
    _normalised_integrator.cache_clear()
    seconds, grid = best_of(lambda: radial_error_grid(), repeat=1)
    rows.append((f"Fig. 4 grid, {grid.rho.size} ten-year cases at 1e-12 (cold)", seconds))
    seconds, _ = best_of(lambda: radial_error_grid(), repeat=2)
    rows.append((f"Fig. 4 grid, {grid.rho.size} cases (integrators cached)", seconds))
    width = max(len(r[0]) for r in rows)
    print(f"{'case':<{width}}  wall [s]")
    for name, sec in rows:
        print(f"{name:<{width}}  {sec:8.3f}")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", help="write the rows to this JSON file")
    args = parser.parse_args()
    rows = measure()
    if args.record:
        Path(args.record).parent.mkdir(parents=True, exist_ok=True)
        Path(args.record).write_text(json.dumps({"benchmark": "bench_foundation.py", "date": time.strftime("%Y-%m-%d"),
                                                 "rows": [{"case": n, "wall_s": s} for n, s in rows]}, indent=1) + "\n")


if __name__ == "__main__":
    main()
