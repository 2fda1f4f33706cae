"""The per-process solver cache: a cached NLP answers exactly as a fresh one, and its counters show it."""

import numpy as np

from esail_ocp.collocation.nlp import SOLVER_CACHE, SolverCache
from esail_ocp.constants import MM_PER_S2
from esail_ocp.mintime import solve_min_time
from esail_ocp.mintime.problem import Collocation
from esail_ocp.problems import EARTH_MARS

_QUICK = Collocation(refine_structure=False, max_refinements=0, intervals=20)


def _tf(problem, cache):
    import esail_ocp.collocation.nlp as nlp

    saved = nlp.SOLVER_CACHE
    nlp.SOLVER_CACHE = cache
    try:
        return solve_min_time(problem, _QUICK)
    finally:
        nlp.SOLVER_CACHE = saved


def test_a_cached_solver_gives_the_answer_of_a_fresh_one():
    cache = SolverCache(4)
    first = _tf(EARTH_MARS, cache)
    assert (cache.hits, cache.misses) == (0, 1)
    # another problem (a_c, target radius, alpha_max are parameters p): the same structure, a hit
    other = EARTH_MARS.with_overrides(characteristic_acceleration=0.13 * MM_PER_S2, alpha_max=0.4,
                                      target_radius=1.3 * EARTH_MARS.initial_radius)
    cached = _tf(other, cache)
    assert (cache.hits, cache.misses) == (1, 1) and len(cache) == 1
    fresh = _tf(other, SolverCache(0))
    assert cached.flight_time == fresh.flight_time  # bit-identical
    assert np.array_equal(cached.states, fresh.states) and cached.iterations == fresh.iterations
    again = _tf(EARTH_MARS, cache)
    assert again.flight_time == first.flight_time and cache.stats()["hits"] == 2


def test_the_cache_is_bounded_and_keyed_by_structure():
    cache = SolverCache(1)
    _tf(EARTH_MARS, cache)
    _tf(EARTH_MARS.with_overrides(target_phase=0.5), cache)  # a phased final constraint: another structure
    assert cache.misses == 2 and len(cache) == 1
    cache.clear()
    assert cache.stats() == {"hits": 0, "misses": 0, "entries": 0, "build_seconds": 0.0, "solve_seconds": 0.0}
    assert SOLVER_CACHE.maxsize == 32
