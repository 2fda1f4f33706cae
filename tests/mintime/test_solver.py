"""Minimum-time rendezvous: the paper's Earth-Mars and Earth-Venus numbers, robustness, results."""

import math

import numpy as np
import pytest

from esail_ocp.constants import AU, DAY, MM_PER_S2
from esail_ocp.mintime.problem import Collocation
from esail_ocp.mintime.result import MinTimeResult
from esail_ocp.mintime.solver import InitialGuess, analytic_guess, linear_guess, solve_min_time
from esail_ocp.problems import EARTH_MARS, EARTH_MARS_PHASED, EARTH_VENUS

PAPER_EARTH_MARS_DAYS = 1782.0  # Quarta & Mengali, minimum-time Earth-Mars, a_c = 0.1 mm/s^2
PAPER_EARTH_MARS_THRUST_DAYS = 1617.0  # Quarta & Mengali, thrusting time of the same transfer
EQ5_EARTH_MARS_DAYS = 1616.81  # Eq. (5) with h = sqrt(mu r), r = 1.524 AU, 30 deg
EQ5_EARTH_VENUS_DAYS = 1032.16  # Eq. (5) with h = sqrt(mu r), r = 0.723 AU, 30 deg


def _bang_coast_at(result: MinTimeResult, pitch: float) -> None:
    thrust = [a for a in result.arcs if a.kind == "thrust"]
    assert thrust and result.coast_arcs >= 1
    for arc in thrust:
        assert arc.pitch_min == pytest.approx(pitch, abs=1e-6)
        assert arc.pitch_max == pytest.approx(pitch, abs=1e-6)
        assert arc.throttle_min == pytest.approx(1.0, abs=1e-6)
    assert [a.kind for a in result.arcs][0] == "thrust"


def test_earth_mars_matches_the_paper(earth_mars):
    r = earth_mars
    assert r.success and r.verification.ok, r.summary()
    assert abs(r.flight_time / DAY - PAPER_EARTH_MARS_DAYS) < 1.0
    assert r.thrust_time_eq5 / DAY == pytest.approx(EQ5_EARTH_MARS_DAYS, abs=0.01)
    assert abs(r.thrust_time / r.thrust_time_eq5 - 1.0) < 1e-3
    assert abs(r.thrust_time / DAY - PAPER_EARTH_MARS_THRUST_DAYS) < 1.0
    _bang_coast_at(r, EARTH_MARS.alpha_max)
    assert r.max_mesh_error <= r.options.mesh_tolerance


def test_earth_venus_bang_coast_at_minus_alpha_max(earth_venus):
    r = earth_venus
    assert r.success and r.verification.ok, r.summary()
    assert r.thrust_time_eq5 / DAY == pytest.approx(EQ5_EARTH_VENUS_DAYS, abs=0.01)
    assert abs(r.thrust_time / r.thrust_time_eq5 - 1.0) < 1e-3
    _bang_coast_at(r, -EARTH_VENUS.alpha_max)
    assert r.flight_time > r.thrust_time


def test_earth_mars_is_converged_in_the_mesh(earth_mars):
    finer = solve_min_time(EARTH_MARS, Collocation(phase_intervals=120, degree=5))
    assert finer.success and finer.verification.ok
    assert abs(finer.flight_time - earth_mars.flight_time) / DAY < 0.01


@pytest.mark.slow
def test_earth_mars_is_converged_on_a_much_finer_mesh(earth_mars):
    finest = solve_min_time(EARTH_MARS, Collocation(intervals=80, degree=6, phase_intervals=200, mesh_tolerance=1e-9))
    assert finest.success and finest.verification.ok
    assert abs(finest.flight_time - earth_mars.flight_time) / DAY < 0.01


def _guesses():
    t5 = 1616.81 * DAY
    return {
        "spiral, t_f = 0.9 T5": lambda: analytic_guess(EARTH_MARS, 0.9 * t5),
        "spiral, t_f = 1.3 T5": lambda: analytic_guess(EARTH_MARS, 1.3 * t5),
        "linear, t_f = 1.1 T5": lambda: linear_guess(EARTH_MARS, 1.1 * t5),
        "linear, t_f = 1.5 T5, 3 rev": lambda: linear_guess(EARTH_MARS, 1.5 * t5, 3.0),
        "coarse 8-sample linear, 2000 d": lambda: linear_guess(EARTH_MARS, 2000 * DAY, samples=8),
    }


@pytest.mark.parametrize("name", list(_guesses()))
def test_same_optimum_from_different_initial_guesses(earth_mars, name):
    # earth_mars itself is the default analytic-spiral guess (t_f = T5): with these five, six guesses
    r = solve_min_time(EARTH_MARS, initial_guess=_guesses()[name]())
    assert r.success and r.verification.ok
    assert abs(r.flight_time - earth_mars.flight_time) / DAY < 0.01
    assert len(r.arcs) == len(earth_mars.arcs)


