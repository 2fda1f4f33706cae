"""The type hints of the public API are usable: mypy passes on tests/typing/public_api.py.

The package ships ``py.typed`` (PEP 561), so a user's type checker reads these hints.  The check
is skipped when mypy is not installed (it is in the ``test`` extra).
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_py_typed_is_shipped():
    assert importlib.resources.files("esail_ocp").joinpath("py.typed").is_file()


def test_mypy_passes_on_the_public_api():
    api = pytest.importorskip("mypy.api")
    stdout, stderr, status = api.run([
        "--config-file", str(ROOT / "pyproject.toml"),
        "--no-incremental",
        "--cache-dir", "/dev/null",
        str(ROOT / "tests" / "typing" / "public_api.py"),
    ])
    assert status == 0, stdout + stderr
