"""Classifications built on the photometric integrals: CIE flux code, BUG, cutoff, SC, luminance.

- CIE flux code N1..N5 (CIE 52 / CIE 190 usage as in DIALux and Relux data
  sheets; standards.md 4.4), computed on the exact cones 41.41, 60, 75.52 and
  90 degrees rather than the 10-degree approximation.
- IES TM-15-11 BUG rating with the decoupled 2011 Addendum A tables
  (standards.md 4.5) from absolute luminaire lumens in the ten LCS zones.
- IES cutoff class (full cutoff / cutoff / semi-cutoff / non-cutoff) from the
  maximum cd per 1000 lamp lumens at and above 80 and 90 degrees (4.6).
- Spacing criterion after ANSI/IES LS-6 (4.7).
- Luminance table L = I / A_p from the luminous opening (4.8).

All of them work in the luminaire frame (gamma from nadir, C0 along +x) in
**IES orientation**: the forward (street) side is C 270 -> 0 -> 90. For CIE road
data whose street side is C90, pass ``forward_c_deg=90`` to :func:`bug_rating`.

References
----------
IES TM-15-11 Addendum A (2011); IES LM-63-2002; ANSI/IES LS-6-20; CIE 190:2010;
``/work/shared/docs/standards.md`` 4.4-4.8.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import geometry
from .errors import InputError
from .photometry import (
    _ALL_EDGES_DEG,
    _angles,
    _check_dist,
    _cumulative,
    _exact_down_up,
    _grid_cache,
    _model_c_product,
    operating_lamp_flux_lm,
    _ratios,
    _rows_from,
    _rows_index,
    _sector_zone_flux,
    _zone_table,
    luminous_flux,
)

__all__ = [
    "CIEFluxCode",
    "cie_flux_code",
    "BUG_LIMITS_LM",
    "BugRating",
    "bug_rating",
    "CUTOFF_LIMITS_CD_PER_KLM",
    "cutoff_class",
    "SpacingCriterion",
    "spacing_criterion",
    "LuminanceTable",
    "luminance_table",
    "projected_area_m2",
]


# ---------------------------------------------------------------------------
# CIE flux code
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class CIEFluxCode:
    """CIE flux code values in percent (unrounded).

    N1 = flux(0-41.4) / flux(0-90), N2 = flux(0-60) / flux(0-90),
    N3 = flux(0-75.5) / flux(0-90), N4 = DFF = flux(0-90) / flux(0-180),
    N5 = LOR (taken as 100 for absolute photometry, standards.md 4.2).
    ``str()`` gives the rounded code, e.g. ``"45 78 96 100 72"``.
    """

    n1: float
    n2: float
    n3: float
    n4: float
    n5: float

    def __str__(self) -> str:
        return " ".join(str(int(round(x))) for x in (self.n1, self.n2, self.n3, self.n4, self.n5))


def _flux_code_from_table(table, ratios) -> CIEFluxCode:
    per = table.sum(axis=0).tolist()
    edges = _ALL_EDGES_DEG
    down = _cumulative(edges, per, 0.0, 90.0)
    total = ratios.flux_lm
    cones = [_cumulative(edges, per, 0.0, e) for e in
             (math.degrees(math.acos(0.75)), 60.0, math.degrees(math.acos(0.25)))]
    n123 = [100.0 * c / down if down > 0 else 0.0 for c in cones]
    n4 = 100.0 * ratios.down_lm / total if total > 0 else 0.0
    n5 = 100.0 * ratios.lor if ratios.lor is not None else 100.0
    return CIEFluxCode(*n123, n4, n5)


def cie_flux_code(dist) -> CIEFluxCode:
    """CIE flux code N1..N5 (standards.md 4.4), on the exact cone angles.

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> iso = Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 1.0]])  # none above 90
    >>> str(cie_flux_code(iso))   # equal solid angles: 25, 50, 75 %
    '25 50 75 100 100'
    """
    _check_dist(dist)
    down, up = _exact_down_up(dist)
    return _flux_code_from_table(_zone_table(dist), _ratios(dist, down, up))


# ---------------------------------------------------------------------------
# BUG (TM-15-11 Addendum A)
# ---------------------------------------------------------------------------

#: TM-15-11 Addendum A (2011) maximum zone lumens for ratings 0..4 (5 = above).
BUG_LIMITS_LM = {
    "B": {"BH": (110, 500, 1000, 2500, 5000), "BM": (220, 1000, 2500, 5000, 8500),
          "BL": (110, 500, 1000, 2500, 5000)},
    "U": {"UH": (0, 10, 50, 500, 1000), "UL": (0, 10, 50, 500, 1000)},
    "G": {"FVH": (10, 100, 225, 350, 500), "BVH": (10, 100, 225, 350, 500),
          "FH": (660, 1800, 5000, 7500, 12000), "BH": (110, 500, 1000, 2500, 5000)},
}

_BUG_BANDS = {"L": (0.0, 30.0), "M": (30.0, 60.0), "H": (60.0, 80.0), "VH": (80.0, 90.0)}


@dataclass(frozen=True)
class BugRating:
    """IES TM-15-11 BUG rating.

    Attributes
    ----------
    b, u, g : int
        Backlight, uplight and glare ratings, 0..5.
    zone_lumens : dict
        Luminaire lumens in FL, FM, FH, FVH, BL, BM, BH, BVH, UL, UH (absolute).
    limiting : dict
        For each of "B", "U", "G" the zone that set the rating.
    """

    b: int
    u: int
    g: int
    zone_lumens: dict
    limiting: dict

    def __str__(self) -> str:
        return f"B{self.b} U{self.u} G{self.g}"


def _grade(lumens: float, limits) -> int:
    for i, lim in enumerate(limits):
        if lumens <= lim + 1e-9 + 1e-12 * lim:
            return i
    return len(limits)


def _bug_zones(table) -> dict:
    edges = _ALL_EDGES_DEG
    fwd, back = table[0], table[1]
    z = {}
    for side, row in (("F", fwd.tolist()), ("B", back.tolist())):
        for band, (lo, hi) in _BUG_BANDS.items():
            z[side + band] = _cumulative(edges, row, lo, hi)
    both = (fwd + back).tolist()
    z["UL"] = _cumulative(edges, both, 90.0, 100.0)
    z["UH"] = _cumulative(edges, both, 100.0, 180.0)
    return z


def _bug_from_zones(zones: dict, quadrilateral: bool) -> BugRating:
    ratings, limiting = {}, {}
    for letter, table in BUG_LIMITS_LM.items():
        best, which = -1, None
        for zone, limits in table.items():
            if letter == "G" and zone == "BH" and quadrilateral:
                limits = table["FH"]
            r = _grade(zones[zone], limits)
            if r > best:
                best, which = r, zone
        ratings[letter], limiting[letter] = best, which
    return BugRating(ratings["B"], ratings["U"], ratings["G"], dict(zones), limiting)


def _is_quadrilateral(dist, quadrilateral) -> bool:
    if quadrilateral is None:
        return dist.photometric_type == "C" and dist.symmetry in ("rotational", "quadrant")
    return bool(quadrilateral)


def _bug_from_table(dist, table, *, quadrilateral=None) -> BugRating:
    return _bug_from_zones(_bug_zones(table), _is_quadrilateral(dist, quadrilateral))


def bug_rating(dist, *, forward_c_deg: float = 0.0, quadrilateral: bool | None = None
               ) -> BugRating:
    """IES TM-15-11 Backlight-Uplight-Glare rating (2011 Addendum A tables).

    Parameters
    ----------
    dist : Distribution
        Real (absolute) candela: relative data are already scaled to their rated
        lamps by the readers.
    forward_c_deg : float
        C angle of the middle of the forward (street) side. IES orientation is
        0 (forward = C 270 -> 0 -> 90); CIE road data (street side C90) use 90.
    quadrilateral : bool, optional
        Type V / VS luminaires, for which the glare limit of BH is that of FH
        [standards.md 4.5, recalled]. Default: rotational or quadrant symmetry.

    Returns
    -------
    BugRating
        ``str(rating)`` reads like ``"B1 U0 G1"``.

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> g = np.arange(0.0, 91.0, 1.0)
    >>> d = Distribution.from_arrays([0.0], g, [1000 * np.cos(np.radians(g))])
    >>> r = bug_rating(d)   # FVH: 1000 pi (1 - sin(80)^2) / 2 = 47 lm > 10
    >>> str(r), round(r.zone_lumens["FVH"])
    ('B1 U0 G1', 47)
    """
    _check_dist(dist)
    f = float(_angles(forward_c_deg, "forward_c_deg")[0]) % 360.0
    table = _sector_zone_flux(dist, [(f - 90.0, f + 90.0), (f + 90.0, f + 270.0)],
                              _ALL_EDGES_DEG)
    return _bug_from_table(dist, table, quadrilateral=quadrilateral)


# ---------------------------------------------------------------------------
# IES cutoff class
# ---------------------------------------------------------------------------

#: (max cd/klm at or above 90 deg, at or above 80 deg) per IES cutoff class.
CUTOFF_LIMITS_CD_PER_KLM = {
    "full cutoff": (0.0, 100.0),
    "cutoff": (25.0, 100.0),
    "semi-cutoff": (50.0, 200.0),
}


def _max_at_or_above(dist, gammas_deg) -> list[float]:
    """The model's maximum over gamma >= each of ``gammas_deg`` (all C)."""
    if dist.photometric_type == "C":
        # bilinear cells: the maximum over a gamma range is at a grid plane, at a
        # gamma node or at the range's lower edge
        v = dist.v_deg
        cd = dist.intensity_cd
        # the maximum over C of every gamma node; its maximum over j: is cd[:, j:].max()
        col_max = cd.max(axis=0)
        out = []
        for gd in gammas_deg:
            j = int(np.searchsorted(v, gd, side="left"))  # first node at or above gd
            best = float(col_max[j:].max()) if j < len(v) else 0.0
            if 0 < j < len(v) and v[j] > gd:  # the model at gd, inside cell j-1
                t = (gd - v[j - 1]) / (v[j] - v[j - 1])
                best = max(best, float(((1 - t) * cd[:, j - 1] + t * cd[:, j]).max()))
            out.append(best)
        return out
    c = np.arange(0.0, 360.0, 0.5)
    out = []
    for gd in gammas_deg:
        g = np.concatenate([np.arange(gd, 180.0, 0.25), [180.0]])
        out.append(float(np.max(dist.intensity(c[:, None], g[None, :]))))
    return out


