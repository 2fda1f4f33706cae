"""How much of the package one solve of Earth-Mars passes through.

Counts the package's modules that ``import esail_ocp.mintime`` loads, and the modules (and functions) whose code
runs during ``solve_min_time(EARTH_MARS)`` (a ``sys.setprofile`` hook on Python calls).  A restructuring that
merges duplicated paths shows up as fewer of both.

Usage::

    python benchmarks/bench_modules.py            # one line per count, then the modules that ran
"""

from __future__ import annotations

import sys
from collections import Counter


def main() -> None:
    from esail_ocp.mintime import solve_min_time
    from esail_ocp.mintime.problem import Transfer  # noqa: F401  (the problem's own module)
    from esail_ocp.problems import EARTH_MARS

    loaded = sorted(m for m in sys.modules if m.startswith("esail_ocp"))
    calls: Counter[str] = Counter()
    functions: set[tuple[str, str]] = set()

    def profile(frame, event, arg):  # noqa: ARG001
        if event == "call":
            module = frame.f_globals.get("__name__", "")
            if module.startswith("esail_ocp"):
                calls[module] += 1
                functions.add((module, frame.f_code.co_qualname))

    sys.setprofile(profile)
    try:
        result = solve_min_time(EARTH_MARS)
    finally:
        sys.setprofile(None)
    print(f"t_f = {result.flight_time / 86400.0:.6f} d, verified {result.verification.ok}")
    print(f"modules loaded: {len(loaded)}")
    print(f"modules run during the solve: {len(calls)}")
    print(f"functions run during the solve: {len(functions)}")
    for module, n in sorted(calls.items()):
        print(f"  {module:40s} {n:8d} calls")


if __name__ == "__main__":
    main()
