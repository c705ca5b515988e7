"""The ``[[room]]``, ``[[box]]`` and ``[[cylinder]]`` tables, and the surfaces that know
the room: each table becomes a mesh of the scene (so shadows, interreflections and
pictures treat it as any ``[[mesh]]``), a room keeps its faces' places (ceiling, walls,
floor, which wall) for the surfaces over and of it, and the solid objects mark the
calculation points inside them.

Scene file keys (lengths in m, angles in degrees)::

    [[room]]
    name = "office"
    size = [6.0, 4.0, 2.8]              # L (along x), W (along y), H; or
    # corners = [[0, 0], [8, 0], [8, 4], [4, 4], [4, 8], [0, 8]]   # the floor outline
    # height = 3.0                      # with corners
    origin = [0.0, 0.0, 0.0]            # optional, with size: the floor corner (x, y, z)
    # floor_z = 0.0                     # optional, with corners: the floor's height
    reflectance = { ceiling = 0.7, walls = 0.5, floor = 0.2 }   # or one number
    casts_shadows = true                # optional (a reflecting room must)

    [[room.opening]]                    # a window or door cut out of a wall
    wall = 1                            # wall k runs from corner k to corner k + 1
    position = [1.5, 0.9]               # along the wall from its first corner; sill
    size = [3.0, 1.3]                   # width, height
    kind = "window"                     # optional label: "window" or "door"

    [[box]]                             # furniture, racks, columns
    name = "desk"
    position = [3.0, 2.0, 0.0]          # the centre of its base
    size = [1.6, 0.8, 0.75]             # along its own x, y, z
    rotation_deg = 0.0                  # optional: turned about the vertical
    reflectance = 0.4                   # optional (none: it absorbs)
    casts_shadows = true                # optional
    solid = true                        # optional: grid points inside it are left out
    array = { count = [4, 1], spacing = [2.5, 0.0] }   # optional copies along +x, +y

    [[cylinder]]                        # vertical: a round column, a tank
    name = "column"
    position = [4.0, 4.0, 0.0]          # the centre of its base
    radius = 0.2
    height = 3.0
    sections = 32                       # optional: sides of the prism drawn

Surfaces that know the room (``[[surface]]``)::

    [[surface]]
    name = "work plane"
    over = "office"                     # a grid over the room's floor outline
    height = 0.8                        # optional, m above its floor (default 0.8)
    border = 0.5                        # optional (default 0.5 m, EN 12464-1's band)
    spacing = "auto"                    # optional: EN 12464-1's, or a number (m)
    keep_inside = false                 # optional: count points inside objects too

    [[surface]]
    name = "walls"
    room = "office"                     # the room's own faces:
    part = "walls"                      # "walls", "ceiling" or "floor"
    wall = 1                            # optional, with part = "walls": one wall
    max_edge = "auto"                   # optional, as mesh surfaces

A room that is a rectangle gets one :class:`~luxkit.surfaces.Grid` over its floor
(the grid a hand-written ``grid = {...}`` would give). Any other outline gets a grid
over its bounding rectangle whose cells outside the outline, or nearer a wall than
``border``, are no part of the surface (:attr:`SceneSurface.outside`): computed and
written to ``--csv``/``--out`` like the rest, left out of every statistic and area.

Solid objects: every box and cylinder (unless ``solid = false``) and every ``[[mesh]]``
that is closed and faces outwards (unless its ``solid = false``). A calculation
point inside one (tested :data:`INSIDE_STEP_M` along the surface's normal: a floor
grid's points under a rack's base are inside the rack, a desk-top grid on the desk's
top is not, the ceiling's points on a column's top are inside it) is left out of its
surface's statistics
(:attr:`SceneSurface.inside`; the results and ``--json`` count them), unless the
surface says ``keep_inside = true`` (then a warning says they count).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..errors import InputError
from ..surfaces import Grid, MeshSurface
from ._tables import (check_keys, fmt_value, grid_offsets, read_array, read_flag,
                      read_number, read_numbers, read_string)
from .model import Scene
from .objects import Box, Cylinder, is_closed_outward, mesh_contains
from .rooms import CEILING, FLOOR, WALLS, Opening, Room, distance_to_walls_m, inside_polygon

ROOM_KEYS = {"name", "size", "origin", "corners", "height", "floor_z", "reflectance",
             "opening", "casts_shadows"}
OPENING_KEYS = {"wall", "position", "size", "kind"}
OBJECT_KEYS = {"name", "position", "reflectance", "casts_shadows", "solid", "array"}
BOX_KEYS = OBJECT_KEYS | {"size", "rotation_deg"}
CYLINDER_KEYS = OBJECT_KEYS | {"radius", "height", "sections"}

#: The ``part`` of a room surface, and the face label it takes.
PARTS = {"ceiling": CEILING, "walls": WALLS, "floor": FLOOR}

#: Height (m) of a work plane ``over`` a room unless it says (EN 12464-1 leaves the
#: task's height to the design; 0.8 m is the usual desk height of the programs).
WORK_PLANE_HEIGHT_M = 0.8

#: Border band (m) of a work plane ``over`` a room unless it says: EN 12464-1's 0.5 m.
WORK_PLANE_BORDER_M = 0.5

#: How far along its normal a surface's point is tested against the solid objects (m):
#: a point on a face of an object that the surface faces into counts as inside it.
INSIDE_STEP_M = 1e-6


class RoomMesh(NamedTuple):
    """A room and its mesh's face labels (:meth:`luxkit.scene.rooms.Room.mesh`)."""

    room: Room
    part: np.ndarray
    wall: np.ndarray


