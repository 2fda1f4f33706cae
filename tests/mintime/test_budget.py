"""check_budget: physically meaningless or oversized problems rejected in closed form, before any NLP."""

import math
import time
import tracemalloc

import pytest

from esail_ocp.constants import AU, MM_PER_S2
from esail_ocp.mintime import budget
from esail_ocp.mintime.budget import check_budget, estimate_budget
from esail_ocp.mintime.problem import Collocation, Transfer


def transfer(**changes):
    """A Transfer, Earth-Mars of the paper by default: bad field values are rejected by its own checks, the
    budget's limits by check_budget."""
    base = dict(initial_radius=AU, target_radius=1.524 * AU, characteristic_acceleration=0.1 * MM_PER_S2,
                alpha_max=math.radians(30.0), target_phase=None)
    return Transfer(**{**base, **changes})


def test_earth_mars_estimate_is_the_papers_spiral():
    est = estimate_budget(transfer())
    assert est.revolutions == pytest.approx(3.25, abs=0.05)  # the optimum makes 3.4 revolutions
    assert est.flight_time / 86400 == pytest.approx(1617, rel=0.01)  # Quarta & Mengali, Eq. (5): 1617 days
    assert est.variables < 2000
    check_budget(transfer())


@pytest.mark.parametrize(
    "changes, words",
    [
        ({"target_radius": 1e6 * AU}, ["target_radius", "MAX_RADIUS"]),
        ({"target_radius": 1e-9 * AU}, ["target_radius", "inside the Sun"]),
        ({"target_radius": 1.524}, ["target_radius", "inside the Sun", "radii are in metres"]),
        ({"initial_radius": 0.5 * budget.SUN_RADIUS}, ["initial_radius", "inside the Sun"]),
        ({"characteristic_acceleration": 1e-4 * MM_PER_S2}, ["characteristic_acceleration", "MAX_FLIGHT_TIME"]),
        ({"alpha_max": math.radians(0.01)}, ["alpha_max", "MAX_FLIGHT_TIME"]),
        ({"target_radius": 0.01 * AU}, ["target_radius", "MAX_REVOLUTIONS"]),
        ({"target_radius": math.nan}, ["target_radius", "finite"]),
        ({"alpha_max": math.radians(95)}, ["alpha_max", "(0, 90)"]),
        ({"characteristic_acceleration": -1.0}, ["characteristic_acceleration", "> 0"]),
    ],
)
def test_hostile_problems_are_rejected_at_once_without_allocating(changes, words):
    tracemalloc.start()
    tic = time.perf_counter()
    with pytest.raises(ValueError) as info:
        check_budget(transfer(**changes))
    elapsed = time.perf_counter() - tic
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    for word in words:
        assert word in str(info.value)
    assert elapsed < 0.1
    assert peak < 1_000_000


def test_a_boolean_acceleration_is_rejected_by_the_transfer_before_the_budget():
    with pytest.raises(ValueError, match="characteristic_acceleration"):
        check_budget(transfer(characteristic_acceleration=True))


def test_an_oversized_mesh_names_the_option_and_the_limit():
    options = Collocation(intervals=2000, degree=12)  # the largest mesh Collocation accepts: 144 007 variables
    with pytest.raises(ValueError) as info:
        check_budget(transfer(), options)
    assert "MAX_NLP_VARIABLES" in str(info.value) and "intervals = 2000" in str(info.value)


def test_limits_are_data():
    loose = budget.BudgetLimits(max_revolutions=1e4, max_nlp_variables=10**8)
    check_budget(transfer(target_radius=0.01 * AU), limits=loose)
