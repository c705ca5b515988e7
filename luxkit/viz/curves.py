"""Polar and cartesian intensity curves of plane pairs, as on a datasheet.

Polar curves are drawn in type C angles whatever the file's photometric type
(:meth:`luxkit.Distribution.intensity` converts): nadir (gamma = 0) at the
bottom, gamma = 180 at the top; a plane pair ``c`` is drawn with the C = c half
plane on the right and the C = c + 180 half plane on the left, so the default
pairs are C0 (right) / C180 (left) and C90 (right) / C270 (left). The rings are
labelled in cd, or in cd/klm (cd x 1000 / lamp flux for relative photometry,
cd x 1000 / luminaire flux for absolute photometry).
"""

from __future__ import annotations

import numpy as np

from ..distribution import Distribution
from ..errors import InputError
from ._common import (DEFAULT_DPI, default_title, intensity_unit_factor, new_figure, nice_ticks,
                      suptitle, tick_label)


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
                size_px=(1050, 1200), dpi: float = DEFAULT_DPI, title: str | None = None,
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
    fig = new_figure(size_px, dpi, into)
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
    suptitle(fig, title if title is not None else
              default_title(dist, f"Luminous intensity ({unit})"), fontsize=10 * scale)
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
    ticks = nice_ticks(vmax, nbins=nbins)
    if vmax > 0.97 * ticks[-1]:  # keep the curve off the frame: one more ring
        ticks = np.append(ticks, ticks[-1] + (ticks[1] - ticks[0]))
    rmax = float(ticks[-1])
    ax.set_ylim(0.0, rmax)
    rings = ticks[1:]
    ax.set_yticks(rings)
    ax.set_yticklabels([])
    label_deg = _ring_label_angle(curves, rmax)
    # ring labels as texts above the curves, on a white ground so a curve never hides one
    labels = [ax.text(np.radians(label_deg), r, tick_label(r), fontsize=fontsize,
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
                    dpi: float = DEFAULT_DPI, title: str | None = None,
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
    fig = new_figure(size_px, dpi, into)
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
    ticks = nice_ticks(vmax)
    ax.set_ylim(0.0, float(ticks[-1]) * 1.02)
    ax.set_yticks(ticks)
    ax.set_yticklabels([tick_label(t) for t in ticks])
    ax.set_xlabel("\u03b3 from nadir (\u00b0): right half plane C = c  |  negative: C = c + 180",
                  fontsize=9)
    ax.set_ylabel(f"Luminous intensity ({unit})", fontsize=9)
    ax.tick_params(labelsize=8.5)
    ax.grid(True, color="#dddddd", linewidth=0.6)
    ax.axvline(0.0, color="#999999", linewidth=0.8)
    # outside the axes, so it never covers a curve
    fig.legend(*ax.get_legend_handles_labels(), fontsize=9, title="planes",
               title_fontsize=8.5, loc="outside right upper")
    suptitle(fig, title if title is not None else
              default_title(dist, f"Luminous intensity ({unit})"), fontsize=10)
    fig.luxkit_info = {"kind": "cartesian", "unit": unit, "axes": ax, "max_value": vmax}
    return fig