def cutoff_class(dist, *, flux_lm: float | None = None) -> str:
    """IES cutoff class: ``"full cutoff"``, ``"cutoff"``, ``"semi-cutoff"`` or ``"non-cutoff"``.

    The limits are the maximum cd per 1000 **lamp** lumens at or above 90 and
    at or above 80 degrees from nadir, at every lateral angle (standards.md
    4.6), the lamp lumens being those under the same operating factors as the
    candela (rated x ballast factor), so the class does not change with
    ``with_ballast``. For absolute photometry the luminaire flux stands in for
    the lamp flux (LOR taken as 1). Exact on the model for type C; types A/B are sampled
    every 0.5 deg in C and 0.25 deg in gamma.

    Parameters
    ----------
    flux_lm : float, optional
        The luminaire flux if already known (absolute photometry only).

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> g = np.arange(0.0, 91.0, 1.0)
    >>> str(cutoff_class(Distribution.from_arrays([0.0], g, [np.cos(np.radians(g))])))
    'full cutoff'
    """
    _check_dist(dist)
    # cd per 1000 lamp lumens under the same operating factors as the candela
    lamp = operating_lamp_flux_lm(dist)
    if lamp is None or not lamp > 0:
        lamp = luminous_flux(dist) if flux_lm is None else float(flux_lm)
    if not lamp > 0:
        return "non-cutoff"
    i90, i80 = (x * 1000.0 / lamp for x in _max_at_or_above(dist, (90.0, 80.0)))
    tol = 1e-9
    for name, (lim90, lim80) in CUTOFF_LIMITS_CD_PER_KLM.items():
        if i90 <= lim90 + tol and i80 <= lim80 + tol:
            return name
    return "non-cutoff"


