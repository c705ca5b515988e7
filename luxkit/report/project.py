"""The project report of a computed scene: the lighting designer's deliverable.

:class:`ProjectReport` gathers what the report shows from a
:class:`~luxkit.scene.Scene` and its :class:`~luxkit.scene.SceneResult`
(:meth:`ProjectReport.build`), with optional sections a caller fills in: the
requirements checked (:class:`~luxkit.scene.ComplianceCheck` s), the points left out of each
surface's statistics (inside objects), the maintenance factor's parts.
:func:`project_sheet` lays it out as a :class:`~luxkit.report.Sheet` of the
datasheet's layout engine and :func:`project_report` writes it as PDF or HTML:

1. the cover: title, date, scene file, maintenance factor, total power and power
   density, and each surface's Emin / Em / Emax / U0 / Ud (and the observers' UGR)
   against its requirement, pass or fail; the compliance table; a 3-D view of the
   scene in false colour (:func:`luxkit.viz.result_render`);
2. the luminaire schedule, and per luminaire type its datasheet summary (flux,
   watts, efficacy, beam, output ratios) with a polar-curve thumbnail;
3. per calculation surface: its figures, a plan to scale
   (:mod:`luxkit.report.plan`: outline of the room and objects, luminaires and their
   aim, numbered isolux lines, false colour) and its value grid (thinned on large
   grids);
4. the method in one paragraph, the solver's figures, what is not modelled and the
   calculation's warnings.

Every illuminance is the maintained value (the luminaires' maintenance factor
applied), in lx; lengths in m.
"""

from __future__ import annotations

import datetime
import hashlib
import math
import os
import warnings
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np

from .. import viz
from .._input import read_input_bytes
from .._io import same_file
from .._version import __version__
from ..distribution import Distribution
from ..errors import InputError, LuxkitWarning
from ..photometry import efficacy_lm_per_w, input_watts, luminous_flux, output_ratios
from ..scene import ComplianceCheck, Scene, SceneResult, SceneSurface
from ..surfaces import Grid, SurfaceStats
from .datasheet import curve_unit, draw_polar, principal_beams, render
from .layout import Block, Facts, Notes, Picture, Section, Sheet, Table
from .plan import PLAN_CMAP, Plan, draw_plan, plan_aspect, surface_plan, value_table

__all__ = ["ProjectReport", "SurfaceReport", "project_sheet",
           "project_report", "NOT_MODELLED", "RENDER_SIZE_PX"]

#: What the calculation leaves out, stated in every report.
NOT_MODELLED = (
    "Daylight: only the luminaires light the scene.",
    "Specular, glossy and transmitting materials: every reflecting mesh is diffuse "
    "(Lambertian); a window is an opening that light leaves through (no glass).",
    "Luminaire housings: they neither block nor reflect light; a file without a luminous "
    "opening (size 0) is a point source at its photometric centre at every distance.",
    "Colour: the calculation is photopic (lm, lx); spectra and colour rendering are not "
    "computed.",
    "Anything not in the scene file (furniture, people, partitions) is not there.",
)

#: The width a plan is laid out for (points): the text width of A4 (and of the HTML page).
PLAN_WIDTH_PT = 511.0
#: Pixels of the 3-D view (width, height).
RENDER_SIZE_PX = (1000, 700)


def _check_verdict(check: ComplianceCheck) -> str:
    return "open" if check.passed is None else ("pass" if check.passed else "FAIL")


def _requirement_text(check: ComplianceCheck) -> str:
    """``Em \u2265 500 lx``, ``UGR \u2264 19.0``."""
    sign = "\u2265" if check.limit == "min" else "\u2264"
    unit = " lx" if check.quantity.startswith("E") else ""
    return f"{check.quantity} {sign} {_value(check.required, check.quantity)}{unit}"


