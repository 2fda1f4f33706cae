"""The pieces of the pipeline: thresholds as data, control sets as classes, the minimum principle, arc logic,
and the result's trajectory at any time."""

import dataclasses
import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from esail_ocp.collocation.transcription import Mesh
from esail_ocp.constants import AU, DAY, SUN_AU
from esail_ocp.dynamics.model import esail_ode
from esail_ocp.mintime.controls import THRUST_LAWS, ControlSet, Role, control_set, free_forms
from esail_ocp.mintime.guess import analytic_guess
from esail_ocp.mintime.pmp import hamiltonian, sign_violations, switching_function
from esail_ocp.mintime.problem import Collocation, Heuristics
from esail_ocp.mintime.result import MinTimeResult
from esail_ocp.mintime.structure import Arc, arc_to_drop, drop_arc, merge_neighbours
from esail_ocp.problems import EARTH_MARS

ALPHA = math.radians(30.0)
REPO = Path(__file__).resolve().parents[2]


# ------------------------------------------------------------------ Heuristics
def test_heuristics_defaults_are_the_measured_values():
    h = Collocation().heuristics
    assert h == Heuristics()
    # the thresholds the pipeline was tuned with (solver.py before issue 7)
    assert (h.short_arc_fraction, h.min_gain, h.duration_bound_factor) == (0.02, 1e-8, 20.0)
    assert (h.arc_freedom_relative, h.arc_freedom_total) == (0.25, 0.02)
    assert (h.warm_max_iter, h.continuation_max_iter, h.continuation_recentres) == (400, 30, 2)
    assert (h.max_insertions, h.max_collapses, h.intervals_per_revolution, h.max_arcs) == (2, 4, 6, 100)
    assert (h.switching_clear, h.throttle_on, h.insertion_threshold, h.bound_tolerance) == (1e-3, 0.5, 2e-4, 1e-6)


@pytest.mark.parametrize(("field", "value"), [
    ("short_arc_fraction", 0.0), ("short_arc_fraction", 1.5), ("min_gain", -1e-9), ("duration_bound_factor", 1.0),
    ("throttle_on", 1.0), ("switching_clear", float("nan")), ("max_arcs", 0), ("warm_max_iter", 2.5),
    ("max_collapses", True), ("insertion_threshold", "x"),
])
def test_bad_heuristic_names_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        Heuristics(**{field: value})


def test_collocation_takes_heuristics_as_a_dictionary_and_round_trips():
    c = Collocation(heuristics={"max_arcs": 50})
    assert c.heuristics.max_arcs == 50 and c.heuristics.throttle_on == 0.5
    assert Collocation(**dataclasses.asdict(c)) == c
    with pytest.raises(ValueError, match="heuristics"):
        Collocation(heuristics=3)
    with pytest.raises(ValueError, match="max_arcs"):
        Collocation(heuristics={"max_arcs": -1})


# ------------------------------------------------------------------ control sets
def test_control_set_registry_is_the_one_vocabulary():
    sets = {cls.name: cls for law in THRUST_LAWS.values() for cls in law.control_sets()}
    assert set(sets) == {"sector", "pitch", "thrust", "coast", "singular", "huo-hull", "huo-cone", "huo-pitch",
                         "huo-thrust", "huo-singular"}
    assert {r.value for r in Role} <= set(free_forms()) | {"thrust", "coast", "singular"}
    assert "singular" not in free_forms() and "huo-singular" not in free_forms()  # an arc's set, not a first mesh's
    for name, cls in sets.items():
        assert issubclass(cls, ControlSet) and cls.name == name and control_set(name).name == name
    for law in THRUST_LAWS.values():
        assert set(law.sets) == set(Role)  # every role flown by every law
    with pytest.raises(ValueError, match="control set"):
        control_set("free")


@pytest.mark.parametrize("name", ["sector", "pitch", "thrust", "coast"])  # huo2018's: tests/mintime/test_huo2018.py
def test_control_sets_map_guesses_and_controls_consistently(name):
    cs = control_set(name)
    u = np.array([[math.cos(0.3), math.sin(0.3)], [0.5 * math.cos(-0.2), 0.5 * math.sin(-0.2)]])
    v = cs.decision_controls(u)
    assert v.shape == (2, cs.n_controls)
    back = cs.model_controls(v)
    expected = {"sector": u, "pitch": u, "thrust": u / np.hypot(u[:, 0], u[:, 1])[:, None], "coast": 0 * u}[name]
    assert np.allclose(back, expected)
    # the CasADi and numpy forms agree, and the vectorised rhs is the model's
    col = np.asarray(cs.model_controls(ca.DM(v[0]) if cs.n_controls else ca.DM.zeros(0))).ravel()
    assert np.allclose(col, back[0])
    x = np.array([[1.0, 0.0, 0.0, 1.0], [1.2, 0.1, 0.01, 1.1]])
    f = cs.rhs(0.01)(x, v)
    direct = np.array([np.asarray(esail_ode()(x[k], back[k], 0.01)).ravel() for k in range(2)])
    assert np.allclose(f, direct)


