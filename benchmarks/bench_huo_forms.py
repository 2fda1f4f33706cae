"""Which NLP form of the huo2018 control set works: iterations, t_f and failures on Earth-Mars and Earth-Venus.

Each free-throttle form of :mod:`esail_ocp.mintime.controls.huo2018` solves the first (single-phase) mesh and the
full pipeline from the analytic guess and from a few stretched guesses (t_f scaled by 0.9-1.3).

Usage::

    python benchmarks/bench_huo_forms.py [--problems earth-mars earth-venus] [--forms huo-pitch huo-hull]
"""

from __future__ import annotations

import argparse
import json
import time

from esail_ocp.constants import DAY
from esail_ocp.mintime import solve_min_time
from esail_ocp.mintime.guess import analytic_guess, eq5_thrust_time
from esail_ocp.mintime.problem import Collocation
from esail_ocp.problems import get_problem


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--problems", nargs="+", default=["earth-mars"])
    ap.add_argument("--forms", nargs="+", default=["huo-pitch", "huo-hull"])
    ap.add_argument("--scales", nargs="+", type=float, default=[1.0])
    ap.add_argument("--structure", action="store_true", help="run the full pipeline (structure refinement)")
    ap.add_argument("--json", help="write the rows here")
    args = ap.parse_args()
    rows = []
    print("| problem | form | guess t_f / T5 | status | t_f [d] | iterations | coast arcs | verified | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in args.problems:
        problem = get_problem(name).with_overrides(thrust_model="huo2018", name=f"{name}-huo2018")
        t5 = eq5_thrust_time(problem)
        for form in args.forms:
            options = Collocation(control_form=form, refine_structure=args.structure)
            for scale in args.scales:
                tic = time.perf_counter()
                r = solve_min_time(problem, options, analytic_guess(problem, scale * t5))
                row = dict(problem=name, form=form, scale=scale, status=r.status, success=bool(r.success),
                           t_f_days=r.flight_time / DAY, iterations=r.iterations, coast_arcs=r.coast_arcs,
                           verified=bool(r.verification.ok), wall_s=time.perf_counter() - tic)
                rows.append(row)
                print(f"| {name} | {form} | {scale:g} | {r.status} | {row['t_f_days']:.4f} | {r.iterations} | "
                      f"{r.coast_arcs} | {row['verified']} | {row['wall_s']:.1f} |", flush=True)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main()
