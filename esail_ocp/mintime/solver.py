"""Minimum-time circle-to-circle rendezvous of an E-sail by LGR collocation and Ipopt.

The solve runs in three steps, each warm-started from the previous one:

1. a single-phase LGR collocation with free final time and the control
   ``u = (u_r, u_theta)`` in the convex sector ``u_r >= 0``, ``|u| <= 1``,
   ``|u_theta| <= u_r tan(alpha_max)`` (Eq. 1 with a throttle), started from
   the analytic constant-pitch spiral of Eqs. (5)-(10).  The sector is used
   rather than (alpha, throttle) because the latter stalls in spurious local
   optima (Earth-Mars on 30-60 x 4 meshes: 1786.6-1787.1 d against 1782.2-1782.5 d
   for the sector; ``benchmarks/bench_mintime.py``);
2. mesh refinement: intervals whose error estimate exceeds the tolerance are
   split and the NLP re-solved (``Collocation.max_refinements`` times);
3. switch-time refinement: the thrust/coast arcs are read off the solution
   and the problem re-solved with one phase per arc and free arc durations:
   full throttle with a free pitch angle in [-alpha_max, alpha_max] on thrust
   arcs, ``u = 0`` on coast arcs, so no switch sits inside a mesh interval.
   Each arc duration may move by ``0.25 d + 0.02 t_f`` (a trust region: the
   phase meshes were sized for the detected arcs); an active bound, or a failed
   re-solve, is reported and, if an arc shorter than 2 % of t_f exists, that arc
   is dropped and the re-solve retried.  The phase meshes are then refined
   (``Collocation.phase_refinements`` times).

This bang-coast re-solve is a restriction of step 1 (throttle 0 or 1); the
pitch stays free, so a thrust arc whose pitch leaves +-alpha_max shows it.

Every returned optimum is re-integrated at 1e-12 (:mod:`esail_ocp.mintime.verify`).

References
----------
Quarta & Mengali, Eqs. (1)-(10) and the minimum-time rendezvous paragraph
(Earth-Mars, a_c = 0.1 mm/s^2: 1782 days, 1617 days thrusting).
"""

from __future__ import annotations

import dataclasses
import math
import time
from types import SimpleNamespace

import casadi as ca
import numpy as np

from esail_ocp.collocation.nlp import MultiPhaseCollocation, Solution
from esail_ocp.collocation.transcription import Mesh, interval_errors
from esail_ocp.constants import SUN_AU
from esail_ocp.dynamics.model import N_STATES
from esail_ocp.mintime.guess import InitialGuess, analytic_guess, eq5_thrust_time, linear_guess
from esail_ocp.mintime.phases import (
    COAST,
    FREE,
    FREE_PITCH,
    STATE_SCALE,
    THRUST,
    final_constraint,
    make_phase,
    model_controls,
    to_phase_guess,
    vectorised_rhs,
)
from esail_ocp.mintime.problem import Collocation, Transfer
from esail_ocp.mintime.result import MinTimeResult, Stage
from esail_ocp.mintime.solution import Attempt, arcs_of, assemble, missing_arcs, pmp_violations
from esail_ocp.mintime.structure import arc_meshes, drop_arc

__all__ = ["InitialGuess", "analytic_guess", "linear_guess", "solve_min_time", "FREE", "THRUST", "COAST"]