def test_control_set_phase_bounds():
    mesh = Mesh.uniform(3, 2)
    thrust = control_set("thrust").phase(EARTH_MARS, mesh, (0.1, 0.2))
    assert thrust.control_lower == (-EARTH_MARS.alpha_max,) and thrust.control_upper == (EARTH_MARS.alpha_max,)
    assert control_set("coast").phase(EARTH_MARS, mesh, (0.1, 0.2)).n_controls == 0
    guess = control_set("sector").phase_guess(analytic_guess(EARTH_MARS), 0.0, 100 * DAY, mesh)
    assert guess.states.shape == (mesh.n_nodes, 4) and guess.duration == pytest.approx(100 * DAY / SUN_AU.time)


# ------------------------------------------------------------------ minimum principle
def test_switching_function_cases():
    x = np.array([[1.0, 0.0, 0.0, 1.0]] * 3)
    lam = np.array([[0, 0, -1.0, 0.0], [0, 0, -1.0, -10.0], [0, 0, 1.0, 0.0]])
    s, alpha = switching_function(x, lam, 0.01, ALPHA)
    assert alpha[0] == 0.0 and alpha[1] == pytest.approx(ALPHA)
    assert s[0] > 0 and s[1] > 0 and s[2] < 0


def test_sign_violations_ignore_nodes_at_a_switch():
    s = np.array([1.0, 0.5, 1e-4, -1e-4, -1.0])
    throttle = np.array([1.0, 1.0, 0.0, 1.0, 0.0])  # the two wrong signs sit within 1e-3 max|S|
    assert sign_violations(s, throttle) == 0
    assert sign_violations(s, np.array([1.0, 0.0, 0.0, 1.0, 1.0])) == 2
    assert sign_violations(s, throttle, Heuristics(switching_clear=0.0)) == 2


def test_hamiltonian_of_a_coast_is_lambda_dot_f():
    x = np.array([[1.0, 0.0, 0.0, 1.0]])
    lam = np.array([[0.0, 2.0, 0.0, 0.0]])  # only theta_dot = h / r^2 = 1 contributes
    assert hamiltonian(x, lam, np.zeros((1, 2)), 0.01, esail_ode())[0] == pytest.approx(2.0)


def test_reference_costates_satisfy_the_minimum_principle(earth_mars):
    assert np.max(np.abs(earth_mars.hamiltonian + 1.0)) < 1e-3
    assert sign_violations(earth_mars.switching_function_canonical, earth_mars.throttle) == 0


# ------------------------------------------------------------------ arc logic
def test_merge_neighbours_joins_arcs_of_one_kind():
    arcs = [Arc("thrust", 0.0, 1.0, 0.1, 0.1, 0.1, 1.0), Arc("thrust", 1.0, 3.0, 0.4, 0.4, 0.4, 1.0),
            Arc("coast", 3.0, 4.0), Arc("coast", 4.0, 5.0)]
    out = merge_neighbours(arcs)
    assert [(a.kind, a.start, a.end) for a in out] == [("thrust", 0.0, 3.0), ("coast", 3.0, 5.0)]
    assert out[0].pitch_angle == pytest.approx(0.3) and (out[0].pitch_min, out[0].pitch_max) == (0.1, 0.4)


def test_drop_arc_gives_its_time_to_the_neighbours():
    arcs = [Arc("thrust", 0.0, 10.0), Arc("coast", 10.0, 10.1), Arc("thrust", 10.1, 20.0)]
    assert [(a.kind, a.start, a.end) for a in drop_arc(arcs, 1)] == [("thrust", 0.0, 20.0)]
    assert [(a.start, a.end) for a in drop_arc(arcs, 0)] == [(0.0, 10.1), (10.1, 20.0)]
    assert arc_to_drop(arcs, Heuristics()) == 1
    assert arc_to_drop(arcs, Heuristics(short_arc_fraction=0.001)) is None


