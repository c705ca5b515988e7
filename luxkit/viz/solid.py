"""The photometric solid: the surface r = I(direction), coloured by intensity."""

from __future__ import annotations

import numpy as np

from ..distribution import Distribution
from ..errors import InputError
from ._common import default_title, intensity_unit_factor, nice_ticks
from ._three_d import (attach_info, fit_camera, new_plotter, pyvista_module, scalar_bar_args,
                       space_bar_titles, view_basis)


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
    _, up, right = view_basis(view, (0.0, 0.0, 1.0) if abs(view[2]) < 0.99 * np.linalg.norm(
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
    pv = pyvista_module()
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
    pv = pyvista_module()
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
    ticks = nice_ticks(vmax, nbins=8)
    clim = (0.0, float(ticks[-1]))
    if size_px is None:
        size_px = (1200, 1000) if views == 1 else (1800, 750)
    plotter = new_plotter(size_px, off_screen, shape=(1, views))
    points = np.asarray(surface.points)
    title = title if title is not None else default_title(dist, "Photometric solid")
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
    attach_info(plotter, {"kind": "solid", "unit": unit, "max_value": vmax, "cmap": cmap,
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
                         scalar_bar_args=scalar_bar_args(label, n_labels=len(style["ticks"])))
        _draw_arrows(plotter, arrows)
        space_bar_titles(plotter)
        text = style["title"] if n == 1 else (f"{style['title']}\n{name}" if k == 0 else name)
        plotter.add_text(text, position="upper_left", font_size=12 if n == 1 else 10,
                         color="black")
        if n > 1:
            plotter.enable_parallel_projection()
    tips = np.array([d * length * 1.15 for d, length, _, _ in arrows])
    return fit_camera(plotter, np.concatenate([points, tips]), view=back, up=up,
                       window=(0.04, 0.16, 0.96, 0.9 if n == 1 else 0.82), parallel_half=half)
