"""Thrust/coast arc detection and the multi-phase layout of the switch-time refinement.

A minimum-time E-sail rendezvous between circular orbits consists of thrust
arcs (throttle one) and coast arcs (throttle zero); on the thrust arcs of a
low-performance sail the pitch angle sits at +alpha_max (raising) or
-alpha_max (lowering).  The single-phase collocation solution places the
switches only to within a mesh interval; this module reads the arc sequence
off that solution so that :mod:`esail_ocp.mintime.solver` can re-solve with one
phase per arc and the switch times as free variables.

References
----------
Quarta & Mengali, minimum-time rendezvous paragraph of "Numerical
Simulations": "a sequence of propelled or coasting arcs in which |alpha| is
equal to its maximum value".
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from esail_ocp.collocation.transcription import Mesh

__all__ = ["Arc", "detect_arcs", "arc_meshes", "switch_times_of", "drop_arc", "THRUST", "COAST"]

THRUST = "thrust"
COAST = "coast"


@dataclass(frozen=True)
class Arc:
    """One thrust or coast arc.

    Attributes
    ----------
    kind : str
        ``"thrust"`` or ``"coast"``.
    start, end : float
        Arc start and end times [s].
    pitch_angle : float or None
        Mean sail pitch angle on a thrust arc [rad]; None on a coast arc.
    pitch_min, pitch_max : float or None
        Extremes of the pitch angle on the arc [rad] (a constant-pitch arc has
        ``pitch_min == pitch_max``).
    throttle_min : float or None
        Smallest throttle on a thrust arc (one on a full-thrust arc).
    """

    kind: str
    start: float
    end: float
    pitch_angle: float | None = None
    pitch_min: float | None = None
    pitch_max: float | None = None
    throttle_min: float | None = None

    def __post_init__(self) -> None:
        if self.kind not in (THRUST, COAST):
            raise ValueError(f"kind must be 'thrust' or 'coast', got {self.kind!r}")
        if not self.end >= self.start:
            raise ValueError(f"end ({self.end}) must not precede start ({self.start})")

    @property
    def duration(self) -> float:
        """Arc duration [s]."""
        return self.end - self.start


def detect_arcs(
    t: np.ndarray,
    throttle: np.ndarray,
    pitch_angle: np.ndarray,
    threshold: float = 0.5,
    min_duration: float = 0.0,
) -> tuple[Arc, ...]:
    """Split a control history into thrust and coast arcs.

    Parameters
    ----------
    t : (n,) ndarray
        Collocation-node times [s] (nondecreasing), with the final time last.
    throttle : (n,) ndarray
        Throttle at the nodes (the last node repeats the last control).
    pitch_angle : (n,) ndarray
        Pitch angle at the nodes [rad] (NaN where the throttle is zero).
    threshold : float
        Throttle above which a node is on a thrust arc.
    min_duration : float
        Arcs shorter than this [s] are merged into their neighbours (a lone
        node of intermediate throttle at a switch is not an arc).

    Returns
    -------
    tuple of Arc
        Contiguous arcs covering ``[t[0], t[-1]]``; a switch is placed halfway
        between the last node of one kind and the first of the next.
    """
    t = np.asarray(t, dtype=float)
    on = np.asarray(throttle, dtype=float) > threshold
    pitch = np.asarray(pitch_angle, dtype=float)
    eta = np.asarray(throttle, dtype=float)
    body = slice(0, t.size - 1)  # the final node carries no control of its own
    kinds = on[body]
    change = np.nonzero(kinds[1:] != kinds[:-1])[0]
    bounds = [t[0]] + [0.5 * (t[i] + t[i + 1]) for i in change] + [t[-1]]
    labels = [bool(kinds[0])] + [bool(kinds[i + 1]) for i in change]
    # merge arcs shorter than min_duration into the preceding arc
    merged_b, merged_l = [bounds[0]], []
    for k, lab in enumerate(labels):
        dur = bounds[k + 1] - bounds[k]
        if merged_l and (dur < min_duration or lab == merged_l[-1]):
            merged_b[-1] = bounds[k + 1]
            continue
        merged_l.append(lab)
        merged_b.append(bounds[k + 1])
    if len(merged_l) > 1 and merged_b[1] - merged_b[0] < min_duration:
        merged_b.pop(1)
        merged_l.pop(0)
    # merging may leave equal neighbours; collapse them
    final_b, final_l = [merged_b[0]], []
    for k, lab in enumerate(merged_l):
        if final_l and lab == final_l[-1]:
            final_b[-1] = merged_b[k + 1]
        else:
            final_l.append(lab)
            final_b.append(merged_b[k + 1])
    arcs = []
    for k, lab in enumerate(final_l):
        lo, hi = final_b[k], final_b[k + 1]
        if lab:
            inside = (t[body] >= lo) & (t[body] <= hi) & on[body]
            p = pitch[body][inside]
            p = p[np.isfinite(p)]
            if p.size:
                arcs.append(
                    Arc(THRUST, lo, hi, float(np.mean(p)), float(np.min(p)), float(np.max(p)),
                        float(np.min(eta[body][inside])))
                )
            else:
                arcs.append(Arc(THRUST, lo, hi))
        else:
            arcs.append(Arc(COAST, lo, hi))
    return tuple(arcs)


def switch_times_of(arcs: tuple[Arc, ...]) -> tuple[float, ...]:
    """Times [s] at which the thrust is switched on or off (interior arc boundaries)."""
    return tuple(a.end for a in arcs[:-1])


def arc_meshes(arcs: tuple[Arc, ...], intervals: int, degree: int) -> tuple[Mesh, ...]:
    """One uniform mesh per arc, sharing ``intervals`` in proportion to the arc duration.

    Every arc gets at least two intervals, so a short arc is still resolved.
    """
    durations = np.array([max(a.duration, 0.0) for a in arcs])
    share = durations / max(durations.sum(), np.finfo(float).tiny)
    counts = np.maximum(2, np.round(share * intervals).astype(int))
    return tuple(Mesh.uniform(int(c), degree) for c in counts)


def drop_arc(arcs: list[Arc], i: int) -> list[Arc]:
    """Remove arc ``i``, its time going to the neighbours (merged if of one kind)."""
    out = arcs[:i] + arcs[i + 1:]
    if 0 < i < len(arcs) - 1 and arcs[i - 1].kind == arcs[i + 1].kind:
        left, right = arcs[i - 1], arcs[i + 1]
        out[i - 1:i + 1] = [Arc(left.kind, left.start, right.end, left.pitch_angle, left.pitch_min, left.pitch_max,
                                left.throttle_min)]
    elif i == 0:
        out[0] = Arc(**{**out[0].__dict__, "start": arcs[0].start})
    elif i == len(arcs) - 1:
        out[-1] = Arc(**{**out[-1].__dict__, "end": arcs[-1].end})
    else:
        mid = 0.5 * (arcs[i].start + arcs[i].end)
        out[i - 1] = Arc(**{**out[i - 1].__dict__, "end": mid})
        out[i] = Arc(**{**out[i].__dict__, "start": mid})
    return out
