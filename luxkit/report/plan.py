"""Plans of calculation surfaces: a surface seen square on, to scale, with its light.

:func:`surface_plan` turns one calculation surface of a computed scene into a
:class:`Plan`: the surface in its own 2-D frame (metres), the illuminance as a
field over it, the room's outline and objects, the luminaires and their aim, and
the isolux levels; :func:`draw_plan` draws it (matplotlib, imported inside the
functions); :func:`value_table` thins (grids) or samples (meshes) its values for a
table a reader can take in.

The frame
---------
- a surface facing up or down (within 25 degrees of vertical) is drawn as a
  **plan**, seen from above, in world x (right) and y (up);
- a surface facing sideways (within 25 degrees of horizontal) as an
  **elevation**, seen from the side its normal faces: across the surface (m from
  its left end) and the height z;
- anything else in its own plane (the in-plane part of z up);
- a mesh surface that is not flat (normals more than :data:`PLANAR_DEG` apart, or
  points more than :data:`PLANAR_TOLERANCE_M` off its plane) gets no plan.

The field
---------
One field per surface, linear over triangles: a grid's values sit at its cell
centres, which are joined into triangles (two per cell, the area's edges added with
the edge rows' values carried out half a cell); a mesh surface keeps its own
(subdivided) triangles, the value at each vertex the area-weighted mean of the faces
around it (for ``at = "faces"``). Points left out of the statistics (inside objects)
are left out of the field: the triangles at a grid point, a mesh's own face. The
false colour is that field sampled at the centre of every pixel of a raster
(:data:`RASTER_PX` across), drawn as it is; the isolux lines are the contours of the
same field. So the colour under a line drawn at a level has that level's value.

Isolux levels (:func:`isolux_levels`): equal steps of 1, 2, 2.5 or 5 x 10^k lx,
the smallest step that puts at most :data:`MAX_ISOLINES` lines strictly between
the surface's lowest and highest value; each line is labelled with its value.
(DIALux picks its lines from the range in much the same way; the 1-2-2.5-5 steps
keep the labels round.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..surfaces import Grid, en12464_spacing

__all__ = ["Plan", "surface_plan", "draw_plan", "plan_aspect", "plan_raster", "value_table",
           "isolux_levels", "RASTER_PX", "surface_frame", "mesh_outline_segments", "ValueTable", "MAX_ISOLINES",
           "PLANAR_DEG", "PLANAR_TOLERANCE_M", "PLAN_CMAP", "MAX_TABLE_COLUMNS",
           "MAX_TABLE_ROWS", "PLAN_MARGINS_PT"]

#: At most this many isolux lines on a plan.
MAX_ISOLINES = 7
#: A mesh surface whose normals differ from their mean by more than this (deg) is not flat.
PLANAR_DEG = 10.0
#: ... nor one with a point farther than this from its mean plane (m).
PLANAR_TOLERANCE_M = 0.02
#: The colour map of the plans (and of the report's 3-D view).
PLAN_CMAP = "YlOrRd"
#: The value table of a plan shows at most this many columns and rows of points.
MAX_TABLE_COLUMNS = 12
MAX_TABLE_ROWS = 24
#: A surface facing within this angle (deg) of straight up or down is drawn as a plan.
_PLAN_DEG = 25.0
_STEPS = (1.0, 2.0, 2.5, 5.0)


def isolux_levels(e_min: float, e_max: float, *, max_lines: int = MAX_ISOLINES) -> np.ndarray:
    """Isolux levels strictly between ``e_min`` and ``e_max`` (lx): equal steps of 1, 2,
    2.5 or 5 x 10^k, the smallest step giving at most ``max_lines`` lines.

    >>> isolux_levels(345.6, 752.6).tolist()
    [400.0, 500.0, 600.0, 700.0]
    >>> isolux_levels(46.1, 461.2).tolist()
    [100.0, 200.0, 300.0, 400.0]
    >>> isolux_levels(500.0, 500.0).tolist()
    []
    """
    lo, hi = float(e_min), float(e_max)
    if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo and hi > 0):
        return np.array([])
    span = hi - lo
    k = math.floor(math.log10(span / max_lines))
    for exp in (k, k + 1, k + 2):
        for m in _STEPS:
            step = m * 10.0 ** exp
            first = math.floor(lo / step) + 1
            levels = step * np.arange(first, math.ceil(hi / step))
            levels = levels[(levels > lo) & (levels < hi)]
            if len(levels) <= max_lines:
                return np.round(levels, 10)
    return np.array([])  # pragma: no cover - the third decade always fits


# ---------------------------------------------------------------------------
# the frame
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Frame:
    """A 2-D view of a plane: world point p -> ((p - origin) . e1, (p - origin) . e2)."""

    origin: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    normal: np.ndarray
    view: str                   #: "plan", "elevation" or "view"
    labels: tuple[str, str]     #: the axes' labels

    def to_2d(self, points) -> np.ndarray:
        d = np.asarray(points, dtype=float) - self.origin
        return np.stack([d @ self.e1, d @ self.e2], axis=-1)

    def depth(self, points) -> np.ndarray:
        """Signed distance (m) of points from the plane, along the normal."""
        return (np.asarray(points, dtype=float) - self.origin) @ self.normal


def _mean_normal(normals, weights) -> np.ndarray:
    n = np.broadcast_to(np.asarray(normals, dtype=float), (len(weights), 3))
    mean = np.asarray(weights, dtype=float) @ n
    length = float(np.linalg.norm(mean))
    return mean / length if length > 0 else np.array([0.0, 0.0, 1.0])


def surface_frame(surface) -> Frame | None:
    """The 2-D frame a calculation surface (Grid or MeshSurface) is drawn in; None when
    it is not flat (see the module docstring)."""
    pts = np.asarray(surface.points, dtype=float)
    w = np.asarray(surface.weights, dtype=float)
    n = _mean_normal(surface.normals, w)
    if not isinstance(surface, Grid):
        nrm = np.asarray(surface.normals, dtype=float)
        centre = w @ pts / w.sum()
        off = np.abs((pts - centre) @ n)
        if (nrm @ n).min() < math.cos(math.radians(PLANAR_DEG)) or \
                off.max() > PLANAR_TOLERANCE_M:
            return None
    z = np.array([0.0, 0.0, 1.0])
    if abs(n[2]) >= math.cos(math.radians(_PLAN_DEG)):
        level = float(np.median(pts[:, 2]))
        return Frame(np.array([0.0, 0.0, level]), np.array([1.0, 0.0, 0.0]),
                     np.array([0.0, 1.0, 0.0]), n, "plan", ("x (m)", "y (m)"))
    up = z - (z @ n) * n
    up /= np.linalg.norm(up)
    across = np.cross(up, n)            # to the right, seen from the side n faces
    origin = float((pts @ across).min()) * across + float(np.mean(pts @ n)) * n
    if abs(n[2]) <= math.sin(math.radians(_PLAN_DEG)):
        return Frame(origin, across, z, n, "elevation",
                     ("across the surface (m)", "height z (m)"))
    return Frame(origin, across, up, n, "view",
                 ("across the surface (m)", "up the surface (m)"))


# ---------------------------------------------------------------------------
# outlines of the scene's meshes
# ---------------------------------------------------------------------------

def mesh_outline_segments(mesh, *, feature_deg: float = 30.0) -> np.ndarray:
    """(k, 2, 3) edges of a trimesh that outline it: its boundary edges and the edges
    where its faces fold by ``feature_deg`` or more (a box gives its 12 edges)."""
    faces = np.asarray(mesh.faces)
    verts = np.asarray(mesh.vertices, dtype=float)
    if not len(faces):
        return np.zeros((0, 2, 3))
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]),
                    axis=1)
    keys, counts = np.unique(edges, axis=0, return_counts=True)
    keep = counts != 2
    adj = np.asarray(mesh.face_adjacency_edges)
    if len(adj):
        folds = np.asarray(mesh.face_adjacency_angles) >= math.radians(feature_deg)
        fold = np.sort(adj[folds], axis=1)
        big = len(verts) + 1   # an edge (i, j), i < j, as one integer
        keep |= np.isin(keys[:, 0] * big + keys[:, 1], fold[:, 0] * big + fold[:, 1])
    return verts[keys[keep]]


# ---------------------------------------------------------------------------
# the plan
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Plan:
    """One calculation surface ready to draw (lengths in m in the frame, lux in lx).

    ``lux_field`` is (x (n,), y (n,), triangles (m, 3), E (n,)): the surface's field,
    linear over the triangles (NaN at a vertex not counted); ``points`` and
    ``point_lux`` are the calculation points in the frame and their values (NaN
    where a point is not counted), ``grid_shape`` (nu, nv) for a grid (its points
    u index slowest). ``segments`` (k, 2, 2) outline the room and the objects,
    ``fills`` are the tops of objects (polygons (3, 2)), ``luminaires`` (L, 2) the
    luminaires' photometric centres and ``aims`` (L, 2) where each one's axis meets
    the surface's plane (NaN: it does not, or straight below); ``area`` (4, 2)
    outlines a grid's calculation area.
    """

    name: str
    frame: Frame
    extent: tuple[float, float, float, float]
    levels: np.ndarray
    points: np.ndarray
    point_lux: np.ndarray
    lux_field: tuple
    segments: np.ndarray = field(default_factory=lambda: np.zeros((0, 2, 2)))
    fills: tuple = ()
    luminaires: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    aims: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    area: np.ndarray | None = None
    grid_shape: tuple[int, int] | None = None

    @property
    def aspect(self) -> float:
        x0, x1, y0, y1 = self.extent
        return (y1 - y0) / (x1 - x0)


def _grid_field(grid: Grid, frame: Frame, lux: np.ndarray):
    """A grid's field: the cell centres and the area's edges (edge values carried out half
    a cell) in the frame, two triangles per lattice cell, the values at the nodes."""
    nu, nv = grid.shape
    a = np.concatenate([[0.0], (np.arange(nu) + 0.5) / nu, [1.0]])
    b = np.concatenate([[0.0], (np.arange(nv) + 0.5) / nv, [1.0]])
    nodes = grid.area_origin + a[:, None, None] * grid.area_u + b[None, :, None] * grid.area_v
    xy = frame.to_2d(nodes.reshape(-1, 3))                         # node (i, j) -> i nb + j
    e = np.pad(np.asarray(lux, dtype=float).reshape(nu, nv), 1, mode="edge").ravel()
    na, nb = len(a), len(b)
    i, j = np.meshgrid(np.arange(na - 1), np.arange(nb - 1), indexing="ij")
    v00 = (i * nb + j).ravel()
    v10, v01 = v00 + nb, v00 + 1
    tri = np.concatenate([np.stack([v00, v10, v10 + 1], 1), np.stack([v00, v10 + 1, v01], 1)])
    return xy[:, 0], xy[:, 1], tri, e


def _mesh_field(surface, frame: Frame, lux: np.ndarray):
    """A mesh surface's field: merged vertices in the frame, triangles, vertex values."""
    m = surface.mesh
    verts = np.asarray(m.vertices, dtype=float)
    key = np.round(verts / 1e-6).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    faces = inverse[np.asarray(m.faces)]
    verts = verts[first]
    e = np.asarray(lux, dtype=float)
    if surface.at == "faces":
        # a vertex takes the mean of the counted faces around it; a face not counted
        # (inside an object) is left out of the drawing, not coloured by its neighbours
        counted = np.isfinite(e)
        w = np.repeat(np.where(counted, np.asarray(m.area_faces, dtype=float), 0.0), 3)
        num = np.bincount(faces.ravel(), np.repeat(np.nan_to_num(e), 3) * w,
                          minlength=len(verts))
        den = np.bincount(faces.ravel(), w, minlength=len(verts))
        vertex = np.where(den > 0, num / np.where(den > 0, den, 1.0), np.nan)
        faces = faces[counted]
    else:
        vertex = np.full(len(verts), np.nan)
        vertex[inverse] = e
    xy = frame.to_2d(verts)
    return xy[:, 0], xy[:, 1], faces, vertex


