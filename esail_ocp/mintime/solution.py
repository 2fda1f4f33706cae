"""From an Ipopt solve of the E-sail phases to a :class:`~esail_ocp.mintime.result.MinTimeResult`.

Unpacks the phase solutions by name, reads the thrust/coast arcs, builds the
control interpolant, the costates, the switching function and the
Hamiltonian, and runs the verification (:mod:`esail_ocp.mintime.verify`).

References
----------
Quarta & Mengali, Eqs. (1)-(5).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from esail_ocp.collocation.nlp import Solution
from esail_ocp.collocation.transcription import lagrange_matrix, lgr_points
from esail_ocp.constants import SUN_AU
from esail_ocp.dynamics.model import N_CONTROLS, controls_to_pitch, esail_ode
from esail_ocp.mintime.guess import eq5_thrust_time
from esail_ocp.mintime.phases import COAST, FREE, FREE_PITCH, STATE_SCALE, model_controls
from esail_ocp.mintime.problem import Collocation, Transfer
from esail_ocp.mintime.result import MinTimeResult
from esail_ocp.mintime.structure import Arc, detect_arcs, switch_times_of
from esail_ocp.mintime.verify import Verification, hamiltonian, switching_function, verify_controls

__all__ = ["Attempt", "assemble", "arcs_of", "missing_arcs", "node_data", "pmp_violations"]


@dataclass(frozen=True)
class Attempt:
    """One Ipopt solve and what it produced (canonical units).

    ``kinds`` names the phase kinds (:mod:`esail_ocp.mintime.phases`), ``errors`` the
    per-interval error estimates of each phase, ``at_bound`` the phases whose
    duration ended on its trust-region bound.
    """

    solution: Solution
    kinds: tuple[str, ...]
    errors: tuple[np.ndarray, ...]
    wall_time: float
    at_bound: tuple[int, ...] = ()

    @property
    def max_error(self) -> float:
        """Largest per-interval error estimate over all phases."""
        return float(max((e.max() for e in self.errors if e.size), default=0.0))


def node_data(att: Attempt):
    """Node data of an attempt, phases concatenated: t [s], states and costates (canonical), controls, kinds.

    A phase boundary appears twice (end of one phase, start of the next), with
    the same state and each phase's own control.
    """
    t, x, u, lam, kind = [], [], [], [], []
    phases = att.solution.phases
    for j, (ph, k) in enumerate(zip(phases, att.kinds)):
        v = model_controls(k, ph.controls)
        t.append(ph.t * SUN_AU.time)
        x.append(ph.states)
        u.append(np.vstack([v, v[-1:]]))
        # the phase end is the next phase's start, or t_f (transversality condition)
        end = phases[j + 1].costates[:1] if j + 1 < len(phases) else att.solution.final_costate[None, :]
        lam.append(np.vstack([ph.costates, end]))
        kind += [k] * ph.mesh.n_nodes
    return np.concatenate(t), np.vstack(x), np.vstack(u), np.vstack(lam), np.array(kind)


def _control_interpolant(att: Attempt) -> tuple[Callable[[np.ndarray], np.ndarray], np.ndarray]:
    """``u(t)`` [t in s] from the LGR control polynomials of every mesh interval of every phase,
    and the interval boundaries [s] between which it is smooth."""
    pieces = []
    for ph, kind in zip(att.solution.phases, att.kinds):
        t0, dur = ph.start * SUN_AU.time, ph.duration * SUN_AU.time
        for i, (off, deg) in enumerate(zip(ph.mesh.offsets, ph.mesh.degrees)):
            lo, hi = t0 + dur * ph.mesh.breaks[i], t0 + dur * ph.mesh.breaks[i + 1]
            pieces.append((lo, hi, deg, ph.controls[off:off + deg], kind))

    def control_at(times: np.ndarray) -> np.ndarray:
        out = np.zeros((len(times), N_CONTROLS))
        for j, tq in enumerate(times):
            lo, hi, deg, v, kind = next((p for p in pieces if p[0] <= tq <= p[1] and p[1] > p[0]), pieces[-1])
            s = np.clip(2.0 * (tq - lo) / (hi - lo) - 1.0, -1.0, 1.0)
            vq = lagrange_matrix(lgr_points(deg), [s]) @ v if deg > 1 else v[:1]
            out[j] = model_controls(kind, vq)[0]
        norm = np.hypot(out[:, 0], out[:, 1])
        out[norm > 1.0] /= norm[norm > 1.0, None]
        return out

    return control_at, np.array(sorted({p[0] for p in pieces} | {p[1] for p in pieces}))


def _pitch_throttle(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    pitch, throttle = controls_to_pitch(u)
    pitch = np.where(throttle > 1e-6, pitch, np.nan)  # the pitch of a (numerically) zero thrust is meaningless
    return pitch, throttle


def arcs_of(att: Attempt, problem: Transfer) -> tuple[Arc, ...]:
    t, _, u, _, kind = node_data(att)
    pitch, throttle = _pitch_throttle(u)
    if att.kinds in ((FREE,), (FREE_PITCH,)):
        return detect_arcs(t, throttle, pitch)
    arcs = []
    for ph, k in zip(att.solution.phases, att.kinds):
        lo, hi = ph.start * SUN_AU.time, (ph.start + ph.duration) * SUN_AU.time
        if hi - lo <= 1e-9 * t[-1]:
            continue  # an arc the re-solve shrank to nothing
        if k == COAST:
            arcs.append(Arc("coast", lo, hi))
            continue
        p, eta = _pitch_throttle(model_controls(k, ph.controls))
        finite = p[np.isfinite(p)]
        if finite.size:
            arcs.append(Arc("thrust", lo, hi, float(finite.mean()), float(finite.min()), float(finite.max()),
                            float(eta.min())))
        else:
            arcs.append(Arc("thrust", lo, hi, throttle_min=float(eta.min())))
    merged: list[Arc] = []
    for a in arcs:  # neighbours of one kind after a vanished arc
        if merged and merged[-1].kind == a.kind == "coast":
            merged[-1] = Arc("coast", merged[-1].start, a.end)
        elif merged and merged[-1].kind == a.kind == "thrust":
            b = merged[-1]
            pitch = [p for p in (b.pitch_angle, a.pitch_angle) if p is not None]
            merged[-1] = Arc(
                "thrust", b.start, a.end,
                float(np.average(pitch, weights=[b.duration, a.duration][:len(pitch)])) if pitch else None,
                min((p for p in (b.pitch_min, a.pitch_min) if p is not None), default=None),
                max((p for p in (b.pitch_max, a.pitch_max) if p is not None), default=None),
                min((p for p in (b.throttle_min, a.throttle_min) if p is not None), default=None),
            )
        else:
            merged.append(a)
    return tuple(merged)


def assemble(problem: Transfer, options: Collocation, att: Attempt, stages, tic: float, converged: bool,
             message: str) -> MinTimeResult:
    """Build the :class:`MinTimeResult` of an attempt, with verification, costates and structure.

    ``converged`` says whether the attempt may be presented as an optimum; if not, it is
    reported with ``success=False`` and not re-integrated.
    """
    sol = att.solution
    t5 = eq5_thrust_time(problem)
    success = bool(converged and sol.success)
    if not sol.phases:
        nan = float("nan")
        empty = np.zeros((0,))
        ver = Verification(nan, nan, nan, None, False, "no solution to verify")
        return MinTimeResult(
            False, sol.status, message, problem, options, nan, empty, np.zeros((0, 4)), np.zeros((0, 2)), empty,
            empty, np.zeros((0, 4)), empty, empty, (), nan, t5, (), 0, nan, ver,
            sum(s.iterations for s in stages), time.perf_counter() - tic, nan, tuple(stages),
        )
    a_c = problem.characteristic_acceleration / SUN_AU.acceleration
    t, x, u, lam, _ = node_data(att)
    pitch, throttle = _pitch_throttle(u)
    arcs = arcs_of(att, problem)
    flight_time = float(t[-1])
    s_fun, _ = switching_function(x, lam, a_c, problem.alpha_max)
    ham = hamiltonian(x, lam, u, a_c, esail_ode())
    nan = float("nan")
    if not success:  # an unconverged iterate is no optimum to verify
        ver = Verification(nan, nan, nan, None, False, "not verified: Ipopt did not converge")
    else:
        try:
            control_at, breaks = _control_interpolant(att)
            ver = verify_controls(problem, t, u, arcs, flight_time, options.verify_tolerance, control_at, breaks)
        except Exception as exc:  # a propagator failure must not hide the NLP outcome
            ver = Verification(nan, nan, nan, None, False, f"re-integration failed: {exc}")
    if success and not ver.ok:
        message = f"{message}; verification FAILED" if message else "verification FAILED"
    return MinTimeResult(
        success=success,
        status=sol.status,
        message=message,
        problem=problem,
        options=options,
        flight_time=flight_time,
        t=t,
        states=x * STATE_SCALE,
        controls=u,
        pitch_angle=pitch,
        throttle=throttle,
        costates=lam,
        switching_function=s_fun,
        hamiltonian=ham,
        arcs=arcs,
        thrust_time=float(sum(a.duration for a in arcs if a.kind == "thrust")),
        thrust_time_eq5=t5,
        switch_times=switch_times_of(arcs),
        coast_arcs=sum(a.kind == "coast" for a in arcs),
        revolutions=float((x[-1, 1] - x[0, 1]) / (2.0 * math.pi)),
        verification=ver,
        iterations=sum(s.iterations for s in stages),
        wall_time=time.perf_counter() - tic,
        max_mesh_error=att.max_error,
        stages=tuple(stages),
    )


def pmp_violations(att: Attempt, problem: Transfer) -> int:
    """Nodes where the sign of the switching function contradicts the throttle (|S| > 1e-3 max|S|).

    Zero on a bang-coast extremal of the minimum principle (thrust iff S > 0).
    """
    _, x, u, lam, _ = node_data(att)
    a_c = problem.characteristic_acceleration / SUN_AU.acceleration
    s_fun, _ = switching_function(x, lam, a_c, problem.alpha_max)
    throttle = np.hypot(u[:, 0], u[:, 1])
    clear = np.abs(s_fun) > 1e-3 * np.max(np.abs(s_fun))
    return int(np.sum((s_fun[clear] > 0) != (throttle[clear] > 0.5)))


def missing_arcs(att: Attempt, problem: Transfer, threshold: float = 2e-4) -> list[Arc] | None:
    """Arcs with the ones the switching function asks for inserted, or None if it asks for none.

    A thrust arc on which ``S / max|S|`` falls below ``-threshold`` at interior
    nodes gets a coast arc over those nodes, and a coast arc on which it rises
    above ``threshold`` a thrust arc (pitch from the costates).  The threshold
    sits above the noise of the LGR costate estimate (``|H + 1|`` ~ 1e-4).
    """
    t, x, u, lam, _ = node_data(att)
    a_c = problem.characteristic_acceleration / SUN_AU.acceleration
    s_fun, alpha_star = switching_function(x, lam, a_c, problem.alpha_max)
    s_rel = s_fun / np.max(np.abs(s_fun))
    out: list[Arc] = []
    changed = False
    for arc in arcs_of(att, problem):
        inside = np.nonzero((t > arc.start) & (t < arc.end))[0]
        sign = -1.0 if arc.kind == "thrust" else 1.0
        bad = inside[sign * s_rel[inside] > threshold]
        if bad.size == 0:
            out.append(arc)
            continue
        worst = bad[np.argmax(sign * s_rel[bad])]
        block = [worst]  # the contiguous run of violating nodes around the worst one
        for step in (-1, 1):
            j = worst + step
            while j in set(bad.tolist()):
                block.append(j)
                j += step
        lo_i, hi_i = min(block), max(block)
        t_a = 0.5 * (t[lo_i - 1] + t[lo_i]) if lo_i > 0 else t[lo_i]
        t_b = 0.5 * (t[hi_i] + t[hi_i + 1]) if hi_i + 1 < t.size else t[hi_i]
        t_a, t_b = max(t_a, arc.start), min(t_b, arc.end)
        if not arc.start < t_a < t_b < arc.end:
            out.append(arc)
            continue
        changed = True
        if arc.kind == "thrust":
            keep = dict(pitch_angle=arc.pitch_angle, pitch_min=arc.pitch_min, pitch_max=arc.pitch_max,
                        throttle_min=arc.throttle_min)
            out += [Arc("thrust", arc.start, t_a, **keep), Arc("coast", t_a, t_b), Arc("thrust", t_b, arc.end, **keep)]
        else:
            pitch = float(np.mean(alpha_star[block]))
            out += [Arc("coast", arc.start, t_a), Arc("thrust", t_a, t_b, pitch, pitch, pitch, 1.0),
                    Arc("coast", t_b, arc.end)]
    return out if changed else None
