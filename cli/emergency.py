"""``luxkit emergency SCENE`` and ``luxkit emergency-spacing FILE``: emergency lighting per
EN 1838:2013 / 2024 and NFPA 101.

``luxkit emergency`` reads a scene file with its emergency tables
(:mod:`luxkit.emergency.parse`: ``[[escape_route]]``, ``[[open_area]]``,
``[[high_risk_area]]``, ``[[safety_point]]``, the emergency keys of ``[[luminaire]]``),
computes the direct light of the emergency luminaires and prints, per route, area and
point, its figures and the verdict of each rule set (``--rules``, default the scene's
``[emergency] rules`` or both EN 1838 editions; the output names the edition), the
criteria that fail, the glare check per luminaire and the rated durations. It is its own
command, not a mode of ``luxkit illuminance``: its light is the emergency-mode
photometry, direct only, on its own calculation points, and its result is a verdict.
``--plan FILE`` writes the plan picture, ``--report FILE.pdf|.html`` the report section.
JSON: :meth:`luxkit.emergency.EmergencyResult.as_dict` and ``outputs``.

``luxkit emergency-spacing FILE --heights 2.5,3,4`` gives, per mounting height, the
largest spacing along a route (``--width``), from a luminaire to an end wall and on an
open area (:func:`luxkit.emergency.spacing_table`, resolution 0.01 m). A ``.gldf``
gives its emergency emitters; another file is the emergency photometry itself, or with
``--factor`` the normal photometry times the emergency ballast lumen factor.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from cli._app import AllowOutside, Json, Quiet, command, emit, number_list, outputs
from cli._progress import Progress
from luxkit._io import check_outputs
from luxkit.emergency import (RULE_SETS, SPACING_CASES, EmergencyResult, check,
                              load_emergency, spacing_table)
from luxkit.errors import InputError
from luxkit.formats import read
from luxkit.formats.gldf import read_gldf
from luxkit.photometry import luminous_flux
from luxkit.scene import ResourceLimits

_RULES_HELP = ", ".join(RULE_SETS)


def _rules(text: Optional[str]) -> list[str] | None:
    if text is None:
        return None
    keys = [k.strip() for k in text.split(",") if k.strip()]
    if not keys:
        raise InputError(f"--rules: expected rule sets {_RULES_HELP}, found {text!r}")
    return keys


def _fmt(x) -> str:
    if x is None:
        return "-"
    return "inf" if x == float("inf") else f"{x:.3g}"


def _print(result: EmergencyResult) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console(width=max(110, Console().width or 110))
    scene = result.plan.scene
    if scene.title:
        console.print(scene.title, style="bold", markup=False)
    console.print(f"{len(result.plan.luminaires)} emergency luminaires; "
                  + " ".join(result.calculation.notes), markup=False)
    table = Table(title="emergency lighting (lx; Emin: centre line, core or vertical at "
                        "the point)")
    for col in ("target", "kind", "Emin", "band min", "zone min", "Eavg", "Emax/Emin",
                *(a.rules.name for a in result.assessments)):
        table.add_column(col, justify="left" if col in ("target", "kind") else "right")
    for t in result.targets:
        f = t.figures
        if t.kind == "route":
            values = (f["centre_min_lx"], f["band_min_lx"], f["zone_min_lx"], f["path_avg_lx"],
                      f["centre_ratio"])
        elif t.kind == "safety_point":
            values = (f["ev_lx"], None, None, None, None)
        else:
            values = (f["min_lx"], None, None, f["avg_lx"], f["ratio"])
        verdicts = []
        for a in result.assessments:
            ok = result.target_passed(t.name, t.kind, a)
            verdicts.append("-" if ok is None else ("pass" if ok else "FAIL"))
        table.add_row(t.name, t.kind.replace("_", " "), *(_fmt(v) for v in values), *verdicts)
    console.print(table)
    for a in result.assessments:
        console.print(a.summary(), style="bold", markup=False)
        for line in a.failures():
            console.print(f"  {line}", markup=False)
        if a.glare:
            worst = max(a.glare, key=lambda g: g.max_cd / g.limit_cd)
            console.print(f"  glare ({a.rules.glare_clause}): {len(a.glare)} luminaires, "
                          f"highest {worst.max_cd:.0f} cd of {worst.limit_cd:g} allowed "
                          f"({worst.luminaire}, {worst.mounting_height_m:.2f} m)", markup=False)


def _write(result: EmergencyResult, scene_file: Path, plan, report, force: bool) -> list:
    written = []
    if plan is not None:
        from luxkit.emergency.plan import save_plan

        save_plan(result, plan)
        written.append(plan)
    if report is not None:
        from luxkit.emergency.report import emergency_report

        emergency_report(result, report, source=scene_file, force=force)
        written.append(report)
    return written


@command("emergency")
def emergency_command(
    scene_file: Annotated[Path, typer.Argument(help="A scene file (TOML) with "
                                                    "[[escape_route]], [[open_area]], "
                                                    "[[high_risk_area]] or [[safety_point]] "
                                                    "tables and emergency luminaires.")],
    json: Json = False,
    quiet: Quiet = False,
    rules: Annotated[Optional[str], typer.Option(
        "--rules", help=f"Rule sets to check, comma-separated: {_RULES_HELP} (default: the "
                        "scene's [emergency] rules, else both EN 1838 editions).")] = None,
    plan: Annotated[Optional[Path], typer.Option(
        "--plan", help="Write the plan picture with the minimum points (.png, .svg, "
                       ".pdf).")] = None,
    report: Annotated[Optional[Path], typer.Option(
        "--report", help="Write the emergency lighting report (.pdf or .html).")] = None,
    no_shadows: Annotated[bool, typer.Option(
        "--no-shadows", help="Let light pass through the meshes (not an EN 1838 "
                             "calculation; for comparison).")] = False,
    limit: Annotated[Optional[list[str]], typer.Option(
        "--limit", help="Raise (or lower) a scene size limit, NAME=N (points, pairs, ...). "
                        "Repeatable.")] = None,
    force: Annotated[bool, typer.Option(
        "--force", help="Allow replacing read-only outputs.")] = False,
    allow_outside: AllowOutside = False,
) -> None:
    """Emergency lighting: escape routes, open areas, high-risk areas and safety points
    per EN 1838:2013 / 2024 and NFPA 101 (direct light, pass/fail per target)."""
    em = load_emergency(scene_file, allow_paths=allow_outside or None,
                        limits=ResourceLimits.from_strings(limit))
    wanted = [p for p in (plan, report) if p is not None]
    check_outputs(wanted, em.scene.input_files, force=force)
    result = check(em, _rules(rules), shadows=not no_shadows)
    written = _write(result, scene_file, plan, report, force)
    doc = {**result.as_dict(), "outputs": outputs(written)}

    def text() -> None:
        _print(result)
        for p in written:
            typer.echo(f"wrote {p}")

    emit(doc, json=json, quiet=quiet, text=text)  # the warnings: the LuxkitWarnings raised


def _emergency_light(path: Path, factor: Optional[float], allow_paths):
    """(distribution, flux override or None, what it is) of the spacing table's file."""
    if path.suffix.lower() == ".gldf" and factor is None:
        return read_gldf(path, emergency=True), None, "the GLDF's emergency emitters"
    dist = read(path, allow_paths=allow_paths)
    if factor is None:
        return dist, None, "the file (emergency photometry)"
    if not 0 < factor <= 1:
        raise InputError(f"--factor: expected an emergency ballast lumen factor in (0, 1], "
                         f"found {factor:g}")
    return dist, factor * float(luminous_flux(dist)), f"the file x EBLF {factor:g}"


