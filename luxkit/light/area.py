"""Luminous openings as emitting surfaces: facets, intensity shares and sub-sources.

A file's intensity distribution I(d) was measured far away from an opening whose
projected area seen from direction d is A_p(d) (:func:`luxkit.projected_area_m2`), so
the opening's luminance is L(d) = I(d) / A_p(d), the same at every point of the
luminous surface (the model of Radiance's ies2rad, whose ``brightdata`` divides
by the projection: ``flatcorr``, ``boxcorr``, ``cylcorr``). A piece dA of the
surface with outward normal n then emits towards d

    dI(d) = L(d) dA c(n . d) = I(d) dA c(n . d) / A_p(d),
    A_p(d) = sum over the facets f of A_f c(n_f . d),

with c = max(0, .) for a face of a solid (box, cylinder, sphere: it emits to the
side it faces) and c = ``|.|`` for a flat opening, which emits on both sides (its
downward and upward light leave from the same disc or rectangle, as ies2rad's two
polygons ``.d`` and ``.u``). Summed over the surface, dI gives back I(d) in every
direction: the far field is the file's, exactly. Two cases:

- **Flat openings** (rectangle, disc, ellipse, a vertical disc): ``A_p = A |n . d|``,
  so dI = I(d) dA / A. Each piece emits the file's own distribution times its
  area share, whatever the direction.
- **Solids** (box, the cylinders, sphere and spheroid, EULUMDAT luminous sides):
  each facet f gets its own distribution I_f(d) = I(d) A_f c(n_f . d) / A_p(d)
  (:func:`facet_distributions`), tabulated on the file's grid refined to
  :data:`REFINE_DEG` (the file's bilinear model is reproduced exactly on the
  finer grid; only the smooth share c / A_p is interpolated, to better than 1e-4
  at 1 degree steps), and a piece of facet f emits I_f dA / A_f. The I_f add up
  to I at every grid node and hence everywhere.

Facets (:func:`opening_facets`, in the luminaire frame: x along C0-C180 = the
opening's length, y along C90-C270 = its width, z up; the photometric centre at
the origin, as LM-63 and ies2rad place the opening):

=====================================  ===============================================
rectangular                            one two-sided rectangle l x w in z = 0
box (luminous sides)                   six one-sided faces of the l x w x h box
                                       centred on the origin (ies2rad's box)
circular, ellipse                      one two-sided disc of semi-axes l/2, w/2
vertical circle / ellipse facing x     one two-sided disc in the y-z plane
vertical (ellipsoidal) cylinder        two one-sided end discs at z = +-h/2 and
                                       :data:`WALL_FACETS` flat wall facets
horizontal cylinders along x / y       the same about the x or y axis
sphere, ellipsoidal spheroid           a polyhedron of :data:`SPHERE_BANDS` x
                                       2 :data:`SPHERE_BANDS` one-sided facets
EULUMDAT luminous area with heights    the two-sided base (rectangle, or disc when
                                       the area is round) and one-sided sides above
                                       it, z from 0 to the side's height (C0 side
                                       facing +x, C90 +y, C180 -x, C270 -y; a round
                                       area's wall facets take the heights blended
                                       by direction as projected_area_m2 does)
=====================================  ===============================================

Curved walls are flat facets: the normalisation by their own A_p keeps the far field
exact; near the wall the facets stand at most 1 - cos(pi / WALL_FACETS) = 0.9 % of
the radius inside the true surface. End discs and flat discs are exact (polar
quadrature).

Sub-sources: each facet is cut into cells, each cell gets
Gauss-Legendre points (a composite rule in each of the facet's two parameters; a
disc in polar coordinates, the angle by equally spaced points), and each point is
a point source: the facet's distribution times its share dA / A_f. How many cells,
and where, is :mod:`luxkit.light.near_field`'s rule.

References
----------
IES LM-63-2002 / LM-63-2019 (luminous opening shapes); EN 13032-1 / EULUMDAT
(luminous area and its heights); G. Ward, Radiance ``ies2rad.c`` and ``source.cal``.
"""

from __future__ import annotations

import functools
import math
import weakref
from dataclasses import dataclass

import numpy as np

from .. import geometry
from ..distribution import Distribution, LuminousOpening, Metadata
from ..photometry import beam_angles

__all__ = ["Facet", "AreaModel", "area_model", "opening_facets", "facet_distributions",
           "opening_note", "WALL_FACETS", "SPHERE_BANDS", "REFINE_DEG", "PLAUSIBLE_SIZE_M",
           "NARROW_BEAM_DEG", "NARROW_BEAM_SIZE_M"]

