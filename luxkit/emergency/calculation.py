"""The emergency lighting calculation: direct light of the emergency luminaires on the
routes, areas and points, and the figures the rule sets read.

As EN 1838 asks, only the light that reaches a point directly counts: the scene's
meshes cast shadows (``shadows=True``), their reflectances are not used (a calculation
that added interreflections would not be an EN 1838 calculation, so there is no option
for it; reflected light is left out of emergency lighting design, EN 1838:2013 4.1.1
[clause text not checked]). Each luminaire's maintenance factor applies (the ageing of
the emergency source as the scene gives it). The engine is :func:`luxkit.illuminance`
(point sources, inverse square and cosine laws) with the scene's occluders.

Figures (lux, points in world metres):

- routes: ``centre_*`` (EN 1838:2013 4.2.1-4.2.2: each strip's centre line, the worst
  strip; one strip up to 2 m), ``band_min_lx`` (each strip's central half),
  ``zone_min_lx`` (2024: the width less min(W/4, 0.5 m) a side), ``path_*`` (the route's
  own centre line: NFPA 101's path of egress; ``path_avg_lx`` weighted by length, and the
  values at the end of the rated duration, each luminaire times its
  ``end_of_duration_factor``);
- open and high-risk areas: ``min_lx``, ``max_lx``, ``avg_lx``, ``ratio`` (Emax/Emin) on
  the core grid;
- safety points: ``ev_lx``, the illuminance on the vertical plane the equipment faces.

Emax/Emin is infinite where Emin is 0 (it then fails every ratio limit).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..illuminance import Occluder, illuminance
from .parse import EmergencyPlan
from .rules import ROUTE_STRIP_MAX_M
from .targets import EscapeRoute, HighRiskArea, OpenArea, SafetyPoint, zone_border_m

__all__ = ["TargetResult", "EmergencyCalculation", "calculate", "ratio", "point_sets",
           "figures"]

_UP = np.array([0.0, 0.0, 1.0])


def ratio(e_max: float, e_min: float) -> float:
    """Emax/Emin (inf when Emin is 0 and Emax is not; 1 for an unlit 0/0).

    >>> ratio(40.0, 1.0), ratio(1.0, 0.0)
    (40.0, inf)
    """
    if e_min > 0:
        return float(e_max / e_min)
    return math.inf if e_max > 0 else 1.0


@dataclass(eq=False)
class TargetResult:
    """The figures of one route, area or point, and its calculation points.

    ``kind`` is "route", "open_area", "high_risk" or "safety_point"; ``figures`` the
    values the rule sets read (lux, ratios, and ``*_at`` the (x, y, z) of a minimum);
    ``points`` the named point sets, each ``(points (n, 3), lux (n,))``, for pictures.
    """

    kind: str
    target: object
    figures: dict
    points: dict = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.target.name  # type: ignore[attr-defined]

    def as_dict(self) -> dict:
        return {"kind": self.kind, "name": self.name, "figures": dict(self.figures),
                "points": {k: len(v[0]) for k, v in self.points.items()}}


@dataclass(eq=False)
class EmergencyCalculation:
    """Every target's figures, the luminaires' light computed once."""

    plan: EmergencyPlan
    targets: list[TargetResult]
    shadows: bool
    notes: list[str] = field(default_factory=list)


class _Light:
    """The emergency luminaires, grouped by their end-of-duration factor, and the
    occluders: lux at points at the start and at the end of the duration."""

    def __init__(self, plan: EmergencyPlan, shadows: bool):
        scene = plan.scene
        self.occ = Occluder(scene.occluders) if shadows and scene.occluders else None
        groups: dict[float, list] = {}
        for e in plan.luminaires:
            groups.setdefault(1.0 if e.end_factor is None else e.end_factor, []).append(
                e.luminaire)
        self.groups = groups
        self.limits = scene.limits
        self.source = scene.source

    def _check(self, n: int) -> None:
        n_lum = sum(len(g) for g in self.groups.values())
        self.limits.check("points", n, "emergency calculation points", f"{self.source}: ")
        self.limits.check("pairs", n * n_lum, "emergency point-luminaire pairs",
                          f"{self.source}: ")

    def pair(self, pts: np.ndarray, normals=_UP) -> tuple[np.ndarray, np.ndarray]:
        """Lux at ``pts`` (n, 3) on planes of ``normals``: at the start and at the end of
        the rated duration."""
        self._check(len(pts))
        start, end = np.zeros(len(pts)), np.zeros(len(pts))
        for factor, lums in self.groups.items():
            e = illuminance(pts, normals, lums, self.occ)
            start += e
            end += factor * e
        return start, end


def _at(pts: np.ndarray, lux: np.ndarray) -> list[float]:
    return [float(v) for v in pts[int(np.argmin(lux))]]


def _on_floor(xy: np.ndarray, z: float) -> np.ndarray:
    return np.column_stack([xy, np.full(len(xy), float(z))])


def _strip_names(route: EscapeRoute) -> list[tuple[str, str, float, float]]:
    """(centre line set, band set, centre offset, strip width) per EN 1838:2013 strip."""
    strips = route.strips(ROUTE_STRIP_MAX_M)
    tag = (lambda k: "") if len(strips) == 1 else (lambda k: f" {k + 1}")
    return [(f"centre line{tag(k)}", f"central band{tag(k)}", c, w)
            for k, (c, w) in enumerate(strips)]


def point_sets(target) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The named point sets of a target, each ``(points (n, 3), normal (3,))``: a route's
    strip centre lines and bands, its 2024 central zone (wider than 2 m: up to 2 m it is
    the central band, W/4 either side) and (several strips) its own centre line; an area's core grid; a safety point's point on its vertical face."""
    if isinstance(target, EscapeRoute):
        z = target.z_m
        out = {}
        for line, band, centre, width in _strip_names(target):
            out[line] = (_on_floor(target.line(centre), z), _UP)
            out[band] = (_on_floor(target.band(centre, width / 4), z), _UP)
        half = target.width_m / 2 - zone_border_m(target.width_m)
        if target.width_m > ROUTE_STRIP_MAX_M:  # up to 2 m wide the zone is the band
            out["central zone (2024)"] = (_on_floor(target.band(0.0, half), z), _UP)
        if "centre line" not in out:
            out["path of egress"] = (_on_floor(target.line(0.0), z), _UP)
        return out
    if isinstance(target, SafetyPoint):
        return {"point": (target.position_m[None, :], target.facing)}
    return {"core": (_on_floor(target.core_points(), target.z_m), _UP)}