# ------------------------------------------------------------------ the result at any time
def test_simulate_at_the_final_time_is_the_verified_end_state(earth_mars):
    r = earth_mars
    end = r.simulate(r.flight_time)[0]
    # the verification measured the miss of exactly this state
    assert abs(end[0] - r.problem.target_radius) == pytest.approx(r.verification.miss_radius, rel=1e-9, abs=1e-9)
    assert abs(end[2]) == pytest.approx(r.verification.miss_radial_velocity, rel=1e-9, abs=1e-15)
    start = r.simulate(0.0)[0]
    assert start[0] == pytest.approx(r.problem.initial_radius) and start[2] == 0.0


def test_simulate_follows_the_collocation_states(earth_venus):
    r = earth_venus
    times = np.linspace(0.0, r.flight_time, 7)[1:-1]
    states = r.simulate(times)
    at_nodes = np.column_stack([np.interp(times, r.t, r.states[:, j]) for j in range(4)])
    assert np.allclose(states[:, 0], at_nodes[:, 0], rtol=1e-4)  # node interpolation is the coarse side
    with pytest.raises(ValueError, match="t_f"):
        r.simulate(2 * r.flight_time)


def test_simulate_a_varying_pitch_arc_matches_its_verification():
    # a_c = 0.2 mm/s^2: the first thrust arc sweeps its pitch (test_verify.py), integrated under the polynomials
    from esail_ocp.mintime import solve_min_time

    r = solve_min_time(EARTH_MARS.with_overrides(characteristic_acceleration=0.2e-3))
    end = r.simulate([0.5 * r.arcs[0].end, r.flight_time])
    assert abs(end[1, 0] - r.problem.target_radius) == pytest.approx(r.verification.miss_radius, rel=1e-9, abs=1e-9)
    assert np.isclose(end[0, 0], np.interp(0.5 * r.arcs[0].end, r.t, r.states[:, 0]), rtol=1e-6)


def test_control_at_gives_the_bang_coast_control(earth_mars, earth_venus):
    for r, sign in ((earth_mars, 1.0), (earth_venus, -1.0)):
        for arc in r.arcs:
            mid = np.linspace(arc.start, arc.end, 5)[1:-1]
            c = r.control_at(mid)
            if arc.kind == "thrust":
                assert np.allclose(c[:, 0], sign * r.problem.alpha_max, atol=1e-7) and np.allclose(c[:, 1], 1.0)
            else:
                assert np.all(np.isnan(c[:, 0])) and np.allclose(c[:, 1], 0.0)


def test_result_with_control_polynomials_round_trips(earth_mars, tmp_path):
    back = MinTimeResult.load(earth_mars.save(tmp_path / "em.json"))
    times = np.array([0.0, 100 * DAY, earth_mars.flight_time])
    assert np.array_equal(back.control_at(times), earth_mars.control_at(times), equal_nan=True)


@pytest.mark.parametrize("name", ["earth-mars", "earth-venus"])
def test_results_of_the_first_release_still_load(name):
    # results/solve/*.json as the first release wrote them (old key names, no control polynomials)
    r = MinTimeResult.load(REPO / "tests" / "data" / f"{name}-round1.json")
    assert r.costates_canonical.shape == (r.t.size, 4) and r.switching_function_canonical.shape == r.t.shape
    assert r.verification.ok and r.problem.target_radius > 0.5 * AU
    with pytest.raises(ValueError, match="control polynomials"):
        r.control_at(0.0)  # written before the polynomials were saved
    # but a bang-coast result needs none to be re-integrated: constant pieces, as the verification flew them
    end = r.simulate(r.flight_time)[0]
    assert abs(end[0] - r.problem.target_radius) < r.options.verify_tolerance


