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
from ._tables import (Ctx, SceneFiles, check_keys, fmt_value, read_maintenance_factor,
                      read_number, read_numbers, read_string, table_list, table_where)
from .limits import ResourceLimits
from .meshes import add_mesh, classify_tables
from .model import Scene
from .observers import observer_from_table
from .parts import LuminaireEntry, SceneSurface


_LUM_KEYS = {"name", "file", "position", "aim", "direction", "spin_deg", "flux_lm", "flux",
             "array", "maintenance_factor", "spectrum", "point_source"}


_SURF_KEYS = {"name", "grid", "mesh", "mode", "axis", "at", "max_edge", "flip", "normal",
              "border"}


_GRID_KEYS = {"origin", "u", "v", "spacing", "normal", "border"}


_ARRAY_KEYS = {"count", "spacing"}


def parse_scene(text: str, *, source: str = "<scene>", base_dir: str | Path = ".",
                reader=None, allow_paths=None, limits: ResourceLimits | None = None) -> Scene:
    """Parse the text of a scene file (see the module docstring).

    ``reader(path)`` loads a luminaire file (default :func:`luxkit.read`, given
    ``allow_paths`` for the files' TILT files). Mesh and luminaire files must
    lie inside ``base_dir`` (symbolic links and ``..`` resolved) unless
    ``allow_paths`` allows more: True anywhere, or a folder / iterable of
    folders (:func:`luxkit._input.confined_path`). ``limits`` (default
    :class:`ResourceLimits`) bounds the luminaires, points, faces and pairs;
    each is checked before the memory for it is taken.
    """
    limits = ResourceLimits() if limits is None else limits
    ctx = Ctx(source)
    doc = _scene_document(ctx, text)
    mf = read_maintenance_factor(ctx, "", doc.get("maintenance_factor", 1.0))
    files = SceneFiles(Path(base_dir), allow_paths, reader)
    title = read_string(ctx, "", "title", doc["title"]) if "title" in doc else ""
    scene = Scene(maintenance_factor=mf, source=source, limits=limits, title=title)
    for k, m in enumerate(table_list(ctx, doc, "mesh"), 1):
        add_mesh(ctx, table_where("mesh", k), m, scene, files)
    classify_tables(ctx, scene)
    point_source = _read_bool(ctx, "", "point_source", doc.get("point_source", False))
    for k, lum in enumerate(table_list(ctx, doc, "luminaire"), 1):
        _add_luminaires(ctx, table_where("luminaire", k), lum, scene, files, point_source)
    for k, s in enumerate(table_list(ctx, doc, "surface"), 1):
        _add_surface(ctx, table_where("surface", k), s, scene)
    for k, o in enumerate(table_list(ctx, doc, "observer"), 1):
        scene.observers.append(observer_from_table(ctx, table_where("observer", k), o, k))
    if "power_density_area" in doc:
        scene.power_density_area = _reference_area(ctx, doc["power_density_area"], scene)
    if "power_density_luminaires" in doc:
        scene.power_density_luminaires = _reference_luminaires(
            ctx, doc["power_density_luminaires"], scene)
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


def _scene_document(ctx, text: str) -> dict:
    """The TOML document, with only the known top-level keys."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{ctx.source}: invalid TOML: {exc}") from None
    except RecursionError:
        raise InputError(f"{ctx.source}: invalid scene: arrays or tables nested too deep to "
                         "read (a scene needs at most 3 levels)") from None
    allowed = {"mesh", "luminaire", "surface", "observer", "maintenance_factor", "title",
               "power_density_area", "power_density_luminaires", "point_source"}
    unknown = sorted(set(doc) - allowed)
    if unknown:
        raise ctx.error("", f"unknown key {unknown[0]!r} (valid: {', '.join(sorted(allowed))})")
    return doc


def _luminaire_file(ctx, where: str, lum: dict, scene: Scene, files: SceneFiles
                    ) -> Distribution:
    """The distribution of a ``[[luminaire]]`` table's file (read once per file)."""
    path = files.path(ctx, where, read_string(ctx, where, "file", lum["file"]), "the luminaire file")
    if path in files.dists:
        return files.dists[path]
    if files.check_files and not path.is_file():
        raise ctx.error(where, f"luminaire file {lum['file']!r} not found")
    try:
        dist = files.reader(path)
    except FileNotFoundError:
        raise ctx.error(where, f"luminaire file {lum['file']!r} not found") from None
    except OSError as exc:
        raise ctx.error(where, f"cannot read {lum['file']!r}: "
                               f"{exc.strerror or exc}") from None
    except LuxkitError as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ctx.error(where, f"cannot read {lum['file']!r}: {first}") from None
    files.dists[path] = dist
    scene.files.append(path)
    return dist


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
    arr = lum["array"]
    check_keys(ctx, f"{where} array", arr, _ARRAY_KEYS, ("count", "spacing"))
    cnt = arr["count"]
    if not (isinstance(cnt, list) and len(cnt) == 2 and all(
            isinstance(c, int) and not isinstance(c, bool) and c >= 1 for c in cnt)):
        raise ctx.error(where, f"expected 'array.count' as 2 integers >= 1, found "
                               f"{fmt_value(cnt)}")
    sp = read_numbers(ctx, where, "array.spacing", arr["spacing"], count=2)
    scene.limits.check("luminaires", len(scene.luminaires) + cnt[0] * cnt[1],
                       f"luminaires with this array of {cnt[0]} x {cnt[1]}",
                       f"{ctx.source}: {where}: ")
    return [np.array([i * sp[0], j * sp[1], 0.0]) for j in range(cnt[1]) for i in range(cnt[0])]


