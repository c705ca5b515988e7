"""The luminous intensity distribution model I(direction) in candela.

One model for every format and photometric type. A :class:`Distribution`
keeps

- what the file stored: ``h_stored_deg`` (C or H angles), ``v_stored_deg``
  (gamma or V angles) and ``values_stored`` (shape ``(n_h, n_v)``, the numbers
  as written: candela before the multiplier for IES, cd/klm for EULUMDAT);
- the ``symmetry`` that the stored angle set implies (see :data:`SYMMETRIES`);
- the expansion of the stored values to the whole sphere (``h_deg``, ``v_deg``,
  ``grid``), exact at every stored angle and its mirrors, zero where the file
  has no data (a file whose gamma ends at 90 emits nothing above 90). Where
  the data stop inside the sphere the boundary angle appears twice: once with
  the data value, once with zero, so the model has a step there;
- the factors that turn stored values into candela: ``candela_factor`` (the
  IES candela multiplier; for EULUMDAT lamp flux/1000 times the conversion
  factor), ``operating_factor`` (ballast factor, and the ballast-lamp factor of
  LM-63-1986/1991 files; 1 when switched off) and ``scale`` (a user's lumen
  override or tilt factor);
- :class:`Metadata`: everything else the file says.

The interpolation model is bilinear in (h, v) on the expanded grid, periodic in
h (C across 0/360; H across +-180 for types A/B). Exactly at a pole every plane
gives the span-weighted mean of the pole values, so the model is single-valued
there. Angle conventions are in :mod:`luxkit.geometry`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any

import numpy as np
import numpy.typing as npt

from . import geometry
from ._checks import check_number
from .errors import InputError, ParseWarning

__all__ = ["Distribution", "Metadata", "LampSet", "Tilt", "LuminousOpening", "SYMMETRIES",
           "expand", "MAX_INTENSITY_CD", "ANGLE_RANGES", "increasing_problem",
           "first_not_increasing",
           "angle_range_problem", "intensity_problem", "gamma_coverage_problem",
           "gamma_coverage_note", "cell_search", "lerp", "bilinear", "require_distribution"]

#: Symmetry names, per photometric type.
#:
#: type C: ``"none"`` (0..360 stored), ``"rotational"`` (one plane), ``"quadrant"``
#: (0..90), ``"bilateral-c0"`` (about the C0-C180 plane: 0..180 or 180..360
#: stored), ``"bilateral-c90"`` (about the C90-C270 plane: 90..270 stored, or
#: -90..90 meaning C270 -> C0 -> C90 as EULUMDAT Isym 3 stores it).
#: types A and B: ``"none"`` (H -90..90 or wider), ``"lateral"`` (H 0..90,
#: I(-H) = I(H)).
SYMMETRIES = {
    "C": ("none", "rotational", "quadrant", "bilateral-c0", "bilateral-c90"),
    "B": ("none", "lateral"),
    "A": ("none", "lateral"),
}


#: The largest luminous intensity luxkit accepts, in cd: 25 times the brightest
#: searchlight built (the Luxor Sky Beam, about 4e10 cd). Far enough below float
#: overflow that fluxes (x 4 pi), ratios and illuminances (I / d^2 with d >= 1e-6 m)
#: of any accepted distribution stay finite. The candela multiplier, ballast
#: factors, lamp flux and scale must keep the largest stored value under it.
MAX_INTENSITY_CD = 1e12

#: Range (degrees) of each stored angle list, by photometric type and axis. A type C
#: horizontal list may also be -90..90 (EULUMDAT Isym 3: C270 -> C0 -> C90).
ANGLE_RANGES = {
    ("C", "vertical"): (0.0, 180.0), ("C", "horizontal"): (0.0, 360.0),
    ("B", "vertical"): (-90.0, 90.0), ("B", "horizontal"): (-180.0, 180.0),
    ("A", "vertical"): (-90.0, 90.0), ("A", "horizontal"): (-180.0, 180.0),
}


def increasing_problem(name: str, angles) -> str | None:
    """What is wrong with the order of an angle list, or None if strictly increasing.

    The readers and :meth:`Distribution.from_arrays` word it alike.

    >>> increasing_problem("vertical", np.array([0.0, 10.0, 5.0]))
    'expected increasing vertical angles, found 5 after 10'
    >>> increasing_problem("vertical", np.array([0.0, 10.0])) is None
    True
    """
    a = np.asarray(angles, dtype=float)
    k = first_not_increasing(a)
    if k is None:
        return None
    return f"expected increasing {name} angles, found {a[k]:g} after {a[k - 1]:g}"


def first_not_increasing(angles: np.ndarray) -> int | None:
    """Index of the first angle that is not above the one before it, or None.

    >>> first_not_increasing(np.array([0.0, 10.0, 10.0, 5.0]))
    2
    >>> first_not_increasing(np.array([1.0])) is None
    True
    """
    bad = np.flatnonzero(angles[1:] - angles[:-1] <= 0)  # np.diff, without its call overhead
    return int(bad[0]) + 1 if bad.size else None


def angle_range_problem(photometric_type: str, name: str, angles, lo: float | None = None,
                        hi: float | None = None) -> str | None:
    """What is wrong with the range of an increasing angle list, or None.

    ``lo``/``hi`` default to :data:`ANGLE_RANGES` (1e-9 degree tolerance).

    >>> angle_range_problem("C", "vertical", np.array([0.0, 200.0]))
    'expected type C vertical angles within 0..180, found 0..200'
    """
    a = np.asarray(angles, dtype=float)
    dlo, dhi = ANGLE_RANGES[(photometric_type, name)]
    lo = dlo if lo is None else lo
    hi = dhi if hi is None else hi
    if a[0] < lo - 1e-9 or a[-1] > hi + 1e-9:
        return (f"expected type {photometric_type} {name} angles within {lo:g}..{hi:g}, found "
                f"{a[0]:g}..{a[-1]:g}")
    return None


def gamma_coverage_problem(gamma_deg) -> str | None:
    """Why a type C gamma (vertical) list has no clear meaning, or None.

    A list of more than one angle must reach gamma 90 from one side: start
    within 0..90 and end within 90..180 (1e-6 degree tolerance). It then covers
    at least one whole hemisphere up to the horizon, and the model is 0 outside
    the stored range (see :func:`gamma_coverage_note`). A list such as 0..60 or
    100..180 stops short of the horizon; what lies between it and the horizon
    is not said. A one-angle list is not judged here.

    >>> gamma_coverage_problem(np.array([0.0, 30.0, 60.0]))
    'expected type C vertical angles that start within 0..90 and end within 90..180, found 0..60'
    >>> gamma_coverage_problem(np.array([0.0, 70.0, 140.0])) is None
    True
    """
    g = np.asarray(gamma_deg, dtype=float)
    if len(g) < 2 or (g[0] <= 90.0 + _GAMMA_TOL and g[-1] >= 90.0 - _GAMMA_TOL):
        return None
    return ("expected type C vertical angles that start within 0..90 and end within 90..180, "
            f"found {g[0]:g}..{g[-1]:g}")


def gamma_coverage_note(gamma_deg) -> str | None:
    """What the model assumes outside a partial gamma range, or None.

    None for the ranges LM-63 names (0..90, 90..180, 0..180: a missing
    hemisphere is dark) and for a one-angle list; otherwise a note that the
    model emits nothing below the first and/or above the last stored angle.

    >>> gamma_coverage_note(np.array([0.0, 70.0, 140.0]))
    'type C vertical angles 0..140: the model emits nothing above gamma 140'
    >>> gamma_coverage_note(np.array([0.0, 45.0, 90.0])) is None
    True
    """
    g = np.asarray(gamma_deg, dtype=float)
    if len(g) < 2:
        return None
    low = not any(abs(g[0] - a) <= _GAMMA_TOL for a in (0.0, 90.0))
    high = not any(abs(g[-1] - a) <= _GAMMA_TOL for a in (90.0, 180.0))
    if not (low or high):
        return None
    where = " and ".join(([f"below gamma {g[0]:g}"] if low else [])
                         + ([f"above gamma {g[-1]:g}"] if high else []))
    return f"type C vertical angles {g[0]:g}..{g[-1]:g}: the model emits nothing {where}"


_GAMMA_TOL = 1e-6  # degrees: how near 0, 90 or 180 a first or last gamma counts as there


def intensity_problem(max_stored: float, factor: float) -> str | None:
    """Why stored values up to ``max_stored`` times ``factor`` leave 0..MAX_INTENSITY_CD cd.

    None when the largest intensity is finite, >= 0 and at most
    :data:`MAX_INTENSITY_CD`. The readers call it where the factors enter.

    >>> intensity_problem(1000.0, 1e300)  # doctest: +ELLIPSIS
    'expected a largest intensity of at most 1e+12 cd, found 1000 x 1e+300 = 1e+303 cd ...'
    """
    peak = float(max_stored) * float(factor)  # Python floats: inf or nan, never an error
    if 0.0 <= peak <= MAX_INTENSITY_CD:
        return None
    return (f"expected a largest intensity of at most {MAX_INTENSITY_CD:g} cd, found "
            f"{float(max_stored):g} x {float(factor):g} = {peak:g} cd (largest stored value x "
            "candela multiplier, ballast factor and lamp flux factors)")


@dataclass(frozen=True)
class LampSet:
    """One lamp set. ``flux_lm`` is the total of the set (None for absolute photometry)."""

    count: int
    flux_lm: float | None
    watts: float | None = None
    lamp_type: str = ""
    color: str = ""
    cri: str = ""


@dataclass(frozen=True, eq=False)
class Tilt:
    """LM-63 TILT data: candela factors against the luminaire's installed tilt.

    Attributes
    ----------
    geometry : int
        1 lamp vertical; 2 lamp horizontal along the C0-C180 axis; 3 lamp
        horizontal along the C90-C270 axis.
    angles_deg, factors : (n,) float
        The tilt table.
    source : str
        ``"INCLUDE"`` or the path of the tilt file.
    """

    geometry: int
    angles_deg: np.ndarray
    factors: np.ndarray
    source: str = "INCLUDE"

    def factor(self, tilt_deg) -> np.ndarray:
        """Multiplying factor at an installed tilt in degrees (linear, clamped).

        A table that ends at or below 90 covers 90..180 by folding (as ies2rad).

        >>> t = Tilt(1, np.array([0.0, 90.0]), np.array([1.0, 0.5]))
        >>> float(t.factor(45.0)), float(t.factor(135.0))
        (0.75, 0.75)
        """
        a = np.abs(np.asarray(tilt_deg, dtype=float))
        if self.angles_deg[-1] <= 90.0:
            a = np.where(a > 90.0, 180.0 - a, a)
        return np.interp(a, self.angles_deg, self.factors)


@dataclass(frozen=True)
class LuminousOpening:
    """The luminous opening (IES) or luminous area (EULUMDAT), in metres.

    ``shape`` is one of ``point``, ``rectangular``, ``box`` (rectangular with
    luminous sides), ``circular``, ``ellipse``, ``vertical cylinder``,
    ``vertical ellipsoidal cylinder``, ``sphere``, ``ellipsoidal spheroid``,
    ``horizontal cylinder along x``, ``horizontal ellipsoidal cylinder along x``,
    ``horizontal cylinder along y``, ``horizontal ellipsoidal cylinder along y``,
    ``vertical circle facing x``, ``vertical ellipse facing x``; ``length_m`` is
    along x (C0-C180), ``width_m`` along y, ``height_m`` along z, all >= 0.
    """

    shape: str
    length_m: float
    width_m: float
    height_m: float


@dataclass(eq=False)
class Metadata:
    """Everything a file says besides the candela table.

    Fields that a format does not have are None (or empty).
    """

    format: str  # "ies", "ldt", "tm33" or "gldf"
    version: str  # e.g. "LM-63-2002", "LM-63-1986", "EULUMDAT"
    source: str = "<string>"
    encoding: str = "utf-8"
    # IES
    keywords: dict[str, str] = field(default_factory=dict)
    keyword_lines: list[tuple[str, str]] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    lamps: list[LampSet] = field(default_factory=list)
    lumens_per_lamp: float | None = None
    candela_multiplier: float = 1.0
    ballast_factor: float = 1.0
    ballast_lamp_factor: float = 1.0
    file_generation_type: float | None = None
    input_watts: float | None = None
    units_type: int | None = None
    opening: LuminousOpening | None = None
    tilt: Tilt | None = None
    tilt_spec: str = "NONE"
    #: luminaire flux the file declares for absolute photometry (EULUMDAT 26c with 26a < 0)
    luminaire_flux_lm: float | None = None
    # EULUMDAT
    company: str | None = None
    ityp: int | None = None
    isym: int | None = None
    measurement_report: str | None = None
    luminaire_name: str | None = None
    luminaire_number: str | None = None
    file_name: str | None = None
    date_user: str | None = None
    luminaire_dims_m: tuple[float, float, float] | None = None
    luminous_heights_m: tuple[float, float, float, float] | None = None
    dff_pct: float | None = None
    lorl_pct: float | None = None
    conversion_factor: float | None = None
    measurement_tilt_deg: float | None = None
    direct_ratios: tuple[float, ...] | None = None
    #: what a format holds beyond the intensity model (TM-33: emitters, spectral, radiant,
    #: photon and custom data; GLDF: the product and the variant read), by name
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def manufacturer(self) -> str | None:
        """The manufacturer: IES ``[MANUFAC]``, else the EULUMDAT company (None if neither)."""
        return self.keywords.get("MANUFAC") or self.company

    @property
    def luminaire(self) -> str | None:
        """The luminaire's name: IES ``[LUMINAIRE]``, the EULUMDAT luminaire name, else ``[LUMCAT]`` (None if none)."""
        return (self.keywords.get("LUMINAIRE") or self.luminaire_name
                or self.keywords.get("LUMCAT") or None)


