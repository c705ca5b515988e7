"""The parts of luxkit's documentation that are generated from the code, so they cannot drift.

Sphinx runs :func:`generate` before it reads the sources (``builder-inited``); the pages it
writes are not kept in git (``docs/.gitignore``):

- ``reference/api/*.rst``: one page per public package or top-level module of :mod:`luxkit`, found by
  walking the package (a new module or package appears by itself). Each public name is
  documented once, at the shortest path a user imports it from (``luxkit.read`` before
  ``luxkit.formats.read``); the other places list it as a link.
- ``reference/cli/*.rst``: one page per command of the typer app (:data:`cli.main.COMMAND_MODULES`),
  through sphinx-click; a new command appears by itself.
- ``_generated/scene_keys.md``: every key a scene file accepts (:data:`luxkit.scene.parse.SCENE_KEYS`),
  with the unit, default and meaning from :data:`scene_keys.DESCRIPTIONS`; a key the parser
  accepts that has no description stops the build.
- ``reference/json.md``: the ``--json`` keys of each command, listed from a run of the command on a
  sample (:data:`json_schema.SAMPLES`), with the unit read from the key's suffix.
- ``_generated/errors.md``: the error classes, the exit codes, the lint rules
  (:data:`luxkit.edit.rules.RULES`) and every repair the lenient readers make (read from the
  readers' source).

Import this module to get the same text without Sphinx (the tests do:
``tests/test_docs.py``).
"""

from __future__ import annotations

import importlib
import inspect
import os
import pkgutil
import sys
import types
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]
REPO = DOCS.parent
GENERATED = DOCS / "_generated"

if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))
if str(Path(__file__).parent) not in sys.path:
    sys.path.insert(0, str(Path(__file__).parent))
os.environ.setdefault("MPLBACKEND", "Agg")


# -- the public API --------------------------------------------------------------------------

def public_modules() -> list[str]:
    """Every module of luxkit whose dotted path has no private part, the package first."""
    import luxkit

    names = ["luxkit"]
    for info in pkgutil.walk_packages(luxkit.__path__, "luxkit."):
        if not any(part.startswith("_") for part in info.name.split(".")[1:]):
            names.append(info.name)
    return names


def page_of(module: str) -> str:
    """The API page a module is documented on: ``luxkit`` or its top-level part."""
    parts = module.split(".")
    return ".".join(parts[:2])


def exported_names(module: types.ModuleType) -> list[str]:
    """A module's public names: its ``__all__``, else the functions, classes and documented
    constants defined in it (in source order)."""
    names = getattr(module, "__all__", None)
    if names is not None:
        return list(names)
    out = []
    for name, obj in vars(module).items():
        if name.startswith("_") or inspect.ismodule(obj):
            continue
        if (inspect.isfunction(obj) or inspect.isclass(obj)) and \
                getattr(obj, "__module__", None) == module.__name__:
            out.append(name)
    return out + [n for n in documented_constants(module) if n not in out]


def documented_constants(module: types.ModuleType) -> list[str]:
    """The module-level names with a ``#:`` comment (Sphinx's documented data)."""
    try:
        source = inspect.getsource(module)
    except (OSError, TypeError):
        return []
    names, pending = [], False
    for line in source.splitlines():
        if line.startswith("#:"):
            pending = True
            continue
        if pending and line and not line[0].isspace():
            head = line.split("=", 1)[0].split(":", 1)[0].strip()
            if head.isidentifier() and not head.startswith("_") and "=" in line:
                names.append(head)
        pending = False if not line.startswith("#:") else pending
    return names


def _identity(obj) -> int | None:
    """What makes two names the same object (functions, classes, modules, containers);
    None for numbers and strings, which may be equal without being the same thing."""
    if isinstance(obj, (int, float, str, bytes, bool, type(None))):
        return None
    return id(obj)


def api_entries() -> dict[str, list[tuple[str, list[tuple[str, str, str | None]]]]]:
    """Per API page, its modules in order, each with ``(name, kind, elsewhere)`` rows:
    ``kind`` one of function/class/exception/data/module; ``elsewhere`` the full name
    where the same object is documented, or None where it is documented here."""
    modules = sorted(public_modules(), key=lambda m: (m.count("."), m))
    claimed: dict[int, str] = {}
    rows: dict[str, list[tuple[str, str, str | None]]] = {}
    for modname in modules:
        module = importlib.import_module(modname)
        items = []
        for name in exported_names(module):
            obj = getattr(module, name)
            full = f"{modname}.{name}"
            kind = _kind(obj)
            key = _identity(obj)
            if kind == "module":
                items.append((name, kind, obj.__name__))
                continue
            if key is not None and key in claimed:
                items.append((name, kind, claimed[key]))
                continue
            if key is not None:
                claimed[key] = full
            items.append((name, kind, None))
        rows[modname] = items
    pages: dict[str, list] = {}
    for modname in sorted(rows, key=lambda m: (m != page_of(m), m)):
        pages.setdefault(page_of(modname), []).append((modname, rows[modname]))
    return pages


def _kind(obj) -> str:
    if inspect.ismodule(obj):
        return "module"
    if inspect.isclass(obj):
        return "exception" if issubclass(obj, BaseException) else "class"
    if inspect.isfunction(obj) or inspect.isbuiltin(obj) or callable(obj) and \
            hasattr(obj, "__wrapped__"):
        return "function"
    return "data"


