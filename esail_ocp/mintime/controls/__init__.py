"""The thrust laws of the minimum-time problem, one module each, and their registry, written out below as
``scipy.optimize`` writes its ``METHODS``: a third law is one module beside :mod:`.ideal` and one line here."""

from __future__ import annotations

import functools

from esail_ocp.mintime.controls.base import ControlSet, Role, ThrustLaw
from esail_ocp.mintime.controls.huo2018 import Huo2018
from esail_ocp.mintime.controls.ideal import Ideal

__all__ = ["THRUST_LAWS", "DEFAULT_THRUST_LAW", "thrust_law", "control_set", "free_forms", "ControlSet", "Role",
           "ThrustLaw"]

THRUST_LAWS: dict[str, type[ThrustLaw]] = {
    "ideal": Ideal,
    "huo2018": Huo2018,
}
"""Thrust laws by name: the values of ``Transfer.thrust_model`` and ``esail-ocp solve --thrust-model``."""

DEFAULT_THRUST_LAW = "ideal"
"""The law of a :class:`~esail_ocp.mintime.problem.Transfer` that names none: the paper's Eq. (1)."""


def thrust_law(name: str, **parameters: float) -> ThrustLaw:
    """The law registered under ``name``, built with ``parameters`` (only the ones it takes).

    Raises
    ------
    ValueError
        For an unknown name (listing the known ones) or a parameter the law does not take (naming it).
    """
    try:
        cls = THRUST_LAWS[name]
    except (KeyError, TypeError):
        raise ValueError(f"thrust_model must be one of {tuple(THRUST_LAWS)}, got {name!r}") from None
    extra = sorted(set(parameters) - set(cls.parameters))
    if extra:
        takes = ", ".join(cls.parameters) or "no parameter"
        raise ValueError(f"thrust model {name!r} does not take {', '.join(extra)} (it takes {takes})")
    return cls(**parameters)


def control_set(name: str) -> ControlSet:
    """The control set called ``name`` in any law of :data:`THRUST_LAWS` (a stored result names its sets).

    Raises
    ------
    ValueError
        For an unknown name, listing the known ones.
    """
    sets = _sets()
    try:
        return sets[name]()
    except KeyError:
        raise ValueError(f"control set must be one of {tuple(sets)}, got {name!r}") from None


def free_forms() -> tuple[str, ...]:
    """The values ``Collocation.control_form`` takes: the free-throttle roles and every free-throttle set."""
    free = (name for name, cls in _sets().items() if cls.arc_kind is None)
    return tuple(dict.fromkeys((Role.FREE.value, Role.PITCH.value, *free)))


def _sets() -> dict[str, type[ControlSet]]:
    # keyed on the laws' sets as they are now (a test may add a law or a set), built once for each
    return _by_name(tuple(cls for law in THRUST_LAWS.values() for cls in law.control_sets()))


@functools.lru_cache(maxsize=4)
def _by_name(sets: tuple[type[ControlSet], ...]) -> dict[str, type[ControlSet]]:
    return {cls.name: cls for cls in sets}