def _outline_pieces(scene, frame: Frame):
    """(segments (k, 2, 2), fills) of the scene's meshes in the frame.

    Plans show every mesh's outline edges (walls, openings, furniture) and fill the
    upward faces of objects (above the lowest mesh, below the highest); elevations
    and other views show the edges of the meshes that lie in the surface's plane
    (within 5 cm).
    """
    meshes = list(getattr(scene, "meshes", {}).values())
    if not meshes:
        return np.zeros((0, 2, 2)), ()
    segs = []
    fills = []
    z_lo = min(float(m.bounds[0][2]) for m in meshes)
    z_hi = max(float(m.bounds[1][2]) for m in meshes)
    for m in meshes:
        s = mesh_outline_segments(m)
        if frame.view != "plan":
            s = s[(np.abs(frame.depth(s.reshape(-1, 3))) < 0.05).reshape(-1, 2).all(axis=1)]
        s2 = frame.to_2d(s.reshape(-1, 3)).reshape(-1, 2, 2)
        if len(s2):
            s2 = s2[np.linalg.norm(s2[:, 1] - s2[:, 0], axis=1) > 1e-6]
        segs.append(s2)
        if frame.view == "plan":
            tri = np.asarray(m.triangles, dtype=float)
            up = np.asarray(m.face_normals)[:, 2] > 0.7
            zc = tri[:, :, 2].mean(axis=1)
            top = up & (zc > z_lo + 0.01) & (zc < z_hi - 0.01)
            fills += [frame.to_2d(t) for t in tri[top]]
    return np.concatenate(segs) if segs else np.zeros((0, 2, 2)), tuple(fills)


