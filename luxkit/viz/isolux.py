"""The isolux diagram and its grid: direct illuminance on a horizontal plane.

The plane lies ``height_m`` below an untilted luminaire (a negative
``height_m``: the plane ``|height_m|`` above it, facing down, for uplights)::

    E(x, y) = I(C, gamma) cos^3(gamma) / h^2 = I(C, gamma) |h| / D^3,
    D = sqrt(x^2 + y^2 + h^2)

with x along C0 and y along C90 (the luminaire frame of :mod:`luxkit.geometry`
seen from above).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..distribution import Distribution
from ..errors import InputError
from ..geometry import MAX_COORDINATE_M
from ..illuminance import Luminaire
from ._common import (DEFAULT_DPI, default_title, new_figure, nice_ticks, round_sig, suptitle,
                      tick_label)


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

    The point-source law E = I |h| / D^3 (D the distance) with the untilted
    luminaire at the origin (its TILT factor at tilt 0 included), on the points
    (x, y, -h): what :func:`luxkit.illuminance` gives there (to 1e-12), through the
    distribution's own interpolation, so a picture needs no compiled kernel (issue 29:
    loading numba took 0.6-0.9 s of a cold datasheet).
    """
    xs, ys = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    points = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, -h)])
    lum = Luminaire(dist, position=(0.0, 0.0, 0.0))
    distance_m = np.sqrt(np.einsum("ij,ij->i", points, points))
    lux = np.nan_to_num(lum.intensity_towards(points)) * abs(h) / distance_m ** 3
    return lux.reshape(xs.shape)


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
    step = float(nice_ticks(r, nbins=8)[1])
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
                   levels_lx=None, size_px=(1200, 1050), dpi: float = DEFAULT_DPI,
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
    fig = new_figure(size_px, dpi, into)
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
              title=f"E max = {tick_label(round_sig(emax, 3))} {e_unit}", title_fontsize=8)
    what = ("Isolux diagram in multiples of the mounting height h (E x h²)" if relative else
            f"Isolux diagram: horizontal plane {_plane_words(h)} the luminaire")
    suptitle(fig, title if title is not None else default_title(dist, what), fontsize=10)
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
    ax.clabel(lines, fmt=lambda v: f"{tick_label(v)} {e_unit}", fontsize=7.5, inline=True,
              inline_spacing=3)
    cbar = fig.colorbar(filled, ax=ax, ticks=bounds[1:], shrink=0.92, pad=0.02)
    cbar.ax.set_yticklabels([tick_label(v) for v in bounds[1:-1]]
                            + [f"{tick_label(round_sig(emax, 3))} (max)"], fontsize=8)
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
