"""The scene file's TOML: the document, its luminaires and surfaces, and the scene."""

from __future__ import annotations

import math
try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]
from pathlib import Path

import numpy as np

from .._input import read_input_bytes
from ..colour.sources import is_spd_name, spectrum_setting
from ..distribution import Distribution
from ..errors import InputError, LuxkitError
from ..geometry import unit_vector
from ..illuminance import MODES, Luminaire
from ..surfaces import Grid, MeshSurface, grids_overlap, mesh_spacing, subdivided_face_count
from ._tables import (ARRAY_KEYS, Ctx, ParseHook, SceneFiles, TableReader, check_keys,
                      fmt_value, grid_offsets, read_array, read_distribution, read_flag,
                      read_maintenance_factor, read_number, read_numbers, read_string,
                      table_list, table_where)
from .limits import ResourceLimits
from .layout import (BOX_KEYS, CYLINDER_KEYS, OPENING_KEYS, PARTS, ROOM_KEYS, add_object,
                     add_room, mark_inside, plane_over, room_part)
from .maintenance import FACTORS, maintenance_of
from .meshes import MESH_KEYS, add_mesh, classify_tables
from .model import Scene
from .observers import OBSERVER_KEYS, observer_from_table
from .orientation import ORIENTATIONS
from .parts import LuminaireEntry, SceneSurface
from .requirements import KEYS as REQUIREMENT_KEYS, requirement_of


LUMINAIRE_KEYS = {"name", "file", "position", "aim", "direction", "spin_deg", "flux_lm", "flux",
                  "array", "maintenance_factor", "spectrum", "ra", "point_source"}


SURFACE_KEYS = {"name", "grid", "mesh", "mode", "axis", "at", "max_edge", "flip", "normal",
              "border", "over", "height", "spacing", "room", "part", "wall", "keep_inside",
              "requirement"}

#: The keys that say what a ``[[surface]]`` is: exactly one of them.
_SURFACE_KINDS = ("grid", "mesh", "over", "room")

#: The keys of each kind (beside name, mode, axis, keep_inside, requirement).
_KIND_KEYS = {"grid": {"grid", "normal", "border"},
              "mesh": {"mesh", "at", "max_edge", "flip"},
              "over": {"over", "height", "border", "spacing"},
              "room": {"room", "part", "wall", "at", "max_edge"}}


GRID_KEYS = {"origin", "u", "v", "spacing", "normal", "border"}

#: The keys at the top of a scene file.
TOP_KEYS = {"mesh", "luminaire", "surface", "observer", "maintenance_factor", "title",
            "power_density_area", "power_density_luminaires", "room", "box", "cylinder",
            "requirement", "maintenance", "point_source"}

#: Every key a scene file accepts, by the table that holds it ("" the top level,
#: "surface.grid" the ``grid = {...}`` of a ``[[surface]]``, ...): the sets the parser checks
#: a table against. The scene guide's key tables are generated from this mapping, and a test
#: fails when one of these keys is not described there.
SCENE_KEYS: dict[str, frozenset[str]] = {
    "": frozenset(TOP_KEYS),
    "maintenance": frozenset(FACTORS) | {"sources"},
    "requirement": frozenset(REQUIREMENT_KEYS) | {"task"},
    "mesh": frozenset(MESH_KEYS),
    "mesh.reflectance": frozenset(ORIENTATIONS),
    "room": frozenset(ROOM_KEYS),
    "room.reflectance": frozenset(PARTS),
    "room.opening": frozenset(OPENING_KEYS),
    "box": frozenset(BOX_KEYS),
    "cylinder": frozenset(CYLINDER_KEYS),
    "array": frozenset(ARRAY_KEYS),
    "luminaire": frozenset(LUMINAIRE_KEYS),
    "surface": frozenset(SURFACE_KEYS),
    "surface.grid": frozenset(GRID_KEYS),
    "observer": frozenset(OBSERVER_KEYS),
}


def scene_keys(hooks: tuple[ParseHook, ...] = ()) -> dict[str, frozenset[str]]:
    """:data:`SCENE_KEYS` with the tables of ``hooks`` (each hook's top-level keys and
    ``[[luminaire]]`` keys added): every key a scene file read with those hooks accepts.

    >>> from luxkit.emergency import EMERGENCY_HOOK
    >>> keys = scene_keys((EMERGENCY_HOOK,))
    >>> "escape_route" in keys[""] and "emergency_file" in keys["luminaire"]
    True
    """
    keys = dict(SCENE_KEYS)
    for hook in hooks:
        keys[""] = keys[""] | set(hook.tables)
        keys["luminaire"] = keys["luminaire"] | hook.luminaire_keys
        keys.update(hook.table_keys)
    return keys


