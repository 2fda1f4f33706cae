"""The generic LGR transcription on a classic singular-arc problem: the Goddard rocket of COPS 3.0.

Dolan, E. D., Moré, J. J. and Munson, T. S., "Benchmarking Optimization Software with COPS 3.0",
Argonne ANL/MCS-TM-273 (2004), Sec. 10 (Goddard rocket): maximise the final altitude of a rocket
flying vertically through a drag ``D = D_c v^2 exp(-h_c (h - h_0) / h_0)`` in gravity ``g_0 (h_0/h)^2``,
thrust ``0 <= T <= T_max`` burning fuel at ``T / c``, final mass ``m_c m_0``, free final time; all
quantities normalised (``h_0 = v_0 = ... = 1``, ``T_c = 3.5``, ``h_c = 500``, ``v_c = 620``,
``m_c = 0.6``).  Published optimum: final altitude 1.01283.

The optimal thrust is full, then singular (interior, with the switching function dH/dT = 0 along the
arc), then zero: the test checks the altitude, that arc structure with the switching function built from
the collocation costates, and the collocated control re-integrated by an independent integrator.
"""

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from esail_ocp.collocation.nlp import MultiPhaseCollocation, Phase, PhaseGuess
from esail_ocp.collocation.transcription import Mesh, lagrange_matrix, lgr_points

H0, V0, M0, G0 = 1.0, 0.0, 1.0, 1.0
T_C, H_C, V_C, M_C = 3.5, 500.0, 620.0, 0.6
C = 0.5 * np.sqrt(G0 * H0)  # exhaust speed
M_FINAL = M_C * M0
D_C = 0.5 * V_C * M0 / G0
T_MAX = T_C * G0 * M0
H_FINAL_PUBLISHED = 1.01283  # COPS 3.0, Goddard rocket


def _ode() -> ca.Function:
    """``(h, v, m)`` with the throttle ``u = T / T_max`` in [0, 1]."""
    x, u, p = ca.SX.sym("x", 3), ca.SX.sym("u", 1), ca.SX.sym("p", 1)
    h, v, m = x[0], x[1], x[2]
    drag = D_C * v**2 * ca.exp(-H_C * (h - H0) / H0)
    gravity = G0 * (H0 / h) ** 2
    thrust = u[0] * T_MAX
    return ca.Function("goddard", [x, u, p], [ca.vertcat(v, (thrust - drag) / m - gravity, -thrust / C)])


def _solve(intervals: int, degree: int):
    xf, tf = ca.SX.sym("xf", 3), ca.SX.sym("tf")
    final = ca.Function("final", [xf, tf], [xf[2]])
    objective = ca.Function("J", [xf, tf], [-xf[0]])
    mesh = Mesh.uniform(intervals, degree)
    phase = Phase(_ode(), mesh, (0.0,), (1.0,), duration_lower=0.01, duration_upper=1.0)
    ocp = MultiPhaseCollocation([phase], [0.0], [H0, V0, M0], [H0, 0.0, M_FINAL], [2.0, 2.0, M0], final,
                                [M_FINAL], [M_FINAL], objective, {"tol": 1e-10})
    tau = mesh.nodes()  # a plain guess: a small climb burning all the fuel, half throttle
    guess = np.column_stack([H0 + 0.01 * tau, 0.1 * tau * (1 - tau), M0 + (M_FINAL - M0) * tau])
    sol = ocp.solve([PhaseGuess(guess, np.full((mesh.n_nodes - 1, 1), 0.5), 0.2)])
    assert sol.success, sol.status
    return sol.phases[0]


@pytest.fixture(scope="module")
def goddard():
    return _solve(50, 3)


def test_goddard_final_altitude_matches_cops(goddard):
    assert goddard.states[-1, 0] == pytest.approx(H_FINAL_PUBLISHED, abs=1e-4)
    assert goddard.states[-1, 2] == pytest.approx(M_FINAL, abs=1e-9)
    finer = _solve(100, 4)  # converged in the mesh far below the published digits
    assert finer.states[-1, 0] == pytest.approx(goddard.states[-1, 0], abs=1e-6)


def _arcs(phase) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Masks of the full-thrust, singular (interior) and zero-thrust nodes of a phase's throttle (to 1e-3)."""
    u = phase.controls[:, 0]
    full, zero = u > 1.0 - 1e-3, u < 1e-3
    return full, ~full & ~zero, zero


def _switching(phase) -> np.ndarray:
    """dH/du at the collocation nodes, from the collocation costates."""
    x, lam = phase.states[:-1], phase.costates
    return (lam[:, 1] / x[:, 2] - lam[:, 2] / C) * T_MAX


