"""The ephemeris wing: dates in and out, the planets from ERFA in the ecliptic J2000 frame, Kepler bodies against
the orbit formulas and a two-body integration, the B-spline fits against their source, and DE421 through jplephem
(skipped without jplephem and the de421 package)."""

import datetime
import math
import struct

import numpy as np
import pytest

from esail_ocp.constants import AU, DAY, MU_SUN
from esail_ocp.ephemeris import (
    J2000_JD,
    ErfaBody,
    JplBody,
    KeplerBody,
    body,
    canonical_time,
    fit,
    iso_date,
    jd_from_canonical,
    parse_date,
)
from esail_ocp.orbits import Orbit, mee_to_cartesian, planet

JD_2030 = 2462502.5  # 2030-01-01T00:00 TDB


# ---------------------------------------------------------------------------------------------------- dates
def test_parse_date_reads_iso_dates_and_datetimes_as_tdb():
    assert parse_date("2030-01-01") == JD_2030
    assert parse_date(" 2030-01-01T06:00:00 ") == pytest.approx(JD_2030 + 0.25, abs=1e-9)
    assert parse_date("2030-01-01 18:00") == pytest.approx(JD_2030 + 0.75, abs=1e-9)
    assert parse_date(datetime.date(2030, 1, 1)) == JD_2030
    assert parse_date(datetime.datetime(2030, 1, 1, 6)) == pytest.approx(JD_2030 + 0.25, abs=1e-9)
    assert parse_date("2000-01-01T12:00") == J2000_JD


def test_parse_date_converts_an_astropy_time_from_utc():
    from astropy.time import Time

    # TDB - UTC = 32.184 s + 37 leap seconds (since 2017), give or take TDB - TT (< 2 ms)
    utc = Time("2020-06-01T00:00:00", scale="utc")
    assert (parse_date(utc) - parse_date("2020-06-01")) * DAY == pytest.approx(69.184, abs=2e-3)
    assert parse_date(Time(JD_2030, format="jd", scale="tdb")) == JD_2030


@pytest.mark.parametrize("value, error", [
    ("2030-13-01", ValueError),  # no 13th month
    ("2030-02-30", ValueError),
    ("", ValueError),
    ("   ", ValueError),
    ("next tuesday", ValueError),
    (2030, TypeError),  # a bare number: year, Julian date or MJD?
    (2462502.5, TypeError),
    (None, TypeError),
])
def test_parse_date_errors_name_the_field(value, error):
    with pytest.raises(error, match="departure"):
        parse_date(value, "departure")


def test_parse_date_refuses_a_time_array():
    from astropy.time import Time

    with pytest.raises(ValueError, match=r"arrival must be one date.*\(2,\)"):
        parse_date(Time(["2030-01-01", "2031-01-01"], scale="tdb"), "arrival")


def test_iso_date_round_trip():
    for text in ("2030-01-01", "2031-07-15", "2049-12-31", "2000-02-29"):
        assert iso_date(parse_date(text)) == text
    assert iso_date(parse_date("2031-07-15T06:30"), "minute") == "2031-07-15T06:30"
    assert iso_date(parse_date("2031-07-15T23:59")) == "2031-07-16"  # to the nearest day
    assert iso_date(float("nan")) == "nan"
    with pytest.raises(ValueError, match="precision"):
        iso_date(JD_2030, "second")


def test_canonical_time_round_trip():
    assert canonical_time(J2000_JD) == 0.0
    jd = JD_2030 + np.array([0.0, 0.5, 1000.25])
    assert np.allclose(jd_from_canonical(canonical_time(jd)), jd, rtol=0.0, atol=1e-8)
    # the canonical time unit is sqrt(AU^3 / mu_sun): a Julian year is 2 pi of them (the Gaussian year is 365.2569 d)
    assert canonical_time(J2000_JD + 365.25) == pytest.approx(365.25 * DAY * math.sqrt(MU_SUN / AU**3))
    assert canonical_time(J2000_JD + 365.25) == pytest.approx(2.0 * math.pi, rel=1e-4)


# ---------------------------------------------------------------------------------------------------- ERFA
def test_erfa_earth_distance_and_ecliptic_frame_over_a_year():
    jd = J2000_JD + np.arange(0.0, 366.0, 0.5)
    state = ErfaBody("earth").state(jd)
    assert state.shape == (jd.size, 6)
    r = np.linalg.norm(state[:, :3], axis=1) / AU
    assert 0.983 < r.min() < 0.9835 and 1.0165 < r.max() < 1.017  # perihelion and aphelion
    assert r[0] == pytest.approx(0.98333, abs=1e-4)  # near perihelion at J2000
    # the Earth (not the Earth-Moon barycentre) is within the Moon's wobble of the ecliptic: the frame is ecliptic
    assert np.max(np.abs(state[:, 2])) / AU < 1e-5
    speed = np.linalg.norm(state[:, 3:], axis=1)
    assert 29.2e3 < speed.min() < 29.4e3 and 30.2e3 < speed.max() < 30.4e3


