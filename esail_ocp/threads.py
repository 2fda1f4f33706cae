"""One lock for the CasADi objects the package keeps per process.

CasADi's Ipopt and CVODES objects, which the package builds once and reuses
(:data:`esail_ocp.collocation.cache.SOLVER_CACHE`, the propagators'
integrators), are not safe to call from two threads at once: two threads
solving together corrupt the heap and abort the process (seen with a Dask
``LocalCluster`` of in-process workers, ``processes=False``).  Every public
entry point that runs them holds :data:`CASADI_LOCK`, a re-entrant lock, so
that a threaded executor works, one solve at a time; for parallel solves use
processes (``run_study``'s default pool, or Dask workers with processes).
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable
from typing import Any, TypeVar

__all__ = ["CASADI_LOCK", "serialised"]

CASADI_LOCK = threading.RLock()
"""Held while the package runs Ipopt or CVODES; re-entrant, so a solve may propagate inside it."""

F = TypeVar("F", bound=Callable[..., Any])


def serialised(func: F) -> F:
    """Run ``func`` holding :data:`CASADI_LOCK` (one thread of a process at a time)."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with CASADI_LOCK:
            return func(*args, **kwargs)

    return wrapper  # type: ignore[return-value]
