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
horizontal plane ``height_m`` below it (a negative ``height_m``: the plane
``|height_m|`` above it, facing down, for uplights)::

    E(x, y) = I(C, gamma) cos^3(gamma) / h^2 = I(C, gamma) |h| / D^3,
    D = sqrt(x^2 + y^2 + h^2)

with x along C0 and y along C90 (the luminaire frame of :mod:`luxkit.geometry`
seen from above).

Off-screen 3-D rendering uses VTK's EGL (or OSMesa) fallback when there is no X
display; nothing else is needed on a machine with Mesa's EGL libraries.
"""

from __future__ import annotations

import io
import os
import sys
import warnings
from pathlib import Path
from typing import Any, Callable, NamedTuple

import numpy as np

from ._io import atomic_output
from .distribution import Distribution
from .errors import InputError, LuxkitWarning
from .geometry import MAX_COORDINATE_M
from .illuminance import Luminaire, Occluder, illuminance
from .photometry import luminous_flux, operating_lamp_flux_lm
from .scene import Scene, SceneSurface, gather, lit_from_behind, load_scene
from .surfaces import MeshSurface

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
    "SOLID_VIEW",
    "SOLID_THREE_VIEWS",
    "silhouette_area",
    "solid_view",
    "scene_render",
    "result_render",
    "plot",
    "new_figure",
    "save",
    "show",
    "check_output_path",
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
        Distance from the luminaire down to the plane, metres (negative: the
        plane lies that far above the luminaire).
    """

    x_m: np.ndarray
    y_m: np.ndarray
    lux: np.ndarray
    height_m: float


# ---------------------------------------------------------------------------
# units and labels
# ---------------------------------------------------------------------------

def intensity_unit_factor(dist: Distribution, unit: str = "cd") -> float:
    """The factor that turns candela into ``unit`` (``"cd"`` or ``"cd/klm"``).

    For relative photometry cd/klm is cd x 1000 / lamp flux (both under the
    same operating factors, so a ballast factor does not change it); for absolute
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
        # the lamps under the same operating factors as the candela (ballast factor)
        flux = operating_lamp_flux_lm(dist)
        if flux is None or not flux > 0:
            flux = luminous_flux(dist)
        if not (np.isfinite(flux) and flux > 0):
            raise InputError("cannot express intensity in cd/klm: the distribution emits no "
                             "flux")
        return 1000.0 / float(flux)
    raise InputError(f"unit must be one of {', '.join(INTENSITY_UNITS)}; found {unit!r}")


def _title(dist: Distribution, what: str) -> str:
    meta = getattr(dist, "meta", None)
    name = ""
    if meta is not None:
        name = meta.luminaire or ""
        if not name and meta.source and meta.source != "<string>":
            name = Path(meta.source).name
    if len(name) > 60:
        name = name[:57] + "..."
    return f"{name}\n{what}" if name else what


def _suptitle(fig, text: str, *, fontsize: float) -> None:
    """``text`` (the caller's or a file's words) as the figure title, drawn as it is:
    not parsed as mathtext (``$5 and $10`` stays so, ``$\\x$`` does not raise)."""
    fig.suptitle(text, fontsize=fontsize, parse_math=False, usetex=False)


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
    bad = [p for p in planes if not 0.0 <= p <= 360.0]
    if bad:
        raise InputError(f"planes must be C angles from 0 to 360 degrees, found {bad[0]:g}")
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


def _figure(size_px, dpi, into=None):
    """A new constrained-layout figure, or ``into`` (a Figure or SubFigure to draw in)."""
    if into is not None:
        return into
    from matplotlib.figure import Figure

    w, h, dpi = _check_size(size_px, dpi)
    fig = Figure(figsize=(w / dpi, h / dpi), dpi=dpi, layout="constrained")
    return fig


def new_figure(size_px, dpi: float, into=None):
    """A new constrained-layout matplotlib Figure of ``size_px`` pixels at ``dpi`` (sizes
    checked: 100..10000 px, 20..1200 dpi), or ``into`` itself: for the picture modules of
    the domain packages."""
    return _figure(size_px, dpi, into)


def _nice_ticks(vmax: float, nbins: int = 5) -> np.ndarray:
    from matplotlib.ticker import MaxNLocator

    if not (np.isfinite(vmax) and vmax > 0):
        vmax = 1.0
    ticks = np.asarray(MaxNLocator(nbins=nbins, steps=[1, 2, 2.5, 5, 10]).tick_values(0.0, vmax),
                       dtype=float)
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

def _plane_curve(dist: Distribution, c: float, factor: float, step_deg: float):
    """Intensity along one plane pair as (signed gamma, value): + for C=c, - for C=c+180."""
    g = np.arange(0.0, 180.0 + step_deg / 2, step_deg)
    g[-1] = 180.0
    right = np.nan_to_num(dist.intensity(np.full_like(g, c), g)) * factor
    left = np.nan_to_num(dist.intensity(np.full_like(g, (c + 180.0) % 360.0), g)) * factor
    signed = np.concatenate([-g[::-1], g[1:]])
    values = np.concatenate([left[::-1], right[1:]])
    return signed, values


def _ring_label_angle(curves, rmax: float) -> float:
    """Polar angle (plot degrees, 0 = nadir, counterclockwise) for the ring labels.

    The candidate nearest the top whose neighbourhood the curves leave emptiest.
    """
    candidates = (172.0, 188.0, 157.0, 203.0, 142.0, 218.0)
    best, best_load = candidates[0], np.inf
    for cand in candidates:
        signed = cand if cand <= 180.0 else cand - 360.0
        load = 0.0
        for s, vals in curves:
            near = np.abs(((s - signed) + 180.0) % 360.0 - 180.0) <= 10.0
            if near.any():
                load = max(load, float(vals[near].max()))
        if load < best_load - 0.1 * rmax:
            best, best_load = cand, load
    return best


def polar_curve(dist: Distribution, *, planes_deg=(0.0, 90.0), unit: str = "cd",
                size_px=(1050, 1200), dpi: float = _DEFAULT_DPI, title: str | None = None,
                step_deg: float = 0.5, into=None):
    """Polar intensity curves of plane pairs, as on a datasheet.

    Nadir (gamma 0) is at the bottom; for each pair ``c`` the C = c half plane
    is on the right and C = c + 180 on the left, and each half is labelled with
    its C plane beyond the diagram's lower corners (right: C = c, left: C = c +
    180, one line per pair in its colour). The rings are labelled in ``unit``,
    written beyond the upper corner on the ring labels' side. Those corners lie
    outside the ring of angle labels, so no label covers another at any size;
    text shrinks in pictures under 5 inches a side (to 0.6 of its size at
    3 inches) and the rings thin out so their labels keep apart.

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
    into : matplotlib.figure.Figure or SubFigure, optional
        Draw into this (e.g. a panel of a datasheet page, see
        :mod:`luxkit.report`) instead of a new figure; ``size_px`` and ``dpi``
        are then ignored and the result is ``into``.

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
    fig = _figure(size_px, dpi, into)
    scale = _text_scale(fig, into)
    ax = fig.add_subplot(projection="polar")
    ax.set_theta_zero_location("S")
    ax.set_theta_direction(1)  # counterclockwise from the bottom: right half first
    handles, curves = _polar_curves(ax, dist, pairs, factor, step_deg)
    vmax = max(float(np.max(values)) for _, values in curves)
    rings, label_deg, ring_labels = _polar_rings(fig, ax, curves, vmax, scale)
    half_labels = _half_plane_labels(ax, pairs, 8.5 * scale)
    unit_label = ax.annotate(unit, xy=(1.0 if label_deg <= 180.0 else 0.0, 1.0),
                             xycoords="axes fraction",
                             ha="left" if label_deg <= 180.0 else "right", va="bottom",
                             fontsize=8.5 * scale, fontweight="bold", color="#333333",
                             annotation_clip=False)
    _suptitle(fig, title if title is not None else
              _title(dist, f"Luminous intensity ({unit})"), fontsize=10 * scale)
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 3),
               fontsize=9 * scale, frameon=False,
               title=f"planes (\u03b3 = 0 at nadir, rings in {unit})",
               title_fontsize=8.5 * scale)
    fig.luxkit_info = {"kind": "polar", "unit": unit, "rmax": float(rings[-1]), "axes": ax,
                       "max_value": vmax, "ring_labels": ring_labels,
                       "unit_label": unit_label, "half_labels": half_labels}
    return fig


