"""Photometric datasheets: one layout, rendered as a PDF or as one self-contained HTML file.

:func:`sheet` turns a distribution into a **layout description**, a :class:`Sheet`:
a list of :class:`Section` s, each a list of blocks (:class:`Facts`,
:class:`Table`, :class:`Picture`, :class:`Notes`) holding finished text (every
number with its unit) and drawing functions. Two backends render the same
description: :mod:`luxkit.report.pdf` (matplotlib, vector, fonts embedded,
A4 or Letter, tables paged) and :mod:`luxkit.report.html` (one file, SVG
inline, no network fetches, responsive CSS). :func:`report` picks the backend
from the file name; :func:`report_many` writes one sheet per file of a folder.

What a sheet shows
------------------
1. Identity (manufacturer, luminaire, catalogue number, lamps, dimensions and
   luminous opening, file format and test metadata) and the key figures:
   luminaire flux, input power, efficacy, LOR/DLOR/ULOR, beam and field angles
   per principal plane (IES definition), CIE flux code, BUG rating, IES cutoff
   class, spacing criterion; the polar and cartesian intensity curves.
2. The cone diagram along the photometric axis (upwards for an up-light,
   :func:`cone_axis`): at 1..10 m (imperial: 3..30 ft) the beam diameter
   ``2 d tan(beam / 2)`` per principal plane and the illuminance on the axis, computed with :func:`luxkit.illuminance` on a plane
   facing the luminaire (``= I(axis) / d^2``); the isolux diagram for a typical
   mounting height (:func:`typical_height_m`).
3. Zonal lumens, the CIE 190 UGR table (:func:`luxkit.glare.ugr_table`), the IES
   zonal-cavity CU table (:func:`luxkit.utilisation.cu_table`), the luminance
   table (:func:`luxkit.luminance_table`), the colour (when the file has a
   spectrum or declares a colour: :func:`luxkit.colour.luminaire_colour`, the
   TM-30 colour vector graphic, the spectrum, R1-R14), the intensity table as
   stored (all factors applied), the reader's warnings and the file's keywords.

A table the file cannot give (UGR and luminance need a luminous area) is left
out with a note saying why; nothing is invented. The IES lateral type and throw
of outdoor luminaires are not computed by this luxkit version: the sheet says
so instead of showing them.

Units: ``"si"`` (m, lx, cd/m^2) or ``"imperial"`` (ft and in, fc; luminance
stays in cd/m^2 as in IES test reports). Intensity is in cd (key figures, the
intensity table) and in cd/klm on the curves for relative photometry.

Every page carries a footer with the file name, the sha256 of the file's bytes
and the luxkit version.
"""

from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from .. import geometry, viz, viz_colour
from .._input import read_input_bytes
from .._io import same_file, write_atomic
from .._version import __version__
from ..colour import colour_rows, luminaire_colour
from ..errors import InputError
from ..formats import read
from ..glare import UGR_REFLECTANCES, UGR_ROOMS, ugr_notes, ugr_table, ugr_text
from ..illuminance import Luminaire
from ..photometry import (beam_angles, bug_rating, cie_flux_code, cutoff_class, efficacy_lm_per_w,
                         ies_classification, input_watts, luminance_table, luminous_flux,
                         output_ratios, rescale, spacing_criterion, zonal_lumens)
from ..units import FOOT_M
from ..utilisation import CU_COLUMNS, CU_FLOOR_CAVITY, CU_RCR, cu_table
from .html import html_text
from .layout import PAPER_SIZES, Block, Facts, Notes, Picture, Section, Sheet, Table
from .pdf import write_pdf

__all__ = ["report", "report_many", "sheet", "render", "Sheet", "Section", "Facts", "Table", "Picture",
           "Notes", "ConeRow", "cone_axis", "cone_rows", "typical_height_m", "PAPER_SIZES", "UNIT_SYSTEMS",
           "REPORT_FORMATS", "ReportBatch"]

#: Unit systems of a sheet.
UNIT_SYSTEMS = ("si", "imperial")
#: Output formats by file suffix.
REPORT_FORMATS = {".pdf": "pdf", ".html": "html", ".htm": "html"}

#: Distances of the cone diagram: metres (SI) and feet (imperial).
CONE_DISTANCES = {"si": tuple(float(d) for d in range(1, 11)),
                  "imperial": tuple(float(d) for d in range(3, 31, 3))}

_LUX_PER_FC = 1.0 / FOOT_M ** 2

# ---------------------------------------------------------------------------
# numbers with units
# ---------------------------------------------------------------------------

def _num(x: float | None, digits: int = 4) -> str:
    """``x`` with ``digits`` significant digits in fixed notation (integers stay whole)."""
    if x is None or not math.isfinite(x):
        return "-"
    if x == 0:
        return "0"
    decimals = max(0, digits - 1 - int(math.floor(math.log10(abs(x)))))
    return f"{x:.{decimals}f}"


