"""Fakes shared by the tests: a fast, deterministic stand-in for the minimum-time solver.

:func:`fake_solve` answers like ``solve_min_time`` (the attributes a study reads)
from a closed formula, so that the study machinery (continuation, resume,
executors, kills) is tested in milliseconds.
"""

from __future__ import annotations

import json
import math
import os
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

from esail_ocp.constants import DAY, MM_PER_S2
from esail_ocp.mintime.problem import Transfer
from esail_ocp.problems.transfers import EARTH_MARS, EARTH_VENUS
from esail_ocp.studies.definition import Study

# --------------------------------------------------------------------------- the fake solver


@dataclass(frozen=True)
class FakeVerification:
    miss_radius: float
    miss_radial_velocity: float
    miss_angular_momentum: float
    ok: bool
    message: str


@dataclass(frozen=True)
class FakeResult:
    """The attributes of MinTimeResult that a study reads."""

    success: bool
    status: str
    message: str
    problem: object
    flight_time: float
    thrust_time: float
    thrust_time_eq5: float
    switch_times: tuple
    coast_arcs: int
    revolutions: float
    verification: FakeVerification
    iterations: int
    wall_time: float

    def save(self, path) -> Path:
        """Write the result as JSON (exact round trip through :meth:`load`), like MinTimeResult.save."""
        path = Path(path)
        path.write_text(json.dumps({"format": "tests.FakeResult/1", **asdict(self)}))
        return path

    @classmethod
    def load(cls, path) -> FakeResult:
        """Read a result written by :meth:`save`."""
        data = json.loads(Path(path).read_text())
        if data.pop("format", None) != "tests.FakeResult/1":
            raise ValueError(f"{path}: not a FakeResult")
        return cls(**{**data, "problem": Transfer(**data["problem"]), "switch_times": tuple(data["switch_times"]),
                      "verification": FakeVerification(**data["verification"])})


FAIL_AC = 0.3 * MM_PER_S2  # fake_solve reports an Ipopt failure here
RAISE_AC = 0.4 * MM_PER_S2  # and raises here


def fake_solve(problem, warm_start):
    """Deterministic stand-in for solve_min_time: t_f ~ a_c^-0.9, fewer iterations when warm.

    The answer depends on the problem only; the iteration count records whether
    a warm start was given, so that a table also checks the continuation.
    """
    delay = float(os.environ.get("ESAIL_FAKE_DELAY", "0"))
    if delay:
        time.sleep(delay)
    a_c = problem.characteristic_acceleration
    if math.isclose(a_c, RAISE_AC):
        raise RuntimeError("fake solver crashed")
    if warm_start is not None:
        assert isinstance(warm_start, FakeResult) and warm_start.success
    scale = (0.1 * MM_PER_S2 / a_c) ** 0.9 * abs(math.log(problem.target_radius / problem.initial_radius))
    t_f = 1782.0 * DAY * scale / math.log(1.524) * (math.radians(30) / problem.alpha_max) ** 0.3
    if problem.target_phase is not None:
        t_f *= 1.0 + 0.1 * math.sin(problem.target_phase)
    thrust = 0.9 * t_f * (1.0 + a_c / MM_PER_S2 * 0.1)
    ok = not math.isclose(a_c, FAIL_AC)
    return FakeResult(
        success=ok, status="Solve_Succeeded" if ok else "Maximum_Iterations_Exceeded",
        message="" if ok else "Ipopt: maximum number of iterations exceeded", problem=problem,
        flight_time=t_f, thrust_time=thrust, thrust_time_eq5=0.9 * t_f, switch_times=(0.45 * t_f, 0.55 * t_f),
        coast_arcs=1, revolutions=t_f / (365.25 * DAY), verification=FakeVerification(1e-3, 1e-9, 1e3, ok, ""),
        iterations=8 if warm_start is not None else 30, wall_time=1e-3 * (1 + (warm_start is None)),
    )


fake_solve.result_type = FakeResult  # what run_study caches for warm starts, through FakeResult.save/load


def ac_values(*mm_s2):
    return tuple(v * MM_PER_S2 for v in mm_s2)


_AXES = ("characteristic_acceleration", "target_radius", "alpha_max", "target_phase")


def small_study(**kw) -> Study:
    """Two targets over six a_c; an axis given as a keyword (``alpha_max=...``) replaces or adds that axis."""
    axes = {"characteristic_acceleration": ac_values(0.05, 0.08, 0.1, 0.15, 0.2, 0.25)}
    axes.update((a, kw.pop(a)) for a in list(kw) if a in _AXES)
    defaults = dict(name="fake", problem=(EARTH_MARS, EARTH_VENUS), chain_length=3,
                    axes={a: axes[a] for a in _AXES if a in axes})
    defaults.update(kw)
    return Study(**defaults)



def summary_text(directory: Path) -> str:
    return (Path(directory) / "summary.csv").read_text()


