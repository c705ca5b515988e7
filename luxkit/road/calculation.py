"""The road calculation: EN 13201-3:2015 (and ANSI/IES RP-8) on a :class:`~luxkit.road.layout.Road`.

:func:`calculate` runs EN 13201-3:2015 on the field of the road's first pole row
(:mod:`luxkit.road.grids` has the points and observers):

1. luminance on the carriageway from the observer of each lane
   (:mod:`luxkit.road.luminance`), the luminaires within
   :data:`LUMINANCE_REACH_MH` mounting heights of the field on either side
   (EN 13201-3:2015 clause 7.1.2);
2. per observer ``Lavg`` and ``Uo = Lmin / Lavg`` over the whole field, and ``Ul
   = Lmin / Lmax`` along the centre line of the observer's own lane (clause 8,
   quality characteristics); the road's figures are the lowest over the
   observers (``Ul`` over the lanes);
3. ``fTI`` (:mod:`luxkit.road.glare`): the largest TI over the TI observer
   positions of every lane, with initial values (MF = 1) and the initial
   ``Lavg`` of that lane's observer;
4. ``REI``: the average horizontal illuminance on a strip just outside each edge
   of the carriageway over that on a strip just inside it, the strips as wide as
   the least of 5 m, half the carriageway and the cross-section outside that
   edge (unlimited if the cross-section ends there); the lower edge counts;
5. illuminance on the carriageway and on every strip with a class
   (:mod:`luxkit.road.illuminance`): ``Eavg``, ``Emin``, ``Emax``, ``Uo``,
   ``Ehs_avg``, ``Uo_hs``, ``Esc_min``, ``Ev_min``;
6. compliance with the classes (:mod:`luxkit.road.classes`).

Maintained values (each row's maintenance factor), except fTI (initial).
:func:`calculate_rp8` is the RP-8 method on the same layout. Warnings (a
guessed street side, r-table blanks used, luminaires beyond tan gamma 12, TI
angles below 1.5 deg) are in the result's ``warnings``.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from . import classes, grids
from .glare import REACH_M, threshold_increment, veiling_luminance
from .illuminance import (VERTICAL_HEIGHT_M, hemispherical, horizontal, semicylindrical,
                          vertical)
from .layout import LuminaireSet, Road, luminaire_sets
from .luminance import Luminance, light_pairs, luminance
from .rtable import r_class

__all__ = ["calculate", "calculate_rp8", "RoadResult", "RP8Result", "LaneResult", "AreaResult",
           "LUMINANCE_REACH_MH", "REI_STRIP_M", "METHODS", "csv_text", "compute",
           "field_luminaires"]

#: Luminaires within this many mounting heights of the field, on either side, are counted.
LUMINANCE_REACH_MH = 5.0
#: The widest REI strip (m).
REI_STRIP_M = 5.0


@dataclass(frozen=True)
class LaneResult:
    """The figures from the observer of one lane (cd/m^2; ``ti_pct`` in %)."""

    name: str
    observer_m: tuple[float, float, float]
    l_avg: float
    l_min: float
    l_max: float
    uo: float
    ul: float
    l_avg_initial: float
    ti_pct: float
    lv_max_cd_m2: float

    def as_dict(self) -> dict:
        """The lane's figures as a JSON-ready dict (cd/m², %)."""
        return {"lane": self.name, "observer_m": list(self.observer_m), "Lavg": self.l_avg,
                "Lmin": self.l_min, "Lmax": self.l_max, "Uo": self.uo, "Ul": self.ul,
                "Lavg_initial": self.l_avg_initial, "TI_percent": self.ti_pct,
                "Lv_max": self.lv_max_cd_m2}


@dataclass(frozen=True)
class AreaResult:
    """Illuminance figures of one area (the carriageway or a strip) and its grid."""

    name: str
    kind: str
    lighting_class: str | None
    figures: dict
    grid: grids.FieldGrid
    horizontal_lx: np.ndarray

    def as_dict(self) -> dict:
        """The area's figures as a JSON-ready dict (lx)."""
        return {"area": self.name, "kind": self.kind, "class": self.lighting_class,
                **self.figures, "points": int(self.horizontal_lx.size)}