def _q(x: float | None, unit: str, digits: int = 4) -> str:
    text = _num(x, digits)
    if text == "-":
        return text
    return f"{text}\u00b0" if unit == "deg" else f"{text} {unit}"


def _pct(x: float | None) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{100.0 * x:.1f} %"


@dataclass(frozen=True)
class _Units:
    """How a unit system writes lengths and illuminances."""

    system: str

    @property
    def length(self) -> str:
        return "m" if self.system == "si" else "ft"

    @property
    def illuminance(self) -> str:
        return "lx" if self.system == "si" else "fc"

    def from_m(self, x_m: float) -> float:
        return x_m if self.system == "si" else x_m / FOOT_M

    def to_m(self, x: float) -> float:
        return x if self.system == "si" else x * FOOT_M

    def lux(self, e_lx: float) -> float:
        return e_lx if self.system == "si" else e_lx / _LUX_PER_FC

    def dims(self, values_m: Sequence[float]) -> str:
        """Small dimensions: mm (SI) or inches."""
        if self.system == "si":
            return " x ".join(_num(1000.0 * v, 4) for v in values_m) + " mm"
        return " x ".join(_num(v / 0.0254, 4) for v in values_m) + " in"


# ---------------------------------------------------------------------------
# computed content
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class ConeRow:
    """One line of the cone diagram (SI).

    Attributes
    ----------
    distance_m : float
        Distance along the photometric axis, m.
    diameter_m : tuple of float or None
        Beam diameter ``2 d tan(beam / 2)`` per principal plane (None where the
        beam reaches 180 degrees or the plane has no light), m.
    illuminance_lx : float
        Illuminance on the axis, on a plane facing the luminaire, lx.
    """

    distance_m: float
    diameter_m: tuple
    illuminance_lx: float


def principal_beams(dist):
    """IES beam angles of the principal planes (type C: C0-C180 and C90-C270; one plane
    for a rotationally symmetric one); other types: :func:`luxkit.beam_angles`."""
    if dist.photometric_type == "C":
        planes = (0.0,) if dist.symmetry == "rotational" else (0.0, 90.0)
        return beam_angles(dist, planes_deg=planes)
    return beam_angles(dist)


def cone_axis(dist) -> np.ndarray:
    """The axis of the cone diagram in the luminaire frame: the beam the diameters measure.

    The photometric axis (types C and B: nadir, -z; type A: +x), turned to the
    zenith (+z) for a type C luminaire whose maximum intensity lies above the
    horizontal (an up-light): the IES beam angle is measured about the
    maximum, so the axis is on the maximum's side.

    >>> from luxkit import Distribution
    >>> g = np.arange(0.0, 181.0, 5.0)
    >>> cone_axis(Distribution.from_arrays([0.0], g, [np.where(g > 90, 100.0, 0.0)])).tolist()
    [0.0, 0.0, 1.0]
    """
    axis = geometry.photometric_axis(dist.photometric_type)
    if dist.photometric_type == "C" and _peak_gamma_deg(dist) > 90.0:
        return np.array([0.0, 0.0, 1.0])
    return axis


def cone_rows(dist, distances_m: Sequence[float]) -> list[ConeRow]:
    """Beam diameters and axial illuminance at distances along the cone's axis.

    The axis is :func:`cone_axis` (downwards, or upwards for an up-light). The
    illuminance is ``I(axis) / d^2`` (the luminaire untilted at the origin, its
    TILT factor at tilt 0 included, a point on the axis, the surface facing it:
    what :func:`luxkit.illuminance` gives there, without loading its compiled
    kernel); the diameters come from the IES beam angle of each principal plane.

    Parameters
    ----------
    dist : Distribution
    distances_m : sequence of float
        Distances in metres (> 0).

    Returns
    -------
    list of ConeRow

    Examples
    --------
    A cos^4 spot of 1000 cd on axis (beam angle 2 acos(0.5^0.25) = 65.5 deg):

    >>> from luxkit import Distribution
    >>> g = np.arange(0.0, 91.0, 1.0)
    >>> d = Distribution.from_arrays([0.0], g, [1000 * np.cos(np.radians(g)) ** 4])
    >>> r = cone_rows(d, [2.0])[0]
    >>> round(r.illuminance_lx, 6), round(r.diameter_m[0], 3)
    (250.0, 2.574)
    """
    d = np.asarray(distances_m, dtype=float)
    if d.ndim != 1 or not np.all(np.isfinite(d) & (d > 0)):
        raise InputError(f"distances must be finite lengths > 0 m, found {distances_m!r}")
    axis = cone_axis(dist)
    lum = Luminaire(dist, position=(0.0, 0.0, 0.0))
    lux = np.nan_to_num(lum.intensity_towards(d[:, None] * axis)) / d ** 2
    beams = principal_beams(dist).beam_deg  # about the maximum: the upward beam of an up-light
    half = np.radians(np.asarray(beams, dtype=float) / 2.0)
    rows = []
    for dk, ek in zip(d.tolist(), lux.tolist()):
        diam = tuple(2.0 * dk * math.tan(h) if math.isfinite(h) and h < math.radians(89.0)
                     else None for h in half.tolist())
        rows.append(ConeRow(dk, diam, ek))
    return rows


