"""Median wall time of the two reference solves (Earth-Mars, Earth-Venus at the paper's a_c), after a warm-up.

Run it with the interpreters of two installs (e.g. a venv of an older commit and this one), alternately, to
compare ratios within one sitting on a shared machine::

    python benchmarks/bench_solve_speed.py now
    /path/to/old/venv/bin/python benchmarks/bench_solve_speed.py old
"""

from __future__ import annotations

import statistics
import sys
import time


def main(argv: list[str] | None = None) -> int:
    from esail_ocp.mintime import solve_min_time
    from esail_ocp.problems import EARTH_MARS, EARTH_VENUS

    label = (argv if argv is not None else sys.argv[1:] or ["this install"])[0]
    solve_min_time(EARTH_MARS)  # warm-up: the NLPs are built and cached
    solve_min_time(EARTH_VENUS)
    parts = []
    for problem in (EARTH_MARS, EARTH_VENUS):
        times = []
        for _ in range(7):
            tic = time.perf_counter()
            solve_min_time(problem)
            times.append(time.perf_counter() - tic)
        parts.append(f"{problem.name} median {statistics.median(times):.3f} s")
    print(f"{label}: " + "; ".join(parts))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
