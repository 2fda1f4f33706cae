"""A third thrust law is one class: registered in the registry for the test's duration, solved end to end.

The law is Eq. (1) with the thrust scaled by K = 1/2 (a sail of half the efficiency; K <= 1, since a_c is the
largest acceleration at 1 AU): it flies exactly as the paper's sail at K a_c, so its minimum time at 0.2 mm/s^2 is
the ideal law's Earth-Mars at 0.1 mm/s^2 (1782.23 d, ``benchmarks/compare_reference.py``).  Its control sets are
the ideal ones with ``u = K v``; nothing else of the package knows of it.
"""

from __future__ import annotations

import numpy as np
import pytest

from esail_ocp.constants import DAY, MM_PER_S2
from esail_ocp.mintime import controls, solve_min_time
from esail_ocp.mintime.controls.ideal import Ideal
from esail_ocp.problems import EARTH_MARS

K = 0.5  # a power of two: K v and K a_c are exact, so the NLP is the ideal law's at K a_c to the last bit


class ScaledIdeal(Ideal):
    """Eq. (1) with ``u = K eta (cos alpha, sin alpha)``; its sets are the ideal sets with ``u = K v``."""

    name = "ideal-half"
    sets = {role: type(f"Scaled{cls.__name__}", (cls,), {
        "name": f"{cls.name}-half",
        "model_controls": lambda self, v, _cls=cls: K * _cls.model_controls(self, v),
        "decision_controls": lambda self, u, _cls=cls: _cls.decision_controls(self, np.asarray(u) / K),
        "pitch_throttle": lambda self, u, _cls=cls: _cls.pitch_throttle(self, np.asarray(u) / K),
    }) for role, cls in Ideal.sets.items()}

    def acceleration(self, sail_pitch, throttle=1.0):
        return K * super().acceleration(sail_pitch, throttle)

    def pitch_throttle(self, u):
        return super().pitch_throttle(np.asarray(u) / K)

    def switching(self, q_r, q_t):
        s, pitch = super().switching(q_r, q_t)
        return K * s, pitch

    def equivalent_constant_pitch(self, sail_pitch, characteristic_acceleration):
        return super().equivalent_constant_pitch(sail_pitch, K * np.asarray(characteristic_acceleration))


@pytest.fixture
def registered(monkeypatch):
    monkeypatch.setitem(controls.THRUST_LAWS, ScaledIdeal.name, ScaledIdeal)


def test_a_third_law_is_one_class_and_solves_end_to_end(registered):
    problem = EARTH_MARS.with_overrides(thrust_model="ideal-half", characteristic_acceleration=0.2 * MM_PER_S2)
    assert problem.thrust == ScaledIdeal(problem.alpha_max)
    assert problem.thrust.circumferential_rate == pytest.approx(K * 0.5, rel=1e-15)
    r = solve_min_time(problem)
    ideal = solve_min_time(EARTH_MARS)
    assert r.success and r.verification.ok, r.message
    assert abs(r.flight_time - ideal.flight_time) / DAY < 1e-8
    assert r.flight_time / DAY == pytest.approx(1782.2322, abs=1e-3)
    assert [a.kind for a in r.arcs] == [a.kind for a in ideal.arcs]
    np.testing.assert_allclose(r.controls, K * ideal.controls, atol=1e-9)  # the model control, K times the ideal
    assert r.summary().splitlines()[0].endswith("alpha_max = 30 deg")


def test_a_third_law_is_named_by_the_registry(registered):
    assert "ideal-half" in controls.THRUST_LAWS and controls.control_set("sector-half").name == "sector-half"
    assert "sector-half" in controls.free_forms()
    with pytest.raises(ValueError, match="'sector-half' is not one of thrust_model 'ideal'"):
        EARTH_MARS.thrust.control_set("sector-half")