#: Flat facets around a cylinder's wall (each spans 360 / WALL_FACETS degrees).
WALL_FACETS = 24

#: Latitude bands of a sphere's or spheroid's polyhedron (twice as many facets around).
SPHERE_BANDS = 8

#: Largest angle step (degrees) of a solid's facet distributions: the file's grid is
#: refined to it so the direction-dependent share is interpolated finely.
REFINE_DEG = 1.0


@functools.lru_cache(maxsize=16)
def _gauss(points: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [0, 1] (read-only arrays, computed once)."""
    x, w = np.polynomial.legendre.leggauss(points)
    x, w = 0.5 * (x + 1.0), 0.5 * w
    x.flags.writeable = w.flags.writeable = False
    return x, w


@dataclass(frozen=True, eq=False)
class Facet:
    """One flat piece of a luminous surface, in the luminaire frame (metres).

    Attributes
    ----------
    kind : {"quad", "disc"}
        ``quad``: bilinear in its four corners ``points`` (4, 3) ordered P00,
        P10, P01, P11 (a rectangle or a trapezoid); ``disc``: an ellipse,
        ``points`` (3, 3) = centre, semi-axis 1, semi-axis 2.
    normal : (3,) float
        Unit normal (outward for a solid's face).
    two_sided : bool
        A flat opening that emits on both sides (``c = |n . d|``).
    measure : float
        Area in m^2 (a line opening of zero width: its length in m).
    extent_m : (2,) float
        Size along the two parameters (quad: its edges; disc: radius and
        diameter): what the subdivision rule compares with distance.
    lo, hi : (3,) float
        Bounding box.
    """

    kind: str
    points: np.ndarray
    normal: np.ndarray
    two_sided: bool
    measure: float
    extent_m: tuple[float, float]
    lo: np.ndarray
    hi: np.ndarray


def _quad(p00, p10, p01, p11, normal, two_sided: bool) -> Facet | None:
    pts = np.array([p00, p10, p01, p11], dtype=float)
    e_u = 0.5 * ((pts[1] - pts[0]) + (pts[3] - pts[2]))
    e_v = 0.5 * ((pts[2] - pts[0]) + (pts[3] - pts[1]))
    area = 0.5 * (np.linalg.norm(np.cross(pts[1] - pts[0], pts[2] - pts[0]))
                  + np.linalg.norm(np.cross(pts[3] - pts[1], pts[3] - pts[2])))
    eu = max(float(np.linalg.norm(pts[1] - pts[0])), float(np.linalg.norm(pts[3] - pts[2])))
    ev = max(float(np.linalg.norm(pts[2] - pts[0])), float(np.linalg.norm(pts[3] - pts[1])))
    measure = float(area) if area > 0 else float(max(np.linalg.norm(e_u), np.linalg.norm(e_v)))
    if measure <= 0:
        return None
    if area <= 0 and not two_sided:
        return None  # a solid's face of zero area emits nothing
    n = np.asarray(normal, dtype=float)
    return Facet("quad", pts, n / np.linalg.norm(n), two_sided, measure, (eu, ev),
                 pts.min(axis=0), pts.max(axis=0))


def _disc(centre, e1, e2, normal, two_sided: bool) -> Facet | None:
    c, a, b = (np.asarray(x, dtype=float) for x in (centre, e1, e2))
    area = math.pi * float(np.linalg.norm(np.cross(a, b)))
    if area <= 0:
        return None
    r = max(float(np.linalg.norm(a)), float(np.linalg.norm(b)))
    half = np.sqrt(a * a + b * b)  # the ellipse's half extent along each axis
    n = np.asarray(normal, dtype=float)
    return Facet("disc", np.array([c, a, b]), n / np.linalg.norm(n), two_sided, area,
                 (r, 2.0 * r), c - half, c + half)


def _rectangle(l: float, w: float, z: float = 0.0) -> list[Facet | None]:
    a, b = l / 2.0, w / 2.0
    return [_quad((-a, -b, z), (a, -b, z), (-a, b, z), (a, b, z), (0, 0, -1), True)]


def _box(l: float, w: float, h: float) -> list[Facet | None]:
    a, b, c = l / 2.0, w / 2.0, h / 2.0
    return [
        _quad((-a, -b, -c), (a, -b, -c), (-a, b, -c), (a, b, -c), (0, 0, -1), False),
        _quad((-a, -b, c), (-a, b, c), (a, -b, c), (a, b, c), (0, 0, 1), False),
        _quad((a, -b, -c), (a, b, -c), (a, -b, c), (a, b, c), (1, 0, 0), False),
        _quad((-a, -b, -c), (-a, -b, c), (-a, b, -c), (-a, b, c), (-1, 0, 0), False),
        _quad((-a, b, -c), (a, b, -c), (-a, b, c), (a, b, c), (0, 1, 0), False),
        _quad((-a, -b, -c), (-a, -b, c), (a, -b, -c), (a, -b, c), (0, -1, 0), False),
    ]


def _frame(axis: str) -> np.ndarray:
    """(3, 3) rows: the cylinder axis and two cross directions (right-handed)."""
    return {"z": np.eye(3)[[2, 0, 1]], "x": np.eye(3)[[0, 1, 2]],
            "y": np.eye(3)[[1, 2, 0]]}[axis]


def _cylinder(axis: str, length: float, r1: float, r2: float, *, z0: float | None = None,
              heights=None) -> list[Facet | None]:
    """End discs and WALL_FACETS wall facets of an elliptic cylinder along ``axis``.

    ``r1``, ``r2``: semi-axes along the frame's two cross directions. With ``z0``
    the wall runs from z0 to z0 + its height (EULUMDAT sides above the base; no
    ends); ``heights(phi)`` gives each wall facet's height.
    """
    ax, u, v = _frame(axis)
    half = length / 2.0
    out: list[Facet | None] = []
    if z0 is None:
        out += [_disc(-half * ax, r1 * u, r2 * v, -ax, False),
                _disc(half * ax, r1 * u, r2 * v, ax, False)]
    phi = np.linspace(0.0, 2.0 * math.pi, WALL_FACETS + 1)
    ring = r1 * np.cos(phi)[:, None] * u + r2 * np.sin(phi)[:, None] * v
    for k in range(WALL_FACETS):
        p, q = ring[k], ring[k + 1]
        mid = 0.5 * (phi[k] + phi[k + 1])
        if z0 is None:
            lo, hi = -half * ax, half * ax
        else:
            lo, hi = z0 * ax, (z0 + heights(mid)) * ax
        chord = q - p
        normal = np.cross(chord, ax)  # outward for a counterclockwise ring
        out.append(_quad(p + lo, q + lo, p + hi, q + hi, normal, False))
    return out


def _spheroid(a: float, b: float, c: float) -> list[Facet | None]:
    """SPHERE_BANDS latitude bands x 2 SPHERE_BANDS longitudes of planar facets."""
    lat = np.linspace(-math.pi / 2, math.pi / 2, SPHERE_BANDS + 1)
    lon = np.linspace(0.0, 2.0 * math.pi, 2 * SPHERE_BANDS + 1)

    def at(t, p):
        return np.array([a * math.cos(t) * math.cos(p), b * math.cos(t) * math.sin(p),
                         c * math.sin(t)])

    out: list[Facet | None] = []
    for i in range(SPHERE_BANDS):
        for j in range(2 * SPHERE_BANDS):
            p00, p10 = at(lat[i], lon[j]), at(lat[i], lon[j + 1])
            p01, p11 = at(lat[i + 1], lon[j]), at(lat[i + 1], lon[j + 1])
            mid = at(0.5 * (lat[i] + lat[i + 1]), 0.5 * (lon[j] + lon[j + 1]))
            n = np.cross(p10 - p00 if i > 0 else p11 - p01, p01 - p00)
            if np.dot(n, mid) < 0:
                n = -n
            out.append(_quad(p00, p10, p01, p11, n, False))
    return out


def _ldt_facets(op: LuminousOpening, heights) -> list[Facet | None]:
    """EULUMDAT: the two-sided base and its luminous sides above it (z = 0 .. height)."""
    h0, h90, h180, h270 = (float(x) for x in heights)
    l, w = float(op.length_m), float(op.width_m)
    if op.shape in ("circular", "ellipse"):
        a, b = l / 2.0, (w if w > 0 else l) / 2.0
        out = [_disc((0, 0, 0), (a, 0, 0), (0, b, 0), (0, 0, -1), True)]

        def blended(phi: float) -> float:
            cx, sy = math.cos(phi), math.sin(phi)
            return (h0 * max(cx, 0) ** 2 + h180 * max(-cx, 0) ** 2 + h90 * max(sy, 0) ** 2
                    + h270 * max(-sy, 0) ** 2)

        return out + _cylinder("z", 0.0, a, b, z0=0.0, heights=blended)
    a, b = l / 2.0, w / 2.0
    return _rectangle(l, w) + [
        _quad((a, -b, 0), (a, b, 0), (a, -b, h0), (a, b, h0), (1, 0, 0), False),
        _quad((-a, b, 0), (-a, -b, 0), (-a, b, h180), (-a, -b, h180), (-1, 0, 0), False),
        _quad((a, b, 0), (-a, b, 0), (a, b, h90), (-a, b, h90), (0, 1, 0), False),
        _quad((-a, -b, 0), (a, -b, 0), (-a, -b, h270), (a, -b, h270), (0, -1, 0), False),
    ]


def opening_facets(dist: Distribution) -> tuple[Facet, ...]:
    """The luminous surface of ``dist``'s opening as facets (empty: a point source).

    Examples
    --------
    >>> meta = Metadata("ies", "LM-63-2002",
    ...                 opening=LuminousOpening("box", 0.6, 0.3, 0.1))
    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[1.0, 1.0]], meta=meta)
    >>> [round(f.measure, 3) for f in opening_facets(d)]
    [0.18, 0.18, 0.03, 0.03, 0.06, 0.06]
    """
    op = dist.meta.opening
    if op is None:
        return ()
    l, w, h = float(op.length_m), float(op.width_m), float(op.height_m)
    heights = dist.meta.luminous_heights_m
    shape = op.shape
    if dist.meta.format == "ldt" and heights is not None and any(x > 0 for x in heights):
        facets = _ldt_facets(op, heights)
    elif shape == "point":
        facets = []
    elif shape == "rectangular" or (dist.meta.format == "ldt" and shape != "circular"):
        facets = _rectangle(l, w)
    elif shape == "box":
        facets = _box(l, w, h)
    elif shape in ("circular", "ellipse"):
        facets = [_disc((0, 0, 0), (l / 2.0, 0, 0), (0, w / 2.0, 0), (0, 0, -1), True)]
    elif shape in ("vertical circle facing x", "vertical ellipse facing x"):
        facets = [_disc((0, 0, 0), (0, w / 2.0, 0), (0, 0, h / 2.0), (1, 0, 0), True)]
    elif shape in ("vertical cylinder", "vertical ellipsoidal cylinder"):
        facets = _cylinder("z", h, l / 2.0, w / 2.0)
    elif shape in ("horizontal cylinder along x", "horizontal ellipsoidal cylinder along x"):
        facets = _cylinder("x", l, w / 2.0, h / 2.0)
    elif shape in ("horizontal cylinder along y", "horizontal ellipsoidal cylinder along y"):
        facets = _cylinder("y", w, h / 2.0, l / 2.0)
    elif shape in ("sphere", "ellipsoidal spheroid"):
        facets = _spheroid(l / 2.0, w / 2.0, h / 2.0)
    else:
        facets = []
    return tuple(f for f in facets if f is not None)


# ---------------------------------------------------------------------------
# the model of one distribution: facets, their distributions, size
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class AreaModel:
    """An opening ready for sub-sources: its facets and what each emits.

    Attributes
    ----------
    facets : tuple of Facet
    dists : tuple of Distribution
        One per facet: the file's own distribution for a flat opening (the
        sub-sources then carry the area share), else the facet's I_f.
    size_m : float
        The diameter of the smallest sphere about the photometric centre that
        holds the luminous surface (2 x the farthest point).
    extent_m : float
        The largest facet extent (what the far-field test compares).
    lo, hi : (3,) float
        Bounding box of the luminous surface in the luminaire frame.
    dark_side : int
        A horizontal flat opening of a type C file that emits nothing into one
        half-space: +1 nothing above its plane (z > 0), -1 nothing below, else 0.
        Points there get no light from it under either model.
    note : str or None
        Why the opening looks implausible for its file (:func:`opening_note`); it
        is used as given all the same.
    step_deg : float
        The finest angle step of the file's grid (vertical, or horizontal when the
        file has more than one plane): the scale on which its intensity may change.
    """

    facets: tuple[Facet, ...]
    dists: tuple[Distribution, ...]
    size_m: float
    extent_m: float
    lo: np.ndarray
    hi: np.ndarray
    dark_side: int = 0
    note: str | None = None
    step_deg: float = 5.0

    @property
    def flat(self) -> bool:
        """One two-sided facet: the sub-sources emit the file's distribution."""
        return len(self.facets) == 1 and self.facets[0].two_sided


