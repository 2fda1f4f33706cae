"""Probe for issue 18: does a free-throttle (singular) phase certify a case whose throttle chatters?

Not the pipeline.  ``solve_min_time`` today reads dozens of short thrust/coast "arcs" off a chattering
single-phase solution, skips the structure re-solve and reports the case unverified.  This probe takes that
solution, lays out thrust, coast, one singular arc over the chattering span (the law's free-throttle set,
``Role.FREE``: throttle in [0, 1], pitch bound as before), coast and thrust, re-solves with the switch times
free, refines the phase meshes like the pipeline, and verifies the result by re-integration at 1e-12 (the
collocation polynomial of the singular arc, as for any arc whose control varies).  It prints one table.

Usage::

    python benchmarks/probe_singular.py                    # Earth to 3.31 AU at a_c = 1 mm/s^2, alpha_max 30 deg
    python benchmarks/probe_singular.py --target-au 5.2 --alpha-max 10
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from esail_ocp.constants import AU, DAY, MM_PER_S2, SUN_AU  # noqa: E402
from esail_ocp.mintime import solve_min_time  # noqa: E402
from esail_ocp.mintime.attempt import as_guess  # noqa: E402
from esail_ocp.mintime.controls import Role  # noqa: E402
from esail_ocp.mintime.guess import eq5_thrust_time  # noqa: E402
from esail_ocp.mintime.problem import Collocation  # noqa: E402
from esail_ocp.mintime.solver import assemble  # noqa: E402
from esail_ocp.mintime.stages import SolveContext  # noqa: E402
from esail_ocp.mintime.structure import Arc, arc_meshes  # noqa: E402
from esail_ocp.problems import EARTH_MARS  # noqa: E402


def singular_layout(arcs, flight_time: float, long_coast: float) -> list[tuple[str, float, float]]:
    """Thrust, coast, one singular arc over everything between the first and the last long coast, coast, thrust."""
    long = [i for i, a in enumerate(arcs) if a.kind == "coast" and a.duration > long_coast]
    if len(long) < 2:
        raise SystemExit(f"no chattering span between two coasts longer than {long_coast / DAY:g} d")
    first, last = long[0], long[-1]
    return [(Role.THRUST.value, 0.0, arcs[first].start), (Role.COAST.value, arcs[first].start, arcs[first].end),
            (Role.FREE.value, arcs[first].end, arcs[last].start), (Role.COAST.value, arcs[last].start, arcs[last].end),
            (Role.THRUST.value, arcs[last].end, flight_time)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ac", type=float, default=1.0, help="a_c [mm/s^2]")
    parser.add_argument("--target-au", type=float, default=3.31)
    parser.add_argument("--alpha-max", type=float, default=30.0, help="[deg]")
    parser.add_argument("--long-coast", type=float, default=50.0, help="a coast longer than this [d] bounds the span")
    args = parser.parse_args(argv)
    problem = EARTH_MARS.with_overrides(name="probe", characteristic_acceleration=args.ac * MM_PER_S2,
                                        target_radius=args.target_au * AU, alpha_max=math.radians(args.alpha_max))
    options = Collocation()
    tic = time.perf_counter()
    single = solve_min_time(problem, options)
    single_wall = time.perf_counter() - tic
    layout = singular_layout(single.arcs, single.flight_time, args.long_coast * DAY)
    ctx = SolveContext(problem, options, None, eq5_thrust_time(problem))
    meshes = arc_meshes(tuple(Arc(Role.COAST.value if k == Role.COAST.value else Role.THRUST.value, a, b)
                              for k, a, b in layout), options.phase_intervals, options.degree)
    guess, best, tic = single, None, time.perf_counter()
    for _ in range(options.phase_refinements + 1):
        att = ctx.solve([k for k, _, _ in layout], meshes, guess, [a for _, a, _ in layout],
                        [b - a for _, a, b in layout], warm=best is not None)
        print(f"  re-solve on {sum(m.n_nodes for m in meshes)} nodes: {att.solution.status}, "
              f"{att.solution.iterations} it, mesh error {att.max_error:.1e}", file=sys.stderr)
        if not att.solution.success:
            break
        best, guess = att, as_guess(att)
        if att.max_error <= options.mesh_tolerance:
            break
        meshes = tuple(m.refine(e, options.mesh_tolerance) for m, e in zip(meshes, att.errors))
        layout = [(k, ph.start * SUN_AU.time, (ph.start + ph.duration) * SUN_AU.time)
                  for (k, _, _), ph in zip(layout, att.solution.phases)]
    if best is None:
        print("the singular re-solve did not converge")
        return 1
    result = assemble(ctx, best, [], tic, True, "probe", None)
    singular = best.solution.phases[2]
    throttle = np.linalg.norm(singular.controls, axis=1)
    inner = throttle[len(throttle) // 10: -len(throttle) // 10]  # away from the junctions
    print("| solve | t_f [d] | arcs | verified | miss r [m] | mesh error | wall [s] |")
    print("|---|---|---|---|---|---|---|")
    print(f"| solve_min_time | {single.flight_time / DAY:.4f} | {len(single.arcs)} | {single.verification.ok} "
          f"| {single.verification.miss_radius:.3g} | {single.max_mesh_error:.1e} | {single_wall:.1f} |")
    print(f"| thrust, coast, singular, coast, thrust | {result.flight_time / DAY:.4f} | "
          f"{' '.join(f'{(b - a) / DAY:.1f}' for _, a, b in layout)} d | {result.verification.ok} "
          f"| {result.verification.miss_radius:.3g} | {best.max_error:.1e} | {time.perf_counter() - tic:.1f} |")
    print(f"\nsingular arc: throttle {inner.min():.3f} to {inner.max():.3f} on its inner 80 % "
          f"({throttle.min():.2g} to {throttle.max():.2g} at its junctions), mean {inner.mean():.3f}; "
          f"mean |step| between neighbouring nodes {np.abs(np.diff(inner)).mean():.3f} (a smooth singular "
          "control steps by far less than its range; a chattering one by a large part of it)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
