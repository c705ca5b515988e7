"""Rooms from dimensions: a floor outline and a height, turned into one inward mesh.

A :class:`Room` is a prism: its floor is a simple polygon (the corners in plan, any
winding, taken counter-clockwise seen from above), its ceiling the same polygon
``height_m`` higher. :meth:`Room.mesh` builds the floor, the walls and the ceiling as
one trimesh whose every face normal points *into* the room by construction (no
mesh file to get inside out), and labels each face: ceiling, walls or floor
(:data:`~luxkit.scene.ORIENTATIONS` order) and, for a wall face, the wall it belongs
to. Wall ``k`` (from 1) runs from corner ``k`` to corner ``k + 1`` (the last back to
the first), counter-clockwise seen from above; a room from ``size = [L, W, H]`` has
the corners (x0, y0), (x0 + L, y0), (x0 + L, y0 + W), (x0, y0 + W), so wall 1 lies
along y = y0 and wall 2 along x = x0 + L.

An :class:`Opening` (window, door) is a rectangle cut out of one wall: its left edge
``offset_m`` along the wall from the wall's first corner, its sill ``sill_m`` above
the floor, ``width_m`` x ``height_m``. It is an open hole: light through it leaves
the room (no glass is modelled). The wall around the openings is cut into the
rectangles between the openings' edges, so the mesh has no gaps and no overlaps.

The floor is triangulated by ear clipping (a simple polygon of n corners gives
n - 2 triangles), the ceiling is the floor turned over.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

#: Face labels of :meth:`Room.mesh` (as :func:`~luxkit.scene.face_orientation`).
CEILING, WALLS, FLOOR = 0, 1, 2

#: Corners closer than this (m) are one corner; a wall shorter than it is refused.
MIN_WALL_M = 1e-6


def signed_area_m2(corners) -> float:
    """Signed area of a polygon (m^2): positive when the corners run counter-clockwise.

    >>> signed_area_m2([(0, 0), (2, 0), (2, 1), (0, 1)])
    2.0
    """
    p = np.asarray(corners, dtype=float)
    x, y = p[:, 0], p[:, 1]
    return float(0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _segments_cross(a, b, c, d) -> bool:
    """True when the segments ab and cd cross or touch (not sharing an end corner)."""
    def orient(p, q, r):
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])

    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    if (o1 > 0) != (o2 > 0) and (o3 > 0) != (o4 > 0) and 0 not in (o1, o2, o3, o4):
        return True

    def on(p, q, r, o):
        return o == 0 and min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and \
            min(p[1], q[1]) <= r[1] <= max(p[1], q[1])

    return on(a, b, c, o1) or on(a, b, d, o2) or on(c, d, a, o3) or on(c, d, b, o4)


def simple_polygon(corners, what: str = "room") -> np.ndarray:
    """The corners as an (n, 2) array, counter-clockwise, or an InputError when they do
    not make a simple polygon (fewer than 3 corners, a zero-length wall, no area,
    walls that cross)."""
    p = np.asarray(corners, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or len(p) < 3:
        raise InputError(f"{what}: expected at least 3 corners [x, y], found {len(p)}")
    lengths = np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1)
    if np.any(lengths < MIN_WALL_M):
        k = int(np.argmin(lengths))
        raise InputError(f"{what}: corners {k + 1} and {(k + 1) % len(p) + 1} are the same "
                         f"point {p[k].tolist()}")
    area = signed_area_m2(p)
    if abs(area) < MIN_WALL_M ** 2:
        raise InputError(f"{what}: the corners enclose no area")
    n = len(p)
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue  # neighbouring walls share a corner
            if _segments_cross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]):
                raise InputError(f"{what}: walls {i + 1} and {j + 1} cross; the corners must "
                                 "go round the room once")
    return p if area > 0 else p[::-1].copy()


def triangulate(polygon: np.ndarray) -> np.ndarray:
    """Ear-clipping triangles (k, 3) of corner indices of a counter-clockwise simple
    polygon; each triangle is counter-clockwise.

    >>> triangulate(np.array([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)])).shape
    (4, 3)
    """
    p = np.asarray(polygon, dtype=float)
    idx = list(range(len(p)))
    out: list[tuple] = []

    def cross(a, b, c):
        return (p[b, 0] - p[a, 0]) * (p[c, 1] - p[a, 1]) - (p[b, 1] - p[a, 1]) * (p[c, 0] - p[a, 0])

    def inside(q, a, b, c):
        return cross(a, b, q) >= 0 and cross(b, c, q) >= 0 and cross(c, a, q) >= 0

    guard = 0
    while len(idx) > 3:
        n = len(idx)
        for k in range(n):
            a, b, c = idx[k - 1], idx[k], idx[(k + 1) % n]
            if cross(a, b, c) <= 0:
                continue  # a reflex (or straight) corner is no ear
            if any(inside(q, a, b, c) for q in idx if q not in (a, b, c)
                   and not np.array_equal(p[q], p[a]) and not np.array_equal(p[q], p[c])):
                continue
            out.append((a, b, c))
            del idx[k]
            break
        else:  # only straight corners left: drop one (no area is lost)
            guard += 1
            if guard > len(p):
                raise InputError("room: the floor outline cannot be triangulated")
            del idx[next(k for k in range(len(idx))
                         if cross(idx[k - 1], idx[k], idx[(k + 1) % len(idx)]) == 0)]
    if cross(*idx) > 0:
        out.append((idx[0], idx[1], idx[2]))
    return np.array(out, dtype=np.int64).reshape(-1, 3)


def inside_polygon(points_xy, polygon) -> np.ndarray:
    """Per point: True when it lies strictly inside the polygon (even-odd rule), (n,)."""
    q = np.asarray(points_xy, dtype=float).reshape(-1, 2)
    p = np.asarray(polygon, dtype=float)
    x, y = q[:, 0:1], q[:, 1:2]
    x0, y0 = p[:, 0][None, :], p[:, 1][None, :]
    x1, y1 = np.roll(p[:, 0], -1)[None, :], np.roll(p[:, 1], -1)[None, :]
    straddles = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return (np.count_nonzero(straddles & (x < x_cross), axis=1) % 2) == 1


def distance_to_walls_m(points_xy, polygon) -> np.ndarray:
    """Per point: the distance in plan to the nearest wall (polygon edge), (n,)."""
    q = np.asarray(points_xy, dtype=float).reshape(-1, 2)
    a = np.asarray(polygon, dtype=float)
    b = np.roll(a, -1, axis=0)
    ab = b - a
    t = np.clip(np.einsum("pkj,kj->pk", q[:, None, :] - a[None], ab) / np.sum(ab * ab, axis=1),
                0.0, 1.0)
    nearest = a[None] + t[..., None] * ab[None]
    return np.linalg.norm(q[:, None, :] - nearest, axis=2).min(axis=1)


@dataclass(frozen=True)
class Opening:
    """A window or door: a rectangle cut out of wall ``wall`` (from 1).

    ``offset_m`` along the wall from its first corner to the opening's near edge,
    ``sill_m`` above the floor, ``width_m`` x ``height_m``; ``kind`` is a label
    ("window", "door").
    """

    wall: int
    offset_m: float
    sill_m: float
    width_m: float
    height_m: float
    kind: str = "window"


@dataclass(frozen=True, eq=False)
class Room:
    """A prism room: floor outline ``corners`` (m, counter-clockwise after
    :func:`simple_polygon`), floor at ``floor_z_m``, ``height_m`` high.

    ``reflectance`` gives ceiling, walls and floor (0..1; :attr:`face_reflectance`
    per face of :meth:`mesh`). ``openings`` are cut into their walls.

    Examples
    --------
    >>> room = Room("office", [(0, 0), (6, 0), (6, 4), (0, 4)], 2.8)
    >>> mesh, part, wall = room.mesh()
    >>> len(mesh.faces), np.bincount(part).tolist(), round(float(mesh.area), 6)
    (12, [2, 8, 2], 104.0)
    """

    name: str
    corners: np.ndarray
    height_m: float
    floor_z_m: float = 0.0
    reflectance: dict = field(default_factory=dict)
    openings: tuple = ()

    def __post_init__(self):
        where = f"room {self.name!r}"
        object.__setattr__(self, "corners", simple_polygon(self.corners, where))
        if not (math.isfinite(self.height_m) and self.height_m > 0):
            raise InputError(f"{where}: expected a height > 0 m, found {self.height_m!r}")
        for o in self.openings:
            self._check_opening(o)
        for k, a in enumerate(self.openings):
            for b in self.openings[k + 1:]:
                if a.wall == b.wall and _overlap(a, b):
                    raise InputError(f"{where}: two openings overlap on wall {a.wall}")

    @property
    def n_walls(self) -> int:
        return len(self.corners)

    def wall_ends(self, wall: int) -> tuple[np.ndarray, np.ndarray]:
        """(start, end) corners of wall ``wall`` (from 1), in plan."""
        return self.corners[wall - 1], self.corners[wall % self.n_walls]

    def wall_length_m(self, wall: int) -> float:
        a, b = self.wall_ends(wall)
        return float(np.linalg.norm(b - a))

    def _check_opening(self, o: Opening) -> None:
        where = f"room {self.name!r}: opening on wall {o.wall}"
        if not (isinstance(o.wall, int) and 1 <= o.wall <= self.n_walls):
            raise InputError(f"room {self.name!r}: opening on wall {o.wall!r}, but the room has "
                             f"walls 1 to {self.n_walls}")
        length = self.wall_length_m(o.wall)
        if not (o.width_m > 0 and o.height_m > 0):
            raise InputError(f"{where}: expected a width and height > 0 m, found "
                             f"{o.width_m:g} x {o.height_m:g}")
        if o.offset_m < 0 or o.offset_m + o.width_m > length * (1 + 1e-12):
            raise InputError(f"{where}: {o.offset_m:g} m to {o.offset_m + o.width_m:g} m along "
                             f"it, but the wall is {length:g} m long")
        if o.sill_m < 0 or o.sill_m + o.height_m > self.height_m * (1 + 1e-12):
            raise InputError(f"{where}: {o.sill_m:g} m to {o.sill_m + o.height_m:g} m high, but "
                             f"the room is {self.height_m:g} m high")

    @property
    def floor_area_m2(self) -> float:
        return signed_area_m2(self.corners)

    @property
    def is_rectangle(self) -> bool:
        """Four corners at right angles (the work plane is then one rectangular grid)."""
        if self.n_walls != 4:
            return False
        e = np.roll(self.corners, -1, axis=0) - self.corners
        dots = np.einsum("ij,ij->i", e, np.roll(e, -1, axis=0))
        return bool(np.all(np.abs(dots) <= 1e-12 * np.sum(e * e, axis=1)))

    def mesh(self):
        """(trimesh.Trimesh, part (f,) int, wall (f,) int): the room's floor, walls and
        ceiling, every normal into the room; ``part`` :data:`CEILING` / :data:`WALLS` /
        :data:`FLOOR` per face, ``wall`` the wall number (from 1; 0 off the walls)."""
        import trimesh

        z0, z1 = self.floor_z_m, self.floor_z_m + self.height_m
        tri = triangulate(self.corners)
        c = self.corners
        floor_v = np.c_[c, np.full(len(c), z0)]
        ceil_v = np.c_[c, np.full(len(c), z1)]
        verts = [floor_v, ceil_v]
        faces = [tri, tri[:, ::-1] + len(c)]           # up, and turned over: down
        part = [np.full(len(tri), FLOOR), np.full(len(tri), CEILING)]
        wall = [np.zeros(len(tri), int), np.zeros(len(tri), int)]
        base = 2 * len(c)
        for k in range(1, self.n_walls + 1):
            v, f = self._wall_quads(k)
            verts.append(v)
            faces.append(f + base)
            base += len(v)
            part.append(np.full(len(f), WALLS))
            wall.append(np.full(len(f), k))
        mesh = trimesh.Trimesh(np.vstack(verts), np.vstack(faces), process=False)
        return mesh, np.concatenate(part), np.concatenate(wall)

    def _wall_quads(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Vertices and faces of wall ``k``: the rectangles between its openings' edges,
        each two triangles whose normal is the wall's inward normal."""
        a, b = self.wall_ends(k)
        length = self.wall_length_m(k)
        d = np.append((b - a) / length, 0.0)
        up = np.array([0.0, 0.0, 1.0])
        holes = [o for o in self.openings if o.wall == k]
        s_cuts = np.unique(np.clip([0.0, length, *(o.offset_m for o in holes),
                                    *(o.offset_m + o.width_m for o in holes)], 0.0, length))
        z_cuts = np.unique(np.clip([0.0, self.height_m, *(o.sill_m for o in holes),
                                    *(o.sill_m + o.height_m for o in holes)], 0.0,
                                   self.height_m))
        origin = np.array([a[0], a[1], self.floor_z_m])
        verts: list = []
        faces: list = []
        for s0, s1 in zip(s_cuts[:-1], s_cuts[1:]):
            for h0, h1 in zip(z_cuts[:-1], z_cuts[1:]):
                sm, hm = 0.5 * (s0 + s1), 0.5 * (h0 + h1)
                if any(o.offset_m < sm < o.offset_m + o.width_m and o.sill_m < hm
                       < o.sill_m + o.height_m for o in holes):
                    continue  # inside an opening
                p0 = origin + s0 * d + h0 * up
                u, v = (h1 - h0) * up, (s1 - s0) * d     # up x along = the inward normal
                n = len(verts)
                verts.extend([p0, p0 + u, p0 + u + v, p0 + v])
                faces.extend([(n, n + 1, n + 2), (n, n + 2, n + 3)])
        return np.array(verts, dtype=float).reshape(-1, 3), \
            np.array(faces, dtype=np.int64).reshape(-1, 3)

    def face_reflectance(self, part: np.ndarray) -> np.ndarray:
        """Per face of :meth:`mesh` (its ``part`` labels): the reflectance of its place."""
        values = [self.reflectance.get(key, 0.0) for key in ("ceiling", "walls", "floor")]
        return np.asarray(values, dtype=float)[part]

    def contains(self, points) -> np.ndarray:
        """Per point (n, 3): True when it lies strictly inside the room's volume."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        z = p[:, 2]
        return inside_polygon(p[:, :2], self.corners) & (z > self.floor_z_m) & \
            (z < self.floor_z_m + self.height_m)


def _overlap(a: Opening, b: Opening) -> bool:
    return (a.offset_m < b.offset_m + b.width_m and b.offset_m < a.offset_m + a.width_m
            and a.sill_m < b.sill_m + b.height_m and b.sill_m < a.sill_m + a.height_m)