@dataclass(frozen=True, eq=False)
class SurfaceReport:
    """One calculation surface of a report: its values and figures.

    ``counted`` marks the points that enter the statistics (None: all);
    ``points_excluded`` how many were left out because they lie inside objects
    (None: not looked for, a scene without solid objects).
    """

    surface: SceneSurface
    lux: np.ndarray
    stats: SurfaceStats
    direct_stats: SurfaceStats | None = None
    indirect_stats: SurfaceStats | None = None
    counted: np.ndarray | None = None
    points_excluded: int | None = None

    @property
    def name(self) -> str:
        """The surface's name."""
        return str(self.surface.name)


@dataclass(frozen=True, eq=False)
class ProjectReport:
    """What a project report shows (see the module docstring); :meth:`build` makes one.

    Optional sections: ``compliance`` (empty: the scene names no requirement),
    ``maintenance_factors`` ((label, value) rows stating how the maintenance factor
    was made, e.g. CIE 97's LLMF, LSF, LMF, RSMF), ``observers`` (UGR at each
    ``[[observer]]``), ``render`` (False: no 3-D view), ``sections`` (further
    :class:`~luxkit.report.Section` s of domain packages, e.g.
    :func:`luxkit.emergency.report.emergency_section`, placed before the method).
    """

    scene: Scene
    result: SceneResult
    surfaces: tuple[SurfaceReport, ...]
    date: str
    shadows: bool = True
    tolerance: float = 1e-3
    observers: tuple = ()
    compliance: tuple[ComplianceCheck, ...] = ()
    maintenance_factors: tuple[tuple[str, str], ...] = ()
    render: bool = True
    notes: tuple[str, ...] = field(default_factory=tuple)
    sections: tuple[Section, ...] = ()

    @property
    def title(self) -> str:
        """The report's title: the scene's title, else the scene file's name."""
        return self.scene.title or Path(self.scene.source).name

    @classmethod
    def build(cls, scene, result, *, date: str | None = None, shadows: bool = True,
              tolerance: float = 1e-3, compliance=None, excluded_points=None,
              maintenance_factors=None, observers=None, render: bool = True,
              sections=()) -> "ProjectReport":
        """The report of ``scene`` computed as ``result`` (``scene.compute(...)``).

        Parameters
        ----------
        date : str, optional
            Default: today (ISO 8601).
        shadows, tolerance :
            How the result was computed (``Scene.compute``'s arguments), for the method.
        compliance : iterable, optional
            :class:`~luxkit.scene.ComplianceCheck` s; default: the result's
            ``compliance`` (the scene file's requirements).
        excluded_points : dict, optional
            Surface name -> points left out of its statistics (inside objects);
            default: each surface's ``points_inside`` when it has one.
        maintenance_factors : sequence of (label, value), optional
            Default: the CIE 97 factors of the scene's ``[maintenance]`` table, if any.
        observers : sequence of ObserverUGR, optional
            Default: ``scene.observer_glare(result, shadows=shadows)``.
        sections : sequence of Section, optional
            Further sections (e.g. emergency lighting), before the method.
        """
        checks = result.compliance if compliance is None else compliance
        if maintenance_factors is None:
            maintenance_factors = _maintenance_rows(scene.maintenance)
        if observers is None:
            observers = scene.observer_glare(result, shadows=shadows)
        excluded = {} if excluded_points is None else dict(excluded_points)
        direct = result.direct_stats if result.interreflections else None
        indirect = result.indirect_stats if result.interreflections else None
        rows = []
        for k, (s, lux, st) in enumerate(zip(result.surfaces, result.lux, result.stats)):
            tested = s.inside is not None          # objects were looked for
            out = excluded.get(s.name, (0 if s.keep_inside else s.points_inside)
                               if tested else None)
            rows.append(SurfaceReport(s, np.asarray(lux, dtype=float), st,
                                      None if direct is None else direct[k],
                                      None if indirect is None else indirect[k],
                                      s.counted(), out))
        return cls(scene, result, tuple(rows), date or datetime.date.today().isoformat(),
                   shadows=shadows, tolerance=tolerance, observers=tuple(observers),
                   compliance=tuple(checks),
                   maintenance_factors=tuple(maintenance_factors), render=render,
                   sections=tuple(sections))


