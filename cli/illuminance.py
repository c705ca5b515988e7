"""``luxkit illuminance``: illuminance on a scene's surfaces, or direct light at given points.

Two forms:

- ``luxkit illuminance SCENE.toml [--json] [--csv FILE] [--out FILE.vtk|.ply]
  [--report FILE.pdf|.html] [--imperial] [--shadows/--no-shadows] [--direct-only]``:
  ``--report`` writes the project report (:mod:`luxkit.report.project`, SI units);
  when a mesh has a
  ``reflectance``, every figure is total light (direct + diffuse
  interreflections, :meth:`luxkit.scene.Scene.compute`), the surface table adds
  the direct and indirect Eavg beside it, and a table of the reflecting meshes
  gives their mean reflectance, Eavg and luminance L = rho E / pi (cd/m², also
  with ``--imperial``) with the solver's patches, sweeps, residual and time.
  JSON adds ``interreflections``, ``direct`` and ``indirect`` (``{"surfaces":
  [...]}`` with the statistics per surface), ``meshes`` and ``solver``; the CSV
  adds ``direct_lux`` and ``indirect_lux`` columns; the VTK/PLY adds
  ``direct_illuminance_lx``, ``indirect_illuminance_lx`` and ``luminance_cd_m2``
  (0 on grids); ``--view FILE.html`` writes the scene in 3-D as an offline page
  (:func:`luxkit.viewer.write_scene_viewer`: each surface in false colour, the value on
  hover). ``--direct-only`` gives the report of the scene without
  reflectances. A progress bar on stderr (a terminal) shows each stage once a run
  takes over a second; a run that must compile the kernels first says so on
  stderr. The luminaire schedule (file, count, flux,
  watts, mounting height, aim per ``[[luminaire]]`` table, the total power),
  then per surface the area, points, Emin, Eavg, Emax, U0 = Emin/Eavg,
  Ud = Emin/Emax, then one power density line: the power of
  :meth:`luxkit.scene.Scene.reference_luminaires` over the area of
  :meth:`luxkit.scene.Scene.reference_surfaces` (W/m² and W/m² per 100 lx of
  their Eavg; W/ft² and W/ft² per 10 fc with ``--imperial``), saying which
  luminaires ("all 7 luminaires (downlight x6, desk light)", "1 of 4 luminaires
  (pole[1])") and which surfaces it counted, then a
  ``luxkit: warning:`` line on stderr per :attr:`luxkit.scene.SceneResult.warnings`
  (a surface lit only from behind, a luminaire the meshes block, a power density
  that counts luminaires standing beyond its area). ``-q`` prints
  nothing (the files of ``--csv``/``--out`` are still written). JSON: ``outputs``
  (``path``, ``bytes`` of each file written); ``area_sources`` (one row per
  ``[[luminaire]]`` whose file gives a luminous opening: :func:`luxkit.scene.parts.area_sources`,
  also printed as a table after the schedule: area or point source, the distance within
  which it is an area, the points that got the area model and the largest near-field
  correction of the direct light, lux and percent, with its surface); ``luminaires`` stays the
  number of placed luminaires; the schedule is ``luminaire_schedule``, with
  ``total_power_w`` (null if any file gives no watts), ``power_density``
  (``surface``: the names joined by " + ", ``surfaces``, ``area_m2``,
  ``luminaires``: the names of those counted, ``luminaires_counted``,
  ``luminaires_placed``, ``power_w``, ``w_m2``, ``w_m2_per_100lx``, SI also
  with ``--imperial``; null without a reference area), per surface
  ``power_density_w_m2`` and ``power_density_w_m2_per_100lx`` (the figures on
  the reference surfaces' rows, null on the others) and ``warnings``. Each
  ``[[observer]]`` gets its UGR (CIE 117, :meth:`luxkit.scene.Scene.observer_glare`)
  in a table after the surfaces, and in JSON ``observers``: ``name``, ``position``,
  ``view``, ``ugr``, ``background_luminance_cd_m2``, ``background_source``,
  ``luminaires_seen``, ``luminaires_hidden`` (in the field but behind a mesh), an
  empty list without observers. When the luminaires have spectra (a ``[[luminaire]]``
  ``spectrum``, or the file's: TM-33, GLDF), a table gives the melanopic EDI
  (CIE S 026, lx) per surface next to the photopic figures, each spectrum's
  melanopic DER and, per observer, the vertical illuminance at the eye and its
  melanopic EDI (JSON ``melanopic``: :meth:`luxkit.colour.exposure.SceneMelanopic.as_dict`;
  reflectances are treated as spectrally neutral, a note says so). A scene above
  the size limits (:class:`luxkit.scene.ResourceLimits`) is refused before it is
  computed; ``--limit NAME=N`` raises one. ``--csv`` and ``--out`` are streamed.
  ``--workers N`` (a local dask cluster) or ``--scheduler tcp://HOST:PORT``
  computes the direct light in chunks of points on dask workers (the extra
  ``luxkit[dask]``; the same figures, bit for bit; interreflections stay here);
- ``luxkit illuminance --luminaire FILE --position X,Y,Z [--aim X,Y,Z |
  --direction X,Y,Z] [--spin DEG] --points FILE.csv [--json]``: the CSV holds
  ``x,y,z,nx,ny,nz`` per line; prints one illuminance per line (or JSON
  ``{"lux": [...]}`` in input order, with ``outputs`` and ``warnings``).
"""

