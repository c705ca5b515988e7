"""Calculation surfaces (grids and meshes), their statistics, and mesh output.

A calculation surface is a set of points with normals and area weights:

- :class:`Grid`: a rectangle given by an origin and two edge vectors ``u`` and
  ``v``, optionally shrunk by a border band on all four sides (EN 12464-1's
  0.5 m band at the walls), divided into cells no larger than a spacing (or
  EN 12464-1's automatic spacing of the reduced rectangle, p = 0.2 x
  5^log10(d) m); one point at the centre of each cell; one normal for all
  (``u x v`` unless given).
- :class:`MeshSurface`: the faces (centroids, face normals, face areas) or the
  vertices (vertex normals, one third of the adjacent face areas) of a mesh,
  subdivided until no edge is longer than a length (default
  :func:`mesh_spacing`: EN 12464-1's spacing of the mesh's two longest
  bounding-box sides, so a 2-triangle 10 m x 8 m floor has 384 points, no edge over 1 m, not 2).

:func:`surface_stats` gives the report of section 6.4: area, point count,
E_min, area-weighted E_avg, E_max, U0 = E_min / E_avg and Ud = E_min / E_max.
:func:`write_surfaces` writes the surfaces' meshes with their illuminance as
point and cell data to legacy VTK or PLY.
"""

from __future__ import annotations

import gc
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from .geometry import as_point3, unit_vector
from ._io import atomic_output
from .errors import InputError
from .illuminance import check_mesh

__all__ = ["Grid", "MeshSurface", "SurfaceStats", "surface_stats", "en12464_spacing",
           "write_surfaces", "write_points_csv", "LOCATIONS", "grid_shape",
           "subdivided_face_count", "csv_bytes", "mesh_output_bytes", "mesh_spacing",
           "resolved_max_edge", "grids_overlap", "same_plane"]

#: Where a mesh surface is evaluated.
LOCATIONS = ("faces", "vertices")


def en12464_spacing(length_m: float, width_m: float) -> float:
    """EN 12464-1 maximum grid spacing p = 0.2 * 5**log10(d) m, at most 10 m.

    d is the longer side when the side ratio is below 2, otherwise the shorter.

    >>> round(en12464_spacing(10.0, 8.0), 6)
    1.0
    >>> round(en12464_spacing(1.0, 0.6), 6)
    0.2
    """
    a, b = sorted((float(length_m), float(width_m)))
    if not (a > 0 and math.isfinite(b)):
        raise InputError(f"grid sides must be positive, found {length_m!r} x {width_m!r}")
    d = b if b / a < 2.0 else a
    return min(10.0, 0.2 * 5.0 ** math.log10(d))


def mesh_spacing(mesh) -> float:
    """The automatic edge length of a mesh surface (m): :func:`en12464_spacing` of its
    two longest bounding-box sides (the longest twice for a mesh along a line).

    >>> import trimesh
    >>> floor = trimesh.Trimesh([[0, 0, 0], [10, 0, 0], [10, 8, 0], [0, 8, 0]],
    ...                         [[0, 1, 2], [0, 2, 3]], process=False)
    >>> round(mesh_spacing(floor), 6)
    1.0
    """
    sides = np.sort(np.ptp(np.asarray(mesh.vertices, dtype=float), axis=0))[::-1]
    length = float(sides[0])
    if not length > 0:
        raise InputError("mesh surface has no extent (all vertices at one point)")
    width = float(sides[1]) if sides[1] > 0 else length
    return en12464_spacing(length, width)


def grid_shape(length_u_m: float, length_v_m: float, spacing_m: float) -> tuple[int, int]:
    """Cells along u and v: ``ceil(length / spacing)`` each (at least 1), without allocating.

    A side of more than 2**62 cells (a spacing of 5e-324 m, say) is an InputError,
    not an overflow.

    >>> grid_shape(4.0, 3.0, 0.5)
    (8, 6)
    """
    counts = []
    for length in (length_u_m, length_v_m):
        with np.errstate(over="ignore"):
            cells = float(length) / float(spacing_m) - 1e-9
        if not cells < 2.0 ** 62:
            raise InputError(f"grid spacing {spacing_m:g} m cuts a {length:g} m side into "
                             f"{cells:g} cells; use a larger spacing")
        counts.append(max(1, math.ceil(cells)))
    return counts[0], counts[1]


