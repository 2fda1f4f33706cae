"""Figures of a minimum-time result; they compute nothing and never call ``plt.show()``.

Every function takes a :class:`~esail_ocp.mintime.result.MinTimeResult` and returns
``(fig, ax)``; figures are :class:`matplotlib.figure.Figure` objects built
without pyplot, so they work on any backend (Agg included) and are not kept
alive by a global figure manager.

References
----------
Quarta & Mengali, Fig. 3 (trajectory in the plane) for the style of the
trajectory plot.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from esail_ocp.constants import AU, DAY

if TYPE_CHECKING:
    from esail_ocp.mintime.result import MinTimeResult

__all__ = ["plot_trajectory", "plot_states_controls", "plot_switching_function"]

_THRUST_COLOR = "tab:red"
_COAST_COLOR = "tab:blue"
_SINGULAR_COLOR = "tab:green"
_ARC_STYLE = {"thrust": (_THRUST_COLOR, "-"), "coast": (_COAST_COLOR, "--"), "singular": (_SINGULAR_COLOR, "-.")}
"""Colour and line style of each arc kind (a singular arc: interior throttle)."""


def _arc_masks(result):
    """Node masks of each arc (boundary nodes belong to both neighbours)."""
    for arc in result.arcs:
        yield arc, (result.t >= arc.start) & (result.t <= arc.end)


def _polar_samples(t, r, theta, per_interval: int = 12):
    """The nodes with points in between, spaced in (r, theta) rather than on straight chords in the plane.

    Collocation nodes lie several degrees of polar angle apart; joining them by
    straight lines in x-y draws a polygon, joining them in polar coordinates
    draws the spiral.  This is a drawing aid only: the values at the nodes are
    the solver's.
    """
    if t.size < 2:
        return r, theta
    s = np.linspace(0.0, t.size - 1.0, (t.size - 1) * per_interval + 1)
    nodes = np.arange(t.size, dtype=float)
    return np.interp(s, nodes, r), np.interp(s, nodes, theta)


def plot_trajectory(result: MinTimeResult, ax: Axes | None = None) -> tuple[Figure, Axes]:
    """Trajectory in the orbital plane, thrust arcs solid red, coast arcs dashed blue, singular arcs dash-dot green.

    Parameters
    ----------
    result : MinTimeResult
    ax : matplotlib Axes, optional
        Drawn into if given.

    Returns
    -------
    (Figure, Axes)
    """
    fig, ax = (ax.figure, ax) if ax is not None else _new(1)
    p = result.problem
    phi = np.linspace(0.0, 2.0 * np.pi, 361)
    for radius, label in ((p.initial_radius, "parking orbit"), (p.target_radius, "target orbit")):
        ax.plot(radius / AU * np.cos(phi), radius / AU * np.sin(phi), color="0.75", lw=0.8, ls=":", label=label)
    r, theta = result.states[:, 0] / AU, result.states[:, 1]
    x, y = r * np.cos(theta), r * np.sin(theta)
    labelled = set()
    for arc, mask in _arc_masks(result):
        color, style = _ARC_STYLE[arc.kind]
        r_arc, theta_arc = _polar_samples(result.t[mask], r[mask], theta[mask])
        ax.plot(r_arc * np.cos(theta_arc), r_arc * np.sin(theta_arc), color=color,
                ls=style, lw=1.4, label=None if arc.kind in labelled else f"{arc.kind} arc")
        labelled.add(arc.kind)
    if x.size:
        ax.plot([x[0]], [y[0]], "o", color="k", ms=4, label="departure")
        ax.plot([x[-1]], [y[-1]], "s", color="k", ms=4, label="arrival")
    ax.plot([0.0], [0.0], "*", color="orange", ms=10, ls="none", label="Sun")
    ax.set_aspect("equal")
    ax.set_xlabel("x [AU]")
    ax.set_ylabel("y [AU]")
    ax.set_title(f"{p.name}: t_f = {result.flight_time / DAY:.2f} d, {result.revolutions:.2f} rev")
    ax.legend(loc="upper right", fontsize="small")
    return fig, ax


def plot_states_controls(result: MinTimeResult) -> tuple[Figure, np.ndarray]:
    """States (r, theta, r_dot, h) and controls (pitch angle, throttle) against time in days.

    Returns
    -------
    (Figure, ndarray of Axes)
        Six axes in a 3 x 2 grid sharing the time axis.
    """
    fig = Figure(figsize=(10, 8), layout="constrained")
    axes = fig.subplots(3, 2, sharex=True)
    days = result.t / DAY
    s = result.states
    series = (
        (s[:, 0] / AU, "r [AU]"),
        (np.degrees(s[:, 1]), "theta [deg]"),
        (s[:, 2], "r_dot [m/s]"),
        (s[:, 3] / 1e15, "h [1e15 m^2/s]"),
        (np.degrees(result.pitch_angle), "pitch angle alpha [deg]"),
        (result.throttle, "throttle"),
    )
    for ax, (values, label) in zip(axes.flat, series):
        ax.plot(days, values, color="k", lw=1.0)
        ax.set_ylabel(label)
        _shade_coasts(ax, result)
    alpha_max = np.degrees(result.problem.thrust.plot_pitch_limit)
    axes[2, 0].axhline(alpha_max, color="0.6", lw=0.6, ls=":")
    axes[2, 0].axhline(-alpha_max, color="0.6", lw=0.6, ls=":")
    for ax in axes[-1]:
        ax.set_xlabel("time [days]")
    fig.suptitle(f"{result.problem.name}: states and controls (coast arcs shaded blue, singular arcs green)")
    return fig, axes


def plot_switching_function(result: MinTimeResult) -> tuple[Figure, np.ndarray]:
    """Switching function from the NLP costates beside the throttle.

    Thrust should be on where the switching function is positive and off
    where it is negative (minimum principle); the shared time axis lets the
    reader check it.

    Returns
    -------
    (Figure, ndarray of two Axes)
    """
    fig = Figure(figsize=(9, 5), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    days = result.t / DAY
    sw = result.switching_function_canonical
    scale = np.max(np.abs(sw)) if sw.size and np.any(np.isfinite(sw)) else 1.0
    axes[0].plot(days, sw / scale, color="k", lw=1.0)
    axes[0].axhline(0.0, color="0.5", lw=0.6)
    axes[0].set_ylabel("switching function S / max|S|")
    axes[1].plot(days, result.throttle, color=_THRUST_COLOR, lw=1.2)
    axes[1].set_ylabel("throttle")
    axes[1].set_ylim(-0.05, 1.05)
    axes[1].set_xlabel("time [days]")
    for ax in axes:
        _shade_coasts(ax, result)
    fig.suptitle(f"{result.problem.name}: thrust where S > 0, coast where S < 0")
    return fig, axes


def _shade_coasts(ax: Axes, result) -> None:
    """Coast arcs shaded blue, singular arcs green."""
    for arc in result.arcs:
        if arc.kind in ("coast", "singular"):
            ax.axvspan(arc.start / DAY, arc.end / DAY, color=_ARC_STYLE[arc.kind][0], alpha=0.12, lw=0)


def _new(n: int):
    fig = Figure(figsize=(6.5, 6.0), layout="constrained")
    return fig, fig.add_subplot(1, 1, n)