def parse_scene(text: str, *, source: str = "<scene>", base_dir: str | Path = ".",
                reader=None, allow_paths=None, limits: ResourceLimits | None = None,
                hooks: tuple[ParseHook, ...] = ()) -> Scene:
    """Parse the text of a scene file (see the module docstring).

    ``reader(path)`` loads a luminaire file (default :func:`luxkit.read`, given
    ``allow_paths`` for the files' TILT files). Mesh and luminaire files must
    lie inside ``base_dir`` (symbolic links and ``..`` resolved) unless
    ``allow_paths`` allows more: True anywhere, or a folder / iterable of
    folders (:func:`luxkit._input.confined_path`). ``limits`` (default
    :class:`ResourceLimits`) bounds the luminaires, points, faces and pairs;
    each is checked before the memory for it is taken. ``hooks``: the
    :class:`ParseHook` of each domain package whose tables the file may hold.
    """
    limits = ResourceLimits() if limits is None else limits
    ctx = Ctx(source)
    doc = _scene_document(ctx, text, {k for h in hooks for k in h.tables})
    lum_keys = LUMINAIRE_KEYS.union(*(h.luminaire_keys for h in hooks))
    mf = read_maintenance_factor(ctx, "", doc.get("maintenance_factor", 1.0))
    files = SceneFiles(Path(base_dir), allow_paths, reader)
    title = read_string(ctx, "", "title", doc["title"]) if "title" in doc else ""
    maintenance = None
    if "maintenance" in doc:
        if "maintenance_factor" in doc:
            raise ctx.error("", "give 'maintenance_factor' or a [maintenance] table of CIE 97 "
                                "factors, not both")
        try:
            maintenance = maintenance_of(doc["maintenance"])
        except InputError as exc:
            raise ctx.error("", str(exc)) from None
        mf = maintenance.mf
    scene = Scene(maintenance_factor=mf, source=source, limits=limits, title=title,
                  maintenance=maintenance)
    for k, m in enumerate(table_list(ctx, doc, "mesh"), 1):
        add_mesh(ctx, table_where("mesh", k), m, scene, files)
    for k, r in enumerate(table_list(ctx, doc, "room"), 1):
        add_room(ctx, table_where("room", k), r, scene)
    for kind in ("box", "cylinder"):
        for k, t in enumerate(table_list(ctx, doc, kind), 1):
            add_object(ctx, table_where(kind, k), t, scene, kind)
    classify_tables(ctx, scene)
    point_source = read_flag(ctx, "", doc, "point_source", False)
    lums = [(table_where("luminaire", k), lum) for k, lum in
            enumerate(table_list(ctx, doc, "luminaire"), 1)]
    for where, lum in lums:
        _add_luminaires(ctx, where, lum, scene, files, lum_keys, point_source)
    for k, s in enumerate(table_list(ctx, doc, "surface"), 1):
        _add_surface(ctx, table_where("surface", k), s, scene)
    for k, o in enumerate(table_list(ctx, doc, "observer"), 1):
        scene.observers.append(observer_from_table(ctx, table_where("observer", k), o, k))
    mark_inside(ctx, scene)
    if "requirement" in doc:
        scene.requirement = _requirement(ctx, "", doc["requirement"])
    if "power_density_area" in doc:
        scene.power_density_area = _reference_area(ctx, doc["power_density_area"], scene)
    if "power_density_luminaires" in doc:
        scene.power_density_luminaires = _reference_luminaires(
            ctx, doc["power_density_luminaires"], scene)
    for hook in hooks:
        hook.read(TableReader(ctx, files, scene.files), {k: doc[k] for k in hook.tables
                                                        if k in doc},
                  [(w, t, e) for (w, t), e in zip(lums, scene.entries)], scene)
    scene.check_resources()
    return scene