def _read_bool(ctx, where: str, key: str, value) -> bool:
    if not isinstance(value, bool):
        raise ctx.error(where, f"expected {key!r} as true or false, found {fmt_value(value)}")
    return value


def _add_luminaires(ctx, where: str, lum: dict, scene: Scene, files: SceneFiles,
                    point_source: bool = False) -> None:
    """One ``[[luminaire]]`` table: its file placed once or as an array (a point source
    throughout with ``point_source``, the scene's unless the table gives its own)."""
    check_keys(ctx, where, lum, _LUM_KEYS, ("file", "position"))
    dist = _luminaire_file(ctx, where, lum, scene, files)
    pos, aim, direction, spin = _luminaire_pose(ctx, where, lum)
    if "flux_lm" in lum and "flux" in lum:
        raise ctx.error(where, "give 'flux_lm' or 'flux', not both")
    flux = lum.get("flux_lm", lum.get("flux"))
    if flux is not None:
        flux = read_number(ctx, where, "flux_lm", flux, positive=True)
    lmf = read_maintenance_factor(ctx, where, lum.get("maintenance_factor",
                                                  scene.maintenance_factor))
    point_source = _read_bool(ctx, where, "point_source", lum.get("point_source", point_source))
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
    scene.entries.append(LuminaireEntry(name, str(lum["file"]), tuple(placed), spectrum))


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


def _grid_surface(ctx, where: str, s: dict, name: str) -> Grid:
    g = s["grid"]
    check_keys(ctx, f"{where} grid", g, _GRID_KEYS, ("origin", "u", "v"))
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
    flip = s.get("flip", False)
    if not isinstance(flip, bool):
        raise ctx.error(where, f"expected 'flip' as true or false, found {fmt_value(flip)}")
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


def _add_surface(ctx, where: str, s: dict, scene: Scene) -> None:
    """One ``[[surface]]`` table: a grid or a mesh surface, its mode and axis."""
    check_keys(ctx, where, s, _SURF_KEYS, ("name",))
    name = read_string(ctx, where, "name", s["name"])
    if ("grid" in s) == ("mesh" in s):
        raise ctx.error(where, "give exactly one of 'grid' and 'mesh'")
    mode = s.get("mode", "planar")
    if mode not in MODES:
        raise ctx.error(where, f"expected 'mode' as one of {', '.join(MODES)}, found "
                               f"{fmt_value(mode)}")
    axis = read_numbers(ctx, where, "axis", s["axis"]) if "axis" in s else np.array([0, 0, 1.0])
    if not np.any(axis):
        raise ctx.error(where, "expected 'axis' to be a non-zero vector")
    axis = unit_vector(axis, "axis")  # any finite size: 1e-320 is +z, not 0 lx
    surf: Grid | MeshSurface
    try:
        surf = (_grid_surface(ctx, where, s, name) if "grid" in s
                else _mesh_surface(ctx, where, s, name, scene))
    except InputError as exc:
        if str(exc).startswith(ctx.source):
            raise
        raise ctx.error(where, str(exc)) from None
    if mode == "semicylindrical":
        _check_semicylinders(ctx, where, surf, axis)
    scene.surfaces.append(SceneSurface(name, surf, mode, tuple(axis), s.get("mesh", "")))
    scene.limits.check("points", scene.n_points, "calculation points up to this surface",
                       f"{ctx.source}: {where}: ")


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
               limits: ResourceLimits | None = None) -> Scene:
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
                        allow_paths=allow_paths, limits=limits)
    scene.files.insert(0, p)
    return scene