_STATE_LOWER = np.array([0.05, -1e4, -10.0, 0.05])  # canonical; keeps r, h away from the singularity
_STATE_UPPER = np.array([100.0, 1e4, 10.0, 100.0])
# A warm start from a converged solution must not be pushed off its active bounds by the barrier.
_WARM = {"mu_init": 1e-6, "bound_push": 1e-9, "bound_frac": 1e-9}
# In the multi-phase re-solve each arc duration d may change by 0.25 d + 0.02 t_f at most: the
# phase meshes were sized for the detected durations, and an arc that grows several-fold on a
# coarse mesh buys a spurious (discretisation) gain.  A bound that ends up active is reported.
_ARC_FREEDOM = (0.25, 0.02)
_WARM_MAX_ITER = 400
# A neighbour's structure that persists re-solves in <= 21 iterations on the a_c sweeps (15 % steps); one
# that does not is abandoned after this many (measured: 26-60 iterations were spent on failed attempts at 60).
_CONTINUATION_MAX_ITER = 30
# A warm structure attempt that converges with an arc on its trust-region bound is re-centred there and re-solved
# (at most this often) instead of being thrown away: the arcs of a neighbour move by more than the trust region.
_CONTINUATION_RECENTRES = 2
_MAX_INSERTIONS = 2  # rounds of inserting arcs the switching function asks for
_MAX_COLLAPSES = 4  # re-meshes after vanished arcs that do not count against Collocation.phase_refinements
# A coarse first mesh of a many-revolution transfer wastes Ipopt iterations; Earth-Mars (3.4 rev) is unaffected.
_INTERVALS_PER_REVOLUTION = 6
_MAX_ARCS = 100  # more arcs than this means chattering or a singular throttle, not bang-coast


def _solve_phases(problem: Transfer, options: Collocation, kinds, meshes, guess, starts, durations,
                  phase_turns, warm: bool = False, max_iter: int = _WARM_MAX_ITER) -> Attempt:
    tic = time.perf_counter()
    a_c = problem.characteristic_acceleration / SUN_AU.acceleration
    if len(kinds) == 1:
        bounds = [(0.0, 20.0 * max(durations[0], eq5_thrust_time(problem)) / SUN_AU.time)]
    else:  # arcs may move, not wander off their mesh: see _ARC_FREEDOM
        spread = [_ARC_FREEDOM[0] * d + _ARC_FREEDOM[1] * sum(durations) for d in durations]
        bounds = [(max(0.0, d - s) / SUN_AU.time, (d + s) / SUN_AU.time) for d, s in zip(durations, spread)]
    phases = [make_phase(problem, m, k, b) for k, m, b in zip(kinds, meshes, bounds)]
    final, n_final = final_constraint(problem, phase_turns)
    tf = ca.SX.sym("tf")
    objective = ca.Function("J", [ca.SX.sym("xf", N_STATES), tf], [tf])
    x0 = np.array([problem.initial_radius / SUN_AU.length, 0.0, 0.0,
                   math.sqrt(problem.initial_radius / SUN_AU.length)])
    ocp = MultiPhaseCollocation(
        phases, [a_c], x0, _STATE_LOWER, _STATE_UPPER, final, np.zeros(n_final), np.zeros(n_final), objective,
        {"tol": options.ipopt_tol, "linear_solver": options.linear_solver,
         # a warm-started multi-phase re-solve converges in tens of iterations or not at all
         "max_iter": min(options.max_iterations, max_iter) if len(kinds) > 1 else options.max_iterations,
         "print_level": 5 if options.verbose else 0, **(_WARM if warm else {})},
    )
    guesses = [to_phase_guess(guess, s, d, m, k) for s, d, m, k in zip(starts, durations, meshes, kinds)]
    sol = ocp.solve(guesses)
    errors = tuple(
        interval_errors(ph.mesh, ph.states, ph.controls, ph.duration, vectorised_rhs(k, a_c))
        for ph, k in zip(sol.phases, kinds)
    ) if sol.phases else ()
    return Attempt(sol, tuple(kinds), errors, time.perf_counter() - tic, _at_bound(sol, bounds))


def _at_bound(sol: Solution, bounds) -> tuple[int, ...]:
    """Phases whose duration ended on a (nonzero) bound of the trust region."""
    hits = []
    for k, (ph, (lo, hi)) in enumerate(zip(sol.phases, bounds)):
        tol = 1e-6 * (hi - lo)
        if (lo > 0.0 and ph.duration - lo < tol) or hi - ph.duration < tol:
            hits.append(k)
    return tuple(hits)


