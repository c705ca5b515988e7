"""Patches for :mod:`luxkit.radiosity`: triangle soups split to size and refined.

A patch is one flat triangle with one reflectance and one (constant) radiosity.
The input meshes become a triangle soup (faces keep their winding, so the
patch normal is the face normal) that is split by longest-edge bisection until
no edge is longer than the target patch size; bisection across the longest edge
keeps the triangles well shaped (a long wall quad's two slivers end as near
right-isosceles triangles). Refinement bisects a patch twice more (four
children, half the edge) where the direct illuminance at its three quadrature
points spreads by more than :data:`REFINE_CONTRAST` of the patch's (or the
scene's mean) direct illuminance. Patches need not be conforming: each is its
own element, so the T-junctions this leaves do not matter.

The patch's direct illuminance is the mean over the three interior points of
Strang and Fix's degree-2 rule (barycentric (2/3, 1/6, 1/6) and permutations),
so the direct flux onto a patch is exact for illuminance quadratic over it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Refine a patch whose quadrature values spread by more than this fraction of
#: max(patch direct illuminance, area-mean direct illuminance of the reflectors).
REFINE_CONTRAST = 0.25

#: Levels of refinement (each halves the edge): down to a quarter of the patch size.
REFINE_LEVELS = 2

# barycentric weights of the degree-2 rule's interior points, one row per point
_QUAD = np.array([[2 / 3, 1 / 6, 1 / 6], [1 / 6, 2 / 3, 1 / 6], [1 / 6, 1 / 6, 2 / 3]])


@dataclass(eq=False)
class Patches:
    """A triangle soup with a reflectance and an origin per triangle.

    Attributes
    ----------
    triangles : (n, 3, 3) float
        Vertices (m); the winding gives the normal (the side that receives
        and reflects light).
    reflectance : (n,) float
    surface_index, face_index : (n,) int
        The input surface and its mesh face each patch comes from.
    """

    triangles: np.ndarray
    reflectance: np.ndarray
    surface_index: np.ndarray
    face_index: np.ndarray

    def __len__(self) -> int:
        return len(self.triangles)

    @property
    def normals(self) -> np.ndarray:
        """Unit face normals (n, 3)."""
        c = self._cross()
        return c / np.linalg.norm(c, axis=1)[:, None]

    @property
    def areas_m2(self) -> np.ndarray:
        return 0.5 * np.linalg.norm(self._cross(), axis=1)

    @property
    def centroids(self) -> np.ndarray:
        return self.triangles.mean(axis=1)

    def quadrature_points(self) -> np.ndarray:
        """The degree-2 rule's three interior points of every patch, (n, 3, 3)."""
        return np.einsum("qk,nkd->nqd", _QUAD, self.triangles)

    def take(self, index) -> "Patches":
        return Patches(self.triangles[index], self.reflectance[index],
                       self.surface_index[index], self.face_index[index])

    def _cross(self) -> np.ndarray:
        t = self.triangles
        return np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])

    @classmethod
    def concatenate(cls, parts) -> "Patches":
        parts = list(parts)
        return cls(*(np.concatenate([getattr(p, f) for p in parts]) for f in
                     ("triangles", "reflectance", "surface_index", "face_index")))


def soup(meshes, reflectances) -> Patches:
    """One patch per non-degenerate face of each mesh (zero-area faces carry no light)."""
    parts = []
    for k, (mesh, rho) in enumerate(zip(meshes, reflectances)):
        tri = np.asarray(mesh.triangles, dtype=float)
        rho = np.broadcast_to(np.asarray(rho, dtype=float), (len(tri),))
        area2 = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
        keep = np.nonzero(area2 > 0)[0]
        parts.append(Patches(tri[keep], rho[keep].copy(), np.full(len(keep), k),
                             keep.astype(np.int64)))
    return Patches.concatenate(parts) if parts else Patches(
        np.zeros((0, 3, 3)), np.zeros(0), np.zeros(0, np.int64), np.zeros(0, np.int64))


def bisect(tri: np.ndarray) -> np.ndarray:
    """Split each triangle (n, 3, 3) across its longest edge: (2n, 3, 3), same winding.

    Children of triangle i are rows 2i and 2i + 1.
    """
    edges = np.stack([np.linalg.norm(tri[:, 1] - tri[:, 0], axis=1),
                      np.linalg.norm(tri[:, 2] - tri[:, 1], axis=1),
                      np.linalg.norm(tri[:, 0] - tri[:, 2], axis=1)], axis=1)
    first = np.argmax(edges, axis=1)  # the longest edge runs from vertex first to first + 1
    order = (first[:, None] + np.arange(3)[None, :]) % 3
    t = np.take_along_axis(tri, order[:, :, None], axis=1)  # cyclic shift keeps the winding
    mid = 0.5 * (t[:, 0] + t[:, 1])
    out = np.empty((2 * len(tri), 3, 3))
    out[0::2, 0], out[0::2, 1], out[0::2, 2] = t[:, 0], mid, t[:, 2]
    out[1::2, 0], out[1::2, 1], out[1::2, 2] = mid, t[:, 1], t[:, 2]
    return out


def longest_edge(tri: np.ndarray) -> np.ndarray:
    return np.max(np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=2), axis=1)


def split_patches(p: Patches, index: np.ndarray, times: int) -> Patches:
    """``p`` with patches ``index`` bisected ``times`` times (2**times children each)."""
    keep = np.ones(len(p), dtype=bool)
    keep[index] = False
    tri = p.triangles[index]
    for _ in range(times):
        tri = bisect(tri)
    rep = 2 ** times
    children = Patches(tri, np.repeat(p.reflectance[index], rep),
                       np.repeat(p.surface_index[index], rep), np.repeat(p.face_index[index], rep))
    return Patches.concatenate([p.take(np.nonzero(keep)[0]), children])


def split_to_size(p: Patches, max_edge_m: float) -> Patches:
    """Bisect until no patch edge is longer than ``max_edge_m`` (m)."""
    while True:
        big = np.nonzero(longest_edge(p.triangles) > max_edge_m * (1 + 1e-9))[0]
        if len(big) == 0:
            return p
        p = split_patches(p, big, 1)


def steep(direct_q: np.ndarray, reflectance: np.ndarray, areas_m2: np.ndarray,
          mean_lx: float) -> np.ndarray:
    """Indices of reflecting patches whose quadrature values (n, 3) spread steeply."""
    e = direct_q.mean(axis=1)
    spread = direct_q.max(axis=1) - direct_q.min(axis=1)
    return np.nonzero((reflectance > 0) & (areas_m2 > 0)
                      & (spread > REFINE_CONTRAST * np.maximum(e, mean_lx)))[0]
