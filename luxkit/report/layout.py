"""The layout description of a datasheet, shared by :mod:`luxkit.report` and its renderers.

A :class:`Sheet` is sections of blocks (:class:`Facts`, :class:`Table`,
:class:`Picture`, :class:`Notes`); :mod:`luxkit.report.pdf` and
:mod:`luxkit.report.html` draw it. :mod:`luxkit.report.datasheet` builds it;
:mod:`luxkit.report` re-exports these names.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Union

__all__ = ["PAPER_SIZES", "HeaderCell", "Facts", "Table", "Picture", "Notes", "Block", "Section",
           "Sheet"]

#: Paper sizes of the PDF backend, (width, height) in points (1/72 in).
PAPER_SIZES = {"a4": (595.2756, 841.8898), "letter": (612.0, 792.0)}

# ---------------------------------------------------------------------------
# the layout description
# ---------------------------------------------------------------------------

#: A header cell: text, or (text, number of columns it spans).
HeaderCell = Union[str, tuple]


@dataclass(frozen=True)
class Facts:
    """Label-value pairs (the values carry their units)."""

    title: str
    rows: tuple[tuple[str, str], ...]
    width: float = 1.0  #: fraction of the text width; narrower blocks sit side by side


@dataclass(frozen=True)
class Table:
    """A table of text cells; the first column names the row.

    ``header`` holds one or more header rows of :data:`HeaderCell`. A table
    longer than a page continues on the next (header repeated); one wider than
    the page is split into column groups, the first column repeated (only
    tables without spanning header cells).
    """

    title: str
    header: tuple[tuple[HeaderCell, ...], ...]
    rows: tuple[tuple[str, ...], ...]
    note: str = ""
    width: float = 1.0


@dataclass(frozen=True)
class Picture:
    """A picture drawn by ``draw(figure)`` into a matplotlib Figure or SubFigure."""

    title: str
    draw: Callable
    aspect: float  #: height / width
    width: float = 1.0
    note: str = ""


@dataclass(frozen=True)
class Notes:
    """Lines of text (warnings, remarks)."""

    title: str
    lines: tuple[str, ...]
    width: float = 1.0


Block = Union[Facts, Table, Picture, Notes]


@dataclass(frozen=True)
class Section:
    """A titled group of blocks; ``new_page`` starts it on a new page in print."""

    title: str
    blocks: tuple[Block, ...]
    new_page: bool = True


@dataclass(frozen=True)
class Sheet:
    """A datasheet: title, sections and the footer data every page shows."""

    title: str
    subtitle: str
    sections: tuple[Section, ...]
    file_name: str
    sha256: str | None
    version: str
    units: str = "si"
    #: What the document is (the HTML title and the PDF's subject say it).
    kind: str = "photometric datasheet"

    @property
    def footer(self) -> str:
        digest = f"sha256 {self.sha256}" if self.sha256 else "sha256 - (not read from a file)"
        return f"{self.file_name}  \u00b7  {digest}  \u00b7  luxkit {self.version}"
