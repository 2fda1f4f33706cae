"""Tests of the problem and numerics dataclasses and the named problems."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from esail_ocp.constants import ALPHA_MAX_DEFAULT, AU, MM_PER_S2
from esail_ocp.mintime.problem import Collocation, Heuristics, Transfer
from esail_ocp.problems import EARTH_MARS, EARTH_VENUS, PROBLEMS, get_problem


def test_named_problems_match_the_paper():
    assert EARTH_MARS.target_radius == pytest.approx(1.524 * AU)  # paper: Mars at 1.524 AU
    assert EARTH_VENUS.target_radius == pytest.approx(0.723 * AU)  # paper: Venus at 0.723 AU
    for p in (EARTH_MARS, EARTH_VENUS):
        assert p.characteristic_acceleration == pytest.approx(0.1 * MM_PER_S2)  # paper: 0.1 mm/s^2
        assert p.alpha_max == pytest.approx(math.radians(30.0))  # paper: alpha_max = 30 deg
        assert p.initial_radius == AU and p.coasting and not p.phased
    assert EARTH_MARS.raising and not EARTH_VENUS.raising


def test_get_problem_by_name_and_unknown_name_lists_known():
    assert get_problem("earth-mars") is EARTH_MARS
    assert get_problem("Earth_Venus") is EARTH_VENUS
    with pytest.raises(ValueError, match="earth-mars") as err:
        get_problem("earth-pluto")
    assert "earth-pluto" in str(err.value)
    assert all(get_problem(name) is p for name, p in PROBLEMS.items())


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"target_radius": AU}, "target_radius"),
        ({"target_radius": None}, "target_radius"),
        ({"target_radius": -1.0}, "target_radius"),
        ({"initial_radius": 0.0}, "initial_radius"),
        ({"alpha_max": 0.0}, "alpha_max"),
        ({"alpha_max": math.radians(90.0)}, "alpha_max"),
        ({"alpha_max": -0.1}, "alpha_max"),
        ({"characteristic_acceleration": 0.0}, "characteristic_acceleration"),
        ({"characteristic_acceleration": -1e-4}, "characteristic_acceleration"),
        ({"characteristic_acceleration": float("nan")}, "characteristic_acceleration"),
        ({"coasting": "yes"}, "coasting"),
        ({"target_phase": float("inf")}, "target_phase"),
        ({"name": ""}, "name"),
    ],
)
def test_bad_transfer_names_the_field(changes, field):
    with pytest.raises(ValueError, match=field):
        EARTH_MARS.with_overrides(**changes)


def test_alpha_message_gives_range_in_degrees():
    with pytest.raises(ValueError, match=r"\(0, 90\) deg"):
        Transfer(target_radius=2 * AU, alpha_max=math.radians(95))


def test_with_overrides_keeps_other_fields_and_is_frozen():
    p = EARTH_MARS.with_overrides(characteristic_acceleration=0.2 * MM_PER_S2)
    assert p.target_radius == EARTH_MARS.target_radius and p.alpha_max == ALPHA_MAX_DEFAULT
    with pytest.raises(AttributeError):
        p.target_radius = 3.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"intervals": 1}, "intervals"),
        ({"intervals": 2.5}, "intervals"),
        ({"degree": 0}, "degree"),
        ({"degree": 13}, "degree"),
        ({"mesh_tolerance": 0.0}, "mesh_tolerance"),
        ({"ipopt_tol": 1.0}, "ipopt_tol"),
        ({"max_refinements": -1}, "max_refinements"),
        ({"max_iterations": 0}, "max_iterations"),
        ({"phase_intervals": 1}, "phase_intervals"),
        ({"control_form": "polar"}, "control_form"),
        ({"verify_tolerance": -1.0}, "verify_tolerance"),
        ({"refine_structure": 1}, "refine_structure"),
        ({"intervals": True}, "intervals"),
    ],
)
def test_bad_collocation_names_the_field(changes, field):
    with pytest.raises(ValueError, match=field):
        Collocation().with_overrides(**changes)


@settings(max_examples=50, deadline=None)
@given(
    r0=st.floats(0.2, 5.0), rf=st.floats(0.2, 5.0), ac=st.floats(1e-3, 10.0), alpha=st.floats(0.1, 89.9)
)
def test_any_valid_transfer_constructs(r0, rf, ac, alpha):
    if abs(r0 - rf) < 1e-6:
        rf = r0 + 0.1
    p = Transfer(initial_radius=r0 * AU, target_radius=rf * AU, characteristic_acceleration=ac * MM_PER_S2,
                 alpha_max=math.radians(alpha))
    assert p.raising == (rf > r0)
    assert Transfer(**p.to_dict()) == p


def test_an_unavailable_linear_solver_is_refused_before_any_solve():
    from esail_ocp.collocation.nlp import linear_solver_available
    from esail_ocp.mintime.solver import solve_min_time
    from esail_ocp.problems import get_problem

    assert linear_solver_available("mumps")
    missing = next((n for n in ("ma27", "ma57", "pardiso") if not linear_solver_available(n)), None)
    if missing is None:
        pytest.skip("every probed linear solver is installed here")
    with pytest.raises(ValueError, match=f"linear_solver '{missing}' is not available.*'mumps'"):
        solve_min_time(get_problem("earth-mars"), Collocation(linear_solver=missing))


@pytest.mark.parametrize("value", [0.0, -1.0, float("inf"), float("nan")])
def test_continuation_dual_limit_must_be_positive_and_finite(value):
    with pytest.raises(ValueError, match="continuation_dual_limit"):
        Heuristics(continuation_dual_limit=value)


@pytest.mark.parametrize("name", ["continuation_warm_barrier", "continuation_after_fallback"])
def test_continuation_switches_must_be_bools(name):
    with pytest.raises(ValueError, match=f"{name} must be True or False"):
        Heuristics(**{name: 1})
