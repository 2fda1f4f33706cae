"""The generic LGR transcription on a problem nobody here wrote: Bryson & Ho's maximum-radius transfer.

Bryson, A. E. and Ho, Y.-C., Applied Optimal Control (1975), Sec. 2.5: constant thrust
T = 0.1405, mass flow 0.0749, t_f = 3.32 (canonical units), from a circular orbit of radius
one; maximise r(t_f) on a circular final orbit.  Published optimum r_f = 1.5252777.
"""

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from esail_ocp.collocation.nlp import MultiPhaseCollocation, Phase, PhaseGuess
from esail_ocp.collocation.transcription import Mesh, lagrange_matrix, lgr_points

THRUST, MASS_FLOW, T_FINAL = 0.1405, 0.0749, 3.32
R_FINAL_PUBLISHED = 1.5252777  # Bryson & Ho (1975), max-radius orbit transfer


def _ode() -> ca.Function:
    """Thrust direction as a vector w = (w_r, w_t), |w| <= 1 (convex; saturates at the optimum),
    which avoids the 2 pi ambiguity of a thrust angle."""
    x = ca.SX.sym("x", 4)  # r, u (radial speed), v (tangential speed), m
    w = ca.SX.sym("w", 2)
    p = ca.SX.sym("p", 2)
    r, u, v, m = x[0], x[1], x[2], x[3]
    xdot = ca.vertcat(u, v**2 / r - 1 / r**2 + p[0] * w[0] / m, -u * v / r + p[0] * w[1] / m, -p[1])
    return ca.Function("bryson_ho", [x, w, p], [xdot])


def _unit_disc() -> ca.Function:
    x, w, p = ca.SX.sym("x", 4), ca.SX.sym("w", 2), ca.SX.sym("p", 2)
    return ca.Function("disc", [x, w, p], [w[0] ** 2 + w[1] ** 2])


def _solve(intervals: int, degree: int):
    ode = _ode()
    xf, tf = ca.SX.sym("xf", 4), ca.SX.sym("tf")
    final = ca.Function("final", [xf, tf], [ca.vertcat(xf[1], xf[2] - 1 / ca.sqrt(xf[0]))])
    objective = ca.Function("J", [xf, tf], [-xf[0]])
    mesh = Mesh.uniform(intervals, degree)
    phase = Phase(ode, mesh, (-1.0, -1.0), (1.0, 1.0), _unit_disc(), (-np.inf,), (1.0,),
                  duration_lower=T_FINAL, duration_upper=T_FINAL)
    ocp = MultiPhaseCollocation(
        [phase], [THRUST, MASS_FLOW], [1.0, 0.0, 1.0, 1.0], [0.5, -2, 0.1, 0.1], [3, 2, 2, 1.5],
        final, [0, 0], [0, 0], objective, {"tol": 1e-10},
    )
    tau = mesh.nodes()
    guess = np.column_stack([1 + 0.5 * tau, 0 * tau, 1 / np.sqrt(1 + 0.5 * tau), 1 - MASS_FLOW * T_FINAL * tau])
    w0 = np.tile([0.0, 1.0], (mesh.n_nodes - 1, 1))
    return ocp.solve([PhaseGuess(guess, w0, T_FINAL)]), ode


def test_bryson_ho_max_radius_matches_published_optimum():
    sol, ode = _solve(30, 4)
    assert sol.success, sol.status
    ph = sol.phases[0]
    r_f = ph.states[-1, 0]
    assert r_f == pytest.approx(R_FINAL_PUBLISHED, abs=2e-7)
    # cross-method: re-integrate the collocation control polynomial with an independent integrator
    mesh = ph.mesh

    def control(t):
        s = t / T_FINAL
        i = min(np.searchsorted(mesh.breaks, s, side="right") - 1, mesh.intervals - 1)
        lo, hi = mesh.breaks[i], mesh.breaks[i + 1]
        off, deg = mesh.offsets[i], mesh.degrees[i]
        z = 2 * (s - lo) / (hi - lo) - 1
        return (lagrange_matrix(lgr_points(deg), [z]) @ ph.controls[off:off + deg]).ravel()

    rhs = lambda t, y: np.asarray(ode(y, control(t), [THRUST, MASS_FLOW])).ravel()  # noqa: E731
    sim = solve_ivp(rhs, (0, T_FINAL), [1, 0, 1, 1], method="DOP853", rtol=1e-11, atol=1e-11,
                    max_step=T_FINAL / 300)
    assert sim.y[:, -1] == pytest.approx(ph.states[-1], abs=5e-6)


def test_bryson_ho_converges_with_the_mesh():
    coarse = _solve(8, 3)[0].phases[0].states[-1, 0]
    fine = _solve(30, 4)[0].phases[0].states[-1, 0]
    assert abs(fine - R_FINAL_PUBLISHED) < abs(coarse - R_FINAL_PUBLISHED)


def test_bryson_ho_costates_satisfy_the_hamiltonian_condition():
    # fixed t_f, Mayer objective -r_f: H = lambda . f is constant along the extremal
    sol, ode = _solve(30, 4)
    ph = sol.phases[0]
    f = ode.map(ph.mesh.n_nodes - 1)(ph.states[:-1].T, ph.controls.T, [THRUST, MASS_FLOW])
    ham = np.sum(ph.costates * np.asarray(f).T, axis=1)
    assert np.ptp(ham) < 1e-3 * np.abs(ham).mean()
    # minimum principle: the thrust points against (lambda_u, lambda_v), at full magnitude
    primer = -ph.costates[:, 1:3] / np.linalg.norm(ph.costates[:, 1:3], axis=1, keepdims=True)
    assert np.allclose(ph.controls, primer, atol=2e-3)