def test_warm_start_from_a_result_reaches_the_same_optimum(earth_mars):
    r = solve_min_time(EARTH_MARS, initial_guess=earth_mars)
    assert r.success and r.verification.ok
    assert abs(r.flight_time - earth_mars.flight_time) / DAY < 1e-6
    assert r.iterations < 20 and "structure of the initial guess kept" in r.message


def test_warm_start_with_a_wrong_structure_falls_back_to_the_full_solve(earth_mars):
    # measured: the 5-arc optimum of a_c = 0.1 has 3 arcs at a_c = 0.11 (1526.77 d); its structure does not
    # re-solve there in Heuristics.continuation_max_iter iterations, and the full solve finds the cold optimum
    problem = EARTH_MARS.with_overrides(characteristic_acceleration=0.11 * MM_PER_S2)
    warm = solve_min_time(problem, initial_guess=earth_mars)
    cold = solve_min_time(problem)
    assert warm.success and cold.success and warm.verification.ok
    assert len(earth_mars.arcs) == 5 and len(warm.arcs) == len(cold.arcs) == 3
    assert abs(warm.flight_time - cold.flight_time) / DAY < 1e-6
    assert "full solve" in warm.message


def test_a_continuation_attempt_past_its_dual_limit_falls_back_to_the_full_solve(earth_mars):
    # continuation_dual_limit so low that the attempt stops at its first iterate: the full solve runs from the
    # same guess and finds the cold optimum (5 arcs, as at a_c = 0.1)
    problem = EARTH_MARS.with_overrides(characteristic_acceleration=0.105 * MM_PER_S2)
    stopped = solve_min_time(problem, Collocation(heuristics={"continuation_dual_limit": 1e-12}),
                             initial_guess=earth_mars)
    cold = solve_min_time(problem)
    assert stopped.success and stopped.verification.ok
    assert stopped.stages[0].name == "warm phases 0" and stopped.stages[0].status == "Dual_Infeasibility_Limit_Exceeded"
    assert stopped.stages[0].iterations <= 1 and "full solve" in stopped.message
    assert len(stopped.arcs) == len(cold.arcs) == 5
    assert abs(stopped.flight_time - cold.flight_time) / DAY < 1e-6


def test_after_a_failed_attempt_the_next_case_may_go_straight_to_the_full_solve(earth_mars):
    # a_c = 0.11 from the 5-arc optimum of 0.1 falls back (the test above); a_c = 0.12 from that result tries
    # its structure by default, and does not with Heuristics.continuation_after_fallback off
    fell = solve_min_time(EARTH_MARS.with_overrides(characteristic_acceleration=0.11 * MM_PER_S2),
                          initial_guess=earth_mars)
    assert fell.continuation == "fell_back" and earth_mars.continuation is None
    problem = EARTH_MARS.with_overrides(characteristic_acceleration=0.12 * MM_PER_S2)
    tried = solve_min_time(problem, initial_guess=fell)
    untried = solve_min_time(problem, Collocation(heuristics={"continuation_after_fallback": False}),
                             initial_guess=fell)
    assert untried.success and untried.verification.ok and "its arc structure was not tried" in untried.message
    assert untried.stages[0].name == "mesh 0" and untried.continuation == "skipped"
    assert tried.stages[0].name == "warm phases 0" and tried.success and tried.verification.ok
    assert tried.continuation in ("kept", "fell_back") and MinTimeResult.from_dict(fell.to_dict()).continuation == \
        "fell_back"
    assert abs(tried.flight_time - untried.flight_time) / DAY < 1e-5


def test_the_warm_barrier_re_solves_a_persisting_structure_to_the_cold_optimum(earth_mars):
    # a_c = 0.105 keeps the 5 arcs; with Ipopt's ordinary barrier (the default) the continuation attempt stops
    # at 1593.07 d with a duration on its trust-region bound and the full solve runs; with the warm barrier
    # it re-centres once and lands on the cold optimum, 1588.98 d
    problem = EARTH_MARS.with_overrides(characteristic_acceleration=0.105 * MM_PER_S2)
    options = Collocation(heuristics={"continuation_warm_barrier": True})
    warm = solve_min_time(problem, options, initial_guess=earth_mars)
    default = solve_min_time(problem, initial_guess=earth_mars)
    cold = solve_min_time(problem)
    assert warm.success and warm.verification.ok and "arc structure of the initial guess kept" in warm.message
    assert "full solve" in default.message
    assert len(warm.arcs) == len(cold.arcs) == len(default.arcs) == 5
    assert abs(warm.flight_time - cold.flight_time) / DAY < 1e-5
    assert abs(default.flight_time - cold.flight_time) / DAY < 1e-6


