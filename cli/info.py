"""``luxkit info FILE``: what a photometric file holds and what it implies."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

import luxkit
from luxkit.glare import catalogue_ugr
from cli._app import AllowOutside, command, print_json


def info_dict(dist: luxkit.Distribution) -> dict:
    """The JSON object of ``luxkit info --json``: :func:`luxkit.describe` and the UGR pair.

    ``ugr_4h8h_70_50_20`` is :func:`luxkit.glare.catalogue_ugr` (None without a
    luminous area). It is added here rather than in ``describe``: the
    photometry package sits below :mod:`luxkit.glare` in the layering.
    """
    return {**luxkit.describe(dist), "ugr_4h8h_70_50_20": catalogue_ugr(dist)}


@command("info")
def info(
    file: Annotated[Path, typer.Argument(help="An IES (.ies) or EULUMDAT (.ldt) file.")],
    json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    lenient: Annotated[bool, typer.Option("--lenient",
                                          help="Read what can be read; list each repair.")] = False,
    lumens: Annotated[Optional[float], typer.Option(
        "--lumens", help="Rescale to this luminaire flux (lm) before computing.")] = None,
    allow_outside: AllowOutside = False,
) -> None:
    """Show what a photometric file holds: format, lamps, angles, symmetry, metrics."""
    dist = luxkit.read(file, strict=not lenient, allow_paths=allow_outside or None)
    if lumens is not None:
        dist = luxkit.rescale(dist, luminaire_flux_lm=lumens)
    data = info_dict(dist)
    if json:
        print_json(data)
        return
    _print_human(data)


def _fmt(x, unit: str = "", digits: int = 4) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        text = f"{x:.0f}" if abs(x) >= 10 ** digits else f"{x:.{digits}g}"
        return f"{text}{(' ' + unit) if unit else ''}"
    return f"{x}{(' ' + unit) if unit else ''}"


def _zones(zones: dict | None) -> str:
    if not zones:
        return "-"
    keys = ("0-30", "0-40", "0-60", "0-90", "90-180")
    return "  ".join(f"{k}: {zones[k]:.0f} lm" for k in keys if zones.get(k) is not None)


def _ugr_pair(pair: dict | None) -> str:
    if not pair:
        return "- (no luminous area)"
    return "  ".join(f"{view} {_fmt(x)}" for view, x in pair.items())


def _print_human(d: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console(highlight=False)
    t = Table(show_header=False, box=None, pad_edge=False)
    t.add_column(style="bold")
    t.add_column()
    lamps = ", ".join(
        f"{lp['count']} x {lp['type'] or 'lamp'}"
        + (f", {lp['flux_lm']:g} lm" if lp["flux_lm"] is not None else ", absolute")
        + (f", {lp['watts']:g} W" if lp["watts"] else "")
        for lp in d["lamps"]) or "-"
    rows = [
        ("file", d["file"]),
        ("format", f"{d['format'].upper()} {d['version']}"),
        ("manufacturer", d["manufacturer"] or "-"),
        ("luminaire", d["luminaire"] or "-"),
        ("lamps", lamps),
        ("photometry", f"type {d['photometric_type']}, "
                       + ("absolute" if d["absolute_photometry"] else "relative")),
        ("symmetry", d["symmetry"]),
        ("angles", f"{d['n_c']} horizontal ({_fmt(d['horizontal_angles_deg'][0])}.."
                   f"{_fmt(d['horizontal_angles_deg'][1])} deg), {d['n_gamma']} vertical "
                   f"({_fmt(d['vertical_angles_deg'][0])}..{_fmt(d['vertical_angles_deg'][1])} deg)"),
        ("max intensity", _fmt(d["max_intensity_cd"], "cd")),
        ("lamp flux", _fmt(d["lamp_flux_lm"], "lm")),
    ]
    op = d["luminous_opening"]
    if op:
        rows.append(("luminous opening", f"{op['shape']}, {op['length_m']:.3g} x "
                                         f"{op['width_m']:.3g} x {op['height_m']:.3g} m"))
    dims = (d.get("ldt") or {}).get("luminaire_dims_m")
    if dims:
        rows.append(("luminaire size", f"{dims[0]:.3g} x {dims[1]:.3g} x {dims[2]:.3g} m"))
    if d.get("declared_lor") is not None:
        rows.append(("declared LOR", f"{100 * d['declared_lor']:.1f} %"))
    if d.get("tilt") and d["tilt"] != "NONE":
        rows.append(("tilt", d["tilt"]))
    metric_rows = [
        ("total flux", _fmt(d.get("total_flux_lm"), "lm")),
        ("LOR / DLOR / ULOR", " / ".join(
            "-" if d.get(k) is None else f"{100 * d[k]:.1f} %" for k in ("lor", "dlor", "ulor"))),
        ("beam / field angle", f"{_fmt(d.get('beam_angle_deg'), 'deg')} / "
                               f"{_fmt(d.get('field_angle_deg'), 'deg')} (IES, C0-C180)"),
        ("CIE flux code", d.get("cie_flux_code") or "-"),
        ("BUG rating", d.get("bug_rating") or "-"),
        ("efficacy", _fmt(d.get("efficacy_lm_per_w"), "lm/W")),
        ("zonal lumens", _zones(d.get("zonal_lumens"))),
        ("IES cutoff class", d.get("cutoff_class") or "-"),
        ("IES type / throw", " / ".join(x or "-" for x in (d.get("ies_type"),
                                                             d.get("ies_throw")))),
        ("UGR 4H x 8H 70/50/20", _ugr_pair(d.get("ugr_4h8h_70_50_20"))),
        ("spacing criterion", "  ".join(f"{k} {v:.2f}" for k, v in
                                       (d.get("spacing_criterion") or {}).items()
                                       if v is not None) or "-"),
    ]
    if "total_flux_lm" in d:
        rows += metric_rows
    for k, v in rows:
        t.add_row(k, str(v))
    console.print(t)
    if d["warnings"]:
        console.print(f"[yellow]{len(d['warnings'])} warning(s):[/yellow]")
        for w in d["warnings"]:
            console.print(f"  {w}", markup=False)