from __future__ import annotations

import csv
import io
import warnings
from pathlib import Path
from typing import Annotated, Optional

import numpy as np
import typer

import luxkit
from cli._app import (AllowOutside, Json, Quiet, command, emit, fail, notice, outputs, plain,
                      warn)
from cli._progress import Progress
from cli._source import Emitter, Variant, read_source
from luxkit import _jit, _radiosity_kernels
from luxkit._dask import client as dask_client, usage_problem as dask_usage_problem
from luxkit._input import read_input_bytes
from luxkit._io import check_outputs
from luxkit.emergency import EMERGENCY_HOOK, check, plan_problem
from luxkit.errors import InputError, LuxkitWarning, quote
from luxkit.glare import ugr_text
from luxkit.illuminance import Luminaire, illuminance, kernels_compiled
from luxkit.scene import ResourceLimits, load_scene, tilt_files
from luxkit.surfaces import write_points_csv, write_surfaces
from luxkit.units import FOOT_M, UNITS
from luxkit.viewer import write_scene_viewer

#: lux per foot-candle and square metres per square foot, from luxkit's unit table
LUX_PER_FC = UNITS["fc"].factor
M2_PER_FT2 = FOOT_M ** 2


def _triple(text: str | None, option: str) -> np.ndarray | None:
    if text is None:
        return None
    parts = [p for p in text.replace(";", ",").split(",")]
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        vals = []
    if len(vals) != 3 or not all(np.isfinite(vals)):
        raise InputError(f"{option}: expected X,Y,Z (3 numbers), found {text!r}")
    return np.array(vals)


