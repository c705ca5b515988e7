"""Solid objects in a room: boxes, vertical cylinders, closed meshes.

A :class:`Box` (furniture, a rack, a column) stands on the centre of its base,
``position_m``; ``size_m`` is its extent along its own x, y and z before it turns
``rotation_deg`` about the vertical through that centre (counter-clockwise seen
from above). A :class:`Cylinder` (a round column, a tank) is vertical: the centre of
its base, a radius, a height, drawn as a prism of ``sections`` sides. Their meshes
are closed and face outwards.

Each object answers :meth:`contains` for calculation points: strictly inside the
solid it draws (a point on a face is not; the scene tests a surface's points a step
along its normal, so a floor grid under a rack's base is inside the rack and a
desk-top grid on the desk's top is not, :func:`luxkit.scene.layout.mark_inside`).
:func:`mesh_contains` does the same for any closed, outward-wound mesh by its winding
number (the solid angle the faces subtend at the point over 4 pi: 1 inside, 0
outside; van Oosterom & Strackee's formula for each triangle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

#: Sides of a cylinder's prism unless its table says otherwise.
CYLINDER_SECTIONS = 32

#: Points x faces a closed mesh's winding numbers are computed for at once.
WINDING_CHUNK_PAIRS = 4_000_000


@dataclass(frozen=True)
class Box:
    """A box standing on ``position_m`` (the centre of its base), ``size_m`` (x, y, z
    before rotation), turned ``rotation_deg`` about the vertical.

    >>> b = Box((3.0, 2.0, 0.0), (1.6, 0.8, 0.75), 90.0)
    >>> b.contains([[3.3, 2.7, 0.5], [3.7, 2.3, 0.5]]).tolist()   # turned: 0.8 along x
    [True, False]
    """

    position_m: tuple
    size_m: tuple
    rotation_deg: float = 0.0

    def _frame(self) -> np.ndarray:
        a = math.radians(self.rotation_deg)
        return np.array([[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0],
                         [0.0, 0.0, 1.0]])

    def mesh(self):
        """The box's 12 triangles, normals out."""
        import trimesh

        sx, sy, sz = (float(v) for v in self.size_m)
        m = trimesh.creation.box(extents=(sx, sy, sz))
        t = np.eye(4)
        t[:3, :3] = self._frame()
        t[:3, 3] = np.asarray(self.position_m, dtype=float) + self._frame() @ [0.0, 0.0, sz / 2]
        m.apply_transform(t)
        return trimesh.Trimesh(m.vertices, m.faces, process=False)

    def contains(self, points) -> np.ndarray:
        """Per point (n, 3): strictly inside the box."""
        p = np.asarray(points, dtype=float).reshape(-1, 3) - np.asarray(self.position_m, float)
        local = p @ self._frame()                      # rows: R^T p
        half = 0.5 * np.asarray(self.size_m, dtype=float)
        return (np.abs(local[:, 0]) < half[0]) & (np.abs(local[:, 1]) < half[1]) & \
            (local[:, 2] > 0.0) & (local[:, 2] < 2.0 * half[2])


@dataclass(frozen=True)
class Cylinder:
    """A vertical cylinder standing on ``position_m`` (the centre of its base),
    ``radius_m`` and ``height_m``, drawn with ``sections`` flat sides (the polygon's
    corners on the circle).

    >>> c = Cylinder((0.0, 0.0, 0.0), 0.5, 3.0)
    >>> c.contains([[0.3, 0.3, 1.0], [0.0, 0.0, 3.5]]).tolist()
    [True, False]
    """

    position_m: tuple
    radius_m: float
    height_m: float
    sections: int = CYLINDER_SECTIONS

    def mesh(self):
        """The prism's side quads and the two end fans, normals out."""
        import trimesh

        m = trimesh.creation.cylinder(radius=float(self.radius_m), height=float(self.height_m),
                                      sections=int(self.sections))
        m.apply_translation(np.asarray(self.position_m, dtype=float)
                            + [0.0, 0.0, self.height_m / 2])
        return trimesh.Trimesh(m.vertices, m.faces, process=False)

    def contains(self, points) -> np.ndarray:
        """Per point (n, 3): strictly inside the prism the mesh draws."""
        p = np.asarray(points, dtype=float).reshape(-1, 3) - np.asarray(self.position_m, float)
        m = self.mesh()
        n = np.asarray(m.face_normals, dtype=float)
        side = np.abs(n[:, 2]) < 0.5                   # the prism's flat sides
        nrm = n[side, :2]
        offset = np.einsum("ij,ij->i", np.asarray(m.triangles_center)[side, :2]
                           - np.asarray(self.position_m, float)[:2], nrm)
        inside = np.all(p[:, :2] @ nrm.T < offset, axis=1)
        return inside & (p[:, 2] > 0.0) & (p[:, 2] < float(self.height_m))


def is_closed_outward(mesh) -> bool:
    """True when ``mesh`` (its vertices merged by position) is watertight, consistently
    wound and encloses a positive volume: a solid whose normals face out."""
    import trimesh

    m = trimesh.Trimesh(np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces),
                        process=True, validate=False)
    return bool(len(m.faces) and m.is_watertight and m.is_winding_consistent and m.volume > 0)


def winding_numbers(mesh, points) -> np.ndarray:
    """The winding number of a closed mesh at each point (n,): the solid angle its
    triangles subtend, over 4 pi (van Oosterom & Strackee, 1983). 1 inside an
    outward-wound solid, 0 outside, 1/2 on a face.

    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(2, 2, 2))
    >>> np.round(winding_numbers(box, [[0, 0, 0], [3, 0, 0]]), 9).tolist()
    [1.0, 0.0]
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    tri = np.asarray(mesh.triangles, dtype=float)
    out = np.zeros(len(p))
    step = max(1, WINDING_CHUNK_PAIRS // max(len(tri), 1))
    for s in range(0, len(p), step):
        a, b, c = (tri[None, :, k, :] - p[s:s + step, None, :] for k in range(3))
        la, lb, lc = (np.linalg.norm(v, axis=2) for v in (a, b, c))
        det = np.einsum("pfi,pfi->pf", a, np.cross(b, c))
        den = (la * lb * lc + np.einsum("pfi,pfi->pf", a, b) * lc
               + np.einsum("pfi,pfi->pf", b, c) * la + np.einsum("pfi,pfi->pf", c, a) * lb)
        out[s:s + step] = np.arctan2(det, den).sum(axis=1) / (2.0 * math.pi)
    return out


def mesh_contains(mesh, points) -> np.ndarray:
    """Per point: strictly inside a closed outward mesh (winding number above 1/2, so a
    point on a face is outside); only points within the mesh's bounds are tested."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    lo, hi = np.asarray(mesh.bounds, dtype=float)
    near = np.all((p > lo) & (p < hi), axis=1)
    out = np.zeros(len(p), dtype=bool)
    if near.any():
        out[near] = winding_numbers(mesh, p[near]) > 0.5 + 1e-9
    return out


def check_positive(what: str, **values) -> None:
    """InputError unless every value is a finite number > 0 (a size, a radius)."""
    for key, v in values.items():
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise InputError(f"{what}: expected {key!r} > 0, found {v!r}")
