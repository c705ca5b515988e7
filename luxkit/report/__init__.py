"""Reports: one layout engine for the photometric datasheet and the project reports.

A report is a :class:`Sheet` (:mod:`~luxkit.report.layout`: sections of facts,
tables, pictures and notes) drawn by :mod:`~luxkit.report.pdf` (matplotlib, paged,
vector) or :mod:`~luxkit.report.html` (one self-contained file); :func:`render`
writes either from the file name. :mod:`~luxkit.report.datasheet` builds the
datasheet of a luminaire (:func:`report`, :func:`report_many`, :func:`sheet`),
:mod:`~luxkit.report.project` the project report of a computed scene
(:class:`ProjectReport`, :func:`project_report`) with the plans of
:mod:`~luxkit.report.plan`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_attributes
from .datasheet import (CONE_DISTANCES, REPORT_FORMATS, UNIT_SYSTEMS, ConeRow, ReportBatch,
                        cone_axis, cone_rows, render, report, report_many, sheet,
                        typical_height_m)
from .layout import PAPER_SIZES, Block, Facts, HeaderCell, Notes, Picture, Section, Sheet, Table

if TYPE_CHECKING:  # loaded on first use: a datasheet needs no scene code (issue 29)
    from .project import ProjectReport, SurfaceReport, project_report, project_sheet

#: The project report's names, loaded with :mod:`~luxkit.report.project` on first use.
_LAZY = ("ProjectReport", "SurfaceReport", "project_report", "project_sheet")

__all__ = ["report", "report_many", "sheet", "render", "Sheet", "Section", "Facts", "Table",
           "Picture", "Notes", "Block", "HeaderCell", "ConeRow", "cone_axis", "cone_rows",
           "typical_height_m", "PAPER_SIZES", "UNIT_SYSTEMS", "REPORT_FORMATS",
           "CONE_DISTANCES", "ReportBatch", "ProjectReport", "SurfaceReport",
           "project_report", "project_sheet"]


__getattr__, __dir__ = lazy_attributes(__name__, {name: "project" for name in _LAZY})
