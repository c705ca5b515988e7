"""The parts of luxkit's documentation that are generated from the code, so they cannot drift.

Sphinx runs :func:`generate` before it reads the sources (``builder-inited``); the pages it
writes are not kept in git (``docs/.gitignore``):

- ``reference/api/*.rst``: one page per public package or top-level module of :mod:`luxkit`, found by
  walking the package (a new module or package appears by itself). Each public name is
  documented once, at the shortest path a user imports it from (``luxkit.read`` before
  ``luxkit.formats.read``); the other places list it as a link.
- ``reference/cli/*.rst``: one page per command of the typer app (:data:`cli.main.COMMAND_MODULES`),
  its usage, help and every option read from the typer command (sphinx-click cannot read
  typer 0.29's commands: typer carries its own copy of click); a new command or option
  appears by itself.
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
import re
import sys
import types
from pathlib import Path

from docutils import nodes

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


def undocumented_public_names(methods: str = "all") -> list[str]:
    """Public modules, functions and classes without a docstring of their own, and the
    public methods and properties of public classes without one: what
    ``tests/test_docs.py`` refuses. ``methods``: ``"all"`` (every public class's),
    ``"top"`` (only the classes of the ``luxkit`` namespace) or ``"none"``."""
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
            if kind == "class" and (methods == "all" or methods == "top" and
                                    modname == "luxkit"):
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
        lines += [f".. automodule:: {modname}", "   :no-members:"]
        lines += ["   :no-index:", ""] if _shadowed(modname) else [""]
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


def _shadowed(modname: str) -> bool:
    """Whether the module's full name is also a function's or class's (``luxkit.catalog``,
    the function, hides the module ``luxkit.catalog``): the module then gets no index entry
    and links to it go to its page (:func:`_resolve_short_name`)."""
    parent, _, last = modname.rpartition(".")
    return bool(parent) and not inspect.ismodule(getattr(importlib.import_module(parent),
                                                         last, None))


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
    """The commands of ``luxkit`` by name."""
    return dict(cli_group().commands)


def _rst_text(text: str) -> str:
    """Help text as reStructuredText paragraphs: markup characters escaped, ````code````
    kept as code."""
    import re

    text = text.replace("\b", "").replace("\\[", "[")  # rich markup: \[ is a bracket
    paragraphs = [" ".join(line.strip() for line in block.splitlines() if line.strip())
                  for block in re.split(r"\n\s*\n", text)]
    return "\n\n".join(_escaped(p) for p in paragraphs if p)


def _escaped(paragraph: str) -> str:
    """reStructuredText markup characters of a paragraph escaped outside its ````literal````
    pairs (the help texts' own code, kept as code); an '@' and a '://' too, else docutils
    links FILE@x=DEG as an e-mail address and tcp://HOST:PORT as a web address."""
    import re

    pieces = re.split(r"(``.+?``)", paragraph)
    return "".join(piece if k % 2 else re.sub(r"[`\\*|_\[\]<>@]|:(?=//)",
                                              lambda m: "\\" + m.group(0), piece)
                   for k, piece in enumerate(pieces))


def _indented(help_text: str) -> str:
    return "   " + (_rst_text(help_text) or "(no help text)").replace("\n", "\n   ")


def command_page(name: str, command) -> str:
    """The reStructuredText of ``luxkit NAME``'s page: its usage, help text, arguments and
    every option with its help (from the typer app, as ``luxkit NAME --help`` prints
    them); each option is a ``.. option::`` of the program ``luxkit NAME``."""
    from typer import _click as click

    ctx = click.Context(command, info_name=f"luxkit {name}")
    title = f"``luxkit {name}``"
    lines = [title, "=" * len(title), "", ".. code-block:: text", "",
             "   " + command.get_usage(ctx), "", _rst_text(command.help or ""), "",
             f".. program:: luxkit {name}", ""]
    arguments = [p for p in command.params if not getattr(p, "opts", [""])[0].startswith("-")]
    options = [p for p in command.params if p not in arguments and not getattr(p, "hidden",
                                                                              False)]
    if arguments:
        lines += ["Arguments", "---------", ""]
        for param in arguments:
            record = param.get_help_record(ctx)
            head, help_text = record if record else (param.name.upper(), "")
            lines += [f"``{head}``", _indented(help_text), ""]
    if options:
        lines += ["Options", "-------", ""]
        for param in options:
            head, help_text = param.get_help_record(ctx)
            lines += [f".. option:: {head}", "", _indented(help_text), ""]
    return "\n".join(lines) + "\n"


def write_cli(out: Path) -> list[str]:
    out.mkdir(parents=True, exist_ok=True)
    commands = cli_commands()
    names = sorted(commands)
    for name in names:
        _write(out / f"{name}.rst", command_page(name, commands[name]))
    group = cli_group()
    index = ["Command line", "============", "",
             "Every command and option of ``luxkit``, generated from the typer app (the "
             "``--help`` text of each option). The conventions every command shares "
             "(``-q``, ``--json``, exit codes, ``-`` for standard input and output) are in "
             ":doc:`/guides/cli-conventions`; the keys of each command's ``--json`` document "
             "are in :doc:`/reference/json`.", "",
             "``luxkit``: " + _rst_text((group.help or "").strip()), "",
             ".. toctree::", "   :maxdepth: 1", ""]
    index += [f"   {name}" for name in names]
    _write(out / "index.rst", "\n".join(index) + "\n")
    return names


def missing_cli_options(pages: Path) -> list[str]:
    """Every option and argument of every ``luxkit`` command that the CLI reference pages
    in ``pages`` (as :func:`write_cli` writes them) do not show: what ``tests/test_docs.py``
    refuses."""
    missing = []
    for name, command in sorted(cli_commands().items()):
        page = pages / f"{name}.rst"
        text = page.read_text(encoding="utf-8") if page.exists() else ""
        if not text:
            missing.append(f"luxkit {name} (no page)")
            continue
        shown = {line.split("::", 1)[1].strip() for line in text.splitlines()
                 if line.startswith(".. option::")}
        shown_opts = {word for head in shown for word in head.replace(",", " ").split()
                      if word.startswith("-")}
        for param in command.params:
            opts = list(getattr(param, "opts", [])) + list(getattr(param, "secondary_opts", []))
            if getattr(param, "hidden", False):
                continue
            if opts and opts[0].startswith("-"):
                missing += [f"luxkit {name} {o}" for o in opts if o not in shown_opts]
            else:
                from typer import _click as click

                record = param.get_help_record(click.Context(command, info_name=name))
                if f"``{record[0] if record else param.name.upper()}``" not in text:
                    missing.append(f"luxkit {name} {param.name.upper()} (argument)")
    return missing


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


# -- docstrings and cross-references ----------------------------------------------------------

_CONSTANT_DOCS: dict[int, list[str]] = {}


def constant_docs() -> dict[int, list[str]]:
    """The ``#:`` comment of every module-level constant of luxkit (private modules too), by
    the object's identity: a constant re-exported by a package (``luxkit.FLUX_METHODS``) keeps
    the comment written where it is defined."""
    if _CONSTANT_DOCS:
        return _CONSTANT_DOCS
    import luxkit
    from sphinx.pycode import ModuleAnalyzer

    names = ["luxkit"] + [i.name for i in pkgutil.walk_packages(luxkit.__path__, "luxkit.")]
    for modname in names:
        module = importlib.import_module(modname)
        try:
            docs = ModuleAnalyzer.for_module(modname).find_attr_docs()
        except Exception:  # noqa: BLE001 - a module without source has no comments
            continue
        for (scope, name), lines in docs.items():
            obj = getattr(module, name, None)
            if scope == "" and _identity(obj) is not None:
                _CONSTANT_DOCS.setdefault(id(obj), list(lines))
    return _CONSTANT_DOCS


_BEFORE_NAPOLEON: dict[int, list[str]] = {}


def _constant_docstring(app, what, name, obj, options, lines) -> None:
    """Before napoleon: a constant documented away from its ``#:`` comment gets that
    comment, not the docstring of its type (``dict``'s, ``tuple``'s); the lines are kept
    for :func:`_undo_inline_type`."""
    if what not in ("data", "attribute", "property"):
        return
    type_doc = (inspect.getdoc(type(obj)) or "").strip()
    if what != "property" and lines and "\n".join(lines).strip() == type_doc:
        lines[:] = constant_docs().get(id(obj), [])
    _BEFORE_NAPOLEON[id(lines)] = list(lines)


def _split_attribute_groups(app, what, name, obj, options, lines) -> None:
    """Before napoleon: an ``Attributes`` entry naming several attributes (``normals,
    centroids : (n, 3) float``) becomes one entry per attribute with the same type and
    description (napoleon reads such a line as one odd name)."""
    import re

    if what != "class" or "Attributes" not in lines:
        return
    out, in_section, k = [], False, 0
    while k < len(lines):
        line = lines[k]
        if line.strip() and not line[:1].isspace() and k + 1 < len(lines) and \
                set(lines[k + 1].strip()) == {"-"}:
            in_section = line.strip() == "Attributes"
        group = re.match(r"^(\s*)([A-Za-z_]\w*(?:, [A-Za-z_]\w*)+) : (.*)$", line)
        if not (in_section and group):
            out.append(line)
            k += 1
            continue
        indent, names, kind = group.groups()
        k += 1
        body = []
        while k < len(lines) and (not lines[k].strip() and k + 1 < len(lines) and
                                  lines[k + 1].startswith(indent + " ") or
                                  lines[k].startswith(indent + " ")):
            body.append(lines[k])
            k += 1
        for one in names.split(", "):
            out += [f"{indent}{one} : {kind}"] + body
    lines[:] = out


def _undo_inline_type(app, what, name, obj, options, lines) -> None:
    """After napoleon: a constant's or property's docstring whose first line reads ``text:
    more`` was taken as ``type: description``; such docstrings are prose, so they are kept
    as written."""
    before = _BEFORE_NAPOLEON.pop(id(lines), None)
    if not before:
        return
    head = next((line for line in before if line.strip()), "")
    typed = [line[len(":type: "):] for line in lines if line.startswith(":type: ")]
    if typed and head.strip().startswith(typed[-1].strip()):
        lines[:] = before


def _py_objects(env) -> dict[str, tuple[str, str]]:
    """Every documented Python object and module: full name -> (document, anchor)."""
    domain = env.get_domain("py")
    found = {name: (entry.docname, entry.node_id) for name, entry in domain.objects.items()}
    for name, entry in domain.modules.items():
        found.setdefault(name, (entry.docname, entry.node_id))
    return found


def _module_page(target: str) -> str | None:
    """The API page of a public luxkit module (for a module documented without an index
    entry because a function of the same full name has it: ``luxkit.catalog``)."""
    if target in public_modules():
        return f"reference/api/{page_of(target)}"
    return None


def _candidates(objects, target: str) -> list[str]:
    """The documented names ``target`` may mean: those ending with it, else with its
    shorter tails (``luxkit.scene.Scene.compute`` documented as ``luxkit.Scene.compute``)."""
    parts = target.split(".")
    shortest = 2 if len(parts) > 1 and parts[-2][:1].isupper() else 1  # Class.attr
    for k in range(len(parts) - shortest + 1):
        tail = ".".join(parts[k:])
        found = [n for n in objects if n == tail or n.endswith("." + tail)]
        if found:
            return found
    return []


def _documented_holder(objects, target: str, bases: list[str]) -> tuple[str | None, bool]:
    """For a name the reference does not list (a dataclass field, an undocumented constant
    or helper), ``(holder, private)``: the nearest documented class or module that holds
    it, and whether its full name has a private part. The name is looked up as Python does,
    from each of ``bases`` (the referring module and class) or as a full name."""
    for base in [b for b in bases if b] + [""]:
        full = f"{base}.{target}" if base else target
        parts = full.split(".")
        if not _exists(parts):
            continue
        private = any(part.startswith("_") for part in parts)
        for k in range(len(parts) - 1, 0, -1):
            parent = ".".join(parts[:k])
            if parent in objects:
                return parent, private
            if parts[k - 1][:1].isupper():  # a class documented under a shorter path
                found = _candidates(objects, parts[k - 1])
                if found:
                    return min(found, key=len), private
        return None, private
    return None, False


def _source_object(node) -> str:
    """The full name of the object whose docstring holds the reference (from the node's
    source, ``.../parse.py:docstring of luxkit.scene.parse.parse_scene``), else ""."""
    source = node.source or ""
    return source.rpartition("docstring of ")[2] if "docstring of " in source else ""


def _exists(parts: list[str]) -> bool:
    """Whether ``a.b.c`` names something importable (a module, then attributes; a
    dataclass field counts through the class's annotations)."""
    for k in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        for name in parts[k:]:
            fields = getattr(obj, "__dataclass_fields__", {})
            if name in fields and not hasattr(obj, name):
                obj = None
                continue
            if obj is None or not hasattr(obj, name):
                return False
            obj = getattr(obj, name)
        return True
    return False


def _resolve_short_name(app, env, node, contnode):
    """Resolve a docstring's short or relative name (``:func:`light_profile``` in
    :mod:`luxkit.texture`) to the documented luxkit object it names: the one whose full name
    ends with it, nearest the referring module; unresolved names stay warnings."""
    from sphinx.util.nodes import make_refnode

    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"].lstrip("~.")
    type_text = node.get("refspecific") and isinstance(contnode, nodes.emphasis)
    private = any(part.startswith("_") for part in target.split("."))
    objects = _py_objects(env)
    module = node.get("py:module") or ""
    cls = node.get("py:class") or ""
    context = f"{module}.{cls}" if cls else module
    candidates = _candidates(objects, target)
    if not candidates:
        page = _module_page(target)
        if page is not None:
            return make_refnode(app.builder, node["refdoc"], page, "", contnode, target)
        owner = _source_object(node).split(".")
        bases = [context, module] + [".".join(owner[:k]) for k in range(len(owner), 0, -1)]
        holder, private_holder = _documented_holder(objects, target, bases)
        if holder is not None and not type_text and not private_holder and not private:
            docname, anchor = objects[holder]
            return make_refnode(app.builder, node["refdoc"], docname, anchor, contnode, holder)
        # a word of a numpydoc type ("(n, 3) float") or a private name (which the API
        # reference leaves out by design) is shown as written, without a link
        return contnode if type_text or private or private_holder else None

    def nearness(full: str) -> tuple[int, int]:
        shared = 0
        for a, b in zip(full.split("."), context.split(".")):
            if a != b:
                break
            shared += 1
        return shared, -len(full)

    best = max(candidates, key=nearness)
    docname, anchor = objects[best]
    return make_refnode(app.builder, node["refdoc"], docname, anchor, contnode, best)


def _skip_field_alias(app, what, name, obj, skip, options) -> bool | None:
    """Leave out a NamedTuple's field getters, whose only docstring is the generated "Alias
    for field number N" (a page of them says nothing; the class docstring describes the
    fields)."""
    doc = getattr(obj, "__doc__", None) or ""
    return True if FIELD_ALIAS.fullmatch(doc.strip()) else None


#: The docstring Python gives a NamedTuple's field getter.
FIELD_ALIAS = re.compile(r"Alias for field number \d+")

#: The sections of a numpydoc docstring whose entries start with names.
NAMED_SECTIONS = ("Parameters", "Other Parameters", "Attributes")


def misparsed_parameters() -> list[str]:
    """Public functions and classes (and their methods) whose Parameters / Attributes
    section holds a line at the entries' indent that is not ``name : type`` nor ``name``
    (prose or a doctest after the last entry, which the API page shows as parameters in
    bold): ``where: the line``."""
    found = []
    for modname in public_modules():
        module = importlib.import_module(modname)
        for name, kind, elsewhere in _rows_of(modname):
            if elsewhere is not None or kind not in ("function", "class", "exception"):
                continue
            obj = getattr(module, name)
            members = [(name, obj)]
            if kind == "class":
                members += [(f"{name}.{m}", getattr(v, "fget", v)) for m, v in vars(obj).items()
                            if not m.startswith("_") and callable(getattr(v, "fget", v))]
            for where, member in members:
                found += [f"{modname}.{where}: {line}" for line in _bad_entries(
                    inspect.getdoc(member) or "")]
    return found


def _bad_entries(doc: str) -> list[str]:
    lines = doc.splitlines()
    bad, section = [], None
    for k, line in enumerate(lines):
        underline = k + 1 < len(lines) and re.fullmatch(r"-{3,}", lines[k + 1].strip())
        if underline and line.strip():
            section = line.strip()
        elif section in NAMED_SECTIONS and line and not line[0].isspace() \
                and not re.fullmatch(r"-{3,}", line) \
                and not re.fullmatch(r"[\w*]+(, [\w*]+)*( :.*)?", line):
            bad.append(line)
    return bad


def setup(app):
    app.connect("builder-inited", generate)
    app.connect("autodoc-skip-member", _skip_field_alias)
    app.connect("autodoc-process-docstring", _constant_docstring, priority=400)
    app.connect("autodoc-process-docstring", _split_attribute_groups, priority=400)
    app.connect("autodoc-process-docstring", _undo_inline_type, priority=600)
    app.connect("missing-reference", _resolve_short_name)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