@dataclass(frozen=True, eq=False)
class RoadResult:
    """What :func:`calculate` found (see the module docstring)."""

    road: Road
    field_start_m: float
    spacing_m: float
    grid: grids.FieldGrid
    luminance_cd_m2: tuple[np.ndarray, ...]   # per lane observer, (M * N,)
    illuminance_lx: np.ndarray                # horizontal, at the luminance points
    lanes: tuple[LaneResult, ...]
    figures: dict
    areas: tuple[AreaResult, ...]
    compliance: tuple[classes.Compliance, ...]
    luminaires_counted: int
    warnings: tuple[str, ...] = ()
    method: str = "EN 13201-3:2015"
    pole_rows: tuple[dict, ...] = ()

    def as_dict(self) -> dict:
        """The result as a JSON-ready dict (what ``luxkit road --json`` prints)."""
        return {"method": self.method, "title": self.road.title, "pole_rows": list(self.pole_rows),
                "field": {"start_m": self.field_start_m, "spacing_m": self.spacing_m,
                          "points_along": int(len(self.grid.x_m)),
                          "point_spacing_m": self.spacing_m / len(self.grid.x_m)},
                "surface": {"name": self.road.surface.name, "q0": self.road.surface.q0,
                            "s1": self.road.surface.s1},
                "luminaires_counted": self.luminaires_counted,
                "figures": self.figures, "lanes": [x.as_dict() for x in self.lanes],
                "areas": [a.as_dict() for a in self.areas],
                "compliance": [c.as_dict() for c in self.compliance],
                "warnings": list(self.warnings)}


def _sets(road: Road, x_lo: float, x_hi: float, warnings: list[str]) -> list[LuminaireSet]:
    return luminaire_sets(road, x_lo, x_hi, warnings=warnings)


def field_luminaires(road: Road, warnings: list[str] | None = None) -> list[LuminaireSet]:
    """The luminaires counted for the field: within LUMINANCE_REACH_MH x H of it."""
    warnings = [] if warnings is None else warnings
    x0, s = road.field_start_m(), road.field_spacing_m()
    reach = LUMINANCE_REACH_MH * max(r.height_m for r in road.rows)
    return _sets(road, x0 - reach, x0 + s + reach, warnings)


def _lane_spans(road: Road) -> list[tuple[int, float, float]]:
    e = road.edges_m()
    return [(k, float(e[k]), road.strips[k].width_m) for k in road.lane_indices()]


def _luminance_grid(road: Road) -> grids.FieldGrid:
    x = grids.longitudinal_positions_m(road.field_spacing_m(), road.field_start_m())
    return grids.field_grid(x, _lane_spans(road), per_strip=grids.lane_positions_m)


def _stats(values: np.ndarray) -> tuple[float, float, float]:
    return float(values.mean()), float(values.min()), float(values.max())


def _ratio(a: float, b: float) -> float:
    return a / b if b > 0 else float("nan")


def _note_r_use(lum: Luminance, surface_name: str, warnings: list[str], who: str) -> None:
    if lum.blank:
        text = (f"{who}: {lum.blank} point-luminaire pairs used blank cells of the "
                f"{surface_name} r-table (each filled from the last value of its row); they "
                f"give {100 * lum.blank_share:.2g} % of the luminance")
        if text not in warnings:
            warnings.append(text)
    if lum.beyond:
        text = (f"{who}: {lum.beyond} point-luminaire pairs lie beyond tan gamma 12 of the "
                "r-table (r taken as 0 there)")
        if text not in warnings:
            warnings.append(text)


def _ti(road: Road, lane_y: float, l_avg_initial: float, d_m: float, n: int,
        warnings: list[str]) -> tuple[float, float]:
    """(TI %, Lv max) over the TI observer positions of one lane."""
    x_start = grids.ti_observer_start_m(road.field_start_m(), road.reference_height_m())
    xs = x_start + d_m * np.arange(n)
    eyes = np.column_stack([xs, np.full(n, lane_y), np.full(n, grids.EYE_HEIGHT_M)])
    sets = _sets(road, xs[0], xs[-1] + REACH_M, warnings)
    veil = veiling_luminance(eyes, sets, age_years=road.observer_age)
    if veil.clamped:
        text = (f"{veil.clamped} luminaire-eye pairs lie nearer than 1.5 deg to the line of "
                "sight (TI): taken at 1.5 deg, the limit of the glare equation")
        if text not in warnings:
            warnings.append(text)
    lv = float(veil.lv_cd_m2.max()) if n else 0.0
    return float(threshold_increment(lv, l_avg_initial)), lv