def test_costates_satisfy_the_necessary_conditions(earth_mars):
    r = earth_mars
    # free final time, J = t_f, autonomous dynamics: H = lambda . f = -1 all along
    assert np.max(np.abs(r.hamiltonian + 1.0)) < 1e-3
    # coasting where the switching function is negative, thrusting where it is positive
    s = r.switching_function_canonical / np.max(np.abs(r.switching_function_canonical))
    clear = np.abs(s) > 1e-3
    assert np.all((s[clear] > 0) == (r.throttle[clear] > 0.5))


def test_phased_rendezvous_meets_the_body():
    r = solve_min_time(EARTH_MARS_PHASED)
    assert r.success and r.verification.ok, r.summary()
    assert r.verification.miss_phase is not None and r.verification.miss_phase < 1e-6
    n_mars = math.sqrt(1.32712440018e20 / EARTH_MARS_PHASED.target_radius**3)
    body = EARTH_MARS_PHASED.target_phase + n_mars * r.flight_time
    assert abs(np.angle(np.exp(1j * (r.states[-1, 1] - body)))) < 1e-6
    assert r.flight_time >= solve_min_time(EARTH_MARS, Collocation(max_refinements=0)).flight_time - DAY


def test_no_coasting_means_one_thrust_arc():
    # without coasting the pitch must switch instead; only the structure is checked here
    r = solve_min_time(EARTH_VENUS.with_overrides(coasting=False), Collocation(intervals=20, max_refinements=0))
    assert r.success
    assert r.coast_arcs == 0 and np.all(r.throttle > 1 - 1e-6)
    assert r.thrust_time == pytest.approx(r.flight_time)