def subdivided_face_count(mesh, max_edge_m: float, *, max_iter: int = 20) -> int:
    """Upper bound of the faces after subdivision to ``max_edge_m``, without subdividing.

    Each pass of trimesh's ``subdivide_to_size`` splits every face with an edge
    longer than ``max_edge_m`` into four with half the edges, so a face whose
    longest edge is L ends as 4**k faces, k = ceil(log2(L / max_edge_m)) (at most
    ``max_iter``).

    >>> import trimesh
    >>> square = trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
    ...                          [[0, 1, 2], [0, 2, 3]], process=False)
    >>> subdivided_face_count(square, 0.1)  # diagonal 1.41 -> 4 halvings, 4**4 each
    512
    """
    tri = np.asarray(mesh.triangles, dtype=float)
    longest = np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=2).max(axis=1)
    with np.errstate(divide="ignore"):
        k = np.ceil(np.log2(np.maximum(longest / float(max_edge_m), 1.0)))
    k = np.minimum(k, max_iter)
    return int(np.sum(4.0 ** k))


def _shrunk(origin, u, v, border_m, name: str):
    """The parallelogram (origin, u, v) shrunk by a band ``border_m`` wide on every side.

    The band is measured perpendicular to each side: a side moves inwards by
    ``border_m / sin(angle between u and v)`` along the other edge vector.
    """
    where = f"grid {name!r}" if name else "grid"
    if isinstance(border_m, bool):
        raise InputError(f"{where}: border must be a number in m, found {border_m!r}")
    try:
        b = float(border_m)
    except (TypeError, ValueError):
        raise InputError(f"{where}: border must be a number in m, found {border_m!r}") from None
    if not (b >= 0 and math.isfinite(b)):
        raise InputError(f"{where}: border must be >= 0 m, found {border_m!r}")
    if b == 0:
        return origin, u, v, 0.0
    lu, lv = float(np.linalg.norm(u)), float(np.linalg.norm(v))
    sin = float(np.linalg.norm(np.cross(u, v))) / (lu * lv)
    step = b / sin  # along each edge direction
    width_u, width_v = lu * sin, lv * sin  # distances between opposite sides
    if 2 * step >= lu * (1 - 1e-12) or 2 * step >= lv * (1 - 1e-12):
        raise InputError(f"{where}: a border of {b:g} m on every side leaves nothing of the "
                         f"{width_u:g} m x {width_v:g} m area (needs < "
                         f"{min(width_u, width_v) / 2:g} m)")
    eu, ev = u / lu, v / lv
    return (origin + step * (eu + ev), u * (1 - 2 * step / lu), v * (1 - 2 * step / lv), b)