def sticky_solve(problem, warm_start):
    """fake_solve whose warm starts land on a worse local optimum (100 days longer)."""
    result = fake_solve(problem, warm_start)
    return replace(result, flight_time=result.flight_time + 100 * DAY) if warm_start is not None else result


sticky_solve.result_type = FakeResult


def dying_solve(problem, warm_start):
    """fake_solve, but with ESAIL_FAKE_DIE set the worker process dies on one case (use a process pool)."""
    if os.environ.get("ESAIL_FAKE_DIE") and math.isclose(problem.characteristic_acceleration, DIE_AC):
        os._exit(3)
    return fake_solve(problem, warm_start)


dying_solve.result_type = FakeResult
DIE_AC = 0.12 * MM_PER_S2

BAND_AC = (0.1873 * MM_PER_S2, 0.2411 * MM_PER_S2)
"""band_solve: Eq. (5) fails (thrust ratio 1.02, one coast arc fewer) strictly inside this a_c interval."""


def band_solve(problem, warm_start):
    """fake_solve with a band of a_c where the thrust time exceeds Eq. (5), as the real optimum has."""
    result = fake_solve(problem, warm_start)
    inside = BAND_AC[0] < problem.characteristic_acceleration < BAND_AC[1]
    thrust = result.thrust_time_eq5 * (1.02 if inside else 1.0 + 1e-9)
    return replace(result, thrust_time=thrust, coast_arcs=1 if inside else 2)


band_solve.result_type = FakeResult

BAD_AC = 0.28 * MM_PER_S2
"""monotone_bad_solve: here a solve not started from a smaller a_c ends 300 days above the optimum."""


def monotone_bad_solve(problem, warm_start):
    """band_solve with one injected bad local optimum, escaped only from a weaker neighbour's solution."""
    result = band_solve(problem, warm_start)
    a_c = problem.characteristic_acceleration
    from_weaker = warm_start is not None and warm_start.problem.characteristic_acceleration < a_c
    if math.isclose(a_c, BAD_AC) and not from_weaker:
        return replace(result, flight_time=result.flight_time + 300 * DAY)
    return result


monotone_bad_solve.result_type = FakeResult


def crossing_solve(problem, warm_start):
    """band_solve whose band branch reaches past the band's upper edge, 1 day slower, when continued into it.

    Just above ``BAND_AC[1]`` (up to 0.26 mm/s^2), a solve warm-started from a case inside the band
    stays on the band's branch (Eq. (5) fails, t_f one day above the optimum); from anywhere else it
    finds the optimum.  Bisection from the left neighbour then misplaces the upper edge; solving
    each side of the change from the other finds it.
    """
    result = band_solve(problem, warm_start)
    a_c = problem.characteristic_acceleration
    from_inside = warm_start is not None and BAND_AC[0] < warm_start.problem.characteristic_acceleration < BAND_AC[1]
    if BAND_AC[1] <= a_c < 0.26 * MM_PER_S2 and from_inside:
        return replace(result, flight_time=result.flight_time + DAY, thrust_time=result.thrust_time_eq5 * 1.02,
                       coast_arcs=1)
    return result


crossing_solve.result_type = FakeResult

ALPHA_BAD = (0.15 * MM_PER_S2, math.radians(25.0))
"""alpha_bad_solve: at this (a_c, alpha_max) a solve not started from a smaller alpha_max ends 300 days high."""


def alpha_bad_solve(problem, warm_start):
    """fake_solve with one bad local optimum along alpha_max, escaped only from a narrower pitch bound's solution."""
    result = fake_solve(problem, warm_start)
    here = (math.isclose(problem.characteristic_acceleration, ALPHA_BAD[0])
            and math.isclose(problem.alpha_max, ALPHA_BAD[1]))
    from_narrower = warm_start is not None and warm_start.problem.alpha_max < problem.alpha_max
    if here and not from_narrower:
        return replace(result, flight_time=result.flight_time + 300 * DAY)
    return result


alpha_bad_solve.result_type = FakeResult

FLAKY_AC = 0.15 * MM_PER_S2
"""flaky_solve: here a solve not started from a weaker sail's solution is not verified."""
REFUSED_AC = 0.08 * MM_PER_S2
"""flaky_solve: here the solver refuses the case before any solve, as the budget does."""


def flaky_solve(problem, warm_start):
    """fake_solve with one case that verifies only from its weaker neighbour, and one the budget refuses."""
    a_c = problem.characteristic_acceleration
    if math.isclose(a_c, REFUSED_AC):
        raise ValueError("needs an Eq. (5) thrust time of 120 years: more than MAX_FLIGHT_TIME = 100 years")
    result = fake_solve(problem, warm_start)
    from_weaker = warm_start is not None and warm_start.problem.characteristic_acceleration < a_c
    if math.isclose(a_c, FLAKY_AC) and not from_weaker:
        miss = FakeVerification(1e9, 1.0, 1e12, False, "re-integration EXCEEDS tolerance")
        return replace(result, verification=miss, flight_time=result.flight_time * 0.9)
    return result


flaky_solve.result_type = FakeResult