# ------------------------------------------------------------------ the pipeline reads its data
def test_a_new_control_set_is_one_class(monkeypatch):
    # a sector whose throttle is written as a fraction of the full sector: one subclass, one entry in its law
    from esail_ocp.mintime import solve_min_time
    from esail_ocp.mintime.controls.ideal import Ideal, Sector

    class ScaledSector(Sector):
        """The sector with u stored as 2 u (a different NLP scaling of the same control set)."""

        name = "scaled-sector"

        def model_controls(self, v):
            return 0.5 * v

        def decision_controls(self, u):
            return 2.0 * u

        def phase(self, problem, mesh, bounds):
            ph = super().phase(problem, mesh, bounds)
            x, v, a_c = ca.SX.sym("x", 4), ca.SX.sym("v", 2), ca.SX.sym("a_c")
            tan_a = math.tan(problem.alpha_max)
            path = ca.Function("sector", [x, v, a_c], [ca.vertcat(0.25 * (v[0] ** 2 + v[1] ** 2),
                                                                  v[1] - tan_a * v[0], -v[1] - tan_a * v[0])])
            return dataclasses.replace(ph, control_lower=(0.0, -2 * math.sin(problem.alpha_max)),
                                       control_upper=(2.0, 2 * math.sin(problem.alpha_max)), path=path)

    monkeypatch.setattr(Ideal, "forms", (*Ideal.forms, ScaledSector))
    quick = dict(refine_structure=False, max_refinements=0, intervals=30)
    new = solve_min_time(EARTH_MARS, Collocation(control_form="scaled-sector", **quick))
    ref = solve_min_time(EARTH_MARS, Collocation(**quick))
    assert new.success and abs(new.flight_time - ref.flight_time) / DAY < 1e-3
    with pytest.raises(ValueError, match="control_form"):
        Collocation(control_form="thrust")  # a fixed-throttle set cannot fly the single phase


def test_heuristics_reach_the_pipeline():
    from esail_ocp.mintime import solve_min_time

    r = solve_min_time(EARTH_MARS, Collocation(max_refinements=0, heuristics={"max_arcs": 2}))
    assert "arcs detected: the throttle chatters" in r.message and [s.name for s in r.stages] == ["mesh 0"]


def test_solve_log_and_policies():
    from esail_ocp.mintime.result import StageKind
    from esail_ocp.mintime.stages import AttemptPolicy, SolveLog, StructureState

    log = SolveLog("x")
    branch = log.branch()
    branch.note("tentative")
    assert branch.stages is log.stages and log.message("converged") == "converged"
    assert branch.message() == "tentative"
    h = Heuristics(continuation_max_iter=7)
    assert AttemptPolicy.continuation(h, own=False) == AttemptPolicy(StageKind.CONTINUATION, False, 0, 7, 2, 1e4)
    assert AttemptPolicy.refinement(h).dual_limit is None  # only a tentative solve is abandoned
    assert AttemptPolicy.continuation(h, own=True).first_warm is True
    warm = Heuristics(continuation_max_iter=7, continuation_warm_barrier=True)
    assert AttemptPolicy.continuation(warm, own=False).first_warm is True
    assert AttemptPolicy.refinement(h).max_retries == h.structure_retries
    state = StructureState((), None, None, refinements=1, collapses=1, retries=2)
    assert state.stage_name(StageKind.PHASES) == "phases 2 (retry 2)"


@pytest.mark.parametrize("name", ["earth-mars", "earth-venus"])
def test_committed_results_load_with_their_control(name):
    r = MinTimeResult.load(REPO / "results" / "solve" / f"{name}.json")
    assert r.verification.ok and r.control_interpolant is not None
    throttle = r.control_at(np.linspace(0.0, r.flight_time, 7))[:, 1]
    assert np.all((throttle > -1e-9) & (throttle < 1 + 1e-9))


def test_a_failed_result_takes_keywords_and_round_trips(tmp_path):
    r = MinTimeResult.failed(problem=EARTH_MARS, options=Collocation(), status="Infeasible_Problem_Detected",
                             message="no iterate", thrust_time_eq5=1.0, wall_time=0.5)
    back = MinTimeResult.load(r.save(tmp_path / "failed.json"))
    assert back.summary() == r.summary() and "FAILED" in r.summary() and back.continuation is None
    assert math.isnan(back.flight_time) and math.isnan(back.thrust_time) and math.isnan(back.revolutions)
    assert back.iterations == 0 and back.switch_times == () and back.pitch_angle.shape == (0,)
    assert "flight_time" not in r.to_dict()  # a property, not stored twice


def test_files_written_before_the_continuation_field_read_it_off_their_stages():
    why = REPO / "results" / "studies" / "eq5-bands" / "why"
    fell = MinTimeResult.load(why / "earth-mars_0.094510_inside.json")
    kept = MinTimeResult.load(why / "earth-mars_0.093590_outside.json")
    assert [s.name for s in fell.stages][:1] == ["warm phases 0"] and "mesh 0" in [s.name for s in fell.stages]
    assert fell.continuation == "fell_back" and kept.continuation == "kept"
    assert MinTimeResult.load(REPO / "results" / "solve" / "earth-mars.json").continuation is None
