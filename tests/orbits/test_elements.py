"""The orbital elements of esail_ocp.orbits: MEE <-> Cartesian round trips, the Orbit's states and checks,
the planets of Standish's Table 1."""

import json
import math

import numpy as np
import pytest

from esail_ocp.constants import AU, MU_SUN
from esail_ocp.orbits import (
    PLANETS,
    SUN_RADIUS,
    Orbit,
    cartesian_to_mee,
    keplerian_from_mee,
    mee_from_keplerian,
    mee_to_cartesian,
    orbit_from_cartesian,
    planet,
)

DEG = math.pi / 180.0


def _random_keplerian(rng, n, length):
    """``n`` elliptic inclined orbits (a in [0.3, 5] length units, e in [0, 0.9], i in [0, 170] deg)."""
    return np.column_stack([rng.uniform(0.3, 5.0, n) * length, rng.uniform(0.0, 0.9, n),
                            rng.uniform(0.0, 170.0, n) * DEG, rng.uniform(-np.pi, np.pi, n),
                            rng.uniform(-np.pi, np.pi, n), rng.uniform(-np.pi, np.pi, n)])


def _rotation(i, raan, argp):
    """Perifocal -> ecliptic rotation Rz(raan) Rx(i) Rz(argp), built independently of the MEE formulas."""
    def rz(t):
        return np.array([[math.cos(t), -math.sin(t), 0.0], [math.sin(t), math.cos(t), 0.0], [0.0, 0.0, 1.0]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, math.cos(i), -math.sin(i)], [0.0, math.sin(i), math.cos(i)]])
    return rz(raan) @ rx @ rz(argp)


def _angle_difference(a, b):
    return np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b)))))


@pytest.mark.parametrize(("mu", "length"), [(1.0, 1.0), (MU_SUN, AU)], ids=["canonical", "SI"])
def test_mee_cartesian_round_trips_to_1e_12(mu, length):
    rng = np.random.default_rng(7)
    mee = mee_from_keplerian(_random_keplerian(rng, 500, length))
    state = mee_to_cartesian(mee, mu)
    back = cartesian_to_mee(state, mu)
    np.testing.assert_allclose(back[:, 0], mee[:, 0], rtol=1e-12)
    np.testing.assert_allclose(back[:, 1:5], mee[:, 1:5], rtol=0, atol=1e-12)
    assert np.max(_angle_difference(back[:, 5], mee[:, 5])) < 1e-12
    assert np.all((back[:, 5] > -np.pi) & (back[:, 5] <= np.pi))
    again = mee_to_cartesian(back, mu)
    r, v = np.linalg.norm(state[:, :3], axis=1), np.linalg.norm(state[:, 3:], axis=1)
    assert np.max(np.linalg.norm(again[:, :3] - state[:, :3], axis=1) / r) < 1e-12
    assert np.max(np.linalg.norm(again[:, 3:] - state[:, 3:], axis=1) / v) < 1e-12


def test_the_conversions_are_vectorised_over_leading_axes():
    rng = np.random.default_rng(3)
    mee = mee_from_keplerian(_random_keplerian(rng, 12, 1.0)).reshape(3, 4, 6)
    state = mee_to_cartesian(mee, 1.0)
    assert state.shape == (3, 4, 6)
    np.testing.assert_array_equal(state[2, 1], mee_to_cartesian(mee[2, 1], 1.0))
    assert cartesian_to_mee(state, 1.0).shape == (3, 4, 6)
    assert keplerian_from_mee(mee).shape == (3, 4, 6)


