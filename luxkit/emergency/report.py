"""The emergency lighting section of a report, in the layout engine's blocks.

:func:`emergency_section` lays an :class:`~luxkit.emergency.EmergencyResult` out as one
:class:`luxkit.report.Section` (the blocks of :mod:`luxkit.report`'s layout engine): the
installation (rule sets, calculation method, the emergency luminaires), a table of the
figures per route, area and point with the verdict of each rule set, one table of the
criteria per rule set (required, found, clause), the glare check per luminaire, the
rated durations, the plan picture, and the warnings and notes. A project report adds
the section to its sheet; :func:`emergency_sheet` and :func:`emergency_report` make a
report of the section alone (PDF or HTML through :func:`luxkit.report.render`).
"""

from __future__ import annotations

import hashlib
import math
import os
from functools import partial
from pathlib import Path

import numpy as np

from .._version import __version__
from ..report import Facts, Notes, Picture, Section, Sheet, Table, render
from .plan import plan_picture
from .results import Assessment, EmergencyResult

__all__ = ["emergency_section", "emergency_blocks", "emergency_sheet", "emergency_report"]


def _f(x, digits: int = 3) -> str:
    if x is None:
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    return f"{x:.{digits}g}"


def _yes(ok) -> str:
    return "-" if ok is None else ("yes" if ok else "NO")


def _installation(result: EmergencyResult) -> tuple:
    plan = result.plan
    facts = Facts("Emergency lighting", (
        ("scene", plan.scene.title or plan.scene.source),
        ("rule sets", ", ".join(a.rules.name for a in result.assessments)),
        ("calculation", "direct light only (EN 1838), shadows "
                        + ("on" if result.calculation.shadows else "OFF")),
        ("emergency luminaires", str(len(plan.luminaires))),
        ("verdict", "; ".join(a.summary() for a in result.assessments)),
    ), width=0.5)
    lums = Table("Emergency luminaires", (("luminaire", "emergency light from", "flux lm",
                                           "MF", "height m", "rated h"),),
                 tuple((e.name, e.source, _f(e.as_dict()["flux_lm"]),
                        _f(e.luminaire.maintenance_factor), _f(float(np.asarray(e.luminaire.position)[2])),
                        _f(e.rated_duration_h)) for e in plan.luminaires), width=0.5)
    return facts, lums


def _figures_table(result: EmergencyResult) -> Table:
    rows = []
    for t in result.targets:
        f = t.figures
        if t.kind == "route":
            values = (_f(f["centre_min_lx"]), _f(f["band_min_lx"]), _f(f["zone_min_lx"]),
                      _f(f["path_avg_lx"]), _f(f["centre_ratio"]))
        elif t.kind == "safety_point":
            values = (_f(f["ev_lx"]) + " (Ev)", "-", "-", "-", "-")
        else:
            values = (_f(f["min_lx"]), "-", "-", _f(f["avg_lx"]), _f(f["ratio"]))
        verdicts = tuple(_yes(result.target_passed(t.name, t.kind, a))
                         for a in result.assessments)
        rows.append((t.name, t.kind.replace("_", " "), *values, *verdicts))
    header = ("target", "kind", "Emin lx", "band min", "zone min", "Eavg", "Emax/Emin",
              *(a.rules.name for a in result.assessments))
    return Table("Results (lx; Emin: centre line, core or vertical at the point)", (header,),
                 tuple(rows), note="band: EN 1838:2013 central band (half the width); zone: "
                                   "EN 1838:2024 central zone; Eavg of a route along its "
                                   "centre line.")


def _criteria_table(a: Assessment) -> Table:
    rows = tuple((c.target, c.criterion.label, f"{c.criterion.op} {_f(c.required)}",
                  _f(c.found), c.criterion.clause, _yes(c.passed)) for c in a.checks)
    return Table(f"{a.rules.name}: criteria", (("target", "criterion", "required", "found",
                                                "clause", "met"),), rows)


def _glare_table(a: Assessment) -> Table:
    rows = tuple((g.luminaire, g.target, _f(g.mounting_height_m), f"{g.zone_deg[0]:g}-"
                  f"{g.zone_deg[1]:g}", _f(g.max_cd), _f(g.limit_cd), _yes(g.passed))
                 for g in a.glare)
    return Table(f"{a.rules.name}: disability glare ({a.rules.glare_clause})",
                 (("luminaire", "serves", "height m", "zone deg", "Imax cd", "limit cd",
                   "met"),), rows,
                 note="Imax: the largest initial intensity in the zone (degrees from the "
                      "downward vertical, every azimuth). Table 1's values were not checked "
                      "against the standard's text.")


def _duration_table(a: Assessment) -> Table:
    rows = tuple((d.luminaire, _f(d.rated_h), _f(d.required_h), d.clause, _yes(d.passed))
                 for d in a.durations)
    return Table(f"{a.rules.name}: rated duration", (("luminaire", "rated h", "required h",
                                                       "clause", "met"),), rows)


def emergency_blocks(result: EmergencyResult) -> tuple:
    """The section's blocks, in order (for a report that lays them out itself)."""
    blocks: list = [*_installation(result), _figures_table(result)]
    for a in result.assessments:
        blocks.append(_criteria_table(a))
        if a.glare:
            blocks.append(_glare_table(a))
    if result.assessments:
        blocks.append(_duration_table(result.assessments[0]))
    blocks.append(Picture("Plan: routes, areas, minimum points (x: centre line / core, "
                          "triangle: central band)", partial(_draw_plan, result), 0.7))
    notes = tuple(result.calculation.notes) + tuple(n for a in result.assessments
                                                    for n in a.rules.notes)
    if result.warnings:
        blocks.append(Notes("Warnings", tuple(result.warnings)))
    blocks.append(Notes("Notes", notes))
    return tuple(blocks)


def emergency_section(result: EmergencyResult, *, title: str = "Emergency lighting",
                      new_page: bool = True) -> Section:
    """The emergency lighting section of a project report."""
    return Section(title, emergency_blocks(result), new_page=new_page)


def _draw_plan(result: EmergencyResult, fig) -> None:
    plan_picture(result, into=fig)


def _digest(path) -> str | None:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def emergency_sheet(result: EmergencyResult, *, source: str | os.PathLike | None = None
                    ) -> Sheet:
    """A sheet of the section alone; ``source`` is the scene file (footer: name, sha256)."""
    scene = result.plan.scene
    name = Path(source).name if source else scene.source
    return Sheet(scene.title or "Emergency lighting", "Emergency lighting (EN 1838 / NFPA 101)",
                 (emergency_section(result, new_page=False),), name,
                 _digest(source) if source else None, __version__)


def emergency_report(result: EmergencyResult, path: str | os.PathLike, *,
                     source: str | os.PathLike | None = None, paper: str = "a4",
                     force: bool = False) -> Path:
    """Write the section as a report (.pdf or .html), atomically."""
    return render(emergency_sheet(result, source=source), path, paper=paper, force=force)
