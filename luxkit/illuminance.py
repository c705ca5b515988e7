"""Direct illuminance from placed luminaires, with shadows (point-source model).

A :class:`Luminaire` is a :class:`~luxkit.Distribution` placed in the world:
a position, an aim of its photometric axis and a spin about that axis (the
pose of :func:`luxkit.geometry.aim_rotation`), optionally a flux override and
a maintenance factor. :func:`illuminance` sums, over luminaires, the direct
illuminance that each point receives (standards brief sections 3.4 and 5.3)::

    v = Q - P,  d = |v|,  u = R^T v / d       (direction in the luminaire frame)
    E(Q) = I(u) max(0, n . (-v/d)) / d^2      (planar, on the surface of normal n)

and optionally the cylindrical and semi-cylindrical illuminance of a small
vertical (or any-axis) cylinder at the point::

    E_z  = I sin(eps) / (pi d^2)                     eps: angle of -v to the axis
    E_sz = I sin(eps) (1 + cos(phi)) / (pi d^2)      phi: azimuth of -v from the facing
                                                     direction, about the axis

Occluders (trimesh meshes) block light: each (point, luminaire) pair that
would contribute casts a ray from the point towards the luminaire; when the
first surface hit lies nearer than the luminaire the pair contributes nothing.
trimesh's ray interface is used, which is embree (``embreex``) when installed
and trimesh's pure-numpy intersector otherwise. Points are moved by a small
offset along their normal (towards the light) and along the ray, so points on
a mesh do not shadow themselves.

The intensity lookup is the exact model of :meth:`Distribution.intensity_at`
(bilinear on the expanded grid, the same pole rule), evaluated in a fused numba
kernel over points x luminaires with direct index arithmetic (a uniform bucket
table into the non-uniform angle grid), so results agree with
``intensity_at`` to floating-point rounding.

The pose, worked example
------------------------
A type C downlight at P = (0, 0, 3) aimed straight down (``aim=(0, 0, 0)`` or
``direction=(0, 0, -1)``, the default) has R = identity: C0 points along +x
and C90 along +y, so the floor point (1, 0, 0) receives
``I(C=0, gamma=18.43) cos^3(18.43) / 3^2``. With ``spin_deg=90`` (right-hand
rule about the aim, i.e. clockwise seen from above for a downlight), local +x
goes to world -y: the floor point (0, -1, 0) now receives ``I(C=0, ...)`` and
(1, 0, 0) receives ``I(C=90, ...)``. Aimed at (2, 0, 0) instead, the
photometric axis tilts towards +x by the shortest rotation (about +y, 33.7
degrees), and C0 still lies in the x-z plane. Aiming straight up is the half
turn about world x (C0 stays on +x, C90 goes to -y).

References
----------
IES LM-72 (aiming), CIE 140 / EN 13201-3 (cylindrical and semi-cylindrical
illuminance), EN 12464-1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from . import geometry
from .distribution import Distribution
from .errors import InputError

__all__ = ["Luminaire", "illuminance", "MODES", "intensity_towards", "luminous_flux_lm",
           "Occluder"]

#: The illuminance kinds :func:`illuminance` computes (``mode=``).
MODES = {"planar": 0, "cylindrical": 1, "semicylindrical": 2}

#: Offset (m) of ray origins from the surface, along the normal and along the ray.
SHADOW_OFFSET_M = 1e-4

_DEFAULT_CHUNK = 1 << 18


# ---------------------------------------------------------------------------
# placed luminaires
# ---------------------------------------------------------------------------

def _vector3(value, what: str) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be 3 numbers, found {value!r}") from None
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise InputError(f"{what} must be 3 finite numbers, found {value!r}")
    return a


def luminous_flux_lm(dist: Distribution, *, step_deg: float = 0.25) -> float:
    """Total luminous flux (lm) of a distribution, integrating its intensity model.

    Midpoint rule over the whole sphere in the file's own angles with
    ``sin(gamma) dgamma dC`` (type C) or ``cos(V) dV dH`` (types A, B).

    >>> g = np.arange(0.0, 91.0, 5.0)
    >>> d = Distribution.from_arrays([0.0], g, 100 * np.cos(np.radians(g))[None, :])
    >>> round(luminous_flux_lm(d) / (100 * math.pi), 3)   # Lambertian: pi I0
    1.0
    """
    n_v = int(round(180.0 / step_deg))
    n_h = int(round(360.0 / step_deg))
    dv = 180.0 / n_v
    dh = 360.0 / n_h
    h = (np.arange(n_h) + 0.5) * dh
    if dist.photometric_type == "C":
        v = (np.arange(n_v) + 0.5) * dv
        w = np.sin(np.radians(v))
    else:
        h = h - 180.0
        v = (np.arange(n_v) + 0.5) * dv - 90.0
        w = np.cos(np.radians(v))
    total = 0.0
    for rows in np.array_split(np.arange(n_h), max(1, n_h // 180)):
        cd = dist.intensity_native(h[rows][:, None], v[None, :])
        total += float((cd * w).sum())
    return total * math.radians(dh) * math.radians(dv)


@dataclass(frozen=True, eq=False)
class Luminaire:
    """A distribution placed in the world.

    Parameters
    ----------
    dist : Distribution
        The intensity distribution (its operating factors apply, e.g. the
        ballast factor of an IES file).
    position : (3,) float
        Photometric centre in world metres.
    aim : (3,) float, optional
        A target **point** the photometric axis points at (gamma = 0 for type C,
        H = V = 0 for types A and B). Give at most one of ``aim`` and
        ``direction``.
    direction : (3,) float, optional
        The world **direction** of the photometric axis (need not be unit).
        Default: the untilted pose (R = identity: -z for types B and C, +x for
        type A).
    spin_deg : float
        Rotation about the photometric axis (right-hand rule about the aim
        direction), applied after the aim; see :func:`luxkit.geometry.aim_rotation`.
    flux_lm : float, optional
        Override of the luminaire's total flux: intensities are scaled so that
        the distribution emits ``flux_lm`` lumens in all.
    maintenance_factor : float
        Multiplies every intensity (0 < MF <= 1 typically).
    name : str
        A label for reports.

    Examples
    --------
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[100.0, 100.0, 100.0]])
    >>> lum = Luminaire(d, position=(0, 0, 2.0))
    >>> illuminance([[0, 0, 0]], [[0, 0, 1]], [lum]).round(6).tolist()
    [25.0]
    >>> Luminaire(d, position=(0, 0, 3), aim=(0, 0, 0), spin_deg=90).rotation.round(6) @ [1, 0, 0]
    array([ 0., -1.,  0.])
    """

    dist: Distribution
    position: np.ndarray
    aim: np.ndarray | None = None
    direction: np.ndarray | None = None
    spin_deg: float = 0.0
    flux_lm: float | None = None
    maintenance_factor: float = 1.0
    name: str = ""
    rotation: np.ndarray = field(init=False, repr=False)
    scale: float = field(init=False, repr=False)

    def __post_init__(self):
        if not isinstance(self.dist, Distribution):
            raise InputError(f"dist must be a luxkit Distribution, found "
                             f"{type(self.dist).__name__}")
        pos = _vector3(self.position, "position")
        object.__setattr__(self, "position", pos)
        if self.aim is not None and self.direction is not None:
            raise InputError("give either aim (a target point) or direction, not both")
        if self.aim is not None:
            target = _vector3(self.aim, "aim")
            object.__setattr__(self, "aim", target)
            axis = target - pos
            if not np.any(axis):
                raise InputError(f"aim point {target.tolist()} is the luminaire position")
        elif self.direction is not None:
            axis = _vector3(self.direction, "direction")
            object.__setattr__(self, "direction", axis)
        else:
            axis = geometry.photometric_axis(self.dist.photometric_type)
        try:
            spin = float(self.spin_deg)
        except (TypeError, ValueError):
            raise InputError(f"spin_deg must be a number, found {self.spin_deg!r}") from None
        if not math.isfinite(spin):
            raise InputError(f"spin_deg must be finite, found {self.spin_deg!r}")
        object.__setattr__(self, "spin_deg", spin)
        rot = geometry.aim_rotation(axis, spin, self.dist.photometric_type)
        object.__setattr__(self, "rotation", rot)
        mf = float(self.maintenance_factor)
        if not math.isfinite(mf) or mf < 0:
            raise InputError(f"maintenance_factor must be a finite number >= 0, found "
                             f"{self.maintenance_factor!r}")
        scale = mf
        if self.flux_lm is not None:
            flux = float(self.flux_lm)
            if not math.isfinite(flux) or flux < 0:
                raise InputError(f"flux_lm must be a finite number >= 0, found {self.flux_lm!r}")
            base = luminous_flux_lm(self.dist)
            if base <= 0:
                raise InputError("cannot override the flux of a distribution that emits nothing")
            scale *= flux / base
        object.__setattr__(self, "scale", scale)

    @property
    def aim_direction(self) -> np.ndarray:
        """Unit world direction of the photometric axis."""
        return self.rotation @ geometry.photometric_axis(self.dist.photometric_type)

    def intensity_towards(self, points) -> np.ndarray:
        """Intensity in cd (scale applied) towards world points (..., 3), via the model."""
        v = np.asarray(points, dtype=float) - self.position
        return self.dist.intensity_at(v @ self.rotation) * self.scale


def intensity_towards(luminaire: Luminaire, points) -> np.ndarray:
    """Intensity in cd that ``luminaire`` sends towards world ``points`` (..., 3)."""
    return luminaire.intensity_towards(points)


# ---------------------------------------------------------------------------
# the fast evaluator: tables for the numba kernel
# ---------------------------------------------------------------------------

_PTYPE = {"C": 0, "B": 1, "A": 2}
_NBINS = 4096


def _bucket_table(grid: np.ndarray, nbins: int):
    """Start indices for the segment search on ``grid`` (searchsorted 'left' - 1).

    Bin k covers [g0 + k w, g0 + (k + 1) w); its entry is the number of grid
    values below the bin's lower edge minus one, computed one bin early so it
    never overshoots; the kernel walks forward from there.
    """
    g0, g1 = float(grid[0]), float(grid[-1])
    width = (g1 - g0) / nbins if g1 > g0 else 1.0
    edges = g0 + (np.arange(nbins) - 1) * width
    table = (np.searchsorted(grid, edges, side="left") - 1).astype(np.int64)
    table = np.maximum(table, -1)
    return table, g0, 1.0 / width


class _Packed:
    """All distributions of a set of luminaires flattened for the kernel."""

    def __init__(self, luminaires: Sequence[Luminaire]):
        dists: list[Distribution] = []
        index: dict[int, int] = {}
        lum_dist = np.empty(len(luminaires), dtype=np.int64)
        for k, lum in enumerate(luminaires):
            key = id(lum.dist)
            if key not in index:
                index[key] = len(dists)
                dists.append(lum.dist)
            lum_dist[k] = index[key]
        ints = np.zeros((len(dists), 8), dtype=np.int64)
        floats = np.zeros((len(dists), 6), dtype=float)
        hs, vs, cds, hts, vts = [], [], [], [], []
        oh = ov = ocd = oht = ovt = 0
        for k, d in enumerate(dists):
            h, v, cd = d.h_deg, d.v_deg, d.intensity_cd
            ht, h0, hinv = _bucket_table(h, _NBINS)
            vt, v0, vinv = _bucket_table(v, _NBINS)
            lo, hi = d._pole_values
            ints[k] = [_PTYPE[d.photometric_type], len(h), len(v), oh, ov, ocd, oht, ovt]
            floats[k] = [h0, hinv, v0, vinv, lo, hi]
            hs.append(h)
            vs.append(v)
            cds.append(np.ascontiguousarray(cd, dtype=float).ravel())
            hts.append(ht)
            vts.append(vt)
            oh += len(h)
            ov += len(v)
            ocd += cd.size
            oht += len(ht)
            ovt += len(vt)
        self.ints = ints
        self.floats = floats
        self.h = np.concatenate(hs)
        self.v = np.concatenate(vs)
        self.cd = np.concatenate(cds)
        self.htab = np.concatenate(hts)
        self.vtab = np.concatenate(vts)
        self.lum_dist = lum_dist
        self.lum_pos = np.array([lum.position for lum in luminaires], dtype=float).reshape(-1, 3)
        self.lum_rot = np.array([lum.rotation.ravel() for lum in luminaires],
                                dtype=float).reshape(-1, 9)
        self.lum_scale = np.array([lum.scale for lum in luminaires], dtype=float)

    def subset(self, k: int):
        """Luminaire arrays for luminaire k alone."""
        return (self.lum_pos[k:k + 1], self.lum_rot[k:k + 1], self.lum_dist[k:k + 1],
                self.lum_scale[k:k + 1])


# The kernels are plain functions here, compiled by numba on first use (numba is
# imported lazily so ``import luxkit`` stays quick; the compiled code is cached on
# disk). They call each other through these module globals, which _kernels()
# rebinds to the compiled versions before compiling.
prange = range


def _segment(grid, off, n, tab, otab, g0, inv, x):
    """Segment i (searchsorted 'left' - 1, clipped) and fraction t of x on a grid."""
    if n == 1:
        return 0, 0.0
    k = int((x - g0) * inv)
    if k < 0:
        k = 0
    elif k >= _NBINS:
        k = _NBINS - 1
    i = tab[otab + k]
    while i + 1 < n and grid[off + i + 1] < x:
        i += 1
    if i < 0:
        i = 0
    elif i > n - 2:
        i = n - 2
    d = grid[off + i + 1] - grid[off + i]
    if d > 0:
        t = (x - grid[off + i]) / d
        if t < 0.0:
            t = 0.0
        elif t > 1.0:
            t = 1.0
    else:
        t = 0.0
    return i, t


def _intensity(ints, floats, hgrid, vgrid, cd, htab, vtab, di, x, y, z):
    """Intensity (cd, no luminaire scale) of distribution di towards local (x, y, z)."""
    ptype = ints[di, 0]
    nh = ints[di, 1]
    nv = ints[di, 2]
    rad2deg = 180.0 / math.pi
    if ptype == 0:
        h = math.atan2(y, x) * rad2deg
        h = h % 360.0
        v = math.atan2(math.hypot(x, y), -z) * rad2deg
        v_lo = 0.0
        v_hi = 180.0
    else:
        if ptype == 1:
            h = math.atan2(y, -z) * rad2deg
            v = math.atan2(x, math.hypot(y, z)) * rad2deg
        else:
            h = math.atan2(y, x) * rad2deg
            v = math.atan2(z, math.hypot(x, y)) * rad2deg
        h = (h + 180.0) % 360.0 - 180.0
        v_lo = -90.0
        v_hi = 90.0
    if v == v_lo:
        return floats[di, 4]
    if v == v_hi:
        return floats[di, 5]
    i, t = _segment(hgrid, ints[di, 3], nh, htab, ints[di, 6], floats[di, 0],
                    floats[di, 1], h)
    j, u = _segment(vgrid, ints[di, 4], nv, vtab, ints[di, 7], floats[di, 2],
                    floats[di, 3], v)
    i1 = i + 1
    if i1 > nh - 1:
        i1 = nh - 1
    o = ints[di, 5]
    a = cd[o + i * nv + j]
    b = cd[o + i * nv + j + 1]
    c = cd[o + i1 * nv + j]
    e = cd[o + i1 * nv + j + 1]
    return (1 - t) * ((1 - u) * a + u * b) + t * ((1 - u) * c + u * e)


def _illum(points, normals, mode, axis, lpos, lrot, ldist, lscale, ints, floats, hgrid,
           vgrid, cd, htab, vtab, out):
    """out[p] += sum over luminaires of I geo / d^2 (the fused kernel)."""
    n = points.shape[0]
    nl = lpos.shape[0]
    inv_pi = 1.0 / math.pi
    for p in prange(n):
        qx = points[p, 0]
        qy = points[p, 1]
        qz = points[p, 2]
        nx = normals[p, 0]
        ny = normals[p, 1]
        nz = normals[p, 2]
        acc = 0.0
        for k in range(nl):
            wx = lpos[k, 0] - qx
            wy = lpos[k, 1] - qy
            wz = lpos[k, 2] - qz
            d2 = wx * wx + wy * wy + wz * wz
            if d2 == 0.0:
                continue
            d = math.sqrt(d2)
            if mode == 0:
                geo = (nx * wx + ny * wy + nz * wz) / d
            else:
                aw = (axis[0] * wx + axis[1] * wy + axis[2] * wz) / d
                s2 = 1.0 - aw * aw
                sin_eps = math.sqrt(s2) if s2 > 0.0 else 0.0
                if mode == 1:
                    geo = sin_eps * inv_pi
                else:
                    # facing direction f (unit, perpendicular to the axis):
                    # sin(eps) (1 + cos(phi)) = |w_perp| + f . w_perp
                    geo = (sin_eps + (nx * wx + ny * wy + nz * wz) / d) * inv_pi
            if geo <= 0.0:
                continue
            # local direction of Q - P = -w: R^T (-w)
            lx = -(lrot[k, 0] * wx + lrot[k, 3] * wy + lrot[k, 6] * wz)
            ly = -(lrot[k, 1] * wx + lrot[k, 4] * wy + lrot[k, 7] * wz)
            lz = -(lrot[k, 2] * wx + lrot[k, 5] * wy + lrot[k, 8] * wz)
            cdv = _intensity(ints, floats, hgrid, vgrid, cd, htab, vtab, ldist[k],
                             lx, ly, lz)
            acc += cdv * lscale[k] * geo / d2
        out[p] += acc


def _directions_cd(ints, floats, hgrid, vgrid, cd, htab, vtab, di, dirs, out):
    for p in range(dirs.shape[0]):
        out[p] = _intensity(ints, floats, hgrid, vgrid, cd, htab, vtab, di,
                            dirs[p, 0], dirs[p, 1], dirs[p, 2])


def _kernels():
    """Compile (once; cached on disk) the numba kernels."""
    global _KERNELS, _segment, _intensity, prange
    if _KERNELS is not None:
        return _KERNELS
    try:
        import numba
    except ImportError:  # pragma: no cover - numba is a dependency
        raise InputError("luxkit.illuminance needs numba: pip install numba") from None
    prange = numba.prange
    _segment = numba.njit(cache=True)(_segment)
    _intensity = numba.njit(cache=True)(_intensity)
    illum = numba.njit(cache=True, parallel=True)(_illum)
    directions = numba.njit(cache=True)(_directions_cd)
    _KERNELS = (illum, directions)
    return _KERNELS


_KERNELS = None


def _fast_intensity_at(dist: Distribution, directions) -> np.ndarray:
    """The kernel's intensity lookup (cd) for local directions (n, 3); for tests."""
    lum = Luminaire(dist, position=(0.0, 0.0, 0.0))
    packed = _Packed([lum])
    dirs = np.ascontiguousarray(np.asarray(directions, dtype=float).reshape(-1, 3))
    out = np.empty(len(dirs))
    _kernels()[1](packed.ints, packed.floats, packed.h, packed.v, packed.cd, packed.htab,
                  packed.vtab, 0, dirs, out)
    return out