_MODELS: dict[int, tuple] = {}


def area_model(dist: Distribution) -> AreaModel | None:
    """The :class:`AreaModel` of ``dist``'s luminous opening; None for a point source.

    Cached per distribution instance (keyed by the opening as it is now: the
    metadata can be replaced, the cache cannot go stale).

    >>> meta = Metadata("ies", "LM-63-2002", opening=LuminousOpening("circular", 0.3, 0.3, 0.0))
    >>> m = area_model(Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 0.0]], meta=meta))
    >>> m.flat, round(m.size_m, 3)
    (True, 0.3)
    """
    op = dist.meta.opening
    heights = dist.meta.luminous_heights_m
    key = (None if op is None else (op.shape, float(op.length_m), float(op.width_m),
                                    float(op.height_m)),
           None if heights is None else tuple(float(x) for x in heights), dist.meta.format)
    got = _MODELS.get(id(dist))
    if got is not None and got[0] == key:
        return got[1]
    facets = opening_facets(dist)
    model = None
    if facets:
        corners = np.vstack([_outline(f) for f in facets])
        size = 2.0 * float(np.linalg.norm(corners, axis=1).max())
        extent = max(max(f.extent_m) for f in facets)
        if size > 0:
            model = AreaModel(facets, facet_distributions(dist, facets), size, extent,
                              np.min([f.lo for f in facets], axis=0),
                              np.max([f.hi for f in facets], axis=0),
                              _dark_side(dist, facets), opening_note(dist, size),
                              _finest_step_deg(dist))
    if id(dist) not in _MODELS:
        weakref.finalize(dist, _MODELS.pop, id(dist), None)
    _MODELS[id(dist)] = (key, model)
    return model


