"""The road lighting report: the layout engine of the datasheet (:mod:`luxkit.report`), for a road.

:func:`road_sheet` lays out a :class:`~luxkit.road.calculation.RoadResult` (and
optionally the RP-8 figures of the same road) as a :class:`luxkit.report.Sheet`:

1. the road: surface (Q0, S1, scaling), maintenance factor, the cross-section and
   the pole rows (file, arrangement, spacing, height, overhang, tilt, street side,
   luminaires counted);
2. the results: per lane observer Lavg, Lmin, Lmax, Uo, Ul and TI; the road's
   figures (Lavg, Uo, Ul, fTI, REI); the illuminance areas; the verdict per class
   (each criterion, required and achieved, which class the design meets and which
   criterion fails first); the plan picture with the isoluminance lines;
3. RP-8 (when given); the warnings and the assumptions of the calculation.

:func:`road_report` writes it as PDF or HTML (from the suffix) through
:func:`luxkit.report.render`.
"""

from __future__ import annotations

import hashlib
import os
from functools import partial
from pathlib import Path

from .._version import __version__
from ..report import Facts, Notes, Picture, Section, Sheet, Table, render
from ..photometry import ies_classification
from .calculation import RoadResult, RP8Result
from .plan import plan_picture

__all__ = ["road_sheet", "road_report", "ASSUMPTIONS"]

#: What every road report states about how it was computed.
ASSUMPTIONS = (
    "Luminance per EN 13201-3:2015 clause 7.1 (L = MF sum I r / H^2), observers 60 m before "
    "the field, eye 1.5 m, one per lane; luminaires within 5 H of the field on either side.",
    "r-table interpolation: quadratic (three-point Lagrange) in tan gamma and beta; blank "
    "cells take their row's last value; r = 0 beyond tan gamma 12.",
    "Intensities from luxkit's model of the file (bilinear in C and gamma), not EN 13201-3's "
    "quadratic I-table interpolation.",
    "TI at initial values (MF = 1), age factor 9.86 (1 + (A/66.4)^4), 20 deg screening, "
    "luminaires up to 500 m ahead, observer from 2.75 (H - 1.5) m before the field in N steps.",
    "The clause texts of EN 13201-2/-3:2015 and RP-8-18 were not available to luxkit: the "
    "class figures are those commonly quoted; check them against the standard in force.",
)


def _f(x, digits: int = 3) -> str:
    if x is None or x != x:
        return "-"
    return f"{x:.{digits}g}"


def _road_blocks(res: RoadResult) -> tuple:
    road = res.road
    sf = road.surface
    nominal = f", nominal {sf.nominal_q0:g}" if sf.nominal_q0 else ""
    facts = Facts("Road", (
        ("title", road.title or "-"),
        ("method", res.method),
        ("surface", f"{sf.name}: Q0 {sf.q0:.4f} sr\u207b\u00b9 (from the table{nominal}), "
                    f"S1 {sf.s1:.3f}"),
        ("maintenance factor", f"{road.maintenance_factor:g}"),
        ("field", f"x {res.field_start_m:g} to {res.field_start_m + res.spacing_m:g} m, "
                  f"{len(res.grid.x_m)} points along (D = {res.spacing_m / len(res.grid.x_m):.3g} m)"),
        ("luminaires counted", str(res.luminaires_counted)),
        ("class", road.lighting_class or "-"),
    ), width=0.5)
    e = road.edges_m()
    strips = Table("Cross-section (from the right-hand edge)",
                   (("strip", "kind", "y from m", "width m", "class"),),
                   tuple((road.lane_name(k), s.kind, f"{e[k]:g}", f"{s.width_m:g}",
                          s.lighting_class or "-") for k, s in enumerate(road.strips)),
                   width=0.5)
    cells = []
    for k, (r, info) in enumerate(zip(road.rows, res.pole_rows)):
        c_s = info["street_side_c_deg"]
        ies = ies_classification(r.dist, forward_c_deg=c_s if c_s is not None else 0.0)
        cells.append((str(k + 1), Path(r.file).name or "-",
                      r.arrangement + (f" ({r.side})" if r.arrangement == "single" else ""),
                      f"{r.spacing_m:g}", f"{r.height_m:g}", f"{r.overhang_m:g}",
                      f"{r.tilt_deg:g}", "-" if c_s is None else f"{c_s:g}",
                      str(ies) if ies is not None else "-", f"{road.mf(r):g}",
                      str(info["luminaires_counted"])))
    rows = Table("Pole rows", (("row", "file", "arrangement", "spacing m", "height m",
                                "overhang m", "tilt \u00b0", "street side C", "IES type", "MF",
                                "counted"),), tuple(cells),
                 note="IES type: luxkit.photometry.ies_classification with the street side "
                      "used here (RP-8 lateral type and throw).")
    return facts, strips, rows