def _print_table(table, what: str) -> None:
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"spacing table ({RULE_SETS[table.rules].name}; route {table.width_m:g} m "
                    f"wide; {table.flux_lm:.4g} lm from {what}; MF "
                    f"{table.maintenance_factor:g}; to {table.resolution_m:g} m)")
    for col in ("height m", "case", "spacing m", "next step fails on"):
        t.add_column(col, justify="left" if col in ("case", "next step fails on") else "right")
    for r in table.rows:
        nxt = r.note or (f"{r.next_spacing_m:g} m: {r.next_failure}"
                         if r.next_spacing_m is not None else "-")
        t.add_row(f"{r.height_m:g}", r.case.replace("_", " "),
                  "none" if r.spacing_m is None else f"{r.spacing_m:g}", nxt)
    Console(width=max(110, Console().width or 110)).print(t)


@command("emergency-spacing")
def emergency_spacing_command(
    file: Annotated[Path, typer.Argument(help="An emergency luminaire's photometry (IES, "
                                              "LDT, TM-33, or a GLDF with emergency "
                                              "emitters).")],
    json: Json = False,
    quiet: Quiet = False,
    heights: Annotated[str, typer.Option(
        "--heights", help="Mounting heights above the floor (m): A,B,C or "
                          "FROM:TO:STEP.")] = "2.5,3,4",
    width: Annotated[float, typer.Option(
        "--width", help="Route width (m).")] = 2.0,
    rules: Annotated[str, typer.Option(
        "--rules", help=f"The rule set: {_RULES_HELP}.")] = "en1838-2013",
    cases: Annotated[str, typer.Option(
        "--cases", help=f"Cases, comma-separated: {', '.join(SPACING_CASES)}.")]
    = ",".join(SPACING_CASES),
    factor: Annotated[Optional[float], typer.Option(
        "--factor", help="Emergency ballast lumen factor applied to the file's flux (the "
                         "file is then the normal photometry).")] = None,
    c_along: Annotated[float, typer.Option(
        "--c-along", help="The C plane along the route (deg): 0 = C0-C180 along it, 90 = "
                          "across.")] = 0.0,
    mf: Annotated[float, typer.Option(
        "--mf", help="Maintenance (ageing) factor of the emergency light.")] = 1.0,
    allow_outside: AllowOutside = False,
) -> None:
    """Spacing tables of an emergency luminaire: the largest spacing along an escape route,
    to an end wall and on an open area, per mounting height (EN 1838 or NFPA 101)."""
    dist, flux, what = _emergency_light(file, factor, allow_outside or None)
    hs = number_list(heights, "--heights") or []
    case_list = [c.strip().replace("-", "_") for c in cases.split(",") if c.strip()]
    with Progress() as bar:
        table = spacing_table(dist, hs, width, rules=rules, cases=case_list,
                              c_along_deg=c_along, maintenance_factor=mf, flux_lm=flux,
                              progress=lambda done, total: bar("spacing rounds", done, total))
    doc = {**table.as_dict(), "emergency_light": what, "warnings": []}
    emit(doc, json=json, quiet=quiet, text=lambda: _print_table(table, what))
