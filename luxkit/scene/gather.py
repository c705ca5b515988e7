"""The final gather: interreflected lux at a scene's calculation points, in each mode."""

from __future__ import annotations

import math

import numpy as np

from ..geometry import unit_vector
from ..radiosity import GATHER_RAYS
from ..surfaces import MeshSurface
from .parts import SceneSurface


#: Vertical directions averaged for the interreflected cylindrical and
#: semi-cylindrical illuminance (midpoints around the axis / over the half turn).
AROUND_DIRECTIONS = 16


#: Above this many (point, bright patch) pairs on one surface the final gather casts
#: :data:`luxkit.radiosity.GATHER_RAYS` rays per point instead of one visibility ray per
#: pair (the bright patches and those up close still by form factors; the total agrees
#: with the form-factor gather within 1 % at 95 % of the points, about 2 % at all, see
#: docs/radiosity.md).
EXACT_GATHER_PAIRS = 2_000_000


def _gather_rays(sol, n_points: int):
    """None (exact form-factor gather) for small surfaces, else the ray count."""
    bright = int(np.count_nonzero(sol.exitance_lm_m2 > 0))
    return None if n_points * bright <= EXACT_GATHER_PAIRS else GATHER_RAYS


def gather(sol, surfaces, *, progress=None) -> list[np.ndarray]:
    """Interreflected lux at the points of each :class:`SceneSurface`, in its mode.

    The final gather of ``sol`` (:meth:`~luxkit.radiosity.RadiositySolution.indirect_illuminance`):
    exact form factors with visibility, or :data:`luxkit.radiosity.GATHER_RAYS`
    rays per point on surfaces above :data:`EXACT_GATHER_PAIRS`. Cylindrical
    modes average :data:`AROUND_DIRECTIONS` vertical directions.
    ``progress("gather", done, total)`` counts points over all surfaces.
    """
    total = sum(len(s.surface.points) for s in surfaces)
    base = 0
    out = []
    for s in surfaces:
        n = len(s.surface.points)
        cb = None
        if progress is not None:
            def cb(done, _total, _base=base, _n=n):
                progress("gather", _base + round(done * _n / max(_total, 1)), total)
        out.append(_indirect_lux(sol, s, cb))
        base += n
    return out


def _indirect_lux(sol, s: SceneSurface, progress) -> np.ndarray:
    """Interreflected lux at the points of ``s`` in its mode.

    Cylindrical: the mean of the vertical illuminances facing
    :data:`AROUND_DIRECTIONS` directions around the axis, (1/2pi) int E_v(phi)
    dphi = (1/pi) int L sin(theta) dw, as the direct part's definition.
    Semi-cylindrical: the mean over the half turn about the facing direction.
    """
    pts = s.surface.points
    if s.mode == "planar":
        return sol.indirect_illuminance(pts, s.surface.normals, progress=progress,
                                        rays=_gather_rays(sol, len(pts)))
    axis = np.asarray(s.axis, dtype=float)
    k = AROUND_DIRECTIONS
    if s.mode == "cylindrical":
        seed = np.eye(3)[int(np.argmin(np.abs(axis)))]
        e1 = np.broadcast_to(unit_vector(seed - (seed @ axis) * axis, "axis"), pts.shape)
        phi = 2.0 * math.pi * (np.arange(k) + 0.5) / k
    else:
        nrm = np.asarray(s.surface.normals, dtype=float)
        across = nrm - np.multiply.outer(nrm @ axis, axis)
        e1 = across / np.linalg.norm(across, axis=1)[:, None]
        phi = math.pi * (np.arange(k) + 0.5) / k - math.pi / 2
    e2 = np.cross(axis, e1)
    dirs = np.cos(phi)[:, None, None] * e1 + np.sin(phi)[:, None, None] * e2
    e = sol.indirect_illuminance(np.tile(pts, (k, 1)), dirs.reshape(-1, 3), progress=progress,
                                 rays=_gather_rays(sol, k * len(pts)))
    return e.reshape(k, len(pts)).mean(axis=0)


def surface_luminance(s: SceneSurface, lux, reflectance: dict) -> np.ndarray:
    """L = rho E / pi (cd/m^2) at the points of a planar mesh surface on a reflecting mesh."""
    surf = s.surface
    if not (s.mesh in reflectance and isinstance(surf, MeshSurface) and s.mode == "planar"
            and not surf.flip):
        return np.zeros(len(lux))
    faces = np.asarray(reflectance[s.mesh])
    if s.mesh_faces is not None:        # a part of a room: its faces of the room's mesh
        faces = faces[s.mesh_faces]
    rho = surf.point_values(faces[surf.source_face])
    return rho * np.asarray(lux) / math.pi
