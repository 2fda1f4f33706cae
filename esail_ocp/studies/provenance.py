"""Which solver produced a stored case: a hash of its source, so that a resumed study sees old records.

A case record carries ``solver_source_hash``, the sha256 of the source text of
the modules that make the case solver.  For the Ipopt solver
(:class:`esail_ocp.studies.run.MinTimeSolver`) these are every module of
:mod:`esail_ocp.mintime`, :mod:`esail_ocp.collocation` and
:mod:`esail_ocp.dynamics`; any other ``solve_case`` names its modules in a
``source_modules`` attribute or is hashed by the module it is defined in.
The hash covers the text, comments included: it says "this exact code",
not "these exact numbers".
"""

from __future__ import annotations

import hashlib
import importlib
from functools import cache
from pathlib import Path
from typing import Any

__all__ = ["module_source_hash", "solver_source_hash", "solver_source_modules"]


def _source_files(module_name: str) -> list[tuple[str, Path]]:
    """``(name relative to the hashed root, file)`` of a module, or of every ``.py`` file of a package."""
    module = importlib.import_module(module_name)
    origin = getattr(module, "__file__", None)
    if origin is None:
        return []
    origin = Path(origin)
    if hasattr(module, "__path__"):  # a package: all its source files, sub-packages included
        root = origin.parent
        return sorted((f"{module_name}/{p.relative_to(root).as_posix()}", p) for p in root.rglob("*.py"))
    return [(module_name, origin)] if origin.suffix == ".py" else []


@cache
def module_source_hash(module_names: tuple[str, ...]) -> str:
    """sha256 (hex) over the source text of the named modules and packages; computed once per process.

    Files are hashed in name order with their path relative to the hashed
    package, so that the hash depends on the code only, not on where it is
    installed.  A module without a source file contributes its name only.
    """
    digest = hashlib.sha256()
    for name in sorted(module_names):
        digest.update(f"module {name}\0".encode())
        for relative, path in _source_files(name):
            digest.update(f"{relative}\0".encode())
            digest.update(path.read_bytes())
            digest.update(b"\0")
    return digest.hexdigest()


def solver_source_modules(solver: Any) -> tuple[str, ...]:
    """The modules whose source makes ``solver``: its ``source_modules``, else the module defining it."""
    declared = getattr(solver, "source_modules", None)
    if declared:
        return tuple(declared)
    module = getattr(solver, "__module__", None) or type(solver).__module__
    return (module,)


def solver_source_hash(solver: Any) -> str:
    """sha256 (hex) of the source of a case solver (see :func:`solver_source_modules`)."""
    return module_source_hash(solver_source_modules(solver))