def read_points_csv(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Points and normals from a CSV of x,y,z,nx,ny,nz (a header line is allowed).

    Only a regular file of at most 64 MB is read (``LUXKIT_MAX_INPUT_MB``).
    """
    try:
        text = read_input_bytes(path, what="a points CSV file").decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(f"{path}: not UTF-8 text") from None
    rows = []
    for lineno, row in enumerate(csv.reader(io.StringIO(text)), 1):
        cells = [c.strip() for c in row]
        if not cells or all(not c for c in cells) or cells[0].startswith("#"):
            continue
        try:
            vals = [float(c) for c in cells]
        except ValueError:
            if _space_separated(cells):
                raise InputError(f"{path}:{lineno}: expected commas between the 6 numbers "
                                 f"x,y,z,nx,ny,nz, found {quote(cells[0])}") from None
            if not rows and lineno == 1:  # a header
                continue
            raise InputError(f"{path}:{lineno}: expected 6 numbers x,y,z,nx,ny,nz, found "
                             f"{quote(','.join(cells))}") from None
        if len(vals) != 6 or not all(np.isfinite(vals)):
            raise InputError(f"{path}:{lineno}: expected 6 numbers x,y,z,nx,ny,nz, found "
                             f"{quote(','.join(cells))}")
        if not any(vals[3:]):
            raise InputError(f"{path}:{lineno}: the normal is zero")
        rows.append(vals)
    if not rows:
        raise InputError(f"{path}: no points")
    a = np.array(rows)
    return a[:, :3], a[:, 3:]


#: What stderr says before a run that compiles numba's kernels first (10-20 s, once).
COMPILING = "compiling luxkit's kernels (first run only) ..."


def compile_notice(interreflections: bool = False) -> None:
    """Say on stderr that the kernels are compiled now, when the disk cache lacks them."""
    ready = kernels_compiled() and (not interreflections
                                    or _jit.is_compiled(_radiosity_kernels.__file__))
    if not ready:
        notice(COMPILING)


def _space_separated(cells: list[str]) -> bool:
    """One cell holding several numbers apart by spaces or tabs ("0 0 0 0 0 1")."""
    parts = cells[0].split() if len(cells) == 1 else []
    try:
        [float(p) for p in parts]
    except ValueError:
        return False
    return len(parts) > 1


#: Seconds of loading kernels above which a dask worker must have compiled them (said on stderr).
WORKER_COMPILE_S = 5.0


@command("illuminance")
def illuminance_command(
    scene: Annotated[Optional[Path], typer.Argument(
        help="A scene file (TOML) with meshes, luminaires and calculation surfaces.")] = None,
    json: Json = False,
    quiet: Quiet = False,
    csv_out: Annotated[Optional[Path], typer.Option(
        "--csv", help="Write x,y,z,nx,ny,nz,lux (fc with --imperial) and the surface name "
                      "for every point.")] = None,
    out: Annotated[Optional[Path], typer.Option(
        "--out", help="Write the surfaces with illuminance as point and cell data "
                      "(.vtk or .ply).")] = None,
    view: Annotated[Optional[Path], typer.Option(
        "--view", help="Write the scene in 3-D as an HTML page (surfaces in false colour, "
                       "the value on hover; opens offline).")] = None,
    report_out: Annotated[Optional[Path], typer.Option(
        "--report", help="Write the project report (.pdf or .html, SI units): summary "
                         "against the requirements, luminaire schedule, a plan with "
                         "isolux lines and values per surface, 3-D view, method.")] = None,
    imperial: Annotated[bool, typer.Option(
        "--imperial", help="Foot-candles and square feet instead of lux and m^2.")] = False,
    shadows: Annotated[bool, typer.Option(
        "--shadows/--no-shadows", help="Let meshes cast shadows (default); --no-shadows "
                                       "ignores them (direct light only: needs "
                                       "--direct-only when a mesh has a reflectance).")] = True,
    direct_only: Annotated[bool, typer.Option(
        "--direct-only", help="Direct light only, without the interreflections between "
                              "meshes that have a reflectance (the report of a scene "
                              "without reflectances).")] = False,
    luminaire: Annotated[Optional[Path], typer.Option(
        "--luminaire", help="Quick form: the luminaire file (IES or LDT).")] = None,
    variant: Variant = None,
    emitter: Emitter = None,
    position: Annotated[Optional[str], typer.Option(
        "--position", help="Quick form: luminaire position X,Y,Z in m.")] = None,
    aim: Annotated[Optional[str], typer.Option(
        "--aim", help="Quick form: target point X,Y,Z the photometric axis points at.")] = None,
    direction: Annotated[Optional[str], typer.Option(
        "--direction", help="Quick form: direction X,Y,Z of the photometric axis.")] = None,
    spin: Annotated[float, typer.Option(
        "--spin", help="Quick form: spin about the photometric axis, degrees.")] = 0.0,
    points: Annotated[Optional[Path], typer.Option(
        "--points", help="Quick form: CSV of x,y,z,nx,ny,nz per line.")] = None,
    limit: Annotated[Optional[list[str]], typer.Option(
        "--limit", help="Raise (or lower) a scene size limit, NAME=N: points (default "
                        "2e6), faces (2e6), luminaires (1e5), pairs (1e9), output_bytes "
                        "(1e9). Repeatable.")] = None,
    allow_outside: AllowOutside = False,
    workers: Annotated[Optional[int], typer.Option(
        # help text is rich markup: \\[ shows a bracket
        "--workers", help="Compute the direct light on a local dask cluster of N processes "
                          "(luxkit\\[dask]).")] = None,
    scheduler: Annotated[Optional[str], typer.Option(
        "--scheduler", help="Compute the direct light on an existing dask cluster "
                            "(tcp://HOST:PORT).")] = None,
) -> None:
    """Illuminance on a scene's surfaces (total light: direct + interreflected when a mesh
    has a reflectance; point-source luminaires, with shadows), or direct light at points."""
    factor = 1.0 / LUX_PER_FC if imperial else 1.0
    unit = "fc" if imperial else "lx"
    problem = dask_usage_problem(workers, scheduler)
    if problem is not None or (scene is None and (workers, scheduler) != (None, None)):
        raise fail(problem or "--workers and --scheduler need a scene file", code=2)
    if scene is None:
        if view is not None:
            raise InputError("--view needs a scene file")
        _quick(luminaire, position, aim, direction, spin, points, csv_out, factor, unit,
               json=json, quiet=quiet, mesh_out=out, allow_paths=allow_outside or None,
               pick={"variant": variant, "emitter": emitter})
        return
    if luminaire is not None or points is not None or position is not None:
        raise InputError("give a scene file or the quick form (--luminaire, --position, "
                         "--points), not both")
    # the emergency tables are read too: the project report gets their section
    sc = load_scene(scene, allow_paths=allow_outside or None,
                    limits=ResourceLimits.from_strings(limit), hooks=(EMERGENCY_HOOK,))
    # no output may be the scene, a mesh, a luminaire or TILT file, or the other output;
    # checked before the (possibly long) computation
    written = [p for p in (csv_out, out, view, report_out) if p is not None]
    if report_out is not None and report_out.suffix.lower() not in (".pdf", ".html", ".htm"):
        raise InputError(f"--report {report_out}: the report is written as .pdf or .html; "
                         f"found {report_out.suffix or 'no suffix'}")
    check_outputs(written, [scene, *sc.input_files])
    sc.check_resources(csv=csv_out is not None, mesh=out is not None)
    with dask_client(workers, scheduler) as client:  # a missing dask is said first
        compile_notice(sc.reflects and not direct_only)
        with Progress() as bar, warnings.catch_warnings():
            warnings.simplefilter("ignore", LuxkitWarning)  # result.warnings: reported below
            result = sc.compute(interreflections=False if direct_only else None,
                                shadows=shadows, progress=bar, client=client)
    slowest = max((result.worker_kernel_s or {0: 0.0}).values())
    if slowest > WORKER_COMPILE_S:
        typer.echo(f"the dask workers took up to {slowest:.0f} s to load luxkit's kernels "
                   "(compiling them: their cache lacked them)", err=True)
    if csv_out is not None:
        _write_csv(csv_out, result, factor, imperial)
    if out is not None:
        _write_mesh(out, result, factor, unit)
    if view is not None:
        write_scene_viewer(sc, result, view, imperial=imperial)
    schedule = sc.schedule()
    total_w = sc.total_power_w
    reference = sc.reference_power_density(result)
    rows = _stat_rows(result.stats, imperial, factor, reference, surfaces=result.surfaces)
    glare = sc.observer_glare(result, shadows=shadows)
    doc = {"scene": str(scene), "title": sc.title, "unit": unit, "maintenance_factor":
           sc.maintenance_factor, "luminaires": len(sc.luminaires),
           "shadows": bool(sc.occluders) and shadows,
           "luminaire_schedule": [r.as_dict() for r in schedule],
           "total_power_w": total_w, "power_density": reference, "surfaces": rows}
    if result.interreflections:
        doc.update(_interreflection_json(result, imperial, factor))
    doc["area_sources"] = result.area_sources
    doc["observers"] = [g.as_dict() for g in glare]
    if result.melanopic is not None:
        doc["melanopic"] = result.melanopic.as_dict()
    doc["compliance"] = [c.as_dict() for c in result.compliance]
    doc["maintenance"] = None if sc.maintenance is None else sc.maintenance.as_dict()
    if report_out is not None:
        _write_report(report_out, sc, result, shadows, glare)
    doc["outputs"] = outputs(written)
    notes = list(result.warnings)
    if not result.surfaces:
        notes.append(f"{scene}: the scene has no calculation surface ([[surface]], a "
                     "[[room]]'s work plane or a [[mesh]]): no illuminance computed")
    doc["warnings"] = notes

    def report() -> None:
        _print_tables(rows, imperial, sc, scene, schedule, total_w, result)
        typer.echo(_power_line(reference, imperial, factor, sc.entries))
        _print_observers(glare)
        _print_melanopic(result.melanopic)
        _print_compliance(result.compliance)

    emit(doc, json=json, quiet=quiet, text=report)
    if not json:  # after the report (the JSON holds them)
        for note in notes:
            warn(note)


def _emergency_sections(sc, shadows: bool) -> tuple:
    """The emergency lighting section when the scene has emergency tables to check."""
    plan = sc.extensions.get("emergency")
    if plan is None or not (plan.targets or plan.luminaires):
        return ()
    problem = plan_problem(plan)
    if problem is not None:
        warn(f"{sc.source}: {problem}; the report has no emergency lighting section")
        return ()
    from luxkit.emergency.report import emergency_section

    return (emergency_section(check(plan, shadows=shadows)),)


def _write_report(path: Path, sc, result, shadows: bool, glare) -> None:
    """The project report (:mod:`luxkit.report.project`), with the emergency lighting
    section when the scene has emergency tables; its warnings on stderr."""
    from luxkit.report import ProjectReport, project_report

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", LuxkitWarning)
        project_report(ProjectReport.build(sc, result, shadows=shadows, observers=glare,
                                           sections=_emergency_sections(sc, shadows)),
                       path)
    for w in caught:
        if issubclass(w.category, LuxkitWarning):
            warn(str(w.message))


def _print_observers(glare) -> None:
    """UGR per ``[[observer]]`` (CIE 117): position, view, L_b and its source, luminaires seen."""
    if not glare:
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title="UGR at the observers (CIE 117)")
    for col in ("observer", "eye m", "view", "UGR", "L_b cd/m²", "L_b from", "luminaires seen"):
        table.add_column(col, justify="left" if col in ("observer", "L_b from") else "right")
    for g in glare:
        table.add_row(plain(g.name), ",".join(f"{x:.2f}" for x in g.position_m),
                      ",".join(f"{x + 0.0:.2f}" for x in g.view),
                      "-" if g.ugr is None else ugr_text(g.ugr),
                      f"{g.background_luminance_cd_m2:.1f}", plain(g.background_source),
                      str(g.luminaires_seen))
    Console(width=100).print(table)


def _print_melanopic(melanopic) -> None:
    """Melanopic EDI (CIE S 026, lx) per surface and at the observers' eyes, the DER of
    each spectrum, and how it was computed."""
    if melanopic is None:
        return
    from rich.console import Console
    from rich.table import Table

    console = Console(width=100)
    table = Table(title="Melanopic EDI (CIE S 026), lx")
    for col in ("surface", "EDI min", "EDI avg", "EDI max", "EDI avg / E avg"):
        table.add_column(col, justify="left" if col == "surface" else "right")
    for st, ratio in zip(melanopic.stats, melanopic.der_per_surface()):
        table.add_row(plain(st.name), f"{st.e_min_lx:.1f}", f"{st.e_avg_lx:.1f}",
                      f"{st.e_max_lx:.1f}", _num(ratio, ".3f"))
    console.print(table)
    for g in melanopic.groups:
        typer.echo(plain(f"melanopic DER {g.der:.3f}: {g.spectrum.spectrum.description} "
                         f"({', '.join(lum.name for lum in g.luminaires[:4])}"
                         f"{', ...' if len(g.luminaires) > 4 else ''})"))
    if melanopic.observers:
        eyes = Table(title="At the observers' eyes (vertical, facing the view), lx")
        for col in ("observer", "E_v", "melanopic EDI", "DER"):
            eyes.add_column(col, justify="left" if col == "observer" else "right")
        for o in melanopic.observers:
            d = o.as_dict()
            eyes.add_row(plain(o.name), f"{o.illuminance_lx:.1f}", f"{o.melanopic_edi_lx:.1f}",
                         _num(d["melanopic_der"], ".3f"))
        console.print(eyes)
    for note in melanopic.notes:
        typer.echo(plain(f"note: {note}"))


def _print_compliance(checks) -> None:
    """Each requirement, the computed value and pass / fail (EN 12464-1 and the scene's)."""
    if not checks:
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title="requirements (maintained values)")
    for col in ("surface", "quantity", "required", "computed", "result", "source"):
        table.add_column(col, justify="right" if col in ("required", "computed") else "left")
    for c in checks:
        sign = ">=" if c.limit == "min" else "<="
        digits = ".2f" if c.quantity.startswith("U0") else ".1f" if c.quantity == "UGR" else ".0f"
        value = ("-" if c.computed is None else ugr_text(c.computed) if c.quantity == "UGR"
                 else format(c.computed, digits))
        verdict = "open" if c.passed is None else "pass" if c.passed else "FAIL"
        table.add_row(plain(c.subject), c.quantity, f"{sign} {c.required:g}", value,
                      plain(verdict + (f" ({c.note})" if c.passed is None else "")),
                      plain(c.source))
    Console(width=132).print(table)


