"""Outdoor area classification: IES lateral type (I-IV, I/II four-way, V, VS) and throw.

ANSI/IES RP-8 (and the IES Handbook / TM-15 wording): the luminaire at mounting
height MH above the ground, the road along the C90-C270 plane and the street
side centred on ``forward_c_deg`` (IES orientation, as :func:`~luxkit.photometry.bug_rating`:
forward = C 270 -> 0 -> 90; CIE road data use ``forward_c_deg=90``). Distances
on the ground are in multiples of MH: ``x`` across the road (street side > 0),
``y`` along it.

*Longitudinal throw* (transverse roadway lines, TRL): where the maximum
candela points, ``|y|`` of its ground point: **very short** below 1.0 MH,
**short** 1.0-2.25, **medium** 2.25-3.75, **long** from 3.75 (RP-8 tabulates
long up to 6.0 MH; a maximum beyond that is still called long). Each boundary
belongs to the class above it ("very short: below 1.0"). When several
directions share the maximum (a rotational file), the one farthest along the
road counts.

*Lateral type* (longitudinal roadway lines, LRL): the **half-maximum
isocandela trace** on the ground, the outermost point along each C plane (every
1 deg) where the intensity is still half the maximum, is judged within the
throw's longitudinal range (very short: 0-1.0 MH; otherwise the range above):
its farthest reach across the road ``x`` on the street side gives **I** up to
1.0 MH, **II** up to 1.75, **III** up to 2.75 and **IV** beyond. A boundary
belongs to the class below it ("Type II: beyond 1 MH, not beyond 1.75"). Types
II-IV are defined by the street side alone, so a trace within 1.0 MH on the
street side is Type I whatever its house side (RP-8's Type I also reads "within
1 MH on the house side": a trace beyond it there meets no definition as it
stands and is reported as Type I, with its house-side reach in
``house_reach_mh``; manufacturers' software types such files I as well). When
no trace point falls inside the range, the whole street (house) side is used.

*Type V, VS and the four-way types*: the quadrilateral (four-fold) types, whose
light "is essentially the same at all lateral angles". The trace is
**four-fold** when its farthest reaches in the four directions of the road grid
(street and house side along LRL, both ways along the road along TRL) agree
within a factor of :data:`FOUR_FOLD_EXTENT_RATIO` (2:1, the half-maximum
convention the trace itself is drawn with); measured reflectors are never
four-fold within a few percent, so the reaches are compared, not the candela
values plane by plane. A four-fold trace that **surrounds the luminaire**
(every C plane reaches half the maximum: no lateral angle is left dark) and
is **symmetric** (each plane's reach within the same 2:1 of the opposite
plane's, C+180: the house side mirrors the street side, as a quarter-turn
symmetry implies) is **V** if circular (``max reach <= 1.1 x min reach``), else
**VS** (square; informal in RP-8). RP-8's "essentially the same" gives no number
for how much farther such a trace may reach on one side than on the other, and
luxkit sets none: a 1.2:1 street/house tolerance chosen on Lithonia's
declarations failed on files held out from that choice (docs/classification.md). The symmetry condition matters for
semicutoff forward-throw optics whose trace encloses the pole with its lobes
near the diagonals: their four reaches look four-fold, but the street side
reaches more than twice as far as the house side behind it (Lithonia's KVE
"ASY" optics, Type IV). A four-fold trace of four separate lobes (some planes
between them below half the maximum) is a **four-way** type when the lobes lie
along the road and the cross road: the maximum candela points off nadir (on any
of the four lobes) and the trace reaches farther along the road axis than along
the diagonal (``reach(C_road) > reach(C_road - 45)``, a cross).
Its lobe along the road, the trace points nearer the road axis than the cross
road (``|x| <= y``) within the throw's range, is then judged as a two-way
luminaire's trace on both sides: **I-4W** up to 1.0 MH (Type I four-way),
**II-4W** up to 1.75 MH (Type II four-way), boundaries belonging to the class
below (RP-8 defines no wider four-way type). Any other four-fold trace (a wider
cross; a square reflector with one plane below half the maximum) is typed as a
two-way luminaire by its street side, and so is a surrounding trace that is
not symmetric. The values ``"I-4W"`` and ``"II-4W"`` are luxkit's spelling of
RP-8's "Type I four-way" and "Type II four-way". :data:`QUADRILATERAL_TYPES` are the types TM-15's BUG
rating treats as quadrilateral symmetric.

*Which files are classified*: an outdoor area luminaire cannot be told from
an indoor one by its data, so the rule is physical. Type C photometry whose
maximum intensity lies below the horizontal (gamma < 90 deg, so that it points
at the ground) gets a classification (an indoor downlight is then usually Type
V, as any RP-8 tool would call it); types A/B (floodlights, whose axis is not
the nadir), files with no light below the horizontal and files whose maximum
lies at or above it (up- and indirect lights, horizontal beams) get None. The
trace is followed out to 20 MH (gamma 87.1 deg; every 0.01 MH to 8 MH, then
every 0.05 MH); a trace still at half maximum there is taken as 20 MH.
Distances are compared after rounding to 1e-6 MH.

References
----------
ANSI/IES RP-8-18 *Recommended Practice for Design and Maintenance of Roadway and
Parking Facility Lighting*; IES Lighting Handbook, 10th ed., roadway luminaire
classification; IES TM-15-11.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import check_angles
from ..distribution import Distribution, require_distribution

__all__ = [
    "LATERAL_LIMITS_MH",
    "FOUR_WAY_LIMITS_MH",
    "FOUR_FOLD_EXTENT_RATIO",
    "QUADRILATERAL_TYPES",
    "THROW_LIMITS_MH",
    "TRACE_REACH_MH",
    "HalfMaxTrace",
    "half_maximum_trace",
    "IESClassification",
    "ies_classification",
]

#: Upper limits (inclusive) of the street-side half-maximum reach per lateral type, MH.
LATERAL_LIMITS_MH = (("I", 1.0), ("II", 1.75), ("III", 2.75))  # beyond: "IV"
#: Upper limits (inclusive) of the lobe's half-maximum reach across its road, four-way types.
FOUR_WAY_LIMITS_MH = (("I-4W", 1.0), ("II-4W", 1.75))  # beyond: a two-way type
#: Smallest ratio of the trace's shortest to its farthest reach in the four directions of the
#: road grid (street, house, both ways along the road) for a four-fold (quadrilateral) trace,
#: and of each plane's reach to the opposite plane's (or back) for a symmetric V / VS trace.
FOUR_FOLD_EXTENT_RATIO = 0.5
#: The lateral types TM-15-11 calls "quadrilateral symmetrical" (Type V, Type V square): its BUG
#: rating gives their BH zone the FH glare limits. The four-way types are two-way types there.
QUADRILATERAL_TYPES = ("V", "VS")
#: Upper limits (exclusive) of the along-road distance of the maximum per throw, MH.
THROW_LIMITS_MH = (("very short", 1.0), ("short", 2.25), ("medium", 3.75))  # beyond: "long"
#: How far out on the ground the half-maximum trace is followed, MH.
TRACE_REACH_MH = 20.0

_TRACE_C_DEG = np.arange(0.0, 360.0, 1.0)
_TRACE_C_DEG.setflags(write=False)  # read-only: plane_rows finds its search by identity
#: The trace ends where the ground is TRACE_REACH_MH out (gamma = atan(20) = 87.1 deg).
_TRACE_END_GAMMA_DEG = math.degrees(math.atan(TRACE_REACH_MH))
_ROUND_MH = 6
_CIRCULAR_RATIO = 1.1


@dataclass(frozen=True)
class HalfMaxTrace:
    """The half-maximum isocandela trace on the ground.

    Attributes
    ----------
    c_deg : (n,) float
        Luminaire C angles, every 1 deg.
    reach_mh : (n,) float
        Outermost ground distance (MH) along each C plane at which the
        intensity is still half the maximum; 0 where it never is.
    max_intensity_cd : float
        The maximum below the horizontal (gamma < 90 deg).
    """

    c_deg: np.ndarray
    reach_mh: np.ndarray
    max_intensity_cd: float


def _max_below_horizontal(dist: Distribution) -> tuple[float, np.ndarray, np.ndarray]:
    """The model's maximum at gamma < 90 (a grid node) and the nodes that reach it."""
    below = dist.v_deg < 90.0
    cd = dist.intensity_cd[:, below]
    peak = float(cd.max()) if cd.size else 0.0
    i, j = np.nonzero(cd >= peak * (1.0 - 1e-9)) if peak > 0 else (np.array([], int),) * 2
    return peak, dist.h_deg[i], dist.v_deg[below][j]


