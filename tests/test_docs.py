"""The documentation cannot rot: every public name has a docstring, and the code blocks of the
README and of the user guide run.

The public names are those the API reference documents (``docs/_ext/esail_apigen.py`` finds them
by walking the package), so a name added without a docstring fails here before it shows up as an
empty entry on the site.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import sys
from pathlib import Path

import pytest

import esail_ocp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "docs" / "_ext"))

import esail_apigen  # noqa: E402

# Public names, outside the packages' __all__, that have no docstring yet: the lead documents them
# (or makes them private) and removes them from here.  A name not listed fails the test.
KNOWN_UNDOCUMENTED: set[str] = set()


def _packages() -> list[str]:
    names = ["esail_ocp", *esail_apigen.MAPPED]
    for info in pkgutil.walk_packages(esail_ocp.__path__, "esail_ocp."):
        if info.ispkg:
            names.append(info.name)
    return names


def _members_without_docstring(cls: type, qualname: str) -> list[str]:
    """Public methods and properties of ``cls`` (defined on it) without a docstring, inherited ones count."""
    out = []
    for name, value in vars(cls).items():
        if name.startswith("_"):
            continue
        if isinstance(value, (property, classmethod, staticmethod)) or inspect.isfunction(value):
            if not inspect.getdoc(getattr(cls, name)):
                out.append(f"{qualname}.{name}")
    return out


def _undocumented(obj: object, qualname: str) -> list[str]:
    if inspect.ismodule(obj) or inspect.isclass(obj) or inspect.isroutine(obj):
        missing = [] if inspect.getdoc(obj) else [qualname]
        if inspect.isclass(obj):
            missing += _members_without_docstring(obj, qualname)
        return missing
    return []  # data: documented on the module page by value


def test_every_package_all_name_has_a_docstring():
    """esail_ocp.__all__ and each subpackage's __all__: the names a user imports first."""
    missing = []
    for package_name in _packages():
        package = importlib.import_module(package_name)
        missing += [] if inspect.getdoc(package) else [package_name]
        for name in getattr(package, "__all__", ()):
            if name != "__version__":
                missing += _undocumented(getattr(package, name), f"{package_name}.{name}")
    assert not missing, f"public names without a docstring: {missing}"


def test_every_name_in_the_api_reference_has_a_docstring():
    """Every module and every public name that the API reference lists (each module's __all__, or its
    own public functions and classes)."""
    missing = []
    for module_name, page in esail_apigen.collect().items():
        missing += [] if inspect.getdoc(page.module) else [module_name]
        for name in page.functions + page.classes + page.exceptions:
            missing += _undocumented(getattr(page.module, name), f"{module_name}.{name}")
    new = sorted(set(missing) - KNOWN_UNDOCUMENTED)
    assert not new, f"public names without a docstring: {new}"


def test_the_api_reference_lists_every_package_all_name():
    """A name exported by a package's __all__ is documented on some module page."""
    pages = esail_apigen.collect()
    documented = {f"{p.name}.{n}" for p in pages.values() for n in p.functions + p.classes + p.exceptions + p.data}
    lost = []
    for page in pages.values():
        for name, canonical in page.reexports:
            if canonical not in documented:
                lost.append(f"{page.name}.{name} -> {canonical}")
    assert not lost, f"re-exported names without an API entry: {lost}"


# -- code blocks ---------------------------------------------------------------------------------------

def readme_blocks() -> list[str]:
    """The ```python blocks of README.md."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def rst_blocks(path: Path) -> list[str]:
    """The ``.. code-block:: python`` blocks of a reStructuredText file, dedented."""
    lines = path.read_text(encoding="utf-8").splitlines()
    blocks, i = [], 0
    while i < len(lines):
        if lines[i].strip() == ".. code-block:: python":
            i += 1
            body = []
            while i < len(lines) and (not lines[i].strip() or lines[i].startswith((" ", "\t"))):
                body.append(lines[i])
                i += 1
            indent = min(len(s) - len(s.lstrip()) for s in body if s.strip())
            blocks.append("\n".join(s[indent:] for s in body).strip() + "\n")
        else:
            i += 1
    return blocks


GUIDE_FILES = sorted((ROOT / "docs").glob("*.rst")) + sorted((ROOT / "docs" / "guide").glob("*.rst"))


def test_the_readme_and_the_guide_have_code_blocks():
    assert len(readme_blocks()) >= 2
    assert sum(len(rst_blocks(p)) for p in GUIDE_FILES) >= 3


def _run(code: str, label: str, namespace: dict) -> None:
    exec(compile(code, label, "exec"), namespace)  # noqa: S102 - the documentation's own examples


@pytest.mark.parametrize("index", range(len(readme_blocks())))
def test_readme_code_block_runs(index, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # the blocks write files (result.save)
    _run(readme_blocks()[index], f"README.md, python block {index + 1}", {"__name__": "__readme__"})
    assert capsys.readouterr().out  # each block prints what it shows


@pytest.mark.parametrize("path", [p for p in GUIDE_FILES if rst_blocks(p)], ids=lambda p: p.name)
def test_guide_code_blocks_run(path, tmp_path, monkeypatch):
    """The blocks of one page run in order in one namespace, as a reader pastes them."""
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": "__guide__"}
    for i, code in enumerate(rst_blocks(path)):
        _run(code, f"{path.name}, python block {i + 1}", namespace)
