"""The result of a minimum-time solve: a frozen dataclass with summary, save and load.

References
----------
Quarta & Mengali, Eq. (5) (the thrust time the structure is checked against).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from esail_ocp.constants import AU, DAY, MM_PER_S2
from esail_ocp.mintime.interpolant import ControlInterpolant
from esail_ocp.mintime.pmp import sign_violations
from esail_ocp.mintime.problem import Collocation, Transfer
from esail_ocp.mintime.structure import Arc
from esail_ocp.mintime.verify import Verification, piecewise_controls, reintegrate
from esail_ocp.threads import serialised

__all__ = ["Stage", "MinTimeResult"]

_ARRAYS = ("t", "states", "controls", "pitch_angle", "throttle", "costates_canonical", "switching_function_canonical",
           "hamiltonian")
_OLD_NAMES = {"costates_canonical": "costates", "switching_function_canonical": "switching_function"}
"""Fields renamed since results/solve/*.json were written: read under the old key too."""


@dataclass(frozen=True)
class Stage:
    """One Ipopt solve of the solution process (a mesh, or the multi-phase re-solve)."""

    name: str
    intervals: int
    nodes: int
    iterations: int
    status: str
    flight_time: float
    max_mesh_error: float
    wall_time: float


@dataclass(frozen=True, eq=False)
class MinTimeResult:
    """Minimum-time rendezvous solution (SI units unless stated).

    Attributes
    ----------
    success : bool
        Ipopt converged on every solve used, and the result is an optimum of
        the discretised problem.  A failed solve gives False and Ipopt's status.
    status, message : str
        Ipopt's return status of the last solve and a human-readable account.
    problem : Transfer
    options : Collocation
    flight_time : float
        t_f [s].
    t : (n,) ndarray
        Node times [s]; a phase boundary appears twice (once per phase).
    states : (n, 4) ndarray
        (r [m], theta [rad], r_dot [m/s], h [m^2/s]).
    controls : (n, 2) ndarray
        (u_r, u_theta) = throttle (cos alpha, sin alpha), Eq. (1).
    pitch_angle, throttle : (n,) ndarray
        alpha [rad] (NaN on coast) and throttle in [0, 1].
    costates_canonical : (n, 4) ndarray
        Costate estimates from the NLP multipliers, in canonical units (AU, mu_sun = 1).
    switching_function_canonical : (n,) ndarray
        Positive where the necessary conditions call for thrust (canonical units).
    hamiltonian : (n,) ndarray
        ``lambda . f``; constant -1 on an extremal (dimensionless: J = t_f in any time unit).
    arcs : tuple of Arc
    thrust_time, thrust_time_eq5 : float
        Total thrust-arc time and Eq. (5)'s circle-to-circle value [s].
    switch_times : tuple of float
        Interior arc boundaries [s].
    coast_arcs : int
    revolutions : float
        (theta_f - theta_0) / 2 pi.
    verification : Verification
    iterations : int
        Ipopt iterations over all solves.
    wall_time : float
        [s].
    max_mesh_error : float
        Largest per-interval error estimate of the final mesh.
    stages : tuple of Stage
    control_interpolant : ControlInterpolant or None
        The control polynomials of the solution (None for a failed solve or an old file); used by
        :meth:`control_at` and :meth:`simulate`.
    """

    success: bool
    status: str
    message: str
    problem: Transfer
    options: Collocation
    flight_time: float
    t: np.ndarray
    states: np.ndarray
    controls: np.ndarray
    pitch_angle: np.ndarray
    throttle: np.ndarray
    costates_canonical: np.ndarray
    switching_function_canonical: np.ndarray
    hamiltonian: np.ndarray
    arcs: tuple[Arc, ...]
    thrust_time: float
    thrust_time_eq5: float
    switch_times: tuple[float, ...]
    coast_arcs: int
    revolutions: float
    verification: Verification
    iterations: int
    wall_time: float
    max_mesh_error: float
    stages: tuple[Stage, ...] = ()
    control_interpolant: ControlInterpolant | None = None

    @property
    def thrust_arcs(self) -> int:
        """Number of thrust arcs."""
        return sum(a.kind == "thrust" for a in self.arcs)

    @property
    def throttle_time(self) -> float:
        """Integral of the throttle over time [s] (equals thrust_time on a bang-coast solution)."""
        if self.t.size < 2:
            return float("nan")
        eta = np.where(np.isfinite(self.throttle), self.throttle, 0.0)
        return float(np.sum(0.5 * (eta[1:] + eta[:-1]) * np.diff(self.t)))

    @property
    def thrust_ratio(self) -> float:
        """thrust_time / thrust_time_eq5 (one when every thrust arc is at |alpha| = alpha_max)."""
        return self.thrust_time / self.thrust_time_eq5

    def summary(self) -> str:
        """A readable multi-line report."""
        p = self.problem
        lines = [
            f"Minimum-time rendezvous {p.name}: {p.initial_radius / AU:.4f} AU -> {p.target_radius / AU:.4f} AU, "
            f"a_c = {p.characteristic_acceleration / MM_PER_S2:.4g} mm/s^2, "
            + p.thrust.label()
            + (f", target phase {math.degrees(p.target_phase):.4g} deg" if p.phased else ""),
            f"  {'OPTIMAL' if self.success else 'FAILED'}: {self.status} -- {self.message}",
        ]
        if math.isfinite(self.flight_time):
            if not self.success:
                lines.append("  (the figures below describe the last iterate, NOT an optimum)")
            lines += [
                f"  flight time      {self.flight_time / DAY:12.2f} days",
                f"  thrust time      {self.thrust_time / DAY:12.2f} days "
                f"(Eq. 5: {self.thrust_time_eq5 / DAY:.2f} days, ratio {self.thrust_ratio:.6f})",
                f"  throttle time    {self.throttle_time / DAY:12.2f} days (integral of the throttle)",
                f"  arcs             {self.thrust_arcs} thrust, {self.coast_arcs} coast; "
                f"{self.revolutions:.3f} revolutions",
            ]
            for a in self.arcs:
                pitch = (
                    f"pitch {math.degrees(a.pitch_angle):+8.4f} deg"
                    f" [{math.degrees(a.pitch_min):+.4f}, {math.degrees(a.pitch_max):+.4f}]"
                    if a.pitch_angle is not None
                    else ""
                )
                lines.append(
                    f"    {a.kind:6s} {a.start / DAY:10.3f} -> {a.end / DAY:10.3f} days "
                    f"({a.duration / DAY:9.3f} d) {pitch}"
                )
            verdict = "ok" if self.verification.ok else "FAILED"
            lines.append(f"  verification     {verdict}: {self.verification.message}")
            finite = self.hamiltonian[np.isfinite(self.hamiltonian)]
            if finite.size:
                wrong = sign_violations(self.switching_function_canonical, self.throttle, self.options.heuristics)
                lines.append(
                    f"  costates         max |H + 1| = {np.max(np.abs(finite + 1.0)):.1e} "
                    "(H = -1 on a minimum-time extremal); sign of the switching function "
                    + ("matches the throttle" if wrong == 0 else f"CONTRADICTS the throttle at {wrong} nodes")
                )
        lines.append(
            f"  solver           {self.iterations} Ipopt iterations in {len(self.stages)} solves, "
            f"{self.wall_time:.2f} s wall, max mesh error {self.max_mesh_error:.2e}"
        )
        for s in self.stages:
            lines.append(
                f"    {s.name:14s} {s.intervals:4d} intervals {s.nodes:5d} nodes {s.iterations:4d} it "
                f"t_f {s.flight_time / DAY:10.4f} d  err {s.max_mesh_error:.1e}  {s.status}"
            )
        return "\n".join(lines)

    def to_record(self) -> dict[str, Any]:
        """The flat record of this result (:func:`esail_ocp.mintime.record.result_record`; keys carry the units)."""
        from esail_ocp.mintime.record import result_record

        return result_record(self)

    # ----------------------------------------------------------------- the trajectory at any time
    def control_at(self, times: float | np.ndarray) -> np.ndarray:
        """Pitch angle [rad] and throttle at any times in ``[0, t_f]``.

        Parameters
        ----------
        times : float or array_like
            Times [s].

        Returns
        -------
        (n, 2) ndarray
            Columns pitch angle alpha [rad] (NaN where the throttle is zero) and throttle in [0, 1], from the
            collocation control polynomials (Eq. 1: ``u = throttle (cos alpha, sin alpha)``).

        Raises
        ------
        ValueError
            For a time outside ``[0, t_f]`` or a result without control polynomials (failed, or an old file).
        """
        times = self._times(times)
        pitch, throttle = self.problem.thrust.pitch_throttle(self.control_interpolant(times))
        return np.column_stack([pitch, throttle])

    @serialised
    def simulate(self, times: float | np.ndarray) -> np.ndarray:
        """The re-integrated trajectory (CVODES Adams, 1e-12) at any times in ``[0, t_f]``.

        The optimum's control is flown from the parking orbit exactly as the
        verification does (:func:`esail_ocp.mintime.verify.reintegrate`), so
        ``simulate(t_f)`` is the state the verification measured the miss of.

        Parameters
        ----------
        times : float or array_like
            Times [s].

        Returns
        -------
        (n, 4) ndarray
            SI states (r [m], theta [rad], r_dot [m/s], h [m^2/s]).

        Raises
        ------
        ValueError
            For a time outside ``[0, t_f]``, or a result without control polynomials (a failed solve, an old
            file) unless every arc is a constant-control piece.

        References
        ----------
        Quarta & Mengali, Eqs. (2)-(4).
        """
        times = self._times(times, polynomials=not self._bang_coast())
        ci = self.control_interpolant
        _, states, _ = reintegrate(self.problem, self.t, self.controls, self.arcs, self.flight_time, ci,
                                   None if ci is None else ci.breaks, times)
        return states

    def _bang_coast(self) -> bool:
        """Every arc one constant-control piece (coast, or full throttle at one pitch): no polynomials needed."""
        return bool(self.arcs) and all(len(piecewise_controls(self.t, self.controls, (a,))[1]) == 1
                                       for a in self.arcs if a.end > a.start)

    def _times(self, times: float | np.ndarray, polynomials: bool = True) -> np.ndarray:
        if polynomials and self.control_interpolant is None:
            raise ValueError("this result has no control polynomials (a failed solve, or a file written before "
                             "they were saved): nothing to evaluate")
        times = np.atleast_1d(np.asarray(times, dtype=float))
        if times.ndim != 1 or not np.all(np.isfinite(times)) or np.any(times < 0.0) or \
                np.any(times > self.flight_time * (1.0 + 1e-15)):
            raise ValueError(f"times must be finite and within [0, t_f] = [0, {self.flight_time!r}] s")
        return times

    # ----------------------------------------------------------------- save/load
    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (floats keep their exact repr)."""
        out: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in _ARRAYS:
                out[f.name] = {"shape": list(np.shape(value)), "data": np.asarray(value, dtype=float).ravel().tolist()}
            elif f.name in ("problem", "options", "verification"):
                out[f.name] = asdict(value)
            elif f.name in ("arcs", "stages"):
                out[f.name] = [asdict(v) for v in value]
            elif f.name == "control_interpolant":
                out[f.name] = None if value is None else value.to_dict()
            elif f.name == "switch_times":
                out[f.name] = list(value)
            else:
                out[f.name] = value
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> MinTimeResult:
        """Inverse of :meth:`to_dict`."""
        kw: dict[str, Any] = {}
        for f in fields(cls):
            if f.name not in data and _OLD_NAMES.get(f.name) in data:
                value = data[_OLD_NAMES[f.name]]
            elif f.name == "control_interpolant":
                value = data.get(f.name)
            else:
                value = data[f.name]
            if f.name in _ARRAYS:
                value = np.asarray(value["data"], dtype=float).reshape(value["shape"])
            elif f.name == "problem":
                value = Transfer(**value)
            elif f.name == "options":
                value = Collocation(**value)
            elif f.name == "verification":
                value = Verification(**value)
            elif f.name == "arcs":
                value = tuple(Arc(**v) for v in value)
            elif f.name == "stages":
                value = tuple(Stage(**v) for v in value)
            elif f.name == "switch_times":
                value = tuple(float(v) for v in value)
            elif f.name == "control_interpolant" and value is not None:
                value = ControlInterpolant.from_dict(value)
            kw[f.name] = value
        return cls(**kw)

    def save(self, path: str | Path) -> Path:
        """Write the result as JSON (exact round trip through :meth:`load`)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps({"format": "esail_ocp.MinTimeResult/1", **self.to_dict()}, indent=1))
        return path

    @classmethod
    def load(cls, path: str | Path) -> MinTimeResult:
        """Read a result written by :meth:`save`."""
        data = json.loads(Path(path).read_text())
        data.pop("format", None)
        return cls.from_dict(data)
