"""Write the API reference pages from the package itself, before Sphinx reads the sources.

Nothing here lists a name of the package.  Every module is found by walking
:mod:`esail_ocp` (:func:`pkgutil.walk_packages`); its public names are its
``__all__`` or, when it has none, every function, class and top-level constant it
defines that does not start with an underscore.  Each name is documented once,
on the page of the module that defines it; a wing's page (a subpackage) lists
the names its ``__all__`` re-exports with links to those pages, so that a
name that moves between modules moves in the reference too.

The pages go to ``docs/api/generated/`` (not committed; rewritten on every build).
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import re
import sys
import textwrap
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType

PACKAGE = "esail_ocp"
# Reading order of the wings, lowest first (the order of the package docstring); a wing not named here
# is appended, so a new subpackage shows up without an edit.
ORDER = ["constants", "validation", "dynamics", "collocation", "mintime", "studies", "analysis", "paper", "cli",
         "problems"]
MAPPED = [f"{PACKAGE}.problems"]  # installed from the top-level problems/ folder (pyproject's package-dir)
SKIP = {f"{PACKAGE}.__main__"}  # runs the command line when imported


@dataclass
class ModulePage:
    """The public names of one module, by kind."""

    name: str
    module: ModuleType
    is_package: bool
    functions: list[str] = field(default_factory=list)
    classes: list[str] = field(default_factory=list)
    exceptions: list[str] = field(default_factory=list)
    data: list[str] = field(default_factory=list)
    reexports: list[tuple[str, str]] = field(default_factory=list)  # (name, canonical full name)
    submodules: list[str] = field(default_factory=list)


def _assigned_names(module: ModuleType) -> set[str]:
    """Names bound by a top-level assignment in the module's own source."""
    try:
        tree = ast.parse(inspect.getsource(module))
    except (OSError, TypeError):
        return set()
    names: set[str] = set()
    for node in tree.body:
        targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(
            node, (ast.AnnAssign, ast.AugAssign)) else []
        for target in targets:
            for sub in ast.walk(target):
                if isinstance(sub, ast.Name):
                    names.add(sub.id)
    return names


def public_names(module: ModuleType) -> list[str]:
    """The module's ``__all__``, or its own public functions, classes and constants in source order."""
    if hasattr(module, "__all__"):
        return [n for n in module.__all__ if n != "__version__"]
    assigned = _assigned_names(module)
    names = []
    for name, value in vars(module).items():
        if name.startswith("_") or inspect.ismodule(value):
            continue
        if inspect.isclass(value) or inspect.isroutine(value):
            if getattr(value, "__module__", None) == module.__name__:
                names.append(name)
        elif name in assigned:
            names.append(name)
    return names


def walk_modules() -> list[str]:
    """Every importable module of the package, the package first."""
    names = [PACKAGE]
    for root in (PACKAGE, *MAPPED):
        package = importlib.import_module(root)
        names += [root] if root != PACKAGE else []
        for info in pkgutil.walk_packages(package.__path__, root + "."):
            if info.name not in SKIP and not info.name.rsplit(".", 1)[-1].startswith("_"):
                names.append(info.name)
    return names


def _defined_here(module: ModuleType, name: str, value: object) -> bool:
    if inspect.isclass(value) or inspect.isroutine(value):
        return getattr(value, "__module__", None) == module.__name__
    return name in _assigned_names(module)


def collect() -> dict[str, ModulePage]:
    """One :class:`ModulePage` per module, names sorted into kinds."""
    pages: dict[str, ModulePage] = {}
    for modname in walk_modules():
        module = importlib.import_module(modname)
        page = ModulePage(modname, module, hasattr(module, "__path__"))
        for name in public_names(module):
            value = getattr(module, name)
            if not _defined_here(module, name, value):
                if inspect.isclass(value) or inspect.isroutine(value):
                    page.reexports.append((name, f"{value.__module__}.{value.__qualname__}"))
                continue
            if inspect.isclass(value) and issubclass(value, BaseException):
                page.exceptions.append(name)
            elif inspect.isclass(value):
                page.classes.append(name)
            elif inspect.isroutine(value):
                page.functions.append(name)
            else:
                page.data.append(name)
        pages[modname] = page
    for modname, page in pages.items():
        if page.is_package:
            prefix = modname + "."
            page.submodules = [m for m in pages if m.startswith(prefix) and "." not in m[len(prefix):]]
    return pages


def _documented(pages: dict[str, ModulePage]) -> set[str]:
    out = set()
    for page in pages.values():
        for name in page.functions + page.classes + page.exceptions + page.data:
            out.add(f"{page.name}.{name}")
    return out