# ---------------------------------------------------------------------------
# spacing criterion
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class SpacingCriterion:
    """Spacing criterion per plane (spacing / mounting height; None where undefined).

    ``c0_c180`` and ``c90_c270``: two luminaires, I(theta) = I(0) / (2 cos^3 theta)
    with I(theta) the mean of the two opposite half planes; ``diagonal``: four
    luminaires on a square, I(theta, 45) = I(0) / (4 cos^3 theta) with the mean
    of the four diagonal half planes; SC = 2 tan(theta) in each case
    (standards.md 4.7).
    """

    c0_c180: float | None
    c90_c270: float | None
    diagonal: float | None


def _sc_root(theta_deg: np.ndarray, prof: np.ndarray, k: float, i0: float,
             cos3: np.ndarray | None = None) -> float | None:
    th = np.radians(theta_deg)
    if cos3 is None:
        cos3 = np.cos(th) ** 3
    g = k * prof * cos3 - i0
    below = g < 0
    j = int(below.argmax())
    if not below[j]:
        return None
    if j == 0:  # the planes' own nadir values are below the criterion: undefined
        return None
    a, b = float(th[j - 1]), float(th[j])
    fa, fb = float(prof[j - 1]), float(prof[j])
    slope = (fb - fa) / (b - a) if b > a else 0.0
    ga, gb = float(g[j - 1]), float(g[j])
    # Newton on the segment (I linear in theta there), from the secant root,
    # kept inside the bracket; g is smooth on it so this converges in a few steps
    x = a + (b - a) * ga / (ga - gb)
    lo, hi = a, b
    for _ in range(30):
        i = fa + slope * (x - a)
        c = math.cos(x)
        f = k * i * c ** 3 - i0
        if f >= 0:
            lo = x
        else:
            hi = x
        df = k * (slope * c ** 3 - 3.0 * i * c * c * math.sin(x))
        step = f / df if df != 0 else 0.0
        nx = x - step
        if not lo <= nx <= hi:
            nx = 0.5 * (lo + hi)
        if abs(nx - x) < 1e-15:
            x = nx
            break
        x = nx
    return 2.0 * math.tan(x)