def _text_scale(fig, into) -> float:
    """Font scale of a new picture: 1 from 5 inches a side down, 0.6 at 3 inches and less.

    A picture drawn ``into`` a panel keeps the panel's own sizes (1).
    """
    if into is not None:
        return 1.0
    return float(np.clip(min(fig.get_size_inches()) / 5.0, 0.6, 1.0))


def _polar_curves(ax, dist, pairs, factor, step_deg):
    """Draw each plane pair; (line handles, [(signed gamma, values)] per pair)."""
    handles, curves = [], []
    for k, c in enumerate(pairs):
        signed, values = _plane_curve(dist, c, factor, step_deg)
        colour, style = _PLANE_STYLES[k]
        (line,) = ax.plot(np.radians(signed), values, color=colour, linestyle=style,
                          linewidth=2.0, label=_pair_label(c), zorder=3 + k, clip_on=False)
        handles.append(line)
        curves.append((signed, values))
    return handles, curves


def _polar_rings(fig, ax, curves, vmax, scale):
    """Rings, angle grid and ring labels; (ring radii, label angle in plot degrees, labels).

    As many rings (up to 5 intervals) as keep their labels 2.2 label heights apart
    on the radius the picture leaves; the angle labels stand off the frame by more
    than half a ring label, so the outermost ring label never touches them.
    """
    fontsize = 7.5 * scale
    radius_pt = 0.3 * min(fig.bbox.width, fig.bbox.height) / fig.dpi * 72.0
    nbins = int(np.clip(radius_pt / (2.2 * 1.4 * fontsize), 2, 5))
    ticks = _nice_ticks(vmax, nbins=nbins)
    if vmax > 0.97 * ticks[-1]:  # keep the curve off the frame: one more ring
        ticks = np.append(ticks, ticks[-1] + (ticks[1] - ticks[0]))
    rmax = float(ticks[-1])
    ax.set_ylim(0.0, rmax)
    rings = ticks[1:]
    ax.set_yticks(rings)
    ax.set_yticklabels([])
    label_deg = _ring_label_angle(curves, rmax)
    # ring labels as texts above the curves, on a white ground so a curve never hides one
    labels = [ax.text(np.radians(label_deg), r, _tick_label(r), fontsize=fontsize,
                      color="#333333", ha="center", va="center", zorder=20,
                      bbox=dict(facecolor="white", edgecolor="none", alpha=0.85, pad=0.8))
              for r in rings]
    angles = np.arange(0, 360, 30)
    ax.set_thetagrids(angles, [f"{a if a <= 180 else 360 - a}\u00b0" for a in angles],
                      fontsize=8.5 * scale)
    ax.tick_params(axis="x", pad=0.75 * fontsize + 1.5)
    ax.grid(True, color="#bbbbbb", linewidth=0.6)
    ax.spines["polar"].set_color("#888888")
    return rings, label_deg, labels


def _half_plane_labels(ax, pairs, fontsize) -> list:
    """Name each half plane beyond the lower corners: C = c right, C = c + 180 left.

    One line per pair, in the pair's colour. No angle label reaches past a corner
    of the square around the circle, so these never cover one.
    """
    labels = []
    for k, c in enumerate(pairs):
        for x, ha, plane in ((1.0, "left", c), (0.0, "right", (c + 180.0) % 360.0)):
            labels.append(ax.annotate(
                f"C{_fmt_angle(plane)}", xy=(x, 0.0), xycoords="axes fraction",
                xytext=(0.0, -1.25 * fontsize * k), textcoords="offset points", ha=ha,
                va="top", fontsize=fontsize, fontweight="bold", color=_PLANE_STYLES[k][0],
                annotation_clip=False))
    return labels


def cartesian_curve(dist: Distribution, *, planes_deg=(0.0, 90.0), unit: str = "cd", size_px=(1350, 900),
                    dpi: float = _DEFAULT_DPI, title: str | None = None,
                    step_deg: float = 0.5, into=None):
    """Cartesian intensity curves I(gamma) of plane pairs.

    The horizontal axis is gamma from nadir: positive on the C = c half
    plane, negative on the C = c + 180 half plane (as the right and left halves
    of :func:`polar_curve`). The range shrinks to where the planes emit.

    Parameters (``into`` too) and returns are as for :func:`polar_curve`.

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit import Distribution
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]])
    >>> fig = cartesian_curve(d, planes_deg=[0])
    >>> [float(x) for x in fig.axes[0].get_xlim()]
    [-90.0, 90.0]
    """
    pairs = _plane_pairs(planes_deg)
    factor = intensity_unit_factor(dist, unit)
    fig = _figure(size_px, dpi, into)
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
    # outside the axes, so it never covers a curve
    fig.legend(*ax.get_legend_handles_labels(), fontsize=9, title="planes",
               title_fontsize=8.5, loc="outside right upper")
    _suptitle(fig, title if title is not None else
              _title(dist, f"Luminous intensity ({unit})"), fontsize=10)
    fig.luxkit_info = {"kind": "cartesian", "unit": unit, "axes": ax, "max_value": vmax}
    return fig


# ---------------------------------------------------------------------------
# isolux
# ---------------------------------------------------------------------------

#: Smallest isolux mounting height (m): below it the point-source model means nothing
#: and the picture's scale (extent, ticks) underflows.
MIN_HEIGHT_M = 1e-6


def _check_height(height_m) -> float:
    try:
        h = float(height_m)
    except (TypeError, ValueError):
        raise InputError(f"height_m must be a number of metres, found {height_m!r}") from None
    if not (np.isfinite(h) and MIN_HEIGHT_M <= abs(h) <= MAX_COORDINATE_M):
        raise InputError(f"mounting height must be a finite length of {MIN_HEIGHT_M:g} to "
                         f"{MAX_COORDINATE_M:g} m (> 0: the plane below the luminaire, < 0: "
                         f"above it), found {h:g} m")
    return h


def _plane_lux(dist: Distribution, x, y, h) -> np.ndarray:
    """E (lx) on the horizontal plane at ``-h`` (below for h > 0), facing the luminaire.

    :func:`luxkit.illuminance` of the untilted luminaire at the origin (its TILT
    factor at tilt 0 included), on the points (x, y, -h).
    """
    xs, ys = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    points = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, -h)])
    lum = Luminaire(dist, position=(0.0, 0.0, 0.0))
    return illuminance(points, (0.0, 0.0, float(np.sign(h))), [lum]).reshape(xs.shape)


def _plane_words(h: float) -> str:
    return f"{abs(h):g} m {'below' if h > 0 else 'above'}"


def _auto_extent(dist: Distribution, h: float, floor_fraction: float) -> float:
    """Half width (m) of the square that holds the light above ``floor_fraction`` of E_max."""
    reach = abs(h) * np.tan(np.radians(84.0))
    s = np.linspace(-reach, reach, 241)
    xx, yy = np.meshgrid(s, s)
    e = _plane_lux(dist, xx, yy, h)
    emax = float(e.max())
    if not emax > 0:
        return abs(h)
    lit = e >= floor_fraction * emax
    r = max(float(np.abs(xx[lit]).max()), float(np.abs(yy[lit]).max()))
    r = max(r * 1.1, 0.5 * abs(h))
    step = float(_nice_ticks(r, nbins=8)[1])
    return float(np.ceil(r / step) * step)