def _check_inputs(problem, options, initial_guess) -> Collocation:
    if not isinstance(problem, Transfer):
        raise ValueError(f"problem must be an esail_ocp.mintime.problem.Transfer, got {type(problem).__name__}")
    if options is None:
        options = Collocation()
    if not isinstance(options, Collocation):
        raise ValueError(f"options must be an esail_ocp.mintime.problem.Collocation or None, "
                         f"got {type(options).__name__}")
    if initial_guess is not None:
        for name in ("t", "states", "controls"):
            if not hasattr(initial_guess, name):
                raise ValueError(f"initial_guess must have t, states and controls (missing {name!r})")
        t = np.asarray(initial_guess.t, dtype=float)
        if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) < 0) or not t[-1] > t[0]:
            raise ValueError("initial_guess.t must be a nondecreasing 1-D time grid [s] of positive span")
        if np.shape(initial_guess.states) != (t.size, N_STATES) or np.shape(initial_guess.controls) != (t.size, 2):
            raise ValueError("initial_guess.states must be (n, 4) and initial_guess.controls (n, 2)")
        if not np.all(np.isfinite(initial_guess.states)):
            raise ValueError("initial_guess.states must be finite")
    return options


def solve_min_time(
    problem: Transfer,
    options: Collocation | None = None,
    initial_guess: MinTimeResult | InitialGuess | None = None,
    progress: bool = False,
) -> MinTimeResult:
    """Solve the minimum-time rendezvous between two circular coplanar orbits.

    Parameters
    ----------
    problem : Transfer
        Radii, characteristic acceleration, pitch limit, coasting, phasing.
    options : Collocation, optional
        Numerics; ``Collocation()`` by default.
    initial_guess : MinTimeResult or InitialGuess, optional
        Anything with ``t`` [s], ``states`` (n, 4) SI and ``controls`` (n, 2);
        the analytic spiral of :func:`analytic_guess` by default.
    progress : bool
        Print one line per Ipopt solve.

    Returns
    -------
    MinTimeResult
        ``success`` is False (with Ipopt's status and message) when Ipopt
        fails; the solver never raises on a numerical failure.

    Raises
    ------
    ValueError
        For a bad ``problem``, ``options`` or ``initial_guess``, naming it.

    Notes
    -----
    Trust a result when ``success`` (Ipopt converged, ``Solve_Succeeded``) and
    ``verification.ok`` (the re-integration meets the target) both hold;
    ``message`` says what else happened (mesh error above tolerance, a dropped
    arc, a chattering throttle, a rejected warm structure).  A converged
    ``MinTimeResult`` as ``initial_guess`` is first re-solved with its own arc
    structure (continuation, a few iterations when the structure persists);
    that answer is kept only if it converges inside the trust region, meets the
    mesh tolerance and its switching function agrees with its throttle,
    otherwise the full solve runs from the same guess.  The problem is
    nonconvex: from every guess tried for Earth-Mars the same optimum was
    found, but a global optimum is not guaranteed.

    References
    ----------
    Quarta & Mengali, Eqs. (1)-(5) and the minimum-time rendezvous paragraph.
    """
    options = _check_inputs(problem, options, initial_guess)
    if initial_guess is not None:
        return _run(problem, options, initial_guess, progress)
    try:
        guess = analytic_guess(problem)
    except ValueError as exc:  # the target lies beyond t* of Eq. (13): Eq. (6) has no real root there
        note = f"analytic spiral unusable ({exc}); linear initial guess used"
        return _run(problem, options, linear_guess(problem, eq5_thrust_time(problem)), progress, note)
    return _run(problem, options, guess, progress)


# --------------------------------------------------------------------------- orchestration
def _as_guess(att: Attempt) -> InitialGuess:
    """The solution of an attempt as an SI guess (phase boundaries appear twice)."""
    t, x, u = [], [], []
    for ph, kind in zip(att.solution.phases, att.kinds):
        t.append(ph.t * SUN_AU.time)
        x.append(ph.states * STATE_SCALE)
        v = model_controls(kind, ph.controls)
        u.append(np.vstack([v, v[-1:]]))
    return InitialGuess(np.concatenate(t), np.vstack(x), np.vstack(u))


