"""The three-dimensional solver: its two coordinate sets compared, the cold Earth-Mars time, the cost per revolution.

Three measurements, one process each where the time is "cold":

1. **Coordinates.** Earth's orbit to Mars's, Venus's and Mercury's real orbits at a_c = 0.1, 0.3 and
   1 mm/s^2 (alpha_max 30 deg) with the departure longitude fixed at 1 rad (a Cartesian NLP needs a fixed
   departure), solved with equinoctial and with Cartesian states: converged and verified or not, t_f,
   first-mesh Ipopt iterations and wall time, and the two t_f's difference.
2. **Cold Earth-Mars.** Earth's orbit to Mars's at 0.1 mm/s^2 with the departure free, the solve's wall time in
   a fresh Python process (NLP construction included, imports not), median of ``--repeats``.
3. **Per revolution.** The circle-to-circle Earth-Mars and Earth-Venus transfers at the paper's a_c by the
   planar solver (:func:`esail_ocp.mintime.solve_min_time`) and by the three-dimensional one, and Earth to
   Mercury's real orbit at 0.1 mm/s^2 (18 revolutions) against the planar Earth to 0.387 AU circle: wall time
   per revolution, each solve warm (its NLPs built once before).

Usage::

    python benchmarks/bench_spatial.py --record results/benchmarks/spatial.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from esail_ocp.constants import AU, MM_PER_S2  # noqa: E402
from esail_ocp.mintime import solve_min_time  # noqa: E402
from esail_ocp.orbits import Orbit, planet  # noqa: E402
from esail_ocp.problems import EARTH_MARS, EARTH_VENUS  # noqa: E402
from esail_ocp.spatial import OrbitTransfer, solve_orbit_transfer  # noqa: E402

BODIES = ("mars", "venus", "mercury")
ACCELERATIONS = (0.1, 0.3, 1.0)

_COLD = """
import time
from esail_ocp.orbits import planet
from esail_ocp.spatial import OrbitTransfer, solve_orbit_transfer
problem = OrbitTransfer("earth-mars-orbit", planet("earth"), planet("mars"), 1e-4)
tic = time.perf_counter()
result = solve_orbit_transfer(problem)
print(time.perf_counter() - tic, result.verified, result.flight_time_days)
"""


def coordinates_rows() -> list[dict]:
    rows = []
    for body in BODIES:
        for ac in ACCELERATIONS:
            problem = OrbitTransfer(f"earth-{body}", planet("earth"), planet(body), ac * MM_PER_S2,
                                    departure_longitude=1.0)
            row = {"target": body, "a_c_mm_s2": ac}
            for coordinates in ("mee", "cartesian"):
                tic = time.perf_counter()
                r = solve_orbit_transfer(problem, coordinates=coordinates)
                row[coordinates] = {"verified": r.verified, "t_f_days": r.flight_time_days,
                                    "first_iterations": r.iterations, "wall_s": time.perf_counter() - tic,
                                    "arcs": len(r.arcs)}
            row["difference_days"] = abs(row["mee"]["t_f_days"] - row["cartesian"]["t_f_days"])
            rows.append(row)
            print(f"  {body:8s} {ac:4.1f}: mee {row['mee']['t_f_days']:10.4f} d {row['mee']['wall_s']:5.2f} s "
                  f"{row['mee']['first_iterations']:4d} it {'V' if row['mee']['verified'] else 'X'} | cartesian "
                  f"{row['cartesian']['t_f_days']:10.4f} d {row['cartesian']['wall_s']:5.2f} s "
                  f"{row['cartesian']['first_iterations']:4d} it {'V' if row['cartesian']['verified'] else 'X'}",
                  flush=True)
    return rows


def cold_runs(repeats: int) -> list[dict]:
    runs = []
    for _ in range(repeats):
        out = subprocess.run([sys.executable, "-c", _COLD], capture_output=True, text=True, check=True).stdout
        wall, verified, days = out.split()
        runs.append({"wall_s": float(wall), "verified": verified == "True", "t_f_days": float(days)})
        print(f"  cold Earth-Mars orbit: {float(wall):.2f} s, verified {verified}, t_f {float(days):.4f} d", flush=True)
    return runs


def _timed(solve):
    solve()  # builds the NLPs
    tic = time.perf_counter()
    result = solve()
    return result, time.perf_counter() - tic


def per_revolution_rows() -> list[dict]:
    rows = []
    pairs = (
        ("earth-mars circles", lambda: solve_min_time(EARTH_MARS), lambda: solve_orbit_transfer(OrbitTransfer(
            "c", Orbit.circular(AU), Orbit.circular(1.524 * AU), 0.1 * MM_PER_S2, departure_longitude=0.0))),
        ("earth-venus circles", lambda: solve_min_time(EARTH_VENUS), lambda: solve_orbit_transfer(OrbitTransfer(
            "c", Orbit.circular(AU), Orbit.circular(0.723 * AU), 0.1 * MM_PER_S2, departure_longitude=0.0))),
        ("earth-mercury (planar: 0.387 AU circle)",
         lambda: solve_min_time(EARTH_VENUS.with_overrides(target_radius=0.387098 * AU)),
         lambda: solve_orbit_transfer(OrbitTransfer("m", planet("earth"), planet("mercury"), 0.1 * MM_PER_S2))),
    )
    for name, planar, spatial in pairs:
        p_result, p_wall = _timed(planar)
        s_result, s_wall = _timed(spatial)
        p_revs = float(p_result.revolutions)
        row = {"case": name, "planar_wall_s": p_wall, "planar_revolutions": p_revs,
               "spatial_wall_s": s_wall, "spatial_revolutions": s_result.revolutions,
               "planar_s_per_revolution": p_wall / p_revs,
               "spatial_s_per_revolution": s_wall / s_result.revolutions,
               "planar_t_f_days": p_result.flight_time / 86400.0, "spatial_t_f_days": s_result.flight_time_days}
        row["ratio"] = row["spatial_s_per_revolution"] / row["planar_s_per_revolution"]
        rows.append(row)
        print(f"  {name}: planar {p_wall:.2f} s / {p_revs:.2f} rev, spatial {s_wall:.2f} s / "
              f"{s_result.revolutions:.2f} rev: {row['ratio']:.1f}x per revolution", flush=True)
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", type=Path, help="write the measurements as JSON here")
    parser.add_argument("--repeats", type=int, default=3, help="cold Earth-Mars runs (fresh processes)")
    args = parser.parse_args(argv)
    print("cold Earth-Mars orbit (0.1 mm/s^2, departure free):")
    cold = cold_runs(args.repeats)
    print("coordinates, departure longitude 1 rad:")
    rows = coordinates_rows()
    print("cost per revolution, warm:")
    revs = per_revolution_rows()
    median = statistics.median(r["wall_s"] for r in cold)
    print(f"cold Earth-Mars orbit median {median:.2f} s over {len(cold)} runs")
    if args.record:
        args.record.parent.mkdir(parents=True, exist_ok=True)
        args.record.write_text(json.dumps({"cold_earth_mars": cold, "cold_median_s": median, "coordinates": rows,
                                           "per_revolution": revs}, indent=1) + "\n")


if __name__ == "__main__":
    main()
