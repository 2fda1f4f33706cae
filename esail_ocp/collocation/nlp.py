"""Generic multi-phase LGR direct collocation of an optimal-control problem.

Nothing here knows about E-sails: a problem is a list of :class:`Phase`
objects, each with its own CasADi ODE ``(x, v, p) -> x_dot``, decision
controls ``v`` (possibly none, e.g. a coast arc), mesh and duration bounds,
joined by state continuity, plus a Mayer objective and final constraints on
``(x_f, t_f)``.  :mod:`esail_ocp.mintime.solver` uses it for the E-sail, and the
Bryson-Ho maximum-radius transfer test uses it unchanged.

The NLP is built from SX expressions once per mesh and solved by Ipopt.
Decision variables and constraints are unpacked by name (``Solution``), not
by strides into the flat vector.

References
----------
Garg, D. et al., "A unified framework for the numerical solution of optimal
control problems using pseudospectral methods", Automatica 46 (2010):
LGR defects and the costate estimate ``lambda_k = -nu_k / w_k``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from esail_ocp.collocation.transcription import Mesh
from esail_ocp.interrupts import interrupts_reraised

__all__ = ["Phase", "PhaseGuess", "PhaseSolution", "Solution", "MultiPhaseCollocation"]


@dataclass(frozen=True)
class Phase:
    """One phase of a multi-phase optimal-control problem.

    Parameters
    ----------
    ode : casadi.Function
        ``(x[nx], v[nv], p[np]) -> x_dot[nx]``; ``nv`` may be 0.
    mesh : Mesh
        LGR mesh on the normalised phase time.
    control_lower, control_upper : sequence of float
        Bounds of ``v`` (length ``nv``).
    path : casadi.Function or None
        ``(x, v, p) -> g`` enforced at every collocation node,
        ``path_lower <= g <= path_upper``.
    duration_lower, duration_upper : float
        Bounds of the phase duration (equal values fix it).
    """

    ode: ca.Function
    mesh: Mesh
    control_lower: tuple[float, ...] = ()
    control_upper: tuple[float, ...] = ()
    path: ca.Function | None = None
    path_lower: tuple[float, ...] = ()
    path_upper: tuple[float, ...] = ()
    duration_lower: float = 0.0
    duration_upper: float = np.inf

    @property
    def n_controls(self) -> int:
        """Number of decision controls ``nv``."""
        return int(self.ode.size1_in(1)) if self.ode.size2_in(1) else 0


@dataclass(frozen=True)
class PhaseGuess:
    """Initial guess of one phase: ``states (n_nodes, nx)``, ``controls (n_nodes - 1, nv)``."""

    states: np.ndarray
    controls: np.ndarray
    duration: float


@dataclass(frozen=True)
class PhaseSolution:
    """Solution of one phase, on its mesh nodes.

    ``costates`` are the LGR estimates ``-nu_k / w_k`` at the collocation
    nodes (Garg et al. 2010), in the units of the NLP.
    """

    mesh: Mesh
    start: float
    duration: float
    tau: np.ndarray
    states: np.ndarray
    controls: np.ndarray
    costates: np.ndarray

    @property
    def t(self) -> np.ndarray:
        """Node times in the NLP's time unit."""
        return self.start + self.duration * self.tau


@dataclass(frozen=True)
class Solution:
    """Outcome of one Ipopt solve of a :class:`MultiPhaseCollocation`.

    ``final_costate`` is ``lambda(t_f) = (dg_f/dx_f)^T nu_f`` from the multipliers
    ``nu_f`` of the final constraints.
    """

    success: bool
    status: str
    iterations: int
    objective: float
    phases: tuple[PhaseSolution, ...]
    final_multipliers: np.ndarray = field(default_factory=lambda: np.zeros(0))
    final_costate: np.ndarray = field(default_factory=lambda: np.zeros(0))