def _luminaire_marks(luminaires, frame: Frame, extent) -> tuple[np.ndarray, np.ndarray]:
    """Photometric centres in the frame (those over the extent) and where each one's axis
    meets the plane (NaN: it does not within reach, or it points straight at it)."""
    if not luminaires:
        return np.zeros((0, 2)), np.zeros((0, 2))
    pos = np.array([lum.position for lum in luminaires], dtype=float)
    aim = np.array([lum.aim_direction for lum in luminaires], dtype=float)
    xy = frame.to_2d(pos)
    x0, x1, y0, y1 = extent
    pad = 0.02 * max(x1 - x0, y1 - y0)
    inside = (xy[:, 0] >= x0 - pad) & (xy[:, 0] <= x1 + pad) & \
        (xy[:, 1] >= y0 - pad) & (xy[:, 1] <= y1 + pad)
    depth = frame.depth(pos)
    towards = aim @ frame.normal
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(towards != 0, -depth / np.where(towards != 0, towards, 1.0), np.inf)
        hit = pos + np.where(np.isfinite(t), t, 0.0)[:, None] * aim
    hit_xy = frame.to_2d(hit)
    reach = 3.0 * max(x1 - x0, y1 - y0)
    ok = (t > 0) & np.isfinite(t) & (np.linalg.norm(hit_xy - xy, axis=1) > 0.05) & \
        (np.linalg.norm(hit_xy - xy, axis=1) < reach)
    hit_xy[~ok] = np.nan
    return xy[inside], hit_xy[inside]