def half_maximum_trace(dist: Distribution) -> HalfMaxTrace:
    """The half-maximum isocandela trace on the ground, per C plane (type C only).

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> g = np.degrees(np.arctan([0.0, 1.5, 3.0]))
    >>> t = half_maximum_trace(Distribution.from_arrays([0.0], np.append(g, 180), [[2, 1, 0, 0]]))
    >>> float(t.reach_mh.min()), float(t.reach_mh.max()), t.max_intensity_cd
    (1.5, 1.5, 2.0)
    """
    require_distribution(dist)
    return _trace(dist, _max_below_horizontal(dist)[0])


def _trace(dist: Distribution, peak: float) -> HalfMaxTrace:
    rows = dist.plane_rows(_TRACE_C_DEG)
    return HalfMaxTrace(_TRACE_C_DEG, _outermost(rows, dist.v_deg, 0.5 * peak), peak)


def _outermost(rows: np.ndarray, gamma_deg: np.ndarray, half: float) -> np.ndarray:
    """Per plane, the ground distance (MH) of the outermost gamma with cd >= half.

    Along one C plane the model is linear in gamma between the nodes, so the
    outermost crossing lies after the last node at or above ``half``: it is
    found exactly by linear interpolation between that node and the next, and
    its ground distance is tan(gamma). Beyond :data:`TRACE_REACH_MH` (or at and
    above the horizontal) the trace is cut at TRACE_REACH_MH.
    """
    n = rows.shape[0]
    if not half > 0:
        return np.zeros(n)
    inside = int(np.searchsorted(gamma_deg, _TRACE_END_GAMMA_DEG, side="right"))
    above = rows[:, :inside] >= half * (1.0 - 1e-12)
    any_above = above.any(axis=1)
    last = inside - 1 - np.argmax(above[:, ::-1], axis=1)
    reach = np.full(n, TRACE_REACH_MH)  # lit to the end of the trace
    nxt = np.minimum(last + 1, len(gamma_deg) - 1)
    falls = (last + 1 < len(gamma_deg)) & ~(rows[np.arange(n), nxt] >= half * (1.0 - 1e-12))
    k = np.nonzero(any_above & falls)[0]  # else lit beyond the end of the trace
    j = last[k]
    c0, c1 = rows[k, j], rows[k, j + 1]
    frac = np.clip(np.where(c0 > c1, (c0 - half) / np.where(c0 > c1, c0 - c1, 1.0), 0.0), 0, 1)
    gamma_cross = gamma_deg[j] + frac * (gamma_deg[j + 1] - gamma_deg[j])
    reach[k] = np.tan(np.radians(np.minimum(gamma_cross, _TRACE_END_GAMMA_DEG)))
    reach[~any_above] = 0.0
    return reach


