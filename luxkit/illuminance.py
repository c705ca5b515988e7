"""Direct illuminance from placed luminaires, with shadows (point-source model).

A :class:`Luminaire` is a :class:`~luxkit.Distribution` placed in the world:
a position, an aim of its photometric axis and a spin about that axis (the
pose of :func:`luxkit.geometry.aim_rotation`), optionally a flux override and
a maintenance factor. :func:`illuminance` sums, over luminaires, the direct
illuminance that each point receives (the point-source inverse-square and
cosine laws; CIE 140 / EN 13201-3 for the cylindrical kinds)::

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
Shadow rays are embree occlusion queries (``embreex``, the engine of trimesh's
ray interface) limited to the segment when embreex is installed, and a
pure-numpy Moller-Trumbore test otherwise (trimesh's own fallback needs rtree).
Ray origins are moved by a small offset along their normal (towards the light)
and along the ray, so points on a mesh do not shadow themselves.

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
photometric axis tilts towards +x by the shortest rotation (33.69 degrees about
-y): local +x (C0) turns to (0.832, 0, 0.555), so the C0-C180 plane is the x-z
plane with C0 on the far side of the target, and C90 stays on +y. Aiming straight up is the half
turn about world x (C0 stays on +x, C90 goes to -y).

A file with LM-63 TILT data gets the factor of its installed tilt, the angle of
the aim from straight down: a floodlight aimed at 45 degrees below the
horizontal has ``tilt_deg = 45`` and every intensity is multiplied by
``dist.meta.tilt.factor(45)`` (see :attr:`Luminaire.tilt_factor`).

References
----------
IES LM-72 (aiming), CIE 140 / EN 13201-3 (cylindrical and semi-cylindrical
illuminance), EN 12464-1.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np
import numpy.typing as npt

from . import _jit, geometry
from ._checks import check_number
from .distribution import MAX_INTENSITY_CD, Distribution, require_distribution
from .errors import InputError, LuxkitWarning
from .geometry import as_point3, as_points, as_vector3, unit_rows, unit_vector
from .light.area import AreaModel, area_model
from .light.near_field import NearFieldLog, plan, record
from .photometry import luminous_flux

__all__ = ["Luminaire", "illuminance", "luminaire_list", "MODES", "Occluder", "check_mesh"]

#: The illuminance kinds :func:`illuminance` computes (``mode=``).
MODES = {"planar": 0, "cylindrical": 1, "semicylindrical": 2}

#: Offset (m) of ray origins from the surface, along the normal and along the ray.
SHADOW_OFFSET_M = 1e-4

_DEFAULT_CHUNK = 1 << 18

# (cn, cs) of the kernel's geometric factor cn (n . w)/d + cs sin(eps), per mode
_GEO_WEIGHTS = {0: (1.0, 0.0), 1: (0.0, 1.0 / math.pi), 2: (1.0 / math.pi, 1.0 / math.pi)}


# ---------------------------------------------------------------------------
# placed luminaires
# ---------------------------------------------------------------------------

#: Nearer than this (m) to a luminaire's photometric centre a point gets no light from
#: it: the point-source model (E = I / d^2) means nothing there, and E stays finite
#: (at most MAX_INTENSITY_CD / MIN_DISTANCE_M^2 = 1e24 lx).
MIN_DISTANCE_M = 1e-6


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
        the distribution emits ``flux_lm`` lumens in all (the luminaire flux,
        for relative and absolute files alike; the maintenance and tilt factors
        then multiply it).
    maintenance_factor : float
        Multiplies every intensity, 0 < MF <= 1.
    name : str
        A label for reports.
    point_source : bool
        True: always the point-source model, even next to a large luminous
        opening. False (default): a file with a luminous opening emits from it
        (:mod:`luxkit.light`: sub-sources over the opening) at points nearer
        than :func:`luxkit.light.near_field.far_distance_m`, and is a point
        source beyond; a file without an opening is always a point source.

    Attributes
    ----------
    rotation : (3, 3) float
        Luminaire frame -> world.
    tilt_deg : float
        Installed tilt: the angle of the luminaire's vertical axis (local z)
        from the world vertical, i.e. for types B and C the angle of the aim
        from straight down (0 for an untilted downlight, 180 aimed straight up).
    tilt_factor : float
        The LM-63 TILT factor at ``tilt_deg`` (``dist.meta.tilt.factor``,
        linear in the table, a table ending at 90 folded over 90..180), 1
        without tilt data. The same angle is used for every lamp-to-luminaire
        geometry: exact for geometry 1 (lamp vertical) in any aim, and for
        geometries 2 and 3 (lamp horizontal along C0-C180 / C90-C270) when the
        luminaire is tilted about its C0-C180 axis, the case LM-63 describes.
        Radiance's ies2rad agrees for geometry 1; for 2 and 3 it uses other
        angles (it reads an untilted geometry-3 luminaire at tilt 90).
    scale : float
        Everything that multiplies the distribution's candela: maintenance
        factor x flux override x tilt factor.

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
    position: npt.ArrayLike
    aim: npt.ArrayLike | None = None
    direction: npt.ArrayLike | None = None
    spin_deg: float = 0.0
    flux_lm: float | None = None
    maintenance_factor: float = 1.0
    name: str = ""
    point_source: bool = False
    rotation: np.ndarray = field(init=False, repr=False)
    scale: float = field(init=False, repr=False)
    tilt_deg: float = field(init=False, repr=False)
    tilt_factor: float = field(init=False, repr=False)

    def __post_init__(self):
        require_distribution(self.dist)
        pos = as_point3(self.position, "position")
        object.__setattr__(self, "position", pos)
        if self.aim is not None and self.direction is not None:
            raise InputError("give either aim (a target point) or direction, not both")
        if self.aim is not None:
            target = as_point3(self.aim, "aim")
            object.__setattr__(self, "aim", target)
            axis = target - pos
            if not np.any(axis):
                raise InputError(f"aim point {target.tolist()} is the luminaire position")
        elif self.direction is not None:
            axis = as_vector3(self.direction, "direction")
            object.__setattr__(self, "direction", axis)
        else:
            axis = geometry.photometric_axis(self.dist.photometric_type)
        spin = check_number(self.spin_deg, "spin_deg")
        object.__setattr__(self, "spin_deg", spin)
        rot = geometry.aim_rotation(axis, spin, self.dist.photometric_type)
        object.__setattr__(self, "rotation", rot)
        mf = check_number(self.maintenance_factor, "maintenance_factor", low=0.0, high=1.0,
                          low_open=True)
        scale = mf
        if self.flux_lm is not None:
            flux = check_number(self.flux_lm, "flux_lm", low=0.0, low_open=True)
            base = luminous_flux(self.dist)
            if base <= 0:
                raise InputError("cannot override the flux of a distribution that emits nothing")
            scale *= flux / base
            peak = self.dist.max_intensity_cd * scale
            if not peak <= MAX_INTENSITY_CD:
                raise InputError(f"flux_lm {flux:g} lm gives a largest intensity of {peak:g} "
                                 f"cd, above {MAX_INTENSITY_CD:g} cd")
        # LM-63 TILT: the factor of the installed tilt, the angle of the luminaire's
        # vertical axis (local z) from the world vertical; for types B and C that is the
        # angle of the aim from straight down
        tilt_deg = math.degrees(math.acos(min(1.0, max(-1.0, float(rot[2, 2])))))
        tilt = getattr(self.dist.meta, "tilt", None)
        tilt_factor = 1.0 if tilt is None else float(tilt.factor(tilt_deg))
        object.__setattr__(self, "tilt_deg", tilt_deg)
        object.__setattr__(self, "tilt_factor", tilt_factor)
        object.__setattr__(self, "scale", scale * tilt_factor)
        if not isinstance(self.point_source, (bool, np.bool_)):
            raise InputError(f"point_source must be True or False, found {self.point_source!r}")
        object.__setattr__(self, "point_source", bool(self.point_source))

    @property
    def area(self) -> AreaModel | None:
        """The luminous opening as an area source (:func:`luxkit.light.area.area_model`),
        or None: a point source (``point_source=True`` or no opening in the file)."""
        return None if self.point_source else area_model(self.dist)

    @property
    def aim_direction(self) -> np.ndarray:
        """Unit world direction of the photometric axis."""
        return self.rotation @ geometry.photometric_axis(self.dist.photometric_type)

    def intensity_towards(self, points) -> np.ndarray:
        """Intensity in cd (scale applied) towards world points (..., 3), via the model."""
        v = np.asarray(points, dtype=float) - self.position
        return self.dist.intensity_at(v @ self.rotation) * self.scale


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
        self._tables(dists)
        self.lum_dist = lum_dist
        self.lum_pos = np.array([lum.position for lum in luminaires], dtype=float).reshape(-1, 3)
        self.lum_rot = np.array([lum.rotation.ravel() for lum in luminaires],
                                dtype=float).reshape(-1, 9)
        self.lum_scale = np.array([lum.scale for lum in luminaires], dtype=float)

    def with_sources(self, positions: np.ndarray, rotation: np.ndarray, dist_index: np.ndarray,
                     scales: np.ndarray) -> "_Packed":
        """These tables with other point sources: positions (m, 3), one rotation (3, 3),
        the index of each one's distribution in the tables, scales (m,)."""
        new = object.__new__(_Packed)
        new.__dict__.update(self.__dict__)
        m = len(positions)
        new.lum_pos = np.ascontiguousarray(positions, dtype=float).reshape(-1, 3)
        new.lum_rot = np.ascontiguousarray(np.tile(np.asarray(rotation, dtype=float).ravel(),
                                                   (m, 1)))
        new.lum_dist = np.ascontiguousarray(dist_index, dtype=np.int64)
        new.lum_scale = np.ascontiguousarray(scales, dtype=float)
        return new

    @classmethod
    def of_distributions(cls, dists: Sequence[Distribution]) -> "_Packed":
        """The kernel's tables of ``dists`` (no sources yet: see :meth:`with_sources`)."""
        new = object.__new__(cls)
        new._tables(list(dists))
        return new

    def _tables(self, dists: list[Distribution]) -> None:
        ints = np.zeros((len(dists), 8), dtype=np.int64)
        floats = np.zeros((len(dists), 8), dtype=float)
        hs, vs, cds, hts, vts = [], [], [], [], []
        oh = ov = ocd = oht = ovt = 0
        for k, d in enumerate(dists):
            h, v, cd = d.h_deg, d.v_deg, d.intensity_cd
            ht, h0, hinv = _bucket_table(h, _NBINS)
            vt, v0, vinv = _bucket_table(v, _NBINS)
            lo, hi = d.pole_values_cd
            ints[k] = [_PTYPE[d.photometric_type], len(h), len(v), oh, ov, ocd, oht, ovt]
            v_lo, v_hi = (0.0, 180.0) if d.photometric_type == "C" else (-90.0, 90.0)
            floats[k] = [h0, hinv, v0, vinv, lo, hi, v_lo, v_hi]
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

    def subset(self, k: int):
        """Luminaire arrays for luminaire k alone."""
        return (self.lum_pos[k:k + 1], self.lum_rot[k:k + 1], self.lum_dist[k:k + 1],
                self.lum_scale[k:k + 1])