def _area_figures(road: Road, spans, x_m, sets, *, full: bool) -> tuple[dict, grids.FieldGrid,
                                                                          np.ndarray]:
    """Illuminance figures over strips ``spans``; ``full`` adds the HS / SC / EV kinds."""
    g = grids.field_grid(x_m, spans)
    pts = g.points
    pairs = light_pairs(pts, sets)
    e = horizontal(pairs)
    e_avg, e_min, e_max = _stats(e)
    figs = {"Eavg": e_avg, "Emin": e_min, "Emax": e_max, "Uo": _ratio(e_min, e_avg)}
    if full:
        ehs = hemispherical(pairs)
        up = pts.copy()
        up[:, 2] = VERTICAL_HEIGHT_M
        pairs_up = light_pairs(up, sets)
        esc = np.minimum(semicylindrical(pairs_up, (1, 0)), semicylindrical(pairs_up, (-1, 0)))
        ev = np.minimum(vertical(pairs_up, (1, 0)), vertical(pairs_up, (-1, 0)))
        hs_avg, hs_min, _ = _stats(ehs)
        figs.update({"Ehs_avg": hs_avg, "Uo_hs": _ratio(hs_min, hs_avg),
                     "Esc_min": float(esc.min()), "Ev_min": float(ev.min())})
    return figs, g, e


def _rei(road: Road, x_m, sets) -> float:
    """The edge illuminance ratio (lower edge) of the carriageway."""
    right, left = road.carriageway_m()
    width = left - right
    total = float(road.edges_m()[-1])
    ratios = []
    for outside_room, sign in ((right, -1), (total - left, +1)):
        w = min(REI_STRIP_M, width / 2.0, outside_room if outside_room > 0 else REI_STRIP_M)
        if sign < 0:
            inner, outer = (0, right, w), (0, right - w, w)
        else:
            inner, outer = (0, left - w, w), (0, left, w)
        e_in = horizontal(light_pairs(grids.field_grid(x_m, [inner]).points, sets)).mean()
        e_out = horizontal(light_pairs(grids.field_grid(x_m, [outer]).points, sets)).mean()
        ratios.append(_ratio(float(e_out), float(e_in)))
    return float(min(ratios))