@dataclass(frozen=True)
class IESClassification:
    """IES roadway / area classification (see the module docstring).

    Attributes
    ----------
    ies_type : str
        ``"I"``, ``"II"``, ``"III"``, ``"IV"``, ``"V"``, ``"VS"``, or the four-way
        types ``"I-4W"`` and ``"II-4W"``.
    throw : str
        ``"very short"``, ``"short"``, ``"medium"`` or ``"long"``.
    max_distance_mh : float
        Along-road distance of the maximum candela's ground point (TRL), MH.
    lateral_reach_mh : float
        Street-side reach of the half-maximum trace within the throw's range, MH.
    house_reach_mh : float
        The same on the house side, MH.
    """

    ies_type: str
    throw: str
    max_distance_mh: float
    lateral_reach_mh: float
    house_reach_mh: float

    def __str__(self) -> str:
        return f"Type {self.ies_type}, {self.throw}"


def _throw(distance_mh: float) -> tuple[str, float, float]:
    """The throw class and its longitudinal range (lo, hi) in MH."""
    lo = 0.0
    for name, hi in THROW_LIMITS_MH:
        if distance_mh < hi:
            return name, lo, hi
        lo = hi
    return "long", lo, math.inf


def _lateral(street_mh: float) -> str:
    """The two-way type from the street-side reach (RP-8 defines II-IV by it alone)."""
    for name, hi in LATERAL_LIMITS_MH:
        if street_mh <= hi:
            return name
    return "IV"


def _side_reach(across: np.ndarray, y: np.ndarray, lo: float, hi: float) -> float:
    """Farthest ``across`` (> 0) of the trace within the range y in [lo, hi] (else anywhere)."""
    side = across > 0
    inside = side & (y >= lo) & (y <= hi)
    pick = inside if inside.any() else side
    return float(across[pick].max()) if pick.any() else 0.0