def _peak_gamma_deg(dist) -> float:
    """Angle from nadir (deg) of the maximum intensity, on a 1-degree grid."""
    c, g = np.meshgrid(np.arange(0.0, 360.0, 5.0), np.arange(0.0, 180.5, 1.0), indexing="ij")
    cd = np.nan_to_num(dist.intensity(c, g))
    return float(g.ravel()[int(np.argmax(cd))])


def _is_area_light(dist, ratios) -> bool:
    """Street and area lighting: mostly downward, its peak 45..90 deg from nadir."""
    return ratios.down_lm > ratios.up_lm and 45.0 <= _peak_gamma_deg(dist) < 90.0


def typical_height_m(dist, *, units: str = "si") -> float:
    """The mounting height a sheet's isolux diagram uses, metres.

    3 m (imperial 10 ft) for luminaires whose peak intensity lies within 45 deg
    of nadir, 8 m (25 ft) for street and area lighting (peak 45..90 deg);
    negative (the plane above) when more flux goes up than down.

    >>> from luxkit import Distribution
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]])
    >>> typical_height_m(d), round(typical_height_m(d, units="imperial"), 4)
    (3.0, 3.048)
    """
    u = _Units(_check_units(units))
    ratios = output_ratios(dist)
    h = u.to_m(8.0 if u.system == "si" else 25.0) if _is_area_light(dist, ratios) \
        else u.to_m(3.0 if u.system == "si" else 10.0)
    return -h if ratios.up_lm > ratios.down_lm else h


def _check_units(units: str) -> str:
    if units not in UNIT_SYSTEMS:
        raise InputError(f"units must be one of {', '.join(UNIT_SYSTEMS)}; found {units!r}")
    return units


# ---------------------------------------------------------------------------
# page 1: identity and key figures
# ---------------------------------------------------------------------------

def _lamp_text(lp) -> str:
    parts = [f"{lp.count} x {lp.lamp_type or 'lamp'}"]
    parts.append(f"{_num(lp.flux_lm, 5)} lm" if lp.flux_lm is not None else "absolute photometry")
    if lp.watts:
        parts.append(_q(lp.watts, "W"))
    parts += [x for x in (lp.color, f"CRI {lp.cri}" if lp.cri else "") if x]
    return ", ".join(parts)


_TEST_KEYWORDS = (("TEST", "test report"), ("TESTLAB", "test laboratory"),
                  ("TESTDATE", "test date"), ("ISSUEDATE", "issue date"))


def _identity_rows(dist, u: _Units, lumens: float | None) -> list[tuple[str, str]]:
    m = dist.meta
    kw = m.keywords
    rows = [("manufacturer", m.manufacturer or "-"), ("luminaire", m.luminaire or "-"),
            ("catalogue number", kw.get("LUMCAT") or m.luminaire_number or "-")]
    rows += [(f"lamps (set {k + 1})" if len(m.lamps) > 1 else "lamps", _lamp_text(lp))
             for k, lp in enumerate(m.lamps)] or [("lamps", "-")]
    if m.luminaire_dims_m is not None:
        rows.append(("luminaire size (L x W x H)", u.dims(m.luminaire_dims_m)))
    if m.opening is not None:
        op = m.opening
        rows.append(("luminous opening", op.shape if op.shape == "point" else
                     f"{op.shape}, {u.dims((op.length_m, op.width_m, op.height_m))}"))
    rows.append(("file", f"{m.format.upper()} {m.version}, photometric type "
                         f"{dist.photometric_type}, {dist.symmetry} symmetry"))
    rows.append(("angles", f"{len(dist.h_stored_deg)} horizontal x {len(dist.v_stored_deg)} "
                           "vertical"))
    rows += [(label, kw[key]) for key, label in _TEST_KEYWORDS if kw.get(key)]
    for label, value in (("measurement report", m.measurement_report),
                         ("date / user", m.date_user)):
        if value:
            rows.append((label, value))
    if m.format == "ies" and m.tilt_spec != "NONE":
        rows.append(("TILT", m.tilt_spec))
    if lumens is not None:
        rows.append(("lumen override", f"rescaled to a luminaire flux of {_num(lumens, 6)} lm "
                                       "(--lumens)"))
    return rows


def _ballast_row(dist) -> list[tuple[str, str]]:
    """The ``ballast factor`` row when the file has one other than 1: applied or not."""
    declared = dist.meta.ballast_factor * dist.meta.ballast_lamp_factor
    if dist.operating_factor != 1.0:
        return [("ballast factor", f"{dist.operating_factor:g} applied: flux, intensities and "
                                   "efficacy include it")]
    if declared != 1.0:
        return [("ballast factor", f"{declared:g} in the file, not applied (--no-ballast)")]
    return []