# ---------------------------------------------------------------------------
# numbers
# ---------------------------------------------------------------------------

def _lx(v: float | None) -> str:
    """An illuminance in lx: whole lux from 100, one decimal from 10, else two."""
    if v is None or not math.isfinite(v):
        return "-"
    return f"{v:.0f}" if abs(v) >= 100 else f"{v:.1f}" if abs(v) >= 10 else f"{v:.2f}"


def _ratio(v: float | None) -> str:
    return "-" if v is None or not math.isfinite(v) else f"{v:.2f}"


def _value(v: float | None, quantity: str) -> str:
    """A computed or required value as the compliance table writes it."""
    if v is None:
        return "-"
    if quantity.startswith("UGR"):
        return f"{v:.1f}"
    if quantity.startswith("Ra"):
        return f"{v:.0f}"
    return _ratio(v) if quantity.startswith("U") else _lx(v)


def _percent(v: float | None) -> str:
    return "-" if v is None or not math.isfinite(v) else f"{100 * v:.1f} %"


def _m(v: float) -> str:
    return f"{v:.2f}"


# ---------------------------------------------------------------------------
# the cover
# ---------------------------------------------------------------------------

def _power_rows(rep: ProjectReport) -> list[tuple[str, str]]:
    sc = rep.scene
    total = sc.total_power_w
    rows = [("total power", "unknown (a luminaire file gives no watts)" if total is None
             else f"{total:g} W")]
    ref = sc.reference_power_density(rep.result)
    if ref is None:
        rows.append(("power density", "- (no planar surface faces up)"))
    elif ref["w_m2"] is None:
        rows.append(("power density", f"unknown, over {ref['surface']}"))
    else:
        per = ref["w_m2_per_100lx"]
        tail = "" if per is None else f", {per:.2f} W/m\u00b2 per 100 lx"
        rows.append(("power density", f"{ref['w_m2']:.2f} W/m\u00b2{tail} ({ref['power_w']:g} W "
                                      f"of {ref['luminaires_counted']} of "
                                      f"{ref['luminaires_placed']} luminaires over "
                                      f"{ref['surface']}, {ref['area_m2']:.2f} m\u00b2)"))
    return rows


def _maintenance_rows(factors) -> list[tuple[str, str]]:
    """(label, value) rows of CIE 97 maintenance factors (``luxkit.scene``'s
    ``MaintenanceFactors``: llmf, lsf, lmf, rsmf, sources, mf); none without them."""
    if factors is None:
        return []
    rows = []
    for key in ("llmf", "lsf", "lmf", "rsmf"):
        source = factors.sources.get(key, "")
        rows.append((key.upper(), f"{getattr(factors, key):g}" + (f" ({source})" if source
                                                                 else "")))
    rows.append(("MF = LLMF x LSF x LMF x RSMF", f"{factors.mf:.3f} (CIE 97:2005)"))
    return rows


def _maintenance_text(rep: ProjectReport) -> str:
    sc = rep.scene
    mfs = sorted({float(lum.maintenance_factor) for lum in sc.luminaires})
    text = f"{sc.maintenance_factor:g}"
    if mfs and mfs != [float(sc.maintenance_factor)]:
        text = ", ".join(f"{m:g}" for m in mfs) + " (by luminaire entry, see the schedule)"
    return text


def _calculation_text(rep: ProjectReport) -> str:
    if rep.result.interreflections:
        return "total light: direct + interreflected"
    shadows = ", with shadows" if rep.shadows and rep.scene.occluders else ""
    return f"direct light only{shadows}"


def _project_facts(rep: ProjectReport) -> Facts:
    sc = rep.scene
    rows = [("project", rep.title), ("date", rep.date),
            ("scene file", Path(sc.source).name),
            ("luminaires", f"{len(sc.luminaires)} ({len(_types(sc))} types)"),
            ("maintenance factor", _maintenance_text(rep))]
    rows += [(f"  {k}", v) for k, v in rep.maintenance_factors]
    rows += _power_rows(rep)
    rows.append(("calculation", _calculation_text(rep)))
    return Facts("Project", tuple(rows))