def _stat_rows(stats, imperial: bool, factor: float, reference=None, *,
               power: bool = True, surfaces=None) -> list[dict]:
    """One report row per surface (SI or imperial); with ``power``, the power density
    (SI) on the reference surface's row (``reference``: Scene.reference_power_density),
    None on the others; with ``surfaces``, ``points_inside_objects`` (left out of the
    statistics unless kept) and ``inside_objects_kept``."""
    rows = []
    for k, st in enumerate(stats):
        d = st.as_dict()
        if imperial:
            d = {"name": st.name, "area_ft2": st.area_m2 / M2_PER_FT2, "points": st.points,
                 "e_min_fc": st.e_min_lx * factor, "e_avg_fc": st.e_avg_lx * factor,
                 "e_max_fc": st.e_max_lx * factor, "u0": st.u0, "ud": st.ud}
        if power:
            mine = reference is not None and st.name in reference["surfaces"]
            d["power_density_w_m2"] = reference["w_m2"] if mine else None
            d["power_density_w_m2_per_100lx"] = reference["w_m2_per_100lx"] if mine else None
        if surfaces is not None:
            d["points_inside_objects"] = surfaces[k].points_inside
            d["inside_objects_kept"] = surfaces[k].keep_inside
        rows.append(d)
    return rows