def test_ipopt_failure_is_a_result_not_an_exception():
    r = solve_min_time(EARTH_MARS, Collocation(max_iterations=3))
    assert not r.success
    assert "Maximum_Iterations_Exceeded" in r.status and "Ipopt" in r.message
    assert "FAILED" in r.summary()


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"problem": "earth-mars"}, "problem"),
        ({"problem": EARTH_MARS, "options": {"intervals": 10}}, "options"),
        ({"problem": EARTH_MARS, "initial_guess": InitialGuess(np.array([0.0, 1.0]), np.zeros((2, 3)),
                                                               np.zeros((2, 2)))}, "initial_guess"),
        ({"problem": EARTH_MARS, "initial_guess": object()}, "initial_guess"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        solve_min_time(**kwargs)


def test_save_load_round_trip_is_exact(earth_mars, tmp_path):
    path = earth_mars.save(tmp_path / "em.json")
    back = MinTimeResult.load(path)
    for key in ("t", "states", "controls", "pitch_angle", "throttle", "costates_canonical",
                "switching_function_canonical"):
        assert np.array_equal(getattr(back, key), getattr(earth_mars, key), equal_nan=True)
    assert back.arcs == earth_mars.arcs and back.problem == earth_mars.problem
    assert back.verification == earth_mars.verification and back.stages == earth_mars.stages
    assert back.flight_time == earth_mars.flight_time and back.summary() == earth_mars.summary()


def test_record_and_summary(earth_mars):
    rec = earth_mars.to_record()
    scalar = (int, float, str, bool, np.floating, np.integer, np.bool_)
    # the record schema of esail_ocp.mintime.record: scalars, None for what does not apply, switch times as a list
    assert all(v is None or isinstance(v, scalar) or (isinstance(v, list) and all(isinstance(x, float) for x in v))
               for v in rec.values())
    assert rec["switch_times_days"] == pytest.approx([t / DAY for t in earth_mars.switch_times])
    assert rec["t_f_days"] == pytest.approx(earth_mars.flight_time / DAY)
    assert rec["target_radius_au"] == pytest.approx(1.524)
    assert rec["a_c_mm_s2"] == pytest.approx(0.1)
    text = earth_mars.summary()
    assert "flight time" in text and "Eq. 5" in text and "verification" in text
    assert earth_mars.problem.target_radius == pytest.approx(1.524 * AU)
    assert earth_mars.problem.characteristic_acceleration == pytest.approx(0.1 * MM_PER_S2)


@pytest.mark.parametrize(
    "problem",
    [
        EARTH_MARS.with_overrides(characteristic_acceleration=0.3 * MM_PER_S2, name="mars-0.3"),
        EARTH_VENUS.with_overrides(alpha_max=math.radians(45.0), name="venus-45deg"),
        EARTH_MARS.with_overrides(target_radius=1.2 * AU, alpha_max=math.radians(20.0), name="1.2au-20deg"),
    ],
    ids=lambda p: p.name,
)
def test_eq5_is_a_lower_bound_on_the_thrust_time(problem):
    # dh/dt = a_c r_earth u_theta with |u_theta| <= sin(alpha_max) (Eq. 4): no transfer thrusts for less than Eq. 5
    r = solve_min_time(problem)
    assert r.success and r.verification.ok, r.summary()
    assert r.thrust_time >= r.thrust_time_eq5 * (1 - 1e-6)
    assert r.flight_time >= r.thrust_time
    assert np.all(np.abs(r.pitch_angle[np.isfinite(r.pitch_angle)]) <= problem.alpha_max + 1e-7)


def test_more_acceleration_never_takes_longer(earth_mars):
    # a larger a_c can always emulate a smaller one by throttling, so t_f(a_c) is non-increasing
    faster = solve_min_time(EARTH_MARS.with_overrides(characteristic_acceleration=0.11 * MM_PER_S2))
    assert faster.success and faster.flight_time < earth_mars.flight_time


def test_target_beyond_the_analytic_critical_time_uses_a_linear_guess():
    # a_c = 1 mm/s^2, alpha = 30 deg: Eq. (6) has no real root at 2.5 AU (t > t*, Eq. 13)
    problem = EARTH_MARS.with_overrides(characteristic_acceleration=1.0 * MM_PER_S2, target_radius=2.5 * AU)
    with pytest.raises(ValueError):
        analytic_guess(problem)
    r = solve_min_time(problem)
    assert "linear initial guess" in r.message
    assert r.success and r.verification.ok, r.summary()


_GRID = [  # (a_c [mm/s^2], target [AU], alpha_max [deg]); measured all converged and verified
    (0.05, 0.5, 10), (0.05, 5.2, 60), (0.1, 2.5, 10), (0.1, 5.2, 60), (0.3, 0.723, 60), (0.3, 5.2, 10),
    (1.0, 0.5, 60), (1.0, 2.5, 30),
]


@pytest.mark.slow
@pytest.mark.parametrize(("ac", "target", "alpha"), _GRID)
def test_converged_and_verified_across_the_parameter_space(ac, target, alpha):
    problem = EARTH_MARS.with_overrides(characteristic_acceleration=ac * MM_PER_S2, target_radius=target * AU,
                                        alpha_max=math.radians(alpha), name="grid")
    r = solve_min_time(problem)
    assert r.success and r.verification.ok, r.summary()
    assert r.max_mesh_error <= r.options.mesh_tolerance
    # Eq. (5): dh/dt = a_c r_E throttle sin(alpha), so the throttle's integral is at least T5 (the full-throttle
    # thrust time on a bang-coast optimum; on a singular arc the throttle is interior)
    assert r.throttle_time >= r.thrust_time_eq5 * (1 - 1e-6)
    assert r.singular_arcs or r.thrust_time >= r.thrust_time_eq5 * (1 - 1e-6)
    assert np.max(np.abs(r.hamiltonian + 1.0)) < 1e-2


@pytest.mark.slow
def test_a_chattering_throttle_that_no_singular_arc_explains_is_reported_not_hidden():
    # a_c = 1 mm/s^2, alpha_max = 10 deg to 1.524 AU: 257 arcs on the single-phase mesh, re-solved as one
    # singular arc (tests/mintime/test_singular.py).  With the singular layout switched off
    # (chatter_min_arcs beyond the arcs' count) the bang-coast re-solve cannot represent it: the solver says so
    # and the re-integration must not pass
    problem = EARTH_MARS.with_overrides(characteristic_acceleration=1.0 * MM_PER_S2, alpha_max=math.radians(10.0))
    r = solve_min_time(problem, Collocation(heuristics={"chatter_min_arcs": 100000, "singular_throttle_margin": 0.99}))
    assert "chatters or is singular" in r.message
    assert not r.verification.ok and "verification FAILED" in r.message


def test_a_coast_arc_the_first_mesh_missed_is_inserted():
    # measured: at a_c = 0.095 mm/s^2 the detected 5-arc structure converges to 1859.0474 d with the switching
    # function slightly negative (-1e-3 of its maximum) inside the last thrust arc; inserting the coast arc it asks
    # for gives 1859.0450 d, the optimum that continuation from a_c = 0.098 also reaches
    r = solve_min_time(EARTH_MARS.with_overrides(characteristic_acceleration=0.095 * MM_PER_S2))
    assert r.success and r.verification.ok
    assert "inserted the arc" in r.message
    s = r.switching_function_canonical / np.max(np.abs(r.switching_function_canonical))
    for arc in r.arcs:
        inside = (r.t > arc.start) & (r.t < arc.end)
        assert np.all(s[inside] > -2e-4) if arc.kind == "thrust" else np.all(s[inside] < 2e-4)