@dataclass(frozen=True, eq=False)
class Grid:
    """A rectangular calculation grid with points at the cell centres.

    Parameters
    ----------
    origin : (3,) float
        One corner (m).
    u, v : (3,) float
        The two edge vectors from ``origin`` (m); they should be perpendicular.
    spacing_m : float or None
        Maximum point spacing; each side of the calculation area is cut into
        ``ceil(length / spacing)`` equal cells. None: EN 12464-1's automatic
        spacing of the calculation area.
    normal : (3,) float, optional
        Normal of the receiving surface; default ``u x v`` (unit).
    name : str
    border_m : float
        Width of a band left out along all four sides (m, default 0): the
        calculation area is the rectangle shrunk by ``border_m`` on every side
        (EN 12464-1: "a 0.5 m band at the walls is excluded"). The band is
        measured perpendicular to each side.

    Attributes
    ----------
    area_origin, area_u, area_v : (3,) float
        The calculation area (``origin``, ``u``, ``v`` shrunk by the border);
        :attr:`points`, :attr:`area_m2`, :attr:`spacing` and :meth:`mesh`
        refer to it. ``origin``, ``u`` and ``v`` stay as given.
    shape : (int, int)
        Cells along ``u`` and ``v``.

    Examples
    --------
    >>> g = Grid((0, 0, 0.8), (4, 0, 0), (0, 3, 0), spacing_m=0.5)
    >>> g.shape, g.points[0].tolist(), g.normal.tolist()
    ((8, 6), [0.25, 0.25, 0.8], [0.0, 0.0, 1.0])
    >>> b = Grid((0, 0, 0.8), (11, 0, 0), (0, 9, 0), border_m=0.5)  # 10 m x 8 m: p = 1 m
    >>> b.shape, b.points[0].tolist(), b.area_m2
    ((10, 8), [1.0, 1.0, 0.8], 80.0)
    """

    origin: np.ndarray
    u: np.ndarray
    v: np.ndarray
    spacing_m: float | None = None
    normal: np.ndarray | None = None
    name: str = ""
    border_m: float = 0.0
    shape: tuple[int, int] = field(init=False)
    area_origin: np.ndarray = field(init=False, repr=False)
    area_u: np.ndarray = field(init=False, repr=False)
    area_v: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        o = as_point3(self.origin, "grid origin")
        u = as_point3(self.u, "grid u")
        v = as_point3(self.v, "grid v")
        lu, lv = float(np.linalg.norm(u)), float(np.linalg.norm(v))
        if lu == 0 or lv == 0:
            raise InputError("grid edge vectors u and v must be non-zero")
        cross = np.cross(u, v)
        if np.linalg.norm(cross) < 1e-9 * lu * lv:
            raise InputError("grid edge vectors u and v must not be parallel")
        outer = (o, u, v)
        o, u, v, border = _shrunk(o, u, v, self.border_m, self.name)
        lu, lv = float(np.linalg.norm(u)), float(np.linalg.norm(v))
        if self.spacing_m is None:
            p = en12464_spacing(lu, lv)
        else:
            try:
                p = float(self.spacing_m)
            except (TypeError, ValueError):
                raise InputError(f"grid spacing must be a number in m, found "
                                 f"{self.spacing_m!r}") from None
            if not (p > 0 and math.isfinite(p)):
                raise InputError(f"grid spacing must be > 0 m, found {self.spacing_m!r}")
        nu, nv = grid_shape(lu, lv, p)
        if nu * nv > 50_000_000:
            raise InputError(f"grid of {nu} x {nv} points is too large; use a larger spacing")
        n = unit_vector(cross if self.normal is None else self.normal, "grid normal")
        for name, val in (("origin", outer[0]), ("u", outer[1]), ("v", outer[2]),
                          ("normal", n), ("border_m", border), ("area_origin", o),
                          ("area_u", u), ("area_v", v)):
            object.__setattr__(self, name, val)
        object.__setattr__(self, "shape", (nu, nv))

    @property
    def points(self) -> np.ndarray:
        """Cell centres (nu * nv, 3), u index slowest."""
        nu, nv = self.shape
        a = (np.arange(nu) + 0.5) / nu
        b = (np.arange(nv) + 0.5) / nv
        return (self.area_origin + a[:, None, None] * self.area_u
                + b[None, :, None] * self.area_v).reshape(-1, 3)

    @property
    def normals(self) -> np.ndarray:
        """The unit normal of each point, (n, 3): every point faces the grid's normal."""
        # set by __post_init__ (the given normal, or u x v)
        return np.broadcast_to(np.asarray(self.normal), (self.shape[0] * self.shape[1], 3))

    @property
    def area_m2(self) -> float:
        """Area of the calculation area (m^2), the border band excluded."""
        return float(np.linalg.norm(np.cross(self.area_u, self.area_v)))

    @property
    def weights(self) -> np.ndarray:
        """Cell areas (m^2), all equal."""
        n = self.shape[0] * self.shape[1]
        return np.full(n, self.area_m2 / n)

    @property
    def spacing(self) -> tuple[float, float]:
        """Actual spacing along u and v (m)."""
        return (float(np.linalg.norm(self.area_u)) / self.shape[0],
                float(np.linalg.norm(self.area_v)) / self.shape[1])

    location = "faces"

    def mesh(self):
        """The cells as a trimesh (two triangles per cell, cell k -> faces 2k, 2k+1)."""
        import trimesh

        nu, nv = self.shape
        a = np.arange(nu + 1) / nu
        b = np.arange(nv + 1) / nv
        verts = (self.area_origin + a[:, None, None] * self.area_u
                 + b[None, :, None] * self.area_v).reshape(-1, 3)
        i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
        v00 = (i * (nv + 1) + j).ravel()
        v10 = v00 + nv + 1
        v01 = v00 + 1
        v11 = v10 + 1
        faces = np.stack([np.stack([v00, v10, v11], 1), np.stack([v00, v11, v01], 1)],
                         axis=1).reshape(-1, 3)
        return trimesh.Trimesh(verts, faces, process=False)

    def face_values(self, lux: np.ndarray) -> np.ndarray:
        """Per-point values as the values of the two triangles of each cell (for drawing), (2 n,)."""
        return np.repeat(np.asarray(lux, dtype=float), 2)

    @property
    def corners(self) -> np.ndarray:
        """(4, 3) corners of the calculation area (m), in order round its edge."""
        o, u, v = self.area_origin, self.area_u, self.area_v
        return np.array([o, o + u, o + u + v, o + v])