def _power_line(reference, imperial: bool, factor: float, entries=()) -> str:
    """The report's one power density line (W/m² or W/ft², and per 100 lx / 10 fc), with
    the luminaires it counts and the area it is over."""
    if reference is None:
        return ("power density: - (no planar surface faces up; name one with "
                "power_density_area = \"...\" in the scene)")
    if imperial:
        area, unit = reference["area_m2"] / M2_PER_FT2, "ft²"
    else:
        area, unit = reference["area_m2"], "m²"
    over = (" + ".join(repr(n) for n in reference["surfaces"]) + f", {area:.2f} {unit}")
    counted = _counted(reference, entries)
    if reference["w_m2"] is None:
        return (f"power density: unknown (a luminaire file gives no watts); {counted} over "
                f"{over}")
    per = reference["w_m2_per_100lx"]
    if imperial:
        density = reference["w_m2"] * M2_PER_FT2
        # (W/ft²) / (E fc / 10) = per * ft² / (10 factor)
        tail = "" if per is None else f", {per * M2_PER_FT2 / (10 * factor):.3f} W/ft² per 10 fc"
    else:
        density = reference["w_m2"]
        tail = "" if per is None else f", {per:.2f} W/m² per 100 lx"
    return (f"power density: {density:.2f} W/{unit}{tail} ({reference['power_w']:g} W of "
            f"{counted} over {over})")