# The kernels are plain functions here, compiled by numba on first use (numba is
# imported lazily so ``import luxkit`` stays quick; the compiled code is cached on
# disk). They call each other through these module globals, which _kernels()
# rebinds to the compiled versions before compiling.
prange = range


def _segment(grid, n, tab, nbins, g0, inv, x):
    """Segment i (searchsorted 'left' - 1, clipped to [0, n - 2]) and fraction t of x.

    Written without early returns (a single-value grid, n == 1, gives (0, 0.0) through
    the clips): inlined in the kernel's loops, a branch out of the function keeps
    LLVM from interleaving the iterations (2x slower).
    """
    k = int((x - g0) * inv)
    k = 0 if k < 0 else (nbins - 1 if k >= nbins else k)
    i = tab[k]
    while i + 1 < n and grid[i + 1] < x:
        i += 1
    i = min(i, n - 2)
    i = max(i, 0)
    i1 = min(i + 1, n - 1)
    d = grid[i1] - grid[i]
    t = (x - grid[i]) / d if d > 0 else 0.0
    t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
    return i, t


def _interp(hg, vg, cd, ht, vt, nh, nv, nbins, h0, hinv, v0, vinv, lo, hi, v_lo, v_hi, h, v):
    """The model's bilinear intensity at native (h, v) (the pole rule at v_lo, v_hi)."""
    i, t = _segment(hg, nh, ht, nbins, h0, hinv, h)
    j, u = _segment(vg, nv, vt, nbins, v0, vinv, v)
    i1 = i + 1 if i + 1 < nh else nh - 1
    value = ((1 - t) * ((1 - u) * cd[i, j] + u * cd[i, j + 1])
             + t * ((1 - u) * cd[i1, j] + u * cd[i1, j + 1]))
    # the poles as a choice at the end, not a return before the lookup (as in _segment)
    return lo if v == v_lo else (hi if v == v_hi else value)