def _surface_checks(rep: ProjectReport, name: str) -> list[ComplianceCheck]:
    return [c for c in rep.compliance if c.subject == name]


def _verdict(checks: list[ComplianceCheck]) -> str:
    if not checks:
        return "-"
    if any(c.passed is False for c in checks):
        return "FAIL"
    return "open" if any(c.passed is None for c in checks) else "pass"


def _kind(s: SurfaceReport) -> str:
    mode = s.surface.mode
    what = "grid" if isinstance(s.surface.surface, Grid) else "mesh"
    return what if mode == "planar" else f"{what}, {mode}"


def _results_table(rep: ProjectReport) -> Table:
    header = (("surface", "kind", "Emin lx", "Em lx", "Emax lx", "U0", "Ud", "UGR",
               "requirement", "result"),)
    rows = []
    for s in rep.surfaces:
        st = s.stats
        checks = _surface_checks(rep, s.name)
        req = "; ".join(_requirement_text(c) for c in checks) or "-"
        rows.append((s.name, _kind(s), _lx(st.e_min_lx), _lx(st.e_avg_lx), _lx(st.e_max_lx),
                     _ratio(st.u0), _ratio(st.ud), "", req, _verdict(checks)))
    checks = [c for c in rep.compliance if c.quantity.startswith("UGR")]
    if rep.observers or checks:
        ugr = [g.ugr for g in rep.observers if g.ugr is not None]
        req = "; ".join(_requirement_text(c) for c in checks) or "-"
        who = f"{len(rep.observers)} observer(s)" if rep.observers else "no observer"
        rows.append((who, "UGR, CIE 117", "", "", "", "", "",
                     f"{max(ugr):.1f}" if ugr else "-", req, _verdict(checks)))
    note = ("Em: maintained average illuminance (area-weighted), U0 = Emin / Em, "
            "Ud = Emin / Emax; UGR: the highest of the observers'."
            + ("" if rep.compliance else " The scene file names no requirements."))
    return Table("Results", header, tuple(rows), note=note)


def _compliance_table(rep: ProjectReport) -> Table:
    header = (("subject", "quantity", "required", "computed", "result", "source / note"),)
    rows = tuple((c.subject, c.quantity, _requirement_text(c).split(" ", 1)[1],
                  _value(c.computed, c.quantity), _check_verdict(c),
                  "; ".join(x for x in (c.source, c.note) if x) or "-")
                 for c in rep.compliance)
    return Table("Requirements and compliance", header, rows)


def _observer_table(rep: ProjectReport) -> Table:
    header = (("observer", "eye x, y, z (m)", "view", "UGR", "L_b cd/m\u00b2", "L_b from",
               "seen"),)
    rows = tuple((g.name, ", ".join(_m(x) for x in g.position_m),
                  ", ".join(f"{x + 0.0:.2f}" for x in g.view),
                  "-" if g.ugr is None else f"{g.ugr:.1f}",
                  f"{g.background_luminance_cd_m2:.1f}", g.background_source,
                  str(g.luminaires_seen)) for g in rep.observers)
    return Table("UGR at the observers (CIE 117)", header, rows,
                 note="UGR by the CIE 117 formula at each eye; L_b the background luminance.")


def _cover(rep: ProjectReport, omitted: list[str]) -> Section:
    blocks: list[Block] = [_project_facts(rep), _results_table(rep)]
    if rep.compliance:
        blocks.append(_compliance_table(rep))
    if rep.observers:
        blocks.append(_observer_table(rep))
    view = _view_picture(rep, omitted)
    if view is not None:
        blocks.append(view)
    return Section("Summary", tuple(blocks), new_page=False)


# ---------------------------------------------------------------------------
# the luminaire schedule
# ---------------------------------------------------------------------------

