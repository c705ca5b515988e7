"""Errors and warnings raised by luxkit.

Every error luxkit raises on purpose derives from :class:`LuxkitError` and
from the matching builtin, so ``except ValueError`` keeps working:

- :class:`ParseError` -- a photometric file (or other input text) is malformed.
  It carries the source name, the 1-based line and column, and the text of
  the offending line, and reads ``FILE:LINE:COL: what was expected, what was
  found``.
- :class:`UnitError` -- a unit conversion is impossible or lacks the
  geometry/spectrum that links two quantity kinds.
- :class:`InputError` -- any other bad argument or file (scene files, CLI
  options, missing files).

Repairs done in lenient mode are never silent: they are recorded as
:class:`ParseWarning` objects on the result (``dist.warnings``).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "LuxkitError",
    "ParseError",
    "UnitError",
    "InputError",
    "ParseWarning",
    "LuxkitWarning",
]


class LuxkitError(Exception):
    """Base class of every error luxkit raises on purpose."""


class LuxkitWarning(UserWarning):
    """Category of the Python warnings luxkit emits (tests turn them into errors)."""


class ParseError(LuxkitError, ValueError):
    """A malformed input text.

    Parameters
    ----------
    message : str
        What was expected and what was found, e.g.
        ``"expected 37 vertical angles, found end of file"``.
    source : str
        File name (or ``"<string>"``).
    line, column : int
        1-based position of the offending token; 0 when unknown.
    line_text : str
        The raw text of the offending line.

    Examples
    --------
    >>> err = ParseError("expected a number, found 'abc'", "a.ies", 12, 5, "1 2 abc")
    >>> str(err).splitlines()[0]
    "a.ies:12:5: expected a number, found 'abc'"
    """

    def __init__(self, message: str, source: str = "<string>", line: int = 0,
                 column: int = 0, line_text: str = ""):
        self.message = message
        self.source = source
        self.line = line
        self.column = column
        self.line_text = line_text
        super().__init__(message, source, line, column, line_text)

    @property
    def location(self) -> str:
        """``FILE:LINE:COL`` (or ``FILE`` when the position is unknown)."""
        if self.line:
            return f"{self.source}:{self.line}:{max(self.column, 1)}"
        return self.source

    def one_line(self) -> str:
        """The error on one line, with the offending text quoted when short."""
        text = self.line_text.strip()
        if len(text) > 60:
            text = text[:57] + "..."
        suffix = f"  [line {self.line}: {text!r}]" if self.line and text else ""
        return f"{self.location}: {self.message}{suffix}"

    def __str__(self) -> str:
        head = f"{self.location}: {self.message}"
        if not self.line:
            return head
        caret = " " * (max(self.column, 1) - 1) + "^"
        return f"{head}\n    {self.line_text}\n    {caret}"

    def __reduce__(self):
        return (type(self), (self.message, self.source, self.line, self.column, self.line_text))


class UnitError(LuxkitError, ValueError):
    """A unit or a conversion between quantity kinds that cannot be done as asked."""


class InputError(LuxkitError, ValueError):
    """A bad argument, option or input file that is not a photometric file."""


@dataclass(frozen=True)
class ParseWarning:
    """A repair made in lenient mode, or something a user must know about a file.

    Attributes
    ----------
    message : str
        What was found and what luxkit did about it.
    source : str
        File name.
    line, column : int
        1-based position (0 when not tied to one place).
    """

    message: str
    source: str = "<string>"
    line: int = 0
    column: int = 0

    def __str__(self) -> str:
        if self.line:
            return f"{self.source}:{self.line}:{max(self.column, 1)}: {self.message}"
        return f"{self.source}: {self.message}"