_T_PI16 = math.tan(math.pi / 16)
_T_3PI16 = math.tan(3 * math.pi / 16)
_T_PI8 = math.tan(math.pi / 8)
_RAD2DEG = 180.0 / math.pi
_BLOCK = 512


def _atan2(y, x):
    """atan2 in radians, branch-free so that loops over it vectorise (|error| < 1e-13).

    Reduction to |s| <= tan(pi/16) about 0, pi/8 or pi/4, then the odd Taylor
    series to s^15 (remainder below 0.2^17 / 17 = 8e-14).
    """
    ax = abs(x)
    ay = abs(y)
    mx = max(ax, ay)
    mn = min(ax, ay)
    t = mn / mx if mx > 0.0 else 0.0
    hi = t > _T_3PI16
    mid = t > _T_PI16
    tb = 1.0 if hi else (_T_PI8 if mid else 0.0)
    base = math.pi / 4 if hi else (math.pi / 8 if mid else 0.0)
    s = (t - tb) / (1.0 + t * tb)
    z = s * s
    p = s + s * z * (-1 / 3 + z * (1 / 5 + z * (-1 / 7 + z * (1 / 9 + z * (
        -1 / 11 + z * (1 / 13 + z * (-1 / 15)))))))
    r = base + p
    r = (math.pi / 2 - r) if ay > ax else r
    r = (math.pi - r) if x < 0.0 else r
    return -r if y < 0.0 else r


def _angles_c(x, y, z):
    """Type C (C, gamma) in degrees of a local direction, as geometry.c_gamma_from_direction."""
    h = _atan2(y, x) * _RAD2DEG
    h = h + 360.0 if h < 0.0 else h
    v = _atan2(math.sqrt(x * x + y * y), -z) * _RAD2DEG
    v = 180.0 if v > 180.0 else v
    return h, v


def _angles_b(x, y, z):
    """Type B (H, V) in degrees, H wrapped to [-180, 180) as Distribution.intensity_native."""
    h = _atan2(y, -z) * _RAD2DEG + 180.0
    h = (h - 360.0 if h >= 360.0 else h) - 180.0
    v = _atan2(x, math.sqrt(y * y + z * z)) * _RAD2DEG
    v = 90.0 if v > 90.0 else (-90.0 if v < -90.0 else v)
    return h, v


def _angles_a(x, y, z):
    """Type A (H, V) in degrees, H wrapped to [-180, 180)."""
    h = _atan2(y, x) * _RAD2DEG + 180.0
    h = (h - 360.0 if h >= 360.0 else h) - 180.0
    v = _atan2(z, math.sqrt(x * x + y * y)) * _RAD2DEG
    v = 90.0 if v > 90.0 else (-90.0 if v < -90.0 else v)
    return h, v


def _angles(ptype, x, y, z):
    if ptype == 0:
        return _angles_c(x, y, z)
    if ptype == 1:
        return _angles_b(x, y, z)
    return _angles_a(x, y, z)


_MIN_D2 = MIN_DISTANCE_M ** 2


def _geometry(px, py, pz, nx, ny, nz, s0, m, lum, rot, cn, cs, axis, gg, lx, ly, lz):
    """Per point of a block: geometric factor / d^2 (0 if none) and the local direction.

    ``geo = cn (n . w) / d + cs sin(eps)``, so one branch-free loop covers the
    planar (cn = 1, cs = 0), cylindrical (0, 1/pi) and semi-cylindrical
    (1/pi, 1/pi) cases.
    """
    qx = lum[0]
    qy = lum[1]
    qz = lum[2]
    ax = axis[0]
    ay = axis[1]
    az = axis[2]
    for i in range(m):
        p = s0 + i
        wx = qx - px[p]
        wy = qy - py[p]
        wz = qz - pz[p]
        d2 = wx * wx + wy * wy + wz * wz
        inv_d = 1.0 / math.sqrt(d2) if d2 > _MIN_D2 else 0.0
        nw = (nx[p] * wx + ny[p] * wy + nz[p] * wz) * inv_d
        aw = (ax * wx + ay * wy + az * wz) * inv_d
        s2 = 1.0 - aw * aw
        sin_eps = math.sqrt(s2 if s2 > 0.0 else 0.0)
        geo = (cn * nw + cs * sin_eps) * inv_d * inv_d
        gg[i] = geo if geo > 0.0 else 0.0
        # local direction of Q - P = -w: R^T (-w)
        lx[i] = -(rot[0] * wx + rot[3] * wy + rot[6] * wz)
        ly[i] = -(rot[1] * wx + rot[4] * wy + rot[7] * wz)
        lz[i] = -(rot[2] * wx + rot[5] * wy + rot[8] * wz)


