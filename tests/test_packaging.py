"""The package list of ``pyproject.toml`` names every package folder, ``problems/`` among them."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

if sys.version_info < (3, 11):
    pytest.skip("tomllib is Python 3.11+", allow_module_level=True)

import tomllib  # noqa: E402


def test_every_package_folder_is_installed():
    setuptools = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    folders = {".".join(p.parent.relative_to(REPO).parts) for p in (REPO / "esail_ocp").rglob("__init__.py")}
    folders |= {"esail_ocp.problems." + ".".join(p.parent.relative_to(REPO / "problems").parts)
                for p in (REPO / "problems").rglob("__init__.py") if p.parent != REPO / "problems"}
    assert set(setuptools["packages"]) == folders | {"esail_ocp.problems"}
    assert setuptools["package-dir"] == {"esail_ocp.problems": "problems"}
    assert not (REPO / "esail_ocp" / "problems").exists()  # no link: the packaging maps the folder

