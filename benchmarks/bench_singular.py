"""The singular-arc cases of issue 18: each solved by the default pipeline, its arcs and minimum-principle check.

Earth to 3.31 AU and to 5.2 AU at a_c = 1 mm/s^2 (alpha_max 30 deg), Earth-Mars and Earth to 5.2 AU at
1 mm/s^2 with alpha_max = 10 deg, the same two far targets under the huo2018 law, and the three isolated cells
the maps left unverified before (0.5999 AU at 0.4955 mm/s^2, 1.681 AU at 0.3001, 3.706 AU at 0.2221), then
Earth-Mars and Earth-Venus at the paper's a_c, whose optima have no singular arc.  One Markdown table: t_f, the
arc kinds in order, the singular time, the largest |S|/max|S| and |H + 1| on a singular arc, the re-integration
miss, Ipopt iterations and wall time; ``--record`` writes it as JSON too.

Usage::

    python benchmarks/bench_singular.py
    python benchmarks/bench_singular.py --record results/benchmarks/singular.json
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from esail_ocp.constants import AU, DAY, MM_PER_S2  # noqa: E402
from esail_ocp.mintime import solve_min_time  # noqa: E402
from esail_ocp.problems import EARTH_MARS, EARTH_VENUS  # noqa: E402

CASES = (  # name, a_c [mm/s^2], r_f [AU] (None: the problem's own), alpha_max [deg], thrust law
    ("earth-3.31au", 1.0, 3.31, 30.0, "ideal"),
    ("earth-mars-10deg", 1.0, None, 10.0, "ideal"),
    ("earth-5.2au-10deg", 1.0, 5.2, 10.0, "ideal"),
    ("earth-5.2au", 1.0, 5.2, 30.0, "ideal"),
    ("huo2018-3.31au", 1.0, 3.31, None, "huo2018"),
    ("huo2018-5.2au", 1.0, 5.2, None, "huo2018"),
    ("cell-0.5999au", 0.4955, 0.5999, 30.0, "ideal"),
    ("cell-1.681au", 0.3001, 1.681, 30.0, "ideal"),
    ("cell-3.706au", 0.2221, 3.706, 30.0, "ideal"),
    ("earth-mars", None, None, None, "ideal"),
    ("earth-venus", None, None, None, "ideal"),
)


def _problem(name, ac, target, alpha, law):
    base = EARTH_VENUS if name == "earth-venus" else EARTH_MARS
    fields = {"name": name}
    if ac is not None:
        fields["characteristic_acceleration"] = ac * MM_PER_S2
    if target is not None:
        fields["target_radius"] = target * AU
    if alpha is not None:
        fields["alpha_max"] = math.radians(alpha)
    if law != "ideal":
        fields["thrust_model"] = law
    return base.with_overrides(**fields)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", type=Path, help="write the rows as JSON here")
    args = parser.parse_args(argv)
    rows = []
    for case in CASES:
        problem = _problem(*case)
        tic = time.perf_counter()
        r = solve_min_time(problem)
        wall = time.perf_counter() - tic
        checks = r.verification.singular
        rows.append({
            "case": case[0], "verified": bool(r.success and r.verification.ok), "t_f_days": r.flight_time / DAY,
            "arcs": "-".join(a.kind[0] for a in r.arcs) if len(r.arcs) <= 12 else f"{len(r.arcs)} arcs",
            "singular_days": r.singular_time / DAY,
            "switching": max((c.switching for c in checks), default=None),
            "hamiltonian": max((c.hamiltonian for c in checks), default=None),
            "miss_radius_m": r.verification.miss_radius, "iterations": r.iterations, "wall_s": wall,
        })
    print("| case | verified | t_f [d] | arcs (t/c/s) | singular [d] | max S/max|S| | max |H+1| | miss r [m] "
          "| iterations | wall [s] |")
    print("|---|---|---:|---|---:|---:|---:|---:|---:|---:|")
    for row in rows:
        s = "" if row["switching"] is None else f"{row['switching']:.1e}"
        h = "" if row["hamiltonian"] is None else f"{row['hamiltonian']:.1e}"
        print(f"| {row['case']} | {row['verified']} | {row['t_f_days']:.6f} | {row['arcs']} | "
              f"{row['singular_days']:.2f} | {s} | {h} | {row['miss_radius_m']:.3g} | {row['iterations']} | "
              f"{row['wall_s']:.2f} |")
    if args.record:
        args.record.write_text(json.dumps({"date": time.strftime("%Y-%m-%d"), "rows": rows}, indent=1) + "\n")
    return 0 if all(row["verified"] for row in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