def _stage(name: str, att: Attempt) -> Stage:
    sol = att.solution
    t_f = sum(ph.duration for ph in sol.phases) * SUN_AU.time if sol.phases else float("nan")
    return Stage(
        name, sum(ph.mesh.intervals for ph in sol.phases), sum(ph.mesh.n_nodes for ph in sol.phases),
        sol.iterations, sol.status, t_f, att.max_error, att.wall_time,
    )


def _phase_turns(problem: Transfer, guess) -> int | None:
    if not problem.phased:
        return None
    n_target = math.sqrt(SUN_AU.mu / problem.target_radius**3)
    theta_f = float(np.asarray(guess.states)[-1, 1])
    return int(round((theta_f - n_target * float(guess.t[-1]) - problem.target_phase) / (2.0 * math.pi)))


def _intervals_for(intervals: int, guess, factor: float = 1.0) -> int:
    """At least ``factor * _INTERVALS_PER_REVOLUTION`` intervals per revolution of the guess."""
    revolutions = abs(float(np.asarray(guess.states)[-1, 1] - np.asarray(guess.states)[0, 1])) / (2.0 * math.pi)
    return max(intervals, int(math.ceil(factor * _INTERVALS_PER_REVOLUTION * revolutions)))


def _run(problem: Transfer, options: Collocation, guess, progress: bool, note: str | None = None):
    tic = time.perf_counter()
    turns = _phase_turns(problem, guess)
    stages: list[Stage] = []
    notes: list[str] = [note] if note else []

    def log(name: str, att: Attempt) -> None:
        stages.append(_stage(name, att))
        if progress:
            s = stages[-1]
            print(f"[solve_min_time] {problem.name} {name}: {s.status}, {s.iterations} it, "
                  f"t_f {s.flight_time / 86400.0:.4f} d, mesh error {s.max_mesh_error:.1e}, "
                  f"{s.wall_time:.2f} s", flush=True)

    if options.refine_structure and problem.coasting and getattr(guess, "success", False) and \
            getattr(guess, "arcs", ()):
        guess = _time_scaled(guess, problem)
        warm = _warm_structure(problem, options, guess, turns, log, notes)
        if warm is not None:
            return assemble(problem, options, warm, stages, tic, True, "; ".join(notes))

    mesh = Mesh.uniform(_intervals_for(options.intervals, guess), options.degree)
    best: Attempt | None = None
    t_f = float(guess.t[-1])
    for k in range(options.max_refinements + 1):
        free = FREE if options.control_form == "sector" else FREE_PITCH
        att = _solve_phases(problem, options, (free,), (mesh,), guess, (0.0,), (t_f,), turns,
                            warm=k > 0)
        log(f"mesh {k}", att)
        # an "acceptable" (not fully converged) iterate may seed the next mesh, never end the solve
        usable = att.solution.success or att.solution.status == "Solved_To_Acceptable_Level"
        if not usable:
            if best is None:
                return assemble(problem, options, att, stages, tic, False,
                                "; ".join(notes + [f"Ipopt failed on the first mesh: {att.solution.status}"]))
            notes.append(f"mesh refinement {k} failed ({att.solution.status}); kept mesh {k - 1}")
            break
        if best is None or att.solution.success or not best.solution.success:
            best = att
        guess = _as_guess(att)
        t_f = float(guess.t[-1])
        done = att.solution.success and att.max_error <= options.mesh_tolerance
        if done or k == options.max_refinements:
            break
        mesh = mesh.refine(att.errors[0], options.mesh_tolerance)

    if options.refine_structure and problem.coasting:
        single = best
        best = _refine_structure(problem, options, best, guess, turns, log, notes)
        if best is not single:
            best = _complete_structure(problem, options, best, turns, log, notes)
        if best is not single and best.max_error > max(single.max_error, options.mesh_tolerance):
            notes.append(f"multi-phase solution less accurate (mesh error {best.max_error:.1e}) than the "
                         f"single-phase one ({single.max_error:.1e}); kept the single-phase solution")
            best = single
    if best.max_error > options.mesh_tolerance:
        notes.append(f"mesh error {best.max_error:.1e} above tolerance {options.mesh_tolerance:.1e}")
    if not best.solution.success:
        notes.append(f"Ipopt did not fully converge ({best.solution.status})")
    return assemble(problem, options, best, stages, tic, best.solution.success, "; ".join(notes) or "converged")


