"""Warnings for light that silently goes nowhere: surfaces lit from behind, luminaires
whose light the meshes block, a power density that counts luminaires beyond its area."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..geometry import unit_vector
from ..illuminance import Occluder, illuminance
from ..surfaces import Grid, surface_stats
from .parts import LuminaireEntry, SceneSurface

if TYPE_CHECKING:
    from .model import Scene


#: Points per surface the checks of :func:`dark_warnings` evaluate (evenly spread).
CHECK_POINTS = 256


def _sample(surface, n: int = CHECK_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """Up to ``n`` of a surface's points and their normals, evenly strided."""
    pts = np.asarray(surface.points, dtype=float)
    nrm = np.broadcast_to(np.asarray(surface.normals, dtype=float), pts.shape)
    step = max(1, len(pts) // n)
    return pts[::step], np.ascontiguousarray(nrm[::step])


def _back_side_note(s: SceneSurface, total=None) -> str:
    """How to turn a surface lit from behind towards its luminaires (``total``: its
    total lux, when interreflections light it)."""
    if isinstance(s.surface, Grid):
        fix = ("swap 'u' and 'v' in its grid (the normal is u x v), or give "
               "normal = [...] pointing towards the luminaires")
    else:
        fix = (f"set flip = {'false' if s.surface.flip else 'true'} on the surface "
               f"(its mesh {s.mesh!r} is wound the other way)")
    indirect = ""
    if total is not None and np.any(np.asarray(total) > 0):
        e_avg = surface_stats(total, s.surface.weights).e_avg_lx
        indirect = f" (its Eavg of {e_avg:.1f} lx is all interreflected light)"
    return (f"surface {s.name!r} receives no light from the luminaires{indirect}, but they "
            f"light its back side: its normals point away from them; {fix}")


def lit_from_behind(surfaces, lux, luminaires) -> list[SceneSurface]:
    """The planar / semi-cylindrical surfaces whose ``lux`` is 0 everywhere while the
    ``luminaires`` light their back side (some of :data:`CHECK_POINTS` sampled points
    get light with the normals reversed; shadows not counted)."""
    found = []
    for s, e in zip(surfaces, lux):
        if s.mode == "cylindrical" or np.any(np.asarray(e) > 0) or not luminaires:
            continue
        pts, nrm = _sample(s.surface)
        if np.any(illuminance(pts, -nrm, luminaires, mode=s.mode, axis=s.axis) > 0):
            found.append(s)
    return found


def dark_warnings(scene: "Scene", lux, *, shadows: bool = True, total_lux=None) -> list[str]:
    """Warnings for light that silently goes nowhere, from a scene's computed light.

    - A (planar or semi-cylindrical) surface whose direct illuminance ``lux`` is
      0 at every point while the luminaires light its back side (its points
      would be lit with the normals reversed): a grid whose ``u x v`` points
      away from the luminaires, a mesh wound the other way. Checked on the
      direct light, so interreflected light on the wrong side does not hide
      it; ``total_lux`` (direct + interreflected, per surface) only adds the
      interreflected Eavg to the message.
    - A ``[[luminaire]]`` entry whose light reaches none of the calculation
      points with shadows but some without: a luminaire inside a closed mesh,
      above a closed ceiling. (Checked over all the entry's copies together, on
      :data:`CHECK_POINTS` points per surface.)

    :meth:`Scene.compute` calls it and issues each as a
    :class:`~luxkit.LuxkitWarning` (``SceneResult.warnings`` keeps them).
    """
    totals = dict(zip(map(id, scene.surfaces), total_lux or ()))
    notes = [_back_side_note(s, totals.get(id(s)))
             for s in lit_from_behind(scene.surfaces, lux, scene.luminaires)]
    if shadows and scene.occluders and scene.surfaces:
        notes.extend(_blocked_notes(scene))
    return notes


def power_density_notes(scene: "Scene") -> list[str]:
    """A warning when the power density counts every luminaire (no
    ``power_density_luminaires``) while some stand beyond its reference area:
    farther from it in plan than they are high above it, as the rest of a road's
    field of calculation beyond the one section the reference area is (EN 13201-5
    counts one spacing's worth of luminaires)."""
    if scene.power_density_luminaires is not None or not scene.luminaires:
        return []
    refs = scene.reference_surfaces()
    if not refs:
        return []
    pos = np.array([lum.position for lum in scene.luminaires], dtype=float)
    near = np.zeros(len(pos), dtype=bool)
    for s in refs:
        near |= _within_reach(s.surface, pos)
    far = [lum.name for lum, ok in zip(scene.luminaires, near) if not ok]
    if not far:
        return []
    listed = ", ".join(far[:3]) + (", ..." if len(far) > 3 else "")
    label = " + ".join(repr(s.name) for s in refs)
    return [f"the power density counts all {len(pos)} luminaires over {label}, but {len(far)} "
            f"of them stand farther from it in plan than they are high above it ({listed}); if "
            "the scene repeats luminaires beyond the reference area (a road's field beyond "
            "one section), name those the area's power is of: power_density_luminaires = "
            "[\"NAME\", \"NAME[k]\", ...]"]


def _within_reach(surface, positions: np.ndarray) -> np.ndarray:
    """Per position: True when its distance in plan to the surface's bounding
    rectangle (in the surface's plane) is at most its height above that plane."""
    if isinstance(surface, Grid):
        n, pts = np.asarray(surface.normal, dtype=float), surface.corners
    else:
        pts = np.asarray(surface.mesh.vertices, dtype=float)
        mean = np.asarray(surface.weights, dtype=float) @ surface.normals
        n = mean / np.linalg.norm(mean) if np.linalg.norm(mean) > 0 else np.array([0, 0, 1.0])
    seed = np.eye(3)[int(np.argmin(np.abs(n)))]
    e1 = unit_vector(seed - (seed @ n) * n, "plane direction")
    frame = np.c_[e1, np.cross(n, e1)]
    plan, lo, hi = positions @ frame, (pts @ frame).min(axis=0), (pts @ frame).max(axis=0)
    gap = np.linalg.norm(np.maximum(np.maximum(lo - plan, plan - hi), 0.0), axis=1)
    height = np.abs(positions @ n - float(np.mean(pts @ n)))
    return gap <= height


def _blocked_notes(scene: "Scene") -> list[str]:
    """The entries whose light the occluders block from every (sampled) point."""
    samples = [(s, *_sample(s.surface)) for s in scene.surfaces]
    occ = Occluder(scene.occluders)
    entries = scene.entries or [LuminaireEntry(lum.name, "", (lum,)) for lum in scene.luminaires]
    notes = []
    for entry in entries:
        lums = list(entry.luminaires)
        if not lums:
            continue
        lit = blocked = False
        for s, pts, nrm in samples:
            normals = None if s.mode == "cylindrical" else nrm
            if np.any(illuminance(pts, normals, lums, occ, mode=s.mode, axis=s.axis) > 0):
                lit = True
                break
            blocked = blocked or bool(np.any(
                illuminance(pts, normals, lums, mode=s.mode, axis=s.axis) > 0))
        if blocked and not lit:
            copies = f" ({len(lums)} copies)" if len(lums) > 1 else ""
            notes.append(f"luminaire {entry.name!r}{copies} lights no calculation point: the "
                         f"meshes block all its light (is it inside a closed mesh, or above "
                         f"the ceiling?)")
    return notes


def kept_inside_notes(scene: "Scene") -> list[str]:
    """A warning per surface whose points inside solid objects count in its statistics
    (``keep_inside = true``): there they get (nearly) no light and pull Emin and Eavg down."""
    notes = []
    for s in scene.surfaces:
        n = s.points_inside
        if n and s.keep_inside:
            notes.append(f"surface {s.name!r}: {n} of its {len(s.surface.weights)} points lie "
                         "inside solid objects and count in its statistics (keep_inside = "
                         "true); without it they are left out")
    return notes