def _block_angles(ptype, m, lx, ly, lz, hh, vv):
    if ptype == 0:
        for i in range(m):
            hh[i], vv[i] = _angles_c(lx[i], ly[i], lz[i])
    elif ptype == 1:
        for i in range(m):
            hh[i], vv[i] = _angles_b(lx[i], ly[i], lz[i])
    else:
        for i in range(m):
            hh[i], vv[i] = _angles_a(lx[i], ly[i], lz[i])


def _block_lookup(m, gg, hh, vv, sc, acc, hg, vg, cd, ht, vt, h0, hinv, v0, vinv, lo, hi,
                  v_lo, v_hi):
    """acc[i] += sc gg[i] I(hh[i], vv[i]) for one distribution's arrays (hg, vg, cd (nh, nv))."""
    nh = hg.shape[0]
    nv = vg.shape[0]
    nbins = ht.shape[0]
    for i in range(m):
        g = gg[i]
        if g > 0.0:
            acc[i] += sc * g * _interp(hg, vg, cd, ht, vt, nh, nv, nbins, h0, hinv, v0, vinv,
                                       lo, hi, v_lo, v_hi, hh[i], vv[i])


def _illum(px, py, pz, nx, ny, nz, cn, cs, axis, lpos, lrot, ldist, lscale, ints, floats,
           hgrid, vgrid, cd, htab, vtab, out):
    """out[p] += sum over luminaires of I geo / d^2 (the fused kernel).

    Points go in blocks; per block and luminaire two branch-free loops (they
    vectorise) compute the geometric factor and the native angles, a third one
    looks the intensities up where the factor is positive.
    """
    n = px.shape[0]
    nl = lpos.shape[0]
    nblocks = (n + _BLOCK - 1) // _BLOCK
    for b in prange(nblocks):
        s0 = b * _BLOCK
        m = min(n, s0 + _BLOCK) - s0
        hh = np.empty(_BLOCK)
        vv = np.empty(_BLOCK)
        gg = np.empty(_BLOCK)
        lx = np.empty(_BLOCK)
        ly = np.empty(_BLOCK)
        lz = np.empty(_BLOCK)
        acc = np.zeros(_BLOCK)
        for k in range(nl):
            _geometry(px, py, pz, nx, ny, nz, s0, m, lpos[k], lrot[k], cn, cs, axis, gg,
                      lx, ly, lz)
            di = ldist[k]
            _block_angles(ints[di, 0], m, lx, ly, lz, hh, vv)
            nh = ints[di, 1]
            nv = ints[di, 2]
            oh = ints[di, 3]
            ov = ints[di, 4]
            ocd = ints[di, 5]
            oht = ints[di, 6]
            ovt = ints[di, 7]
            _block_lookup(m, gg, hh, vv, lscale[k], acc, hgrid[oh:oh + nh], vgrid[ov:ov + nv],
                          cd[ocd:ocd + nh * nv].reshape((nh, nv)), htab[oht:oht + _NBINS],
                          vtab[ovt:ovt + _NBINS], floats[di, 0], floats[di, 1],
                          floats[di, 2], floats[di, 3], floats[di, 4], floats[di, 5],
                          floats[di, 6], floats[di, 7])
        for i in range(m):
            out[s0 + i] += acc[i]


def _directions_cd(ints, floats, hgrid, vgrid, cd, htab, vtab, di, dirs, out):
    ptype = ints[di, 0]
    nh = ints[di, 1]
    nv = ints[di, 2]
    hg = hgrid[ints[di, 3]:ints[di, 3] + nh]
    vg = vgrid[ints[di, 4]:ints[di, 4] + nv]
    c2 = cd[ints[di, 5]:ints[di, 5] + nh * nv].reshape((nh, nv))
    ht = htab[ints[di, 6]:ints[di, 6] + _NBINS]
    vt = vtab[ints[di, 7]:ints[di, 7] + _NBINS]
    f = floats[di]
    for p in range(dirs.shape[0]):
        h, v = _angles(ptype, dirs[p, 0], dirs[p, 1], dirs[p, 2])
        out[p] = _interp(hg, vg, c2, ht, vt, nh, nv, _NBINS, f[0], f[1], f[2], f[3], f[4], f[5],
                         f[6], f[7], h, v)


def _shadow_rays(p, q, lit, lum, centre, offset, along_normal, origin, direction, tmax):
    """Shadow rays (float32, relative to ``centre``) from points ``p[lit]`` to ``lum``."""
    for r in range(lit.shape[0]):
        i = lit[r]
        ox = p[i, 0]
        oy = p[i, 1]
        oz = p[i, 2]
        if along_normal:
            ox += offset * q[i, 0]
            oy += offset * q[i, 1]
            oz += offset * q[i, 2]
        wx = lum[0] - ox
        wy = lum[1] - oy
        wz = lum[2] - oz
        d = math.sqrt(wx * wx + wy * wy + wz * wz)
        inv = 1.0 / d if d > 0.0 else 0.0
        wx *= inv
        wy *= inv
        wz *= inv
        origin[r, 0] = ox + offset * wx - centre[0]
        origin[r, 1] = oy + offset * wy - centre[1]
        origin[r, 2] = oz + offset * wz - centre[2]
        direction[r, 0] = wx
        direction[r, 1] = wy
        direction[r, 2] = wz
        t = d - 2.0 * offset
        tmax[r] = t if t > 0.0 else 0.0