def _plane_normal(g: Grid) -> np.ndarray:
    """Unit normal of a grid's calculation area, u x v (its ``normal`` may be tilted)."""
    n = np.cross(g.area_u, g.area_v)
    return n / np.linalg.norm(n)


def same_plane(a: Grid, b: Grid) -> bool:
    """True when grid ``b``'s calculation area lies in ``a``'s plane and both receive
    light on the same side (their normals agree).

    >>> a = Grid((0, 0, 0.8), (4, 0, 0), (0, 4, 0))
    >>> same_plane(a, Grid((5, 0, 0.8), (0, 2, 0), (-1, 0, 0))), same_plane(a, Grid(
    ...     (5, 0, 0.8), (-1, 0, 0), (0, 2, 0)))
    (True, False)
    """
    tol = 1e-9 * max(1.0, float(np.abs(np.vstack([a.corners, b.corners])).max()))
    n = _plane_normal(a)
    return bool(np.asarray(a.normal) @ np.asarray(b.normal) > 1 - 1e-9
                and abs(float(n @ _plane_normal(b))) > 1 - 1e-9
                and abs(float((b.area_origin - a.area_origin) @ n)) <= tol)


def grids_overlap(a: Grid, b: Grid) -> bool:
    """True when two grids' calculation areas share some area: they face the same
    way in one plane and their parallelograms overlap by more than an edge
    (separating-axis test; grids that only touch along an edge do not overlap).

    >>> a = Grid((0, 0, 0.8), (8, 0, 0), (0, 4, 0))
    >>> grids_overlap(a, Grid((4, 4, 0.8), (4, 0, 0), (0, 4, 0)))   # an L: they touch
    False
    >>> grids_overlap(a, Grid((7, 3, 0.8), (2, 0, 0), (0, 2, 0)))
    True
    """
    if not same_plane(a, b):
        return False
    tol = 1e-9 * max(float(np.ptp(np.vstack([a.corners, b.corners]), axis=0).max()), 1e-300)
    e1 = a.area_u / np.linalg.norm(a.area_u)
    e2 = np.cross(_plane_normal(a), e1)
    pa, pb = a.corners @ np.c_[e1, e2], b.corners @ np.c_[e1, e2]
    for poly in (pa, pb):
        edges = np.roll(poly, -1, axis=0) - poly
        for axis in np.c_[-edges[:, 1], edges[:, 0]]:
            ia, ib = pa @ axis, pb @ axis
            gap = tol * float(np.linalg.norm(axis))
            if ia.max() <= ib.min() + gap or ib.max() <= ia.min() + gap:
                return False
    return True


def resolved_max_edge(mesh, max_edge_m: float | None) -> float:
    """The edge length a mesh surface is subdivided to (m; ``inf``: not subdivided).

    None: :func:`mesh_spacing`; else a number > 0 (``math.inf`` allowed).

    >>> resolved_max_edge(None, 0.25), resolved_max_edge(None, float("inf"))
    (0.25, inf)
    """
    if max_edge_m is None:
        return mesh_spacing(mesh)
    try:
        e = float(max_edge_m)
    except (TypeError, ValueError):
        raise InputError(f"max_edge must be a number in m, found {max_edge_m!r}") from None
    if not e > 0:
        raise InputError(f"max_edge must be > 0 m, found {max_edge_m!r}")
    return e