def _counted(reference, entries) -> str:
    """Which luminaires the power density counts: "all 7 luminaires (downlight x6, desk
    light)" or "1 of 4 luminaires (pole[1])", by ``[[luminaire]]`` entry."""
    names = set(reference["luminaires"])
    parts = []
    for e in entries:
        mine = [lum.name for lum in e.luminaires if lum.name in names]
        if not mine:
            continue
        if len(mine) == e.count:
            parts.append(e.name if e.count == 1 else f"{e.name} x{e.count}")
        else:
            parts.append(", ".join(mine[:3]) + (f" and {len(mine) - 3} more of {e.name!r}"
                                                if len(mine) > 3 else ""))
    n, placed = reference["luminaires_counted"], reference["luminaires_placed"]
    which = f"all {placed}" if n == placed else f"{n} of {placed}"
    listed = f" ({', '.join(parts)})" if parts else ""
    return f"{which} luminaire{'s' if placed != 1 else ''}{listed}"


def _mesh_rows(result, imperial: bool, factor: float) -> list[dict]:
    """Per solver mesh: area, mean reflectance, Eavg and mean luminance (always cd/m^2)."""
    rows = []
    for m in result.mesh_summary():
        if imperial:
            m = {"name": m["name"], "area_ft2": m["area_m2"] / M2_PER_FT2,
                 "reflectance": m["reflectance"], "e_avg_fc": m["e_avg_lx"] * factor,
                 "luminance_cd_m2": m["luminance_cd_m2"]}
        rows.append(m)
    return rows


def _interreflection_json(result, imperial: bool, factor: float) -> dict:
    sol = result.solution
    return {"interreflections": True,
            "direct": {"surfaces": _stat_rows(result.direct_stats, imperial, factor,
                                              power=False)},
            "indirect": {"surfaces": _stat_rows(result.indirect_stats, imperial, factor,
                                                power=False)},
            "meshes": _mesh_rows(result, imperial, factor),
            "solver": {"patches": sol.n_patches, "iterations": sol.iterations,
                       "residual": sol.residual, "seconds": sol.seconds,
                       "rays_per_patch": sol.rays_per_patch, "emitted_lm": sol.emitted_lm,
                       "absorbed_lm": sol.absorbed_lm, "escaped_lm": sol.escaped_lm}}


