import numpy as np
import pytest
from scipy.integrate import solve_ivp

from esail_ocp.constants import AU, DAY, MM_PER_S2, MU_SUN, YEAR
from esail_ocp.dynamics.model import pitch_controls
from esail_ocp.dynamics.propagate import (
    circular_state,
    propagate_constant_pitch,
    propagate_piecewise,
    to_canonical_state,
)

AC = 0.1 * MM_PER_S2
ALPHA = np.radians(30)


def dop853_reference(ac, alpha, t_eval, x0):
    """Eqs. (2)-(4) written independently in SI and integrated by scipy's DOP853."""
    ca, sa = np.cos(alpha), np.sin(alpha)

    def rhs(_t, y):
        r, _, r_dot, h = y
        return [r_dot, h / r**2, -MU_SUN / r**2 + h**2 / r**3 + ac * AU * ca / r, ac * AU * sa]

    # tolerances in canonical units, as for CVODES: scale each state by its unit
    atol = 1e-12 * np.array([AU, 1.0, np.sqrt(MU_SUN / AU), np.sqrt(MU_SUN * AU)])
    sol = solve_ivp(rhs, (0, t_eval[-1]), x0, method="DOP853", t_eval=t_eval, rtol=1e-12, atol=atol)
    assert sol.success
    return sol.y.T


@pytest.mark.parametrize("alpha_deg", [30, -30, 10])
def test_cvodes_adams_agrees_with_scipy_dop853_over_ten_years(alpha_deg):
    alpha = np.radians(alpha_deg)
    t = np.linspace(0, 10 * YEAR, 200)
    x0 = circular_state(AU)
    ours = propagate_constant_pitch(AC, alpha, t, x0)
    ref = dop853_reference(AC, alpha, t, x0)
    diff = np.abs(to_canonical_state(ours.states) - to_canonical_state(ref))
    assert diff.max() < 1e-8, diff.max(axis=0)


def test_angular_momentum_grows_exactly_as_eq_5():
    t = np.linspace(0, 5 * YEAR, 50)
    traj = propagate_constant_pitch(AC, ALPHA, t)
    expected = np.sqrt(MU_SUN * AU) + AC * AU * np.sin(ALPHA) * t  # Eq. (5)
    np.testing.assert_allclose(traj.h, expected, rtol=1e-12)


def test_coast_conserves_energy_and_angular_momentum():
    x0 = np.array([1.2 * AU, 0.3, 3e3, 1.05 * np.sqrt(MU_SUN * 1.2 * AU)])
    traj = propagate_piecewise(AC, [0.0, 3 * YEAR], [[0.0, 0.0]], x0, np.linspace(0, 3 * YEAR, 100))
    energy = 0.5 * (traj.r_dot**2 + (traj.h / traj.r) ** 2) - MU_SUN / traj.r
    assert np.ptp(energy) / abs(energy[0]) < 1e-10
    assert np.ptp(traj.h) == 0.0


def test_piecewise_pieces_join_without_loss():
    t_end = 3 * YEAR
    u = pitch_controls(ALPHA)
    one = propagate_piecewise(AC, [0, t_end], [u], circular_state(AU))
    cuts = np.linspace(0, t_end, 8)
    many = propagate_piecewise(AC, cuts, np.tile(u, (7, 1)), circular_state(AU))
    np.testing.assert_allclose(to_canonical_state(many.final_state), to_canonical_state(one.final_state),
                               rtol=0, atol=1e-9)


def test_outputs_in_any_order_and_at_switches():
    t_eval = np.array([2.0, 0.0, 1.0, 1.5]) * YEAR
    u = np.array([pitch_controls(ALPHA), [0.0, 0.0]])
    traj = propagate_piecewise(AC, [0, YEAR, 2 * YEAR], u, circular_state(AU), t_eval)
    np.testing.assert_array_equal(traj.t, t_eval)
    assert traj.states[1, 0] == AU
    sorted_run = propagate_piecewise(AC, [0, YEAR, 2 * YEAR], u, circular_state(AU), np.sort(t_eval))
    np.testing.assert_allclose(traj.states[np.argsort(t_eval)], sorted_run.states, rtol=1e-13)


@pytest.mark.parametrize(
    "radius_au, alpha_deg, paper_days",
    [
        (1.524, 30, 1603),  # Quarta & Mengali: Mars flyby, numerical, 1603 days
        (0.723, -30, 1061),  # Quarta & Mengali: Venus flyby, numerical, 1061 days
    ],
)
def test_flyby_event_times_match_the_paper(radius_au, alpha_deg, paper_days):
    traj = propagate_constant_pitch(AC, np.radians(alpha_deg), np.linspace(0, 6 * YEAR, 500),
                                    stop_radius=radius_au * AU)
    assert traj.event_time / DAY == pytest.approx(paper_days, abs=1.0)
    assert traj.r[-1] == pytest.approx(radius_au * AU, rel=1e-13)
    assert traj.t[-1] == traj.event_time and np.all(np.diff(traj.t) > 0)