# ---------------------------------------------------------------------------
# occluders
# ---------------------------------------------------------------------------

class Occluder:
    """Meshes that block light, with a first-hit ray query.

    Parameters
    ----------
    meshes : trimesh.Trimesh or sequence of them
        Combined into one mesh. trimesh's ray interface is used: embree when
        ``embreex`` is installed, the pure-numpy intersector otherwise
        (``use_embree=False`` forces the fallback).
    """

    def __init__(self, meshes, *, use_embree: bool | None = None):
        import trimesh

        if isinstance(meshes, Occluder):
            meshes = [meshes.mesh]
        if isinstance(meshes, trimesh.Trimesh):
            meshes = [meshes]
        meshes = list(meshes)
        for m in meshes:
            if not isinstance(m, trimesh.Trimesh):
                raise InputError(f"occluders must be trimesh.Trimesh meshes, found "
                                 f"{type(m).__name__}")
        meshes = [m for m in meshes if len(m.faces)]
        self.mesh = trimesh.util.concatenate(meshes) if len(meshes) > 1 else (
            meshes[0] if meshes else None)
        self._ray = None
        if self.mesh is not None:
            if use_embree is None:
                self._ray = self.mesh.ray
            elif use_embree:
                from trimesh.ray import ray_pyembree

                self._ray = ray_pyembree.RayMeshIntersector(self.mesh)
            else:
                from trimesh.ray import ray_triangle

                self._ray = ray_triangle.RayMeshIntersector(self.mesh)

    @property
    def backend(self) -> str:
        """``"embree"``, ``"numpy"`` or ``"none"`` (no faces)."""
        if self._ray is None:
            return "none"
        return "embree" if "pyembree" in type(self._ray).__module__ else "numpy"

    def blocked(self, origins, directions, distances) -> np.ndarray:
        """True where a ray (unit ``directions``) hits a face nearer than ``distances``."""
        n = len(origins)
        if self._ray is None or n == 0:
            return np.zeros(n, dtype=bool)
        tri = np.asarray(self._ray.intersects_first(origins, directions))
        hit = tri >= 0
        if not hit.any():
            return hit
        idx = np.nonzero(hit)[0]
        f = tri[idx]
        normal = self.mesh.face_normals[f]
        v0 = self.mesh.triangles[f, 0, :]
        denom = np.einsum("ij,ij->i", normal, directions[idx])
        num = np.einsum("ij,ij->i", normal, v0 - origins[idx])
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(np.abs(denom) > 1e-12, num / denom, 0.0)
        out = np.zeros(n, dtype=bool)
        out[idx] = t < distances[idx] - SHADOW_OFFSET_M
        return out