def _write_csv(path, result, factor: float, imperial: bool) -> None:
    v = "fc" if imperial else "lux"
    if result.interreflections:
        names = (v, f"direct_{v}", f"indirect_{v}")
        parts = zip(result.lux, result.direct_lux, result.indirect_lux)
    else:
        names = v
        parts = ((lux,) for lux in result.lux)
    write_points_csv(path, ((s.name, s.surface.points, s.surface.normals,
                             np.array(p) * factor) for s, p in zip(result.surfaces, parts)),
                     value_name=names)


def _write_mesh(path, result, factor: float, unit: str) -> None:
    extra = None
    if result.interreflections:
        extra = {f"direct_illuminance_{unit}": [e * factor for e in result.direct_lux],
                 f"indirect_illuminance_{unit}": [e * factor for e in result.indirect_lux],
                 "luminance_cd_m2": result.luminance_cd_m2}
    write_surfaces(path, [s.surface for s in result.surfaces],
                   [lux * factor for lux in result.lux], unit=unit, extra=extra)


def _num(value, fmt: str) -> str:
    return "-" if value is None or np.isnan(value) else format(value, fmt)


def _print_tables(rows, imperial, sc, scene, schedule, total_w, result) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console(width=max(132 if result.interreflections else 100, Console().width or 100))
    h = "ft" if imperial else "m"
    to_len = 1.0 / FOOT_M if imperial else 1.0
    power = "unknown (a file gives no watts)" if total_w is None else f"{total_w:g} W"
    if sc.title:  # the report's heading
        console.print(plain(f"{sc.title} ({scene.name})"), style="bold")
    lums = Table(title=plain(f"{scene.name}: {len(sc.luminaires)} luminaires, total power "
                             f"{power}"))
    ballast = any(r.ballast_factor != 1.0 for r in schedule)  # a column only when it counts
    for col in ("luminaire", "file", "count", "lm each", "W each", "W", f"z {h}", "aim",
                "tilt°", "MF", *(["BF"] if ballast else [])):
        lums.add_column(col, justify="left" if col in ("luminaire", "file", "aim") else "right")
    for r in schedule:
        aim = ",".join(f"{x + 0.0:.3g}" for x in np.round(r.aim_direction, 3) + 0.0)
        lums.add_row(plain(r.name), plain(Path(r.file).name), str(r.count), f"{r.flux_lm:.0f}",
                     _num(r.input_watts, "g"), _num(r.power_w, "g"),
                     f"{r.mounting_height_m * to_len:.2f}", aim, f"{r.tilt_deg:.0f}",
                     f"{r.maintenance_factor:g}", *([f"{r.ballast_factor:g}"] if ballast else []))
    console.print(lums)
    if ballast:
        typer.echo("BF: the file's ballast factor, included in the flux and the illuminance "
                   "(as LM-63 applies it)")
    _print_area_sources(console, result.area_sources, imperial)

    u = "fc" if imperial else "lx"
    a = "ft²" if imperial else "m²"
    both = result.interreflections
    light = ", total light (direct + interreflected)" if both else ""
    table = Table(title=plain(f"{scene.name}: {len(sc.luminaires)} luminaires, maintenance "
                              f"factor {sc.maintenance_factor:g}{light}"))
    parts = (f"Eavg direct {u}", f"Eavg indirect {u}") if both else ()
    for col in ("surface", f"area {a}", "points", f"Emin {u}", f"Eavg {u}", f"Emax {u}", "U0",
                "Ud", *parts):
        table.add_column(col, justify="left" if col == "surface" else "right")
    lux = "{:.1f}" if u == "lx" else "{:.2f}"
    inside = [s.points_inside for s in result.surfaces]
    if any(inside):
        table.add_column("in objects", justify="right")
    for k, r in enumerate(rows):
        vals = list(r.values())
        extra = [] if not both else [
            lux.format(st.e_avg_lx * (1 / LUX_PER_FC if imperial else 1.0))
            for st in (result.direct_stats[k], result.indirect_stats[k])]
        table.add_row(plain(vals[0]), f"{vals[1]:.2f}", str(vals[2]),
                      *(lux.format(v) for v in vals[3:6]),
                      *("-" if v != v else f"{v:.2f}" for v in vals[6:8]), *extra,
                      *([f"{inside[k]}{' kept' if result.surfaces[k].keep_inside else ''}"]
                        if any(inside) else []))
    console.print(table)
    if both:
        _print_meshes(console, result, imperial)


