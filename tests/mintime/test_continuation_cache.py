"""Continuation that pays: a warm case re-solves on its neighbour's phase meshes, hence on its cached NLP."""

import esail_ocp.collocation.nlp as nlp
from esail_ocp.constants import MM_PER_S2
from esail_ocp.mintime import solve_min_time
from esail_ocp.mintime.structure import neighbour_meshes
from esail_ocp.problems import EARTH_MARS


def test_a_persisting_arc_structure_re_solves_on_the_neighbours_cached_nlp():
    first = solve_min_time(EARTH_MARS.with_overrides(characteristic_acceleration=0.2 * MM_PER_S2))
    meshes = neighbour_meshes(first, first.arcs)
    assert meshes is not None and len(meshes) == len(first.arcs)
    assert sum(m.intervals for m in meshes) == first.stages[-1].intervals  # the meshes of its last solve
    second = solve_min_time(EARTH_MARS.with_overrides(characteristic_acceleration=0.202 * MM_PER_S2),
                            initial_guess=first)
    assert second.stages[0].name.startswith("warm phases") and "kept" in second.message
    hits = nlp.SOLVER_CACHE.hits
    third = solve_min_time(EARTH_MARS.with_overrides(characteristic_acceleration=0.204 * MM_PER_S2),
                           initial_guess=second)
    assert third.success and third.verification.ok and third.stages[0].name == "warm phases 0"
    assert nlp.SOLVER_CACHE.hits > hits  # the warm solve found the neighbour's NLP
    assert third.stages[0].intervals == second.stages[0].intervals


def test_a_single_phase_result_gives_no_meshes():
    from esail_ocp.mintime.problem import Collocation

    single = solve_min_time(EARTH_MARS, Collocation(refine_structure=False, max_refinements=0, intervals=20))
    assert neighbour_meshes(single, single.arcs) is None