def _names(ctx, key: str, value) -> tuple:
    """A top-level key's name or list of names (non-empty strings), each once."""
    items = value if isinstance(value, list) else [value]
    if not items or not all(isinstance(v, str) and v for v in items):
        raise ctx.error("", f"expected {key!r} as a name or a list of names, found "
                            f"{fmt_value(value)}")
    return tuple(dict.fromkeys(items))


def _reference_area(ctx, value, scene: Scene) -> tuple:
    """``power_density_area``: one or more of the scene's surfaces, whose grids must not
    overlap (their areas are added)."""
    names = _names(ctx, "power_density_area", value)
    known = [s.name for s in scene.surfaces]
    for name in names:
        if name not in known:
            raise ctx.error("", f"power_density_area {name!r} is no [[surface]] name "
                                f"(surfaces: {', '.join(map(repr, known)) or 'none'})")
    grids = [(s.name, s.surface) for s in scene.surfaces
             if s.name in names and isinstance(s.surface, Grid)]
    for k, (a, ga) in enumerate(grids):
        for b, gb in grids[k + 1:]:
            if grids_overlap(ga, gb):
                raise ctx.error("", f"power_density_area: the grids {a!r} and {b!r} "
                                    "overlap, so their areas would be counted twice; name "
                                    "surfaces that only meet at their edges")
    return names


def _reference_luminaires(ctx, value, scene: Scene) -> tuple:
    """``power_density_luminaires``: ``[[luminaire]]`` names (all their copies) or the
    names of placed copies (``NAME[k]``)."""
    names = _names(ctx, "power_density_luminaires", value)
    known = {e.name for e in scene.entries} | {lum.name for lum in scene.luminaires}
    for name in names:
        if name not in known:
            entries = ", ".join(dict.fromkeys(repr(e.name) for e in scene.entries)) or "none"
            raise ctx.error("", f"power_density_luminaires {name!r} names no luminaire "
                                f"([[luminaire]] names: {entries}; one copy of an array "
                                "is NAME[k], k from 0)")
    return names