def _kernels():
    """Compile (once; cached on disk) the numba kernels."""
    global _KERNELS, _segment, _atan2, _angles, _interp, _block_lookup, prange, _angles_a, _angles_b
    global _angles_c, _geometry, _block_angles
    if _KERNELS is not None:
        return _KERNELS
    try:
        import numba
    except ImportError:  # pragma: no cover - numba is a dependency
        raise InputError("luxkit.illuminance needs numba: pip install numba") from None
    prange = numba.prange
    # error_model="numpy": no ZeroDivisionError checks, so the loops vectorise; the disk
    # cache lives in the user's cache folder, never in the package (luxkit._jit)
    jit = functools.partial(_jit.njit, error_model="numpy")
    _segment = jit(_segment, inline="always")
    _atan2 = jit(_atan2, inline="always")
    _angles_c = jit(_angles_c, inline="always")
    _angles_b = jit(_angles_b, inline="always")
    _angles_a = jit(_angles_a, inline="always")
    _angles = jit(_angles)
    _geometry = jit(_geometry)
    _block_angles = jit(_block_angles)
    _interp = jit(_interp, inline="always")
    _block_lookup = jit(_block_lookup)
    illum = jit(_illum, parallel=True)
    directions = jit(_directions_cd)
    rays = jit(_shadow_rays)
    _KERNELS = (illum, directions, rays)
    return _KERNELS


_KERNELS = None


def kernels_compiled() -> bool:
    """True when the illuminance kernels are in the disk cache (or loaded): the first
    :func:`illuminance` of a process then starts at once, not after 10-20 s of compiling.

    >>> isinstance(kernels_compiled(), bool)
    True
    """
    return _KERNELS is not None or _jit.is_compiled(__file__)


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

def check_mesh(mesh: Any, what: str = "mesh") -> None:
    """InputError unless ``mesh``'s faces and vertices can be ray-traced and measured.

    Faces must be (n, 3) integer vertex indices in ``0 .. len(vertices) - 1``
    (embree silently drops a face that names a vertex it does not have, and the
    shadow it casts with it; numpy would wrap -1 round to the last vertex);
    vertices must be finite and within +-:data:`luxkit.geometry.MAX_COORDINATE_M`
    (the bound of every other world point: a 1e30 vertex makes embree's float32
    frame lose the rest of the mesh). ``what`` names the mesh in the message.

    >>> import trimesh
    >>> check_mesh(trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 7]],
    ...                            process=False), "mesh 'wall'")
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: mesh 'wall': face 0 is [0, 1, 7], but the mesh has 3 vertices (indices 0 to 2)
    """
    faces = np.asarray(mesh.faces)
    verts = np.asarray(mesh.vertices, dtype=float)
    n = len(verts)
    if faces.size and (faces.ndim != 2 or faces.shape[1] != 3
                       or not np.issubdtype(faces.dtype, np.integer)):
        raise InputError(f"{what}: expected faces as rows of 3 vertex indices, found an "
                         f"array of shape {faces.shape} ({faces.dtype})")
    out = (faces < 0) | (faces >= n)
    if out.any():
        k = int(np.nonzero(out.any(axis=1))[0][0])
        raise InputError(f"{what}: face {k} is {faces[k].tolist()}, but the mesh has {n} "
                         f"vertices (indices 0 to {n - 1})")
    if verts.ndim != 2 or verts.shape[1] != 3:
        raise InputError(f"{what}: expected vertices as rows of 3 coordinates, found an "
                         f"array of shape {verts.shape}")
    with np.errstate(invalid="ignore"):
        bad = ~(np.abs(verts) <= geometry.MAX_COORDINATE_M).all(axis=1)  # NaN fails too
    if bad.any():
        k = int(np.nonzero(bad)[0][0])
        raise InputError(f"{what}: vertex {k} is {verts[k].tolist()}; expected finite "
                         f"coordinates within +-{geometry.MAX_COORDINATE_M:g} m")