def _key_rows(dist, flux) -> list[tuple[str, str]]:
    ratios = output_ratios(dist)
    watts = input_watts(dist)
    eff = efficacy_lm_per_w(dist, flux_lm=flux)
    rows = _ballast_row(dist) + [("luminaire flux", _q(flux, "lm", 5)),
            ("lamp flux", _q(dist.lamp_flux_lm, "lm", 5) if dist.lamp_flux_lm is not None
             else "- (absolute photometry)"),
            ("maximum intensity", _q(dist.max_intensity_cd, "cd", 5)),
            ("input power", _q(watts, "W") if watts is not None else "- (not in the file)"),
            ("efficacy", _q(eff, "lm/W") if eff is not None else "- (no input power)")]
    if ratios.lor is None:
        rows.append(("LOR / DLOR / ULOR", "- (absolute photometry)"))
    else:
        rows.append(("LOR / DLOR / ULOR", " / ".join(_pct(x) for x in
                                                     (ratios.lor, ratios.dlor, ratios.ulor))))
    rows.append(("downward flux fraction", _pct(ratios.dff)))
    beams = principal_beams(dist)
    for name, b, f in zip(beams.planes, beams.beam_deg.tolist(), beams.field_deg.tolist()):
        plane = "all planes" if len(beams.planes) == 1 and dist.symmetry == "rotational" else name
        rows.append((f"beam / field {plane}", f"{_q(b, 'deg')} / {_q(f, 'deg')}"))
    rows.append(("CIE flux code", str(cie_flux_code(dist))))
    rows.append(("BUG rating", str(bug_rating(dist))))
    rows.append(("IES cutoff class", cutoff_class(dist, flux_lm=flux)))
    if _is_area_light(dist, ratios):
        ies = ies_classification(dist)
        rows.append(("IES type / throw", f"Type {ies.ies_type} / {ies.throw}" if ies is not None
                     else "- (not classified: type A/B, or the maximum is not below the "
                          "horizontal)"))
    try:
        sc = spacing_criterion(dist)
    except InputError:
        sc = None
    if sc is not None:
        parts = [f"{name} {_num(v, 3)}" for name, v in
                 (("0-180", sc.c0_c180), ("90-270", sc.c90_c270), ("diagonal", sc.diagonal))
                 if v is not None]
        rows.append(("spacing criterion", ", ".join(parts) or "-"))
    return rows


# ---------------------------------------------------------------------------
# pictures
# ---------------------------------------------------------------------------

#: The viz pictures' own title on a sheet (the block has one): a blank, not "" (an empty
#: suptitle upsets matplotlib's constrained layout, which then lets labels out of the panel).
_NO_TITLE = " "


def curve_unit(dist) -> str:
    """The unit of a sheet's intensity curves: cd (absolute photometry) or cd/klm."""
    return "cd" if dist.is_absolute else "cd/klm"


def draw_polar(dist, fig) -> None:
    """The polar curve of ``dist`` in :func:`curve_unit` into a sheet's panel ``fig``."""
    unit = curve_unit(dist)
    out = viz.polar_curve(dist, unit=unit, title=_NO_TITLE, into=fig)
    for t in out.luxkit_info["axes"].texts:  # the unit beside the rings would sit on the
        if t.get_text() == unit:             # 180 degree label in a panel this small;
            t.remove()                       # the legend and the title name it


def _draw_cartesian(dist, fig) -> None:
    out = viz.cartesian_curve(dist, unit=curve_unit(dist), title=_NO_TITLE, into=fig)
    ax = out.luxkit_info["axes"]
    lo, hi = ax.get_xlim()
    ax.set_xticks(np.arange(lo, hi + 1.0, 60.0 if hi > 90 else 30.0))
    ax.set_xlabel("\u03b3 (\u00b0): + on C = c, \u2212 on C = c + 180", fontsize=8)
    ax.tick_params(labelsize=7.5)


def _draw_cone(rows: list[ConeRow], names: tuple, u: _Units, upward: bool, fig) -> None:
    """Cone along the axis: the beam outline with diameter and illuminance per distance.

    The luminaire at the top and the cone opening downwards, or (``upward``, an
    up-light) at the bottom with the cone opening upwards.
    """
    ax = fig.add_subplot()
    d = np.array([u.from_m(r.distance_m) for r in rows])
    diam = [r.diameter_m[0] for r in rows]
    limits = (d[-1] * 1.06, -d[-1] * 0.08)
    ax.set_ylim(*(limits[::-1] if upward else limits))
    ax.set_xlim(-1.0, 1.0)
    ax.axis("off")
    widest = max((x for x in diam if x is not None), default=None)
    if widest is not None:
        half = np.array([0.0] + [0.42 * u.from_m(x) / u.from_m(widest) for x in diam])
        depth = np.concatenate([[0.0], d])
        ax.fill_betweenx(depth, -half, half, color="#f6d36b", alpha=0.6, linewidth=0)
        ax.plot(-half, depth, color="#b8860b", linewidth=1.0)
        ax.plot(half, depth, color="#b8860b", linewidth=1.0)
    ax.plot([0.0], [0.0], marker="^" if upward else "v", markersize=9, color="#1f4e9c")
    for r, dk in zip(rows, np.round(d, 6).tolist()):
        ax.axhline(dk, xmin=0.08, xmax=0.92, color="#999999", linewidth=0.5)
        ax.text(-0.99, dk, f"{dk:g} {u.length}", ha="left", va="center", fontsize=7)
        width = "-" if r.diameter_m[0] is None else _num(u.from_m(r.diameter_m[0]), 3)
        ax.text(0.99, dk, f"\u00d8 {width} {u.length}\n{_num(u.lux(r.illuminance_lx), 4)} "
                          f"{u.illuminance}", ha="right", va="center", fontsize=6.5,
                linespacing=1.0)
    ax.text(0.0, -d[-1] * 0.04, f"beam ({names[0]})", ha="center",
            va="top" if upward else "bottom", fontsize=7)


