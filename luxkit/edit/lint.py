"""Running the lint rules (:mod:`luxkit.edit.rules`) over photometric files.

:func:`lint` reads a file (IES, EULUMDAT, TM-33; a GLDF container: each of its
photometry files) leniently, so a file the strict reader refuses for a
repairable reason is still checked, and runs every rule that applies to its
format. It returns one :class:`LintResult` per file checked: its findings
(code, severity, message, line), or the error that stopped reading.

:func:`fix` applies the safe repairs of the rules that fired
(:mod:`luxkit.edit.fixes`), writes the result with :func:`luxkit.write` (atomic,
never onto the input, with the loss report) and checks the written file again.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from .._input import read_input_bytes
from ..convert import ConversionReport, write
from ..distribution import Distribution
from ..errors import InputError, LuxkitError, LuxkitWarning
from ..formats import decode, detect_format, read_data
from ..formats.gldf import GldfContainer
from .checks import CHECKS, Context
from .fixes import apply_fixes
from .rules import RULES, RULES_BY_CODE, SEVERITIES, Rule

__all__ = ["Finding", "LintResult", "lint", "lint_data", "fix", "FixResult"]

_YEAR = {"LM-63-1986": "1986", "LM-63-1991": "1991", "LM-63-1995": "1995",
         "LM-63-2002": "2002", "LM-63-2019": "2019"}


@dataclass(frozen=True)
class Finding:
    """One rule that fired: ``line`` is 1-based (None: the whole file)."""

    code: str
    severity: str
    message: str
    line: int | None = None

    @property
    def rule(self) -> Rule:
        """The :class:`~luxkit.edit.rules.Rule` that fired."""
        return RULES_BY_CODE[self.code]

    def as_dict(self) -> dict:
        """The finding as a JSON-ready dict: code, severity, message, line, fix."""
        return {"code": self.code, "severity": self.severity, "message": self.message,
                "line": self.line, "fix": self.rule.fix}


@dataclass
class LintResult:
    """The findings of one file (``error``: why it could not be read at all)."""

    source: str
    format: str | None
    findings: list[Finding] = field(default_factory=list)
    error: str | None = None
    dist: Distribution | None = field(default=None, repr=False)

    def count(self, severity: str) -> int:
        """The number of findings of ``severity`` (error, warning or info)."""
        return sum(f.severity == severity for f in self.findings)

    @property
    def fixable(self) -> list[str]:
        """The ``--fix`` repair of each finding that has one."""
        return [f.rule.fix for f in self.findings if f.rule.fix]

    def as_dict(self) -> dict:
        """The result as a JSON-ready dict (what ``luxkit lint --json`` prints per file)."""
        return {"file": self.source, "format": self.format,
                "ok": self.error is None and not self.count("error"), "error": self.error,
                "findings": [f.as_dict() for f in self.findings],
                "counts": {s: self.count(s) for s in SEVERITIES}}


def _rules(select) -> list[Rule]:
    if select is None:
        return list(RULES)
    wanted = {str(c).upper() for c in select}
    unknown = sorted(wanted - set(RULES_BY_CODE) - {p for p in wanted if len(p) == 3})
    if unknown:
        raise InputError(f"rule must be one of {', '.join(RULES_BY_CODE)} (or a prefix IES, "
                         f"LDT, PHO), found {unknown[0]!r}")
    return [r for r in RULES if r.code in wanted or r.code[:3] in wanted]


def _check(ctx: Context, rules: list[Rule]) -> list[Finding]:
    out = []
    for rule in rules:
        if ctx.format not in rule.formats:
            continue
        for message, line in CHECKS[rule.check](ctx):
            out.append(Finding(rule.code, rule.severity, message, line))
    order = {s: k for k, s in enumerate(SEVERITIES)}
    return sorted(out, key=lambda f: (order[f.severity], f.code,
                                      f.line if f.line is not None else 10 ** 9))


def lint_data(data: bytes, source: str, *, select=None, dist: Distribution | None = None
              ) -> LintResult:
    """The findings of one IES, EULUMDAT or TM-33 file given as bytes."""
    rules = _rules(select)
    try:
        fmt = detect_format(data, source)
        if dist is None:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", LuxkitWarning)
                dist = read_data(data, format=fmt, source=source, strict=False)
    except LuxkitError as exc:
        return LintResult(source, None, error=str(exc).splitlines()[0])
    text = decode(data)[0] if fmt in ("ies", "ldt") else ""
    ctx = Context(source, fmt, dist, text, _YEAR.get(dist.meta.version),
                  text.splitlines() if text else [])
    return LintResult(source, fmt, _check(ctx, rules), dist=dist)


def lint(path: str | os.PathLike, *, select=None, variant=None, emitter: int | None = None
         ) -> list[LintResult]:
    """The findings of a photometric file: one result, or one per photometry file of a
    GLDF container (``container!member``; ``variant`` / ``emitter`` narrow them to one
    variant's or one emitter's files).

    Examples
    --------
    >>> import luxkit, pathlib
    >>> sample = pathlib.Path(luxkit.__file__).parents[1] / "data/ies_samples/downlight.ies"
    >>> [f.code for f in lint(sample)[0].findings]
    []
    """
    p = Path(path)
    data = read_input_bytes(p, what="a photometric file")
    if data[:4] != b"PK\x03\x04":
        if variant is not None:
            raise InputError(f"{p}: variant applies to GLDF containers")
        return [lint_data(data, str(p), select=select)]
    out = []
    with GldfContainer(p, strict=False) as box:
        files = list(box.product.files.values())
        if variant is not None or emitter is not None:
            v = box.product.variant(variant)
            refs = v.emitters if emitter is None else v.emitters[emitter - 1:emitter]
            ids = {e.file.id for e in refs if e.file is not None}
            files = [f for f in files if f.id in ids]
        for f in files:
            if not f.content_type.lower().startswith("ldc/") or f.member is None:
                continue
            name = f"{p}!{f.member}"
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", LuxkitWarning)
                    dist = box.file_distribution(f, strict=False)
                out.append(lint_data(box.member_bytes(f.member), name, select=select,
                                     dist=dist))
            except LuxkitError as exc:
                out.append(LintResult(name, None, error=str(exc).splitlines()[0]))
    if not out:
        out.append(LintResult(str(p), "gldf", error="the container holds no photometry file "
                                                    "to check"))
    return out


@dataclass
class FixResult:
    """What :func:`fix` did: the findings before, the repairs, the report, the findings after."""

    before: LintResult
    applied: list[str]
    report: ConversionReport
    after: LintResult


def fix(path: str | os.PathLike, out: str | os.PathLike, *, select=None) -> FixResult:
    """Apply the safe repairs of the rules that fire on ``path`` and write ``out``.

    Raises
    ------
    InputError
        A GLDF container (fix its photometry files one by one), a file that does not
        read, or ``out`` being the input.
    """
    results = lint(path, select=select)
    if len(results) != 1 or results[0].format == "gldf":
        raise InputError(f"{path}: --fix works on one IES, EULUMDAT or TM-33 file; extract a "
                         "container's photometry first (luxkit convert x.gldf folder/)")
    before = results[0]
    if before.error is not None or before.dist is None:
        raise InputError(f"{path}: cannot fix a file that does not read: {before.error}")
    repaired = apply_fixes(before.dist, before.fixable)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LuxkitWarning)
        report = write(repaired.dist, out, lossy="allow", source=path,
                       **repaired.write_options)
    after = lint(out, select=select)[0]
    return FixResult(before, repaired.applied, report, after)