@dataclass(frozen=True, eq=False)
class MeshSurface:
    """The faces or vertices of a mesh as a calculation surface.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    at : {"faces", "vertices"}
        Evaluate at face centroids (weights: face areas) or at vertices
        (weights: a third of the adjacent faces' areas).
    max_edge_m : float or None
        Subdivide the mesh first until no edge is longer than this (m). None
        (default): :func:`mesh_spacing`, EN 12464-1's automatic spacing as grids
        have; ``math.inf``: the mesh as given, one point per face (or vertex).
    flip : bool
        Use the opposite normals (e.g. a room mesh whose normals point out).
    name : str

    Attributes
    ----------
    source_face : (n_faces,) int
        The face of the given mesh each face (after subdivision) lies in.
    """

    mesh: Any
    at: str = "faces"
    max_edge_m: float | None = None
    flip: bool = False
    name: str = ""
    source_face: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        import trimesh

        if not isinstance(self.mesh, trimesh.Trimesh):
            raise InputError(f"mesh must be a trimesh.Trimesh, found {type(self.mesh).__name__}")
        if self.at not in LOCATIONS:
            raise InputError(f"at must be one of {', '.join(LOCATIONS)}; found {self.at!r}")
        if len(self.mesh.faces) == 0:
            raise InputError(f"mesh surface {self.name!r} has no faces")
        check_mesh(self.mesh, f"mesh surface {self.name!r}")
        m = self.mesh
        source = np.arange(len(m.faces))
        e = resolved_max_edge(m, self.max_edge_m)
        if math.isfinite(e):
            v, f, source = trimesh.remesh.subdivide_to_size(m.vertices, m.faces, max_edge=e,
                                                           max_iter=20, return_index=True)
            m = trimesh.Trimesh(v, f, process=False)
        object.__setattr__(self, "source_face", np.asarray(source, dtype=np.int64))
        if self.flip:
            m = trimesh.Trimesh(m.vertices, m.faces[:, ::-1], process=False)
        object.__setattr__(self, "mesh", m)

    @property
    def location(self) -> str:
        """Where the points are: ``"faces"`` (face centres) or ``"vertices"``."""
        return self.at

    @property
    def points(self) -> np.ndarray:
        """The calculation points, (n, 3) in m: the (subdivided) mesh's face centres or vertices."""
        m = self.mesh
        return np.asarray(m.triangles_center if self.at == "faces" else m.vertices, dtype=float)

    @property
    def normals(self) -> np.ndarray:
        """The unit normal at each point, (n, 3): the face normals, or the vertex normals."""
        m = self.mesh
        return np.asarray(m.face_normals if self.at == "faces" else m.vertex_normals,
                          dtype=float)

    @property
    def weights(self) -> np.ndarray:
        """The area each point stands for (m^2), (n,): a face's area, or a third of the areas of the faces around a vertex."""
        m = self.mesh
        if self.at == "faces":
            return np.asarray(m.area_faces, dtype=float)
        w = np.zeros(len(m.vertices))
        np.add.at(w, m.faces.ravel(), np.repeat(m.area_faces / 3.0, 3))
        return w

    @property
    def area_m2(self) -> float:
        """The mesh's total area (m^2)."""
        return float(self.mesh.area)

    def face_values(self, lux: np.ndarray) -> np.ndarray:
        """Per-point values as per-face values (vertices: the mean of each face's three), (n_faces,)."""
        lux = np.asarray(lux, dtype=float)
        return lux if self.at == "faces" else lux[self.mesh.faces].mean(axis=1)

    def point_values(self, face_vals) -> np.ndarray:
        """Per-face values of the mesh at the surface's points (vertices: area-weighted mean).

        >>> import trimesh
        >>> s = MeshSurface(trimesh.creation.box(), at="vertices", max_edge_m=math.inf)
        >>> s.point_values(np.full(12, 0.5))[:2].tolist()
        [0.5, 0.5]
        """
        fv = np.asarray(face_vals, dtype=float)
        return fv if self.at == "faces" else _vertex_values(self.mesh, fv)