def _draw_isolux(dist, height_m: float, u: _Units, fig) -> None:
    """The viz isolux diagram; imperial: drawn with lengths in ft, which gives E in fc."""
    if u.system == "si":
        viz.isolux_diagram(dist, height_m=height_m, title=_NO_TITLE, into=fig)
        return
    # E = I cos^3 / h^2 with h in feet is lm/ft^2 = fc: the same picture, relabelled
    out = viz.isolux_diagram(dist, height_m=u.from_m(height_m), title=_NO_TITLE, into=fig)
    ax = out.luxkit_info["axes"]
    ax.set_xlabel("x along C0 (ft)", fontsize=9)
    ax.set_ylabel("y along C90 (ft)", fontsize=9)
    for t in ax.texts:
        t.set_text(t.get_text().replace(" lx", " fc"))
    legend = ax.get_legend()
    if legend is not None:
        legend.set_title(legend.get_title().get_text().replace(" lx", " fc"))
    for patch in ax.patches:  # the luminaire outline was drawn at its size in metres
        patch.set_transform(_scaled(1.0 / FOOT_M) + ax.transData)
    fig.axes[-1].set_ylabel("Illuminance (fc)", fontsize=9)


def _scaled(factor: float):
    from matplotlib.transforms import Affine2D

    return Affine2D().scale(factor)


# ---------------------------------------------------------------------------
# tables
# ---------------------------------------------------------------------------

def _zonal_tables(dist, flux: float) -> tuple[Table, Table]:
    zones = zonal_lumens(dist)
    lamp = dist.lamp_flux_lm

    def row(key):
        lm = zones[key]
        lamp_pct = "-" if not lamp else f"{100.0 * lm / lamp:.1f}"
        return (f"{key}\u00b0", _num(lm, 5), f"{100.0 * lm / flux:.1f}" if flux > 0 else "-",
                lamp_pct)

    header = (("zone \u03b3", "lm", "% luminaire", "% lamp"),)
    tens = [k for k in zones if int(k.split("-")[1]) - int(k.split("-")[0]) == 10]
    ranges = [k for k in zones if k not in tens]
    return (Table("Zonal lumens, 10\u00b0 zones", header, tuple(row(k) for k in tens),
                  width=0.5),
            Table("Cumulative zones", header, tuple(row(k) for k in ranges), width=0.5,
                  note="\u03b3 from nadir in the luminaire frame; exact integrals of the "
                       "interpolated distribution"))


def _ugr_block(dist) -> Table:
    t = ugr_table(dist)
    header = (("", ("viewed crosswise", 5), ("viewed endwise", 5)),
              ("\u03c1 ceiling %",) + tuple(f"{round(100 * r[0])}" for r in UGR_REFLECTANCES) * 2,
              ("\u03c1 walls %",) + tuple(f"{round(100 * r[1])}" for r in UGR_REFLECTANCES) * 2,
              ("\u03c1 floor %",) + tuple(f"{round(100 * r[2])}" for r in UGR_REFLECTANCES) * 2)
    rows = tuple((f"{x}H x {y}H",) + tuple(ugr_text(v) for v in row)
                 for (x, y), row in zip(UGR_ROOMS, t.table.tolist()))
    note = (f"CIE 190 tabular method, SHR {t.shr:g}, for {_num(t.flux_lm, 5)} lm; for another "
            f"flux add 8 log10(flux / {_num(t.flux_lm, 5)} lm). Crosswise: line of sight along "
            "C0-C180." + "".join(f" {n}." for n in ugr_notes(c for r in rows for c in r[1:])))
    return Table("UGR table (CIE 190)", header, rows, note=note)


def _cu_block(dist) -> Table:
    t = cu_table(dist)
    header = (("\u03c1 ceiling %",) + tuple(f"{round(100 * c)}" for c, _ in CU_COLUMNS),
              ("\u03c1 walls %",) + tuple(f"{round(100 * w)}" for _, w in CU_COLUMNS))
    rows = tuple((f"RCR {r}",) + tuple(f"{100.0 * v:.0f}" for v in row)
                 for r, row in zip(CU_RCR, t.table.tolist()))
    basis = "per lamp lumen" if t.basis == "lamp" else "per luminaire lumen (absolute photometry)"
    note = (f"IES zonal-cavity method, CU in %, {basis}; floor cavity reflectance "
            f"{round(100 * CU_FLOOR_CAVITY)} %.")
    return Table("Coefficients of utilisation", header, rows, note=note)