def test_the_mee_state_matches_the_classical_construction():
    # position and velocity from the perifocal frame rotated by (raan, i, argp): an independent formula
    a, e, i, raan, argp, nu, mu = 2.3, 0.41, 0.7, -2.1, 1.2, 2.5, 1.0
    state = mee_to_cartesian(mee_from_keplerian([a, e, i, raan, argp, nu]), mu)
    p = a * (1 - e * e)
    r = p / (1 + e * math.cos(nu))
    rotation = _rotation(i, raan, argp)
    position = rotation @ [r * math.cos(nu), r * math.sin(nu), 0.0]
    velocity = rotation @ (math.sqrt(mu / p) * np.array([-math.sin(nu), e + math.cos(nu), 0.0]))
    np.testing.assert_allclose(state[:3], position, rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(state[3:], velocity, rtol=1e-13, atol=1e-14)


def test_keplerian_from_mee_inverts_mee_from_keplerian():
    rng = np.random.default_rng(11)
    kep = _random_keplerian(rng, 200, 1.0)
    back = keplerian_from_mee(mee_from_keplerian(kep))
    np.testing.assert_allclose(back[:, :3], kep[:, :3], rtol=1e-12, atol=1e-14)
    for column in (3, 4, 5):
        assert np.max(_angle_difference(back[:, column], kep[:, column])) < 1e-10


MARS = planet("mars")
ORBITS = [MARS, PLANETS["mercury"], Orbit(2.0 * AU, 0.6, 2.5, -1.0, 4.0, name="steep"), Orbit.circular(0.7 * AU)]


@pytest.mark.parametrize("orbit", ORBITS, ids=lambda o: o.name)
def test_the_state_lies_on_the_orbit(orbit):
    L = np.linspace(-7.0, 7.0, 29)
    state = orbit.state(L)
    assert state.shape == (29, 6)
    p, f, g, h, k = orbit.mee()
    r = np.linalg.norm(state[:, :3], axis=1)
    np.testing.assert_allclose(r, p / (1 + f * np.cos(L) + g * np.sin(L)), rtol=1e-13)
    energy = 0.5 * np.sum(state[:, 3:] ** 2, axis=1) - MU_SUN / r
    np.testing.assert_allclose(energy, -MU_SUN / (2 * orbit.semi_major_axis), rtol=1e-12)
    momentum = np.cross(state[:, :3], state[:, 3:])
    i, raan = orbit.inclination, orbit.raan
    pole = [math.sin(i) * math.sin(raan), -math.sin(i) * math.cos(raan), math.cos(i)]
    np.testing.assert_allclose(momentum / np.linalg.norm(momentum, axis=1)[:, None], np.tile(pole, (29, 1)),
                               atol=1e-13)
    np.testing.assert_allclose(np.linalg.norm(momentum, axis=1), math.sqrt(MU_SUN * p), rtol=1e-13)


def test_the_perihelion_is_at_the_longitude_of_perihelion():
    orbit = ORBITS[2]
    state = orbit.state(orbit.true_longitude_at(0.0))
    np.testing.assert_allclose(np.linalg.norm(state[:3]), orbit.perihelion, rtol=1e-14)
    direction = _rotation(orbit.inclination, orbit.raan, orbit.argument_of_perihelion)[:, 0]
    np.testing.assert_allclose(state[:3] / orbit.perihelion, direction, atol=1e-14)
    assert np.linalg.norm(orbit.state(orbit.true_longitude_at(math.pi))[:3]) == pytest.approx(orbit.aphelion,
                                                                                               rel=1e-14)


def test_the_state_in_canonical_units_is_the_si_state_scaled():
    L = np.array([0.3, 2.0])
    canonical = MARS.state(L, mu=1.0, length_unit=AU)
    si = MARS.state(L)
    np.testing.assert_allclose(canonical[:, :3] * AU, si[:, :3], rtol=1e-14)
    np.testing.assert_allclose(canonical[:, 3:] * math.sqrt(MU_SUN / AU), si[:, 3:], rtol=1e-14)
    assert MARS.mee(AU)[0] == pytest.approx(MARS.semi_latus_rectum / AU, rel=1e-15)


@pytest.mark.parametrize("orbit", ORBITS, ids=lambda o: o.name)
@pytest.mark.parametrize("L", [-2.0, 0.4, 3.0])
def test_orbit_from_cartesian_recovers_the_orbit(orbit, L):
    found = orbit_from_cartesian(orbit.state(L), name=orbit.name)
    assert found.epoch == "osculating" and found.name == orbit.name
    assert found.semi_major_axis == pytest.approx(orbit.semi_major_axis, rel=1e-12)
    assert found.eccentricity == pytest.approx(orbit.eccentricity, abs=1e-12)
    assert found.inclination == pytest.approx(orbit.inclination, abs=1e-12)
    np.testing.assert_allclose(found.mee(), orbit.mee(), rtol=1e-12, atol=1e-12)
    if not orbit.is_circular:
        assert _angle_difference(found.longitude_of_perihelion, orbit.longitude_of_perihelion) < 1e-10
        assert _angle_difference(found.raan, orbit.raan) < 1e-10
    # in canonical units the same orbit comes back, in metres
    canonical = orbit_from_cartesian(orbit.state(L, mu=1.0, length_unit=AU), mu=1.0, length_unit=AU)
    assert canonical.semi_major_axis == pytest.approx(orbit.semi_major_axis, rel=1e-12)


def test_the_osculating_mean_longitude_places_the_body():
    # at the perihelion the mean and true anomalies vanish; at the aphelion both are pi
    orbit = ORBITS[2]
    at_perihelion = orbit_from_cartesian(orbit.state(orbit.true_longitude_at(0.0)))
    assert _angle_difference(at_perihelion.mean_longitude, orbit.longitude_of_perihelion) < 1e-10
    at_aphelion = orbit_from_cartesian(orbit.state(orbit.true_longitude_at(math.pi)))
    assert _angle_difference(at_aphelion.mean_longitude, orbit.longitude_of_perihelion + math.pi) < 1e-10
    quarter = orbit_from_cartesian(orbit.state(orbit.true_longitude_at(math.pi / 2)))
    e = orbit.eccentricity
    E = 2 * math.atan(math.sqrt((1 - e) / (1 + e)))  # eccentric anomaly at nu = 90 deg
    assert _angle_difference(quarter.mean_longitude, orbit.longitude_of_perihelion + E - e * math.sin(E)) < 1e-10


def test_a_hyperbolic_state_is_no_orbit():
    escape = np.array([AU, 0.0, 0.0, 0.0, 1.1 * math.sqrt(2 * MU_SUN / AU), 0.0])
    assert np.hypot(*cartesian_to_mee(escape)[1:3]) > 1.0  # the MEE exist for a hyperbola
    with pytest.raises(ValueError, match="not on a closed orbit"):
        orbit_from_cartesian(escape)


def test_a_circular_planar_orbit_has_mee_r_0_0_0_0():
    orbit = Orbit.circular(1.3 * AU, name="c")
    assert orbit.is_circular and orbit.is_planar
    np.testing.assert_array_equal(orbit.mee(), [1.3 * AU, 0.0, 0.0, 0.0, 0.0])
    x = orbit.state(math.pi / 2)
    np.testing.assert_allclose(x, [0.0, 1.3 * AU, 0.0, -math.sqrt(MU_SUN / (1.3 * AU)), 0.0, 0.0], atol=1e-3)
    assert orbit.period == pytest.approx(2 * math.pi * math.sqrt((1.3 * AU) ** 3 / MU_SUN), rel=1e-15)
    assert not MARS.is_circular and not MARS.is_planar
    assert not PLANETS["earth"].is_planar  # 1.5e-5 deg is not zero


def test_the_derived_sizes():
    orbit = Orbit(2.0 * AU, 0.25)
    assert orbit.perihelion == 1.5 * AU and orbit.aphelion == 2.5 * AU
    assert orbit.semi_latus_rectum == pytest.approx(2.0 * AU * (1 - 0.0625), rel=1e-15)
    assert orbit.true_longitude_at(1.0) == 1.0
    np.testing.assert_array_equal(MARS.true_longitude_at([0.0, 1.0]),
                                  MARS.raan + MARS.argument_of_perihelion + np.array([0.0, 1.0]))


def test_the_dict_round_trip_and_json():
    data = json.loads(json.dumps(MARS.to_dict()))
    assert Orbit.from_dict(data) == MARS
    assert Orbit.from_dict(Orbit(AU).to_dict()) == Orbit(AU)
    with pytest.raises(ValueError, match="unknown keys.*'a'"):
        Orbit.from_dict({"a": 1.0})
    with pytest.raises(ValueError, match="semi_major_axis"):
        Orbit.from_dict({"eccentricity": 0.1})


def test_str_is_short_and_in_degrees():
    assert str(MARS) == ("Orbit 'mars': a = 1.5237 AU, e = 0.0934, i = 1.850 deg, raan = 49.56 deg, "
                         "argp = 286.5 deg (J2000)")


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"eccentricity": 1.0}, ["eccentricity", "[0, 1)"]),
    ({"eccentricity": -0.1}, ["eccentricity", "[0, 1)", "got -0.1"]),
    ({"semi_major_axis": -1.0}, ["semi_major_axis", "(0, inf) m", "got -1 m"]),
    ({"inclination": 100.0}, ["inclination", "[0, 3.14159) rad", "[0, 180) deg", "got 100 rad"]),
    ({"inclination": math.pi}, ["inclination", "[0, 180) deg"]),
    ({"raan": 200.0}, ["raan", "[-6.28319, 6.28319] rad", "[-360, 360] deg", "degrees"]),
    ({"argument_of_perihelion": -7.0}, ["argument_of_perihelion", "[-360, 360] deg"]),
    ({"mean_longitude": 252.25}, ["mean_longitude", "[-360, 360] deg"]),
    ({"semi_major_axis": 0.003 * AU}, ["Orbit 'x'", "perihelion a(1 - e) = 0.003 AU", "inside the Sun",
                                       "radius 0.00465 AU", "semi_major_axis", "eccentricity"]),
    ({"semi_major_axis": 0.5 * AU, "eccentricity": 0.999}, ["perihelion", "inside the Sun"]),
    ({"semi_major_axis": 900 * AU, "eccentricity": 0.2}, ["Orbit 'x'", "aphelion a(1 + e) = 1080 AU", "1000 AU"]),
    ({"semi_major_axis": float("nan")}, ["semi_major_axis", "finite", "nan"]),
    ({"eccentricity": float("nan")}, ["eccentricity", "finite", "nan"]),
    ({"semi_major_axis": True}, ["semi_major_axis", "real number"]),
    ({"epoch": ""}, ["epoch", "non-empty"]),
    ({"name": "  "}, ["name", "non-empty"]),
])
def test_validation_names_the_field_and_its_range(kwargs, words):
    with pytest.raises(ValueError) as info:
        Orbit(**{"semi_major_axis": AU, "name": "x", **kwargs})
    for word in words:
        assert word in str(info.value), (word, str(info.value))