def _four_fold(x: np.ndarray, y_signed: np.ndarray) -> bool:
    """Whether the trace reaches alike far in the four directions of the road grid.

    ``x`` across the road (street side > 0), ``y_signed`` along it (MH): the
    farthest LRL on the street and the house side and the farthest TRL both
    ways along the road agree within :data:`FOUR_FOLD_EXTENT_RATIO`.
    """
    extents = np.array([x.max(), -x.min(), y_signed.max(), -y_signed.min()])
    top = float(extents.max())
    return bool(top > 0 and extents.min() >= FOUR_FOLD_EXTENT_RATIO * top)


def ies_classification(dist: Distribution, *, forward_c_deg: float = 0.0
                       ) -> IESClassification | None:
    """IES lateral type and longitudinal throw of an outdoor area luminaire.

    Parameters
    ----------
    dist : Distribution
    forward_c_deg : float
        C angle of the middle of the street side (IES orientation: 0).

    Returns
    -------
    IESClassification or None
        None for types A/B, no light below the horizontal, or a maximum at or
        above it (see the module docstring).

    Examples
    --------
    A forward-throw file: half maximum 2.0 MH out on the street side, 0.5 MH
    on the house side, the maximum at nadir:

    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> g = np.degrees(np.arctan([0.0, 0.5, 1.0, 2.0, 4.0]))
    >>> half = lambda r: np.interp(np.tan(np.radians(g)), [0, r, 2 * r], [1, 0.5, 0])
    >>> d = Distribution.from_arrays([0.0, 90.0, 180.0], np.append(g, 180.0),
    ...     [np.append(half(r), 0.0) for r in (2.0, 1.0, 0.5)])
    >>> str(ies_classification(d))
    'Type III, very short'
    """
    require_distribution(dist)
    f = float(check_angles(forward_c_deg, "forward_c_deg")[0]) % 360.0
    if dist.photometric_type != "C":
        return None
    peak, c_max, g_max = _max_below_horizontal(dist)
    if not peak > 0 or float(dist.intensity_cd.max()) > peak * (1.0 + 1e-9):
        return None
    along = np.round(np.tan(np.radians(g_max)) * np.abs(np.sin(np.radians(c_max - f))),
                     _ROUND_MH)
    distance = float(along.max())
    throw, lo, hi = _throw(distance)
    trace = _trace(dist, peak)
    rel = np.radians(trace.c_deg - f)
    x = np.round(trace.reach_mh * np.cos(rel), _ROUND_MH)
    y_signed = np.round(trace.reach_mh * np.sin(rel), _ROUND_MH)
    y = np.abs(y_signed)
    street, house = _side_reach(x, y, lo, hi), _side_reach(-x, y, lo, hi)
    kind = None
    if _four_fold(x, y_signed):
        off_nadir = bool(np.max(g_max) > 0)
        kind = _quarter_turn_type(trace, x, y, lo, hi, off_nadir, f)
    if kind is None:
        kind = _lateral(street)
    return IESClassification(kind, throw, distance, street, house)


def _quarter_turn_type(trace: HalfMaxTrace, x: np.ndarray, y: np.ndarray, lo: float,
                       hi: float, off_nadir: bool, forward_c_deg: float) -> str | None:
    """V or VS for a four-fold trace that surrounds the luminaire symmetrically, a four-way
    type for four separate lobes in a cross; None for neither (typed as a two-way luminaire)."""
    reach = trace.reach_mh
    if reach.min() > 0:
        opposite = np.interp((trace.c_deg + 180.0) % 360.0, trace.c_deg, reach, period=360.0)
        if np.any(np.minimum(reach, opposite) < FOUR_FOLD_EXTENT_RATIO * np.maximum(reach, opposite)):
            return None  # encloses the pole, but throws forward: a two-way type
        return "V" if reach.max() <= _CIRCULAR_RATIO * reach.min() else "VS"
    road, diagonal = np.interp(np.array([forward_c_deg + 90.0, forward_c_deg + 45.0]) % 360.0,
                               trace.c_deg, reach, period=360.0)
    if not (off_nadir and road > diagonal):
        return None
    lobe = (reach > 0) & (np.abs(x) <= y) & (y >= lo) & (y <= hi)
    width = float(np.abs(x[lobe]).max()) if lobe.any() else math.inf
    for name, limit in FOUR_WAY_LIMITS_MH:
        if width <= limit:
            return name
    return None