def _luminance_block(dist) -> Table:
    t = luminance_table(dist)
    header = (("\u03b3",) + tuple(f"C{c:g}" for c in t.c_deg.tolist()),)
    rows = tuple((f"{g:g}\u00b0",) + tuple(_num(v, 4) if math.isfinite(v) else "-"
                                          for v in t.luminance_cd_m2[:, k].tolist())
                 for k, g in enumerate(t.gamma_deg.tolist()))
    return Table("Luminance (cd/m\u00b2)", header, rows,
                 note="L = I / projected luminous area, from the file's luminous opening.")


def _cd_text(v: float) -> str:
    if v >= 100.0:
        return f"{v:.0f}"
    if v >= 10.0:
        return f"{v:.1f}"
    return f"{v:.2f}"


def _intensity_block(dist) -> Table:
    h_name, v_name = ("C", "\u03b3") if dist.photometric_type == "C" else ("H", "V")
    header = ((f"{v_name} \\ {h_name}",) + tuple(f"{h:g}\u00b0"
                                                  for h in dist.h_stored_deg.tolist()),)
    cd = dist.stored_cd
    rows = tuple((f"{v:g}\u00b0",) + tuple(_cd_text(x) for x in cd[:, k].tolist())
                 for k, v in enumerate(dist.v_stored_deg.tolist()))
    ballast = "ballast factor" if dist.operating_factor != 1.0 else "no ballast factor"
    note = (f"Luminous intensity in cd as stored ({dist.symmetry} symmetry), candela "
            f"multiplier, {ballast} and any rescaling applied.")
    return Table("Intensity table (cd)", header, rows, note=note)


# ---------------------------------------------------------------------------
# the sheet
# ---------------------------------------------------------------------------

def _optional(build: Callable, what: str, omitted: list[str]):
    """``build()``, or None with a note in ``omitted`` when the file cannot give it."""
    try:
        return build()
    except InputError as exc:
        omitted.append(f"{what}: not shown ({exc})")
        return None


def _file_digest(source: str) -> str | None:
    if not source or source == "<string>" or not Path(source).is_file():
        return None
    return hashlib.sha256(read_input_bytes(source, what="a photometric file")).hexdigest()


def _beam_blocks(dist, u: "_Units", omitted: list[str]) -> tuple[Block, ...]:
    """The cone diagram and table along the axis, and the isolux diagram if light lands."""
    distances = [u.to_m(x) for x in CONE_DISTANCES[u.system]]
    rows = cone_rows(dist, distances)
    upward = bool(cone_axis(dist)[2] > 0)
    names = principal_beams(dist).planes
    plane_names = ("all planes",) if dist.symmetry == "rotational" and len(names) == 1 \
        else names
    blocks: list[Block] = [
        Picture("Cone diagram" + (" (upwards)" if upward else ""),
                partial(_draw_cone, rows, plane_names, u, upward), 1.25, width=0.45),
        Table("Cone along the " + ("upward axis" if upward else "photometric axis"),
              ((f"distance ({u.length})",) + tuple(f"\u00d8 {n} ({u.length})" for n in plane_names)
               + (f"E axis ({u.illuminance})",),),
              tuple((f"{round(u.from_m(r.distance_m), 6):g}",)
                    + tuple("-" if x is None else _num(u.from_m(x), 3) for x in r.diameter_m)
                    + (_num(u.lux(r.illuminance_lx), 4),) for r in rows),
              note="Beam diameter 2 d tan(beam/2) from the IES beam angle (50 % of the "
                   "maximum) of each plane; E on the axis, on a plane facing the luminaire.",
              width=0.55)]
    height = typical_height_m(dist, units=u.system)
    where = "below" if height > 0 else "above"

    def isolux():
        grid = viz.isolux_grid(dist, height_m=height, n=41)
        if not grid.lux.max() > 1e-9 * max(dist.max_intensity_cd, 1e-300) / height ** 2:
            raise InputError(f"no light reaches the plane {abs(height):g} m {where} the "
                             "luminaire")
        return Picture(f"Isolux diagram, plane {round(abs(u.from_m(height)), 3):g} {u.length} "
                       f"{where} the luminaire ({u.illuminance})",
                       partial(_draw_isolux, dist, height, u), 0.8, width=0.8)

    pic = _optional(isolux, "isolux diagram", omitted)
    return tuple(blocks) + ((pic,) if pic is not None else ())


def _draw_cvg(metrics, fig) -> None:
    viz_colour.colour_vector_graphic(metrics, into=fig)


def _draw_spectrum(spectrum, fig) -> None:
    viz_colour.spectrum_plot(spectrum, into=fig)


