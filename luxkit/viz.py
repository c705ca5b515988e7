"""Pictures: polar and cartesian intensity curves, the photometric solid, isolux
diagrams and false-colour illuminance renders.

This is the only luxkit module that uses matplotlib and pyvista. Both are
imported inside the functions, so ``import luxkit`` needs neither a display nor
a working OpenGL.

Every picture function returns the object that draws it, so a notebook can show
it and a script can save it with :func:`save`:

- :func:`polar_curve`, :func:`cartesian_curve`, :func:`isolux_diagram` return a
  :class:`matplotlib.figure.Figure` (PNG, SVG or PDF);
- :func:`photometric_solid` and :func:`scene_render` return a
  :class:`pyvista.Plotter` (PNG), off screen unless asked otherwise.

Conventions (as on lighting datasheets)
---------------------------------------
Polar curves are drawn in type C angles whatever the file's photometric type
(:meth:`luxkit.Distribution.intensity` converts): nadir (gamma = 0) at the
bottom, gamma = 180 at the top; a plane pair ``c`` is drawn with the C = c half
plane on the right and the C = c + 180 half plane on the left, so the default
pairs are C0 (right) / C180 (left) and C90 (right) / C270 (left). The rings are
labelled in cd, or in cd/klm (cd x 1000 / lamp flux for relative photometry,
cd x 1000 / luminaire flux for absolute photometry).

The isolux diagram shows the direct illuminance of an untilted luminaire on the
horizontal plane ``height_m`` below it::

    E(x, y) = I(C, gamma) cos^3(gamma) / h^2 = I(C, gamma) h / D^3,
    D = sqrt(x^2 + y^2 + h^2)

with x along C0 and y along C90 (the luminaire frame of :mod:`luxkit.geometry`
seen from above).

Off-screen 3-D rendering uses VTK's EGL (or OSMesa) fallback when there is no X
display; nothing else is needed on a machine with Mesa's EGL libraries.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .errors import InputError

__all__ = [
    "PLOT_KINDS",
    "INTENSITY_UNITS",
    "IsoluxGrid",
    "intensity_unit_factor",
    "polar_curve",
    "cartesian_curve",
    "isolux_grid",
    "isolux_diagram",
    "photometric_solid",
    "scene_render",
    "plot",
    "save",
    "show",
]

#: Units the intensity pictures can be labelled in.
INTENSITY_UNITS = ("cd", "cd/klm")

#: Colours and line styles of successive plane pairs (datasheet habit: the
#: C0-C180 pair solid red, C90-C270 dashed blue).
_PLANE_STYLES = (
    ("#c8102e", "-"),
    ("#1f4e9c", "--"),
    ("#2a9d3f", "-."),
    ("#8e44ad", ":"),
    ("#d9822b", (0, (5, 2, 1, 2))),
    ("#555555", (0, (1, 1))),
)

_DEFAULT_DPI = 150
_FIGURE_FORMATS = ("png", "svg", "pdf")
_PLOTTER_FORMATS = ("png",)


class IsoluxGrid(NamedTuple):
    """Illuminance on a horizontal plane below a luminaire.

    Attributes
    ----------
    x_m : (nx,) float
        Positions along C0 (luminaire x), metres.
    y_m : (ny,) float
        Positions along C90 (luminaire y), metres.
    lux : (ny, nx) float
        Direct illuminance in lx; ``lux[j, i]`` is at ``(x_m[i], y_m[j])``.
    height_m : float
        Distance from the luminaire down to the plane, metres.
    """

    x_m: np.ndarray
    y_m: np.ndarray
    lux: np.ndarray
    height_m: float


# ---------------------------------------------------------------------------
# units and labels
# ---------------------------------------------------------------------------

def _luminaire_flux_lm(dist) -> float:
    """Total luminaire flux in lm (luxkit.photometry when present, else a 1 deg midpoint sum)."""
    try:
        from .photometry import luminous_flux  # written alongside viz
    except ImportError:
        luminous_flux = None
    if luminous_flux is not None:
        result = luminous_flux(dist)
        for name in ("total_lm", "flux_lm", "total"):
            if hasattr(result, name):
                return float(getattr(result, name))
        return float(result)
    step = 1.0
    g = np.arange(step / 2, 180.0, step)
    c = np.arange(step / 2, 360.0, step)
    cc, gg = np.meshgrid(c, g, indexing="ij")
    cd = np.nan_to_num(dist.intensity(cc, gg))
    dw = np.radians(step) ** 2 * np.sin(np.radians(gg))
    return float(np.sum(cd * dw))


def intensity_unit_factor(dist, unit: str = "cd") -> float:
    """The factor that turns candela into ``unit`` (``"cd"`` or ``"cd/klm"``).

    For relative photometry cd/klm is cd x 1000 / lamp flux; for absolute
    photometry (no lamp flux) it is cd x 1000 / luminaire flux.

    Parameters
    ----------
    dist : luxkit.Distribution
    unit : {"cd", "cd/klm"}

    Returns
    -------
    float
        Multiply candela by this to get ``unit``.

    Examples
    --------
    >>> from luxkit import Distribution, LampSet, Metadata
    >>> m = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 2000.0)])
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]], meta=m)
    >>> intensity_unit_factor(d, "cd/klm")
    0.5
    """
    if unit == "cd":
        return 1.0
    if unit == "cd/klm":
        flux = dist.lamp_flux_lm
        if flux is None or not flux > 0:
            flux = _luminaire_flux_lm(dist)
        if not (np.isfinite(flux) and flux > 0):
            raise InputError("cannot express intensity in cd/klm: the distribution emits no "
                             "flux")
        return 1000.0 / float(flux)
    raise InputError(f"unit must be one of {', '.join(INTENSITY_UNITS)}; found {unit!r}")


def _title(dist, what: str) -> str:
    meta = getattr(dist, "meta", None)
    name = ""
    if meta is not None:
        name = meta.luminaire or ""
        if not name and meta.source and meta.source != "<string>":
            name = Path(meta.source).name
    if len(name) > 60:
        name = name[:57] + "..."
    return f"{name}\n{what}" if name else what


def _plane_pairs(planes_deg) -> list[float]:
    try:
        planes = [float(p) for p in np.atleast_1d(np.asarray(planes_deg, dtype=float))]
    except (TypeError, ValueError):
        raise InputError(f"planes must be C angles in degrees, found {planes_deg!r}") from None
    if not planes:
        raise InputError("at least one C plane is needed")
    if len(planes) > len(_PLANE_STYLES):
        raise InputError(f"at most {len(_PLANE_STYLES)} planes can be drawn, found "
                         f"{len(planes)}")
    if not all(np.isfinite(planes)):
        raise InputError(f"planes must be finite angles, found {planes_deg!r}")
    return [p % 360.0 for p in planes]


def _fmt_angle(a: float) -> str:
    return f"{a:g}"


def _pair_label(c: float) -> str:
    return f"C{_fmt_angle(c)}\u2013C{_fmt_angle((c + 180.0) % 360.0)}"


def _check_size(size_px, dpi) -> tuple[int, int, float]:
    try:
        w, h = (int(round(float(v))) for v in size_px)
        dpi = float(dpi)
    except (TypeError, ValueError):
        raise InputError(f"size_px must be (width, height) in pixels, found {size_px!r}") \
            from None
    if w < 100 or h < 100 or w > 10000 or h > 10000:
        raise InputError(f"picture size must be between 100 and 10000 pixels a side, found "
                         f"{w} x {h}")
    if not (20.0 <= dpi <= 1200.0):
        raise InputError(f"dpi must be between 20 and 1200, found {dpi:g}")
    return w, h, dpi


def _figure(size_px, dpi):
    from matplotlib.figure import Figure

    w, h, dpi = _check_size(size_px, dpi)
    fig = Figure(figsize=(w / dpi, h / dpi), dpi=dpi, layout="constrained")
    return fig


def _nice_ticks(vmax: float, nbins: int = 5) -> np.ndarray:
    from matplotlib.ticker import MaxNLocator

    if not (np.isfinite(vmax) and vmax > 0):
        vmax = 1.0
    ticks = MaxNLocator(nbins=nbins, steps=[1, 2, 2.5, 5, 10]).tick_values(0.0, vmax)
    ticks = ticks[ticks >= 0]
    while ticks[-1] < vmax * (1 - 1e-9):
        ticks = np.append(ticks, ticks[-1] + (ticks[1] - ticks[0]))
    return ticks


def _tick_label(v: float) -> str:
    if v == 0:
        return "0"
    if abs(v) >= 1e5 or abs(v) < 1e-2:
        return f"{v:.3g}"
    return f"{v:,.10g}".replace(",", "\u2009")


# ---------------------------------------------------------------------------
# polar and cartesian curves
# ---------------------------------------------------------------------------

def _plane_curve(dist, c: float, factor: float, step_deg: float):
    """Intensity along one plane pair as (signed gamma, value): + for C=c, - for C=c+180."""
    g = np.arange(0.0, 180.0 + step_deg / 2, step_deg)
    g[-1] = 180.0
    right = np.nan_to_num(dist.intensity(np.full_like(g, c), g)) * factor
    left = np.nan_to_num(dist.intensity(np.full_like(g, (c + 180.0) % 360.0), g)) * factor
    signed = np.concatenate([-g[::-1], g[1:]])
    values = np.concatenate([left[::-1], right[1:]])
    return signed, values


def polar_curve(dist, *, planes_deg=(0.0, 90.0), unit: str = "cd", size_px=(1050, 1200),
                dpi: float = _DEFAULT_DPI, title: str | None = None, step_deg: float = 0.5):
    """Polar intensity curves of plane pairs, as on a datasheet.

    Nadir (gamma 0) is at the bottom; for each pair ``c`` the C = c half plane
    is on the right and C = c + 180 on the left. The rings are labelled in
    ``unit``; the legend names the planes.

    Parameters
    ----------
    dist : luxkit.Distribution
    planes_deg : sequence of float
        One entry per plane pair: ``c`` draws C = c (right) with C = c + 180
        (left). Default C0-C180 and C90-C270.
    unit : {"cd", "cd/klm"}
    size_px : (int, int)
        Width and height of the picture in pixels (at ``dpi``).
    dpi : float
        Dots per inch (sets the size of text relative to the picture).
    title : str, optional
        Defaults to the luminaire's name and the quantity.
    step_deg : float
        Angular sampling of the curves.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit import Distribution
    >>> g = np.arange(0.0, 91.0, 5.0)
    >>> d = Distribution.from_arrays([0.0], g, 100 * np.cos(np.radians(g))[None, :])
    >>> fig = polar_curve(d)
    >>> fig.get_size_inches().round(2).tolist()
    [7.0, 8.0]
    """
    pairs = _plane_pairs(planes_deg)
    factor = intensity_unit_factor(dist, unit)
    fig = _figure(size_px, dpi)
    ax = fig.add_subplot(projection="polar")
    ax.set_theta_zero_location("S")
    ax.set_theta_direction(1)  # counterclockwise from the bottom: right half first

    vmax = 0.0
    handles = []
    for k, c in enumerate(pairs):
        signed, values = _plane_curve(dist, c, factor, step_deg)
        colour, style = _PLANE_STYLES[k]
        (line,) = ax.plot(np.radians(signed), values, color=colour, linestyle=style,
                          linewidth=2.0, label=_pair_label(c), zorder=3 + k)
        handles.append(line)
        vmax = max(vmax, float(np.max(values)))

    ticks = _nice_ticks(vmax)
    rmax = float(ticks[-1])
    ax.set_ylim(0.0, rmax)
    rings = ticks[1:]
    ax.set_yticks(rings)
    ax.set_yticklabels([_tick_label(r) for r in rings], fontsize=7.5, color="#333333")
    ax.set_rlabel_position(172.0)  # just right of the top, where downlights leave room
    angles = np.arange(0, 360, 30)
    ax.set_thetagrids(angles, [f"{a if a <= 180 else 360 - a}\u00b0" for a in angles],
                      fontsize=8.5)
    ax.tick_params(axis="x", pad=2)
    ax.grid(True, color="#bbbbbb", linewidth=0.6)
    ax.spines["polar"].set_color("#888888")
    # the unit sits next to the ring labels, outside the outer ring
    ax.text(np.radians(172.0), rmax * 1.13, unit, ha="center", va="center", fontsize=8.5,
            fontweight="bold", color="#333333")
    fig.suptitle(title if title is not None else
                 _title(dist, f"Luminous intensity ({unit})"), fontsize=10)
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 3),
               fontsize=9, frameon=False, title=f"planes (\u03b3 = 0 at nadir, rings in {unit})",
               title_fontsize=8.5)
    fig.luxkit_info = {"kind": "polar", "unit": unit, "rmax": rmax, "axes": ax,
                       "max_value": vmax}
    return fig


def cartesian_curve(dist, *, planes_deg=(0.0, 90.0), unit: str = "cd", size_px=(1350, 900),
                    dpi: float = _DEFAULT_DPI, title: str | None = None,
                    step_deg: float = 0.5):
    """Cartesian intensity curves I(gamma) of plane pairs.

    The horizontal axis is gamma from nadir: positive on the C = c half
    plane, negative on the C = c + 180 half plane (as the right and left halves
    of :func:`polar_curve`). The range shrinks to where the planes emit.

    Parameters and returns are as for :func:`polar_curve`.

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit import Distribution
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]])
    >>> fig = cartesian_curve(d, planes_deg=[0])
    >>> fig.axes[0].get_xlim()
    (-90.0, 90.0)
    """
    pairs = _plane_pairs(planes_deg)
    factor = intensity_unit_factor(dist, unit)
    fig = _figure(size_px, dpi)
    ax = fig.add_subplot()
    vmax = 0.0
    reach = 0.0
    for k, c in enumerate(pairs):
        signed, values = _plane_curve(dist, c, factor, step_deg)
        colour, style = _PLANE_STYLES[k]
        ax.plot(signed, values, color=colour, linestyle=style, linewidth=2.0,
                label=_pair_label(c))
        vmax = max(vmax, float(np.max(values)))
        lit = np.abs(signed[values > 1e-9 * max(float(np.max(values)), 1e-300)])
        if lit.size:
            reach = max(reach, float(lit.max()))
    span = min(180.0, max(30.0, 30.0 * np.ceil(reach / 30.0 - 1e-9)))
    ax.set_xlim(-span, span)
    ax.set_xticks(np.arange(-span, span + 1, 30.0 if span > 90 else 15.0))
    ticks = _nice_ticks(vmax)
    ax.set_ylim(0.0, float(ticks[-1]) * 1.02)
    ax.set_yticks(ticks)
    ax.set_yticklabels([_tick_label(t) for t in ticks])
    ax.set_xlabel("\u03b3 from nadir (\u00b0): right half plane C = c  |  negative: C = c + 180",
                  fontsize=9)
    ax.set_ylabel(f"Luminous intensity ({unit})", fontsize=9)
    ax.tick_params(labelsize=8.5)
    ax.grid(True, color="#dddddd", linewidth=0.6)
    ax.axvline(0.0, color="#999999", linewidth=0.8)
    ax.legend(fontsize=9, title="planes", title_fontsize=8.5, loc="upper right")
    fig.suptitle(title if title is not None else
                 _title(dist, f"Luminous intensity ({unit})"), fontsize=10)
    fig.luxkit_info = {"kind": "cartesian", "unit": unit, "axes": ax, "max_value": vmax}
    return fig


# ---------------------------------------------------------------------------
# isolux
# ---------------------------------------------------------------------------

def _check_height(height_m) -> float:
    try:
        h = float(height_m)
    except (TypeError, ValueError):
        raise InputError(f"height_m must be a number of metres, found {height_m!r}") from None
    if not (np.isfinite(h) and h > 0):
        raise InputError(f"mounting height must be a finite length > 0 m, found {h:g} m")
    return h


def _plane_lux(dist, x, y, h) -> np.ndarray:
    d = np.stack(np.broadcast_arrays(x, y, np.full(np.shape(x), -h)), axis=-1)
    dist3 = np.sqrt(np.sum(d * d, axis=-1))
    cd = np.nan_to_num(dist.intensity_at(d))
    return cd * h / dist3 ** 3


def _auto_extent(dist, h: float, floor_fraction: float) -> float:
    """Half width (m) of the square that holds the light above ``floor_fraction`` of E_max."""
    reach = h * np.tan(np.radians(84.0))
    s = np.linspace(-reach, reach, 241)
    xx, yy = np.meshgrid(s, s)
    e = _plane_lux(dist, xx, yy, h)
    emax = float(e.max())
    if not emax > 0:
        return h
    lit = e >= floor_fraction * emax
    r = max(float(np.abs(xx[lit]).max()), float(np.abs(yy[lit]).max()))
    r = max(r * 1.15, 0.5 * h)
    return float(_nice_ticks(r, nbins=4)[-1]) if r > 0 else h


def isolux_grid(dist, *, height_m: float, extent_m: float | None = None,
                n: int = 201) -> IsoluxGrid:
    """Direct illuminance on the horizontal plane ``height_m`` below an untilted luminaire.

    ``E = I(C, gamma) cos^3(gamma) / h^2`` on an ``n x n`` grid of the square
    ``[-extent_m, extent_m]^2`` (x along C0, y along C90).

    Parameters
    ----------
    dist : luxkit.Distribution
    height_m : float
        Mounting height above the plane, metres (> 0).
    extent_m : float, optional
        Half width of the square. By default large enough to hold everything
        brighter than 1 % of the maximum.
    n : int
        Points per side (>= 3).

    Returns
    -------
    IsoluxGrid

    Examples
    --------
    A 100 cd isotropic source 2 m above the plane gives 25 lx at nadir:

    >>> from luxkit import Distribution
    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[100.0, 100.0]])
    >>> grid = isolux_grid(d, height_m=2.0, extent_m=4.0, n=5)
    >>> float(grid.lux[2, 2])
    25.0
    """
    h = _check_height(height_m)
    if extent_m is None:
        extent = _auto_extent(dist, h, 0.01)
    else:
        try:
            extent = float(extent_m)
        except (TypeError, ValueError):
            raise InputError(f"extent_m must be a number of metres, found {extent_m!r}") \
                from None
        if not (np.isfinite(extent) and extent > 0):
            raise InputError(f"extent must be a finite length > 0 m, found {extent:g} m")
    n = int(n)
    if n < 3:
        raise InputError(f"n must be at least 3, found {n}")
    s = np.linspace(-extent, extent, n)
    xx, yy = np.meshgrid(s, s)
    return IsoluxGrid(s, s.copy(), _plane_lux(dist, xx, yy, h), h)


def _isolux_levels(emax: float) -> np.ndarray:
    """1-2-5 levels from about 1 % of E_max up to below E_max (at most 9 of them)."""
    if not emax > 0:
        return np.array([1.0])
    lo = emax * 0.01
    k0 = int(np.floor(np.log10(lo)))
    levels = []
    for k in range(k0, k0 + 4):
        for m in (1.0, 2.0, 5.0):
            v = m * 10.0 ** k
            if lo * 0.999 <= v < emax:
                levels.append(v)
    levels = np.array(levels)
    while len(levels) > 9:
        levels = levels[1::2] if len(levels) % 2 == 0 else levels[::2]
    return levels


def _outline(dist):
    """(kind, length_m, width_m) of the luminaire seen from below, or None."""
    meta = getattr(dist, "meta", None)
    if meta is None:
        return None
    dims = getattr(meta, "luminaire_dims_m", None)
    if dims and dims[0] > 0:
        length, width = float(dims[0]), float(dims[1])
        return ("circle" if width == 0 else "rect"), length, width or length
    op = getattr(meta, "opening", None)
    if op is None or op.shape == "point":
        return None
    if op.length_m <= 0 and op.width_m <= 0:
        return None
    round_ = any(w in op.shape for w in ("circ", "ellip", "sphere", "cylinder", "spheroid"))
    length = op.length_m or op.width_m
    width = op.width_m or op.length_m
    return ("circle" if round_ else "rect"), length, width


def isolux_diagram(dist, *, height_m: float, extent_m: float | None = None,
                   levels_lx=None, size_px=(1200, 1050), dpi: float = _DEFAULT_DPI,
                   title: str | None = None, n: int = 241):
    """Isolux diagram: labelled lux contours on the plane ``height_m`` below the luminaire.

    Filled bands between the levels, contour lines labelled in lx, a colour bar
    in lx, and the luminaire's outline (true size, from its dimensions or
    luminous opening) with a marker at the photometric centre.

    Parameters
    ----------
    dist : luxkit.Distribution
    height_m : float
        Mounting height above the plane, metres.
    extent_m : float, optional
        Half width of the plotted square (default: automatic).
    levels_lx : sequence of float, optional
        Contour levels in lx (default: a 1-2-5 series from about 1 % of E_max).
    size_px, dpi, title :
        As for :func:`polar_curve`.
    n : int
        Grid points per side.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from luxkit import Distribution
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0], [[1000.0, 0.0]])
    >>> fig = isolux_diagram(d, height_m=3.0)
    >>> fig.axes[0].get_xlabel()
    'x along C0 (m)'
    """
    from matplotlib import colormaps
    from matplotlib.colors import BoundaryNorm
    from matplotlib.patches import Ellipse, Rectangle

    grid = isolux_grid(dist, height_m=height_m, extent_m=extent_m, n=n)
    emax = float(grid.lux.max())
    if levels_lx is None:
        levels = _isolux_levels(emax)
    else:
        try:
            levels = np.unique(np.asarray(levels_lx, dtype=float).ravel())
        except (TypeError, ValueError):
            raise InputError(f"levels must be numbers in lx, found {levels_lx!r}") from None
        if levels.size == 0 or not np.all(np.isfinite(levels)) or levels[0] <= 0:
            raise InputError(f"levels must be finite illuminances > 0 lx, found "
                             f"{list(np.atleast_1d(levels_lx))}")
    fig = _figure(size_px, dpi)
    ax = fig.add_subplot()
    top = max(emax, float(levels[-1])) * 1.0001
    bounds = np.concatenate([[0.0], levels, [top]])
    cmap = colormaps["YlOrRd"].resampled(len(bounds) - 1)
    norm = BoundaryNorm(bounds, cmap.N)
    filled = ax.contourf(grid.x_m, grid.y_m, grid.lux, levels=bounds, cmap=cmap, norm=norm)
    lines = ax.contour(grid.x_m, grid.y_m, grid.lux, levels=levels, colors="#222222",
                       linewidths=0.8)
    ax.clabel(lines, fmt=lambda v: f"{_tick_label(v)} lx", fontsize=7.5, inline=True,
              inline_spacing=3)
    cbar = fig.colorbar(filled, ax=ax, ticks=bounds[1:-1], shrink=0.92, pad=0.02)
    cbar.ax.set_yticklabels([_tick_label(v) for v in bounds[1:-1]], fontsize=8)
    cbar.set_label("Illuminance (lx)", fontsize=9)
    # the luminaire
    outline = _outline(dist)
    if outline is not None:
        kind, length, width = outline
        style = dict(fill=False, edgecolor="#1f4e9c", linewidth=1.4, zorder=5)
        if kind == "rect":
            ax.add_patch(Rectangle((-length / 2, -width / 2), length, width, **style))
        else:
            ax.add_patch(Ellipse((0.0, 0.0), length, width, **style))
    ax.plot([0.0], [0.0], marker="+", markersize=12, markeredgewidth=1.6, color="#1f4e9c",
            linestyle="none", label="luminaire (photometric centre)", zorder=6)
    ax.set_aspect("equal")
    ax.set_xlabel("x along C0 (m)", fontsize=9)
    ax.set_ylabel("y along C90 (m)", fontsize=9)
    ax.tick_params(labelsize=8.5)
    ax.grid(True, color="#ffffff", linewidth=0.4, alpha=0.6)
    ax.legend(loc="upper left", fontsize=8, framealpha=0.85,
              title=f"E max = {_tick_label(round(emax, 3 - int(np.floor(np.log10(emax))) if emax > 0 else 0))} lx"
              if emax > 0 else None, title_fontsize=8)
    what = f"Isolux diagram: horizontal plane {height_m:g} m below the luminaire"
    fig.suptitle(title if title is not None else _title(dist, what), fontsize=10)
    fig.luxkit_info = {"kind": "isolux", "axes": ax, "grid": grid, "levels_lx": levels,
                       "cmap": cmap, "norm": norm}
    return fig


# ---------------------------------------------------------------------------
# 3-D: photometric solid
# ---------------------------------------------------------------------------

def _has_display() -> bool:
    if sys.platform.startswith("linux") or "bsd" in sys.platform:
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def _pyvista():
    try:
        import pyvista
    except ImportError:  # pragma: no cover - pyvista is a dependency
        raise InputError("3-D pictures need pyvista (pip install pyvista)") from None
    return pyvista


def _plotter(size_px, off_screen):
    pv = _pyvista()
    w, h, _ = _check_size(size_px, 100)
    if off_screen is None:
        off_screen = True
    if not off_screen and not _has_display():
        raise InputError("an interactive window needs a display (DISPLAY is not set); write "
                         "a picture with -o instead")
    plotter = pv.Plotter(off_screen=bool(off_screen), window_size=(w, h))
    plotter.set_background("white")
    return plotter


def _attach(plotter, info: dict) -> None:
    """Set ``plotter.luxkit_info`` (pyvista >= 0.45 refuses plain new attributes)."""
    pv = _pyvista()
    setter = getattr(pv, "set_new_attribute", None)
    if setter is not None:
        setter(plotter, "luxkit_info", info)
    else:  # pragma: no cover - older pyvista
        plotter.luxkit_info = info


def _scalar_bar_args(title: str, **extra) -> dict:
    args = dict(title=title, color="black", vertical=True, position_x=0.84, position_y=0.12,
                width=0.07, height=0.72, title_font_size=15, label_font_size=13,
                n_labels=6, fmt="%.4g", shadow=False, font_family="arial")
    args.update(extra)
    return args


def photometric_solid(dist, *, unit: str = "cd", size_px=(1200, 1000),
                      off_screen: bool | None = True, step_deg: float = 2.5,
                      title: str | None = None, cmap: str = "plasma"):
    """The photometric solid: the surface r = I(direction), coloured by intensity.

    The surface is drawn in the luminaire frame (x along C0, y along C90,
    nadir along -z), with labelled arrows for C0, C90 and nadir and a colour
    bar in ``unit``. The camera looks from the -y side, slightly from above,
    so C0 points right and nadir down.

    Parameters
    ----------
    dist : luxkit.Distribution
    unit : {"cd", "cd/klm"}
        Unit of the radius and the colours.
    size_px : (int, int)
        Window size in pixels.
    off_screen : bool
        Render off screen (default). False opens a window on :meth:`show`.
    step_deg : float
        Angular sampling of the surface in C and gamma.
    title : str, optional
    cmap : str
        A matplotlib colour map name.

    Returns
    -------
    pyvista.Plotter

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit import Distribution
    >>> g = np.arange(0.0, 91.0, 5.0)
    >>> d = Distribution.from_arrays([0.0], g, 100 * np.cos(np.radians(g))[None, :])
    >>> p = photometric_solid(d, size_px=(400, 300))
    >>> img = p.screenshot(return_img=True); p.close()
    >>> img.shape
    (300, 400, 3)
    """
    pv = _pyvista()
    factor = intensity_unit_factor(dist, unit)
    step = float(step_deg)
    if not (0.1 <= step <= 15.0):
        raise InputError(f"step_deg must be between 0.1 and 15 degrees, found {step:g}")
    g = np.linspace(0.0, 180.0, int(round(180.0 / step)) + 1)
    c = np.linspace(0.0, 360.0, int(round(360.0 / step)) + 1)
    cc, gg = np.meshgrid(c, g, indexing="ij")
    values = np.nan_to_num(dist.intensity(cc, gg)) * factor
    vmax = float(values.max())
    if not vmax > 0:
        raise InputError("the distribution is zero everywhere: there is no solid to draw")
    cr, gr = np.radians(cc), np.radians(gg)
    x = values * np.sin(gr) * np.cos(cr)
    y = values * np.sin(gr) * np.sin(cr)
    z = -values * np.cos(gr)
    surface = pv.StructuredGrid(x, y, z)
    label = f"Luminous intensity ({unit})"
    surface.point_data[label] = values.ravel(order="F")

    plotter = _plotter(size_px, off_screen)
    plotter.add_mesh(surface, scalars=label, cmap=cmap, clim=(0.0, vmax), smooth_shading=True,
                     ambient=0.35, diffuse=0.7, specular=0.0,
                     scalar_bar_args=_scalar_bar_args(label))
    # axes: C0 (+x), C90 (+y), nadir (-z), one length for all
    length = 1.25 * vmax
    arrows = [((1, 0, 0), "C0", "#c8102e"), ((0, 1, 0), "C90", "#1f4e9c"),
              ((0, 0, -1), "nadir (\u03b3 = 0)", "#222222")]
    for direction, text, colour in arrows:
        d = np.asarray(direction, dtype=float)
        arrow = pv.Arrow(start=(0.0, 0.0, 0.0), direction=d, scale=length, tip_length=0.08,
                         tip_radius=0.025, shaft_radius=0.007)
        plotter.add_mesh(arrow, color=colour, lighting=False)
        plotter.add_point_labels(np.array([d * length * 1.06]), [text], font_size=17,
                                 text_color=colour, shape=None, show_points=False,
                                 always_visible=True, bold=True)
    plotter.add_text(title if title is not None else _title(dist, "Photometric solid"),
                     position="upper_left", font_size=12, color="black")
    # camera: from -y and a little above, so +x is right and -z is down
    centre = np.array([0.0, 0.0, 0.5 * (min(z.min(), -length) + max(z.max(), 0.0))])
    plotter.camera.focal_point = tuple(centre)
    plotter.camera.position = tuple(centre + np.array([0.35, -3.2, 0.9]) * length)
    plotter.camera.up = (0.0, 0.0, 1.0)
    plotter.reset_camera_clipping_range()
    plotter.camera.zoom(1.15)
    _attach(plotter, {"kind": "solid", "unit": unit, "max_value": vmax, "cmap": cmap,
                      "clim": (0.0, vmax)})
    return plotter


# ---------------------------------------------------------------------------
# 3-D: scene in false colour
# ---------------------------------------------------------------------------

def scene_render(scene, *, size_px=(1400, 1000), off_screen: bool | None = True,
                 cmap: str = "inferno", clim_lx=None, title: str | None = None):
    """A scene's meshes in false colour by illuminance, with luminaire glyphs.

    Not available until the scene loader lands; see :mod:`luxkit.scene`.
    """
    raise InputError("scene rendering needs luxkit.scene, which is not available yet")


# ---------------------------------------------------------------------------
# dispatch, saving, showing
# ---------------------------------------------------------------------------

#: The kinds :func:`plot` draws, mapped to their functions.
PLOT_KINDS = {
    "polar": polar_curve,
    "cartesian": cartesian_curve,
    "solid": photometric_solid,
    "isolux": isolux_diagram,
}


def plot(dist, kind: str = "polar", **options):
    """Draw one picture of ``dist``: ``kind`` is one of :data:`PLOT_KINDS`.

    The options go to the picture's function (e.g. ``height_m`` for isolux).

    >>> from luxkit import Distribution
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]])
    >>> plot(d, "cartesian").luxkit_info["kind"]
    'cartesian'
    """
    try:
        func = PLOT_KINDS[kind]
    except (KeyError, TypeError):
        raise InputError(f"kind must be one of {', '.join(PLOT_KINDS)}; found {kind!r}") \
            from None
    return func(dist, **options)


def _is_plotter(picture) -> bool:
    return hasattr(picture, "screenshot") and hasattr(picture, "render")


def save(picture, path, *, close: bool = True) -> Path:
    """Write a picture atomically (temporary file, then rename).

    Figures are written as PNG, SVG or PDF (from the suffix); plotters as PNG.

    Parameters
    ----------
    picture : matplotlib.figure.Figure or pyvista.Plotter
    path : str or Path
    close : bool
        Close a plotter after writing (frees its render window).

    Returns
    -------
    Path
        The path written.
    """
    path = Path(path)
    fmt = path.suffix.lower().lstrip(".")
    plotter = _is_plotter(picture)
    allowed = _PLOTTER_FORMATS if plotter else _FIGURE_FORMATS
    if fmt not in allowed:
        what = "3-D pictures" if plotter else "figures"
        raise InputError(f"{path.name}: {what} can be written as "
                         f"{', '.join('.' + a for a in allowed)}; found "
                         f"{'.' + fmt if fmt else 'no suffix'}")
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"{path}: folder {folder} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".{fmt}", dir=folder)
    os.close(fd)
    try:
        if plotter:
            picture.screenshot(tmp)
            if close:
                picture.close()
        else:
            picture.savefig(tmp, format=fmt, dpi=picture.dpi,
                            metadata={"Software": None} if fmt == "png" else None)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return path


def show(picture) -> None:
    """Open an interactive window on the picture (needs a display)."""
    if not _has_display():
        raise InputError("an interactive window needs a display (DISPLAY is not set); write "
                         "a picture with -o instead")
    if _is_plotter(picture):
        picture.show()
        return
    import matplotlib.pyplot as plt

    holder = plt.figure()
    manager = holder.canvas.manager
    manager.canvas.figure = picture
    picture.set_canvas(manager.canvas)
    plt.show()