class MultiPhaseCollocation:
    """LGR collocation NLP of phases linked by state continuity.

    Parameters
    ----------
    phases : sequence of Phase
    parameters : sequence of float
        Values of the ODE parameter ``p`` (fixed).
    initial_state : sequence of float
        State at t = 0 (fixed).
    state_lower, state_upper : sequence of float
        Box bounds of the states at every node.
    final : casadi.Function
        ``(x_f, t_f) -> g_f`` with ``final_lower <= g_f <= final_upper``.
    objective : casadi.Function
        ``(x_f, t_f) -> J`` minimised (Mayer form).
    ipopt_options : dict
        Options passed to Ipopt (``ipopt.`` prefix added).
    """

    def __init__(
        self,
        phases: Sequence[Phase],
        parameters: Sequence[float],
        initial_state: Sequence[float],
        state_lower: Sequence[float],
        state_upper: Sequence[float],
        final: ca.Function,
        final_lower: Sequence[float],
        final_upper: Sequence[float],
        objective: ca.Function,
        ipopt_options: dict | None = None,
    ) -> None:
        self.phases = tuple(phases)
        self.nx = int(self.phases[0].ode.size1_in(0))
        p = ca.DM(np.asarray(parameters, dtype=float))
        x_init = np.asarray(initial_state, dtype=float)
        xl, xu = np.asarray(state_lower, dtype=float), np.asarray(state_upper, dtype=float)
        w, lbw, ubw, g, lbg, ubg = [], [], [], [], [], []
        self._w_index: list[dict[str, tuple[int, int]]] = []
        self._g_defect: list[tuple[int, int]] = []
        self._weights: list[np.ndarray] = []
        nw = ng = 0
        t_start = ca.SX(0.0)
        x_prev_end = None

        for k, ph in enumerate(self.phases):
            n = ph.mesh.n_nodes
            nv = ph.n_controls
            # a later phase starts on the previous phase's end node (shared variables give
            # state continuity and keep the LGR costate estimate valid at the phase start)
            first = 0 if x_prev_end is None else 1
            X_free = ca.SX.sym(f"X{k}", self.nx, n - first)
            X = X_free if x_prev_end is None else ca.horzcat(x_prev_end, X_free)
            V = ca.SX.sym(f"V{k}", nv, n - 1)
            T = ca.SX.sym(f"T{k}")
            idx = {}
            m = n - first
            for name, sym, lo, hi in (
                ("X", X_free, np.tile(xl[:, None], (1, m)), np.tile(xu[:, None], (1, m))),
                ("V", V, np.tile(np.reshape(ph.control_lower, (nv, 1)), (1, n - 1)),
                 np.tile(np.reshape(ph.control_upper, (nv, 1)), (1, n - 1))),
                ("T", T, np.array([[ph.duration_lower]]), np.array([[ph.duration_upper]])),
            ):
                if name == "X" and k == 0:
                    lo = lo.copy()
                    hi = hi.copy()
                    lo[:, 0] = hi[:, 0] = x_init
                size = sym.numel()
                idx[name] = (nw, nw + size)
                nw += size
                w.append(ca.vec(sym))
                lbw.append(np.asarray(lo, dtype=float).ravel(order="F"))
                ubw.append(np.asarray(hi, dtype=float).ravel(order="F"))
            self._w_index.append(idx)

            d, half, weights = ph.mesh.collocation_matrices()
            self._weights.append(weights)
            d_t = ca.sparsify(ca.DM(d.T))
            f = ph.ode.map(n - 1)(X[:, :-1], V if nv else ca.DM.zeros(0, n - 1), p)
            defect = ca.mtimes(X, d_t) - T * ca.mtimes(f, ca.diag(ca.DM(half)))
            self._g_defect.append((ng, ng + defect.numel()))
            g.append(ca.vec(defect))
            lbg.append(np.zeros(defect.numel()))
            ubg.append(np.zeros(defect.numel()))
            ng += defect.numel()
            if ph.path is not None:
                gp = ph.path.map(n - 1)(X[:, :-1], V, p)
                m = gp.size1()
                g.append(ca.vec(gp))
                lbg.append(np.tile(np.asarray(ph.path_lower, dtype=float), n - 1))
                ubg.append(np.tile(np.asarray(ph.path_upper, dtype=float), n - 1))
                ng += m * (n - 1)
            x_prev_end = X[:, -1]
            t_start = t_start + T

        g_final = final(x_prev_end, t_start)
        # lambda(t_f) = (d g_f / d x_f)^T nu_f  (transversality, Mayer objective free of x_f)
        nu_f = ca.SX.sym("nu_f", g_final.numel())
        self._final_costate = ca.Function(
            "final_costate", [ca.vertcat(*w), nu_f], [ca.mtimes(ca.jacobian(g_final, x_prev_end).T, nu_f)]
        )
        self._g_final = (ng, ng + g_final.numel())
        g.append(g_final)
        lbg.append(np.asarray(final_lower, dtype=float).ravel())
        ubg.append(np.asarray(final_upper, dtype=float).ravel())

        nlp = {"x": ca.vertcat(*w), "f": objective(x_prev_end, t_start), "g": ca.vertcat(*g)}
        opts = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes"}
        opts.update({f"ipopt.{key}": value for key, value in (ipopt_options or {}).items()})
        self._solver = ca.nlpsol("lgr_collocation", "ipopt", nlp, opts)
        self.constraint_function = ca.Function("g", [nlp["x"]], [nlp["g"]])
        self._lbw, self._ubw = np.concatenate(lbw), np.concatenate(ubw)
        self._lbg, self._ubg = np.concatenate(lbg), np.concatenate(ubg)
        self.n_variables, self.n_constraints = nw, int(self._lbg.size)

    def _pack(self, guesses: Sequence[PhaseGuess]) -> np.ndarray:
        w0 = np.zeros(self.n_variables)
        for k, (idx, gs, ph) in enumerate(zip(self._w_index, guesses, self.phases)):
            n = ph.mesh.n_nodes
            x = np.asarray(gs.states, dtype=float).reshape(n, self.nx)
            w0[slice(*idx["X"])] = (x if k == 0 else x[1:]).ravel()
            if ph.n_controls:
                v = np.asarray(gs.controls, dtype=float).reshape(n - 1, ph.n_controls)
                w0[slice(*idx["V"])] = v.T.ravel(order="F")
            w0[slice(*idx["T"])] = gs.duration
        return np.clip(w0, self._lbw, self._ubw)

    def solve(self, guesses: Sequence[PhaseGuess]) -> Solution:
        """Solve from one :class:`PhaseGuess` per phase; never raises on an Ipopt failure."""
        x0 = self._pack(guesses)
        try:
            with interrupts_reraised():
                out = self._solver(x0=x0, lbx=self._lbw, ubx=self._ubw, lbg=self._lbg, ubg=self._ubg)
            stats = self._solver.stats()
        except RuntimeError as exc:  # evaluation errors (NaN in the model) surface here
            return Solution(False, f"CasADi/Ipopt error: {exc}", 0, float("nan"), ())
        w = np.asarray(out["x"]).ravel()
        lam = np.asarray(out["lam_g"]).ravel()
        phases = []
        start = 0.0
        for idx, (g0, g1), weights, ph in zip(self._w_index, self._g_defect, self._weights, self.phases):
            n, nv = ph.mesh.n_nodes, ph.n_controls
            states = w[slice(*idx["X"])].reshape(-1, self.nx)
            if phases:
                states = np.vstack([phases[-1].states[-1:], states])
            controls = w[slice(*idx["V"])].reshape(n - 1, nv)
            duration = float(w[slice(*idx["T"])][0])
            nu = lam[g0:g1].reshape(n - 1, self.nx)
            phases.append(
                PhaseSolution(ph.mesh, start, duration, ph.mesh.nodes(), states, controls, -nu / weights[:, None])
            )
            start += duration
        status = str(stats.get("return_status", "unknown"))
        return Solution(
            # only a full convergence counts: "Solved_To_Acceptable_Level" is not presented as an optimum
            success=bool(stats.get("success", False)) and status == "Solve_Succeeded",
            status=status,
            iterations=int(stats.get("iter_count", 0)),
            objective=float(out["f"]),
            phases=tuple(phases),
            final_multipliers=lam[slice(*self._g_final)],
            final_costate=np.asarray(self._final_costate(w, lam[slice(*self._g_final)])).ravel(),
        )