class MeshSolid(NamedTuple):
    """A closed, outward-wound ``[[mesh]]`` as a solid object; ``auto``: taken as one
    because it is closed (``solid`` not given), so a mesh around a luminaire is none
    (it is a room wound inside out, which the solver refuses)."""

    mesh: object
    auto: bool = True

    def contains(self, points) -> np.ndarray:
        """Whether each point lies inside the solid, (n,) bool."""
        return mesh_contains(self.mesh, points)


def _new_name(ctx, where: str, table: dict, scene: Scene) -> str:
    name = read_string(ctx, where, "name", table["name"])
    if name in scene.meshes:
        raise ctx.error(where, f"duplicate name {name!r} (rooms, objects and meshes share "
                               "one set of names)")
    return name


def _add_mesh(scene: Scene, name: str, mesh, shadows: bool, rho=None) -> None:
    scene.meshes[name] = mesh
    if shadows:
        scene.occluders.append(mesh)
    if rho is not None:
        scene.reflectance[name] = rho


def _room_reflectance(ctx, where: str, value) -> dict:
    """``reflectance = R`` (all three) or ``{ ceiling = R, walls = R, floor = R }``."""
    if not isinstance(value, dict):
        one = read_number(ctx, where, "reflectance", value, low=0.0, high=1.0)
        return dict.fromkeys(PARTS, one)
    check_keys(ctx, f"{where} reflectance", value, set(PARTS), tuple(PARTS))
    return {k: read_number(ctx, where, f"reflectance.{k}", value[k], low=0.0, high=1.0)
            for k in PARTS}


def _opening(ctx, where: str, o: dict) -> Opening:
    check_keys(ctx, where, o, OPENING_KEYS, ("wall", "position", "size"))
    wall = o["wall"]
    if isinstance(wall, bool) or not isinstance(wall, int):
        raise ctx.error(where, f"expected 'wall' as a wall number (from 1), found "
                               f"{fmt_value(wall)}")
    along, sill = read_numbers(ctx, where, "position", o["position"], 2)
    width, height = read_numbers(ctx, where, "size", o["size"], 2)
    kind = o.get("kind", "window")
    if kind not in ("window", "door"):
        raise ctx.error(where, f"expected 'kind' as \"window\" or \"door\", found "
                               f"{fmt_value(kind)}")
    return Opening(wall, float(along), float(sill), float(width), float(height), kind)