def _extent(frame: Frame, own: np.ndarray, room: np.ndarray) -> tuple:
    """The picture's window: the surface (and, in a plan, the room around it when the
    surface covers most of it), with a margin."""
    lo, hi = own.min(axis=0), own.max(axis=0)
    if frame.view == "plan" and len(room):
        r_lo, r_hi = room.min(axis=0), room.max(axis=0)
        if np.prod(hi - lo) >= 0.4 * np.prod(np.maximum(r_hi - r_lo, 1e-9)):
            lo, hi = np.minimum(lo, r_lo), np.maximum(hi, r_hi)
            pad = 0.03 * float(max(hi - lo))
            return (lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad)
    pad = max(0.3, 0.12 * float(max(hi - lo)))
    return (lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad)


def surface_plan(scene, scene_surface, lux, *, counted=None) -> Plan | None:
    """The :class:`Plan` of one calculation surface of a computed scene.

    Parameters
    ----------
    scene : luxkit.scene.Scene
        Its meshes give the outlines, its luminaires the marks.
    scene_surface : luxkit.scene.SceneSurface
    lux : (n,) float
        The surface's illuminance at its points (lx).
    counted : (n,) bool, optional
        Points that enter the statistics; the others (inside objects, say) are drawn
        blank and left out of the levels.

    Returns
    -------
    Plan, or None for a mesh surface that is not flat.
    """
    surface = scene_surface.surface
    frame = surface_frame(surface)
    if frame is None:
        return None
    e = np.asarray(lux, dtype=float)
    if counted is not None:
        e = np.where(np.asarray(counted, dtype=bool), e, np.nan)
    pts2 = frame.to_2d(surface.points)
    area = shape = None
    if isinstance(surface, Grid):
        lux_field = _grid_field(surface, frame, e)
        own = frame.to_2d(surface.corners)
        shape = surface.shape
        # the dashed calculation area: a rectangle unless the grid is cut to a room's
        # outline (a room that is no rectangle: the cells outside are blank)
        area = own if getattr(scene_surface, "outside", None) is None else None
    else:
        lux_field = _mesh_field(surface, frame, e)
        own = np.column_stack(lux_field[:2])
    segments, fills = _outline_pieces(scene, frame)
    room = segments.reshape(-1, 2) if len(segments) else np.zeros((0, 2))
    extent = _extent(frame, own, room)
    marks, aims = _luminaire_marks(getattr(scene, "luminaires", []), frame, extent)
    finite = e[np.isfinite(e)]
    levels = isolux_levels(float(finite.min()), float(finite.max())) if finite.size \
        else np.array([])
    return Plan(scene_surface.name, frame, extent, levels, pts2, e, lux_field,
                segments=segments, fills=fills, luminaires=marks, aims=aims, area=area,
                grid_shape=shape)