#: A luminous opening larger than this (m, its size as AreaModel.size_m) is noted as
#: implausible: larger than luminaires are (a length in mm or inches read as metres?).
PLAUSIBLE_SIZE_M = 3.0

#: A beam narrower than this (full IES beam angle, degrees) from an opening larger than
#: NARROW_BEAM_SIZE_M is noted: a narrow beam comes from a small source or a large
#: optic, and the uniform luminance of the area model spreads it over the whole
#: opening, so near the luminaire the model is doubtful.
NARROW_BEAM_DEG = 20.0
NARROW_BEAM_SIZE_M = 0.5


def opening_note(dist: Distribution, size_m: float) -> str | None:
    """Why ``dist``'s opening (of size ``size_m``) looks implausible, or None.

    Three checks: the size above :data:`PLAUSIBLE_SIZE_M`; a beam narrower than
    :data:`NARROW_BEAM_DEG` from an opening above :data:`NARROW_BEAM_SIZE_M`; an
    EULUMDAT luminous area larger than the luminaire's own length and width.

    >>> meta = Metadata("ies", "LM-63-2002", opening=LuminousOpening("circular", 2.0, 2.0, 0))
    >>> g = np.arange(0.0, 91.0, 1.0)
    >>> spot = Distribution.from_arrays([0.0], g, [1e4 * np.exp(-(g / 5.0) ** 2)], meta=meta)
    >>> opening_note(spot, 2.0).split(":")[0]
    'a 2 m luminous opening for a 8.3 degree beam'
    """
    op = dist.meta.opening
    what = f"a {size_m:.3g} m luminous opening"
    if size_m > PLAUSIBLE_SIZE_M:
        return (f"{what}: larger than {PLAUSIBLE_SIZE_M:g} m, more than luminaires measure "
                "(a length in mm or inches read as metres?); used as given")
    dims = dist.meta.luminaire_dims_m
    if dist.meta.format == "ldt" and op is not None and dims is not None and dims[0] > 0:
        length, width = float(dims[0]), float(dims[1]) if dims[1] > 0 else float(dims[0])
        if op.length_m > 1.01 * length or op.width_m > 1.01 * width:
            return (f"the luminous area {op.length_m:g} x {op.width_m:g} m is larger than the "
                    f"luminaire ({length:g} x {width:g} m); used as given")
    if size_m > NARROW_BEAM_SIZE_M:
        beam = beam_angles(dist).beam_deg
        widest = float(np.nanmax(beam)) if np.isfinite(beam).any() else float("nan")
        if widest < NARROW_BEAM_DEG:  # narrow in every plane: a spot
            return (f"{what} for a {widest:.2g} degree beam: the area model spreads the "
                    "beam over the whole opening (used as given)")
    return None