def isolux_grid(dist: Distribution, *, height_m: float, extent_m: float | None = None,
                n: int = 201) -> IsoluxGrid:
    """Direct illuminance on the horizontal plane ``height_m`` below an untilted luminaire.

    ``E = I(C, gamma) cos^3(gamma) / h^2`` on an ``n x n`` grid of the square
    ``[-extent_m, extent_m]^2`` (x along C0, y along C90).

    Parameters
    ----------
    dist : luxkit.Distribution
    height_m : float
        Mounting height above the plane, metres (> 0). Negative: the plane is
        ``|height_m|`` above the luminaire and faces down (an uplight's
        ceiling).
    extent_m : float, optional
        Half width of the square. By default large enough to hold everything
        brighter than 2 % of the maximum.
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
        extent = _auto_extent(dist, h, 0.02)
    else:
        try:
            extent = float(extent_m)
        except (TypeError, ValueError):
            raise InputError(f"extent_m must be a number of metres, found {extent_m!r}") \
                from None
        if not (np.isfinite(extent) and MIN_HEIGHT_M <= extent <= MAX_COORDINATE_M):
            raise InputError(f"extent must be a finite length of {MIN_HEIGHT_M:g} to "
                             f"{MAX_COORDINATE_M:g} m, found {extent:g} m")
    n = int(n)
    if n < 3:
        raise InputError(f"n must be at least 3, found {n}")
    s = np.linspace(-extent, extent, n)
    xx, yy = np.meshgrid(s, s)
    return IsoluxGrid(s, s.copy(), _plane_lux(dist, xx, yy, h), h)


def _round_sig(v: float, digits: int) -> float:
    if not (np.isfinite(v) and v != 0):
        return float(v)
    return float(round(v, digits - 1 - int(np.floor(np.log10(abs(v))))))


def _isolux_levels(emax: float) -> np.ndarray:
    """1-2-5 levels from about 2 % of E_max up to below E_max (at most 9 of them)."""
    if not emax > 0:
        return np.array([1.0])
    lo = emax * 0.02
    k0 = int(np.floor(np.log10(lo)))
    candidates = [m * 10.0 ** k for k in range(k0, k0 + 4) for m in (1.0, 2.0, 5.0)]
    levels = np.array([v for v in candidates if lo * 0.999 <= v < emax])
    while len(levels) > 9:
        levels = levels[1::2] if len(levels) % 2 == 0 else levels[::2]
    return levels


def _outline(dist: Distribution):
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


def isolux_diagram(dist: Distribution, *, height_m: float | None = None,
                   extent_m: float | None = None,
                   levels_lx=None, size_px=(1200, 1050), dpi: float = _DEFAULT_DPI,
                   title: str | None = None, n: int = 241, into=None):
    """Isolux diagram: labelled lux contours on the plane ``height_m`` below the luminaire.

    Filled bands between the levels, contour lines labelled in lx, a colour bar
    in lx, and the luminaire's outline (true size, from its dimensions or
    luminous opening) with a marker at the photometric centre.

    Parameters
    ----------
    dist : luxkit.Distribution
    height_m : float, optional
        Mounting height above the plane, metres; negative for a plane above
        the luminaire (uplights). A plane that receives no light is an
        InputError. None (default): the diagram for every height at once, in
        multiples of the mounting height h: axes x/h and y/h, contours of
        E x h^2 in lx·m² (divide by h² for the illuminance in lx).
    extent_m : float, optional
        Half width of the plotted square (default: automatic); in multiples of
        h without ``height_m``.
    levels_lx : sequence of float, optional
        Contour levels in lx, or in lx·m² without ``height_m`` (default: a
        1-2-5 series from about 2 % of E_max).
    size_px, dpi, title :
        As for :func:`polar_curve`.
    n : int
        Grid points per side.
    into : matplotlib.figure.Figure or SubFigure, optional
        As for :func:`polar_curve`.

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
    >>> isolux_diagram(d).axes[0].get_xlabel()
    'x / h along C0'
    """
    relative = height_m is None  # E h^2 over (x/h, y/h): E at h = 1 m, in lx·m²
    grid = isolux_grid(dist, height_m=1.0 if height_m is None else height_m, extent_m=extent_m,
                       n=n)
    e_unit = "lx·m²" if relative else "lx"
    emax = float(grid.lux.max())
    h = grid.height_m
    peak = float(dist.max_intensity_cd)
    if not emax > 1e-9 * max(peak, 1e-300) / h**2:
        other = "a negative height (the plane above)" if h > 0 else "a positive height " \
            "(the plane below)"
        raise InputError(f"the luminaire sends no light to the plane {_plane_words(h)} it "
                         f"(E max {emax:.3g} lx); give {other}")
    levels = _isolux_levels(emax) if levels_lx is None else _check_levels(levels_lx)
    fig = _figure(size_px, dpi, into)
    ax = fig.add_subplot()
    cmap, norm = _isolux_bands(fig, ax, grid, levels, e_unit, relative)
    # the luminaire (its true size has no meaning in multiples of h)
    _draw_outline(ax, None if relative else _outline(dist))
    ax.set_aspect("equal")
    ax.set_xlabel("x / h along C0" if relative else "x along C0 (m)", fontsize=9)
    ax.set_ylabel("y / h along C90" if relative else "y along C90 (m)", fontsize=9)
    ax.tick_params(labelsize=8.5)
    ax.grid(True, color="#ffffff", linewidth=0.4, alpha=0.6)
    ax.legend(loc="upper left", fontsize=8, framealpha=0.85,
              title=f"E max = {_tick_label(_round_sig(emax, 3))} {e_unit}", title_fontsize=8)
    what = ("Isolux diagram in multiples of the mounting height h (E x h²)" if relative else
            f"Isolux diagram: horizontal plane {_plane_words(h)} the luminaire")
    _suptitle(fig, title if title is not None else _title(dist, what), fontsize=10)
    fig.luxkit_info = {"kind": "isolux", "axes": ax, "grid": grid, "levels_lx": levels,
                       "relative": relative,
                       "cmap": cmap, "norm": norm}
    return fig


def _check_levels(levels_lx) -> np.ndarray:
    """Contour levels given by the user: sorted, unique, finite and > 0, or InputError."""
    try:
        levels = np.unique(np.asarray(levels_lx, dtype=float).ravel())
    except (TypeError, ValueError):
        raise InputError(f"levels must be numbers in lx, found {levels_lx!r}") from None
    if levels.size == 0 or not np.all(np.isfinite(levels)) or levels[0] <= 0:
        raise InputError(f"levels must be finite illuminances > 0 lx, found "
                         f"{[float(x) for x in np.atleast_1d(levels)]}")
    return levels


def _isolux_bands(fig, ax, grid: IsoluxGrid, levels, e_unit: str, relative: bool):
    """Filled bands between the levels, labelled contour lines and the colour bar;
    (colour map, norm) of the bands."""
    from matplotlib import colormaps
    from matplotlib.colors import BoundaryNorm

    emax = float(grid.lux.max())
    top = max(emax, float(levels[-1])) * 1.0001
    bounds = np.concatenate([[0.0], levels, [top]])
    cmap = colormaps["YlOrRd"].resampled(len(bounds) - 1)
    norm = BoundaryNorm(bounds, cmap.N)
    filled = ax.contourf(grid.x_m, grid.y_m, grid.lux, levels=bounds, cmap=cmap, norm=norm)
    lines = ax.contour(grid.x_m, grid.y_m, grid.lux, levels=levels, colors="#222222",
                       linewidths=0.8)
    ax.clabel(lines, fmt=lambda v: f"{_tick_label(v)} {e_unit}", fontsize=7.5, inline=True,
              inline_spacing=3)
    cbar = fig.colorbar(filled, ax=ax, ticks=bounds[1:], shrink=0.92, pad=0.02)
    cbar.ax.set_yticklabels([_tick_label(v) for v in bounds[1:-1]]
                            + [f"{_tick_label(_round_sig(emax, 3))} (max)"], fontsize=8)
    cbar.set_label("E x h² (lx·m²; divide by h² for lx)" if relative else "Illuminance (lx)",
                   fontsize=9)
    return cmap, norm


def _draw_outline(ax, outline) -> None:
    """The luminaire's outline (from :func:`_outline`, or None) and its photometric centre."""
    from matplotlib.patches import Ellipse, Rectangle

    if outline is not None:
        kind, length, width = outline
        style: dict[str, Any] = dict(fill=False, edgecolor="#1f4e9c", linewidth=1.4, zorder=5)
        if kind == "rect":
            ax.add_patch(Rectangle((-length / 2, -width / 2), length, width, **style))
        else:
            ax.add_patch(Ellipse((0.0, 0.0), length, width, **style))
    ax.plot([0.0], [0.0], marker="+", markersize=12, markeredgewidth=1.6, color="#1f4e9c",
            linestyle="none", label="luminaire (photometric centre)", zorder=6)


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