# ---------------------------------------------------------------------------
# drawing
# ---------------------------------------------------------------------------

#: Pixels of a plan's false-colour raster along its longer side.
RASTER_PX = 480


def _triangulation(plan: Plan):
    """(matplotlib Triangulation of the field's triangles with values at every vertex,
    the values); triangles touching a vertex without a value are left out."""
    from matplotlib.tri import Triangulation

    x, y, tri, e = plan.lux_field
    good = np.isfinite(e[tri]).all(axis=1)
    return Triangulation(x, y, tri[good]), np.nan_to_num(e)


def plan_raster(plan: Plan, *, px: int = RASTER_PX):
    """The false colour of a plan: (image (ny, nx) lx, NaN off the surface; its extent
    (x0, x1, y0, y1) in m), the field sampled at each pixel's centre, row 0 at y0."""
    from matplotlib.tri import LinearTriInterpolator

    tri, values = _triangulation(plan)
    x0, x1, y0, y1 = plan.extent
    step = max(x1 - x0, y1 - y0) / px
    nx, ny = max(2, math.ceil((x1 - x0) / step)), max(2, math.ceil((y1 - y0) / step))
    gx = x0 + (np.arange(nx) + 0.5) * (x1 - x0) / nx
    gy = y0 + (np.arange(ny) + 0.5) * (y1 - y0) / ny
    xx, yy = np.meshgrid(gx, gy)
    image = LinearTriInterpolator(tri, values)(xx, yy)
    return np.ma.filled(image.astype(float), np.nan), (x0, x1, y0, y1)


def _level_text(v: float) -> str:
    return f"{v:.0f}" if v >= 10 or float(v).is_integer() else f"{v:g}"


def _colour_range(plan: Plan) -> tuple[float, float]:
    e = plan.point_lux[np.isfinite(plan.point_lux)]
    if not e.size:
        return 0.0, 1.0
    lo, hi = float(e.min()), float(e.max())
    if hi <= lo:
        return max(0.0, lo - 1.0), hi + 1.0
    return lo, hi


#: Margins of a plan's panel around the drawing (points): left, bottom, right (the
#: colour bar and its labels), top.
PLAN_MARGINS_PT = (36.0, 25.0, 50.0, 4.0)
_BAR_GAP_PT, _BAR_WIDTH_PT = 8.0, 7.0


def plan_aspect(plan: Plan, width_pt: float) -> float:
    """Height / width of a panel ``width_pt`` wide that holds ``plan`` at equal scale."""
    left, bottom, right, top = PLAN_MARGINS_PT
    inner = width_pt - left - right
    return (inner * plan.aspect + bottom + top) / width_pt