def _heading(text: str, char: str = "=") -> str:
    return f"{text}\n{char * len(text)}\n"


def _resolve(dotted: str) -> object:
    """The object a dotted name points to (module, then attributes)."""
    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for attr in parts[i:]:
            obj = getattr(obj, attr)
        return obj
    raise ImportError(dotted)


def first_paragraph(obj: object) -> str:
    """The first paragraph of a docstring, on one line ('' if there is none)."""
    doc = inspect.getdoc(obj) or ""
    return " ".join(doc.strip().split("\n\n", 1)[0].split())


_ROLE = re.compile(r":(py:)?(func|class|meth|attr|obj|data|exc|mod):`(~?)([A-Za-z_][\w.]*)`")


def _absolute_roles(text: str, obj: object) -> str:
    """Relative cross-references of a docstring made absolute, since a summary table sits on another page."""
    home = obj.__name__ if inspect.ismodule(obj) else getattr(obj, "__module__", None)
    if not home:
        return text

    def absolute(match: re.Match) -> str:
        prefix, role, tilde, target = match.groups()
        if target.startswith(PACKAGE) or "." in target and target.split(".")[0] in sys.modules:
            return match.group(0)
        return f":{prefix or ''}{role}:`{tilde or '~'}{home}.{target}`"

    return _ROLE.sub(absolute, text)


def _summary(items: list[str], current: str | None = None) -> str:
    """A table of links with the first paragraph of each docstring.

    Written here rather than with ``autosummary``, whose first-sentence cut splits at any ". " (inside a
    literal too); a paragraph is what the docstring's author wrote as the summary.
    """
    if not items:
        return ""
    rows = []
    for item in items:
        full = item.lstrip("~")
        dotted = f"{current}.{full}" if current else full
        obj = _resolve(dotted)
        role = "mod" if inspect.ismodule(obj) else "obj"
        label = f":py:{role}:`~{dotted}`" if item.startswith("~") or current else f":py:{role}:`{dotted}`"
        text = _absolute_roles(escape_plain_text(first_paragraph(obj)), obj) or " "
        rows.append(f"   * - {label}\n     - {text}")
    return ".. list-table::\n   :widths: 30 70\n   :class: api-summary\n\n" + "\n".join(rows) + "\n"


def _simple_value(value: object) -> bool:
    return isinstance(value, (int, float, str, bool)) or (
        isinstance(value, tuple) and len(value) <= 8 and all(isinstance(v, (int, float, str)) for v in value))


def render(page: ModulePage, pages: dict[str, ModulePage], documented: set[str]) -> str:
    """The reStructuredText of one module page."""
    title = page.name
    parts = [f".. _api-{page.name}:\n", _heading(title), f".. automodule:: {page.name}\n   :no-members:\n"]
    if page.reexports:
        parts.append(".. currentmodule:: None\n")
        targets = [f"~{full}" if full in documented else full for _, full in page.reexports]
        parts.append(_heading("Public names", "-"))
        parts.append(f"Importable as ``from {page.name} import ...``; each is documented in the module that "
                     "defines it.\n")
        parts.append(_summary(targets))
    own = page.functions + page.classes + page.exceptions + page.data
    if own:
        parts.append(_heading("Summary", "-"))
        parts.append(_summary(own, current=page.name))
    for label, names, directive in (("Functions", page.functions, "autofunction"),
                                    ("Classes", page.classes, "autoclass"),
                                    ("Exceptions", page.exceptions, "autoexception"),
                                    ("Constants", page.data, "autodata")):
        if not names:
            continue
        parts.append(_heading(label, "-"))
        for name in names:
            options = ""
            if directive in ("autoclass", "autoexception"):
                options = "   :members:\n   :member-order: bysource\n   :show-inheritance:\n"
            elif directive == "autodata" and not _simple_value(getattr(page.module, name)):
                options = "   :no-value:\n"
            parts.append(f".. {directive}:: {page.name}.{name}\n{options}")
    if page.submodules and page.name != PACKAGE:  # the package's wings are listed by index.rst
        parts.append(".. currentmodule:: None\n")
        parts.append(_heading("Modules", "-"))
        parts.append(_summary(page.submodules))
        parts.append(".. toctree::\n   :hidden:\n\n" + "\n".join(f"   {m}" for m in page.submodules) + "\n")
    return "\n".join(parts)


def _wing_key(modname: str) -> tuple[int, str]:
    short = modname.split(".")[1]
    return (ORDER.index(short) if short in ORDER else len(ORDER), modname)