def _time_scaled(guess, problem: Transfer):
    """A neighbour's result (another a_c) stretched in time by the ratio of the Eq. (5) thrust times.

    Eq. (5)'s thrust time is inversely proportional to a_c, so this is exact
    for the total thrust time of a bang-coast optimum at |alpha| = alpha_max
    and only a first guess for the coast arcs.  ``r_dot`` is scaled with it.
    """
    old = getattr(guess, "problem", None)
    if not isinstance(old, Transfer) or old == problem:
        return guess
    try:
        ratio = eq5_thrust_time(problem) / eq5_thrust_time(old)
    except ValueError:
        return guess
    if not (math.isfinite(ratio) and ratio > 0.0):
        return guess
    states = np.array(guess.states, dtype=float)
    states[:, 2] /= ratio
    arcs = tuple(dataclasses.replace(a, start=a.start * ratio, end=a.end * ratio) for a in guess.arcs)
    return SimpleNamespace(t=np.asarray(guess.t, dtype=float) * ratio, states=states, controls=guess.controls,
                           arcs=arcs, success=True, problem=old)


def _warm_structure(problem, options, guess, turns, log, notes) -> Attempt | None:
    """Continuation: re-solve directly with the arc structure of a converged neighbouring result.

    The guess is first stretched by the Eq. (5) thrust-time ratio; a re-solve that
    converges with a duration on its trust-region bound is re-centred there and
    re-solved (``_CONTINUATION_RECENTRES`` times), and each solve is cut off after
    ``_CONTINUATION_MAX_ITER`` iterations.  Accepted only if the re-solve converges
    with no duration on its trust-region bound, meets the mesh tolerance, and the
    switching function from its own costates agrees in sign with its throttle at every node (the minimum
    principle: no arc is missing or superfluous).  Otherwise None, and the
    caller runs the full single-phase pipeline from the same guess.
    """
    arcs = [a for a in guess.arcs if a.end > a.start]
    local: list[str] = []
    # the optimum of another problem is infeasible here: start with Ipopt's ordinary barrier
    same = getattr(guess, "problem", None) == problem
    # a continuation that keeps its structure converges in tens of iterations; a changed one is left early
    att = _refine_structure(problem, options, None, guess, turns, log, local, arcs=arcs, label="warm phases",
                            first_warm=same, max_retries=0,
                            max_iter=_CONTINUATION_MAX_ITER, max_recenters=_CONTINUATION_RECENTRES)
    if att is None:
        notes.append(f"warm start: the guess's arc structure did not re-solve ({'; '.join(local)}); full solve")
        return None
    wrong = pmp_violations(att, problem)
    if wrong or att.max_error > options.mesh_tolerance:
        why = f"switching function contradicts the throttle at {wrong} nodes" if wrong else \
            f"mesh error {att.max_error:.1e}"
        notes.append(f"warm start: guess's arc structure rejected ({why}); full solve")
        return None
    notes.extend(local)
    notes.append("warm start: arc structure of the initial guess kept (switching function agrees)")
    return att


def _complete_structure(problem, options, best: Attempt, turns, log, notes) -> Attempt:
    """Insert the arcs the switching function asks for (a short coast the first mesh missed) and re-solve.

    The new structure contains the old one (an inserted arc may shrink to
    nothing), so its optimum is kept only if it is converged, on the mesh
    tolerance and faster by more than 1e-8 t_f (otherwise the dip was noise of
    the costate estimate).
    """
    for _ in range(_MAX_INSERTIONS):
        arcs = missing_arcs(best, problem)
        if arcs is None:
            return best
        local: list[str] = []
        att = _refine_structure(problem, options, best, _as_guess(best), turns, log, local, arcs=arcs,
                                label="phases+", max_retries=0)
        t_old = sum(ph.duration for ph in best.solution.phases)
        t_new = sum(ph.duration for ph in att.solution.phases)
        usable = (att is not best and att.solution.success
                  and att.max_error <= max(best.max_error, options.mesh_tolerance))
        if not usable:
            notes.append("the switching function asked for an arc the re-solve could not use; kept the previous "
                         "structure")
            return best
        if t_new > t_old * (1.0 - 1e-8):  # the dip was costate noise: the inserted arc bought nothing
            return best
        gain = (t_old - t_new) * SUN_AU.time / 86400.0
        notes.append(f"inserted the arc(s) the switching function asked for: t_f {gain:.4f} d shorter")
        best = att
    return best