_SC_PLANES_DEG = np.array([0.0, 180.0, 90.0, 270.0, 45.0, 135.0, 225.0, 315.0])
_SC_PLANES_DEG.setflags(write=False)


def spacing_criterion(dist) -> SpacingCriterion:
    """Spacing criterion (ANSI/IES LS-6 method, standards.md 4.7) from the lower hemisphere.

    Type C: the model is linear in gamma between its gamma nodes in every
    plane, so the root is solved (Newton inside the bracketing segment) on the
    model itself. Types A/B: the model sampled every 0.25 deg, linear between.

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> g = np.arange(0.0, 91.0, 0.5)
    >>> sc = spacing_criterion(Distribution.from_arrays([0.0], g, [np.ones_like(g)]))
    >>> round(sc.c0_c180, 3)   # isotropic: 2 tan(acos(0.5 ** (1/3)))
    1.533
    """
    _check_dist(dist)
    c = _SC_PLANES_DEG
    if dist.photometric_type == "C":
        # the model on the axis is its pole value (what intensity(0, 0) returns)
        i0 = float(dist._pole_values[0])
    else:
        i0 = float(dist.intensity(0.0, 0.0))
    if not i0 > 0:
        raise InputError("the spacing criterion needs a non-zero intensity at nadir")
    if dist.photometric_type == "C":
        # every plane of the model is linear in gamma between the gamma nodes:
        # the nodes up to 90 (the data side of a repeated 90) describe it exactly
        cache = _grid_cache(dist)
        setup = cache.get("spacing-criterion")
        if setup is None:
            v = dist.v_deg
            keep = np.nonzero((v <= 90.0) & np.concatenate([[True], np.diff(v) > 0]))[0]
            theta = v[keep]
            cos3 = np.cos(np.radians(theta)) ** 3
            setup = cache["spacing-criterion"] = (keep, theta, _rows_index(dist.h_deg, c),
                                                  cos3)
        keep, theta, rows, cos3 = setup
        # the eight planes first, then their gamma nodes (elementwise: the same values)
        prof = _rows_from(dist.intensity_cd, rows)[:, keep]
    else:
        theta = np.arange(0.0, 90.0 + 1e-9, 0.25)
        # at exactly 0 the model gives the polar mean in every plane; use each
        # plane's own limit there (1e-9 deg)
        at = theta.copy()
        at[0] = 1e-9
        prof = dist.intensity(c[:, None], at[None, :])
        cos3 = None
    out = [_sc_root(theta, prof[0:2].mean(axis=0), 2.0, i0, cos3),
           _sc_root(theta, prof[2:4].mean(axis=0), 2.0, i0, cos3),
           _sc_root(theta, prof[4:8].mean(axis=0), 4.0, i0, cos3)]
    return SpacingCriterion(*out)