def _route_figures(route: EscapeRoute, lux: dict, lux_end: dict) -> dict:
    strips = _strip_names(route)
    lines = [lux[s[0]] for s in strips]
    figs: dict = {"strips": len(strips)}
    worst = min(range(len(strips)), key=lambda k: lines[k][1].min())
    figs["centre_min_lx"] = float(lines[worst][1].min())
    figs["centre_min_at"] = _at(*lines[worst])
    figs["centre_max_lx"] = max(float(e.max()) for _, e in lines)
    figs["centre_ratio"] = max(ratio(float(e.max()), float(e.min())) for _, e in lines)
    bands = [lux[s[1]] for s in strips]
    b = min(range(len(bands)), key=lambda k: bands[k][1].min())
    figs["band_min_lx"] = float(bands[b][1].min())
    figs["band_min_at"] = _at(*bands[b])
    zone_pts, e_zone = lux.get("central zone (2024)", lux[strips[0][1]])
    path_key = "centre line" if "centre line" in lux else "path of egress"
    path, e_path = lux[path_key]
    e_end = lux_end[path_key]
    w = route.line_weights(0.0)
    figs.update({
        "zone_border_m": zone_border_m(route.width_m), "zone_min_lx": float(e_zone.min()),
        "zone_min_at": _at(zone_pts, e_zone),
        "path_min_lx": float(e_path.min()), "path_min_at": _at(path, e_path),
        "path_max_lx": float(e_path.max()), "path_avg_lx": float(w @ e_path / w.sum()),
        "path_ratio": ratio(float(e_path.max()), float(e_path.min())),
        "path_min_end_lx": float(e_end.min()), "path_avg_end_lx": float(w @ e_end / w.sum()),
        "length_m": route.length_m, "width_m": route.width_m})
    return figs


def figures(target, lux: dict, lux_end: dict) -> dict:
    """The figures of a target from the lux of its :func:`point_sets` (``lux[name] =
    (points, lux)``; ``lux_end``: the lux at the end of the rated duration, by name)."""
    if isinstance(target, EscapeRoute):
        return _route_figures(target, lux, lux_end)
    if isinstance(target, SafetyPoint):
        pts, e = lux["point"]
        return {"ev_lx": float(e[0]), "at": pts[0].tolist()}
    pts, e = lux["core"]
    lo, hi = float(e.min()), float(e.max())
    figs = {"min_lx": lo, "min_at": _at(pts, e), "max_lx": hi, "avg_lx": float(e.mean()),
            "ratio": ratio(hi, lo), "area_m2": target.area_m2, "points": len(pts)}
    if isinstance(target, HighRiskArea):
        figs["task_lx"] = target.task_lx
    return figs


def _kind(target) -> str:
    if isinstance(target, EscapeRoute):
        return "route"
    if isinstance(target, HighRiskArea):
        return "high_risk"
    return "open_area" if isinstance(target, OpenArea) else "safety_point"


def _target(target, light: _Light) -> TargetResult:
    lux, lux_end = {}, {}
    for name, (pts, normal) in point_sets(target).items():
        start, end = light.pair(pts, normal)
        lux[name] = (pts, start)
        lux_end[name] = end
    return TargetResult(_kind(target), target, figures(target, lux, lux_end), lux)


def calculate(plan: EmergencyPlan, *, shadows: bool = True) -> EmergencyCalculation:
    """The figures of every route, area and point of ``plan`` (direct light only).

    ``shadows``: let the scene's ``casts_shadows`` meshes block light (EN 1838 counts the
    light that reaches the floor; switching it off is for comparison only).
    """
    light = _Light(plan, shadows)
    out = [_target(t, light) for t in plan.targets]
    notes = ["Direct light only (EN 1838): reflections are not counted"
             + ("; the meshes' reflectances are not used" if plan.scene.reflects else "") + "."]
    if not shadows:
        notes.append("Shadows were switched off: obstructions do not block light (not an "
                     "EN 1838 calculation).")
    return EmergencyCalculation(plan, out, shadows, notes)