def _room_outline(ctx, where: str, r: dict) -> tuple[np.ndarray, float, float]:
    """(corners, height, floor z) of ``size`` (+ ``origin``) or ``corners`` + ``height``."""
    if ("size" in r) == ("corners" in r):
        raise ctx.error(where, "give exactly one of 'size' = [L, W, H] and 'corners' "
                               "(with 'height')")
    if "size" in r:
        for key in ("height", "floor_z"):
            if key in r:
                raise ctx.error(where, f"{key!r} goes with 'corners'; with 'size' the height "
                                       "is its third number and 'origin' places the floor")
        size = read_numbers(ctx, where, "size", r["size"], 3)
        if not np.all(size > 0):
            raise ctx.error(where, f"expected 'size' as 3 lengths > 0, found "
                                   f"{fmt_value(r['size'])}")
        x, y, z = read_numbers(ctx, where, "origin", r.get("origin", [0.0, 0.0, 0.0]), 3)
        lx, ly, h = size
        return np.array([(x, y), (x + lx, y), (x + lx, y + ly), (x, y + ly)]), float(h), float(z)
    if "origin" in r:
        raise ctx.error(where, "'origin' goes with 'size'; with 'corners' give 'floor_z'")
    if "height" not in r:
        raise ctx.error(where, "missing 'height' (with 'corners')")
    c = r["corners"]
    if not (isinstance(c, list) and len(c) >= 3):
        raise ctx.error(where, f"expected 'corners' as at least 3 [x, y] pairs, found "
                               f"{fmt_value(c)}")
    corners = np.array([read_numbers(ctx, where, f"corners[{k}]", p, 2) for k, p in
                        enumerate(c)])
    height = read_number(ctx, where, "height", r["height"], positive=True)
    return corners, height, read_number(ctx, where, "floor_z", r.get("floor_z", 0.0))


def add_room(ctx, where: str, r: dict, scene: Scene) -> None:
    """One ``[[room]]`` table: its inward mesh, reflectances by place, openings."""
    check_keys(ctx, where, r, ROOM_KEYS, ("name",))
    name = _new_name(ctx, where, r, scene)
    corners, height, z0 = _room_outline(ctx, where, r)
    openings = r.get("opening", [])
    if not (isinstance(openings, list) and all(isinstance(o, dict) for o in openings)):
        raise ctx.error(where, f"expected [[room.opening]] tables, found opening = "
                               f"{fmt_value(openings)}")
    rho = _room_reflectance(ctx, where, r["reflectance"]) if "reflectance" in r else {}
    shadows = read_flag(ctx, where, r, "casts_shadows", True)
    if rho and not shadows:
        raise ctx.error(where, "a room with a 'reflectance' must block light: remove "
                               "'casts_shadows = false' or the reflectance")
    try:
        room = Room(name, corners, height, z0, rho, tuple(
            _opening(ctx, f"{where} opening #{k}", o) for k, o in enumerate(openings, 1)))
        mesh, part, wall = room.mesh()
    except InputError as exc:
        if str(exc).startswith(ctx.source):
            raise
        raise ctx.error(where, str(exc)) from None
    scene.limits.check("faces", sum(len(m.faces) for m in scene.meshes.values()) + len(mesh.faces),
                       "mesh faces with this room", f"{ctx.source}: {where}: ")
    _add_mesh(scene, name, mesh, shadows, room.face_reflectance(part) if rho else None)
    scene.rooms[name] = RoomMesh(room, part, wall)


def _object_copies(ctx, where: str, t: dict, scene: Scene, faces_each: int) -> list:
    """The offsets of an object table's copies (``array``), within the faces limit."""
    if "array" not in t:
        return [np.zeros(3)]
    cnt, sp = read_array(ctx, where, t["array"])
    scene.limits.check("faces", sum(len(m.faces) for m in scene.meshes.values())
                       + faces_each * cnt[0] * cnt[1],
                       f"mesh faces with this array of {cnt[0]} x {cnt[1]}",
                       f"{ctx.source}: {where}: ")
    return grid_offsets(cnt, sp)