def _types(scene) -> dict[str, Distribution]:
    """The luminaire files of a scene (as the schedule names them) and a distribution each."""
    out: dict[str, Distribution] = {}
    for e in scene.entries:
        if e.luminaires:
            out.setdefault(e.file, e.luminaires[0].dist)
    listed = {id(lum) for e in scene.entries for lum in e.luminaires}
    for lum in scene.luminaires:
        if id(lum) not in listed:
            out.setdefault(str(lum.dist.meta.source), lum.dist)
    return out


def _schedule_table(rep: ProjectReport) -> Table:
    header = (("luminaire", "file", "count", "lm each", "W each", "lm/W", "W", "z m", "aim",
               "tilt\u00b0", "MF"),)
    rows = []
    for r in rep.scene.schedule():
        eff = "-" if not r.input_watts else f"{r.flux_lm / r.input_watts:.0f}"
        aim = ", ".join(f"{x + 0.0:.2f}" for x in np.round(r.aim_direction, 2) + 0.0)
        rows.append((r.name, Path(r.file).name, str(r.count), f"{r.flux_lm:.0f}",
                     "-" if r.input_watts is None else f"{r.input_watts:g}",
                     eff, "-" if r.power_w is None else f"{r.power_w:g}",
                     _m(r.mounting_height_m), aim, f"{r.tilt_deg:.0f}",
                     f"{r.maintenance_factor:g}"))
    total = rep.scene.total_power_w
    note = (f"{len(rep.scene.luminaires)} luminaires, total power "
            + ("unknown" if total is None else f"{total:g} W")
            + ". lm each: initial luminaire flux (the file's, or the scene's flux_lm); "
              "z: height of the photometric centre; aim: direction of the photometric axis.")
    return Table("Luminaire schedule", header, tuple(rows), note=note)


def _type_facts(file: str, dist) -> Facts:
    meta = dist.meta
    flux = luminous_flux(dist)
    watts = input_watts(dist)
    eff = efficacy_lm_per_w(dist, flux_lm=flux)
    ratios = output_ratios(dist)
    beams = principal_beams(dist)
    beam = ", ".join(f"{p} {b:.0f}\u00b0" for p, b in zip(beams.planes, beams.beam_deg)
                     if math.isfinite(b)) or "-"
    rows = [("file", Path(file).name),
            ("luminaire", meta.luminaire or "-"),
            ("manufacturer", meta.manufacturer or "-"),
            ("luminaire flux", f"{flux:.0f} lm"),
            ("input power", "-" if watts is None else f"{watts:g} W"),
            ("efficacy", "-" if eff is None else f"{eff:.1f} lm/W"),
            ("beam angle (IES)", beam),
            ("DLOR / ULOR", f"{_percent(ratios.dlor)} / {_percent(ratios.ulor)}")]
    return Facts(meta.luminaire or Path(file).name, tuple(rows), width=0.6)


def _schedule(rep: ProjectReport) -> Section:
    blocks: list[Block] = [_schedule_table(rep)]
    for file, dist in _types(rep.scene).items():
        blocks.append(_type_facts(file, dist))
        blocks.append(Picture(f"Polar curve ({curve_unit(dist)})", partial(draw_polar, dist),
                              1.0, width=0.4))
    return Section("Luminaires", tuple(blocks))


# ---------------------------------------------------------------------------
# the surfaces
# ---------------------------------------------------------------------------

def _where(s: SurfaceReport) -> str:
    surf = s.surface.surface
    if isinstance(surf, Grid):
        lu, lv = (float(np.linalg.norm(x)) for x in (surf.area_u, surf.area_v))
        du, dv = surf.spacing
        z = float(surf.points[:, 2].mean())
        border = f", {surf.border_m:g} m border left out" if surf.border_m else ""
        return (f"grid {_m(lu)} m x {_m(lv)} m at z = {_m(z)} m, {surf.shape[0]} x "
                f"{surf.shape[1]} points {du:.2f} m x {dv:.2f} m apart{border}")
    mesh = s.surface.mesh or "-"
    return f"mesh {mesh!r}, at its {surf.at} ({len(surf.points)} points)"


