"""``[[mesh]]`` tables: the mesh files a scene reads (formats, size caps, checks) and
their reflectances (one number, or a table by the faces' place in the room)."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .._input import read_input_bytes
from ..errors import EXCERPT_CHARS, InputError, LuxkitError, quote
from ..formats.gldf import luminaire_mesh
from ..illuminance import Occluder, check_mesh
from ._tables import SceneFiles, check_keys, fmt_value, read_flag, read_number, read_string
from .layout import mesh_solid
from .model import Scene
from .orientation import ORIENTATIONS, room_orientation


MESH_KEYS = {"name", "file", "transform", "casts_shadows", "reflectance", "solid"}


#: The mesh formats a scene reads (by the file's suffix): trimesh's loaders of one file
#: that hold the geometry itself. Archives and compressed files (.zip, .bz2, .tar.gz,
#: which trimesh would unpack whole into memory: 3.4 KB of .bz2 made 6.27 GB) and
#: 3MF / .zae (zip containers) are refused before a byte of them is read.
MESH_FORMATS = ("ply", "stl", "obj", "off", "glb", "gltf")


#: Suffixes of compressed files and archives, named as such in the error.
_COMPRESSED = ("zip", "bz2", "gz", "tgz", "xz", "zst", "7z", "rar", "tar", "3mf", "zae", "lzma")


def _mesh_format(ctx, where: str, name: str) -> str:
    """The trimesh file type of a mesh file named ``name``, or an InputError for any
    other (compressed and archive files named as such)."""
    suffix = Path(name).suffix.lstrip(".").lower()
    if suffix in MESH_FORMATS:
        return suffix
    listed = ", ".join("." + f for f in MESH_FORMATS)
    if suffix in _COMPRESSED:
        raise ctx.error(where, f"mesh file {name!r} is compressed or an archive (.{suffix}); "
                               f"luxkit reads meshes only uncompressed ({listed}): unpack it "
                               "and name the mesh file itself")
    found = f".{suffix}" if suffix else "no suffix"
    raise ctx.error(where, f"mesh file {name!r}: expected one of {listed}, found {found}")


def _load_mesh(ctx, where, path: Path, name: str):
    """The mesh of file ``path`` (``name`` as the scene writes it), size-capped; trimesh
    gets the bytes, never the path, so it opens no other file (materials, buffers).
    Only :data:`MESH_FORMATS` are read, and the faces and vertices are checked
    (:func:`luxkit.illuminance.check_mesh`); a ``.gldf`` or ``.l3d`` file gives the
    luminaire's L3D model (read within the GLDF reader's limits)."""
    import io

    import trimesh

    if path.suffix.lower() in (".gldf", ".l3d"):  # a luminaire's L3D model (issue 28)
        if not path.exists():
            raise ctx.error(where, f"mesh file {name!r} not found")
        try:
            model = luminaire_mesh(path)
        except LuxkitError as exc:
            raise ctx.error(where, str(exc).splitlines()[0]) from None
        _check_mesh(ctx, where, model, f"mesh file {name!r}")
        return model
    file_type = _mesh_format(ctx, where, path.name)
    if not path.exists():
        raise ctx.error(where, f"mesh file {name!r} not found")
    try:
        data = read_input_bytes(path, what="a mesh file", kind="mesh")
    except InputError as exc:
        raise ctx.error(where, str(exc)) from None
    try:
        # numpy's overflow warnings (1e308 read as float32) are not the user's: the
        # vertices are checked next
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            loaded = trimesh.load(io.BytesIO(data), file_type=file_type, force="mesh",
                                  process=False)
    except Exception as exc:  # trimesh raises many kinds; its text may quote the file
        why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ctx.error(where, f"mesh file {name!r} cannot be loaded: "
                               f"{quote(why, EXCERPT_CHARS)}") from None
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise ctx.error(where, f"mesh file {name!r} holds no triangles")
    _check_mesh(ctx, where, loaded, f"mesh file {name!r}")
    return loaded


def _check_mesh(ctx, where: str, mesh, what: str) -> None:
    """:func:`~luxkit.illuminance.check_mesh`, its error placed at the scene's table."""
    try:
        check_mesh(mesh, what)
    except InputError as exc:
        raise ctx.error(where, str(exc)) from None


