"""Named problems and studies, found by name.

The library does not import the named problems (``problems/`` at the top of
the repository, installed as :mod:`esail_ocp.problems`): they are found
through the entry points of the groups ``esail_ocp.problems`` (a ``dict`` of
:class:`~esail_ocp.mintime.problem.Transfer` by name) and ``esail_ocp.studies``
(a ``dict`` of :class:`~esail_ocp.studies.definition.Study` by name), so that
another installed package can add its own.  The shipped ones are declared in
``pyproject.toml``.
"""

from __future__ import annotations

from functools import cache
from importlib import import_module, metadata
from typing import Any, TypeVar

__all__ = ["lookup", "named_problems", "named_studies", "get_problem", "get_study"]

T = TypeVar("T")

# What the shipped package declares; used when the package's metadata is not installed (a bare checkout).
_BUILTIN = {
    "esail_ocp.problems": "esail_ocp.problems.transfers:PROBLEMS",
    "esail_ocp.studies": "esail_ocp.problems.studies:STUDIES",
}


def lookup(registry: dict[str, T], name: str, kind: str) -> T:
    """``registry[name]``, case-insensitive with ``_`` and ``-`` interchangeable.

    Raises
    ------
    ValueError
        If nothing has that name; the message lists the known names of this ``kind``.
    """
    key = str(name).strip().lower().replace("_", "-")
    try:
        return registry[key]
    except KeyError:
        plural = "studies" if kind == "study" else kind + "s"
        raise ValueError(f"unknown {kind} {name!r}; known {plural}: {', '.join(sorted(registry))}") from None


def _load(value: str) -> dict[str, Any]:
    module, _, attr = value.partition(":")
    return dict(getattr(import_module(module), attr))


@cache
def _entries(group: str) -> dict[str, Any]:
    found: dict[str, Any] = {}
    values = [ep.value for ep in metadata.entry_points(group=group)]
    for value in values or [_BUILTIN[group]]:
        found.update(_load(value))
    return found


def named_problems() -> dict[str, Any]:
    """Every named transfer, by name (a copy)."""
    return dict(_entries("esail_ocp.problems"))


def named_studies() -> dict[str, Any]:
    """Every named study, by name (a copy)."""
    return dict(_entries("esail_ocp.studies"))


def get_problem(name: str) -> Any:
    """The named :class:`~esail_ocp.mintime.problem.Transfer` (case-insensitive, ``_`` or ``-``).

    Raises
    ------
    ValueError
        If no problem has that name; the message lists the known names.
    """
    return lookup(_entries("esail_ocp.problems"), name, "problem")


def get_study(name: str) -> Any:
    """The named :class:`~esail_ocp.studies.definition.Study` (case-insensitive, ``_`` or ``-``).

    Raises
    ------
    ValueError
        If no study has that name; the message lists the known names.
    """
    return lookup(_entries("esail_ocp.studies"), name, "study")
