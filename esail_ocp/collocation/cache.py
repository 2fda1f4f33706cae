"""The per-process cache of built collocation NLPs: an NLP is built once per structure, then only numbers change.

:class:`SolverCache` keeps ``casadi.nlpsol`` objects keyed by what fixes their
structure; :data:`SOLVER_CACHE` is the one every
:class:`~esail_ocp.collocation.nlp.MultiPhaseCollocation` uses unless given another.
"""

from __future__ import annotations

import time
from collections import OrderedDict

__all__ = ["SOLVER_CACHE", "SolverCache"]


class SolverCache:
    """A bounded per-process LRU cache of built collocation NLPs (``casadi.nlpsol`` objects).

    An entry is keyed by everything that fixes the structure of the NLP and
    nothing else: per phase the mesh degrees (so the number of intervals and
    of nodes) and the serialised ODE and path functions, the number of states
    and parameters, the serialised final-constraint and objective functions,
    and the Ipopt options.  Every number of the problem enters the NLP as the
    parameter ``p`` (the ODE parameters, then the half widths of the mesh
    intervals of each phase), and every bound (states, controls, path, phase
    durations, the fixed initial state, the final constraints) is passed at
    solve time, so neither is part of the key.

    What invalidates an entry: nothing does in place -- a different key is a
    different entry.  A changed mesh degree or interval count, a different
    control set or number of phases, a final constraint of another form (e.g.
    phased), a changed function expression (a number baked into a CasADi
    function as a constant rather than passed in ``p`` changes its
    serialisation, so it misses instead of answering wrongly) and any
    different Ipopt option (CasADi fixes all nlpsol options at construction:
    ``tol``, ``max_iter``, the warm-start ``mu_init``/``bound_push``/
    ``bound_frac``) each build a new entry.  The least recently used entry is
    dropped beyond ``maxsize``.

    Attributes
    ----------
    hits, misses : int
        Look-ups that found / built an entry since the last :meth:`clear`.
    build_seconds : float
        Time spent building (``casadi.nlpsol`` and the symbolic NLP) on misses.
    solve_seconds : float
        Time spent inside Ipopt by the solvers of this cache.
    """

    def __init__(self, maxsize: int = 32) -> None:
        self.maxsize = int(maxsize)
        self._entries: OrderedDict = OrderedDict()
        self.hits = self.misses = 0
        self.build_seconds = self.solve_seconds = 0.0

    def get(self, key, build):
        """The entry under ``key``, built by ``build()`` on a miss."""
        entry = self._entries.get(key)
        if entry is not None:
            self.hits += 1
            self._entries.move_to_end(key)
            return entry
        self.misses += 1
        tic = time.perf_counter()
        entry = build()
        self.build_seconds += time.perf_counter() - tic
        if self.maxsize > 0:
            self._entries[key] = entry
            while len(self._entries) > self.maxsize:
                self._entries.popitem(last=False)
        return entry

    def __len__(self) -> int:
        return len(self._entries)

    def clear(self) -> None:
        """Drop every entry and reset the counters."""
        self._entries.clear()
        self.hits = self.misses = 0
        self.build_seconds = self.solve_seconds = 0.0

    def stats(self) -> dict[str, float]:
        """``{"hits", "misses", "entries", "build_seconds", "solve_seconds"}``."""
        return {"hits": self.hits, "misses": self.misses, "entries": len(self._entries),
                "build_seconds": self.build_seconds, "solve_seconds": self.solve_seconds}


SOLVER_CACHE = SolverCache(32)
"""The per-process cache every :class:`MultiPhaseCollocation` uses unless given another."""