def _finest_step_deg(dist: Distribution) -> float:
    """:attr:`AreaModel.step_deg`."""
    steps = [np.diff(dist.v_deg)]
    if len(np.unique(dist.h_stored_deg)) > 1:
        steps.append(np.diff(dist.h_deg))
    allsteps = np.concatenate(steps)
    allsteps = allsteps[allsteps > 1e-6]
    return float(allsteps.min()) if len(allsteps) else 180.0


def _dark_side(dist: Distribution, facets) -> int:
    """:attr:`AreaModel.dark_side`: is the bilinear model zero over every cell of the
    expanded grid that reaches into gamma > 90 (above) or gamma < 90 (below)?"""
    if (dist.photometric_type != "C" or len(facets) != 1 or not facets[0].two_sided
            or abs(abs(facets[0].normal[2]) - 1.0) > 1e-12):
        return 0
    v, cd = dist.v_deg, dist.intensity_cd
    cells = np.flatnonzero(np.diff(v) > 0)
    lit = np.asarray((cd[:, cells] > 0).any(axis=0) | (cd[:, cells + 1] > 0).any(axis=0))
    if not lit[v[cells + 1] > 90.0].any():
        return 1
    if not lit[v[cells] < 90.0].any():
        return -1
    return 0


def _outline(f: Facet) -> np.ndarray:
    """Points on the facet's boundary (its corners; 64 points round a disc)."""
    if f.kind == "quad":
        return f.points
    t = np.linspace(0.0, 2.0 * math.pi, 64, endpoint=False)
    c, a, b = f.points
    return c + np.cos(t)[:, None] * a + np.sin(t)[:, None] * b