def write_api(outdir: Path) -> list[str]:
    """Write every module page and ``index.rst`` into ``outdir``; return the module names written."""
    pages = collect()
    documented = _documented(pages)
    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    for modname, page in pages.items():
        text = render(page, pages, documented)
        path = outdir / f"{modname}.rst"
        if not path.exists() or path.read_text() != text:  # keep mtimes, so incremental builds stay incremental
            path.write_text(text)
        written.append(modname)
    for stale in outdir.glob("*.rst"):
        if stale.stem not in written and stale.stem != "index":
            stale.unlink()
    top = pages[PACKAGE]
    wings = sorted((m for m in pages if m.count(".") == 1), key=_wing_key)
    index = [
        ".. _api:\n",
        _heading("API reference"),
        textwrap.dedent("""\
            Generated from the docstrings of the installed package. Every public name of every module has an
            entry; the names a notebook user needs are re-exported by :mod:`esail_ocp` itself:
            """),
        _summary([f"~{full}" if full in documented else full for _, full in top.reexports]),
        "Units are SI (metres, seconds, radians) everywhere in the public API; the canonical units (AU, "
        "mu_sun = 1) exist only inside the model and the NLP.  The wings, in reading order (the lower ones "
        "first):\n",
        _summary(wings),
        ".. toctree::\n   :hidden:\n   :maxdepth: 2\n\n" + "\n".join(f"   {m}" for m in [PACKAGE, *wings]) + "\n",
    ]
    text = "\n".join(index)
    path = outdir / "index.rst"
    if not path.exists() or path.read_text() != text:
        path.write_text(text)
    return written


# The docstrings are written for ``help()`` as much as for Sphinx: ``|alpha|`` is an absolute value and
# ``*args`` a signature, not a substitution or emphasis.  Outside inline literals and roles they are escaped,
# so that they render as written.
_ABS = re.compile(r"(?<![\\\w`|])\|(?=[^\s|])([^|`\n]*?[^\s|\\])\|(?![\w`|])")
_STARS = re.compile(r"(?<![\\\w*`])(\*{1,2})(?=[A-Za-z_])(?=\w+\b(?!\*))")
_LITERAL = re.compile(r"(``.+?``|:[\w:]+:`[^`]+`|`[^`]+`_?)")


def escape_plain_text(line: str) -> str:
    """``line`` with ``|x|`` and ``*args`` escaped outside literals and roles (a table border is left alone)."""
    stripped = line.lstrip()
    if stripped.startswith(("| ", "+-", "+=")) or stripped == "|" or (stripped.startswith("|") and " | " in stripped):
        return line
    pieces = _LITERAL.split(line)
    for i in range(0, len(pieces), 2):
        pieces[i] = _STARS.sub(lambda m: "\\*" * len(m.group(1)), _ABS.sub(r"\\|\1\\|", pieces[i]))
    return "".join(pieces)


def _process_docstring(app, what, name, obj, options, lines) -> None:  # pragma: no cover - sphinx-build
    lines[:] = [escape_plain_text(line) for line in lines]


def _canonical(obj: object) -> str | None:
    if inspect.ismodule(obj):
        return obj.__name__
    module, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
    if isinstance(obj, property) and obj.fget is not None:
        module, qualname = obj.fget.__module__, obj.fget.__qualname__
    return f"{module}.{qualname}" if module and qualname else None


def _missing_reference(app, env, node, contnode):  # pragma: no cover - exercised by sphinx-build
    """Resolve a Python cross-reference through the object it names: ``esail_ocp.get_problem`` (a re-export)
    or ``MinTimeResult`` imported into another module point to the one page that documents them."""
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    candidates = [target]
    for context in (node.get("py:class"), node.get("py:module")):
        if context:
            candidates.append(f"{context}.{target}")
    if node.get("py:module") and node.get("py:class"):
        candidates.append(f"{node['py:module']}.{node['py:class']}.{target}")
    domain = env.get_domain("py")
    for candidate in candidates:
        if not candidate.startswith(PACKAGE + "."):
            continue
        try:
            canonical = _canonical(_resolve(candidate))
        except Exception:  # noqa: BLE001 - not an object of the package: leave it to Sphinx
            continue
        if canonical is None or canonical == candidate:
            continue
        new = node.deepcopy()
        new["reftarget"] = canonical
        resolved = domain.resolve_xref(env, node["refdoc"], app.builder, "obj", canonical, new, contnode)
        if resolved is not None:
            return resolved
    return None


def _builder_inited(app) -> None:  # pragma: no cover - exercised by sphinx-build
    write_api(Path(app.srcdir) / "api" / "generated")


def setup(app):  # pragma: no cover - exercised by sphinx-build
    app.connect("builder-inited", _builder_inited)
    app.connect("autodoc-process-docstring", _process_docstring, priority=600)  # after numpydoc (500)
    app.connect("missing-reference", _missing_reference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