@dataclass(frozen=True)
class SurfaceStats:
    """Illuminance statistics of one calculation surface (lux, area-weighted mean)."""

    name: str
    area_m2: float
    points: int
    e_min_lx: float
    e_avg_lx: float
    e_max_lx: float
    u0: float
    ud: float

    def as_dict(self) -> dict:
        """The statistics as a JSON-ready dict (lx, m^2, ratios), as ``--json`` prints them."""
        return {"name": self.name, "area_m2": self.area_m2, "points": self.points,
                "e_min_lx": self.e_min_lx, "e_avg_lx": self.e_avg_lx,
                "e_max_lx": self.e_max_lx, "u0": self.u0, "ud": self.ud}


def surface_stats(lux, weights=None, *, name: str = "", area_m2: float | None = None
                  ) -> SurfaceStats:
    """E_min, area-weighted E_avg, E_max, U0 = E_min/E_avg and Ud = E_min/E_max.

    Uniformities are NaN when the denominator is zero.

    >>> s = surface_stats([100.0, 300.0], [3.0, 1.0])
    >>> s.e_avg_lx, s.u0, s.ud
    (150.0, 0.6666666666666666, 0.3333333333333333)
    """
    e = np.asarray(lux, dtype=float).ravel()
    if e.size == 0:
        raise InputError("no points to take statistics of")
    w = np.ones_like(e) if weights is None else np.asarray(weights, dtype=float).ravel()
    if w.shape != e.shape:
        raise InputError(f"weights must have one value per point ({e.size}), found {w.size}")
    total = float(w.sum())
    avg = float((e * w).sum() / total) if total > 0 else float(e.mean())
    lo, hi = float(e.min()), float(e.max())
    u0 = lo / avg if avg > 0 else math.nan
    ud = lo / hi if hi > 0 else math.nan
    return SurfaceStats(name, float(total if area_m2 is None else area_m2), int(e.size), lo,
                        avg, hi, u0, ud)


def _vertex_values(mesh, face_vals: np.ndarray) -> np.ndarray:
    """Area-weighted mean of the adjacent faces' values at each vertex."""
    w = np.repeat(mesh.area_faces, 3)
    num = np.zeros(len(mesh.vertices))
    den = np.zeros(len(mesh.vertices))
    np.add.at(num, mesh.faces.ravel(), np.repeat(face_vals, 3) * w)
    np.add.at(den, mesh.faces.ravel(), w)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, num / np.where(den > 0, den, 1), 0.0)