@pytest.mark.parametrize("name, tolerance", [("earth", 1e-6), ("mercury", 1e-4), ("venus", 1e-4), ("mars", 2e-4),
                                             ("jupiter", 2e-3)])
def test_erfa_velocity_is_the_derivative_of_the_position(name, tolerance):
    """The velocity is in m/s and is the position's rate: to 1e-6 for epv00 (measured 3e-8); plan94's velocity
    is not its position's derivative (measured over 2030-2055: 0.9 m/s Mercury, 1.7 Venus, 3.6 Mars, 16
    Jupiter, 1e-3 of its speed), but a unit error would be a factor 86400."""
    jd = JD_2030 + np.arange(0.0, 25 * 365.25, 7.3)
    h = 0.01
    derivative = (ErfaBody(name).state(jd + h)[:, :3] - ErfaBody(name).state(jd - h)[:, :3]) / (2.0 * h * DAY)
    velocity = ErfaBody(name).state(jd)[:, 3:]
    relative = np.linalg.norm(derivative - velocity, axis=1) / np.linalg.norm(velocity, axis=1)
    assert np.max(relative) < tolerance


def test_erfa_mars_leaves_the_ecliptic_by_its_inclination():
    """An equatorial state (a missing obliquity rotation) would leave it by some 25 degrees."""
    jd = JD_2030 + np.arange(0.0, 700.0, 1.0)
    state = ErfaBody("mars").state(jd)
    latitude = np.arcsin(state[:, 2] / np.linalg.norm(state[:, :3], axis=1))
    assert np.degrees(np.max(np.abs(latitude))) == pytest.approx(1.85, abs=0.02)


@pytest.mark.parametrize("name", ["mercury", "venus", "earth", "mars"])
def test_erfa_against_standish_mean_elements_near_j2000(name):
    """Standish's J2000 elements on a Kepler orbit place the planets within 3e-4 AU of ERFA in the month after
    J2000 (measured: 0.7e-5 to 5e-5 AU; the Standish "earth" is the Earth-Moon barycentre, 3e-5 AU off)."""
    for jd in (J2000_JD, J2000_JD + 30.0):
        d = np.linalg.norm(ErfaBody(name).state(jd)[:3] - KeplerBody(planet(name)).state(jd)[:3]) / AU
        assert d < 3e-4


@pytest.mark.parametrize("date", ["1850-01-01", "2150-01-01"])
def test_dates_outside_erfa_raise_naming_the_field(date):
    earth = ErfaBody("earth")
    with pytest.raises(ValueError, match=f"arrival {date} is outside the range of the ephemeris of earth"):
        earth.check_dates("arrival", parse_date("2030-01-01"), parse_date(date))
    with pytest.raises(ValueError, match=f"{date} is outside the range of the ephemeris of mars"):
        fit(ErfaBody("mars"), parse_date("2030-01-01"), parse_date(date))


def test_unknown_body_names_the_known_ones():
    for make in (ErfaBody, body, JplBody):
        with pytest.raises(ValueError, match=r"one of \[.*'mars', 'mercury', 'neptune'.*\].*got 'pluto'"):
            make("pluto")
    with pytest.raises(ValueError, match=r"\['earth', 'jupiter', 'mars', 'mercury', 'neptune'"):
        ErfaBody("Vulcan")
    with pytest.raises(TypeError, match="a body is a name"):
        body(3)
    assert body("Mars").name == "mars" and isinstance(body(planet("mars")), KeplerBody)


# ---------------------------------------------------------------------------------------------------- Kepler
ECCENTRIC = Orbit(semi_major_axis=2.2 * AU, eccentricity=0.62, inclination=0.4, raan=1.1,
                  argument_of_perihelion=-2.0, epoch="2031-03-04", name="eccentric", mean_longitude=0.3)


def _kepler_state(orbit: Orbit, mean_anomaly: float) -> np.ndarray:
    """The state at a mean anomaly through numpy Newton iterations and :func:`mee_to_cartesian`."""
    e = orbit.eccentricity
    E = mean_anomaly if e < 0.8 else math.pi
    for _ in range(50):
        E -= (E - e * math.sin(E) - mean_anomaly) / (1.0 - e * math.cos(E))
    nu = 2.0 * math.atan2(math.sqrt(1.0 + e) * math.sin(E / 2.0), math.sqrt(1.0 - e) * math.cos(E / 2.0))
    return mee_to_cartesian(np.append(orbit.mee(), orbit.longitude_of_perihelion + nu))


