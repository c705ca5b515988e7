"""``luxkit road ROAD.toml``: road lighting per EN 13201-3 (and RP-8) and spacing tables.

Prints, per lane observer, Lavg, Lmin, Lmax, Uo, Ul and TI, the road's figures
(Lavg, Uo, Ul, fTI, REI), the illuminance areas, the RP-8 figures with
``--method rp8`` or ``both`` (or when the road file has ``rp8_class``), and one
verdict line per class (met, or the first criterion that fails, and the best class
met). ``--csv FILE`` writes the grid (L per lane observer and E per point),
``--plan FILE.png|.svg|.pdf`` the plan with the isoluminance lines, ``--report
FILE.pdf|.html`` the report through the datasheet's layout engine.

Spacing table: ``--spacings 20:50:1`` (FROM:TO:STEP, or a list ``20,25,30``) with
optional ``--heights``, ``--overhangs``, ``--tilts`` (lists) gives, for every
combination, the largest spacing that meets the road's classes (``--class``
replaces the carriageway's); a progress bar on stderr on a terminal. JSON:
``luxkit.road.RoadResult.as_dict()`` (``method``, ``field``, ``surface``,
``figures``, ``lanes``, ``areas``, ``compliance``, ``warnings``), ``rp8`` (or
null), ``spacing_table`` (or null) and ``outputs``.
"""

from __future__ import annotations

from dataclasses import replace
from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from cli._app import AllowOutside, Json, Quiet, command, emit, number_list, outputs, warn
from cli._progress import Progress
from luxkit._io import check_outputs, write_atomic
from luxkit.errors import InputError
from luxkit.road import (Road, calculate, calculate_rp8, csv_text, load_road, spacing_table)


class Method(str, Enum):
    en = "en"
    rp8 = "rp8"
    both = "both"


def _print(result, rp8) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console(width=max(100, Console().width or 100))
    road = result.road
    if road.title:
        console.print(road.title, style="bold", markup=False)
    sf = road.surface
    console.print(f"{result.method}: field {result.field_start_m:g}-"
                  f"{result.field_start_m + result.spacing_m:g} m, {len(result.grid.x_m)} "
                  f"points along; surface {sf.name} (Q0 {sf.q0:.3f}, S1 {sf.s1:.2f}); MF "
                  f"{road.maintenance_factor:g}; {result.luminaires_counted} luminaires counted",
                  markup=False)
    lanes = Table(title="luminance per observer (maintained; TI initial)")
    for col in ("observer", "x m", "Lavg cd/m²", "Lmin", "Lmax", "Uo", "Ul", "TI %"):
        lanes.add_column(col, justify="left" if col == "observer" else "right")
    for x in result.lanes:
        lanes.add_row(x.name, f"{x.observer_m[0]:g}", f"{x.l_avg:.3f}", f"{x.l_min:.3f}",
                      f"{x.l_max:.3f}", f"{x.uo:.2f}", f"{x.ul:.2f}", f"{x.ti_pct:.1f}")
    console.print(lanes)
    f = result.figures
    console.print(f"road: Lavg {f['Lavg']:.3f} cd/m², Uo {f['Uo']:.2f}, Ul {f['Ul']:.2f}, "
                  f"fTI {f['fTI']:.1f} %, REI {f['REI']:.2f}", markup=False)
    areas = Table(title="illuminance (maintained, lx)")
    for col in ("area", "class", "Eavg", "Emin", "Emax", "Uo", "Ehs avg", "Esc min", "Ev min"):
        areas.add_column(col, justify="left" if col in ("area", "class") else "right")
    for a in result.areas:
        g = a.figures
        opt = [f"{g[k]:.2f}" if k in g else "-" for k in ("Ehs_avg", "Esc_min", "Ev_min")]
        areas.add_row(a.name, a.lighting_class or "-", f"{g['Eavg']:.2f}", f"{g['Emin']:.2f}",
                      f"{g['Emax']:.2f}", f"{g['Uo']:.2f}", *opt)
    console.print(areas)
    if rp8 is not None:
        r = rp8.figures
        console.print(f"RP-8: Lavg {r['Lavg']:.3f} cd/m², Lavg/Lmin {r['Lavg/Lmin']:.2f}, "
                      f"Lmax/Lmin {r['Lmax/Lmin']:.2f}, Lv,max/Lavg {r['Lv,max/Lavg']:.3f}, "
                      f"Eavg {r['Eavg']:.2f} lx, Eavg/Emin {r['Eavg/Emin']:.2f}", markup=False)
    for c in result.compliance + (rp8.compliance if rp8 is not None else ()):
        console.print(f"{c.area}: {c.summary()}", markup=False)