def _plan_axes(fig, plan: Plan):
    """The plan's axes and its colour bar's, placed by hand: the drawing as large as the
    panel allows at equal scale, the bar beside it (no layout engine needed)."""
    left, bottom, right, top = PLAN_MARGINS_PT
    bbox = fig.bbox
    dpi = fig.figure.dpi
    w_pt, h_pt = bbox.width / dpi * 72.0, bbox.height / dpi * 72.0
    room_w, room_h = max(w_pt - left - right, 10.0), max(h_pt - bottom - top, 10.0)
    if room_h / room_w > plan.aspect:
        pw, ph = room_w, room_w * plan.aspect
    else:
        pw, ph = room_h / plan.aspect, room_h
    x0 = left + (room_w - pw) / 2
    y0 = bottom + (room_h - ph) / 2
    ax = fig.add_axes((x0 / w_pt, y0 / h_pt, pw / w_pt, ph / h_pt))
    cax = fig.add_axes(((x0 + pw + _BAR_GAP_PT) / w_pt, y0 / h_pt, _BAR_WIDTH_PT / w_pt,
                        ph / h_pt))
    return ax, cax


def draw_plan(plan: Plan, fig, *, unit: str = "lx"):
    """Draw ``plan`` into a matplotlib Figure or SubFigure; returns the axes.

    The false colour (:data:`PLAN_CMAP`, :func:`plan_raster`), the isolux lines
    labelled with their values, the grid's calculation area (dashed), the outlines
    (grey) and object tops (light grey), the luminaires (blue circles) with a line
    to where each one's axis meets the plane, a colour bar in ``unit`` and axes in
    metres at equal scale, placed by hand (:data:`PLAN_MARGINS_PT`).
    """
    from matplotlib.colors import Normalize
    from matplotlib.patches import Polygon

    ax, cax = _plan_axes(fig, plan)
    vmin, vmax = _colour_range(plan)
    norm = Normalize(vmin=vmin, vmax=vmax)
    for poly in plan.fills:
        ax.add_patch(Polygon(poly, closed=True, facecolor="#e4e4e4", edgecolor="none",
                             zorder=0))
    image, extent = plan_raster(plan)
    shade = ax.imshow(np.ma.masked_invalid(image), origin="lower", extent=extent,
                      cmap=PLAN_CMAP, norm=norm, interpolation="none", zorder=1)
    tri, values = _triangulation(plan)
    contour = ax.tricontour(tri, values, levels=plan.levels, colors="#1a1a1a",
                            linewidths=0.7, zorder=3) if len(plan.levels) else None
    if contour is not None:
        labels = ax.clabel(contour, fmt=_level_text, fontsize=6.5, inline=True,
                           inline_spacing=2)
        for text in labels:
            text.set_bbox(dict(facecolor="white", edgecolor="none", alpha=0.75, pad=0.6))
            text.set_zorder(6)
    if plan.area is not None:
        ring = np.vstack([plan.area, plan.area[:1]])
        ax.plot(ring[:, 0], ring[:, 1], color="#1a1a1a", linewidth=0.6, linestyle="--",
                zorder=4)
    if len(plan.segments):
        from matplotlib.collections import LineCollection

        ax.add_collection(LineCollection(list(plan.segments), colors="#555555", linewidths=0.9,
                                         zorder=2))
    _draw_marks(ax, plan)
    x0, x1, y0, y1 = plan.extent
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel(plan.frame.labels[0], fontsize=7, labelpad=2)
    ax.set_ylabel(plan.frame.labels[1], fontsize=7, labelpad=2)
    ax.tick_params(labelsize=6.5, pad=2)
    bar = fig.colorbar(shade, cax=cax)
    bar.set_label(f"illuminance ({unit})", fontsize=7, labelpad=3)
    bar.ax.tick_params(labelsize=6.5, pad=2)
    for v in plan.levels:
        bar.ax.axhline(v, color="#1a1a1a", linewidth=0.6)
    return ax


