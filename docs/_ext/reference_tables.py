"""The reference page of errors and warnings, read from the code.

- the error classes (every subclass of :class:`luxkit.LuxkitError` and
  :class:`luxkit.LuxkitWarning` in the package) with their docstrings' first line;
- the lint rules (:data:`luxkit.edit.rules.RULES`, the table ``luxkit lint --rules`` prints);
- every problem the file readers find, read from their source (the calls of the token
  reader's ``problem`` and ``warn``): what the strict reader stops at, and what the lenient
  reader does instead;
- every other warning luxkit raises (``warnings.warn(..., LuxkitWarning)``), by module.

A message's variable parts are shown as ``…``.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def _text(node) -> str | None:
    """The text of a message expression: literal parts kept, the rest ``…``."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.JoinedStr):
        parts = []
        for value in node.values:
            if isinstance(value, ast.Constant):
                parts.append(str(value.value))
            else:
                parts.append("…")
        return "".join(parts)
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        left, right = _text(node.left), _text(node.right)
        if left is None and right is None:
            return None
        return (left or "…") + (right or "…")
    if isinstance(node, ast.IfExp):
        a, b = _text(node.body), _text(node.orelse)
        if a is None and b is None:
            return None
        return f"{a or '…'} / {b or '…'}"
    return None


def _clean(text: str) -> str:
    text = " ".join(text.split())
    while "……" in text:
        text = text.replace("……", "…")
    return text.replace("|", "\\|").replace("`", "'")


def reader_problems(path: Path) -> list[tuple[int, str, str, str]]:
    """``(line, kind, message, repair)`` for each ``problem``/``warn`` call of a reader:
    kind ``problem`` (strict: an error; lenient: a repair and a warning) or ``notice``
    (a warning in both modes)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    rows = []
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                and node.func.attr in ("problem", "warn") and node.args):
            continue
        if isinstance(node.func.value, ast.Name) and node.func.value.id == "warnings":
            continue
        message = _text(node.args[0])
        if message is None or len(message.strip("… ")) < 4:
            continue
        repair = ""
        for kw in node.keywords:
            if kw.arg == "repair":
                repair = _text(kw.value) or "…"
        if len(node.args) >= 4:
            repair = _text(node.args[3]) or "…"
        kind = "problem" if node.func.attr == "problem" else "notice"
        rows.append((node.lineno, kind, _clean(message), _clean(repair)))
    return sorted(set(rows))


def python_warnings(path: Path) -> list[tuple[int, str]]:
    """``(line, message)`` for each ``warnings.warn(message, ...)`` of a module."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    rows = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and \
                node.func.attr == "warn" and isinstance(node.func.value, ast.Name) and \
                node.func.value.id == "warnings" and node.args:
            message = _text(node.args[0])
            if message is not None and len(message.strip("… ")) >= 4:
                rows.append((node.lineno, _clean(message)))
    return sorted(set(rows))


def error_classes() -> list[type]:
    """Every LuxkitError and LuxkitWarning class defined in luxkit, base classes first."""
    import luxkit
    from luxkit.errors import LuxkitError, LuxkitWarning

    found: dict[str, type] = {}
    for info in pkgutil.walk_packages(luxkit.__path__, "luxkit."):
        module = importlib.import_module(info.name)
        for obj in vars(module).values():
            if inspect.isclass(obj) and issubclass(obj, (LuxkitError, LuxkitWarning)):
                found[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return sorted(found.values(), key=lambda c: (len(c.__mro__), c.__name__))


def _module_name(path: Path) -> str:
    rel = path.relative_to(REPO).with_suffix("")
    return ".".join(rel.parts)


def errors_markdown() -> str:
    """The generated part of the errors and warnings reference."""
    from luxkit.edit.rules import rule_table

    out = ["## Error classes", "",
           "| class | is a | what it means |", "|---|---|---|"]
    for cls in error_classes():
        bases = ", ".join(f"`{b.__name__}`" for b in cls.__bases__)
        doc = (cls.__doc__ or "").strip().splitlines()[0]
        out.append(f"| {{py:class}}`~{cls.__module__}.{cls.__name__}` | {bases} | "
                   f"{_clean(doc)} |")
    out += ["", "## Lint rules", "",
            "`luxkit lint` checks files against these rules (`luxkit lint --rules --json` "
            "lists them); see [the lint guide](../lint.md) for what fires on real files.", "",
            rule_table(), ""]
    out += ["## What the readers find in a file", "",
            "Every problem each reader checks for, read from the reader's source. A "
            "*problem* stops the strict reader (one `FILE:LINE:COL: ...` error line, exit "
            "code 1); with `--lenient` (`strict=False`) the reader makes the repair shown "
            "and lists it as a warning on the result (`dist.warnings`, the JSON "
            "`warnings`). A *notice* is a warning in both modes: the file reads, but you "
            "should know.", ""]
    for path in sorted((REPO / "luxkit" / "formats").glob("*.py")):
        rows = reader_problems(path)
        if not rows:
            continue
        out += [f"### `{_module_name(path)}`", "",
                "| kind | message | lenient repair |", "|---|---|---|"]
        for _, kind, message, repair in rows:
            out.append(f"| {kind} | {message} | {repair or '-'} |")
        out.append("")
    out += ["## Other warnings", "",
            "Warnings raised as Python warnings of category `luxkit.LuxkitWarning` (the "
            "command line prints each as one `luxkit: warning: ...` line, or lists it "
            "under `warnings` with `--json`), by the module that raises it.", ""]
    for path in sorted((REPO / "luxkit").rglob("*.py")):
        rows = python_warnings(path)
        if not rows:
            continue
        out += [f"### `{_module_name(path)}`", ""]
        out += [f"- {message}" for _, message in rows]
        out.append("")
    return "\n".join(out)