def test_the_limits_are_the_budget_limits():
    from esail_ocp.mintime import budget  # only the test compares them: the orbits wing may not import mintime

    assert SUN_RADIUS == budget.SUN_RADIUS
    Orbit(1.0001 * SUN_RADIUS)  # just outside the Sun
    Orbit(budget.MAX_RADIUS * 0.999)


@pytest.mark.parametrize(("call", "words"), [
    (lambda: mee_to_cartesian([1.0, 0.0, 0.0, 0.0, 0.0]), ["mee6", "shape (..., 6)"]),
    (lambda: mee_to_cartesian([-1.0, 0.0, 0.0, 0.0, 0.0, 0.0]), ["semi-latus rectum p", "> 0"]),
    (lambda: mee_to_cartesian([1.0, 0.0, 0.0, 0.0, 0.0, np.nan]), ["mee6", "nan"]),
    (lambda: mee_to_cartesian([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], mu=0.0), ["mu", "> 0"]),
    (lambda: mee_to_cartesian([1.0, -2.0, 0.0, 0.0, 0.0, 0.0], mu=1.0), ["mee6", "asymptotes"]),
    (lambda: cartesian_to_mee([1.0, 0.0, 0.0, 2.0, 0.0, 0.0]), ["state6", "angular momentum"]),
    (lambda: cartesian_to_mee([1.0, 0.0, 0.0, 0.0, -1.0, 0.0], 1.0), ["state6", "retrograde", "i = 180"]),
    (lambda: cartesian_to_mee(np.zeros((2, 3))), ["state6", "shape (..., 6)"]),
    (lambda: orbit_from_cartesian(np.zeros((2, 6))), ["state6", "shape (6,)"]),
    (lambda: MARS.state([0.0, np.inf]), ["true_longitude", "finite"]),
])
def test_the_free_functions_reject_bad_input(call, words):
    with pytest.raises(ValueError) as info:
        call()
    for word in words:
        assert word in str(info.value), (word, str(info.value))