@pytest.mark.parametrize("orbit", [planet("mars"), ECCENTRIC], ids=["mars", "e=0.62"])
def test_kepler_body_at_its_epoch_and_half_a_period_later(orbit):
    kb = KeplerBody(orbit)
    epoch = J2000_JD if orbit.epoch == "J2000" else parse_date(orbit.epoch)
    m0 = orbit.mean_longitude - orbit.longitude_of_perihelion
    for days, mean_anomaly in ((0.0, m0), (orbit.period / 2.0 / DAY, m0 + math.pi)):
        got, want = kb.state(epoch + days), _kepler_state(orbit, mean_anomaly)
        assert np.allclose(got[:3], want[:3], rtol=0.0, atol=1e-11 * orbit.semi_major_axis)
        assert np.allclose(got[3:], want[3:], rtol=0.0, atol=1e-11 * np.linalg.norm(want[3:]))


@pytest.mark.parametrize("orbit", [planet("mars"), ECCENTRIC], ids=["mars", "e=0.62"])
def test_kepler_body_follows_a_two_body_integration(orbit):
    from scipy.integrate import solve_ivp

    kb = KeplerBody(orbit)
    start = JD_2030 - 100.0
    x0 = kb.state(start)

    def two_body(_t, y):
        return np.concatenate([y[3:], -MU_SUN * y[:3] / np.linalg.norm(y[:3]) ** 3])

    sol = solve_ivp(two_body, (0.0, 365.25 * DAY), x0, method="DOP853", rtol=1e-13, atol=1e-4)
    x1 = kb.state(start + 365.25)
    assert np.linalg.norm(sol.y[:3, -1] - x1[:3]) < 1e-9 * np.linalg.norm(x1[:3])
    assert np.linalg.norm(sol.y[3:, -1] - x1[3:]) < 1e-9 * np.linalg.norm(x1[3:])


def test_kepler_body_needs_a_placed_orbit():
    with pytest.raises(ValueError, match="mean_longitude"):
        KeplerBody(Orbit.circular(AU, name="ring"))
    with pytest.raises(TypeError, match="orbit must be an Orbit"):
        KeplerBody("mars")
    assert KeplerBody(planet("earth")).state(np.full((2, 3), JD_2030)).shape == (2, 3, 6)


# ---------------------------------------------------------------------------------------------------- fits
@pytest.mark.parametrize("name", ["earth", "mars", "venus", "mercury"])
def test_fit_error_is_below_a_kilometre_and_holds_at_random_dates(name):
    first, last = parse_date("2028-01-01"), parse_date("2034-01-01")
    source = ErfaBody(name)
    f = fit(source, first, last)
    assert f.max_position_error < 1e3 and f.max_velocity_error < 1e-2
    assert f.first_jd < first and f.last_jd > last
    jd = np.random.default_rng(7).uniform(first, last, 300)
    error = f.state(jd) - source.state(jd)
    assert np.max(np.linalg.norm(error[:, :3], axis=1)) < 1e3
    assert np.max(np.linalg.norm(error[:, 3:], axis=1)) < 1e-2
    # the NLP's function is the same fit, in canonical units
    function = source.canonical_function(first, last)
    t = canonical_time(jd[:5])
    assert np.allclose(np.asarray(function.map(5)(t[None, :])).T, source.canonical_state(jd[:5]), rtol=0.0,
                       atol=1e3 / AU)
    assert fit(source, first, last) is f  # kept per process


# ---------------------------------------------------------------------------------------------------- DE421
def _needs_de421():
    pytest.importorskip("jplephem")
    pytest.importorskip("jplephem.ephem")
    pytest.importorskip("de421")


def test_erfa_against_de421():
    _needs_de421()
    mars = JplBody("mars")
    assert mars.first_jd < parse_date("1900-01-01") and mars.last_jd > parse_date("2053-01-01")
    d = np.linalg.norm(mars.state(JD_2030)[:3] - ErfaBody("mars").state(JD_2030)[:3])
    assert d < 2e7  # plan94: some 17 arcsec in longitude for Mars, 20000 km
    # epv00 and DE421 are both ICRS-aligned: the Earth agrees to 10 km, where a frame bias of 23 mas would add 17
    jd = parse_date("2025-01-01") + np.arange(0.0, 25 * 365.25, 30.0)
    d = np.linalg.norm(JplBody("earth").state(jd) - ErfaBody("earth").state(jd), axis=-1)
    assert np.max(d) < 1e4
    with pytest.raises(ValueError, match="date 2201-01-01 is outside"):
        mars.state([JD_2030, parse_date("2201-01-01")])