# ---------------------------------------------------------------------------
# luminance
# ---------------------------------------------------------------------------

def _ellipse_width(a, b, u, w):
    """Projected width of an ellipse (semi-axes a along u, b along w) seen from (u, w)."""
    return 2.0 * np.sqrt((a * w) ** 2 + (b * u) ** 2)


def projected_area_m2(dist, c_deg, gamma_deg) -> np.ndarray:
    """Projected luminous area in m^2 seen from (C, gamma), broadcast.

    IES shapes follow Radiance's box/cylinder projections (standards.md 4.8):
    a box projects as ``l w |dz| + w h |dx| + l h |dy|``. EULUMDAT luminous
    areas with per-side heights add each side face (C0 face along +x, of
    width the dimension along y) only towards the directions it faces; a
    round luminous area (width 0) with side heights is a vertical cylinder
    wall, ``D h sin(gamma)`` for equal heights (standards.md 4.8).

    Examples
    --------
    >>> from luxkit.distribution import Distribution, LuminousOpening, Metadata
    >>> meta = Metadata("ies", "LM-63-2002",
    ...                 opening=LuminousOpening("rectangular", 0.6, 0.3, 0.0))
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 1.0]], meta=meta)
    >>> round(float(projected_area_m2(d, 0.0, 60.0)), 12)
    0.09
    """
    op = dist.meta.opening
    d = geometry.direction_from_c_gamma(c_deg, gamma_deg)
    dx, dy, dz = np.abs(d[..., 0]), np.abs(d[..., 1]), np.abs(d[..., 2])
    if op is None:
        return np.zeros(dx.shape)
    l, w, h = float(op.length_m), float(op.width_m), float(op.height_m)
    shape = op.shape
    heights = dist.meta.luminous_heights_m
    if dist.meta.format == "ldt" and heights is not None:
        round_ = shape in ("circular", "ellipse", "vertical cylinder",
                           "vertical ellipsoidal cylinder") or w == 0.0
        ww = w if w > 0 else l
        base = (np.pi / 4.0 * l * ww if round_ else l * ww) * dz
        sx, sy = d[..., 0], d[..., 1]
        h0, h90, h180, h270 = (float(x) for x in heights)
        if round_:
            # a (elliptic) cylinder wall: width 2 sqrt((a sy)^2 + (b sx)^2) / sin(g)
            # times sin(g); the side heights are blended by the direction's share
            # cos^2 C / sin^2 C of each side (exact for equal heights)
            rho2 = sx * sx + sy * sy
            safe = np.where(rho2 > 0, rho2, 1.0)
            h_eff = (h0 * np.maximum(sx, 0) ** 2 + h180 * np.maximum(-sx, 0) ** 2
                     + h90 * np.maximum(sy, 0) ** 2 + h270 * np.maximum(-sy, 0) ** 2) / safe
            sides = h_eff * _ellipse_width(l / 2.0, ww / 2.0, sx, sy)
        else:
            sides = (ww * (h0 * np.maximum(sx, 0) + h180 * np.maximum(-sx, 0))
                     + l * (h90 * np.maximum(sy, 0) + h270 * np.maximum(-sy, 0)))
        return base + sides
    a, b, c = l / 2.0, w / 2.0, h / 2.0
    if shape == "point":
        return np.zeros(dx.shape)
    if shape == "rectangular":
        return l * w * dz
    if shape == "box":
        return l * w * dz + w * h * dx + l * h * dy
    if shape in ("circular", "ellipse"):
        return np.pi * a * b * dz
    if shape in ("vertical cylinder", "vertical ellipsoidal cylinder"):
        return np.pi * a * b * dz + h * _ellipse_width(a, b, dx, dy)
    if shape in ("sphere", "ellipsoidal spheroid"):
        return np.pi * np.sqrt((b * c * dx) ** 2 + (a * c * dy) ** 2 + (a * b * dz) ** 2)
    if shape in ("horizontal cylinder along x", "horizontal ellipsoidal cylinder along x"):
        return np.pi * b * c * dx + l * _ellipse_width(b, c, dy, dz)
    if shape in ("horizontal cylinder along y", "horizontal ellipsoidal cylinder along y"):
        return np.pi * a * c * dy + w * _ellipse_width(a, c, dx, dz)
    if shape in ("vertical circle facing x", "vertical ellipse facing x"):
        return np.pi * b * c * dx
    raise InputError(f"unknown luminous opening shape {shape!r}")