def _colour_blocks(dist) -> tuple[Block, ...]:
    """The colour section: the figures of the spectrum (with its colour vector graphic and
    its curve), the file's declared values, and the colour warnings; empty when the file
    has neither a spectrum nor a declared colour value."""
    found = luminaire_colour(dist)
    if found is None:
        return ()
    rows = colour_rows(found.as_dict())
    c = found.computed
    blocks: list[Block] = [Facts("Colour", tuple(rows), width=0.55 if c is not None else 1.0)]
    if c is not None and c.cvg_test is not None:
        blocks.append(Picture("TM-30 colour vector graphic",
                              partial(_draw_cvg, c), 1.0, width=0.45))
    if found.spectrum is not None and found.spectrum.spectrum.temperature_k is None \
            and found.spectrum.spectrum.wavelengths_nm is not None:
        blocks.append(Picture("Relative spectral power",
                              partial(_draw_spectrum, found.spectrum.spectrum), 0.4, width=1.0))
    if c is not None and c.ri is not None:
        blocks.append(Table("CIE 13.3 colour rendering indices",
                            (("",) + tuple(f"R{k + 1}" for k in range(14)) + ("Ra",),),
                            (("",) + tuple(f"{v:.0f}" for v in c.ri) + (f"{c.ra:.0f}",),)))
    if found.warnings:
        blocks.append(Notes("Colour warnings", found.warnings))
    return tuple(blocks)


def _note_blocks(dist, omitted: list[str]) -> tuple[Block, ...]:
    """The reader's warnings, what the sheet leaves out and the file's keywords."""
    meta = dist.meta
    warnings = tuple(str(w) for w in dist.warnings) or ("The reader gave no warnings.",)
    keywords = tuple(f"[{k}] {v}" for k, v in meta.keyword_lines) or tuple(
        f"[{k}] {v}" for k, v in meta.keywords.items())
    last: list[Block] = [Notes("Reader warnings", warnings)]
    if omitted:
        last.append(Notes("Not shown", tuple(omitted)))
    if keywords:
        last.append(Notes("File keywords", keywords))
    return tuple(last)


def sheet(dist, *, units: str = "si", lumens: float | None = None) -> Sheet:
    """The layout description of a datasheet (see the module docstring).

    Parameters
    ----------
    dist : Distribution
    units : {"si", "imperial"}
    lumens : float, optional
        Rescale to this luminaire flux first (lm), as ``--lumens`` does.

    Returns
    -------
    Sheet

    Examples
    --------
    A 1000 cd cosine downlight without a luminous opening (so no UGR and no
    luminance table) emits about 1000 pi lm (exactly the integral of the piecewise-linear
    5-degree table):

    >>> from luxkit import Distribution
    >>> g = np.arange(0.0, 91.0, 5.0)
    >>> s = sheet(Distribution.from_arrays([0.0], g, [1000 * np.cos(np.radians(g))]))
    >>> [sec.title for sec in s.sections][:3]
    ['Luminaire and key figures', 'Beam and illuminance', 'Zonal lumens']
    >>> dict(s.sections[0].blocks[1].rows)["luminaire flux"]
    '3139.6 lm'
    >>> s.sections[-1].blocks[1].lines[0]  # doctest: +ELLIPSIS
    'UGR table: not shown (...)'
    """
    u = _Units(_check_units(units))
    if lumens is not None:
        dist = rescale(dist, luminaire_flux_lm=lumens)
    flux = luminous_flux(dist)
    omitted: list[str] = []
    meta = dist.meta
    name = Path(meta.source).name if meta.source and meta.source != "<string>" else "<string>"
    page1 = (Facts("Luminaire", tuple(_identity_rows(dist, u, lumens)), width=0.47),
             Facts("Key figures", tuple(_key_rows(dist, flux)), width=0.53),
             Picture(f"Polar curve ({curve_unit(dist)})", partial(draw_polar, dist), 1.15,
                     width=0.5),
             Picture(f"Cartesian curve ({curve_unit(dist)})", partial(_draw_cartesian, dist),
                     1.15, width=0.5))
    zonal = _zonal_tables(dist, flux) if flux > 0 else ()
    glare = [b for b in (_optional(partial(_ugr_block, dist), "UGR table", omitted),)
             if b is not None]
    util = [b for b in (_optional(partial(_cu_block, dist), "CU table", omitted),
                        _optional(partial(_luminance_block, dist), "luminance table", omitted))
            if b is not None]
    sections = [Section("Luminaire and key figures", page1, new_page=False),
                Section("Beam and illuminance", _beam_blocks(dist, u, omitted)),
                Section("Zonal lumens", tuple(zonal) + tuple(glare)),
                Section("Utilisation and luminance", tuple(util)),
                Section("Colour", _colour_blocks(dist)),
                Section("Intensity table", (_intensity_block(dist),)),
                Section("Warnings and notes", _note_blocks(dist, omitted), new_page=False)]
    title = meta.luminaire or name
    subtitle = " \u00b7 ".join(x for x in (meta.manufacturer, meta.keywords.get("LUMCAT")
                                           or meta.luminaire_number) if x and x != title)
    return Sheet(title, subtitle or "Photometric datasheet",
                 tuple(s for s in sections if s.blocks), name, _file_digest(meta.source),
                 __version__, units)