def _write_spk(path, ephemeris, first_jd, last_jd):
    """An SPK (type 2) file with the de421 package's Chebyshev coefficients over ``[first_jd, last_jd]``: the Sun
    (0 -> 10), the Earth-Moon barycentre (0 -> 3), the Earth (3 -> 399) and Mars (0 -> 4, in two segments)."""
    from jplephem.daf import DAF, FTPSTR

    record = struct.pack("<8sII60sIII8s603s28s297s", b"DAF/SPK ", 2, 6, b"esail_ocp test".ljust(60), 2, 2,
                         3 * 128 + 1, b"LTL-IEEE", b"\0" * 603, FTPSTR, b"\0" * 297)
    with open(path, "w+b") as file:
        file.write(record + b"\0" * 2048)  # the file record, an empty summary record and its names
        daf = DAF(file)

        def add(target, center, name, scale=1.0, half=None):
            sets = ephemeris.load(name)
            days = (ephemeris.jomega - ephemeris.jalpha) / sets.shape[0]
            index = np.arange(int((first_jd - ephemeris.jalpha) // days), int((last_jd - ephemeris.jalpha) // days)
                              + 1)
            if half is not None:
                index = np.array_split(index, 2)[half]
            start = ephemeris.jalpha + index[0] * days
            mid = (start - J2000_JD + (np.arange(index.size) + 0.5) * days) * DAY
            records = np.column_stack([mid, np.full(index.size, days / 2.0 * DAY),
                                       scale * sets[index].reshape(index.size, -1)])
            trailer = [(start - J2000_JD) * DAY, days * DAY, records.shape[1], index.size]
            values = ((start - J2000_JD) * DAY, (start - J2000_JD + index.size * days) * DAY, target, center, 1, 2)
            daf.add_array(b"DE-0421", values, np.concatenate([records.ravel(), trailer]))

        add(10, 0, "sun")
        add(3, 0, "earthmoon")
        add(399, 3, "moon", -ephemeris.earth_share)  # the Earth from the barycentre: minus the Moon's share
        add(4, 0, "mars", half=0)
        add(4, 0, "mars", half=1)


def test_spk_kernel_agrees_with_the_de421_package(tmp_path):
    _needs_de421()
    from esail_ocp.ephemeris.jpl import _legacy_reader

    path = tmp_path / "excerpt.bsp"
    _write_spk(path, _legacy_reader().ephemeris, JD_2030 - 100.0, JD_2030 + 200.0)
    jd = np.random.default_rng(3).uniform(JD_2030 - 50.0, JD_2030 + 150.0, 50)
    for name in ("earth", "mars"):
        from_kernel, from_package = JplBody(name, path), JplBody(name)
        assert from_kernel.first_jd <= JD_2030 - 50.0 and from_kernel.last_jd >= JD_2030 + 150.0
        diff = from_kernel.state(jd) - from_package.state(jd)
        assert np.max(np.abs(diff[:, :3])) < 1.0 and np.max(np.abs(diff[:, 3:])) < 1e-6
        assert repr(from_kernel) != repr(from_package)  # distinct fits
    with pytest.raises(ValueError, match=r"no segment 0->2: the venus needs 0->10, 0->2"):
        JplBody("venus", path)
    with pytest.raises(ValueError, match="date 2031-01-01 is outside the range"):
        JplBody("mars", path).state(parse_date("2031-01-01"))
    with pytest.raises(ValueError, match="kernel must be the path of a JPL SPK .bsp file"):
        JplBody("mars", tmp_path / "missing.bsp")
    (tmp_path / "text.bsp").write_text("not an SPK\n" * 200)
    with pytest.raises(ValueError, match="is not a JPL SPK file"):
        JplBody("mars", tmp_path / "text.bsp")


def test_jpl_body_without_its_packages_says_what_to_install(monkeypatch):
    import sys

    from esail_ocp.ephemeris import jpl

    jpl._legacy_reader.cache_clear()
    try:
        monkeypatch.setitem(sys.modules, "jplephem", None)
        with pytest.raises(ImportError, match="pip install jplephem de421"):
            JplBody("mars")
        with pytest.raises(ImportError, match="jplephem"):
            JplBody("mars", "de421.bsp")
        monkeypatch.undo()
        pytest.importorskip("jplephem.ephem")
        monkeypatch.setitem(sys.modules, "de421", None)
        with pytest.raises(ImportError, match="de421 package, which is not installed.*kernel="):
            JplBody("mars")
    finally:
        jpl._legacy_reader.cache_clear()
