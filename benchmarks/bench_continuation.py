"""What continuation costs and buys: against all cold, with and without its guards, with the warm barrier.

    python benchmarks/bench_continuation.py                       # Earth-Mars and Earth-Venus, 40 a_c per decade
    python benchmarks/bench_continuation.py --radii 0.387 0.6 1.524 3.3 5.2 --ac 0.02 1 --points 40
    python benchmarks/bench_continuation.py --settings continuation cold   # a subset of the settings
    python benchmarks/bench_continuation.py --record results/benchmarks/continuation.json   # appended there

Every line of the grid is one continuation chain, solved in this process from the largest a_c down (as a
study runs it), once per setting:

- ``continuation``: the defaults (each case warm-started from its solved neighbour);
- ``cold``: every case from the analytic guess (a study with ``chain_length=1``);
- ``no-dual-limit``: continuation without ``Heuristics.continuation_dual_limit`` (a diverging attempt runs on
  to ``continuation_max_iter``);
- ``skip-after-fallback``: continuation without ``Heuristics.continuation_after_fallback`` (the neighbour's
  structure is not tried after the neighbour's own attempt failed);
- ``warm-barrier``: continuation with ``Heuristics.continuation_warm_barrier``.

Printed per setting: the wall time, the Ipopt iterations, how many warm cases kept their neighbour's arc
structure (and the mean iterations of that first solve), how many fell back to the full pipeline, how many
verified, and, against the first setting, the largest difference of t_f over the cases verified under both
(with every case that differs by more than 1e-5 d).  With ``--radii`` the lines are those of
``eq5-map-radius`` (base ``EARTH_CIRCULAR``, alpha_max = 30 deg) at the given target radii.  ``--record``
adds the run to a JSON file (one entry per set of lines, replacing an earlier entry for the same lines) for
``scripts/write_speed_table.py``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from esail_ocp.constants import AU, DAY, MM_PER_S2  # noqa: E402
from esail_ocp.mintime.problem import Collocation, Heuristics  # noqa: E402
from esail_ocp.mintime.solver import solve_min_time  # noqa: E402
from esail_ocp.problems import get_problem  # noqa: E402
from esail_ocp.problems.studies import EARTH_CIRCULAR  # noqa: E402

SETTINGS = {  # name: (Heuristics overrides, warm-start from the neighbour)
    "continuation": ({}, True),
    "cold": ({}, False),
    "no-dual-limit": ({"continuation_dual_limit": 1e300}, True),
    "skip-after-fallback": ({"continuation_after_fallback": False}, True),
    "warm-barrier": ({"continuation_warm_barrier": True}, True),
}


def run(lines, setting: str) -> dict:
    overrides, neighbour = SETTINGS[setting]
    options = Collocation(heuristics=dataclasses.replace(Heuristics(), **overrides))
    out = {"wall": 0.0, "iterations": 0, "kept": 0, "kept_first": 0, "fell_back": 0, "verified": 0, "t_f": [],
           "refused": 0, "skipped": 0}
    for problems in lines:
        previous = None
        for problem in problems:
            tic = time.perf_counter()
            try:
                result = solve_min_time(problem, options, initial_guess=previous)
            except ValueError:  # refused by the budget (MAX_FLIGHT_TIME, ...): no solve, the chain starts again
                out["refused"] += 1
                out["t_f"].append(np.nan)
                out.setdefault("arcs", []).append(0)
                previous = None
                continue
            out["wall"] += time.perf_counter() - tic
            out["iterations"] += sum(s.iterations for s in result.stages)
            if previous is not None:
                tried = result.continuation in ("kept", "fell_back")
                out["skipped"] += not tried
                if result.continuation == "kept":
                    out["kept"] += 1
                    out["kept_first"] += result.stages[0].iterations
                else:
                    out["fell_back"] += 1
            ok = bool(result.success and result.verification is not None and result.verification.ok)
            out["verified"] += ok
            out["t_f"].append(result.flight_time / DAY if ok else np.nan)
            out.setdefault("arcs", []).append(len(result.arcs))
            previous = result if result.success and neighbour else None
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ac", nargs=2, type=float, default=(0.1, 1.0), metavar=("LOW", "HIGH"),
                        help="a_c range [mm/s^2], log-spaced (default 0.1 1)")
    parser.add_argument("--points", type=int, default=40, help="a_c values per line (default 40)")
    parser.add_argument("--radii", nargs="+", type=float, help="target radii [AU] of eq5-map-radius lines")
    parser.add_argument("--settings", nargs="+", choices=list(SETTINGS),
                        default=["continuation", "cold", "skip-after-fallback", "no-dual-limit"])
    parser.add_argument("--record", type=Path, help="add the run to this JSON file (for scripts/write_speed_table.py)")
    args = parser.parse_args(argv)
    acs = np.geomspace(args.ac[1], args.ac[0], args.points)  # descending, as a study runs a chain
    if args.radii:
        base = EARTH_CIRCULAR
        bases = [base.with_overrides(target_radius=r * AU) for r in args.radii]
        names = [f"r_f = {r:g} AU" for r in args.radii]
    else:
        bases = [get_problem("earth-mars"), get_problem("earth-venus")]
        names = [b.name for b in bases]
    lines = [[b.with_overrides(characteristic_acceleration=float(a) * MM_PER_S2) for a in acs] for b in bases]
    print(f"{len(lines)} lines ({', '.join(names)}) x {args.points} a_c, {args.ac[1]:g} down to {args.ac[0]:g} "
          f"mm/s^2, one chain each, in this process", flush=True)
    rows = {}
    for setting in args.settings:
        rows[setting] = run(lines, setting)
        print(f"  {setting}: {rows[setting]['wall']:.1f} s", flush=True)
    print(f"{'setting':>14s} {'wall [s]':>8s} {'Ipopt it':>8s} {'kept':>5s} {'it/first':>8s} {'fell back':>9s} "
          f"{'(untried)':>9s} {'verified':>8s} {'refused':>7s}")
    for setting, r in rows.items():
        print(f"{setting:>14s} {r['wall']:8.1f} {r['iterations']:8d} {r['kept']:5d} "
              f"{r['kept_first'] / max(r['kept'], 1):8.1f} {r['fell_back']:9d} {r['skipped']:9d} "
              f"{r['verified']:5d}/{len(acs) * len(lines)} {r['refused']:7d}")
    labels = [f"{name}, a_c = {a:.4g} mm/s^2" for name in names for a in acs]
    first, base = args.settings[0], rows[args.settings[0]]
    for setting in args.settings[1:]:
        other = rows[setting]
        diff = np.abs(np.array(other["t_f"]) - np.array(base["t_f"]))
        both = np.isfinite(diff)
        other["against_first"] = {"verified_both": int(both.sum()),
                                  "largest_days": float(np.max(diff[both], initial=0.0)),
                                  "over_1e-5_days": int(np.sum(diff[both] > 1e-5))}
        print(f"{setting} against {first}: verified under both {both.sum()}; largest |t_f difference| "
              f"{np.max(diff[both], initial=0.0):.3g} d; cases differing by more than 1e-5 d: "
              f"{int(np.sum(diff[both] > 1e-5))}")
        for i in np.nonzero(both & (np.nan_to_num(diff) > 1e-5))[0]:
            print(f"  {labels[i]}: t_f {other['t_f'][i]:.4f} d ({other['arcs'][i]} arcs) under {setting}, "
                  f"{base['t_f'][i]:.4f} d ({base['arcs'][i]} arcs) under {first}")
    if args.record:
        lines_text = (f"{', '.join(names)}; {args.points} a_c from {args.ac[1]:g} down to {args.ac[0]:g} mm/s^2 "
                      f"({(acs[0] / acs[1] - 1) * 100:.1f} % apart)")
        command = "python benchmarks/bench_continuation.py" + (
            f" --radii {' '.join(f'{r:g}' for r in args.radii)}" if args.radii else "") + \
            ("" if (args.ac, args.points) == ((0.1, 1.0), 40) else f" --ac {args.ac[0]:g} {args.ac[1]:g} --points "
                                                                    f"{args.points}")
        entry = {"lines": lines_text, "command": command, "cases": len(acs) * len(lines),
                 "warm_cases": (len(acs) - 1) * len(lines), "date": time.strftime("%Y-%m-%d"),
                 "settings": {k: {f: v for f, v in r.items() if f not in ("t_f", "arcs")} for k, r in rows.items()}}
        old = json.loads(args.record.read_text())["runs"] if args.record.exists() else []
        runs = [e for e in old if e["lines"] != entry["lines"]] + [entry]
        args.record.parent.mkdir(parents=True, exist_ok=True)
        args.record.write_text(json.dumps({"benchmark": "bench_continuation.py", "runs": runs}, indent=1) + "\n")
        print(f"written to {args.record}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