def _draw_marks(ax, plan: Plan) -> None:
    """Luminaires: a circle at the photometric centre, a line to the aim point."""
    if not len(plan.luminaires):
        return
    xy, aim = plan.luminaires, plan.aims
    for (x, y), (ax_, ay) in zip(xy, aim):
        if np.isfinite(ax_):
            ax.annotate("", xy=(ax_, ay), xytext=(x, y), zorder=7,
                        arrowprops=dict(arrowstyle="-|>", color="#1f4e9c", linewidth=0.8,
                                        shrinkA=0, shrinkB=0, mutation_scale=6))
    ax.plot(xy[:, 0], xy[:, 1], linestyle="none", marker="o", markersize=5.5,
            markerfacecolor="white", markeredgecolor="#1f4e9c", markeredgewidth=1.1,
            zorder=8)
    ax.plot(xy[:, 0], xy[:, 1], linestyle="none", marker="+", markersize=4.5,
            color="#1f4e9c", markeredgewidth=0.8, zorder=9)


# ---------------------------------------------------------------------------
# the value table
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class ValueTable:
    """Values of a plan for a table: ``lux[i, j]`` at (``x_m[j]``, ``y_m[i]``) (NaN: not
    on the surface or not counted); rows top (largest y) first; ``note`` says how the
    points were chosen."""

    x_m: np.ndarray
    y_m: np.ndarray
    lux: np.ndarray
    note: str


def _ordinal(k: int) -> str:
    """2 -> "2nd", 3 -> "3rd", 11 -> "11th"."""
    tail = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{tail}"


def _thinned(n: int, most: int) -> np.ndarray:
    step = max(1, math.ceil(n / most))
    return np.arange(step // 2 if step > 1 else 0, n, step)


def value_table(plan: Plan, *, max_columns: int = MAX_TABLE_COLUMNS,
                max_rows: int = MAX_TABLE_ROWS) -> ValueTable:
    """The plan's values for a table of at most ``max_columns`` x ``max_rows``.

    A grid's own points, every k-th along each side when it has more (k the same
    for both, so the table keeps the grid's proportions); a mesh surface's field
    sampled on a square grid over its extent (EN 12464-1's spacing of that extent, or
    coarser to fit).
    """
    if plan.grid_shape is not None:
        nu, nv = plan.grid_shape
        xs = plan.points[:, 0].reshape(nu, nv).T                 # [v, u]
        ys = plan.points[:, 1].reshape(nu, nv).T
        es = plan.point_lux.reshape(nu, nv).T
        step = max(1, math.ceil(nu / max_columns), math.ceil(nv / max_rows))
        iu = _thinned(nu, math.ceil(nu / step))
        iv = _thinned(nv, math.ceil(nv / step))
        sub = es[np.ix_(iv, iu)]
        x = xs[np.ix_(iv, iu)][0]
        y = ys[np.ix_(iv, iu)][:, 0]
        order = np.argsort(-y, kind="stable")
        col = np.argsort(x, kind="stable")
        what = "every point of the grid" if step == 1 else \
            f"every {_ordinal(step)} point of the {nu} x {nv} grid along each side"
        return ValueTable(x[col], y[order], sub[np.ix_(order, col)], f"Values at {what}.")
    return _sampled_table(plan, max_columns, max_rows)


def _sampled_table(plan: Plan, max_columns: int, max_rows: int) -> ValueTable:
    from matplotlib.tri import LinearTriInterpolator

    x, y = plan.lux_field[0], plan.lux_field[1]
    lo = np.array([x.min(), y.min()])
    hi = np.array([x.max(), y.max()])
    size = np.maximum(hi - lo, 1e-6)
    p = en12464_spacing(float(size[0]), float(size[1]))
    p = max(p, float(size[0]) / max_columns, float(size[1]) / max_rows)
    nx = max(1, math.ceil(size[0] / p - 1e-9))
    ny = max(1, math.ceil(size[1] / p - 1e-9))
    gx = lo[0] + (np.arange(nx) + 0.5) * size[0] / nx
    gy = lo[1] + (np.arange(ny) + 0.5) * size[1] / ny
    tri, values = _triangulation(plan)
    xx, yy = np.meshgrid(gx, gy[::-1])
    vals = np.ma.filled(LinearTriInterpolator(tri, values)(xx, yy).astype(float), np.nan)
    return ValueTable(gx, gy[::-1], vals,
                      f"Values sampled from the surface's field on a {size[0] / nx:.2f} m x "
                      f"{size[1] / ny:.2f} m grid over its extent (blank: not on the surface).")