def projected_areas(facets, directions: np.ndarray) -> np.ndarray:
    """(n_facets, ...) A_f c(n_f . d) for unit directions (..., 3)."""
    out = []
    for f in facets:
        cos = directions @ f.normal
        out.append(f.measure * (np.abs(cos) if f.two_sided else np.maximum(cos, 0.0)))
    return np.array(out)


def _refined(axis: np.ndarray, step_deg: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A finer axis holding every node of ``axis`` (repeats kept), and for each new
    node the cell (i, t) of the old axis it lies in (t = 0 at old nodes)."""
    nodes, cells, fracs = [axis[:1]], [np.zeros(1, dtype=int)], [np.zeros(1)]
    for i in range(len(axis) - 1):
        span = axis[i + 1] - axis[i]
        k = max(1, int(math.ceil(span / step_deg))) if span > 0 else 1
        t = np.arange(1, k + 1) / k
        nodes.append(axis[i] + t * span)
        cells.append(np.full(k, i))
        fracs.append(t)
    return np.concatenate(nodes), np.concatenate(cells), np.concatenate(fracs)


def _refine_grid(h: np.ndarray, v: np.ndarray, cd: np.ndarray, step_deg: float):
    """The bilinear model (h, v, cd) on a finer grid, reproduced exactly."""
    hr, hi, ht = _refined(h, step_deg)
    i1 = np.minimum(hi + 1, len(h) - 1)
    rows = (1.0 - ht)[:, None] * cd[hi] + ht[:, None] * cd[i1]
    vr, vi, vt = _refined(v, step_deg)
    j1 = np.minimum(vi + 1, len(v) - 1)
    return hr, vr, (1.0 - vt)[None, :] * rows[:, vi] + vt[None, :] * rows[:, j1]


def facet_distributions(dist: Distribution, facets) -> tuple[Distribution, ...]:
    """What each facet emits: ``dist`` itself for a flat opening, else
    I_f = I A_f c(n_f . d) / A_p(d) on the file's grid refined to REFINE_DEG.

    Where no facet faces a direction (A_p = 0, e.g. exactly along a luminous
    base when the sides do not face it) the facets share by area.
    """
    if len(facets) == 1 and facets[0].two_sided:
        return (dist,)
    h, v, cd = _refine_grid(dist.h_deg, dist.v_deg, dist.intensity_cd, REFINE_DEG)
    d = geometry.direction_from_angles(dist.photometric_type, h[:, None], v[None, :])
    proj = projected_areas(facets, d)
    total = proj.sum(axis=0)
    measures = np.array([f.measure for f in facets])
    tiny = total <= 1e-12 * measures.sum()
    share = np.where(tiny[None], (measures / measures.sum())[:, None, None],
                     proj / np.where(tiny, 1.0, total)[None])
    meta = Metadata(dist.meta.format, dist.meta.version, source=dist.meta.source)
    return tuple(Distribution(dist.photometric_type, "none", h, v, cd * s, meta=meta)
                 for s in share)


# ---------------------------------------------------------------------------
# nodes: parts of a facet's parameter domain, and their sub-sources
# ---------------------------------------------------------------------------
#
# A node is a box (u0, u1, v0, v1) of the facet's parameters: for a quad the
# bilinear coordinates in [0, 1]^2, for a disc the relative radius rho in [0, 1]
# and the angle phi in [0, 2 pi].

def root(f: Facet) -> tuple[float, float, float, float]:
    """The whole facet as a node."""
    return (0.0, 1.0, 0.0, 2.0 * math.pi) if f.kind == "disc" else (0.0, 1.0, 0.0, 1.0)


def _bilinear(f: Facet, u, v) -> np.ndarray:
    p00, p10, p01, p11 = f.points
    u = np.asarray(u, dtype=float)[..., None]
    v = np.asarray(v, dtype=float)[..., None]
    return (1 - u) * (1 - v) * p00 + u * (1 - v) * p10 + (1 - u) * v * p01 + u * v * p11


def _polar(f: Facet, rho, phi) -> np.ndarray:
    c, a, b = f.points
    rho = np.asarray(rho, dtype=float)[..., None]
    phi = np.asarray(phi, dtype=float)[..., None]
    return c + rho * (np.cos(phi) * a + np.sin(phi) * b)


def node_extent(f: Facet, node) -> tuple[float, float]:
    """The node's size (m) along its two parameters (a disc: radial and along the arc)."""
    u0, u1, v0, v1 = node
    if f.kind == "disc":
        # along the angle: the arc, but at most the width across (a whole ring is
        # 2 r wide, and its angle takes the periodic rule: see node_points)
        r = f.extent_m[0]
        dphi = v1 - v0
        across = 2.0 * r * u1 * (math.sin(dphi / 2) if dphi < math.pi else 1.0)
        return r * (u1 - u0), min(r * u1 * dphi, across)
    c = _bilinear(f, [u0, u1, u0, u1], [v0, v0, v1, v1])
    su = max(np.linalg.norm(c[1] - c[0]), np.linalg.norm(c[3] - c[2]))
    sv = max(np.linalg.norm(c[2] - c[0]), np.linalg.norm(c[3] - c[1]))
    return float(su), float(sv)


def node_bounds(f: Facet, node) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned bounding box (lo, hi) of the node in the luminaire frame."""
    u0, u1, v0, v1 = node
    if f.kind == "quad":
        c = _bilinear(f, [u0, u1, u0, u1], [v0, v0, v1, v1])
        return c.min(axis=0), c.max(axis=0)
    _, a, b = f.points
    # each coordinate is c + rho A cos(phi - phi_k): its extremes over the arc lie at the
    # ends or where phi = phi_k (+ pi)
    crit = np.arctan2(b, a)
    phis = [v0, v1]
    for ph in np.concatenate([crit, crit + math.pi, crit - math.pi, crit + 2 * math.pi]):
        if v0 < ph < v1:
            phis.append(float(ph))
    ph = np.array(phis)
    pts = _polar(f, np.array([u0, u1])[:, None], ph[None, :]).reshape(-1, 3)
    return pts.min(axis=0), pts.max(axis=0)


def node_spans(f: Facet, node, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The angles (radians, (m,) each) the node spans along its two parameters, seen
    from each of ``points`` (m, 3): how far the direction to the luminaire moves across
    it."""
    u0, u1, v0, v1 = node
    pairs_u: tuple[tuple[int, int], ...]
    pairs_v: tuple[tuple[int, int], ...]
    if f.kind == "quad":
        c = _bilinear(f, [u0, u1, u0, u1], [v0, v0, v1, v1])
        pairs_u, pairs_v = ((0, 1), (2, 3)), ((0, 2), (1, 3))
    else:
        phi = np.linspace(v0, v1, 5)
        c = np.vstack([_polar(f, np.full(5, u0), phi), _polar(f, np.full(5, u1), phi)])
        pairs_u = tuple((k, k + 5) for k in range(5))
        pairs_v = tuple((5 + i, 5 + j) for i in range(5) for j in range(i + 1, 5))
    w = c[None, :, :] - points[:, None, :]
    w /= np.maximum(np.sqrt(np.einsum("mkd,mkd->mk", w, w)), 1e-300)[:, :, None]

    def widest(pairs) -> np.ndarray:
        # the angle between unit vectors a, b is 2 asin(|a - b| / 2)
        d = w[:, [i for i, _ in pairs]] - w[:, [j for _, j in pairs]]
        chord = np.sqrt(np.einsum("mkd,mkd->mk", d, d)).max(axis=1)
        return 2.0 * np.arcsin(np.minimum(0.5 * chord, 1.0))

    return widest(pairs_u), widest(pairs_v)


def node_straddles(f: Facet, node, points: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """(m,) True where the plane through each point with its normal cuts the node (the
    receiver's horizon crosses it: the integrand has a kink there)."""
    u0, u1, v0, v1 = node
    if f.kind == "quad":
        c = _bilinear(f, [u0, u1, u0, u1], [v0, v0, v1, v1])
    else:
        phi = np.linspace(v0, v1, 9)
        c = np.vstack([_polar(f, np.full(9, u0), phi), _polar(f, np.full(9, u1), phi)])
    side = np.einsum("mkd,md->mk", c[None, :, :] - points[:, None, :], normals)
    return (side.min(axis=1) < 0.0) & (side.max(axis=1) > 0.0)


def split(f: Facet, node, along_u: bool, along_v: bool) -> list[tuple]:
    """The node's halves along the parameters asked for (2 or 4 children)."""
    u0, u1, v0, v1 = node
    us = [(u0, 0.5 * (u0 + u1)), (0.5 * (u0 + u1), u1)] if along_u else [(u0, u1)]
    vs = [(v0, 0.5 * (v0 + v1)), (0.5 * (v0 + v1), v1)] if along_v else [(v0, v1)]
    return [(a, b, c, d) for a, b in us for c, d in vs]


def _composite(lo: float, hi: float, cells: int, points: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights (summing to hi - lo) of ``points``-point Gauss-Legendre in
    ``cells`` equal cells of [lo, hi]."""
    x, w = _gauss(points)
    k = np.arange(cells)[:, None]
    width = (hi - lo) / cells
    return (lo + (k + x[None]) * width).ravel(), np.tile(w * width, cells)


def node_points(f: Facet, node, cells: tuple[int, int, int, int]
                ) -> tuple[np.ndarray, np.ndarray]:
    """Sub-source positions (m, 3) over the node and their shares (m,) of the facet.

    ``cells`` = (cells_u, points_u, cells_v, points_v): ``points_*`` (1 or 2)
    Gauss points in each of ``cells_*`` cells along a parameter; one point in
    all is the node's centroid with the node's whole share. A whole disc's angle
    takes 2 cells_v equally spaced points (at least 4): the periodic rule.
    """
    nu, gu, nv, gv = (int(x) for x in cells)
    u0, u1, v0, v1 = node
    if f.kind == "disc":
        if nu * gu * nv * gv == 1:
            return _sector_centroid(f, node)
        if gu == 1:  # one ring, at the centroid radius of [u0, u1] (weight rho)
            rho = np.array([(2.0 / 3.0) * (u1 ** 3 - u0 ** 3) / (u1 * u1 - u0 * u0)])
            w_rho = np.array([0.5 * (u1 * u1 - u0 * u0)]) / rho
        else:
            rho, w_rho = _composite(u0, u1, nu, gu)
        if v1 - v0 >= 2.0 * math.pi - 1e-12:
            m = max(4, 2 * nv * gv)
            phi = v0 + (np.arange(m) + 0.5) * ((v1 - v0) / m)
            w_phi = np.full(m, (v1 - v0) / m)
        else:
            phi, w_phi = _composite(v0, v1, nv, gv)
        pos = _polar(f, rho[:, None], phi[None, :])
        share = (rho * w_rho)[:, None] * w_phi[None, :] / math.pi
        return pos.reshape(-1, 3), share.ravel()
    u, wu = _composite(u0, u1, nu, gu)
    v, wv = _composite(v0, v1, nv, gv)
    uu, vv = u[:, None], v[None, :]
    pos = _bilinear(f, uu, vv)
    p00, p10, p01, p11 = f.points
    du = (1 - vv)[..., None] * (p10 - p00) + vv[..., None] * (p11 - p01)
    dv = (1 - uu)[..., None] * (p01 - p00) + uu[..., None] * (p11 - p10)
    jac = np.linalg.norm(np.cross(du, dv), axis=-1)
    if not jac.any():  # a line opening of zero width: weight by length
        jac = np.linalg.norm(du + dv, axis=-1)
    share = wu[:, None] * wv[None, :] * jac / f.measure
    return pos.reshape(-1, 3), share.ravel()


def _sector_centroid(f: Facet, node) -> tuple[np.ndarray, np.ndarray]:
    """The centroid of a disc node (an annular sector) and its share of the disc."""
    r0, r1, p0, p1 = node
    dphi = p1 - p0
    area2 = r1 * r1 - r0 * r0
    if dphi >= 2.0 * math.pi - 1e-12:
        rho = 0.0
    else:
        rho = (2.0 / 3.0) * (r1 ** 3 - r0 ** 3) / area2 * math.sin(dphi / 2) / (dphi / 2)
    pos = _polar(f, rho, 0.5 * (p0 + p1))
    return pos[None, :], np.array([area2 * dphi / (2.0 * math.pi)])
