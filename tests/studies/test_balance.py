"""Chains cut by estimated work (esail_ocp.studies.balance): deterministic, balanced, never empty."""

from __future__ import annotations

import numpy as np
import pytest

from esail_ocp.constants import MM_PER_S2
from esail_ocp.problems import get_problem
from esail_ocp.studies.balance import balanced_cuts, case_cost
from esail_ocp.studies.definition import Study


def test_equal_costs_give_the_equal_count_cut():
    for n in range(1, 30):
        for pieces in range(1, n + 1):
            assert balanced_cuts([1.0] * n, pieces) == [round(k * n / pieces) for k in range(pieces + 1)]


@pytest.mark.parametrize("seed", range(5))
def test_cuts_balance_skewed_costs_and_leave_no_chain_empty(seed):
    costs = np.random.default_rng(seed).lognormal(0.0, 1.5, 40)
    for pieces in (2, 3, 7, 40):
        cuts = balanced_cuts(costs, pieces)
        assert cuts[0] == 0 and cuts[-1] == 40 and len(cuts) == pieces + 1
        assert all(b > a for a, b in zip(cuts[:-1], cuts[1:]))
    two = balanced_cuts(costs, 2)
    # the cut is next to where the running cost crosses half the total
    running = np.cumsum(np.concatenate([[0.0], costs]))
    crossing = int(np.searchsorted(running, running[-1] / 2))
    assert two[1] in (crossing - 1, crossing)


def test_case_cost_grows_with_the_revolutions():
    mars = get_problem("earth-mars")
    costs = [case_cost(mars.with_overrides(characteristic_acceleration=a * MM_PER_S2)) for a in (1.0, 0.3, 0.1, 0.03)]
    assert costs == sorted(costs) and costs[-1] > 10 * costs[0]
    assert case_cost(object()) == 1.0  # not a transfer: a neutral weight, never an error


def test_the_slow_end_of_an_a_c_line_gets_the_shorter_chain():
    acs = tuple(float(v) * MM_PER_S2 for v in np.geomspace(0.1, 1.0, 20))
    study = Study("balanced", "earth-mars", axes={"characteristic_acceleration": acs}, chain_length=10)
    fast, slow = study.chains()  # descending a_c: the first chain holds the large a_c
    assert len(fast) + len(slow) == 20 and len(slow) < len(fast)
    work = [sum(case_cost(c.problem) for c in chain) for chain in (fast, slow)]
    assert abs(work[0] - work[1]) < 0.15 * sum(work)
    # the cut is a property of the study: the same for a copy with another name or description
    assert [c.case_id for c in study.with_overrides(name="other").chains()[1]] == [c.case_id for c in slow]