def _prefer_egl() -> None:
    """Without an X display, let VTK open EGL directly (not X first, with a warning).

    Only when ``libEGL`` is present and the user has not chosen a window class.
    """
    if _has_display() or not sys.platform.startswith("linux"):
        return
    if "VTK_DEFAULT_OPENGL_WINDOW" in os.environ:
        return
    import ctypes.util

    if ctypes.util.find_library("EGL"):
        os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = "vtkEGLRenderWindow"


def _plotter(size_px, off_screen, *, shape=(1, 1)):
    w, h, _ = _check_size(size_px, 100)
    if off_screen is None:
        off_screen = True
    if not off_screen and not _has_display():
        raise InputError("an interactive window needs a display (DISPLAY is not set); write "
                         "a picture with -o instead")
    _prefer_egl()
    pv = _pyvista()
    plotter = pv.Plotter(off_screen=bool(off_screen), window_size=(w, h), shape=shape,
                         border=False)
    plotter.set_background("white", all_renderers=True)
    return plotter


def _attach(plotter, info: dict) -> None:
    """Set ``plotter.luxkit_info`` (pyvista >= 0.45 refuses plain new attributes)."""
    pv = _pyvista()
    setter = getattr(pv, "set_new_attribute", None)
    if setter is not None:
        setter(plotter, "luxkit_info", info)
    else:  # pragma: no cover - older pyvista
        plotter.luxkit_info = info


def _view_basis(view, up):
    """(back, up, right) unit vectors of a camera looking along ``-view`` with ``up`` up."""
    back = np.asarray(view, dtype=float)
    back = back / np.linalg.norm(back)
    up = np.asarray(up, dtype=float)
    up = up - np.dot(up, back) * back
    up = up / np.linalg.norm(up)
    return back, up, np.cross(up, back)


def _fit_camera(plotter, points, *, view, up, window=(0.0, 0.0, 1.0, 1.0),
                margin: float = 1.08, parallel_half: float = 0.0) -> float:
    """Look along ``-view`` at ``points`` so they fill ``window`` of the active view.

    ``window`` is (left, bottom, right, top) in fractions of the view (the
    picture, or the active subplot's part of it); the rest is left to titles and
    colour bars. The fit is computed in the camera's own axes (tighter than
    VTK's bounding sphere) with a margin for perspective; a camera in parallel
    projection gets the scale that fits, or ``parallel_half`` (half the view's
    height in world units) when that is larger (several views at one scale).
    Returns that half height (0 in perspective).
    """
    cam = plotter.camera
    back, up, right = _view_basis(view, up)
    pts = np.asarray(points, dtype=float)
    u, v, w = pts @ right, pts @ up, pts @ back
    win_w, win_h = window[2] - window[0], window[3] - window[1]
    x0, y0, x1, y1 = plotter.renderer.GetViewport()
    width, height = plotter.window_size
    aspect = (x1 - x0) * width / ((y1 - y0) * height)
    if cam.parallel_projection:
        half = _fit_parallel(cam, u, v, w, (back, up, right), window, aspect,
                             max(margin * _parallel_half(u, v, window, aspect), parallel_half))
        plotter.reset_camera_clipping_range()
        return half
    t = np.tan(np.radians(cam.view_angle / 2.0))
    # start from the orthographic fit, then correct for perspective a few times
    cu, cv, cw = 0.5 * (u.max() + u.min()), 0.5 * (v.max() + v.min()), 0.5 * (w.max() + w.min())
    half = max(0.5 * (v.max() - v.min()) / win_h, 0.5 * (u.max() - u.min()) / win_w / aspect,
               1e-12) * margin
    distance = half / t + (w.max() - cw)
    for _ in range(8):
        depth = np.maximum(distance - (w - cw), 1e-9 * distance)
        # normalised picture coordinates: vertical -1..1, horizontal -aspect..aspect
        pu = (u - cu) / (depth * t)
        pv = (v - cv) / (depth * t)
        need_v = (pv.max() - pv.min()) / (2.0 * win_h)
        need_u = (pu.max() - pu.min()) / (2.0 * win_w * aspect)
        scale = max(need_v, need_u, 1e-12) * margin
        # shift so the points' picture box sits in the window
        target_u = (0.5 * (window[0] + window[2]) - 0.5) * 2.0 * aspect
        target_v = (0.5 * (window[1] + window[3]) - 0.5) * 2.0
        cu += (0.5 * (pu.max() + pu.min()) - target_u * scale) * distance * t
        cv += (0.5 * (pv.max() + pv.min()) - target_v * scale) * distance * t
        distance *= scale
    focal = cu * right + cv * up + cw * back
    cam.focal_point = tuple(focal)
    cam.position = tuple(focal + distance * back)
    cam.up = tuple(up)
    plotter.reset_camera_clipping_range()
    return 0.0


def _parallel_half(u, v, window, aspect: float) -> float:
    """Half the view's height (world units) that holds points (u, v) in ``window``."""
    win_w, win_h = window[2] - window[0], window[3] - window[1]
    return max(0.5 * (v.max() - v.min()) / win_h, 0.5 * (u.max() - u.min()) / win_w / aspect,
               1e-12)


def _fit_parallel(cam, u, v, w, axes, window, aspect, half) -> float:
    """:func:`_fit_camera` for a camera in parallel projection (u, v, w: camera axes)."""
    back, up, right = axes
    cu = 0.5 * (u.max() + u.min()) - (0.5 * (window[0] + window[2]) - 0.5) * 2 * aspect * half
    cv = 0.5 * (v.max() + v.min()) - (0.5 * (window[1] + window[3]) - 0.5) * 2 * half
    focal = cu * right + cv * up + 0.5 * (w.max() + w.min()) * back
    cam.focal_point = tuple(focal)
    cam.position = tuple(focal + (4.0 * half + (w.max() - w.min())) * back)
    cam.up = tuple(up)
    cam.parallel_scale = half
    return half


def _scalar_bar_args(title: str, **extra) -> dict:
    args = dict(title=title, color="black", vertical=False, position_x=0.2, position_y=0.03,
                width=0.6, height=0.07, title_font_size=16, label_font_size=14,
                n_labels=6, fmt="%.5g", shadow=False, font_family="arial")
    args.update(extra)
    return args


#: The photometric solid's default camera direction (luminaire frame): from the -y
#: side, a little from +x, above, so C0 points right and nadir down.
SOLID_VIEW = (0.5, -2.5, 1.2)