# ---------------------------------------------------------------------------
# the public computation
# ---------------------------------------------------------------------------

def _as_points(points, what: str) -> np.ndarray:
    try:
        a = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be an array of numbers (n, 3)") from None
    if a.ndim == 1 and a.shape == (3,):
        a = a[None, :]
    if a.ndim != 2 or a.shape[1] != 3:
        raise InputError(f"{what} must have shape (n, 3), found {a.shape}")
    if not np.all(np.isfinite(a)):
        bad = int(np.nonzero(~np.isfinite(a).all(axis=1))[0][0])
        raise InputError(f"{what} must be finite; row {bad} is {a[bad].tolist()}")
    return np.ascontiguousarray(a)


def _unit_rows(a: np.ndarray, what: str) -> np.ndarray:
    n = np.linalg.norm(a, axis=1)
    if np.any(n == 0):
        bad = int(np.nonzero(n == 0)[0][0])
        raise InputError(f"{what} must be non-zero vectors; row {bad} is zero")
    return np.ascontiguousarray(a / n[:, None])


def illuminance(points, normals, luminaires, occluders=None, *, mode: str = "planar",
                axis=(0.0, 0.0, 1.0), chunk_size: int = _DEFAULT_CHUNK,
                progress: Callable[[int, int], None] | None = None) -> np.ndarray:
    """Direct illuminance in lux at points, summed over luminaires.

    Parameters
    ----------
    points : (n, 3) float
        World points in metres.
    normals : (n, 3) float or (3,) float or None
        ``mode="planar"``: the normal of the receiving surface at each point
        (need not be unit; one vector broadcasts). ``"semicylindrical"``: the
        direction the half-cylinder faces (projected perpendicular to ``axis``).
        ``"cylindrical"``: ignored (may be None).
    luminaires : Luminaire or sequence of Luminaire
    occluders : trimesh.Trimesh, sequence of them, or Occluder, optional
        Meshes that cast shadows.
    mode : {"planar", "cylindrical", "semicylindrical"}
        Planar illuminance on the surface of each normal, or the mean
        illuminance on a small cylinder / half-cylinder with axis ``axis``.
    axis : (3,) float
        Cylinder axis for the cylindrical modes (default vertical).
    chunk_size : int
        Points per chunk; memory stays O(chunk_size) besides the inputs and
        the result.
    progress : callable(done, total), optional
        Called after each chunk with the number of point-luminaire pairs done.

    Returns
    -------
    (n,) float
        Illuminance in lux.

    Examples
    --------
    An isotropic 1000 cd source 2 m above the floor, at the foot and 2 m aside
    (E = I cos^3(gamma) / h^2):

    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[1000.0, 1000.0]])
    >>> lum = Luminaire(d, position=(0, 0, 2))
    >>> illuminance([[0, 0, 0], [2, 0, 0]], [0, 0, 1], [lum]).round(3).tolist()
    [250.0, 88.388]
    """
    if mode not in MODES:
        raise InputError(f"mode must be one of {', '.join(MODES)}; found {mode!r}")
    code = MODES[mode]
    pts = _as_points(points, "points")
    n = len(pts)
    if code == 1 and normals is None:
        nrm = np.zeros((n, 3))
    else:
        if normals is None:
            raise InputError(f"normals are required for mode={mode!r}")
        nrm = np.asarray(normals, dtype=float)
        if nrm.shape == (3,):
            nrm = np.broadcast_to(nrm, (n, 3))
        nrm = _as_points(nrm, "normals")
        if len(nrm) != n:
            raise InputError(f"normals must have one row per point: {n} points, "
                             f"{len(nrm)} normals")
        nrm = _unit_rows(nrm, "normals")
    ax = _vector3(axis, "axis")
    if not np.any(ax):
        raise InputError("axis must be a non-zero vector")
    ax = ax / np.linalg.norm(ax)
    if code == 2:
        nrm = nrm - np.outer(nrm @ ax, ax)
        nrm = _unit_rows(nrm, "semicylinder facing directions (perpendicular to the axis)")
    if isinstance(luminaires, Luminaire):
        luminaires = [luminaires]
    luminaires = list(luminaires)
    for lum in luminaires:
        if not isinstance(lum, Luminaire):
            raise InputError(f"luminaires must be Luminaire objects, found {type(lum).__name__}")
    out = np.zeros(n)
    if n == 0 or not luminaires:
        return out
    chunk = max(1, int(chunk_size))
    packed = _Packed(luminaires)
    kern = _kernels()[0]
    tables = (packed.ints, packed.floats, packed.h, packed.v, packed.cd, packed.htab,
              packed.vtab)
    occ = None
    if occluders is not None:
        occ = occluders if isinstance(occluders, Occluder) else Occluder(occluders)
        if occ.backend == "none":
            occ = None
    total = n * len(luminaires)
    done = 0
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        p = pts[start:stop]
        q = nrm[start:stop]
        if occ is None:
            kern(p, q, code, ax, packed.lum_pos, packed.lum_rot, packed.lum_dist,
                 packed.lum_scale, *tables, out[start:stop])
        else:
            part = np.empty(stop - start)
            for k in range(len(luminaires)):
                part[:] = 0.0
                kern(p, q, code, ax, *packed.subset(k), *tables, part)
                lit = np.nonzero(part > 0.0)[0]
                if len(lit):
                    out[start:stop] += _shadowed(part, lit, p, q, code, packed.lum_pos[k], occ)
                done += stop - start
                if progress is not None:
                    progress(done, total)
            continue
        done += (stop - start) * len(luminaires)
        if progress is not None:
            progress(done, total)
    return out


def _shadowed(part, lit, p, q, code, lum_pos, occ: Occluder) -> np.ndarray:
    """``part`` with the occluded entries among ``lit`` set to zero."""
    origin = p[lit]
    w = lum_pos - origin
    dist = np.linalg.norm(w, axis=1)
    w /= dist[:, None]
    if code == 0:
        # move off the surface on the lit side
        origin = origin + SHADOW_OFFSET_M * q[lit]
    origin = origin + SHADOW_OFFSET_M * w
    dist = dist - SHADOW_OFFSET_M
    blocked = occ.blocked(origin, w, dist)
    part[lit[blocked]] = 0.0
    return part