def test_lowering_flyby_stops_at_the_crossing_not_in_the_sun():
    """A lowering spiral to Mercury over a 20-year grid: past the crossing it falls into the Sun.

    Integrating the whole grid made CVODES give up there (CV_TOO_MUCH_WORK after ~45 s)
    and lost the crossing; the event time must match DOP853's terminal event.
    """
    ac, alpha, radius = 0.3667 * MM_PER_S2, -ALPHA, 0.387 * AU
    traj = propagate_constant_pitch(ac, alpha, np.linspace(0, 20 * YEAR, 200), stop_radius=radius)
    ca, sa = np.cos(alpha), np.sin(alpha)

    def rhs(_t, y):
        r, _, r_dot, h = y
        return [r_dot, h / r**2, -MU_SUN / r**2 + h**2 / r**3 + ac * AU * ca / r, ac * AU * sa]

    def crossing(_t, y):
        return y[0] - radius

    crossing.terminal = True
    atol = 1e-12 * np.array([AU, 1.0, np.sqrt(MU_SUN / AU), np.sqrt(MU_SUN * AU)])
    sol = solve_ivp(rhs, (0, 20 * YEAR), circular_state(AU), method="DOP853", events=crossing, rtol=1e-12, atol=atol)
    (t_event,) = sol.t_events[0]
    assert traj.event_time == pytest.approx(t_event, rel=1e-9)
    assert traj.event_time / DAY == pytest.approx(710.57, abs=0.01)
    assert traj.r[-1] == pytest.approx(radius, rel=1e-13)


def test_event_time_is_independent_of_the_output_grid():
    times = [propagate_constant_pitch(AC, ALPHA, np.linspace(0, 6 * YEAR, n), stop_radius=1.524 * AU).event_time
             for n in (50, 333, 4000)]
    # restarting Adams at other output points changes the round-off path only: 1e-12 local tolerance,
    # accumulated over ~1e4 steps, bounds the spread near 1e-10 of the event time (0.01 s of 1603 days)
    assert np.ptp(times) / times[0] < 2e-10


@pytest.mark.parametrize(
    "call, words",
    [
        (lambda: propagate_constant_pitch(-1e-4, ALPHA, [0, 1]), ["characteristic_acceleration", "> 0"]),
        (lambda: propagate_constant_pitch(AC, np.radians(95), [0, 1]), ["pitch_angle", "(-90, 90)"]),
        (lambda: propagate_constant_pitch(AC, ALPHA, [0, YEAR], stop_radius=3 * AU), ["stop_radius", "not reached"]),
        (lambda: propagate_constant_pitch(AC, ALPHA, [0, YEAR], stop_radius=-1.0), ["stop_radius", "> 0"]),
        (lambda: propagate_constant_pitch(AC, ALPHA, [1.0, 0.0]), ["t_eval", "increasing"]),
        (lambda: circular_state(0.0), ["radius", "> 0"]),
        (lambda: propagate_piecewise(AC, [0, 1], [[2.0, 0.0]], circular_state(AU)), ["throttle", "[0, 1]"]),
        (lambda: propagate_piecewise(AC, [0, 1, 2], [[1.0, 0.0]], circular_state(AU)), ["controls", "shape"]),
        (lambda: propagate_piecewise(AC, [0, 1], [[1.0, 0.0]], circular_state(AU), [5.0]), ["t_eval"]),
    ],
)
def test_bad_input_names_the_parameter(call, words):
    with pytest.raises(ValueError) as info:
        call()
    for word in words:
        assert word in str(info.value)


def test_tolerances_reach_the_integrator():
    t = np.linspace(0, 10 * YEAR, 5)
    loose = propagate_constant_pitch(AC, ALPHA, t, rtol=1e-7, atol=1e-7)
    tight = propagate_constant_pitch(AC, ALPHA, t, rtol=1e-13, atol=1e-13)
    default = propagate_constant_pitch(AC, ALPHA, t)
    miss = lambda a: np.abs(to_canonical_state(a.states) - to_canonical_state(tight.states)).max()  # noqa: E731
    assert miss(loose) > 1e-7 > 1e-9 > miss(default)


def test_trajectory_save_load_round_trip(tmp_path):
    traj = propagate_constant_pitch(AC, ALPHA, np.linspace(0, 6 * YEAR, 50), stop_radius=1.524 * AU)
    traj.save(tmp_path / "flyby.npz")
    back = type(traj).load(tmp_path / "flyby.npz")
    np.testing.assert_array_equal(back.states, traj.states)
    np.testing.assert_array_equal(back.t, traj.t)
    assert back.event_time == traj.event_time
    plain = propagate_constant_pitch(AC, ALPHA, [0.0, YEAR])
    plain.save(tmp_path / "plain.npz")
    assert type(plain).load(tmp_path / "plain.npz").event_time is None