def _refine_structure(problem, options, best, guess, turns, log, notes, arcs=None, label="phases",
                      first_warm=True, max_retries=2, max_iter=_WARM_MAX_ITER, max_recenters=0):
    """Re-solve with one phase per detected arc and free switch times; refine the phase meshes.

    An arc shorter than 2 % of t_f that makes the re-solve fail (or pins a
    duration bound) is dropped and the re-solve retried, at most twice; the
    kept solution is always a converged one.
    """
    arcs = list(arcs_of(best, problem) if arcs is None else arcs)
    if len(arcs) > _MAX_ARCS:
        notes.append(f"{len(arcs)} arcs detected: the throttle chatters or is singular, which a bang-coast "
                     "multi-phase re-solve cannot represent; structure refinement skipped")
        return best
    meshes = None
    retries, k, collapses, recenters = 0, 0, 0, 0
    while True:
        kinds = tuple(THRUST if a.kind == "thrust" else COAST for a in arcs)
        if meshes is None or len(meshes) != len(arcs):
            meshes = arc_meshes(tuple(arcs), _intervals_for(options.phase_intervals, guess, 2), options.degree)
        att = _solve_phases(problem, options, kinds, meshes, guess, [a.start for a in arcs],
                            [a.duration for a in arcs], turns, warm=first_warm or k > 0 or retries > 0,
                            max_iter=max_iter)
        log(f"{label} {k + collapses}" + (f" (retry {retries})" if retries else "")
            + (f" (re-centred {recenters})" if recenters else ""), att)
        if att.solution.success and att.at_bound and recenters < max_recenters:
            # converged, but an arc wants to move beyond the trust region: re-centre it there and re-mesh
            recenters += 1
            notes.append(f"arc durations {list(att.at_bound)} on their trust-region bounds; re-centred and re-solved")
            guess = _as_guess(att)
            arcs, meshes = list(arcs_of(att, problem)), None
            continue
        if not att.solution.success or att.at_bound:
            why = att.solution.status if not att.solution.success else f"arc durations {list(att.at_bound)} on bounds"
            t_f = arcs[-1].end
            short = [i for i, a in enumerate(arcs) if a.duration < 0.02 * t_f]
            if short and retries < max_retries and len(arcs) > 1:
                i = min(short, key=lambda j: arcs[j].duration)
                notes.append(f"multi-phase re-solve failed ({why}); dropped the {arcs[i].duration / 86400.0:.2f}-day "
                             f"{arcs[i].kind} arc at {arcs[i].start / 86400.0:.1f} d and retried")
                arcs, meshes, retries = drop_arc(arcs, i), None, retries + 1
                continue
            notes.append(f"multi-phase re-solve failed ({why}); kept the previous solution")
            return best
        best, guess = att, _as_guess(att)
        new_arcs = list(arcs_of(att, problem))
        if len(new_arcs) != len(arcs):  # an arc collapsed: re-mesh the surviving ones (not a refinement step)
            shrunk = len(new_arcs) < len(arcs)
            arcs, meshes = new_arcs, None
            if shrunk and collapses < _MAX_COLLAPSES:
                collapses += 1
                continue
        else:
            arcs = new_arcs
            if att.max_error <= options.mesh_tolerance:
                return best
            meshes = tuple(m.refine(e, options.mesh_tolerance) for m, e in zip(meshes, att.errors))
        if k == options.phase_refinements:
            return best
        k += 1