def _result_blocks(res: RoadResult) -> tuple:
    lanes = Table("Luminance per observer (maintained; TI initial)",
                  (("observer", "x m", "y m", "Lavg cd/m\u00b2", "Lmin", "Lmax", "Uo", "Ul",
                    "TI %"),),
                  tuple((x.name, f"{x.observer_m[0]:g}", f"{x.observer_m[1]:g}", _f(x.l_avg),
                         _f(x.l_min), _f(x.l_max), _f(x.uo, 2), _f(x.ul, 2), _f(x.ti_pct))
                        for x in res.lanes))
    f = res.figures
    figs = Facts("The road's figures (lowest over the observers; fTI the highest)", (
        ("Lavg", f"{_f(f['Lavg'])} cd/m\u00b2"), ("Uo", _f(f["Uo"], 2)), ("Ul", _f(f["Ul"], 2)),
        ("fTI", f"{_f(f['fTI'])} %"), ("REI", _f(f["REI"], 2))), width=0.4)
    areas = Table("Illuminance (maintained, lx)",
                  (("area", "class", "Eavg", "Emin", "Emax", "Uo", "Ehs avg", "Esc min",
                    "Ev min"),),
                  tuple((a.name, a.lighting_class or "-", _f(a.figures["Eavg"]),
                         _f(a.figures["Emin"]), _f(a.figures["Emax"]), _f(a.figures["Uo"], 2),
                         _f(a.figures.get("Ehs_avg")), _f(a.figures.get("Esc_min")),
                         _f(a.figures.get("Ev_min"))) for a in res.areas))
    return lanes, figs, areas


def _compliance_blocks(compliance) -> tuple:
    if not compliance:
        return (Notes("Compliance", ("No class given: the figures are not checked.",)),)
    rows = []
    for c in compliance:
        for r in c.results:
            rows.append((c.target, c.area, str(r.criterion), _f(r.achieved),
                         "yes" if r.holds else "NO"))
    table = Table("Compliance (EN 13201-2 / RP-8)", (("class", "area", "criterion", "achieved",
                                                      "holds"),), tuple(rows))
    verdicts = Notes("Verdict", tuple(f"{c.area}: {c.summary()}" for c in compliance))
    return table, verdicts


def _rp8_blocks(rp8: RP8Result) -> tuple:
    f = rp8.figures
    facts = Facts("RP-8 figures (maintained)", (
        ("Lavg", f"{_f(f['Lavg'])} cd/m\u00b2"), ("Lavg/Lmin", _f(f["Lavg/Lmin"])),
        ("Lmax/Lmin", _f(f["Lmax/Lmin"])), ("Lv,max/Lavg", _f(f["Lv,max/Lavg"])),
        ("Eavg", f"{_f(f['Eavg'])} lx"), ("Eavg/Emin", _f(f["Eavg/Emin"])),
        ("points", f"{rp8.luminance_cd_m2.size} (quarter lines; observer 83.07 m, 1.45 m)")))
    return (facts, *_compliance_blocks(rp8.compliance))


def _digest(source: str) -> str | None:
    try:
        return hashlib.sha256(Path(source).read_bytes()).hexdigest()
    except OSError:
        return None


def road_sheet(result: RoadResult, *, rp8: RP8Result | None = None,
               source: str | os.PathLike | None = None) -> Sheet:
    """The report's layout description (see the module docstring); ``source`` is the road
    file (its name and sha256 go in the footer)."""
    road = result.road
    facts, strips, rows = _road_blocks(result)
    lanes, figs, areas = _result_blocks(result)
    pic = Picture("Plan: isoluminance lines (cd/m\u00b2)", partial(_draw_plan, result), 0.42)
    sections = [Section("Road and installation", (facts, strips, rows), new_page=False),
                Section("Results (EN 13201-3:2015)", (lanes, figs, areas, pic), new_page=False),
                Section("Compliance", _compliance_blocks(result.compliance), new_page=False)]
    if rp8 is not None:
        sections.append(Section("ANSI/IES RP-8", _rp8_blocks(rp8), new_page=False))
    warnings = tuple(result.warnings) + (tuple(rp8.warnings) if rp8 is not None else ())
    notes = (Notes("Warnings", warnings),) if warnings else ()
    sections.append(Section("Warnings and assumptions", notes + (Notes("Assumptions",
                                                                       ASSUMPTIONS),),
                            new_page=False))
    name = Path(source).name if source else (road.source or "<road>")
    return Sheet(road.title or "Road lighting", "Road lighting report (EN 13201 / RP-8)",
                 tuple(sections), name, _digest(str(source)) if source else None, __version__,
                 kind="road lighting report")


def _draw_plan(result: RoadResult, fig) -> None:
    plan_picture(result, into=fig)


def road_report(result: RoadResult, path: str | os.PathLike, *, rp8: RP8Result | None = None,
                source: str | os.PathLike | None = None, paper: str = "a4",
                force: bool = False) -> Path:
    """Write the road report to ``path`` (.pdf or .html), atomically.

    >>> import tempfile, pathlib
    >>> from luxkit.road import load_road, calculate
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "road.html"
    >>> _ = road_report(calculate(load_road("data/roads/street.toml")), out)  # doctest: +SKIP
    """
    return render(road_sheet(result, rp8=rp8, source=source), path, paper=paper, force=force)