def _surface_facts(rep: ProjectReport, s: SurfaceReport) -> Facts:
    st = s.stats
    points = f"{st.points}"
    kept = s.surface.points_inside if s.surface.keep_inside else 0
    if kept:
        points += f" ({kept} inside objects, kept: keep_inside)"
    elif s.points_excluded is not None:
        points += f" ({s.points_excluded} inside objects left out)" if s.points_excluded \
            else " (none inside objects)"
    rows = [("surface", _where(s)), ("mode", s.surface.mode),
            ("area", f"{st.area_m2:.2f} m\u00b2"), ("points", points),
            ("Emin / Em / Emax", f"{_lx(st.e_min_lx)} / {_lx(st.e_avg_lx)} / "
                                 f"{_lx(st.e_max_lx)} lx"),
            ("U0 / Ud", f"{_ratio(st.u0)} / {_ratio(st.ud)}")]
    if s.direct_stats is not None and s.indirect_stats is not None:
        rows.append(("Em direct / interreflected", f"{_lx(s.direct_stats.e_avg_lx)} / "
                                                   f"{_lx(s.indirect_stats.e_avg_lx)} lx"))
    for c in _surface_checks(rep, s.name):
        rows.append((_requirement_text(c), f"{_value(c.computed, c.quantity)}: "
                     f"{_check_verdict(c)}"
                     + (f" ({c.note})" if c.note else "")))
    return Facts("Results", tuple(rows))


#: What the plan's marks are (the note under every plan).
PLAN_LEGEND = ("Isolux lines labelled in lx over the false colour; circles: luminaires "
               "(photometric centre), arrows: to where a tilted luminaire's axis meets the "
               "plane; grey: walls, openings and objects; dashed: the calculation area. "
               "Axes in metres, to scale.")


def _plan_blocks(s: SurfaceReport, plan: Plan) -> tuple[Block, ...]:
    aspect = min(1.1, plan_aspect(plan, PLAN_WIDTH_PT))
    what = {"plan": "Plan", "elevation": "Elevation", "view": "View"}[plan.frame.view]
    levels = ", ".join(f"{v:g}" for v in plan.levels) or "none"
    pic = Picture(f"{what} of {s.name} (isolux lines at {levels} lx)",
                  partial(draw_plan, plan), aspect, note=PLAN_LEGEND)
    vt = value_table(plan)
    header = (("y \\ x (m)" if plan.frame.view == "plan" else "up \\ across (m)",)
              + tuple(f"{x:.2f}" for x in vt.x_m),)
    rows = tuple((f"{y:.2f}",) + tuple("" if not math.isfinite(v) else _lx(v) for v in row)
                 for y, row in zip(vt.y_m, vt.lux))
    return pic, Table(f"Values on {s.name} (lx)", header, rows, note=vt.note)


def _surface_section(rep: ProjectReport, s: SurfaceReport, omitted: list[str]) -> Section:
    blocks: list[Block] = [_surface_facts(rep, s)]
    plan = surface_plan(rep.scene, s.surface, s.lux, counted=s.counted)
    if plan is None:
        omitted.append(f"{s.name}: no plan (the surface is not flat)")
    else:
        blocks += _plan_blocks(s, plan)
    return Section(f"Surface: {s.name}", tuple(blocks))


# ---------------------------------------------------------------------------
# the 3-D view, the method
# ---------------------------------------------------------------------------

#: The 3-D view's colours run up to this percentile of the illuminance (by area), so a
#: few bright patches (a ceiling just above a luminaire) do not wash the rest out.
RENDER_PERCENTILE = 98.0


def _render_top_lx(result) -> float:
    """The top of the 3-D view's colour scale: :data:`RENDER_PERCENTILE` of the patches'
    (else the surfaces' points') illuminance by area, rounded up to one figure."""
    sol = result.solution
    if sol is not None:
        e, w = sol.direct_lx + sol.indirect_lx, sol.areas_m2
    else:
        e = np.concatenate(result.lux)
        w = np.concatenate([s.surface.weights for s in result.surfaces])
    order = np.argsort(e)
    cum = np.cumsum(np.asarray(w, dtype=float)[order])
    top = float(e[order][np.searchsorted(cum, RENDER_PERCENTILE / 100 * cum[-1])
                        .clip(0, len(e) - 1)])
    if not top > 0:
        return 1.0
    unit = 10.0 ** math.floor(math.log10(top))
    return math.ceil(top / unit - 1e-9) * unit