def test_goddard_thrust_is_full_then_singular_then_zero(goddard):
    u = goddard.controls[:, 0]
    full, singular, zero = _arcs(goddard)
    switching = _switching(goddard)
    first_singular, last_singular = np.flatnonzero(singular)[[0, -1]]
    assert full[:first_singular].all() and zero[last_singular + 1:].all()  # one arc of each kind, in order
    assert singular.sum() >= 20  # a real arc, not a node or two at a switch
    inner = np.flatnonzero(singular)[5:-5]  # away from the intervals holding its junctions
    # dH/du = 0 on the arc, to 1e-3 of its scale: the junctions fall inside mesh intervals, whose polynomials
    # smear them (measured 1.5e-4 at a node next to the coast; 1e-8 elsewhere); the three-arc re-solve below
    # places them exactly
    assert np.abs(switching[inner]).max() < 1e-3 * np.abs(switching).max()
    assert (switching[full] < 0).all() and (switching[zero] > 0).all()  # minimum principle of J = -h_f
    assert 0.5 < u[inner].min() and u[inner].max() < 0.9  # (it wiggles by up to 0.46 next to the coast)


def _interpolant(phase):
    """The phase's collocated throttle at a time of the phase (its Lagrange polynomial on each interval)."""
    mesh = phase.mesh

    def throttle(t: float) -> np.ndarray:
        s = (t - phase.start) / phase.duration
        i = min(max(np.searchsorted(mesh.breaks, s, side="right") - 1, 0), mesh.intervals - 1)
        lo, hi = mesh.breaks[i], mesh.breaks[i + 1]
        off, deg = mesh.offsets[i], mesh.degrees[i]
        z = 2 * (s - lo) / (hi - lo) - 1
        return np.clip((lagrange_matrix(lgr_points(deg), [z]) @ phase.controls[off:off + deg]).ravel(), 0, 1)

    return throttle


def _reintegrate(phases) -> np.ndarray:
    """The final state of the phases' collocated throttles integrated phase by phase (DOP853, 1e-12)."""
    ode, y = _ode(), np.array([H0, V0, M0])
    for phase in phases:
        throttle = _interpolant(phase)
        rhs = lambda t, y, throttle=throttle: np.asarray(ode(y, throttle(t), [0.0])).ravel()  # noqa: E731
        y = solve_ivp(rhs, (phase.start, phase.start + phase.duration), y, method="DOP853", rtol=1e-12,
                      atol=1e-13).y[:, -1]
    return y


def test_goddard_three_arcs_resolved_with_free_junctions(goddard):
    # The arc structure re-solve: full thrust, singular (free throttle) and coast phases, junction times free,
    # started from the single-phase answer.  The junctions no longer fall inside a mesh interval, so the
    # collocated control re-integrates onto the collocated state, and dH/du vanishes on the whole arc.
    full, singular, zero = _arcs(goddard)
    t = goddard.t[:-1]
    junctions = (0.0, t[np.flatnonzero(singular)[0]], t[np.flatnonzero(zero)[0]], goddard.duration)
    bounds = (((1.0,), (1.0,)), ((0.0,), (1.0,)), ((0.0,), (0.0,)))
    meshes = (Mesh.uniform(5, 4), Mesh.uniform(20, 4), Mesh.uniform(10, 4))
    xf, tf = ca.SX.sym("xf", 3), ca.SX.sym("tf")
    ocp = MultiPhaseCollocation(
        [Phase(_ode(), mesh, lo, hi, duration_lower=1e-4, duration_upper=1.0)
         for mesh, (lo, hi) in zip(meshes, bounds)],
        [0.0], [H0, V0, M0], [H0, 0.0, M_FINAL], [2.0, 2.0, M0], ca.Function("final", [xf, tf], [xf[2]]),
        [M_FINAL], [M_FINAL], ca.Function("J", [xf, tf], [-xf[0]]), {"tol": 1e-12})
    guesses = []
    for mesh, a, b, (lo, hi) in zip(meshes, junctions[:-1], junctions[1:], bounds):
        tt = a + (b - a) * mesh.nodes()
        states = np.column_stack([np.interp(tt, goddard.t, goddard.states[:, k]) for k in range(3)])
        controls = np.clip(np.interp(tt[:-1], t, goddard.controls[:, 0]), lo[0], hi[0])[:, None]
        guesses.append(PhaseGuess(states, controls, b - a))
    sol = ocp.solve(guesses)
    assert sol.success, sol.status
    thrust, singular_arc, coast = sol.phases
    assert coast.states[-1, 0] == pytest.approx(goddard.states[-1, 0], abs=1e-6)
    assert coast.states[-1, 0] == pytest.approx(H_FINAL_PUBLISHED, abs=1e-4)
    u = singular_arc.controls[:, 0]
    assert 0.5 < u.min() and u.max() < 0.9  # interior all along: the arc is singular, not a bang
    assert np.abs(np.diff(u)).max() < 0.05  # and smooth (measured 0.015 between nodes)
    assert np.abs(_switching(singular_arc)).max() < 1e-6 * np.abs(_switching(coast)).max()
    assert _reintegrate(sol.phases) == pytest.approx(coast.states[-1], abs=1e-8)