def add_object(ctx, where: str, t: dict, scene: Scene, kind: str) -> None:
    """One ``[[box]]`` or ``[[cylinder]]`` table: its copies as one outward mesh and,
    unless ``solid = false``, as solid objects."""
    import trimesh

    check_keys(ctx, where, t, BOX_KEYS if kind == "box" else CYLINDER_KEYS,
               ("name", "position", "size") if kind == "box" else
               ("name", "position", "radius", "height"))
    name = _new_name(ctx, where, t, scene)
    pos = read_numbers(ctx, where, "position", t["position"], 3)
    if kind == "box":
        size = read_numbers(ctx, where, "size", t["size"], 3)
        if not np.all(size > 0):
            raise ctx.error(where, f"expected 'size' as 3 lengths > 0, found "
                                   f"{fmt_value(t['size'])}")
        turn = read_number(ctx, where, "rotation_deg", t.get("rotation_deg", 0.0))

        def make(p):
            return Box(tuple(p), tuple(size), turn)
        faces_each = 12
    else:
        radius = read_number(ctx, where, "radius", t["radius"], positive=True)
        height = read_number(ctx, where, "height", t["height"], positive=True)
        sections = t.get("sections", 32)
        if isinstance(sections, bool) or not isinstance(sections, int) or \
                not 3 <= sections <= 1024:
            raise ctx.error(where, f"expected 'sections' as a whole number from 3 to 1024, "
                                   f"found {fmt_value(sections)}")

        def make(p):
            return Cylinder(tuple(p), radius, height, sections)
        faces_each = 4 * sections
    shadows = read_flag(ctx, where, t, "casts_shadows", True)
    solid = read_flag(ctx, where, t, "solid", True)
    rho = (read_number(ctx, where, "reflectance", t["reflectance"], low=0.0, high=1.0)
           if "reflectance" in t else None)
    if rho is not None and not shadows:
        raise ctx.error(where, "an object with a 'reflectance' must block light: remove "
                               "'casts_shadows = false' or the reflectance")
    objects = [make(pos + off) for off in _object_copies(ctx, where, t, scene, faces_each)]
    mesh = trimesh.util.concatenate([o.mesh() for o in objects])
    mesh = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    _add_mesh(scene, name, mesh, shadows, None if rho is None else np.full(len(mesh.faces), rho))
    if solid:
        scene.solids.extend((name, o) for o in objects)


def mesh_solid(ctx, where: str, name: str, value, mesh, scene: Scene) -> None:
    """A ``[[mesh]]``'s ``solid``: "auto" (default: solid when closed and outward), true
    (it must be) or false."""
    if value not in ("auto", True, False):
        raise ctx.error(where, f"expected 'solid' as true, false or \"auto\", found "
                               f"{fmt_value(value)}")
    if value is False:
        return
    closed = is_closed_outward(mesh)
    if value is True and not closed:
        raise ctx.error(where, f"mesh {name!r} has 'solid = true' but is not a closed surface "
                               "facing outwards, so it has no inside")
    if closed:
        scene.solids.append((name, MeshSolid(mesh, auto=value == "auto")))


def _room_of(ctx, where: str, key: str, s: dict, scene: Scene) -> RoomMesh:
    name = read_string(ctx, where, key, s[key])
    if name not in scene.rooms:
        known = ", ".join(map(repr, scene.rooms)) or "none"
        raise ctx.error(where, f"{key} = {name!r} names no [[room]] (rooms: {known})")
    return scene.rooms[name]