# ---------------------------------------------------------------------------
# writing
# ---------------------------------------------------------------------------

def _output_format(path: Path) -> str:
    try:
        return REPORT_FORMATS[path.suffix.lower()]
    except KeyError:
        raise InputError(f"{path.name}: a sheet is written as .pdf or .html; found "
                         f"{path.suffix or 'no suffix'}") from None


def _check_paper(paper: str) -> str:
    if paper not in PAPER_SIZES:
        raise InputError(f"paper must be one of {', '.join(PAPER_SIZES)}; found {paper!r}")
    return paper


def render(doc: Sheet, path: str | os.PathLike, *, paper: str = "a4",
           force: bool = False) -> Path:
    """Write a :class:`Sheet` as PDF or HTML (from the suffix), atomically."""
    path = Path(path)
    fmt = _output_format(path)
    if fmt == "pdf":
        write_pdf(doc, path, paper=_check_paper(paper), force=force)
    else:
        _check_paper(paper)
        write_atomic(path, html_text(doc), force=force)
    return path


def report(dist, path: str | os.PathLike, *, units: str = "si", paper: str = "a4",
           lumens: float | None = None, ballast: bool = True, force: bool = False) -> Path:
    """Write the photometric datasheet of ``dist`` to ``path`` (.pdf or .html).

    Parameters
    ----------
    dist : Distribution
    path : str or Path
        ``.pdf`` (vector, fonts embedded, one or more pages) or ``.html`` (one
        self-contained file). Written atomically; never through a link.
    units : {"si", "imperial"}
    paper : {"a4", "letter"}
        PDF page size.
    lumens : float, optional
        Rescale to this luminaire flux (lm) first.
    ballast : bool
        Keep the file's ballast factor in the figures (default, as LM-63 applies
        it to every candela); False leaves it out (``--no-ballast``). The key
        figures say which, wherever the factor is not 1.
    force : bool
        Replace a read-only file.

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from luxkit import Distribution
    >>> d = Distribution.from_arrays([0.0], [0.0, 45.0, 90.0], [[100.0, 80.0, 0.0]])
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "sheet.html"
    >>> _ = report(d, out)
    >>> "<svg" in out.read_text()
    True
    """
    path = Path(path)
    _output_format(path)
    _check_paper(paper)
    source = getattr(dist.meta, "source", None)
    if source and source != "<string>" and Path(source).exists():
        if same_file(source, path):
            raise InputError(f"{path}: refusing to overwrite the input file")
    if not ballast:
        dist = dist.with_ballast(False)
    return render(sheet(dist, units=units, lumens=lumens), path, paper=paper, force=force)


@dataclass
class ReportBatch:
    """Outcome of :func:`report_many`: sheets written and (file, one-line reason) failed."""

    written: list[tuple[str, str]] = field(default_factory=list)
    failed: list[tuple[str, str]] = field(default_factory=list)


def report_many(sources, out_dir: str | os.PathLike, *, format: str = "pdf",
                units: str = "si", paper: str = "a4", lumens: float | None = None,
                ballast: bool = True, strict: bool = True, allow_paths=None,
                force: bool = False, progress=None) -> ReportBatch:
    """One sheet per photometric file of a folder, glob or list, into ``out_dir``.

    The inputs' tree is kept under ``out_dir`` (created if needed). A file
    that fails (unreadable, or a sheet that cannot be made) is listed in
    ``failed`` with a one-line reason and leaves no output; the others go on.
    ``progress(path)`` is called after each file; ``strict`` and
    ``allow_paths`` go to :func:`read`, ``units``, ``paper``, ``lumens`` and
    ``ballast`` to :func:`report`.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> tmp = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (tmp / "bad.ies").write_text("not photometry")
    >>> res = report_many(tmp, tmp / "sheets", format="html")
    >>> [pathlib.Path(f).name for f, _ in res.failed], res.written
    (['bad.ies'], [])
    """
    from ..convert import one_line, plan_batch  # the writers it loads: for batches only

    if format not in ("pdf", "html"):
        raise InputError(f"format must be pdf or html; found {format!r}")
    _check_units(units)
    _check_paper(paper)
    plan = plan_batch(sources, out_dir, "." + format)
    result = ReportBatch()
    for k, (f, dst) in enumerate(zip(plan.files, plan.targets)):
        try:
            if k in plan.refused:
                raise InputError(plan.refused[k])
            dist = read(f, strict=strict, allow_paths=allow_paths)
            dst.parent.mkdir(parents=True, exist_ok=True)
            report(dist, dst, units=units, paper=paper, lumens=lumens, ballast=ballast,
                   force=force)
            result.written.append((str(f), str(dst)))
        except Exception as exc:  # noqa: BLE001 - one file's error never stops the batch
            result.failed.append((str(f), one_line(exc)))
        if progress is not None:
            progress(f)
    return result