def _print_area_sources(console, rows, imperial: bool) -> None:
    """The luminaires whose files give a luminous opening: area or point, and the largest
    near-field correction of the direct light."""
    if not rows:
        return
    from rich.table import Table

    u, h = ("fc", "ft") if imperial else ("lx", "m")
    to_len, to_e = (1.0 / FOOT_M, 1.0 / LUX_PER_FC) if imperial else (1.0, 1.0)
    table = Table(title="luminous openings (area sources within the distance; the largest "
                        "change of a point's direct light)")
    for col in ("luminaire", "opening", "as", f"within {h}", "points", f"change {u}", "%",
                "at"):
        table.add_column(col, justify="left" if col in ("luminaire", "opening", "as",
                                                        "at") else "right")
    for r in rows:
        pct = r["max_correction_pct"]
        table.add_row(plain(r["luminaire"]), plain(r["opening"].replace(" x ", "x")), r["model"],
                      f"{r['far_distance_m'] * to_len:.2f}", str(r["points"]),
                      f"{r['max_correction_lx'] * to_e:+.2f}",
                      "-" if pct is None else f"{pct:+.1f}", plain(r["where"] or "-"))
    console.print(table)


def _print_meshes(console, result, imperial: bool) -> None:
    """The reflecting meshes (mean reflectance, Eavg, luminance) and the solver's figures."""
    from rich.table import Table

    sol = result.solution
    u, a = ("fc", "ft²") if imperial else ("lx", "m²")
    table = Table(title="reflecting meshes (L = rho E / pi)",
                  caption=f"interreflections: {sol.n_patches} patches, {sol.iterations} sweeps, "
                          f"unshot flux {sol.residual:.1e} of the emitted, solved in "
                          f"{sol.seconds:.2f} s")
    for col in ("mesh", f"area {a}", "reflectance", f"Eavg {u}", "L cd/m²"):
        table.add_column(col, justify="left" if col == "mesh" else "right")
    for m in _mesh_rows(result, imperial, 1 / LUX_PER_FC if imperial else 1.0):
        vals = list(m.values())
        table.add_row(plain(vals[0]), f"{vals[1]:.2f}", f"{vals[2]:.2f}",
                      f"{vals[3]:.1f}" if u == "lx" else f"{vals[3]:.2f}", f"{vals[4]:.1f}")
    console.print(table)


def _quick(luminaire, position, aim, direction, spin, points, csv_out, factor, unit, *,
           json: bool, quiet: bool, mesh_out=None, allow_paths=None, pick=None) -> None:
    if luminaire is None or position is None or points is None:
        raise InputError("give a scene file, or --luminaire FILE --position X,Y,Z "
                         "--points FILE.csv")
    if mesh_out is not None:
        raise InputError("--out needs a scene file")
    if aim is not None and direction is not None:
        raise InputError("give --aim (a target point) or --direction, not both")
    dist = read_source(luminaire, allow_paths=allow_paths, **(pick or {}))
    lum = Luminaire(dist, position=_triple(position, "--position"),
                    aim=_triple(aim, "--aim"), direction=_triple(direction, "--direction"),
                    spin_deg=spin)
    if csv_out is not None:
        check_outputs([csv_out], [points, luminaire, *tilt_files([dist])])
    pts, nrm = read_points_csv(points)
    compile_notice()
    with Progress() as bar:
        lux = illuminance(pts, nrm, [lum], progress=lambda d, t: bar("illuminance", d, t)) \
            * factor
    name = "lux" if unit == "lx" else unit
    if csv_out is not None:
        write_points_csv(csv_out, [("", pts, nrm, lux)], value_name=name, surface_column=False)
    doc = {"unit": unit, "points_m": pts, name: lux,
           "outputs": outputs([csv_out] if csv_out is not None else [])}
    emit(doc, json=json, quiet=quiet, text=lambda: f"x_m,y_m,z_m,{name}\n" + "\n".join(
        f"{x:.6g},{y:.6g},{z:.6g},{e:.6g}" for (x, y, z), e in zip(pts, lux)))
