"""The plan picture of an emergency lighting check: routes, areas, points, luminaires and
the minimum points.

Seen from above: each escape route as its outline (the width W) with its centre line
dashed, each open area and high-risk area as its polygon (high-risk hatched), every
calculation point coloured by its illuminance (log scale, lux), the safety points as
diamonds with their vertical illuminance, the emergency luminaires as squares, and for
every target the point of its minimum (a red cross: the centre line's, or an area's
core; an orange triangle: the central band's) with the value. The title names the rule
sets and their verdicts. matplotlib is imported only here, inside the functions.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import viz
from .results import EmergencyResult

__all__ = ["plan_picture", "save_plan", "route_outline"]


def route_outline(route) -> np.ndarray:
    """(n, 2) the closed outline of a route: its left edge, then its right edge back."""
    hw = route.width_m / 2
    left, right = route.line(hw), route.line(-hw)
    return np.concatenate([left, right[::-1], left[:1]])


def _draw_targets(ax, result: EmergencyResult) -> None:
    from matplotlib.patches import Polygon

    plan = result.plan
    for r in plan.routes:
        ax.add_patch(Polygon(route_outline(r), closed=True, fill=False, edgecolor="#555555",
                             linewidth=0.8, zorder=2))
        c = r.line(0.0)
        ax.plot(c[:, 0], c[:, 1], color="#333333", linewidth=0.7, linestyle="--", zorder=3)
        ax.text(*c[0], f" {r.name}", fontsize=6.5, va="bottom", zorder=6)
    for a in plan.open_areas:
        ax.add_patch(Polygon(a.polygon_m, closed=True, fill=False, edgecolor="#2e7d32",
                             linewidth=0.9, zorder=2))
        ax.text(*a.polygon_m[0], f" {a.name}", fontsize=6.5, color="#2e7d32", va="bottom")
    for risk in plan.high_risk_areas:
        ax.add_patch(Polygon(risk.polygon_m, closed=True, fill=False, edgecolor="#b71c1c",
                             hatch="///", linewidth=0.9, zorder=2))
        ax.text(*risk.polygon_m[0], f" {risk.name}", fontsize=6.5, color="#b71c1c",
                va="bottom")


def _draw_lux(fig, ax, result: EmergencyResult) -> None:
    from matplotlib.colors import LogNorm

    pts, lux = [], []
    for t in result.targets:
        if t.kind == "safety_point":
            continue
        for p, e in t.points.values():
            pts.append(p)
            lux.append(e)
    if not pts:
        return
    p, e = np.concatenate(pts), np.concatenate(lux)
    positive = e[e > 0]
    lo = max(float(positive.min()) if positive.size else 0.01, 0.01)
    hi = max(float(e.max()), lo * 10)
    sc = ax.scatter(p[:, 0], p[:, 1], c=np.clip(e, lo, None), s=2, cmap="viridis",
                    norm=LogNorm(lo, hi), zorder=1, linewidths=0)
    fig.colorbar(sc, ax=ax, shrink=0.8, label="illuminance (lx)")


def _draw_minima(ax, result: EmergencyResult) -> None:
    for t in result.targets:
        f = t.figures
        marks = []
        if t.kind == "route":
            marks = [("centre_min_at", "centre_min_lx", "x", "#d32f2f"),
                     ("band_min_at", "band_min_lx", "^", "#ef6c00")]
        elif t.kind in ("open_area", "high_risk"):
            marks = [("min_at", "min_lx", "x", "#d32f2f")]
        for at, value, marker, colour in marks:
            x, y = f[at][:2]
            ax.scatter([x], [y], marker=marker, s=40, color=colour, zorder=7, linewidths=1.4)
            ax.annotate(f"{f[value]:.2g} lx", (x, y), xytext=(4, -9 if marker == "x" else 4),
                        textcoords="offset points",
                        fontsize=6, color=colour, zorder=8)
        if t.kind == "safety_point":
            x, y = f["at"][:2]
            ax.scatter([x], [y], marker="D", s=30, color="#6a1b9a", zorder=7)
            ax.annotate(f"{t.name}: Ev {f['ev_lx']:.2g} lx", (x, y), xytext=(4, 4),
                        textcoords="offset points", fontsize=6, color="#6a1b9a", zorder=8)


def _draw_luminaires(ax, result: EmergencyResult) -> None:
    pos = np.array([e.luminaire.position for e in result.plan.luminaires]).reshape(-1, 3)
    ax.scatter(pos[:, 0], pos[:, 1], marker="s", s=28, color="#1f4e9c", edgecolor="white",
               linewidth=0.6, zorder=9)


def plan_picture(result: EmergencyResult, *, into=None, size_px=(1400, 1000),
                 dpi: float = 150.0):
    """The plan (a matplotlib Figure, or drawn into ``into``, a Figure or SubFigure)."""
    fig = viz.new_figure(size_px, dpi, into)
    ax = fig.add_subplot()
    _draw_lux(fig, ax, result)
    _draw_targets(ax, result)
    _draw_minima(ax, result)
    _draw_luminaires(ax, result)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.05)
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    ax.tick_params(labelsize=7)
    verdicts = "; ".join(a.summary() for a in result.assessments)
    ax.set_title(f"Emergency lighting, direct light: {verdicts}", fontsize=8)
    return fig


def save_plan(result: EmergencyResult, path, **options) -> Path:
    """Write the plan picture (PNG, SVG or PDF by suffix) atomically."""
    return viz.save(plan_picture(result, **options), path)