def _render_image(rep: ProjectReport) -> np.ndarray:
    plotter = viz.result_render(rep.scene, rep.result, size_px=RENDER_SIZE_PX,
                                cmap=PLAN_CMAP, clim_lx=(0.0, _render_top_lx(rep.result)),
                                title=f"{rep.title}: {_calculation_text(rep)}")
    try:
        return np.asarray(plotter.screenshot(return_img=True))
    finally:
        plotter.close()


def _draw_image(image: np.ndarray, fig) -> None:
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.imshow(image, interpolation="antialiased")
    ax.set_axis_off()


def _view_picture(rep: ProjectReport, omitted: list[str]) -> Picture | None:
    """The 3-D view (:func:`luxkit.viz.result_render`), or None with a note when no
    off-screen OpenGL is at hand (a LuxkitWarning says so)."""
    if not rep.render:
        return None
    if rep.result.solution is None and not rep.result.surfaces:
        omitted.append("3-D view: not drawn (the scene has no calculation surfaces)")
        return None
    try:
        image = _render_image(rep)
    except (ImportError, RuntimeError, OSError) as exc:  # no OpenGL: say so, go on
        why = f"3-D view: not drawn ({type(exc).__name__}: {exc})"
        warnings.warn(why, LuxkitWarning, stacklevel=4)
        omitted.append(why)
        return None
    h, w = image.shape[:2]
    what = ("each solver patch in the colour of its total illuminance"
            if rep.result.interreflections else "the direct illuminance on each face")
    return Picture("3-D view in false colour (lx)", partial(_draw_image, image), h / w,
                   note=f"Seen from the front, above: {what} (colours saturate above "
                        f"{_render_top_lx(rep.result):g} lx, the {RENDER_PERCENTILE:g}th "
                        "percentile by area); blue: luminaires and their aim.")


def _method_text(rep: ProjectReport) -> str:
    sc, res = rep.scene, rep.result
    shadows = (" Shadows: the scene's meshes block the light they stand in."
               if rep.shadows and sc.occluders else " No shadows.")
    text = (f"Computed by luxkit {__version__}. Direct light: each luminaire emits the luminous "
            "intensity of its photometric file (interpolated in C and \u03b3), "
            "E = I cos \u03b8 / d\u00b2, from its photometric centre; nearer to a luminous "
            "opening than about 17 times its size the opening itself emits, cut into "
            "sub-sources that each carry the distribution times their share of the opening, "
            "as finely as the distance asks (see Luminous openings; point_source = true "
            f"turns this off).{shadows}")
    if res.interreflections:
        sol = res.solution
        text += (" Interreflections: the meshes reflect diffusely (Lambertian) with the "
                 "reflectances of the scene file; the exchange between them is solved by "
                 f"progressive radiosity on {sol.n_patches} patches until the flux not yet "
                 f"passed on is below {rep.tolerance:g} of the emitted flux (here "
                 f"{sol.residual:.1e}), and the interreflected light at each calculation "
                 "point is gathered from the patches.")
    else:
        text += " No interreflections (no mesh has a reflectance, or they were left out)."
    text += (" Calculation surfaces neither block nor reflect light. Values are maintained: "
             f"the initial illuminance times the maintenance factor ({_maintenance_text(rep)})."
             " Grid points sit at the centres of equal cells no larger than the spacing "
             "(EN 12464-1's p = 0.2 x 5^log10(d) m unless given); Em is area-weighted, "
             "U0 = Emin / Em, Ud = Emin / Emax.")
    return text