def test_the_planets_table():
    assert set(PLANETS) == {"mercury", "venus", "earth", "mars", "jupiter"}
    assert MARS.semi_major_axis == pytest.approx(1.52371034 * AU, rel=1e-15)
    assert MARS.eccentricity == 0.09339410
    assert MARS.inclination == pytest.approx(1.84969142 * DEG, rel=1e-15)
    assert MARS.raan == pytest.approx(49.55953891 * DEG, rel=1e-15)
    assert MARS.argument_of_perihelion == pytest.approx((-23.94362959 - 49.55953891) * DEG, rel=1e-14)
    assert MARS.mean_longitude == pytest.approx(-4.55343205 * DEG, rel=1e-14)
    assert MARS.epoch == "J2000"
    assert PLANETS["jupiter"].semi_major_axis == pytest.approx(5.20288700 * AU, rel=1e-15)
    earth = PLANETS["earth"]
    assert earth.inclination == pytest.approx(0.00001531 * DEG, rel=1e-12)
    assert earth.raan == pytest.approx(math.pi, rel=1e-15)
    # the table's I = -0.00001531 deg with node 0 is the same orbit: the same longitude of perihelion and MEE
    assert earth.longitude_of_perihelion == pytest.approx(102.93768193 * DEG, rel=1e-14)
    h = math.tan(-0.00001531 * DEG / 2)
    np.testing.assert_allclose(earth.mee()[3:], [h, 0.0], rtol=1e-12, atol=1e-20)
    for orbit in PLANETS.values():
        assert SUN_RADIUS < orbit.perihelion < orbit.aphelion and 0.0 <= orbit.inclination < 8 * DEG


def test_planet_lookup_is_case_insensitive_and_lists_the_known_names():
    assert planet("MARS") is PLANETS["mars"]
    assert planet(" Venus ") is PLANETS["venus"]
    with pytest.raises(ValueError) as info:
        planet("pluto")
    message = str(info.value)
    assert "pluto" in message
    for name in PLANETS:
        assert name in message