class Occluder:
    """Meshes that block light, with a segment (shadow-ray) query.

    Parameters
    ----------
    meshes : trimesh.Trimesh or sequence of them
        Combined into one mesh.
    use_embree : bool, optional
        None (default): embree (``embreex``, the engine of trimesh's ray
        interface) when installed, else the pure-numpy fallback; False forces
        the fallback (a brute-force Moller-Trumbore test of every ray against
        every triangle, in bounded chunks: correct, but only fast for small
        meshes); True requires embree.

    Notes
    -----
    With embree, shadow rays are embree *occlusion* queries limited to the
    segment (``tfar``), in float32 coordinates relative to the meshes' centre.
    """

    def __init__(self, meshes: Any, *, use_embree: bool | None = None):
        import trimesh

        if isinstance(meshes, Occluder):
            meshes = [meshes.mesh] if meshes.mesh is not None else []
        if isinstance(meshes, trimesh.Trimesh):
            meshes = [meshes]
        meshes = list(meshes)
        for k, m in enumerate(meshes):
            if not isinstance(m, trimesh.Trimesh):
                raise InputError(f"occluders must be trimesh.Trimesh meshes, found "
                                 f"{type(m).__name__}")
            check_mesh(m, f"occluder {k}")
        meshes = [m for m in meshes if len(m.faces)]
        self.mesh: Any = trimesh.util.concatenate(meshes) if len(meshes) > 1 else (
            meshes[0] if meshes else None)
        self._scene: Any = None
        self._centre = np.zeros(3)
        if self.mesh is not None and use_embree is not False:
            try:
                from embreex import rtcore_scene
                from embreex.mesh_construction import TriangleMesh
            except ImportError:
                if use_embree:
                    raise InputError("embree ray casting needs embreex: pip install embreex"
                                     ) from None
            else:
                verts = np.asarray(self.mesh.vertices, dtype=float)
                self._centre = 0.5 * (verts.min(axis=0) + verts.max(axis=0))
                self._scene = rtcore_scene.EmbreeScene()
                self._mesh_ref = TriangleMesh(
                    scene=self._scene, vertices=(verts - self._centre).astype(np.float32),
                    indices=np.asarray(self.mesh.faces, dtype=np.int32))

    @property
    def backend(self) -> str:
        """``"embree"``, ``"numpy"`` or ``"none"`` (no faces)."""
        if self.mesh is None:
            return "none"
        return "embree" if self._scene is not None else "numpy"

    def blocked(self, origins, directions, distances) -> np.ndarray:
        """True where a ray (unit ``directions``) hits a face at 0 < t < ``distances``."""
        origins = np.asarray(origins, dtype=float)
        directions = np.asarray(directions, dtype=float)
        distances = np.asarray(distances, dtype=float)
        n = len(origins)
        if self.mesh is None or n == 0:
            return np.zeros(n, dtype=bool)
        if self._scene is None:
            return _blocked_numpy(self.mesh.triangles, origins, directions, distances)
        return self.blocked_relative((origins - self._centre).astype(np.float32),
                                     directions.astype(np.float32),
                                     distances.astype(np.float32))

    @property
    def centre(self) -> np.ndarray:
        """(3,) world point that embree's float32 coordinates are relative to (0 without embree)."""
        return self._centre

    def blocked_relative(self, origins32: np.ndarray, directions32: np.ndarray,
                         distances32: np.ndarray) -> np.ndarray:
        """Embree only: :meth:`blocked` for float32 rays whose origins are relative to
        :attr:`centre` (no conversion)."""
        res = self._embree().run(origins32, directions32, dists=distances32, query="OCCLUDED")
        return np.asarray(res) != -1

    def first_hits(self, origins32: np.ndarray, directions32: np.ndarray) -> np.ndarray:
        """Embree only: (n,) int64 index of the first face each float32 ray (origins
        relative to :attr:`centre`) hits, -1 for none."""
        return np.asarray(self._embree().run(origins32, directions32, query="INTERSECT"),
                          dtype=np.int64)

    def _embree(self) -> Any:
        if self._scene is None:
            raise InputError("this query needs embree ray casting: pip install embreex")
        return self._scene

    def segments_blocked(self, points, targets, normals=None) -> np.ndarray:
        """(n,) True where a face blocks the segment from each point to its target.

        The shadow rays of :func:`illuminance`: each starts at the point moved by
        SHADOW_OFFSET_M along its unit ``normal`` (if given, the lit side) and
        along the segment, and ends SHADOW_OFFSET_M short of the target.
        """
        p = np.asarray(points, dtype=float)
        if normals is not None:
            p = p + SHADOW_OFFSET_M * np.asarray(normals, dtype=float)
        w = np.asarray(targets, dtype=float) - p
        d = np.linalg.norm(w, axis=1)
        w = w / np.where(d > 0, d, 1.0)[:, None]
        return self.blocked(p + SHADOW_OFFSET_M * w, w, np.maximum(d - 2 * SHADOW_OFFSET_M, 0.0))

    def _shadowed(self, part, lit, p, q, code, lum_pos) -> np.ndarray:
        """``part`` with the occluded entries among ``lit`` set to zero.

        The ray starts at the point moved by SHADOW_OFFSET_M along the normal
        (towards the lit side, planar mode) and along the ray, and ends
        SHADOW_OFFSET_M short of the luminaire.
        """
        m = len(lit)
        # embree takes float32 rays relative to the meshes' centre; the numpy test works in
        # world float64 (float32 world coordinates far from the origin, e.g. survey
        # coordinates, would round the ray origins by more than the offset)
        embree = self.backend == "embree"
        kind = np.float32 if embree else np.float64
        centre = self.centre if embree else np.zeros(3)
        origin = np.empty((m, 3), dtype=kind)
        direction = np.empty((m, 3), dtype=kind)
        tmax = np.empty(m, dtype=kind)
        _kernels()[2](p, q, lit, lum_pos, centre, SHADOW_OFFSET_M, code == 0, origin,
                      direction, tmax)
        if embree:
            blocked = self.blocked_relative(origin, direction, tmax)
        else:
            blocked = self.blocked(origin, direction, tmax)
        part[lit[blocked]] = 0.0
        return part


def _blocked_numpy(triangles, origins, directions, t_max, *, budget: int = 1 << 21):
    """Moller-Trumbore: does each ray hit any triangle at 0 < t < t_max? Chunked."""
    v0 = triangles[:, 0, :]
    e1 = triangles[:, 1, :] - v0
    e2 = triangles[:, 2, :] - v0
    n = len(origins)
    out = np.zeros(n, dtype=bool)
    step = max(1, budget // max(1, len(v0)))
    eps = 1e-12
    for s in range(0, n, step):
        o = origins[s:s + step, None, :]
        d = directions[s:s + step, None, :]
        p = np.cross(d, e2[None])
        det = np.einsum("rtk,tk->rt", p, e1)
        ok = np.abs(det) > eps
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        tv = o - v0[None]
        u = np.einsum("rtk,rtk->rt", tv, p) * inv
        q = np.cross(tv, e1[None])
        v = np.einsum("rtk,rtk->rt", d, q) * inv
        t = np.einsum("tk,rtk->rt", e2, q) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0) & (t < t_max[s:s + step, None])
        out[s:s + step] = hit.any(axis=1)
    return out