# ---------------------------------------------------------------------------
# expansion
# ---------------------------------------------------------------------------

def _fold_c(c: np.ndarray, symmetry: str, stored: np.ndarray) -> np.ndarray:
    """Map C angles in [0, 360] into the stored range."""
    if symmetry == "rotational":
        return np.full_like(c, stored[0])
    if symmetry == "quadrant":
        f = np.mod(c, 180.0)
        f = np.where(f > 90.0, 180.0 - f, f)
        # 180 -> 0 via mod; 360 -> 0
        return f
    if symmetry == "bilateral-c0":
        if stored[0] >= 180.0 - 1e-9:  # 180..360 stored
            return np.where(c < 180.0, 360.0 - c, c)
        return np.where(c > 180.0, 360.0 - c, c)
    if symmetry == "bilateral-c90":
        if stored[0] < 0.0:  # -90..90 stored (C270 -> C0 -> C90)
            f = np.mod(c + 180.0, 360.0) - 180.0
            f = np.where(f > 90.0, 180.0 - f, f)
            return np.where(f < -90.0, -180.0 - f, f)
        inside = (c >= 90.0) & (c <= 270.0)
        return np.where(inside, c, np.mod(180.0 - c, 360.0))
    # none: periodic, from the first stored plane (0 in a regular file; a lenient reading
    # of a set such as 10..280 wraps from 280 to 370 = 10 across the seam)
    return stored[0] + np.mod(c - stored[0], 360.0) if stored[-1] < 360.0 else c