@dataclass(frozen=True)
class LuminanceTable:
    """Luminance in cd/m^2 at gamma x C (NaN where the projected area is zero).

    Attributes
    ----------
    c_deg : (n_c,) float
    gamma_deg : (n_g,) float
    luminance_cd_m2 : (n_c, n_g) float
    """

    c_deg: np.ndarray
    gamma_deg: np.ndarray
    luminance_cd_m2: np.ndarray

    def as_dict(self) -> dict:
        """``{"C0": {"45": L, ...}, ...}`` with None for NaN."""
        g_keys = [f"{g:g}" for g in self.gamma_deg.tolist()]
        return {f"C{c:g}": {k: (x if math.isfinite(x) else None) for k, x in zip(g_keys, row)}
                for c, row in zip(self.c_deg.tolist(), self.luminance_cd_m2.tolist())}


def _luminous_area(dist, c, g):
    """``(area > 0, area or 1 where 0)`` of :func:`projected_area_m2` on C x gamma.

    Cached on the instance, keyed by the opening as it is now (the metadata
    can be replaced, the cache cannot go stale).
    """
    op = dist.meta.opening
    heights = dist.meta.luminous_heights_m
    key = ("luminous-area", c.tobytes(), g.tobytes(), dist.meta.format,
           None if op is None else (op.shape, float(op.length_m), float(op.width_m),
                                    float(op.height_m)),
           None if heights is None else tuple(float(x) for x in heights))
    cache = _grid_cache(dist)
    got = cache.get(key)
    if got is None:
        area = projected_area_m2(dist, c[:, None], g[None, :])
        lit = area > 0
        safe = np.where(lit, area, 1.0)
        lit.setflags(write=False)
        safe.setflags(write=False)
        got = cache[key] = (lit, safe)
    return got


def luminance_table(dist, *, c_deg=(0.0, 90.0, 180.0, 270.0),
                    gamma_deg=(45.0, 50.0, 55.0, 60.0, 65.0, 70.0, 75.0, 80.0, 85.0)
                    ) -> LuminanceTable:
    """Luminance L = I / A_p in cd/m^2 (standards.md 4.8) from the luminous area.

    Raises
    ------
    InputError
        When the file gives no luminous area (a point source).

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution, LuminousOpening, Metadata
    >>> meta = Metadata("ies", "LM-63-2002",
    ...                 opening=LuminousOpening("rectangular", 0.5, 0.5, 0.0))
    >>> g = np.arange(0.0, 91.0, 5.0)
    >>> d = Distribution.from_arrays([0.0], g, [100 * np.cos(np.radians(g))], meta=meta)
    >>> t = luminance_table(d)   # Lambertian: the same luminance everywhere
    >>> np.allclose(t.luminance_cd_m2, 400.0)
    True
    """
    _check_dist(dist)
    c = _angles(c_deg, "c_deg")
    g = _angles(gamma_deg, "gamma_deg")
    lit, safe_area = _luminous_area(dist, c, g)
    if not lit.any():
        raise InputError("the luminance table needs a luminous area; this file gives none "
                         "(a point source)")
    if dist.photometric_type == "C":
        cd = _model_c_product(dist, c, g)  # = dist.intensity(c[:, None], g[None, :])
    else:
        cd = dist.intensity(c[:, None], g[None, :])
    with np.errstate(divide="ignore", invalid="ignore"):
        lum = np.where(lit, cd / safe_area, np.nan)
    return LuminanceTable(c, g, lum)