def _print_table(table) -> None:
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"spacing table: largest spacing meeting {', '.join(table.classes)}")
    for col in ("height m", "overhang m", "tilt °", "spacing m", "next step fails on"):
        t.add_column(col, justify="left" if col.startswith("next") else "right")
    for r in table.rows:
        t.add_row(f"{r.height_m:g}", f"{r.overhang_m:g}", f"{r.tilt_deg:g}",
                  "none" if r.spacing_m is None else f"{r.spacing_m:g}",
                  "-" if r.next_spacing_m is None else
                  f"{r.next_spacing_m:g} m: {r.next_failure or 'meets'}")
    Console(width=max(100, Console().width or 100)).print(t)


def _spacing_table(road: Road, lighting_class, spacings, heights, overhangs, tilts):
    with Progress() as bar:
        return spacing_table(road, lighting_class, spacings_m=spacings, heights_m=heights,
                             overhangs_m=overhangs, tilts_deg=tilts,
                             progress=lambda done, total: bar("road calculations", done, total))


def _write_outputs(result, rp8, road_file: Path, csv_out, plan, report, force: bool) -> list:
    written = []
    if csv_out is not None:
        write_atomic(csv_out, csv_text(result), force=force)
        written.append(csv_out)
    if plan is not None:
        from luxkit.road.plan import save_plan

        save_plan(result, plan)
        written.append(plan)
    if report is not None:
        from luxkit.road.report import road_report

        road_report(result, report, rp8=rp8, source=road_file, force=force)
        written.append(report)
    return written


@command("road")
def road_command(
    road_file: Annotated[Path, typer.Argument(help="A road file (TOML): cross-section, pole "
                                                   "rows, surface, classes.")],
    json: Json = False,
    quiet: Quiet = False,
    method: Annotated[Method, typer.Option(
        "--method", help="en (EN 13201-3), rp8 (ANSI/IES RP-8) or both; default en, and "
                         "RP-8 too when the road file has rp8_class.")] = Method.en,
    lighting_class: Annotated[Optional[str], typer.Option(
        "--class", help="EN 13201-2 class of the carriageway (M1-M6, C0-C5), replacing the "
                        "road file's.")] = None,
    csv_out: Annotated[Optional[Path], typer.Option(
        "--csv", help="Write the grid: L per lane observer and E at every point.")] = None,
    plan: Annotated[Optional[Path], typer.Option(
        "--plan", help="Write the plan with isoluminance lines (.png, .svg, .pdf).")] = None,
    report: Annotated[Optional[Path], typer.Option(
        "--report", help="Write the road report (.pdf or .html).")] = None,
    spacings: Annotated[Optional[str], typer.Option(
        "--spacings", help="Spacing table over these spacings (m): FROM:TO:STEP or "
                           "A,B,C.")] = None,
    heights: Annotated[Optional[str], typer.Option(
        "--heights", help="Spacing table: mounting heights to try (m), A,B,C or "
                          "FROM:TO:STEP.")] = None,
    overhangs: Annotated[Optional[str], typer.Option(
        "--overhangs", help="Spacing table: overhangs to try (m).")] = None,
    tilts: Annotated[Optional[str], typer.Option(
        "--tilts", help="Spacing table: tilts to try (deg).")] = None,
    force: Annotated[bool, typer.Option(
        "--force", help="Allow replacing read-only outputs.")] = False,
    allow_outside: AllowOutside = False,
) -> None:
    """Road lighting: luminance, TI, uniformities and illuminance per EN 13201-3 (and
    RP-8), checked against EN 13201-2 / RP-8 classes; spacing tables with --spacings."""
    road = load_road(road_file, allow_paths=allow_outside or None)
    if lighting_class is not None:
        road = replace(road, lighting_class=lighting_class)
    wanted = [p for p in (csv_out, plan, report) if p is not None]
    check_outputs(wanted, [road_file, *(r.file for r in road.rows if r.file)], force=force)
    sweep = [number_list(t, o) for t, o in ((spacings, "--spacings"), (heights, "--heights"),
                                         (overhangs, "--overhangs"), (tilts, "--tilts"))]
    if any(v is not None for v in sweep[1:]) and sweep[0] is None:
        raise InputError("--heights, --overhangs and --tilts need --spacings (the spacing "
                         "table's steps)")
    result = calculate(road)
    want_rp8 = method in (Method.rp8, Method.both) or (method == Method.en and road.rp8_class)
    rp8 = calculate_rp8(road) if want_rp8 else None
    table = _spacing_table(road, lighting_class, *sweep) if sweep[0] is not None else None
    written = _write_outputs(result, rp8, road_file, csv_out, plan, report, force)
    doc = {**result.as_dict(), "rp8": None if rp8 is None else rp8.as_dict(),
           "spacing_table": None if table is None else table.as_dict(),
           "outputs": outputs(written)}
    doc["warnings"] = list(result.warnings) + [w for w in (rp8.warnings if rp8 else ())
                                               if w not in result.warnings]

    def text() -> None:
        _print(result, rp8)
        if table is not None:
            _print_table(table)
        for p in written:
            typer.echo(f"wrote {p}")

    emit(doc, json=json, quiet=quiet, text=text)
    if not json:
        for note in doc["warnings"]:
            warn(note)