def _c_targets(symmetry: str, stored: np.ndarray) -> np.ndarray:
    if symmetry == "rotational":
        return np.array([0.0, 360.0])
    s = np.mod(stored, 360.0)
    # the stored planes and their mirror images (s is in [0, 360): its mod is itself)
    if symmetry == "none":
        images: tuple[np.ndarray, ...] = (s,)
    elif symmetry == "bilateral-c0":
        images = (s, -s)
    elif symmetry == "bilateral-c90":
        images = (s, 180.0 - s)
    else:
        images = (s, -s, 180.0 - s, 180.0 + s)
    c = np.round(np.concatenate([np.mod(np.concatenate(images), 360.0), [0.0, 360.0]]), 9)
    c.sort()
    return c[np.concatenate([[True], c[1:] != c[:-1]])]  # np.unique, for a few angles


def _interp_rows(x_query: np.ndarray, x: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Linear interpolation of rows (n, m) at x_query (k,) along axis 0."""
    if len(x) == 1:
        return np.repeat(rows[:1], len(x_query), axis=0)
    i, t = cell_search(x, x_query)
    at_knots = (t == 0.0) | (t == 1.0)
    if at_knots.all() and not np.signbit(rows).any():
        # each query is a stored angle (a mirror image, as in every symmetric expansion):
        # the formula below gives that row bit for bit (0 * f is +0 for finite f >= +0)
        return rows[i + (t == 1.0)]
    t = t[:, None]
    return (1.0 - t) * rows[i] + t * rows[i + 1]


def _pad(angles: np.ndarray, values: np.ndarray, lo: float, hi: float, axis: int):
    """Extend a grid axis to [lo, hi] with zeros where the data stop.

    After the data the last angle repeats (a step to zero; the model takes the
    cell to the left of a knot, so the last measured value holds at its angle).
    Before the data the zeros end one floating-point step below the first
    angle, so the first measured value holds at its own angle too (a repeated
    angle there would give the zero); the one-ulp ramp adds nothing measurable
    to any integral.
    """
    a = angles
    v = values
    if a[0] > lo + 1e-9:
        zshape = list(v.shape)
        zshape[axis] = 2
        a = np.concatenate([[lo, np.nextafter(a[0], -np.inf)], a])
        v = np.concatenate([np.zeros(zshape), v], axis=axis)
    if a[-1] < hi - 1e-9:
        zshape = list(v.shape)
        zshape[axis] = 2
        a = np.concatenate([a, [a[-1], hi]])
        v = np.concatenate([v, np.zeros(zshape)], axis=axis)
    return a, v


def expand(photometric_type: str, symmetry: str, h_stored: np.ndarray, v_stored: np.ndarray,
           values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Expand stored values to the whole sphere.

    Returns
    -------
    h_deg : (n_h,) float
        C in [0, 360] (type C) or H in [-180, 180] (types A, B), increasing;
        an angle repeats where the data stop (the value steps to zero there).
    v_deg : (n_v,) float
        gamma in [0, 180] (type C) or V in [-90, 90] (types A, B).
    grid : (n_h, n_v) float
        Stored values (no factors applied) on that grid.

    Examples
    --------
    >>> h, v, g = expand("C", "quadrant", np.array([0.0, 90.0]), np.array([0.0, 90.0]),
    ...                  np.array([[1.0, 2.0], [3.0, 4.0]]))
    >>> h.tolist(), v.tolist()
    ([0.0, 90.0, 180.0, 270.0, 360.0], [0.0, 90.0, 90.0, 180.0])
    >>> g[:, 1].tolist()
    [2.0, 4.0, 2.0, 4.0, 2.0]
    """
    h_stored = np.asarray(h_stored, dtype=float)
    v_stored = np.asarray(v_stored, dtype=float)
    values = np.asarray(values, dtype=float).reshape(len(h_stored), len(v_stored))
    if photometric_type == "C":
        h = _c_targets(symmetry, h_stored)
        folded = _fold_c(h, symmetry, h_stored)
        if symmetry == "none" and h_stored[-1] < 360.0 - 1e-9:
            # periodic closure: the 360 plane is the 0 plane
            hs = np.concatenate([h_stored, [h_stored[0] + 360.0]])
            vals = np.concatenate([values, values[:1]], axis=0)
        elif symmetry == "none" and len(h_stored) > 1 and h_stored[0] <= 1e-9:
            # 0 and 360 are one direction: one value (the mean if the file's differ;
            # the reader warns about that)
            hs, vals = h_stored, values.copy()
            seam = 0.5 * (vals[0] + vals[-1])
            vals[0] = vals[-1] = seam
        else:
            hs, vals = h_stored, values
        grid = _interp_rows(folded, hs, vals)
        v, grid = _pad(v_stored, grid, 0.0, 180.0, axis=1)
        return h, v, grid
    # types A and B
    hs, vals = h_stored, values
    if symmetry == "lateral":
        keep = hs > 1e-9
        hs = np.concatenate([-hs[keep][::-1], hs])
        vals = np.concatenate([vals[keep][::-1], vals], axis=0)
    vs = v_stored
    if vs[0] >= -1e-9 and vs[-1] > 0:
        # V 0..90 only: mirrored (the reader has warned)
        keep = vs > 1e-9
        vs = np.concatenate([-vs[keep][::-1], vs])
        vals = np.concatenate([vals[:, keep][:, ::-1], vals], axis=1)
    h, grid = _pad(hs, vals, -180.0, 180.0, axis=0)
    v, grid = _pad(vs, grid, -90.0, 90.0, axis=1)
    return h, v, grid


def cell_search(grid: np.ndarray, x) -> tuple[np.ndarray, np.ndarray]:
    """Cell index ``i`` and fraction ``t`` of ``x`` in a non-decreasing ``grid``.

    The model between ``grid[i]`` and ``grid[i + 1]`` is ``(1 - t) f[i] + t f[i + 1]``.
    A repeated angle is a step (a zero-width cell gets ``t = 0``); at a knot the
    cell to its left is used, so ``t = 1`` there. A one-angle grid gives ``i = 0,
    t = 0``. Every evaluator of the model (here, photometry, the illuminance
    kernel's tables) uses this search.

    >>> i, t = cell_search(np.array([0.0, 10.0, 30.0]), np.array([5.0, 10.0, 20.0]))
    >>> i.tolist(), t.tolist()
    ([0, 0, 1], [0.5, 1.0, 0.5])
    """
    x = np.asarray(x, dtype=float)
    n = len(grid)
    if n == 1:
        return np.zeros(x.shape, dtype=np.intp), np.zeros(x.shape)
    # np.minimum/np.maximum: np.clip's result, without its call overhead
    i = np.minimum(np.maximum(np.searchsorted(grid, x, side="left") - 1, 0), n - 2)
    lo = grid[i]
    d = grid[i + 1] - lo
    positive = d > 0
    t = np.minimum(np.maximum(np.where(positive, (x - lo) / np.where(positive, d, 1.0), 0.0),
                              0), 1)
    return i, t


def lerp(a, b, t):
    """``(1 - t) a + t b``: the one interpolation step of the model (numpy, broadcast).

    Every evaluator of the bilinear model is built from it, in this order of
    operations, so they agree to the last bit; the compiled twin in
    :mod:`luxkit.illuminance` spells the same expression.

    >>> float(lerp(2.0, 4.0, 0.25))
    2.5
    """
    return (1 - t) * a + t * b


def bilinear(grid: np.ndarray, i, t, i1, j, u) -> np.ndarray:
    """The bilinear model from its cell indices: ``lerp`` in v, then in h (broadcast).

    ``(i, t)`` and ``(j, u)`` come from :func:`cell_search` on the h and v
    grids, ``i1 = min(i + 1, n_h - 1)``.

    >>> g = np.array([[0.0, 10.0], [20.0, 30.0]])
    >>> float(bilinear(g, 0, 0.5, 1, 0, 0.5))
    15.0
    """
    j1 = j + 1
    return lerp(lerp(grid[i, j], grid[i, j1], u), lerp(grid[i1, j], grid[i1, j1], u), t)


def _bilinear(h_grid, v_grid, grid, h, v):
    i, t = cell_search(h_grid, h)
    j, u = cell_search(v_grid, v)
    return bilinear(grid, i, t, np.minimum(i + 1, grid.shape[0] - 1), j, u)


def _angle_vector(x: npt.ArrayLike) -> np.ndarray:
    """``x`` as a contiguous 1-d float array (a no-op for one already)."""
    a = np.asarray(x, dtype=float)
    if a.ndim != 1 or not a.flags.c_contiguous:
        a = np.ascontiguousarray(a.reshape(-1))
    return a


def _wrapped(photometric_type: str, h: np.ndarray) -> np.ndarray:
    """Horizontal angles folded into the model's period, as :meth:`Distribution.intensity_native`."""
    if photometric_type == "C":
        return np.mod(h, 360.0)
    return np.mod(h + 180.0, 360.0) - 180.0


def _product_indices(dist: "Distribution", h: np.ndarray, v: np.ndarray):
    """The searches of :meth:`Distribution.intensity_grid` for h (k,) x v (l,), broadcastable.

    ``rows`` is the grid row per h when every h weight is exactly 0 or 1 and no
    v is at a pole or outside (then ``lerp`` in v of those rows is the model:
    ``(1 - t) A + t B`` is exactly A or B for finite data), else None.
    """
    h_grid, v_grid = dist.h_deg, dist.v_deg
    nh = len(h_grid)
    v_lo, v_hi = (0.0, 180.0) if dist.photometric_type == "C" else (-90.0, 90.0)
    i, t = cell_search(h_grid, _wrapped(dist.photometric_type, h))
    j, u = cell_search(v_grid, v)
    i1 = np.minimum(i + 1, nh - 1)
    shape = (len(h), len(v))
    outside = (v < v_lo) | (v > v_hi)
    at_lo, at_hi = v == v_lo, v == v_hi
    poles = bool(at_lo.any() or at_hi.any())
    rows = None
    if not poles and not outside.any() and np.all((t == 0.0) | (t == 1.0)):
        rows = np.where(t == 1.0, i1, i)
    return (rows, i[:, None], t[:, None], i1[:, None], j, u,
            np.broadcast_to(outside, shape) if outside.any() else None,
            np.broadcast_to(at_lo, shape) if poles else None,
            np.broadcast_to(at_hi, shape) if poles else None)


def _plane_index(dist: "Distribution", c: np.ndarray):
    """``(rows, i, t, i1)`` of :meth:`Distribution.plane_rows` for planes C (k,).

    ``rows``: the count of planes for a one-plane grid, a slice or index array
    when every plane is a grid plane, else None (then ``lerp(cd[i], cd[i1], t)``).
    """
    h_grid = dist.h_deg
    if len(h_grid) < 2:
        return len(c), None, None, None
    i, t = cell_search(h_grid, np.mod(c, 360.0))
    i1 = np.minimum(i + 1, len(h_grid) - 1)
    if np.all((t == 0.0) | (t == 1.0)):
        rows = np.where(t == 1.0, i1, i)
        if len(rows) > 1 and np.all(np.diff(rows) == 1):  # consecutive rows: a view
            return slice(int(rows[0]), int(rows[-1]) + 1), None, None, None
        return rows, None, None, None
    return None, i, t[:, None], i1


# ---------------------------------------------------------------------------
# the model
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Distribution:
    """A luminous intensity distribution, as read from a file or built by hand.

    Parameters
    ----------
    photometric_type : {"C", "B", "A"}
    symmetry : str
        One of ``SYMMETRIES[photometric_type]``.
    h_stored_deg : (n_h,) float
        Horizontal angles as stored: C (type C) or H (types A, B), increasing.
    v_stored_deg : (n_v,) float
        Vertical angles as stored: gamma (type C) or V (types A, B), increasing.
    values_stored : (n_h, n_v) float
        The numbers of the file, one row per horizontal angle.
    candela_factor : float
        Stored value -> candela, always applied (IES candela multiplier;
        EULUMDAT lamp flux / 1000 x conversion factor).
    operating_factor : float
        Ballast factor (x ballast-lamp factor for LM-63-1986/1991), applied by
        default; see :meth:`with_ballast`.
    scale : float
        Further scaling (lumen override, tilt factor).
    meta : Metadata
    warnings : tuple of ParseWarning

    Examples
    --------
    A rotationally symmetric Lambertian source of 100 cd on axis:

    >>> g = np.arange(0.0, 91.0, 5.0)
    >>> d = Distribution.from_arrays([0.0], g, 100 * np.cos(np.radians(g))[None, :])
    >>> round(float(d.intensity(123.0, 60.0)), 6)
    50.0
    """

    photometric_type: str
    symmetry: str
    h_stored_deg: np.ndarray
    v_stored_deg: np.ndarray
    values_stored: np.ndarray
    candela_factor: float = 1.0
    operating_factor: float = 1.0
    scale: float = 1.0
    meta: Metadata = field(default_factory=lambda: Metadata("ies", "LM-63-2002"))
    warnings: tuple[ParseWarning, ...] = ()

    def __post_init__(self):
        if self.photometric_type not in SYMMETRIES:
            raise InputError(f"photometric type must be 'A', 'B' or 'C', found "
                             f"{self.photometric_type!r}")
        if self.symmetry not in SYMMETRIES[self.photometric_type]:
            raise InputError(f"symmetry for type {self.photometric_type} must be one of "
                             f"{', '.join(SYMMETRIES[self.photometric_type])}; found "
                             f"{self.symmetry!r}")
        h = np.asarray(self.h_stored_deg, dtype=float)
        v = np.asarray(self.v_stored_deg, dtype=float)
        vals = np.asarray(self.values_stored, dtype=float)
        if vals.shape != (len(h), len(v)):
            raise InputError(f"values_stored must have shape ({len(h)}, {len(v)}), found "
                             f"{vals.shape}")
        factor = (check_number(self.candela_factor, "candela_factor", low=0.0, low_open=True)
                  * check_number(self.operating_factor, "operating_factor", low=0.0,
                                 low_open=True)
                  * check_number(self.scale, "scale", low=0.0))
        values_problem = _values_problem(vals)
        if values_problem:
            raise InputError(values_problem)
        problem = intensity_problem(vals.max() if vals.size else 0.0, factor)
        if problem:
            raise InputError(problem)
        object.__setattr__(self, "h_stored_deg", h)
        object.__setattr__(self, "v_stored_deg", v)
        object.__setattr__(self, "values_stored", vals)

    # -- construction -----------------------------------------------------
    @classmethod
    def from_arrays(cls, h_deg: npt.ArrayLike, v_deg: npt.ArrayLike, candela: npt.ArrayLike, *,
                    photometric_type: str = "C", symmetry: str | None = None,
                    meta: Metadata | None = None) -> "Distribution":
        """A distribution from angle lists and a candela table (n_h, n_v).

        Checked as the readers check files: each angle list finite, strictly
        increasing and within :data:`ANGLE_RANGES` for the photometric type (a
        type C horizontal list may also be -90..90); ``candela`` finite, >= 0,
        one row per horizontal angle, at most :data:`MAX_INTENSITY_CD`.
        ``symmetry`` defaults to what the horizontal angles imply, as in IES.

        Raises
        ------
        InputError
            Saying what was expected and what was found.

        Examples
        --------
        >>> Distribution.from_arrays([0.0], [90.0, 0.0], [[1.0, 2.0]])
        Traceback (most recent call last):
        ...
        luxkit.errors.InputError: expected increasing vertical angles, found 0 after 90
        """
        if photometric_type not in SYMMETRIES:
            raise InputError(f"photometric type must be 'A', 'B' or 'C', found "
                             f"{photometric_type!r}")
        h = _angle_list(photometric_type, "horizontal", h_deg)
        v = _angle_list(photometric_type, "vertical", v_deg)
        try:
            cd = np.asarray(candela, dtype=float)
        except (TypeError, ValueError):
            raise InputError("expected candela values as an array of numbers (n_h, n_v)") \
                from None
        if cd.shape != (len(h), len(v)):
            raise InputError(f"expected candela values of shape ({len(h)}, {len(v)}) (one row "
                             f"of {len(v)} per horizontal angle), found {cd.shape}")
        problem = _values_problem(cd)
        if problem:
            raise InputError(problem)
        if symmetry is None:
            symmetry = infer_symmetry(photometric_type, h)
        return cls(photometric_type, symmetry, h, v, cd,
                   meta=meta or Metadata("ies", "LM-63-2002"))

    # -- the expanded model -------------------------------------------------
    @cached_property
    def _expanded(self):
        return expand(self.photometric_type, self.symmetry, self.h_stored_deg,
                      self.v_stored_deg, self.values_stored)

    @property
    def h_deg(self) -> np.ndarray:
        """Expanded horizontal angles: C in [0, 360] or H in [-180, 180]."""
        return self._expanded[0]

    @property
    def v_deg(self) -> np.ndarray:
        """Expanded vertical angles: gamma in [0, 180] or V in [-90, 90]."""
        return self._expanded[1]

    @property
    def grid(self) -> np.ndarray:
        """Expanded stored values (no factors), shape (len(h_deg), len(v_deg))."""
        return self._expanded[2]

    @property
    def factor(self) -> float:
        """Stored value -> operating candela: candela, operating and user factors."""
        return self.candela_factor * self.operating_factor * self.scale

    @cached_property
    def intensity_cd(self) -> np.ndarray:
        """Expanded grid in candela, shape (len(h_deg), len(v_deg))."""
        return self.grid * self.factor

    @property
    def stored_cd(self) -> np.ndarray:
        """Stored values in candela (all factors applied), shape (n_h, n_v)."""
        return self.values_stored * self.factor

    @property
    def max_intensity_cd(self) -> float:
        """The largest stored intensity in operating candela (every factor applied); 0 for no data."""
        return float(self.values_stored.max() * self.factor) if self.values_stored.size else 0.0

    def __repr__(self) -> str:
        """One line: type, symmetry, stored planes x angles, peak, lamp flux, source.

        >>> Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]])
        Distribution(type C, rotational, 1 x 2 angles, max 100 cd, absolute, '<string>')
        """
        flux = "absolute" if self.lamp_flux_lm is None else f"lamp flux {self.lamp_flux_lm:g} lm"
        n_h, n_v = self.values_stored.shape
        return (f"Distribution(type {self.photometric_type}, {self.symmetry}, {n_h} x {n_v} "
                f"angles, max {self.max_intensity_cd:.4g} cd, {flux}, {self.meta.source!r})")

    @cached_property
    def _pole_values(self):
        """Span-weighted mean of the pole values over the planes that hold data."""
        h = self.h_deg
        cd = self.intensity_cd
        if len(h) == 1 or h[-1] == h[0]:
            return cd[0, 0], cd[0, -1]
        if self.photometric_type == "C":
            lo, hi = h[0], h[-1]
        else:
            hs = self.h_stored_deg
            lo = -hs[-1] if self.symmetry == "lateral" else hs[0]
            hi = hs[-1]
        inside = (h >= lo - 1e-9) & (h <= hi + 1e-9)
        # the two pole columns only (no copy of the grid)
        if inside.all():
            hh, first, last = h, cd[:, 0], cd[:, -1]
        else:
            hh, first, last = h[inside], cd[inside, 0], cd[inside, -1]
        if len(hh) == 1 or hh[-1] == hh[0]:
            return float(first[0]), float(last[0])
        span = np.zeros(len(hh))
        dh = np.diff(hh)
        span[:-1] += dh / 2
        span[1:] += dh / 2
        w = span / span.sum()
        return float(w @ first), float(w @ last)

    def intensity_native(self, h_deg: npt.ArrayLike, v_deg: npt.ArrayLike) -> np.ndarray:
        """Intensity in cd at angles of the file's own photometric type, broadcast.

        Type C: (C, gamma); types A/B: (H, V). Periodic in the horizontal angle.
        """
        h = np.asarray(h_deg, dtype=float)
        v = np.asarray(v_deg, dtype=float)
        h, v = np.broadcast_arrays(h, v)
        if self.photometric_type == "C":
            hq = np.mod(h, 360.0)
            v_lo, v_hi = 0.0, 180.0
        else:
            hq = np.mod(h + 180.0, 360.0) - 180.0
            v_lo, v_hi = -90.0, 90.0
        out = _bilinear(self.h_deg, self.v_deg, self.intensity_cd, hq, v)
        out = np.where((v < v_lo) | (v > v_hi), np.nan, out)
        lo, hi = self._pole_values
        out = np.where(v == v_lo, lo, np.where(v == v_hi, hi, out))
        return out

    def intensity_at(self, directions: npt.ArrayLike) -> np.ndarray:
        """Intensity in cd towards unit (or any non-zero) vectors (..., 3) of the luminaire frame."""
        h, v = geometry.angles_from_direction(self.photometric_type, directions)
        return self.intensity_native(h, v)

    def intensity(self, c_deg: npt.ArrayLike, gamma_deg: npt.ArrayLike) -> np.ndarray:
        """Intensity in cd in the type C direction (C, gamma), for any photometric type.

        >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[10.0, 10.0]])
        >>> round(float(d.intensity(42.0, 77.0)), 9)
        10.0
        """
        if self.photometric_type == "C":
            return self.intensity_native(c_deg, gamma_deg)
        return self.intensity_at(geometry.direction_from_c_gamma(c_deg, gamma_deg))

    @property
    def pole_values_cd(self) -> tuple[float, float]:
        """The model's single value (cd) at each pole of the vertical angle.

        Type C: at gamma 0 and 180; types A/B: at V -90 and 90. Every plane
        meets there, so the model takes the span-weighted mean of the planes'
        pole values over the planes that hold data (what :meth:`intensity_native`
        returns exactly at a pole).

        >>> d = Distribution.from_arrays([0.0, 90.0], [0.0, 90.0], [[10.0, 5.0], [30.0, 5.0]])
        >>> d.pole_values_cd
        (20.0, 0.0)
        """
        lo, hi = self._pole_values
        return float(lo), float(hi)

    def intensity_grid(self, h_deg: npt.ArrayLike, v_deg: npt.ArrayLike) -> np.ndarray:
        """The model on a product grid of native angles: (k, l) cd for h (k,) x v (l,).

        Equal to the last bit to ``intensity_native(h[:, None], v[None, :])``
        (the same searches and :func:`bilinear`), but the searches are done once
        per pair of angle lists and kept on the instance, so repeated calls only
        gather and interpolate. On the grid's own planes (every h a grid angle)
        only the interpolation in v is done, with the same result.

        >>> d = Distribution.from_arrays([0.0, 90.0], [0.0, 90.0], [[10.0, 0.0], [30.0, 0.0]])
        >>> d.intensity_grid([45.0], [45.0]).tolist()
        [[10.0]]
        """
        h, v = _angle_vector(h_deg), _angle_vector(v_deg)
        idx = self._indices("product", (h, v), _product_indices)
        rows, i, t, i1, j, u, outside, at_lo, at_hi = idx
        cd = self.intensity_cd
        if rows is not None:
            on_planes = cd[rows]
            out = lerp(on_planes[:, j], on_planes[:, j + 1], u)
        else:
            out = bilinear(cd, i, t, i1, j[None, :], u[None, :])
        if outside is not None:
            out = np.where(outside, np.nan, out)
        if at_lo is not None:
            lo, hi = self._pole_values
            out = np.where(at_lo, lo, np.where(at_hi, hi, out))
        return out

    def plane_rows(self, c_deg: npt.ArrayLike) -> np.ndarray:
        """Type C: the model along planes C (k,) at every gamma node: (k, len(v_deg)) cd.

        Each row is the expanded grid interpolated in C (the model exactly, off
        the poles); at gamma 0 and 180 it holds each plane's own limit (the
        model's single pole value is :attr:`pole_values_cd`), and a repeated
        gamma (where the data stop) keeps both of its samples. The C search is
        kept on the instance per set of planes.

        >>> d = Distribution.from_arrays([0.0, 90.0], [0.0, 90.0], [[10.0, 0.0], [30.0, 0.0]])
        >>> d.plane_rows([45.0])[0, :2].tolist()
        [20.0, 0.0]
        """
        if self.photometric_type != "C":
            raise InputError("plane_rows needs a type C distribution, found type "
                             f"{self.photometric_type}")
        index = self._indices("planes", (_angle_vector(c_deg),), _plane_index)
        cd = self.intensity_cd
        rows, i, t, i1 = index
        if rows is not None:
            return cd[rows] if not isinstance(rows, int) else np.repeat(cd[:1], rows, axis=0)
        return lerp(cd[i], cd[i1], t)

    @cached_property
    def _index_cache(self) -> dict:
        """Interpolation indices per set of query angles (they depend only on the grid)."""
        return {}

    def _indices(self, kind: str, angles: tuple[np.ndarray, ...], build):
        """``build(self, *angles)``, kept per angle values. The grid's own ``h_deg``
        and one read-only angle array (the kind callers cache, e.g. a plane set) are
        found again by identity, without hashing their bytes; the entry holds the array,
        so its id is not reused."""
        cache = self._index_cache
        last = angles[-1]  # the read-only one; any before it must be the grid's h_deg
        fixed = not last.flags.writeable and (len(angles) == 1 or angles[0] is self.h_deg)
        if fixed:
            got = cache.get((kind, len(angles), id(last)))
            if got is not None and got[0] is last:
                return got[1]
        key = (kind,) + tuple("h_deg" if a is self.h_deg else a.tobytes() for a in angles)
        index = cache.get(key)
        if index is None:
            index = cache[key] = build(self, *angles)
        if fixed:
            cache[(kind, len(angles), id(last))] = (last, index)
        return index

    # -- scaling --------------------------------------------------------------
    @property
    def is_absolute(self) -> bool:
        """True for absolute photometry (no rated lamp flux)."""
        return self.lamp_flux_lm is None

    @property
    def lamp_flux_lm(self) -> float | None:
        """Rated lamp flux the values are relative to (first lamp set), None if absolute."""
        if not self.meta.lamps:
            return None
        return self.meta.lamps[0].flux_lm

    def with_ballast(self, apply: bool = True) -> "Distribution":
        """The same distribution with the ballast factor(s) applied or not."""
        f = self.meta.ballast_factor * self.meta.ballast_lamp_factor if apply else 1.0
        return self._derived(operating_factor=f)

    def with_scale(self, scale: float) -> "Distribution":
        """The same distribution with every candela multiplied by ``scale`` (replaces any earlier)."""
        return self._derived(scale=check_number(scale, "scale", low=0.0))

    def in_stored_units(self) -> "Distribution":
        """The same model with every factor 1: values in the file's own units.

        IES: candela before the multiplier and ballast factor; EULUMDAT: cd/klm.
        The expansion is shared, not recomputed.

        >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[10.0, 10.0]]).with_scale(3.0)
        >>> float(d.in_stored_units().intensity(0.0, 90.0))
        10.0
        """
        return self._derived(candela_factor=1.0, operating_factor=1.0, scale=1.0)

    def scaled(self, ratio: float, *, with_lamps: bool = True) -> "Distribution":
        """Every candela times ``ratio`` (into ``scale``); for relative photometry the lamps too.

        With ``with_lamps`` (default) and a rated lamp flux, the rated flux of
        lamp set 1 (and the IES lumens per lamp) take the same factor, so LOR
        and cd per 1000 lamp lumens are unchanged: the same optics with
        brighter or dimmer lamps. ``with_lamps=False`` keeps the lamps.

        >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[10.0, 10.0]],
        ...                              meta=Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 500.0)]))
        >>> s = d.scaled(2.0)
        >>> float(s.intensity(0.0, 90.0)), s.lamp_flux_lm
        (20.0, 1000.0)
        """
        ratio = check_number(ratio, "ratio", low=0.0)
        moved = self.with_scale(self.scale * ratio)  # validates the product
        rated = self.lamp_flux_lm
        if not with_lamps or rated is None or not rated > 0 or not ratio > 0:
            return moved
        meta = replace(self.meta)
        lamps = list(meta.lamps)
        lamps[0] = replace(lamps[0], flux_lm=rated * ratio)
        meta.lamps = lamps
        if meta.lumens_per_lamp is not None and meta.lumens_per_lamp > 0:
            meta.lumens_per_lamp = meta.lumens_per_lamp * ratio
        return self._derived(scale=self.scale * ratio, meta=meta)

    def tilted(self, tilt_deg: float) -> "Distribution":
        """The distribution with the LM-63 TILT factor at an installed tilt applied.

        The factor (``meta.tilt.factor(tilt_deg)``, linear in the tilt table)
        goes into ``scale`` through :meth:`scaled`: it is the lamps' output at
        that burning position, so for relative photometry the rated lamp flux
        takes it too and LOR is unchanged. Without tilt data the distribution
        itself is returned. Apply it once: the angle is the installed tilt as
        LM-63's lamp-to-luminaire geometry (``meta.tilt.geometry``) defines it
        (IES LM-63-2002); luxkit does not derive it from an aim.

        >>> meta = Metadata("ies", "LM-63-2002", tilt=Tilt(1, np.array([0.0, 90.0]),
        ...                                                np.array([1.0, 0.8])))
        >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[100.0, 100.0]], meta=meta)
        >>> round(float(d.tilted(45.0).intensity(0.0, 30.0)), 9)
        90.0
        """
        t = check_number(tilt_deg, "tilt_deg")
        if self.meta.tilt is None:
            return self
        return self.scaled(float(self.meta.tilt.factor(t)))

    def _derived(self, **changes) -> "Distribution":
        new = replace(self, **changes)
        # the expansion and the interpolation indices do not depend on the factors: share
        for name in ("_expanded", "_index_cache"):
            if name in self.__dict__:
                new.__dict__[name] = self.__dict__[name]
        return new


def _angle_list(photometric_type: str, name: str, angles) -> np.ndarray:
    """A stored angle list checked like a file's: finite, increasing, in range."""
    try:
        a = np.atleast_1d(np.asarray(angles, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"expected {name} angles as numbers, found {angles!r}") from None
    if a.ndim != 1 or a.size == 0:
        raise InputError(f"expected {name} angles as a non-empty list, found shape {a.shape}")
    if not np.isfinite(a).all():
        bad = a[~np.isfinite(a)][0]
        raise InputError(f"expected finite {name} angles, found {bad:g}")
    problem = increasing_problem(name, a)
    if problem is None:
        lo = -90.0 if (photometric_type, name) == ("C", "horizontal") and a[0] < 0 else None
        hi = 90.0 if lo is not None else None
        problem = angle_range_problem(photometric_type, name, a, lo, hi)
    if problem:
        raise InputError(problem)
    return a


def _values_problem(values: np.ndarray) -> str | None:
    """'expected candela values ...' when a value is not finite or is negative, else None."""
    if not values.size:
        return None
    finite = np.isfinite(values)
    if not finite.all():
        return f"expected finite candela values, found {values[~finite][0]:g}"
    low = float(values.min())
    if low < 0:
        return f"expected candela values >= 0, found {low:g}"
    return None


def infer_symmetry(photometric_type: str, h_deg: np.ndarray) -> str:
    """The symmetry implied by a stored horizontal angle set (IES rules).

    >>> infer_symmetry("C", np.array([0.0, 45.0, 90.0]))
    'quadrant'
    >>> infer_symmetry("C", np.array([90.0, 180.0, 270.0]))
    'bilateral-c90'
    """
    h = np.asarray(h_deg, dtype=float)
    first, last = float(h[0]), float(h[-1])
    if photometric_type == "C":
        if len(h) == 1:
            return "rotational"
        if abs(first) < 1e-6 and abs(last - 90.0) < 1e-6:
            return "quadrant"
        if abs(first) < 1e-6 and abs(last - 180.0) < 1e-6:
            return "bilateral-c0"
        if abs(first - 180.0) < 1e-6 and abs(last - 360.0) < 1e-6:
            return "bilateral-c0"
        if abs(first - 90.0) < 1e-6 and abs(last - 270.0) < 1e-6:
            return "bilateral-c90"
        if abs(first + 90.0) < 1e-6 and abs(last - 90.0) < 1e-6:
            return "bilateral-c90"
        return "none"
    if abs(first) < 1e-6 and last > 0:
        return "lateral"
    return "none"


def require_distribution(dist: object, what: str = "dist") -> Distribution:
    """``dist`` if it is a :class:`Distribution`, else an InputError naming ``what``.

    >>> require_distribution("downlight.ies")
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: dist must be a luxkit Distribution, found str
    """
    if not isinstance(dist, Distribution):
        raise InputError(f"{what} must be a luxkit Distribution, found {type(dist).__name__}")
    return dist