def plane_over(ctx, where: str, s: dict, name: str, scene: Scene):
    """(Grid, outside mask or None) of a work plane ``over`` a room (module docstring)."""
    rm = _room_of(ctx, where, "over", s, scene)
    room = rm.room
    height = read_number(ctx, where, "height", s.get("height", WORK_PLANE_HEIGHT_M), low=0.0)
    if height >= room.height_m:
        raise ctx.error(where, f"'height' {height:g} m is not below the room's ceiling "
                               f"({room.height_m:g} m)")
    border = read_number(ctx, where, "border", s.get("border", WORK_PLANE_BORDER_M), low=0.0)
    spacing = s.get("spacing", "auto")
    spacing = None if spacing == "auto" else read_number(ctx, where, "spacing", spacing,
                                                         positive=True)
    z = room.floor_z_m + height
    c = room.corners
    if room.is_rectangle:
        origin, u, v = np.append(c[0], z), np.append(c[1] - c[0], 0.0), np.append(c[3] - c[0], 0.0)
        return Grid(origin, u, v, spacing_m=spacing, name=name, border_m=border), None
    lo, hi = c.min(axis=0), c.max(axis=0)
    grid = Grid(np.append(lo, z), np.array([hi[0] - lo[0], 0.0, 0.0]),
                np.array([0.0, hi[1] - lo[1], 0.0]),
                spacing_m=spacing, name=name, border_m=border)
    xy = grid.points[:, :2]
    outside = ~inside_polygon(xy, c) | (distance_to_walls_m(xy, c) < border)
    if outside.all():
        raise ctx.error(where, f"no grid point lies inside room {room.name!r} farther than the "
                               f"border of {border:g} m from its walls")
    return grid, outside


def room_part(ctx, where: str, s: dict, name: str, scene: Scene, max_edge):
    """(MeshSurface, the room's face indices) of a ``room`` + ``part`` surface."""
    import trimesh

    rm = _room_of(ctx, where, "room", s, scene)
    part = s.get("part")
    if part not in PARTS:
        raise ctx.error(where, f"expected 'part' as one of {', '.join(map(repr, PARTS))}, found "
                               f"{fmt_value(part)}")
    faces = rm.part == PARTS[part]
    if "wall" in s:
        wall = s["wall"]
        if part != "walls" or isinstance(wall, bool) or not isinstance(wall, int) or \
                not 1 <= wall <= rm.room.n_walls:
            raise ctx.error(where, f"expected 'wall' (with part = \"walls\") as a wall number "
                                   f"from 1 to {rm.room.n_walls}, found {fmt_value(wall)}")
        faces &= rm.wall == wall
    index = np.nonzero(faces)[0]
    if len(index) == 0:
        raise ctx.error(where, f"room {rm.room.name!r} has no {part} faces there (all openings?)")
    mesh = scene.meshes[rm.room.name]
    sub = trimesh.Trimesh(mesh.vertices, np.asarray(mesh.faces)[index], process=False)
    edge = max_edge(sub)
    return MeshSurface(sub, at=s.get("at", "faces"), max_edge_m=edge, name=name), index


def mark_inside(ctx, scene: Scene) -> None:
    """Each surface's points inside the solid objects (:attr:`SceneSurface.inside`); an
    InputError when they leave a surface no point to take statistics of. A closed
    ``[[mesh]]`` taken as solid without being told (``solid`` not given) that holds a
    luminaire is no solid: it is a room (wound inside out, or its faces flipped)."""
    lamps = np.array([lum.position for lum in scene.luminaires], dtype=float).reshape(-1, 3)
    scene.solids[:] = [(n, o) for n, o in scene.solids
                       if not (isinstance(o, MeshSolid) and o.auto and o.contains(lamps).any())]
    if not scene.solids:
        return
    for s in scene.surfaces:
        # a step along the normal: a point on an object's face the surface looks into
        # (a rack's base on a floor grid, a column's top on the ceiling) is inside it
        pts = np.asarray(s.surface.points, dtype=float)
        pts = pts + INSIDE_STEP_M * np.broadcast_to(np.asarray(s.surface.normals, float),
                                                    pts.shape)
        inside = np.zeros(len(pts), dtype=bool)
        for _, solid in scene.solids:
            inside |= solid.contains(pts)
        if not inside.any():
            continue
        s.inside = inside
        keep = s.counted()
        if keep is not None and not keep.any():
            raise InputError(f"{ctx.source}: surface {s.name!r}: all its points lie inside "
                             "solid objects (or outside its room); nothing is left to take "
                             "statistics of (keep_inside = true keeps them)")