def _lane_results(road: Road, g: grids.FieldGrid, pairs, warnings: list[str]
                  ) -> tuple[list[LaneResult], list[np.ndarray]]:
    x0, s = road.field_start_m(), road.field_spacing_m()
    n = len(g.x_m)
    pts = g.points
    e = road.edges_m()
    results, per_observer = [], []
    for k in road.lane_indices():
        yc = float(e[k] + road.strips[k].width_m / 2.0)
        obs = (x0 - grids.OBSERVER_DISTANCE_M, yc, grids.EYE_HEIGHT_M)
        lum = luminance(pts, obs, pairs, road.surface)
        _note_r_use(lum, road.surface.name, warnings, f"{road.lane_name(k)} observer")
        initial = luminance(pts, obs, pairs, road.surface, maintained=False).cd_m2
        values = lum.cd_m2
        per_observer.append(values)
        l_avg, l_min, l_max = _stats(values)
        rows = np.flatnonzero(g.strip == k)
        centre = values.reshape(g.shape)[rows[len(rows) // 2]]
        ul = _ratio(float(centre.min()), float(centre.max()))
        ti, lv = _ti(road, yc, float(initial.mean()), s / n, n, warnings)
        results.append(LaneResult(road.lane_name(k), obs, l_avg, l_min, l_max,
                                  _ratio(l_min, l_avg), ul, float(initial.mean()), ti, lv))
    return results, per_observer


def calculate(road: Road) -> RoadResult:
    """EN 13201-3:2015 on ``road`` (see the module docstring).

    Examples
    --------
    >>> from luxkit.road.layout import load_road
    >>> res = calculate(load_road("data/roads/street.toml"))   # doctest: +SKIP
    >>> res.figures["Lavg"]                                      # doctest: +SKIP
    """
    warnings: list[str] = []
    sets = field_luminaires(road, warnings)
    g = _luminance_grid(road)
    pairs = light_pairs(g.points, sets)
    lanes, per_observer = _lane_results(road, g, pairs, warnings)
    e_grid = horizontal(pairs)
    figures = {"Lavg": min(x.l_avg for x in lanes), "Uo": min(x.uo for x in lanes),
               "Ul": min(x.ul for x in lanes), "fTI": max(x.ti_pct for x in lanes),
               "REI": _rei(road, g.x_m, sets)}
    cw_figs, cw_grid, cw_e = _area_figures(road, _lane_spans(road), g.x_m, sets, full=False)
    areas = [AreaResult("carriageway", "lane", road.lighting_class, cw_figs, cw_grid, cw_e)]
    e = road.edges_m()
    for k, strip in enumerate(road.strips):
        if strip.lighting_class is None:
            continue
        figs, sg, se = _area_figures(road, [(k, float(e[k]), strip.width_m)], g.x_m, sets,
                                     full=True)
        areas.append(AreaResult(road.lane_name(k), strip.kind, strip.lighting_class, figs, sg, se))
    compliance = _compliance(road, figures, areas)
    counted = sum(len(s.positions_m) for s in sets)
    return RoadResult(road, road.field_start_m(), road.field_spacing_m(), g, tuple(per_observer),
                      e_grid, tuple(lanes), figures, tuple(areas), tuple(compliance), counted,
                      tuple(warnings), pole_rows=_row_summary(road, sets))


def _row_summary(road: Road, sets: list[LuminaireSet]) -> tuple[dict, ...]:
    """Per pole row: what it is, the street side used and the luminaires counted."""
    out = []
    for k, row in enumerate(road.rows):
        mine = [s for s in sets if s.row == k]
        out.append({"file": row.file, "name": row.name, "arrangement": row.arrangement,
                    "side": row.side if row.arrangement == "single" else None,
                    "spacing_m": row.spacing_m, "height_m": row.height_m,
                    "overhang_m": row.overhang_m, "tilt_deg": row.tilt_deg,
                    "offset_m": row.offset_m,
                    "street_side_c_deg": mine[0].street_side_c_deg if mine else None,
                    "maintenance_factor": road.mf(row),
                    "luminaires_counted": sum(len(s.positions_m) for s in mine)})
    return tuple(out)


def _compliance(road: Road, figures: dict, areas: list[AreaResult]) -> list[classes.Compliance]:
    out = []
    target = road.lighting_class
    if target:
        fam = classes.family(target)
        figs = figures if fam == "M" else areas[0].figures
        out.append(classes.check(target, figs, area="carriageway"))
    for a in areas[1:]:
        if a.lighting_class:
            out.append(classes.check(a.lighting_class, a.figures, area=a.name))
    return out


# ---------------------------------------------------------------------------
# RP-8
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class RP8Result:
    """ANSI/IES RP-8 figures on the road's field (maintained values)."""

    road: Road
    grid: grids.FieldGrid
    luminance_cd_m2: np.ndarray
    illuminance_lx: np.ndarray
    figures: dict
    compliance: tuple[classes.Compliance, ...]
    luminaires_counted: int
    warnings: tuple[str, ...] = ()
    method: str = "ANSI/IES RP-8-18"

    def as_dict(self) -> dict:
        """The RP-8 result as a JSON-ready dict."""
        return {"method": self.method, "figures": self.figures,
                "points": int(self.luminance_cd_m2.size),
                "luminaires_counted": self.luminaires_counted,
                "compliance": [c.as_dict() for c in self.compliance],
                "warnings": list(self.warnings)}


def calculate_rp8(road: Road) -> RP8Result:
    """The RP-8 luminance and illuminance methods on ``road`` (grids: :mod:`luxkit.road.grids`).

    Each point is seen by its own observer, 83.07 m before it on its line, eye 1.45 m;
    ``Lv,max/Lavg`` takes the largest veiling luminance (K = 10, maintained like
    Lavg) over those observers, looking along the road 1 deg down.
    """
    warnings: list[str] = []
    sets = field_luminaires(road, warnings)
    n = grids.rp8_longitudinal_count(road.field_spacing_m())
    x = grids.longitudinal_positions_m(road.field_spacing_m(), road.field_start_m(), n)
    g = grids.field_grid(x, _lane_spans(road), per_strip=grids.rp8_lane_positions_m)
    pts = g.points
    pairs = light_pairs(pts, sets)
    eyes = pts + np.array([-grids.RP8_OBSERVER_DISTANCE_M, 0.0, grids.RP8_EYE_HEIGHT_M])
    lum = luminance(pts, eyes, pairs, road.surface)
    _note_r_use(lum, road.surface.name, warnings, "RP-8")
    e = horizontal(pairs)
    l_avg, l_min, l_max = _stats(lum.cd_m2)
    e_avg, e_min, _ = _stats(e)
    far = _sets(road, float(eyes[:, 0].min()), float(eyes[:, 0].max()) + REACH_M, warnings)
    mf = road.mf(road.rows[0])
    veil = veiling_luminance(eyes, far, k_factor=10.0)
    lv_max = float(veil.lv_cd_m2.max()) * mf
    figures = {"Lavg": l_avg, "Lmin": l_min, "Lmax": l_max, "Lavg/Lmin": _ratio(l_avg, l_min),
               "Lmax/Lmin": _ratio(l_max, l_min), "Lv,max": lv_max,
               "Lv,max/Lavg": _ratio(lv_max, l_avg), "Eavg": e_avg, "Emin": e_min,
               "Eavg/Emin": _ratio(e_avg, e_min)}
    out = []
    if road.rp8_class:
        key = road.rp8_class.lower()
        out = [classes.check(f"rp8:{key}", figures, area="roadway (luminance)"),
               classes.check(f"rp8-e:{key}", figures, area="roadway (illuminance)",
                             pavement=r_class(road.surface))]
    return RP8Result(road, g, lum.cd_m2, e, figures, tuple(out),
                     sum(len(s.positions_m) for s in sets), tuple(warnings))


#: The calculation methods, by name.
METHODS = {"EN 13201-3": calculate, "RP-8": calculate_rp8}


def compute(road: Road, method: str = "EN 13201-3"):
    """Run ``METHODS[method]`` on ``road``."""
    if method not in METHODS:
        raise InputError(f"method must be one of {', '.join(METHODS)}; found {method!r}")
    return METHODS[method](road)


def csv_text(result: RoadResult) -> str:
    """The grid as CSV: one row per point of the luminance field (L per lane observer
    and horizontal E) and per point of each illuminance area (E).

    Columns: ``grid, area, x_m, y_m, z_m, illuminance_lx``, then one
    ``luminance_cd_m2_<lane>`` column per lane observer (empty for area points).
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    names = [f"luminance_cd_m2_{x.name.replace(' ', '_')}" for x in result.lanes]
    w.writerow(["grid", "area", "x_m", "y_m", "z_m", "illuminance_lx", *names])
    pts = result.grid.points
    road = result.road
    for i, p in enumerate(pts):
        strip = int(result.grid.strip[i // len(result.grid.x_m)])
        w.writerow(["luminance", road.lane_name(strip), f"{p[0]:.4f}", f"{p[1]:.4f}",
                    f"{p[2]:.4f}", f"{result.illuminance_lx[i]:.6g}",
                    *(f"{lv[i]:.6g}" for lv in result.luminance_cd_m2)])
    for a in result.areas:
        for p, e in zip(a.grid.points, a.horizontal_lx):
            w.writerow(["illuminance", a.name, f"{p[0]:.4f}", f"{p[1]:.4f}", f"{p[2]:.4f}",
                        f"{e:.6g}", *([""] * len(names))])
    return buf.getvalue()

