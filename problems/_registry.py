"""Look-up by name shared by the problem and study registries."""

from __future__ import annotations

from typing import TypeVar

T = TypeVar("T")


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