def _solver_facts(rep: ProjectReport) -> Facts | None:
    sol = rep.result.solution
    if sol is None:
        return None
    return Facts("Interreflection solver", (
        ("patches", f"{sol.n_patches}"), ("sweeps", f"{sol.iterations}"),
        ("unshot flux", f"{sol.residual:.1e} of the emitted (tolerance {rep.tolerance:g})"),
        ("rays per patch", f"{sol.rays_per_patch}"),
        ("flux emitted / absorbed / escaped", f"{sol.emitted_lm:.0f} / {sol.absorbed_lm:.0f}"
                                              f" / {sol.escaped_lm:.0f} lm"),
        ("time", f"{sol.seconds:.2f} s")))


def _openings_facts(rep: ProjectReport) -> Facts | None:
    """The luminaires whose files give a luminous opening: area or point source, and the
    largest change the area model made to one point's direct light."""
    rows = []
    for r in rep.result.area_sources:
        if r["model"] == "point":
            how = "point source (point_source = true)"
        elif not r["points"]:
            how = f"point source (no point within {_m(r['far_distance_m'])} m)"
        else:
            pct = r["max_correction_pct"]
            how = (f"area source at {r['points']} points within {_m(r['far_distance_m'])} m; "
                   f"largest change {r['max_correction_lx']:+.1f} lx"
                   + ("" if pct is None else f" ({pct:+.1f} %)")
                   + (f" on {r['where']}" if r["where"] else ""))
        rows.append((f"{r['luminaire']} ({r['opening']})", how))
    return Facts("Luminous openings", tuple(rows)) if rows else None


def _method(rep: ProjectReport, omitted: list[str]) -> Section:
    blocks: list[Block] = [Notes("Method", (_method_text(rep),))]
    openings = _openings_facts(rep)
    if openings is not None:
        blocks.append(openings)
    solver = _solver_facts(rep)
    if solver is not None:
        blocks.append(solver)
    blocks.append(Notes("Not modelled", NOT_MODELLED))
    blocks.append(Notes("Warnings", tuple(rep.result.warnings) or
                        ("The calculation gave no warnings.",)))
    if omitted or rep.notes:
        blocks.append(Notes("Not shown", tuple(omitted) + rep.notes))
    return Section("Method and notes", tuple(blocks))


def _scene_digest(scene) -> str | None:
    """sha256 of the scene file's bytes (``scene.files[0]`` when loaded from a file)."""
    files = getattr(scene, "files", [])
    path = Path(files[0]) if files else None
    if path is None or path.name != Path(scene.source).name or not path.is_file():
        return None
    return hashlib.sha256(read_input_bytes(path, what="a scene file")).hexdigest()


def project_sheet(rep: ProjectReport) -> Sheet:
    """The layout of a project report (see the module docstring)."""
    omitted: list[str] = []
    sections = [_cover(rep, omitted), _schedule(rep)]
    sections += [_surface_section(rep, s, omitted) for s in rep.surfaces]
    sections += rep.sections
    sections.append(_method(rep, omitted))
    name = Path(rep.scene.source).name
    return Sheet(rep.title, f"Lighting design report \u00b7 {name} \u00b7 {rep.date}",
                 tuple(sections), name, _scene_digest(rep.scene), __version__,
                 kind="lighting design report")


def project_report(rep: ProjectReport, path: str | os.PathLike, *, paper: str = "a4",
                   force: bool = False) -> Path:
    """Write the project report ``rep`` to ``path`` (.pdf or .html, from the suffix).

    The output must not be one of the scene's input files.

    Examples
    --------
    >>> from luxkit.scene import load_scene
    >>> sc = load_scene("data/scenes/office.toml")                     # doctest: +SKIP
    >>> rep = ProjectReport.build(sc, sc.compute())                    # doctest: +SKIP
    >>> project_report(rep, "office.pdf")                              # doctest: +SKIP
    PosixPath('office.pdf')
    """
    path = Path(path)
    for f in getattr(rep.scene, "input_files", ()):
        if Path(f).exists() and same_file(f, path):
            raise InputError(f"{path}: refusing to overwrite an input file of the scene")
    return render(project_sheet(rep), path, paper=paper, force=force)