# ---------------------------------------------------------------------------
# the public computation
# ---------------------------------------------------------------------------

def illuminance(points, normals, luminaires, occluders=None, *, mode: str = "planar",
                axis=(0.0, 0.0, 1.0), chunk_size: int = _DEFAULT_CHUNK,
                progress: Callable[[int, int], None] | None = None,
                near_field: NearFieldLog | None = None) -> np.ndarray:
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
    near_field : NearFieldLog, optional
        Receives an :class:`~luxkit.light.near_field.AreaSourceRecord` for each
        luminaire treated as an area source (see Notes).

    Returns
    -------
    (n,) float
        Illuminance in lux.

    Notes
    -----
    Area sources: a luminaire whose file gives a luminous opening (and not
    ``point_source=True``) emits from that opening at points nearer than
    :func:`luxkit.light.near_field.far_distance_m`: the opening is cut into
    sub-sources, each emitting the file's distribution times its share (by the
    rule of :mod:`luxkit.light.near_field`), with a shadow ray to each (soft
    shadows). Farther points get the point source, exactly as before.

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
    pts = as_points(points, "points")
    n = len(pts)
    ax = unit_vector(axis, "axis")
    facing = _Facing(normals, n, code, mode, ax)
    if n:
        facing.unit(0, min(n, 1))  # validate one vector early
    luminaires = luminaire_list(luminaires)
    out = np.zeros(n)
    if n == 0 or not luminaires:
        return out
    occ = None
    if occluders is not None:
        occ = occluders if isinstance(occluders, Occluder) else Occluder(occluders)
        if occ.backend == "none":
            occ = None
    _accumulate(out, pts, facing, _Packed(luminaires), occ, max(1, int(chunk_size)), progress)
    _area_sources(out, pts, facing, luminaires, occ, max(1, int(chunk_size)), near_field)
    if not np.isfinite(out).all():  # the ranges above should make this unreachable
        bad = int(np.flatnonzero(~np.isfinite(out))[0])
        raise InputError(f"illuminance at point {bad} {pts[bad].tolist()} is not finite "
                         f"({out[bad]:g})")
    return out


class _Facing:
    """The receiving normals of :func:`illuminance`, made unit chunk by chunk.

    They stay as given (one vector, or (n, 3)), so memory stays O(chunk) besides the
    inputs; semi-cylinder facing directions are projected perpendicular to the axis.
    """

    def __init__(self, normals, n: int, code: int, mode: str, axis: np.ndarray):
        self.code, self.axis = code, axis
        self.cn, self.cs = _GEO_WEIGHTS[code]
        if normals is None:
            if code != 1:
                raise InputError(f"normals are required for mode={mode!r}")
            nrm = np.zeros(3)
        else:
            nrm = np.asarray(normals, dtype=float)
            if nrm.shape != (3,):
                nrm = as_points(nrm, "normals", coordinates=False)
                if len(nrm) != n:
                    raise InputError(f"normals must have one row per point: {n} points, "
                                     f"{len(nrm)} normals")
            elif not np.all(np.isfinite(nrm)):
                raise InputError(f"normals must be finite, found {nrm.tolist()}")
            if code == 1:
                nrm = np.zeros(3)
        self.normals = nrm

        self.is_unit = False

    def subset(self, index: np.ndarray) -> "_Facing":
        """The facing of the points ``index`` only."""
        new = object.__new__(_Facing)
        new.__dict__.update(self.__dict__)
        if self.normals.ndim == 2:
            new.normals = self.normals[index]
        return new

    def as_unit(self, n: int) -> "_Facing":
        """The same facing with the unit directions of all n points worked out once
        (:meth:`unit` then only slices)."""
        new = object.__new__(_Facing)
        new.__dict__.update(self.__dict__)
        q = self.unit(0, n) if n else np.zeros((0, 3))
        new.normals = q[0].copy() if n and q.strides[0] == 0 else np.ascontiguousarray(q)
        new.is_unit = True
        return new

    def unit(self, start: int, stop: int) -> np.ndarray:
        """(stop - start, 3) unit facing directions of points start..stop."""
        q = self.normals if self.normals.ndim == 1 else self.normals[start:stop]
        if self.is_unit:
            return np.broadcast_to(q, (stop - start, 3)) if q.ndim == 1 else q
        if self.code == 1:
            return np.zeros((stop - start, 3))
        if self.code == 2:
            q = q - np.multiply.outer(q @ self.axis, self.axis)
        what = ("semicylinder facing directions (perpendicular to the axis)" if self.code == 2
                else "normals")
        q = np.atleast_2d(q)
        q = unit_rows(q, what, start if len(q) > 1 else 0)
        return np.broadcast_to(q, (stop - start, 3)) if len(q) == 1 else q


def luminaire_list(luminaires) -> list[Luminaire]:
    """``luminaires`` (one :class:`Luminaire` or an iterable of them) as a list, checked."""
    if isinstance(luminaires, Luminaire):
        luminaires = [luminaires]
    luminaires = list(luminaires)
    for lum in luminaires:
        if not isinstance(lum, Luminaire):
            raise InputError(f"luminaires must be Luminaire objects, found {type(lum).__name__}")
    return luminaires