class _SurfaceParts:
    """One surface's mesh and its point and cell values, made when asked.

    The writers go over the surfaces once per section of the file and the parts
    share one slot for the mesh and values made last, so one surface's arrays
    are held at a time (a large scene is never concatenated).
    """

    def __init__(self, surf, columns, slot: dict):
        self.surf = surf
        self.columns = columns  # one (n_points,) array per data array
        self.slot = slot

    def _held(self, key, make):
        slot = self.slot
        if slot.get("owner") is not self:
            large = slot.get("faces", 0) > _COLLECT_FACES
            slot.clear()
            if large:  # trimesh meshes hold reference cycles: free the last one's caches now
                gc.collect()
            slot["owner"] = self
        if key not in slot:
            slot[key] = make()
        return slot[key]

    def mesh(self):
        surf = self.surf
        mesh = self._held("mesh", surf.mesh if callable(surf.mesh) else lambda: surf.mesh)
        self.slot["faces"] = len(mesh.faces)
        return mesh

    def sizes(self) -> tuple[int, int]:
        mesh = self.mesh()
        return len(mesh.vertices), len(mesh.faces)

    def values(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Per-vertex and per-face values of data array ``k``."""
        def make():
            lux = np.asarray(self.columns[k], dtype=float)
            fv = self.surf.face_values(lux)
            vv = lux if self.surf.location == "vertices" else _vertex_values(self.mesh(), fv)
            return vv, fv
        return self._held(("values", k), make)


#: Surfaces of more faces than this have their mesh's memory collected once the
#: writer moves on (a handful of collections per file; small surfaces need none).
_COLLECT_FACES = 10_000


def _parts(surfaces, values, extra) -> list[_SurfaceParts]:
    arrays = [values, *(extra or {}).values()]
    slot: dict = {}
    return [_SurfaceParts(surf, [a[k] for a in arrays], slot) for k, surf in enumerate(surfaces)]


#: Rows formatted per chunk by the streaming writers (memory O(chunk), not O(file)).
_CHUNK_ROWS = 100_000

#: Upper bounds of the bytes one row takes in the text outputs (numbers as %.9g take
#: at most 16 characters: "-1.23456789e-100").
_NUMBER_BYTES = 17


def csv_bytes(n_points: int, name: str = "", *, values: int = 1) -> int:
    """Upper bound of the bytes :func:`write_points_csv` writes for ``n_points`` rows.

    ``values``: value columns per row (1, or 3 for total, direct and indirect).

    >>> csv_bytes(10, "desk")
    1270
    """
    return int(n_points) * ((6 + int(values)) * _NUMBER_BYTES + len(name) + 4)


def mesh_output_bytes(n_vertices: int, n_faces: int, *, fields: int = 1) -> int:
    """Upper bound of the bytes :func:`write_surfaces` writes (VTK or PLY).

    ``fields``: data arrays besides the surface id (1, or 1 + the ``extra`` ones).

    >>> mesh_output_bytes(4, 2)
    746
    """
    index = len(str(max(int(n_vertices), 1))) + 1
    k = int(fields)
    return (int(n_vertices) * (3 + k) * _NUMBER_BYTES
            + int(n_faces) * (2 + 3 * index + k * _NUMBER_BYTES + 12) + 300 + 100 * k)


def _write_stream(path, pieces) -> Path:
    """Write an iterable of text pieces to ``path`` atomically, fsync'ed, one piece at a time."""
    import os

    with atomic_output(path) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            for piece in pieces:
                fh.write(piece)
            fh.flush()
            os.fsync(fh.fileno())
    return Path(path)


def _rows(fmt: str, columns) -> Iterator[str]:
    """Text of the rows ``fmt % row`` of equal-length columns, ``_CHUNK_ROWS`` at a time."""
    cols = [np.asarray(c) for c in columns]
    n = len(cols[0])
    for start in range(0, n, _CHUNK_ROWS):
        stop = min(n, start + _CHUNK_ROWS)
        # float64 holds every index exactly ("%d" % 5.0 is "5")
        block = np.column_stack([c[start:stop] for c in cols]).astype(float)
        yield (fmt * (stop - start)) % tuple(block.ravel().tolist())


def write_points_csv(path, blocks, *, value_name: str = "lux", surface_column: bool = True
                     ) -> Path:
    """Write ``x,y,z,nx,ny,nz,VALUE[,surface]`` rows atomically, streamed in chunks.

    Parameters
    ----------
    path : str or Path
    blocks : iterable of tuple
        One ``(name, points, normals, values)`` per surface: points (n, 3) in m,
        normals (n, 3) or (3,); ``name`` fills the surface column (quoted, ``"``
        replaced by ``'``). ``values`` is (n,), or (k, n) for k value columns.
    value_name : str or sequence of str
        Header of the value column(s) (``lux`` or ``fc``; e.g. ``("lux",
        "direct_lux", "indirect_lux")``).
    surface_column : bool
        Write the surface name column (scene results) or not (points given by hand).

    Returns
    -------
    Path
        The file written.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "e.csv"
    >>> _ = write_points_csv(out, [("desk", [[0, 0, 1]], [0, 0, 1], [250.0])])
    >>> out.read_text().splitlines()
    ['x,y,z,nx,ny,nz,lux,surface', '0,0,1,0,0,1,250,"desk"']
    """
    names = [value_name] if isinstance(value_name, str) else list(value_name)

    def pieces():
        yield "x,y,z,nx,ny,nz," + ",".join(names) + (",surface" if surface_column else "") \
            + "\n"
        for name, pts, nrm, vals in blocks:
            pts = np.asarray(pts, dtype=float).reshape(-1, 3)
            nrm = np.broadcast_to(np.asarray(nrm, dtype=float), pts.shape)
            cols = np.asarray(vals, dtype=float).reshape(len(names), -1)
            tail = ',"' + str(name).replace('"', "'").replace("%", "%%") + '"' \
                if surface_column else ""
            fmt = ",".join(["%.9g"] * (6 + len(names))) + tail + "\n"
            yield from _rows(fmt, [*pts.T, *nrm.T, *cols])

    return _write_stream(path, pieces())


def write_surfaces(path, surfaces, values, *, unit: str = "lx", extra=None) -> Path:
    """Write surfaces' meshes with illuminance as point and cell data (.vtk or .ply).

    Parameters
    ----------
    path : str or Path
        ``.vtk`` (legacy ASCII POLYDATA) or ``.ply`` (ASCII). Written atomically.
    surfaces : sequence of Grid or MeshSurface
    values : sequence of (n_points,) float
        Illuminance per surface point (in ``unit``).
    unit : str
        Used in the array names (``illuminance_lx``).
    extra : dict of str -> sequence of (n_points,) float, optional
        More data arrays by name (e.g. ``direct_illuminance_lx``,
        ``luminance_cd_m2``), one array per surface like ``values``; written
        after ``illuminance_<unit>`` as point and cell data.
    """
    p = Path(path)
    ext = p.suffix.lower()
    if ext not in (".vtk", ".ply"):
        raise InputError(f"{p}: output must be .vtk or .ply, found {ext or 'no extension'!r}")
    parts = _parts(surfaces, values, extra)
    names = [f"illuminance_{unit}", *(extra or {})]
    sizes = [part.sizes() for part in parts]
    n_v, n_f = sum(n for n, _ in sizes), sum(m for _, m in sizes)
    offsets = np.cumsum([0] + [n for n, _ in sizes])

    def header(*lines: str) -> str:
        return "".join(line + "\n" for line in lines)

    def faces(k: int, part: _SurfaceParts) -> np.ndarray:
        return np.asarray(part.mesh().faces, dtype=np.int64) + offsets[k]

    def vtk():
        yield header("# vtk DataFile Version 3.0", f"luxkit illuminance ({unit})", "ASCII",
                     "DATASET POLYDATA", f"POINTS {n_v} double")
        for part in parts:
            yield from _rows("%.9g %.9g %.9g\n", np.asarray(part.mesh().vertices, float).T)
        yield header(f"POLYGONS {n_f} {4 * n_f}")
        for k, part in enumerate(parts):
            yield from _rows("3 %d %d %d\n", faces(k, part).T)
        for section, n, side in (("POINT_DATA", n_v, 0), ("CELL_DATA", n_f, 1)):
            yield header(f"{section} {n}")
            for j, name in enumerate(names):
                yield header(f"SCALARS {name} double 1", "LOOKUP_TABLE default")
                for part in parts:
                    yield from _rows("%.9g\n", [part.values(j)[side]])
        yield header("SCALARS surface int 1", "LOOKUP_TABLE default")
        for k, (_, m) in enumerate(sizes):
            yield from _rows("%d\n", [np.full(m, k)])

    def ply():
        props = [f"property double {name}" for name in names]
        yield header("ply", "format ascii 1.0", f"comment luxkit illuminance ({unit})",
                     f"element vertex {n_v}", "property double x", "property double y",
                     "property double z", *props, f"element face {n_f}",
                     "property list uchar int vertex_indices", *props,
                     "property int surface", "end_header")
        k = len(names)
        for part in parts:
            cols = [part.values(j)[0] for j in range(k)]
            yield from _rows("%.9g %.9g %.9g" + " %.9g" * k + "\n",
                             [*np.asarray(part.mesh().vertices, float).T, *cols])
        for i, part in enumerate(parts):
            cols = [part.values(j)[1] for j in range(k)]
            yield from _rows("3 %d %d %d" + " %.9g" * k + " %d\n",
                             [*faces(i, part).T, *cols, np.full(sizes[i][1], i)])

    return _write_stream(p, vtk() if ext == ".vtk" else ply())