def undocumented_public_names() -> list[str]:
    """Public functions and classes (and their public methods) without a docstring: what
    ``tests/test_docs.py`` refuses."""
    missing = []
    for modname in public_modules():
        module = importlib.import_module(modname)
        if not (module.__doc__ or "").strip():
            missing.append(f"{modname} (module)")
        for name, kind, elsewhere in _rows_of(modname):
            if elsewhere is not None or kind not in ("function", "class", "exception"):
                continue
            obj = getattr(module, name)
            if not _own_doc(obj):
                missing.append(f"{modname}.{name}")
            if kind == "class":
                missing += [f"{modname}.{name}.{m}" for m in _undocumented_methods(obj)]
    return missing


def _rows_of(modname: str):
    for modules in api_entries().values():
        for name, rows in modules:
            if name == modname:
                return rows
    return []


def _own_doc(obj) -> bool:
    doc = obj.__doc__
    if not (doc or "").strip():
        return False
    if inspect.isclass(obj):
        inherited = [getattr(base, "__doc__", None) for base in obj.__mro__[1:]]
        auto = doc.startswith(f"{obj.__name__}(")  # the dataclass-generated signature
        return doc not in inherited and not auto
    return True


def _undocumented_methods(cls) -> list[str]:
    out = []
    for name, member in vars(cls).items():
        if name.startswith("_"):
            continue
        func = member.fget if isinstance(member, property) else \
            getattr(member, "__func__", member)
        if inspect.isfunction(func) and not (func.__doc__ or "").strip():
            out.append(name)
    return out


def api_page(page: str, modules) -> str:
    """The reStructuredText of one API page."""
    title = f"``{page}``"
    lines = [title, "=" * len(title), ""]
    for modname, rows in modules:
        if modname != page:
            head = f"``{modname}``"
            lines += [head, "-" * len(head), ""]
        lines += [f".. automodule:: {modname}", "   :no-members:", ""]
        here = [r for r in rows if r[2] is None]
        there = [r for r in rows if r[2] is not None]
        for name, kind, _ in here:
            lines += _directive(f"{modname}.{name}", kind)
        if there:
            links = ", ".join(
                f":py:mod:`{modname}.{name} <{target}>`" if kind == "module"
                else f":py:obj:`{name} <{target}>`" for name, kind, target in there)
            lines += [f".. rubric:: Also in ``{modname}``", "", links, ""]
    return "\n".join(lines) + "\n"


def _directive(full: str, kind: str) -> list[str]:
    if kind == "function":
        return [f".. autofunction:: {full}", ""]
    if kind in ("class", "exception"):
        return [f".. auto{kind}:: {full}", "   :members:", "   :exclude-members: count, index",
                ""]
    return [f".. autodata:: {full}", "   :no-value:", ""]


def write_api(out: Path) -> list[str]:
    out.mkdir(parents=True, exist_ok=True)
    pages = api_entries()
    for page, modules in pages.items():
        _write(out / f"{page}.rst", api_page(page, modules))
    index = ["Python API", "==========", "",
             "Every public name of luxkit, from its docstring. A name is documented once, at "
             "the shortest path it is imported from; the other modules that hold it link "
             "there.", "", ".. toctree::", "   :maxdepth: 1", ""]
    index += [f"   {page}" for page in sorted(pages, key=lambda p: (p != "luxkit", p))]
    _write(out / "index.rst", "\n".join(index) + "\n")
    return sorted(pages)


# -- the command line ----------------------------------------------------------------------

def cli_group():
    """The click group of the ``luxkit`` command, every command registered."""
    import typer

    from cli.main import app

    return typer.main.get_command(app)


def cli_commands() -> dict:
    """The commands of ``luxkit`` by name (sphinx-click documents each from here)."""
    return dict(cli_group().commands)


def __getattr__(name: str):
    """``cmd_NAME``: the click command of ``luxkit NAME`` (what the CLI pages point
    sphinx-click at)."""
    if name.startswith("cmd_"):
        commands = cli_commands()
        if name[4:] in commands:
            return commands[name[4:]]
    if name == "group":
        return cli_group()
    raise AttributeError(name)


def write_cli(out: Path) -> list[str]:
    out.mkdir(parents=True, exist_ok=True)
    names = sorted(cli_commands())
    for name in names:
        title = f"``luxkit {name}``"
        text = [title, "=" * len(title), "", f".. click:: luxkit_docs:cmd_{name}",
                "   :prog: luxkit " + name, ""]
        _write(out / f"{name}.rst", "\n".join(text) + "\n")
    group = cli_group()
    index = ["Command line", "============", "",
             "Every command and option of ``luxkit``, generated from the typer app (the "
             "``--help`` text of each option). The conventions every command shares "
             "(``-q``, ``--json``, exit codes, ``-`` for standard input and output) are in "
             ":doc:`/guides/cli-conventions`; the keys of each command's ``--json`` document "
             "are in :doc:`/reference/json`.", "",
             "``luxkit`` " + (group.help or "").strip(), "",
             ".. toctree::", "   :maxdepth: 1", ""]
    index += [f"   {name}" for name in names]
    _write(out / "index.rst", "\n".join(index) + "\n")
    return names


# -- writing ---------------------------------------------------------------------------------

def _write(path: Path, text: str) -> None:
    """Write only when the text changed (Sphinx then rereads only what changed)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def generate(app=None) -> None:
    """Write every generated page (``docs/reference/{api,cli,json.md}``,
    ``docs/_generated/``)."""
    import json_schema
    import reference_tables
    import scene_keys

    write_api(DOCS / "reference" / "api")
    write_cli(DOCS / "reference" / "cli")
    _write(GENERATED / "scene_keys.md", scene_keys.tables_markdown())
    _write(GENERATED / "errors.md", reference_tables.errors_markdown())
    json_schema.write_pages(DOCS / "reference", _write)


def setup(app):
    app.connect("builder-inited", generate)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
