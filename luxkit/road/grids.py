"""Calculation points and observer positions: EN 13201-3:2015 and ANSI/IES RP-8.

EN 13201-3:2015
---------------
*Field* (clause 7.1.3): along the road, between two consecutive luminaires of one
row (x from the first luminaire to one spacing S beyond it); across, the
carriageway (luminance) or the area of a class (illuminance).

*Points along the road* (clauses 7.1.4 and 7.2.8): spacing ``D = S / N`` with
``N = 10`` for S <= 30 m, else the smallest integer with D <= 3 m; the first
transverse row lies D/2 beyond the start of the field, the last D/2 before its end.

*Points across*: luminance, three per lane (clause 7.1.4), spacing ``d = W_L / 3``
with the outer ones d/2 from the lane edges (at 1/6, 1/2 and 5/6 of the lane);
illuminance (clause 7.2.8), ``n`` per area with ``d = W / n <= 1.5 m`` and n >= 3,
the outer ones d/2 from the edges.

*Observer* (clause 7.1.4): eye 1.5 m above the road, 60 m before the start of
the field, in the centre of each lane in turn, looking along the road. luxkit's
observers all look along +x, the direction of travel of the cross-section; for
the other direction of a two-way road, compute the road with its cross-section
reversed (and the rows' sides swapped).

*TI observer* (clause 8, threshold increment): in the centre of each lane, eye
1.5 m, starting ``2.75 (H - 1.5)`` m before the field (where a luminaire at the
field's start is just screened at 20 deg: 1 / tan 20 deg = 2.75) and moved in
steps of D over one spacing (N positions); the largest TI counts.

ANSI/IES RP-8-18
----------------
Points at the quarter lines of each lane (1/4 and 3/4 of its width); along the road
``N`` points with ``D = S / N <= 1.5 m`` and N >= 10, from D/2 as above. The
observer of each point is 83.07 m before it on the point's own line, eye 1.45 m
(a line of sight 1 deg down onto the point).

[The clause texts of EN 13201-3:2015 were not available to this implementation;
the rules above are those of CIE 140:2019, on which clause 7 is based, and the
clause numbers those of the standard's table of contents.]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["FieldGrid", "longitudinal_count", "longitudinal_positions_m", "lane_positions_m",
           "illuminance_count", "area_positions_m", "field_grid", "EYE_HEIGHT_M",
           "OBSERVER_DISTANCE_M", "MAX_POINT_SPACING_M", "N_SHORT_FIELD",
           "SHORT_FIELD_M", "MAX_ILLUMINANCE_SPACING_M", "RP8_EYE_HEIGHT_M",
           "RP8_OBSERVER_DISTANCE_M", "RP8_MAX_SPACING_M", "rp8_longitudinal_count",
           "rp8_lane_positions_m", "ti_observer_start_m", "TI_SCREEN_FACTOR"]

#: EN 13201-3 observer eye height above the road (m).
EYE_HEIGHT_M = 1.5
#: EN 13201-3 observer distance before the start of the field (m).
OBSERVER_DISTANCE_M = 60.0
#: Fields up to this length (m) get :data:`N_SHORT_FIELD` points along the road.
SHORT_FIELD_M = 30.0
N_SHORT_FIELD = 10
#: Longer fields: the largest point spacing along the road (m).
MAX_POINT_SPACING_M = 3.0
#: Largest point spacing across an illuminance area (m), at least 3 points.
MAX_ILLUMINANCE_SPACING_M = 1.5
#: 1 / tan(20 deg) rounded as EN 13201-3 writes it: the TI observer starts
#: TI_SCREEN_FACTOR x (H - 1.5) m before the field.
TI_SCREEN_FACTOR = 2.75
#: RP-8 eye height (m) and observer distance before each point (m): 1.45 / tan 1 deg.
RP8_EYE_HEIGHT_M = 1.45
RP8_OBSERVER_DISTANCE_M = 83.07
#: RP-8 largest point spacing along the road (m).
RP8_MAX_SPACING_M = 1.5

_EPS = 1e-9


def longitudinal_count(spacing_m: float) -> int:
    """N, the number of points along the field (EN 13201-3:2015 clause 7.1.4).

    >>> [longitudinal_count(s) for s in (25.0, 30.0, 36.0, 50.0)]
    [10, 10, 12, 17]
    """
    if spacing_m <= SHORT_FIELD_M + _EPS:
        return N_SHORT_FIELD
    return math.ceil(spacing_m / MAX_POINT_SPACING_M - _EPS)


def longitudinal_positions_m(spacing_m: float, start_m: float = 0.0, count: int | None = None
                             ) -> np.ndarray:
    """(N,) x of the transverse rows of points: ``start + D/2 + j D`` with ``D = S / N``."""
    n = longitudinal_count(spacing_m) if count is None else count
    d = spacing_m / n
    return start_m + d * (np.arange(n) + 0.5)


def lane_positions_m(y0_m: float, width_m: float, count: int = 3) -> np.ndarray:
    """(count,) y of the points across a lane: d = W / count, the outer ones d/2 inside."""
    d = width_m / count
    return y0_m + d * (np.arange(count) + 0.5)


def illuminance_count(width_m: float) -> int:
    """Points across an illuminance area: the smallest n >= 3 with W / n <= 1.5 m.

    >>> [illuminance_count(w) for w in (2.0, 3.5, 4.5, 4.6, 7.0)]
    [3, 3, 3, 4, 5]
    """
    return max(3, math.ceil(width_m / MAX_ILLUMINANCE_SPACING_M - _EPS))


def area_positions_m(y0_m: float, width_m: float) -> np.ndarray:
    """(n,) y of the points across an illuminance area (EN 13201-3:2015 clause 7.2.8)."""
    return lane_positions_m(y0_m, width_m, illuminance_count(width_m))


def rp8_longitudinal_count(spacing_m: float) -> int:
    """RP-8: N >= 10 points along the field with D <= 1.5 m.

    >>> [rp8_longitudinal_count(s) for s in (12.0, 30.0, 31.0)]
    [10, 20, 21]
    """
    return max(10, math.ceil(spacing_m / RP8_MAX_SPACING_M - _EPS))


def rp8_lane_positions_m(y0_m: float, width_m: float) -> np.ndarray:
    """RP-8: the quarter lines of a lane (1/4 and 3/4 of its width)."""
    return y0_m + width_m * np.array([0.25, 0.75])


def ti_observer_start_m(field_start_m: float, height_m: float) -> float:
    """x of the first TI observer position: ``2.75 (H - 1.5)`` m before the field."""
    return field_start_m - TI_SCREEN_FACTOR * max(height_m - EYE_HEIGHT_M, 0.0)


@dataclass(frozen=True)
class FieldGrid:
    """Points of one field: ``x_m`` (N,) along, ``y_m`` (M,) across, ``strip`` (M,) the
    strip index of each transverse position, ``z_m`` the height of the points.

    ``points`` (M * N, 3) are ordered across-major: point ``i * N + j`` is at
    ``(x_m[j], y_m[i])``; values reshape to (M, N).
    """

    x_m: np.ndarray
    y_m: np.ndarray
    strip: np.ndarray
    z_m: float = 0.0

    @property
    def points(self) -> np.ndarray:
        """The grid's points (n, 3) in m, x fastest."""
        xx, yy = np.meshgrid(self.x_m, self.y_m)
        return np.column_stack([xx.ravel(), yy.ravel(), np.full(xx.size, self.z_m)])

    @property
    def shape(self) -> tuple[int, int]:
        """(points across, points along) the road."""
        return len(self.y_m), len(self.x_m)


def field_grid(x_m: np.ndarray, spans, *, per_strip=None, z_m: float = 0.0) -> FieldGrid:
    """A :class:`FieldGrid` over strips ``spans`` = [(index, y0, width), ...].

    ``per_strip(y0, width)`` gives the y of each strip's points (default
    :func:`area_positions_m`).
    """
    place = area_positions_m if per_strip is None else per_strip
    ys, owner = [], []
    for k, y0, w in spans:
        y = place(y0, w)
        ys.append(y)
        owner.append(np.full(len(y), k))
    return FieldGrid(np.asarray(x_m, dtype=float), np.concatenate(ys), np.concatenate(owner),
                     z_m)
