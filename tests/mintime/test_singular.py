"""Singular (intermediate-throttle) arcs: detection, the regularised singular phase, the minimum-principle check.

Earth to 3.31 AU at a_c = 1 mm/s^2 (alpha_max 30 deg): the single-phase throttle chatters over about 600 days
(109 detected arcs, mean throttle 0.1-0.3); re-solved as thrust, coast, singular, coast, thrust it re-integrates
onto the target, with S = 0 along the singular arc and a smooth interior throttle.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from esail_ocp.constants import AU, DAY, MM_PER_S2
from esail_ocp.mintime import solve_min_time
from esail_ocp.mintime.pmp import SingularCheck
from esail_ocp.mintime.problem import Collocation
from esail_ocp.mintime.record import eq5_holds
from esail_ocp.mintime.result import MinTimeResult
from esail_ocp.mintime.structure import COAST, SINGULAR, THRUST, Arc, singular_layout
from esail_ocp.mintime.verify import Verification
from esail_ocp.problems import EARTH_MARS

FAR = EARTH_MARS.with_overrides(name="earth-3.31", characteristic_acceleration=1.0 * MM_PER_S2, target_radius=3.31 * AU)


@pytest.fixture(scope="module")
def far():
    return solve_min_time(FAR)


def test_a_chattering_throttle_is_re_solved_as_one_verified_singular_arc(far):
    assert far.success and far.verification.ok, far.summary()
    assert [a.kind for a in far.arcs] == [THRUST, COAST, SINGULAR, COAST, THRUST]
    assert far.singular_arcs == 1 and far.singular_time / DAY > 500.0
    (check,) = far.verification.singular
    assert check.ok and check.switching < 1e-4 and check.hamiltonian < 1e-4  # measured 4e-6 and 8e-6
    arc = far.arcs[2]
    inner = (far.t > arc.start) & (far.t < arc.end)
    eta = far.throttle[inner]
    assert 0.2 < eta.max() < 0.4 and eta.min() < 0.05  # interior, falling to zero at the coast
    assert np.abs(np.diff(eta)).max() < 0.05  # smooth: no node-to-node chattering (it chattered 0-1 before)
    assert far.verification.miss_radius < 1e4


def test_the_singular_arc_shows_in_the_summary_record_and_verdict(far, tmp_path):
    text = far.summary()
    assert "1 singular" in text and "PMP" in text and "singular arc" in text
    record = far.to_record()
    assert record["singular_arcs"] == 1 and record["singular_time_days"] == pytest.approx(far.singular_time / DAY)
    assert eq5_holds(record, 1e-4) is False  # a singular arc is a departure from bang-coast
    assert eq5_holds({**record, "singular_arcs": 0, "thrust_ratio_eq5": 1.0}, 1e-4) is True
    back = MinTimeResult.load(far.save(tmp_path / "far.json"))
    assert [a.kind for a in back.arcs] == [a.kind for a in far.arcs]
    assert back.verification.singular == far.verification.singular


def test_the_regularisation_does_not_move_t_f(far):
    # Phase.control_smoothing biases t_f by O(w): a thousand times weaker, the same t_f to 1e-5 d
    weak = solve_min_time(FAR, Collocation(heuristics={"singular_smoothing": 1e-8}))
    assert weak.verification.ok and weak.singular_arcs == 1
    assert abs(weak.flight_time - far.flight_time) / DAY < 1e-5


@pytest.mark.slow
def test_huo2018_singular_arcs_verify():
    # Earth to 3.31 and 5.2 AU at 1 mm/s^2 under the Huo-Mengali-Quarta law: thrust, coast, singular, coast,
    # thrust (measured 1865.0978 d; with a smoothing weight of 1e-6 its re-solve stopped "acceptable")
    for au in (3.31, 5.2):
        problem = FAR.with_overrides(thrust_model="huo2018", target_radius=au * AU)
        r = solve_min_time(problem)
        assert r.success and r.verification.ok, r.summary()
        assert r.singular_arcs == 1 and all(c.ok for c in r.verification.singular)


def test_mars_at_ten_degrees_has_a_singular_arc():
    problem = EARTH_MARS.with_overrides(characteristic_acceleration=1.0 * MM_PER_S2, alpha_max=math.radians(10.0))
    r = solve_min_time(problem)
    assert r.success and r.verification.ok, r.summary()
    assert r.singular_arcs == 1 and all(c.ok for c in r.verification.singular)


def test_singular_layout_merges_a_chattering_run_and_an_interior_throttle_arc():
    t = np.linspace(0.0, 100.0, 101)
    throttle = np.ones(101)
    arcs = [Arc(THRUST, 0.0, 30.0)]
    for k in range(10):  # ten alternating 1-day arcs: a chattering run
        arcs.append(Arc(COAST if k % 2 == 0 else THRUST, 30.0 + k, 31.0 + k))
    arcs += [Arc(COAST, 40.0, 60.0), Arc(THRUST, 60.0, 80.0), Arc(THRUST, 80.0, 100.0)]
    throttle[30:40] = 0.3
    throttle[40:60] = 0.0
    throttle[60:80] = 0.4  # a thrust arc held at an interior throttle
    out = singular_layout(arcs, t, throttle)
    assert [a.kind for a in out] == [THRUST, SINGULAR, COAST, SINGULAR, THRUST]
    assert (out[1].start, out[1].end) == (30.0, 40.0) and out[1].throttle_max == pytest.approx(0.3)
    assert singular_layout(arcs[:1] + arcs[11:12], t, np.where(t < 30, 1.0, 0.0)) == (arcs[0], arcs[11])


def test_a_singular_arc_that_fails_the_minimum_principle_is_not_certified():
    ok = Verification(1.0, 1e-9, 1.0, None, True, "within tolerance")
    good = SingularCheck(0.0, 1.0, 1e-6, 1e-6, 0.1, 0.3, True)
    bad = SingularCheck(1.0, 2.0, 0.2, 1e-6, 0.1, 0.3, False)
    assert ok.with_singular([good]).ok and not ok.with_singular([good, bad]).ok
    assert "FAILS" in ok.with_singular([bad]).message