#: The three views of ``photometric_solid(views=3)``: (title, direction towards the
#: camera, up), each drawn in parallel projection, as an engineering drawing.
SOLID_THREE_VIEWS = (
    ("C0-C180 plane (front: C0 right)", (0.0, -1.0, 0.0), (0.0, 0.0, 1.0)),
    ("C90-C270 plane (side: C90 right)", (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    ("plan from above (C0 right, C90 up)", (0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),
)

#: Candidate camera azimuths of the automatic view, degrees either side of the default.
_VIEW_STEP_DEG = 5.0

#: The default view is kept when its outline is within this fraction of the
#: widest (a symmetric solid keeps the usual view).
_VIEW_TOLERANCE = 0.97


def silhouette_area(points, view, *, n_bins: int = 120) -> float:
    """Area of a photometric solid's outline seen along ``view`` (units of ``points`` squared).

    The solid r = I(direction) is star-shaped about the origin, so is its
    projection on the picture plane: its area is 1/2 sum rho(phi)^2 dphi, with
    rho(phi) the farthest projected point in each of ``n_bins`` sectors around
    the projected origin (a sector left empty between two others takes the
    nearer of its neighbours' radii).

    Parameters
    ----------
    points : (n, 3) float
        Points of the solid's surface (dense enough for every sector to hold some).
    view : (3,) float
        Direction towards the camera (not normalised).
    n_bins : int
        Sectors around the origin.

    Returns
    -------
    float

    Examples
    --------
    The solid of a cosine distribution I = 2 cos(gamma) is a sphere of radius 1
    touching the origin: a disc of area pi from any side (within the sectors'
    resolution, a few per cent).

    >>> import numpy as np
    >>> g, c = np.meshgrid(np.radians(np.arange(0, 91, 1.0)), np.radians(np.arange(0, 361, 2.0)))
    >>> r = 2 * np.cos(g)
    >>> pts = np.column_stack([(r * np.sin(g) * np.cos(c)).ravel(),
    ...                        (r * np.sin(g) * np.sin(c)).ravel(), (-r * np.cos(g)).ravel()])
    >>> [round(silhouette_area(pts, v) / np.pi, 1) for v in ((0, -1, 0), (0, 0, 1))]
    [1.0, 1.0]
    """
    _, up, right = _view_basis(view, (0.0, 0.0, 1.0) if abs(view[2]) < 0.99 * np.linalg.norm(
        view) else (0.0, 1.0, 0.0))
    pts = np.asarray(points, dtype=float)
    u, v = pts @ right, pts @ up
    sector = ((np.arctan2(v, u) + np.pi) / (2 * np.pi) * n_bins).astype(int) % n_bins
    rho = np.zeros(n_bins)
    np.maximum.at(rho, sector, np.hypot(u, v))
    rho = np.maximum(rho, np.minimum(np.roll(rho, 1), np.roll(rho, -1)))
    return float(0.5 * np.sum(rho ** 2) * 2 * np.pi / n_bins)


def solid_view(points) -> np.ndarray:
    """The camera direction that shows a photometric solid widest (unit (3,) vector).

    At the elevation of :data:`SOLID_VIEW` (nadir stays down), the azimuth whose
    :func:`silhouette_area` is largest, in 5 degree steps from
    :data:`SOLID_VIEW`'s, so a street light's lobes are seen side-on. When
    :data:`SOLID_VIEW` itself shows within 3 % of the largest outline it is
    kept: a round downlight has the usual view (from the -y side, C0 right).

    >>> import numpy as np
    >>> lobes = np.array([[0, 5, -2], [0, -5, -2], [0.3, 0, -1], [-0.3, 0, -1], [0, 0, 0]])
    >>> v = solid_view(lobes)   # the lobes lie along y: look along x
    >>> bool(abs(v[0]) > 0.85 and abs(v[1]) < 0.3)
    True
    """
    x, y, z = SOLID_VIEW
    elevation = np.arctan2(z, np.hypot(x, y))
    azimuth0 = np.degrees(np.arctan2(y, x))
    offsets = sorted(np.arange(-180.0 + _VIEW_STEP_DEG, 180.0 + 1e-9, _VIEW_STEP_DEG),
                     key=lambda a: (abs(a), -a))
    views = [np.array([np.cos(elevation) * np.cos(np.radians(azimuth0 + o)),
                       np.cos(elevation) * np.sin(np.radians(azimuth0 + o)),
                       np.sin(elevation)]) for o in offsets]
    areas = [silhouette_area(points, v) for v in views]
    best = int(np.argmax(areas))
    return views[0] if areas[0] >= _VIEW_TOLERANCE * areas[best] else views[best]


def _view_vector(view) -> np.ndarray:
    """``view`` as a (3,) direction towards the camera, or InputError."""
    try:
        v = np.asarray(view, dtype=float).reshape(3)
    except (TypeError, ValueError):
        raise InputError(f"view must be a direction (x, y, z) towards the camera, found "
                         f"{view!r}") from None
    if not (np.all(np.isfinite(v)) and np.hypot(v[0], v[1]) > 1e-9 * np.linalg.norm(v)):
        raise InputError(f"view must be a finite direction (x, y, z) towards the camera, not "
                         f"straight up or down (nadir is drawn down), found {view!r}")
    return v


def _solid_surface(dist: Distribution, unit: str, step_deg: float):
    """The solid as a pyvista StructuredGrid with the intensity in ``unit``; (grid, max, name)."""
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
    surface = pv.StructuredGrid(values * np.sin(gr) * np.cos(cr),
                                values * np.sin(gr) * np.sin(cr), -values * np.cos(gr))
    label = f"Luminous intensity ({unit})"
    surface.point_data[label] = values.ravel(order="F")
    return surface, vmax, label


def _solid_arrows(points, vmax: float, *, back=None) -> list[tuple]:
    """(direction, length, name, colour) of the arrows for C0 (+x), C90 (+y) and nadir (-z).

    Each is a little longer than the solid that way; an arrow along the line of
    sight (``back``) is left out, it would be a dot.
    """
    reach = {"x": max(points[:, 0].max(), 0.0), "y": max(points[:, 1].max(), 0.0),
             "z": max(-points[:, 2].min(), 0.0)}
    arrows = [((1, 0, 0), "C0", "#c8102e", "x"), ((0, 1, 0), "C90", "#1f4e9c", "y"),
              ((0, 0, -1), "nadir", "#222222", "z")]
    out = []
    for direction, text, colour, key in arrows:
        d = np.asarray(direction, dtype=float)
        if back is None or abs(float(np.dot(d, back))) <= 0.9:
            out.append((d, max(reach[key] * 1.2, 0.35 * vmax), text, colour))
    return out


def _draw_arrows(plotter, arrows) -> None:
    pv = _pyvista()
    for d, length, text, colour in arrows:
        plotter.add_mesh(pv.Arrow(start=(0.0, 0.0, 0.0), direction=d, scale=length,
                                  tip_length=0.1, tip_radius=0.03, shaft_radius=0.01),
                         color=colour, lighting=False)
        plotter.add_point_labels(np.array([d * length * 1.08]), [text], font_size=18,
                                 text_color=colour, shape=None, show_points=False,
                                 always_visible=True, bold=True)


def photometric_solid(dist: Distribution, *, unit: str = "cd", size_px=None,
                      off_screen: bool | None = True, step_deg: float = 2.5,
                      title: str | None = None, cmap: str = "plasma", view=None,
                      views: int = 1):
    """The photometric solid: the surface r = I(direction), coloured by intensity.

    The surface is drawn in the luminaire frame (x along C0, y along C90,
    nadir along -z), with labelled arrows for C0, C90 and nadir and a colour
    bar in ``unit``. By default the camera is chosen from the distribution
    (:func:`solid_view`): from a little above, on the side that shows the solid
    widest, so a street light's lobes are seen side-on; a round downlight is
    seen from the -y side with C0 on the right. ``views=3`` draws three views
    in parallel projection instead (:data:`SOLID_THREE_VIEWS`: the C0-C180
    plane from the front, the C90-C270 plane from the side, the plan from above).

    Parameters
    ----------
    dist : luxkit.Distribution
    unit : {"cd", "cd/klm"}
        Unit of the radius and the colours.
    size_px : (int, int), optional
        Window size in pixels (default 1200 x 1000, 1800 x 750 for three views).
    off_screen : bool
        Render off screen (default). False opens a window on :meth:`show`.
    step_deg : float
        Angular sampling of the surface in C and gamma.
    title : str, optional
    cmap : str
        A matplotlib colour map name.
    view : (3,) float, optional
        Direction from the luminaire towards the camera, in the luminaire frame
        (e.g. :data:`SOLID_VIEW`; keep a negative y part for C0 on the right).
        Default: :func:`solid_view`. Not with ``views=3``.
    views : {1, 3}
        One perspective picture, or the three views side by side.

    Returns
    -------
    pyvista.Plotter
        ``plotter.luxkit_info["views"]`` lists the camera directions used.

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
    if views not in (1, 3):
        raise InputError(f"views must be 1 or 3, found {views!r}")
    if views == 3 and view is not None:
        raise InputError("view chooses the camera of one view; views=3 draws fixed views")
    surface, vmax, label = _solid_surface(dist, unit, step_deg)
    ticks = _nice_ticks(vmax, nbins=8)
    clim = (0.0, float(ticks[-1]))
    if size_px is None:
        size_px = (1200, 1000) if views == 1 else (1800, 750)
    plotter = _plotter(size_px, off_screen, shape=(1, views))
    points = np.asarray(surface.points)
    title = title if title is not None else _title(dist, "Photometric solid")
    if views == 1:
        panels = [("", solid_view(points) if view is None else _view_vector(view),
                   (0.0, 0.0, 1.0))]
    else:
        panels = [(name, np.asarray(v, dtype=float), up) for name, v, up in SOLID_THREE_VIEWS]
    half = 0.0
    for _ in range(2 if views == 3 else 1):  # three views: once more at the largest scale
        half = max(_draw_solid_panel(plotter, surface, points, k, panel, len(panels),
                                     dict(label=label, cmap=cmap, clim=clim, ticks=ticks,
                                          vmax=vmax, title=title), half)
                   for k, panel in enumerate(panels))
    _attach(plotter, {"kind": "solid", "unit": unit, "max_value": vmax, "cmap": cmap,
                      "clim": clim, "views": [b / np.linalg.norm(b) for _, b, _ in panels]})
    return plotter


def _draw_solid_panel(plotter, surface, points, k, panel, n, style, half) -> float:
    """Draw subplot ``k`` of ``n`` of the solid (once; again: only refit the camera).

    ``panel`` is (name, direction towards the camera, up); the camera of a view
    in parallel projection shows at least ``half`` world units above its centre.
    Returns the half height it shows (0 in perspective).
    """
    name, back, up = panel
    plotter.subplot(0, k)
    arrows = _solid_arrows(points, style["vmax"], back=None if n == 1 else back)
    if not plotter.renderer.actors:
        label = style["label"]
        plotter.add_mesh(surface.copy(), scalars=label, cmap=style["cmap"],
                         clim=style["clim"], smooth_shading=True, ambient=0.5, diffuse=0.55,
                         specular=0.0, show_scalar_bar=k == n // 2,
                         scalar_bar_args=_scalar_bar_args(label, n_labels=len(style["ticks"])))
        _draw_arrows(plotter, arrows)
        text = style["title"] if n == 1 else (f"{style['title']}\n{name}" if k == 0 else name)
        plotter.add_text(text, position="upper_left", font_size=12 if n == 1 else 10,
                         color="black")
        if n > 1:
            plotter.enable_parallel_projection()
    tips = np.array([d * length * 1.15 for d, length, _, _ in arrows])
    return _fit_camera(plotter, np.concatenate([points, tips]), view=back, up=up,
                       window=(0.04, 0.16, 0.96, 0.9 if n == 1 else 0.82), parallel_half=half)


# ---------------------------------------------------------------------------
# 3-D: scene in false colour
# ---------------------------------------------------------------------------

def _load_scene(scene):
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, (str, os.PathLike)):
        return load_scene(scene)
    raise InputError(f"scene must be a luxkit Scene or the path of a scene file, found "
                     f"{type(scene).__name__}")


def _scene_faces(scene, max_edge_m):
    """(name, MeshSurface) per scene mesh, subdivided for a smooth false colour."""
    meshes = list(scene.meshes.items())
    if max_edge_m is None:
        lo = np.min([m.bounds[0] for _, m in meshes], axis=0)
        hi = np.max([m.bounds[1] for _, m in meshes], axis=0)
        diag = float(np.linalg.norm(hi - lo))
        max_edge_m = float(np.clip(diag / 60.0, 0.02, 1.0))
    return [(name, MeshSurface(mesh, at="faces", max_edge_m=max_edge_m, name=name))
            for name, mesh in meshes]


#: The name of the lux values on a render's surfaces (and of its colour bar).
_LUX_LABEL = "Illuminance (lx)"


class _Lit(NamedTuple):
    """What a render draws: per piece its name, its pyvista surface with the lux as
    cell data (:data:`_LUX_LABEL`), its outline (lines), and the total and direct
    lux (per face or grid point, in the calculation surface's order)."""

    names: list
    surfaces: list
    outlines: list
    lux: list
    direct_lux: list
    words: str      # what the colours are, for the title
    culling: str    # "back" (meshes: faces seen from behind are not drawn) or "none"
    calc: dict      # name -> the calculation surface (MeshSurface or Grid)


def _mesh_poly(mesh):
    pv = _pyvista()
    faces = np.column_stack([np.full(len(mesh.faces), 3), mesh.faces]).ravel()
    return pv.PolyData(np.asarray(mesh.vertices, dtype=float), faces)


def _lit_meshes(sc, max_edge_m, shadows, interreflections, progress) -> _Lit:
    """The scene's meshes, subdivided, with the light on each face (on its own side)."""
    pieces = _scene_faces(sc, max_edge_m)
    occ = Occluder(sc.occluders) if (shadows and sc.occluders) else None
    direct = _direct_render_lux(sc, pieces, occ, progress)
    lux = _with_interreflections(sc, pieces, direct, interreflections, shadows, progress)
    _warn_back_lit(pieces, lux, sc.luminaires)
    words = ("total illuminance (direct + interreflected)" if lux is not direct else
             f"direct illuminance{' with shadows' if occ is not None else ''}")
    outlines = [_feature_edges(_mesh_poly(sc.meshes[name])) for name, _ in pieces]
    polys = [_mesh_poly(s.mesh) for _, s in pieces]
    for poly, e in zip(polys, lux):
        poly.cell_data[_LUX_LABEL] = e
    return _Lit([n for n, _ in pieces], polys, outlines, lux, direct, words, "back",
                {n: s for n, s in pieces})


def _feature_edges(poly):
    """The outline of a mesh: its boundary and the edges where it folds by 30 degrees or more."""
    return poly.extract_feature_edges(boundary_edges=True, feature_edges=True,
                                      manifold_edges=False, non_manifold_edges=True,
                                      feature_angle=30.0)


def _grid_surface(grid, lux):
    """A Grid's cells as a pyvista StructuredGrid with ``lux`` (one per point) per cell."""
    pv = _pyvista()
    nu, nv = grid.shape
    a = np.arange(nu + 1) / nu
    b = np.arange(nv + 1) / nv
    corners = (grid.area_origin + a[:, None, None] * grid.area_u
               + b[None, :, None] * grid.area_v)          # (nu + 1, nv + 1, 3)
    surface = pv.StructuredGrid(*(corners[..., k][:, :, None] for k in range(3)))
    surface.cell_data[_LUX_LABEL] = np.asarray(lux, dtype=float).reshape(
        nu, nv).ravel(order="F")
    return surface


def _lit_grids(sc, shadows, interreflections, progress) -> _Lit:
    """The scene's calculation grids (a scene without meshes), with their illuminance.

    :meth:`luxkit.scene.Scene.compute` gives the light of each grid's mode
    (planar, cylindrical, semicylindrical) at its points, one per cell.
    """
    if not sc.surfaces:
        raise InputError(f"{sc.source}: the scene has no meshes and no calculation "
                         "surfaces ([[surface]] grids) to render")
    result = sc.compute(shadows=shadows, interreflections=interreflections,
                        progress=progress)
    surfaces = [_grid_surface(s.surface, e) for s, e in zip(sc.surfaces, result.lux)]
    modes = sorted({s.mode for s in sc.surfaces})
    words = f"{' / '.join(modes)} illuminance on the calculation grids"
    return _Lit([s.name for s in sc.surfaces], surfaces,
                [g.extract_feature_edges(boundary_edges=True, feature_edges=False,
                                         manifold_edges=False, non_manifold_edges=False)
                 for g in surfaces],
                list(result.lux), list(result.direct_lux), words, "none",
                {s.name: s.surface for s in sc.surfaces})


def _warn_back_lit(pieces, lux, luminaires) -> None:
    """A LuxkitWarning per mesh drawn dark because it is lit only from behind."""
    for s in lit_from_behind([SceneSurface(name, m) for name, m in pieces], lux, luminaires):
        warnings.warn(f"mesh {s.name!r} is drawn black and, seen from the lit side, not at "
                      "all: no light reaches the side its normals face, but the luminaires "
                      "light its back (its faces are wound the other way); reverse its faces "
                      "in the mesh file (e.g. trimesh's mesh.invert())", LuxkitWarning,
                      stacklevel=3)


def _direct_render_lux(sc, pieces, occ, progress) -> list[np.ndarray]:
    """Direct lux at the render's faces, ``progress("illuminance", pairs, total)``."""
    total = sum(len(s.points) for _, s in pieces) * len(sc.luminaires)
    out, base = [], 0
    for _, s in pieces:
        cb = None
        if progress is not None:
            def cb(done, _total, _base=base):
                progress("illuminance", _base + done, total)
        out.append(illuminance(s.points, s.normals, sc.luminaires, occ, progress=cb))
        base += len(s.points) * len(sc.luminaires)
    return out


def _with_interreflections(sc, pieces, direct, interreflections, shadows, progress=None):
    """Total lux on the render's faces (``direct`` itself when interreflections are off)."""

    on = sc.reflects if interreflections is None else bool(interreflections)
    if not on:
        return direct
    if not shadows:
        raise InputError(f"{sc.source}: interreflections need the meshes to block light; "
                         "render without shadows shows the direct light only "
                         "(interreflections=False, --direct-only)")
    sol = sc.solve_interreflections(progress=progress)
    indirect = gather(sol, [SceneSurface(name, s) for name, s in pieces], progress=progress)
    return [d + i for d, i in zip(direct, indirect)]


def scene_render(scene, *, size_px=(1400, 1000), off_screen: bool | None = True,
                 cmap: str = "inferno", clim_lx=None, max_edge_m: float | None = None,
                 shadows: bool = True, title: str | None = None,
                 view=(0.45, -1.0, 0.95), interreflections: bool | None = None,
                 progress: Callable[[str, int, int], None] | None = None):
    """A scene's meshes (or, without meshes, its grids) in false colour by illuminance.

    Each mesh is subdivided (faces no longer than ``max_edge_m``) and every
    face is coloured by the illuminance at its centre on its own side (the
    side its normal faces), with shadows from the scene's shadow-casting
    meshes: the total light, direct + interreflected, when the scene's meshes
    reflect (:meth:`luxkit.scene.Scene.compute`), else the direct light. Faces
    turned away from the camera are not drawn, so a room whose surfaces face
    inwards opens like a doll's house towards the viewer. A scene without
    meshes shows its calculation grids (``[[surface]]`` grids), each cell in
    the colour of the illuminance at its point, in the grid's mode (planar,
    cylindrical, semicylindrical), from both sides. Each luminaire is a
    sphere with an arrow along its photometric axis; the colour bar is in lx.

    Parameters
    ----------
    scene : luxkit.scene.Scene or path
        A loaded scene, or a scene file (TOML) for :func:`luxkit.scene.load_scene`.
    size_px : (int, int)
        Window size in pixels.
    off_screen : bool
        Render off screen (default); False opens a window on :meth:`show`.
    cmap : str
        A matplotlib colour map name.
    clim_lx : (float, float), optional
        Colour range in lx (default 0 to a round number above the maximum).
    max_edge_m : float, optional
        Longest face edge after subdivision (default: the scene's diagonal / 60).
    shadows : bool
        Let the scene's shadow-casting meshes block light (interreflections need it).
    title : str, optional
    view : (3,) float
        Direction from the scene towards the camera (default: from the -y side,
        a little from +x, above).
    interreflections : bool or None
        As in :meth:`luxkit.scene.Scene.compute`: None (default) adds them
        when a mesh has a reflectance.
    progress : callable(stage, done, total), optional
        As in :meth:`luxkit.scene.Scene.compute` (a fine render is long):
        ``"illuminance"`` counts point-luminaire pairs over all meshes (or
        grids), then the solver's stages and ``"gather"`` with
        interreflections.

    Returns
    -------
    pyvista.Plotter
        ``plotter.luxkit_info["lux"]`` holds the face (grid: cell)
        illuminances per mesh (grid) name (total), ``["direct_lux"]`` their
        direct part, ``["drawn"]`` ``"meshes"`` or ``"grids"``.

    Examples
    --------
    >>> p = scene_render("data/scenes/office.toml")  # doctest: +SKIP
    >>> save(p, "office.png")                        # doctest: +SKIP
    """
    sc = _load_scene(scene)
    if not sc.luminaires:
        raise InputError(f"{sc.source}: the scene has no luminaires")
    clim = _check_clim(clim_lx)
    lit = (_lit_meshes(sc, max_edge_m, shadows, interreflections, progress) if sc.meshes
           else _lit_grids(sc, shadows, interreflections, progress))
    return _render_lit(sc, lit, size_px=size_px, off_screen=off_screen, cmap=cmap, clim=clim,
                       title=title, view=view)


def result_render(scene, result, *, size_px=(1400, 1000), off_screen: bool | None = True,
                  cmap: str = "inferno", clim_lx=None, title: str | None = None,
                  view=(0.45, -1.0, 0.95), max_edge_m: float | None = None):
    """A computed scene in false colour, from its result: the picture of :func:`scene_render`
    without solving the interreflections again.

    With interreflections (``result.solution``), the solver's patches are drawn in the
    colour of their total illuminance, direct + interreflected, interpolated between
    neighbouring patches' averages (not across folds of 30 degrees or more; the
    interreflected part carries the solver's few per cent of noise per patch); without
    them the meshes are subdivided (``max_edge_m``, as in :func:`scene_render`) and
    coloured by the direct light at each face, with shadows when the result was
    computed with them (computed here, direct light only); a scene without meshes
    shows its calculation grids with ``result.lux``. Luminaires, colour bar and
    camera as in :func:`scene_render`.

    Parameters
    ----------
    scene : luxkit.scene.Scene
    result : luxkit.scene.SceneResult
        ``scene.compute()``.
    size_px, off_screen, cmap, clim_lx, title, view, max_edge_m :
        As for :func:`scene_render`.

    Returns
    -------
    pyvista.Plotter
        ``luxkit_info`` as for :func:`scene_render`.
    """
    sc = _load_scene(scene)
    if not sc.luminaires:
        raise InputError(f"{sc.source}: the scene has no luminaires")
    clim = _check_clim(clim_lx)
    if result.solution is not None:
        lit = _lit_patches(sc, result.solution)
    elif sc.meshes:
        lit = _lit_meshes(sc, max_edge_m, bool(sc.occluders), False, None)
    else:
        lit = _lit_result_grids(result)
    return _render_lit(sc, lit, size_px=size_px, off_screen=off_screen, cmap=cmap, clim=clim,
                       title=title, view=view)


def _lit_patches(sc, sol) -> _Lit:
    """The solver's patches per mesh, each in the colour of its total illuminance."""
    pv = _pyvista()
    names, polys, outlines, lux, direct = [], [], [], [], []
    for j, name in enumerate(sol.surface_names):
        mine = np.flatnonzero(sol.surface_index == j)
        if not mine.size:
            continue
        tri = np.asarray(sol.triangles[mine], dtype=float).reshape(-1, 3)
        faces = np.column_stack([np.full(len(mine), 3),
                                 np.arange(3 * len(mine)).reshape(-1, 3)]).ravel()
        poly = pv.PolyData(tri, faces)
        total = sol.direct_lx[mine] + sol.indirect_lx[mine]
        poly.cell_data[_LUX_LABEL] = total
        # colours interpolated between the patches' values, not across folds (a wall
        # meets the floor at a corner) - the solver's noise is not drawn as speckles
        poly = poly.clean().compute_normals(cell_normals=False, split_vertices=True,
                                            feature_angle=30.0).cell_data_to_point_data()
        names.append(name)
        polys.append(poly)
        lux.append(total)
        direct.append(np.asarray(sol.direct_lx[mine], dtype=float))
        mesh = sc.meshes.get(name)
        outlines.append(_feature_edges(poly if mesh is None else _mesh_poly(mesh)))
    return _Lit(names, polys, outlines, lux, direct,
                "total illuminance (direct + interreflected, per solver patch)", "back", {})


def _lit_result_grids(result) -> _Lit:
    """The calculation grids of a result, each cell in the colour of its point's lux."""
    pairs = [(s, e) for s, e in zip(result.surfaces, result.lux)
             if not isinstance(s.surface, MeshSurface)]
    if not pairs:
        raise InputError("the result has no meshes and no calculation grids to render")
    surfaces = [_grid_surface(s.surface, e) for s, e in pairs]
    lux = [e for _, e in pairs]  # direct light only (a result with a solution has meshes)
    modes = sorted({s.mode for s, _ in pairs})
    return _Lit([s.name for s, _ in pairs], surfaces,
                [g.extract_feature_edges(boundary_edges=True, feature_edges=False,
                                         manifold_edges=False, non_manifold_edges=False)
                 for g in surfaces], lux, lux,
                f"{' / '.join(modes)} illuminance on the calculation grids", "none",
                {s.name: s.surface for s, _ in pairs})


def _render_lit(sc, lit: _Lit, *, size_px, off_screen, cmap: str, clim, title, view):
    """The plotter of :func:`scene_render` for what ``lit`` holds."""
    emax = max(float(np.max(e)) for e in lit.lux)
    if clim is None:
        clim = (0.0, float(_nice_ticks(emax, nbins=8)[-1]) if emax > 0 else 1.0)
    plotter = _plotter(size_px, off_screen)
    _draw_lit(plotter, lit, cmap, clim)
    points = [np.asarray(s.points, dtype=float) for s in lit.surfaces]
    points += _draw_luminaires(plotter, sc.luminaires, np.concatenate(points))
    text = title if title is not None else (
        f"{Path(sc.source).name}\n{lit.words}, max {_tick_label(_round_sig(emax, 3))} lx")
    top = _render_texts(plotter, text, len(sc.luminaires))
    _fit_camera(plotter, np.concatenate(points), view=view, up=(0.0, 0.0, 1.0),
                window=(0.03, 0.15, 0.97, max(top, 0.5)))
    _attach(plotter, {"kind": "render", "clim": clim, "cmap": cmap, "max_lx": emax,
                      "lux": dict(zip(lit.names, lit.lux)),
                      "direct_lux": dict(zip(lit.names, lit.direct_lux)),
                      "interreflections": lit.lux is not lit.direct_lux,
                      "drawn": "meshes" if lit.culling == "back" else "grids",
                      "surfaces": lit.calc})
    return plotter


def _check_clim(clim_lx) -> tuple[float, float] | None:
    """``clim_lx`` as (low, high) lx, or InputError; None stays None (automatic)."""
    if clim_lx is None:
        return None
    try:
        clim = tuple(float(x) for x in clim_lx)
    except (TypeError, ValueError):
        raise InputError(f"clim_lx must be two illuminances in lx, found {clim_lx!r}") \
            from None
    if len(clim) != 2 or not all(np.isfinite(clim)) or not clim[1] > clim[0] >= 0:
        raise InputError(f"clim_lx must be (low, high) in lx with 0 <= low < high, found "
                         f"{clim_lx!r}")
    return clim[0], clim[1]


def _draw_lit(plotter, lit: _Lit, cmap: str, clim) -> None:
    """The lit surfaces (lux in their cell data) in false colour, with their outlines."""
    label = _LUX_LABEL
    for k, (surface, outline) in enumerate(zip(lit.surfaces, lit.outlines)):
        plotter.add_mesh(surface, scalars=label, cmap=cmap, clim=clim, lighting=False,
                         culling=lit.culling, show_scalar_bar=k == 0,
                         scalar_bar_args=_scalar_bar_args(label, n_labels=6, fmt="%.4g"))
        if outline.n_points:
            plotter.add_mesh(outline, color="#9a9a9a", line_width=1.0, lighting=False)


#: Colour of the luminaire glyphs of :func:`scene_render`.
_GLYPH = "#18a0d8"


def _draw_luminaires(plotter, luminaires, points) -> list[np.ndarray]:
    """A sphere and an arrow along the aim per luminaire; the points they cover.

    The glyphs scale with everything in the picture (surfaces and luminaires),
    so a luminaire far from a small mesh is still visible.
    """
    pv = _pyvista()
    positions = np.array([lum.position for lum in luminaires], dtype=float)
    pts = np.concatenate([points, positions])
    diag = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))
    covered = []
    for lum in luminaires:
        p = np.asarray(lum.position, dtype=float)
        d = np.asarray(lum.aim_direction, dtype=float)
        plotter.add_mesh(pv.Sphere(radius=0.012 * diag, center=p), color=_GLYPH,
                         lighting=False)
        plotter.add_mesh(pv.Arrow(start=p, direction=d, scale=0.1 * diag, tip_length=0.3,
                                  tip_radius=0.12, shaft_radius=0.04), color=_GLYPH,
                         lighting=False)
        covered.append(np.array([p, p + 0.1 * d * diag]))
    return covered


def _render_texts(plotter, text: str, n_luminaires: int) -> float:
    """The title and, under it, what the glyphs are; the top of the picture left free
    below them (a fraction of its height: the lines have fixed sizes in pixels)."""
    plotter.add_text(text, position="upper_left", font_size=12, color="black")
    # the legend, under the title (VTK's legend box clips its text)
    lines = text.count("\n") + 1
    height = plotter.window_size[1]
    plotter.add_text(f"blue sphere + arrow: luminaire and its aim ({n_luminaires})",
                     position=(6, height - 12 - 26 * lines - 16), font_size=10,
                     color=_GLYPH)
    text_px = 12 + 26 * lines + 16 + 8   # the legend line ends 12 + 26 lines + 16 px down
    return min(0.9, 1.0 - text_px / height)


# ---------------------------------------------------------------------------
# dispatch, saving, showing
# ---------------------------------------------------------------------------

#: The kinds :func:`plot` draws, mapped to their functions.
PLOT_KINDS: dict[str, Callable[..., Any]] = {
    "polar": polar_curve,
    "cartesian": cartesian_curve,
    "solid": photometric_solid,
    "isolux": isolux_diagram,
}


def plot(dist: Distribution, kind: str = "polar", **options):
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


def check_output_path(path, *, three_d: bool) -> str:
    """The format (``"png"``, ``"svg"``, ``"pdf"``) of an output path, or InputError.

    3-D pictures (plotters) are PNG only; figures may be PNG, SVG or PDF.

    >>> check_output_path("polar.SVG", three_d=False)
    'svg'
    """
    path = Path(path)
    fmt = path.suffix.lower().lstrip(".")
    allowed = _PLOTTER_FORMATS if three_d else _FIGURE_FORMATS
    if fmt not in allowed:
        what = "3-D pictures" if three_d else "figures"
        raise InputError(f"{path.name}: {what} can be written as "
                         f"{', '.join('.' + a for a in allowed)}; found "
                         f"{'.' + fmt if fmt else 'no suffix'}")
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"{path}: folder {folder} does not exist")
    return fmt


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
    plotter = _is_plotter(picture)
    fmt = check_output_path(path, three_d=plotter)
    with atomic_output(path) as tmp:
        if plotter:  # pyvista picks the format from a file name's suffix: give it a buffer
            buf = io.BytesIO()
            picture.screenshot(buf)
            Path(tmp).write_bytes(buf.getvalue())
            if close:
                picture.close()
        else:
            picture.savefig(tmp, format=fmt, dpi=picture.dpi,
                            metadata={"Software": None} if fmt == "png" else None)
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