def _scene_document(ctx, text: str, extra: set) -> dict:
    """The TOML document, with only the known top-level keys (and the hooks' ``extra``)."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{ctx.source}: invalid TOML: {exc}") from None
    except RecursionError:
        raise InputError(f"{ctx.source}: invalid scene: arrays or tables nested too deep to "
                         "read (a scene needs at most 3 levels)") from None
    allowed = TOP_KEYS | extra
    unknown = sorted(set(doc) - allowed)
    if unknown:
        raise ctx.error("", f"unknown key {unknown[0]!r} (valid: {', '.join(sorted(allowed))})")
    return doc


def _luminaire_pose(ctx, where: str, lum: dict):
    """(position, aim point or None, direction or None, spin in degrees)."""
    pos = read_numbers(ctx, where, "position", lum["position"])
    if "aim" in lum and "direction" in lum:
        raise ctx.error(where, "give either 'aim' (a target point) or 'direction', not both")
    aim = read_numbers(ctx, where, "aim", lum["aim"]) if "aim" in lum else None
    direction = read_numbers(ctx, where, "direction", lum["direction"]) \
        if "direction" in lum else None
    if direction is not None and not np.any(direction):
        raise ctx.error(where, "expected 'direction' to be a non-zero vector")
    if aim is not None and np.array_equal(aim, pos):
        raise ctx.error(where, "the 'aim' point is the luminaire position")
    return pos, aim, direction, read_number(ctx, where, "spin_deg", lum.get("spin_deg", 0.0))


def _array_offsets(ctx, where: str, lum: dict, scene: Scene) -> list[np.ndarray]:
    """The offsets of the placed copies: one, or ``array.count`` on ``array.spacing``."""
    if "array" not in lum:
        return [np.zeros(3)]
    cnt, sp = read_array(ctx, where, lum["array"])
    scene.limits.check("luminaires", len(scene.luminaires) + cnt[0] * cnt[1],
                       f"luminaires with this array of {cnt[0]} x {cnt[1]}",
                       f"{ctx.source}: {where}: ")
    return grid_offsets(cnt, sp)


def _add_luminaires(ctx, where: str, lum: dict, scene: Scene, files: SceneFiles,
                    keys: set, point_source: bool = False) -> None:
    """One ``[[luminaire]]`` table: its file placed once or as an array (a point source
    throughout with ``point_source``, the scene's unless the table gives its own)."""
    check_keys(ctx, where, lum, keys, ("file", "position"))
    dist = read_distribution(ctx, where, lum["file"], files, scene.files)
    pos, aim, direction, spin = _luminaire_pose(ctx, where, lum)
    if "flux_lm" in lum and "flux" in lum:
        raise ctx.error(where, "give 'flux_lm' or 'flux', not both")
    flux = lum.get("flux_lm", lum.get("flux"))
    if flux is not None:
        flux = read_number(ctx, where, "flux_lm", flux, positive=True)
    lmf = read_maintenance_factor(ctx, where, lum.get("maintenance_factor",
                                                  scene.maintenance_factor))
    point_source = read_flag(ctx, where, lum, "point_source", point_source)
    offsets = _array_offsets(ctx, where, lum, scene)
    name = lum.get("name", Path(str(lum["file"])).stem)
    if not isinstance(name, str):
        raise ctx.error(where, f"expected 'name' as a string, found {fmt_value(name)}")
    placed = []
    for n_off, off in enumerate(offsets):
        try:
            placed.append(Luminaire(
                dist, position=pos + off, aim=None if aim is None else aim + off,
                direction=direction, spin_deg=spin, flux_lm=flux,
                maintenance_factor=lmf, point_source=point_source,
                name=name if len(offsets) == 1 else f"{name}[{n_off}]"))
        except InputError as exc:
            raise ctx.error(where, str(exc)) from None
    scene.luminaires.extend(placed)
    spectrum = _luminaire_spectrum(ctx, where, lum, scene, files) if "spectrum" in lum else None
    ra = (read_number(ctx, where, "ra", lum["ra"], low=0.0, high=100.0) if "ra" in lum
          else file_ra(dist))
    scene.entries.append(LuminaireEntry(name, str(lum["file"]), tuple(placed),
                                        spectrum=spectrum, ra=ra))


def _luminaire_spectrum(ctx, where: str, lum: dict, scene: Scene, files: SceneFiles):
    """A ``[[luminaire]]``'s ``spectrum``: an SPD file (inside the scene folder), a CIE
    illuminant or a blackbody (:func:`luxkit.colour.sources.spectrum_setting`)."""
    text = read_string(ctx, where, "spectrum", lum["spectrum"])
    path = files.path(ctx, where, text, "the SPD file") if is_spd_name(text) else None
    try:
        found = spectrum_setting(text, path)
    except LuxkitError as exc:
        raise ctx.error(where, f"spectrum {text!r}: {str(exc).splitlines()[0]}") from None
    if path is not None:
        scene.files.append(path)
    return found


def file_ra(dist: Distribution) -> float | None:
    """The colour rendering index a file's lamp data gives as a number (the lowest of its
    lamp sets), else None (absent, or a group code such as "1B").

    >>> from luxkit import Distribution
    >>> file_ra(Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 1.0]])) is None
    True
    """
    values = []
    for lamp in dist.meta.lamps:
        try:
            values.append(float(str(lamp.cri).strip()))
        except ValueError:
            return None
    good = [v for v in values if math.isfinite(v) and 0 <= v <= 100]
    return min(good) if good and len(good) == len(values) else None


def _grid_surface(ctx, where: str, s: dict, name: str) -> Grid:
    g = s["grid"]
    check_keys(ctx, f"{where} grid", g, GRID_KEYS, ("origin", "u", "v"))
    for key in ("at", "max_edge", "flip"):
        if key in s:
            raise ctx.error(where, f"{key!r} applies to mesh surfaces only")
    spacing = g.get("spacing", "auto")
    if spacing == "auto":
        spacing = None
    else:
        spacing = read_number(ctx, where, "grid.spacing", spacing, positive=True)
    normal = g.get("normal", s.get("normal"))
    if "border" in g and "border" in s:
        raise ctx.error(where, "give 'border' once (in the grid or the surface)")
    border = read_number(ctx, where, "border", g.get("border", s.get("border", 0.0)), low=0.0)
    return Grid(read_numbers(ctx, where, "grid.origin", g["origin"]),
                read_numbers(ctx, where, "grid.u", g["u"]),
                read_numbers(ctx, where, "grid.v", g["v"]), spacing_m=spacing,
                normal=None if normal is None else read_numbers(ctx, where, "normal", normal),
                name=name, border_m=border)


def _mesh_surface(ctx, where: str, s: dict, name: str, scene: Scene) -> MeshSurface:
    mname = read_string(ctx, where, "mesh", s["mesh"])
    if mname not in scene.meshes:
        known = ", ".join(map(repr, scene.meshes)) or "none"
        raise ctx.error(where, f"unknown mesh {mname!r} (meshes: {known})")
    for key in ("normal", "border"):
        if key in s:
            raise ctx.error(where, f"{key!r} applies to grids only")
    at = s.get("at", "faces")
    if at not in ("faces", "vertices"):
        raise ctx.error(where, f"expected 'at' as 'faces' or 'vertices', found {fmt_value(at)}")
    max_edge = _max_edge(ctx, where, s.get("max_edge", "auto"), scene.meshes[mname])
    flip = read_flag(ctx, where, s, "flip", False)
    mesh = scene.meshes[mname]
    _check_mesh_size(ctx, where, scene, mesh, at, max_edge)
    return MeshSurface(mesh, at=at, max_edge_m=max_edge, flip=flip, name=name)


def _max_edge(ctx, where: str, value, mesh) -> float:
    """``max_edge``: "auto" (EN 12464-1's spacing, :func:`~luxkit.surfaces.mesh_spacing`),
    "none" (the mesh as given: inf) or a length > 0 in m."""
    if value == "auto":
        try:
            return mesh_spacing(mesh)
        except InputError as exc:
            raise ctx.error(where, str(exc)) from None
    if value == "none":
        return math.inf
    if isinstance(value, str):
        raise ctx.error(where, f"expected 'max_edge' as a length in m, \"auto\" or \"none\", "
                               f"found {fmt_value(value)}")
    return read_number(ctx, where, "max_edge", value, positive=True)


def _check_semicylinders(ctx, where: str, surf: Grid | MeshSurface, axis: np.ndarray) -> None:
    """Semi-cylindrical illuminance needs facing directions across the cylinder axis."""
    nrm = np.atleast_2d(surf.normals[:1] if isinstance(surf, Grid) else surf.normals)
    across = np.linalg.norm(nrm - np.multiply.outer(nrm @ axis, axis), axis=1)
    if np.any(across < 1e-9):
        what = ("give the grid a 'normal': the direction the half-cylinders face, "
                "not parallel to the axis" if isinstance(surf, Grid) else
                "its mesh has faces whose normal is parallel to the axis")
        raise ctx.error(where, f"mode 'semicylindrical' needs facing directions "
                               f"across the axis {axis.tolist()}; {what}")


def _surface_kind(ctx, where: str, s: dict) -> str:
    """Which of grid / mesh / over / room the table is; its keys must be that kind's."""
    kinds = [k for k in _SURFACE_KINDS if k in s]
    if len(kinds) != 1:
        raise ctx.error(where, "give exactly one of 'grid', 'mesh', 'over' (a work plane over "
                               "a [[room]]) and 'room' (a part of a room)")
    kind = kinds[0]
    others = set().union(*(v for k, v in _KIND_KEYS.items() if k != kind)) - _KIND_KEYS[kind]
    for key in sorted(others & set(s)):
        if kind in ("grid", "mesh") and key in ("normal", "border", "at", "max_edge", "flip"):
            what = "grids" if key in _KIND_KEYS["grid"] else "mesh surfaces"
            raise ctx.error(where, f"{key!r} applies to {what} only")
        raise ctx.error(where, f"{key!r} does not apply to a surface given by {kind!r}")
    return kind


def _requirement(ctx, where: str, value):
    try:
        return requirement_of(value, f"{where + ': ' if where else ''}requirement")
    except InputError as exc:
        raise ctx.error("", str(exc)) from None


def _add_surface(ctx, where: str, s: dict, scene: Scene) -> None:
    """One ``[[surface]]`` table: a grid, a mesh surface, a work plane over a room or a
    part of a room; its mode, axis, requirement."""
    check_keys(ctx, where, s, SURFACE_KEYS, ("name",))
    name = read_string(ctx, where, "name", s["name"])
    kind = _surface_kind(ctx, where, s)
    mode = s.get("mode", "planar")
    if mode not in MODES:
        raise ctx.error(where, f"expected 'mode' as one of {', '.join(MODES)}, found "
                               f"{fmt_value(mode)}")
    axis = read_numbers(ctx, where, "axis", s["axis"]) if "axis" in s else np.array([0, 0, 1.0])
    if not np.any(axis):
        raise ctx.error(where, "expected 'axis' to be a non-zero vector")
    axis = unit_vector(axis, "axis")  # any finite size: 1e-320 is +z, not 0 lx
    keep = read_flag(ctx, where, s, "keep_inside", False)
    surf: Grid | MeshSurface
    outside = faces = None
    try:
        if kind == "grid":
            surf = _grid_surface(ctx, where, s, name)
        elif kind == "mesh":
            surf = _mesh_surface(ctx, where, s, name, scene)
        elif kind == "over":
            surf, outside = plane_over(ctx, where, s, name, scene)
        else:
            surf, faces = _room_part(ctx, where, s, name, scene)
    except InputError as exc:
        if str(exc).startswith(ctx.source):
            raise
        raise ctx.error(where, str(exc)) from None
    if mode == "semicylindrical":
        _check_semicylinders(ctx, where, surf, axis)
    req = _requirement(ctx, where, s["requirement"]) if "requirement" in s else None
    if req is not None and req.ez_lx is not None and mode != "cylindrical":
        raise ctx.error(where, "'Ez' is a cylindrical illuminance: it needs mode = "
                               "\"cylindrical\" (use 'Em' for this surface)")
    room = s.get("over", s.get("room", ""))
    part = "plane" if kind == "over" else s.get("part", "") if kind == "room" else ""
    scene.surfaces.append(SceneSurface(
        name, surf, mode, tuple(axis), s.get("mesh", room if kind == "room" else ""),
        room=room, part=part, mesh_faces=faces, outside=outside, keep_inside=keep,
        requirement=req))
    scene.limits.check("points", scene.n_points, "calculation points up to this surface",
                       f"{ctx.source}: {where}: ")


def _room_part(ctx, where: str, s: dict, name: str, scene: Scene):
    """A ``room`` + ``part`` surface: its faces of the room, subdivided as mesh surfaces."""
    at = s.get("at", "faces")
    if at not in ("faces", "vertices"):
        raise ctx.error(where, f"expected 'at' as 'faces' or 'vertices', found {fmt_value(at)}")

    def max_edge(mesh):
        edge = _max_edge(ctx, where, s.get("max_edge", "auto"), mesh)
        _check_mesh_size(ctx, where, scene, mesh, at, edge)
        return edge

    return room_part(ctx, where, s, name, scene, max_edge)


def _check_mesh_size(ctx, where: str, scene: Scene, mesh, at: str, max_edge) -> None:
    """Refuse a mesh surface whose subdivision would exceed the face or point limits."""
    limits = scene.limits
    f0 = len(mesh.faces)
    faces = subdivided_face_count(mesh, max_edge) if math.isfinite(max_edge) else f0
    done = sum(len(s.surface.mesh.faces) for s in scene.surfaces
               if isinstance(s.surface, MeshSurface))
    label = f"{ctx.source}: {where}: "
    extra = f" after subdivision to max_edge {max_edge:g} m" if faces > f0 else ""
    limits.check("faces", done + faces, f"mesh faces{extra} (estimated)", label)
    points = faces if at == "faces" else len(mesh.vertices) + (faces - f0) // 2
    limits.check("points", scene.n_points + points,
                 f"calculation points up to this surface{extra} (estimated)", label)


def load_scene(path: str | Path, *, reader=None, allow_paths=None,
               limits: ResourceLimits | None = None, hooks: tuple[ParseHook, ...] = ()) -> Scene:
    """Load a scene file (TOML; see the module docstring).

    The scene file is read size-capped (:mod:`luxkit._input`); its mesh and
    luminaire files must lie in its folder unless ``allow_paths`` allows more
    (see :func:`parse_scene`).

    Examples
    --------
    >>> scene = load_scene("data/scenes/office.toml")  # doctest: +SKIP
    >>> result = scene.compute()                       # doctest: +SKIP
    """
    p = Path(path)
    if not p.exists():
        raise InputError(f"{p}: scene file not found")
    try:
        text = read_input_bytes(p, what="a scene file").decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{p}: not UTF-8 text ({exc.reason})") from None
    scene = parse_scene(text, source=p.name, base_dir=p.parent, reader=reader,
                        allow_paths=allow_paths, limits=limits, hooks=hooks)
    scene.files.insert(0, p)
    return scene