def _accumulate(out: np.ndarray, pts: np.ndarray, facing: _Facing, packed: _Packed,
                occ: Occluder | None, chunk: int,
                progress: Callable[[int, int], None] | None) -> None:
    """``out += E`` of every luminaire, chunk by chunk (luminaire by luminaire with shadows)."""
    n, n_lum = len(pts), len(packed.lum_scale)
    kern = _kernels()[0]
    tables = (packed.ints, packed.floats, packed.h, packed.v, packed.cd, packed.htab,
              packed.vtab)
    total = n * n_lum
    done = 0
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        p = pts[start:stop]
        q = facing.unit(start, stop)
        cols = (*np.ascontiguousarray(p.T), *np.ascontiguousarray(q.T), facing.cn, facing.cs,
                facing.axis)
        if occ is None:
            kern(*cols, packed.lum_pos, packed.lum_rot, packed.lum_dist,
                 packed.lum_scale, *tables, out[start:stop])
            done += (stop - start) * n_lum
            if progress is not None:
                progress(done, total)
            continue
        part = np.empty(stop - start)
        for k in range(n_lum):
            part[:] = 0.0
            kern(*cols, *packed.subset(k), *tables, part)
            lit = np.nonzero(part > 0.0)[0]
            if len(lit):
                out[start:stop] += occ._shadowed(part, lit, p, q, facing.code, packed.lum_pos[k])
            done += stop - start
            if progress is not None:
                progress(done, total)




def _area_sources(out: np.ndarray, pts: np.ndarray, facing: _Facing, luminaires: list[Luminaire],
                  occ: Occluder | None, chunk: int, log: NearFieldLog | None) -> None:
    """``out`` += E_area - E_point at the points near each area source (the rule of
    :func:`luxkit.light.near_field.plan`); the records go to ``log``.

    A sub-source at ``P + R o`` of a luminaire at P lights a point p as a luminaire
    of the same distribution and rotation at P_ref lights p - (P + R o - P_ref), so
    every (point, sub-source) pair of the luminaires that share a distribution and
    a rotation (an array of copies) goes through the kernel in one pass over those
    shifted points; the point source's own light comes off in the same pass (its
    pairs weigh -1), and every pair's shadow ray is the true segment.
    """
    work, batches, slots = [], _Batches(), 0
    unit = facing.as_unit(len(pts))
    for k, lum in enumerate(luminaires):
        model = lum.area
        if model is None:
            continue
        near = plan(model, (pts - lum.position) @ lum.rotation,
                    None if facing.code != 0 else unit.unit(0, len(pts)) @ lum.rotation)
        work.append((k, lum, model, near, slots))
        n = len(near.near)
        if n:
            for dist, pairs in zip(model.dists, near.pairs):
                batches.add(lum, dist, slots + pairs.point, near.near[pairs.point],
                            pairs.offset, pairs.share, 0)
            batches.add(lum, lum.dist, slots + np.arange(n), near.near, np.zeros((n, 3)),
                        np.ones(n), 1)
        slots += n
    if not work:
        return
    area_lx, point_lx = batches.evaluate(pts, unit, occ, chunk, slots)
    before = out.copy()
    for k, lum, model, near, at in work:
        stop = at + len(near.near)
        e_area, e_point = area_lx[at:stop], point_lx[at:stop]
        np.add.at(out, near.near, e_area - e_point)
        if model.note and len(near.near):
            warnings.warn(f"luminaire {lum.name or k!r}: {model.note}", LuxkitWarning,
                          stacklevel=3)
        if log is not None:
            log.add(record(k, lum.name, model, near, pts, e_area, e_point,
                           before[near.near]))


class _Batches:
    """(point, sub-source) pairs grouped by the distribution and rotation they share.

    Each pair is evaluated on its own (the kernel at the origin, the point shifted by
    the sub-source's position) and the pairs are summed per slot in the order they were
    added, so a point's light does not depend on which other points share the call
    (a dask chunk gives the bits of the serial run)."""

    def __init__(self):
        self.groups: dict = {}
        self.size = 0

    def add(self, lum: Luminaire, dist: Distribution, slot, point, offset, share,
            kind: int) -> None:
        """Pairs of ``lum``: result ``slot``s, point indices, offsets (luminaire frame),
        shares of ``dist``; ``kind`` 0 adds to the area light, 1 to the point light."""
        key = (id(dist), lum.rotation.tobytes())
        g = self.groups.setdefault(key, {"dist": dist, "rotation": lum.rotation, "rows": []})
        at = lum.position + offset @ lum.rotation.T
        point = np.asarray(point)
        g["rows"].append((np.asarray(slot) * 2 + kind, point, at, lum.scale * share,
                          self.size + np.arange(len(point))))
        self.size += len(point)

    def evaluate(self, pts, facing: _Facing, occ: Occluder | None, chunk: int, n_slots: int):
        """(area lux, point lux) per slot; ``facing`` with unit normals (as_unit)."""
        slots, values = np.zeros(self.size, dtype=np.int64), np.zeros(self.size)
        for g in self.groups.values():
            rows = g["rows"]
            slot, point, weight, where = (np.concatenate([r[j] for r in rows])
                                          for j in (0, 1, 3, 4))
            at = np.vstack([r[2] for r in rows])
            packed = _Packed.of_distributions([g["dist"]]).with_sources(
                np.zeros((1, 3)), g["rotation"], np.zeros(1, np.int64), np.ones(1))
            slots[where] = slot
            for start in range(0, len(weight), chunk):
                sl = slice(start, min(len(weight), start + chunk))
                i = point[sl]
                q = np.ascontiguousarray(pts[i] - at[sl])
                f = facing.subset(i)
                part = np.zeros(len(i))
                _accumulate(part, q, f, packed, None, chunk, None)
                part *= weight[sl]
                if occ is not None:
                    lit = np.flatnonzero(part != 0.0)
                    if len(lit):
                        nrm = f.subset(lit).unit(0, len(lit)) if facing.code == 0 else None
                        blocked = occ.segments_blocked(pts[i[lit]], at[sl][lit], nrm)
                        part[lit[blocked]] = 0.0
                values[where[sl]] = part
        out = np.bincount(slots, values, minlength=2 * n_slots)
        return out[0::2], out[1::2]