def add_mesh(ctx, where: str, m: dict, scene: Scene, files: SceneFiles) -> None:
    """One ``[[mesh]]`` table: the mesh (transformed), as an occluder unless told not."""
    check_keys(ctx, where, m, MESH_KEYS, ("name", "file"))
    name = read_string(ctx, where, "name", m["name"])
    if name in scene.meshes:
        raise ctx.error(where, f"duplicate mesh name {name!r}")
    file = read_string(ctx, where, "file", m["file"])
    mesh_path = files.path(ctx, where, file, "the mesh file")
    mesh = _load_mesh(ctx, where, mesh_path, file)
    if "transform" in m:
        t = m["transform"]
        ok = isinstance(t, list) and len(t) == 4 and all(
            isinstance(r, list) and len(r) == 4 and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) for x in r) for r in t)
        if not ok:
            raise ctx.error(where, f"expected 'transform' as a 4x4 matrix (4 rows of 4 "
                                   f"numbers), found {fmt_value(t)}")
        mesh = mesh.copy()
        with np.errstate(all="ignore"):  # a non-finite result is refused next
            mesh.apply_transform(np.asarray(t, dtype=float))
        _check_mesh(ctx, where, mesh, f"mesh file {file!r} after its 'transform'")
    shadows = read_flag(ctx, where, m, "casts_shadows", True)
    if "reflectance" in m:
        scene.reflectance[name] = _mesh_reflectance(ctx, where, m["reflectance"], mesh, shadows)
    scene.meshes[name] = mesh
    scene.files.append(mesh_path)
    if shadows:
        scene.occluders.append(mesh)
    mesh_solid(ctx, where, name, m.get("solid", "auto"), mesh, scene)


class _ReflectanceTable(NamedTuple):
    """A mesh's ``reflectance = { ceiling = R, walls = R, floor = R }``, checked, until
    every mesh is loaded and its faces can be classed by their place in the room."""

    where: str
    values: dict


def _mesh_reflectance(ctx, where: str, value, mesh, shadows: bool):
    """Per-face reflectance of ``reflectance = R``, or the checked table ``{ ceiling = R,
    walls = R, floor = R }`` (:func:`classify_tables` turns it into per-face values)."""
    if not shadows:
        raise ctx.error(where, "a mesh with a 'reflectance' must block light: remove "
                               "'casts_shadows = false' or the reflectance")
    if not isinstance(value, dict):
        one = read_number(ctx, where, "reflectance", value, low=0.0, high=1.0)
        return np.full(len(mesh.faces), one)
    check_keys(ctx, f"{where} reflectance", value, set(ORIENTATIONS))
    return _ReflectanceTable(where, {key: read_number(ctx, where, f"reflectance.{key}", value[key],
                                                  low=0.0, high=1.0)
                                     for key in ORIENTATIONS if key in value})


def classify_tables(ctx, scene: Scene) -> None:
    """Per-face reflectances of the meshes given a table, classed by :func:`room_orientation`
    among all the scene's meshes; every class a mesh has faces of must be given."""
    tables = {name: t for name, t in scene.reflectance.items()
              if isinstance(t, _ReflectanceTable)}
    if not tables:
        return
    occ = Occluder(list(scene.meshes.values()))
    for name, table in tables.items():
        mesh = scene.meshes[name]
        kind = room_orientation(mesh, occ)
        rho = np.empty(len(mesh.faces))
        for k, key in enumerate(ORIENTATIONS):
            faces = int(np.count_nonzero(kind == k))
            if key in table.values:
                rho[kind == k] = table.values[key]
            elif faces:
                raise ctx.error(table.where, f"'reflectance' gives no {key!r}, but {faces} faces "
                                             f"of the mesh are {key} (see "
                                             "luxkit.scene.room_orientation)")
        scene.reflectance[name] = rho
