"""Where emergency lighting is measured: escape routes, open areas, high-risk task areas and
safety points, and their calculation points.

An :class:`EscapeRoute` is its centre line on the floor (a polyline in plan, at floor
level ``z_m``) and its width W. Points at a signed distance ``o`` from the centre line
(left of the direction of travel positive) lie on the route's **offset line**: each
segment moved sideways by ``o``; at a bend the offset line on the inner side runs to the
mitre point (where the two moved segments meet) and on the outer side round an arc about
the bend's vertex, so every point of it is exactly ``|o|`` from the centre line, and a
route is sampled along its centre line through every bend (:meth:`EscapeRoute.line`).
The central band of EN 1838:2013 4.2.1 (half the width, W/4 either side) and the central
zone of the 2024 edition (the width less min(W/4, 0.5 m) a side) are sampled as offset
lines no farther apart than the route's step (:meth:`EscapeRoute.band`).

:class:`OpenArea` and :class:`HighRiskArea` are polygons in plan; their points form a
grid over the core (the polygon less a border band, 0.5 m for open areas, EN 1838:2013
4.3.1), grid lines on the core's bounding box so a rectangular core's edges and corners
are points. :class:`SafetyPoint` is one point on the face of a piece of equipment, lit
on its vertical face (EN 1838:2013 4.1.2 h, i).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

__all__ = ["EscapeRoute", "OpenArea", "HighRiskArea", "SafetyPoint", "ROUTE_STEP_M",
           "AREA_STEP_M", "OPEN_AREA_BORDER_M", "MAX_TURN_DEG", "zone_border_m",
           "polygon_contains", "polygon_area_m2", "distance_to_polyline_m"]

#: Default spacing of the points along a route and across its band (m).
ROUTE_STEP_M = 0.1
#: Default grid spacing of the open and high-risk areas (m).
AREA_STEP_M = 0.25
#: EN 1838:2013 4.3.1: the border band of an open area left out (m).
OPEN_AREA_BORDER_M = 0.5
#: A route may turn by at most this much at a vertex (a sharper turn: two routes).
MAX_TURN_DEG = 150.0


def zone_border_m(width_m: float) -> float:
    """EN 1838:2024: the edge strip left out of a route, W/4 up to 2 m wide, 0.5 m above.

    >>> zone_border_m(1.2), zone_border_m(2.0), zone_border_m(4.0)
    (0.3, 0.5, 0.5)
    """
    return min(width_m / 4.0, 0.5)


def _plan_points(value, what: str, minimum: int) -> np.ndarray:
    pts = np.asarray(value, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < minimum:
        raise InputError(f"{what}: expected at least {minimum} points [x, y], found shape "
                         f"{pts.shape}")
    if not np.isfinite(pts).all():
        raise InputError(f"{what}: the points must be finite numbers")
    return pts


def _sample_segment(a: np.ndarray, b: np.ndarray, step: float) -> np.ndarray:
    """Points from a to b (both included), no farther apart than ``step``."""
    n = max(1, int(math.ceil(np.linalg.norm(b - a) / step - 1e-9)))
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return a + t * (b - a)


def _sample_arc(centre: np.ndarray, radius: float, a0: float, sweep: float,
                step: float) -> np.ndarray:
    n = max(1, int(math.ceil(abs(sweep) * radius / step - 1e-9)))
    ang = a0 + np.linspace(0.0, sweep, n + 1)
    return centre + radius * np.column_stack([np.cos(ang), np.sin(ang)])


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The z of the cross product of plan vectors (..., 2)."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _weights(pts: np.ndarray) -> np.ndarray:
    """Length (m) each point of a sampled line stands for (trapezoid rule)."""
    if len(pts) < 2:
        return np.ones(len(pts))
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    w = np.zeros(len(pts))
    w[:-1] += seg / 2
    w[1:] += seg / 2
    return w


@dataclass(frozen=True, eq=False)
class EscapeRoute:
    """An escape route: ``points_m`` (n, 2) its centre line in plan (m), ``width_m`` W,
    ``z_m`` the floor level, ``level`` False for stairs and ramps (glare then limited at
    all angles, EN 1838:2013 4.2.3), ``step_m`` the spacing of its points."""

    name: str
    points_m: np.ndarray
    width_m: float
    z_m: float = 0.0
    level: bool = True
    step_m: float = ROUTE_STEP_M
    _tangents: np.ndarray = field(init=False, repr=False)
    _lengths: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        what = f"escape route {self.name!r}"
        pts = _plan_points(self.points_m, what, 2)
        d = np.diff(pts, axis=0)
        lengths = np.linalg.norm(d, axis=1)
        if np.any(lengths < 1e-6):
            k = int(np.flatnonzero(lengths < 1e-6)[0])
            raise InputError(f"{what}: points {k + 1} and {k + 2} are the same point")
        if not (self.width_m > 0 and math.isfinite(self.width_m)):
            raise InputError(f"{what}: expected a width > 0 m, found {self.width_m!r}")
        if not (self.step_m > 0 and math.isfinite(self.step_m)):
            raise InputError(f"{what}: expected a step > 0 m, found {self.step_m!r}")
        t = d / lengths[:, None]
        turns = np.degrees(np.abs(np.arctan2(_cross(t[:-1], t[1:]),
                                             np.sum(t[:-1] * t[1:], axis=1))))
        if np.any(turns > MAX_TURN_DEG):
            k = int(np.flatnonzero(turns > MAX_TURN_DEG)[0])
            raise InputError(f"{what}: turns by {turns[k]:.0f} deg at point {k + 2}, more than "
                             f"MAX_TURN_DEG = {MAX_TURN_DEG:g}; give it as two routes")
        object.__setattr__(self, "points_m", pts)
        object.__setattr__(self, "_tangents", t)
        object.__setattr__(self, "_lengths", lengths)
        self._check_bends()

    def _check_bends(self) -> None:
        """Each segment must be long enough for the mitres of the route's half width."""
        t, hw = self._tangents, self.width_m / 2
        trim = np.zeros(len(t) + 1)
        half = np.arctan2(np.abs(_cross(t[:-1], t[1:])), np.sum(t[:-1] * t[1:], axis=1)) / 2
        trim[1:-1] = hw * np.tan(half)
        short = self._lengths < trim[:-1] + trim[1:] - 1e-9
        if np.any(short):
            k = int(np.flatnonzero(short)[0])
            raise InputError(f"escape route {self.name!r}: segment {k + 1} "
                             f"({self._lengths[k]:.3g} m) is too short for the bends of a "
                             f"{self.width_m:g} m wide route")

    @property
    def length_m(self) -> float:
        return float(self._lengths.sum())

    def line(self, offset_m: float = 0.0) -> np.ndarray:
        """(n, 2) points along the offset line at ``offset_m`` (left positive; 0: the
        centre line), through every bend, no farther apart than ``step_m``."""
        pts, t, o, step = self.points_m, self._tangents, float(offset_m), self.step_m
        nrm = np.column_stack([-t[:, 1], t[:, 0]])
        starts = pts[:-1] + o * nrm
        ends = pts[1:] + o * nrm
        arcs: list[np.ndarray | None] = [None] * (len(t) - 1)
        for k in range(len(t) - 1):
            turn = math.atan2(float(_cross(t[k], t[k + 1])), float(t[k] @ t[k + 1]))
            if o == 0.0 or turn == 0.0:
                continue
            if o * turn > 0:  # the inner side: run to the mitre point
                mitre = pts[k + 1] + o * (nrm[k] + nrm[k + 1]) / (1.0 + nrm[k] @ nrm[k + 1])
                ends[k] = mitre
                starts[k + 1] = mitre
            else:  # the outer side: round the vertex
                a0 = math.atan2(o * nrm[k][1], o * nrm[k][0])
                arcs[k] = _sample_arc(pts[k + 1], abs(o), a0, turn, step)
        pieces = []
        for k in range(len(t)):
            pieces.append(_sample_segment(starts[k], ends[k], step))
            arc = arcs[k] if k < len(arcs) else None
            if arc is not None:
                pieces.append(arc)
        out = [pieces[0]]
        for p in pieces[1:]:
            out.append(p[1:] if np.allclose(p[0], out[-1][-1]) else p)
        return np.concatenate(out)

    def line_weights(self, offset_m: float = 0.0) -> np.ndarray:
        """The length (m) each point of :meth:`line` stands for."""
        return _weights(self.line(offset_m))

    def offsets(self, centre_m: float, half_width_m: float) -> np.ndarray:
        """Offsets of lines across ``centre_m +- half_width_m``, no farther apart than the
        step (at least 3)."""
        n = max(3, int(math.ceil(2 * half_width_m / self.step_m - 1e-9)) + 1)
        return centre_m + np.linspace(-half_width_m, half_width_m, n)

    def band(self, centre_m: float, half_width_m: float) -> np.ndarray:
        """(n, 2) points of the band ``centre_m +- half_width_m`` across the route: its
        offset lines (:meth:`offsets`), each through the bends."""
        return np.concatenate([self.line(o) for o in self.offsets(centre_m, half_width_m)])

    def strips(self, max_width_m: float) -> list[tuple[float, float]]:
        """EN 1838:2013 4.2.1: the route as strips of equal width up to ``max_width_m``:
        (centre offset, width) of each (one strip, the route, up to that width)."""
        n = max(1, int(math.ceil(self.width_m / max_width_m - 1e-9)))
        w = self.width_m / n
        return [(-self.width_m / 2 + (k + 0.5) * w, w) for k in range(n)]

    def distance_m(self, xy) -> float:
        """Distance in plan from ``xy`` to the centre line (m)."""
        return distance_to_polyline_m(np.asarray(xy, dtype=float)[:2], self.points_m)

    def as_dict(self) -> dict:
        return {"name": self.name, "points_m": self.points_m.tolist(), "width_m": self.width_m,
                "z_m": self.z_m, "level": self.level, "step_m": self.step_m,
                "length_m": self.length_m}


def distance_to_polyline_m(xy: np.ndarray, line: np.ndarray, closed: bool = False) -> float:
    """Smallest distance in plan from the point ``xy`` to a polyline (closed: a polygon's
    outline)."""
    return float(_edge_distances(xy[None, :], line, closed).min())


def _edge_distances(pts: np.ndarray, line: np.ndarray, closed: bool) -> np.ndarray:
    """(m, k) distance from each point to each edge of the polyline (or polygon)."""
    a = line if closed else line[:-1]
    b = np.roll(line, -1, axis=0) if closed else line[1:]
    ab = b - a
    ap = pts[:, None, :] - a[None, :, :]
    t = np.clip(np.sum(ap * ab, axis=2) / np.sum(ab * ab, axis=1), 0.0, 1.0)
    foot = a[None, :, :] + t[..., None] * ab[None, :, :]
    return np.linalg.norm(pts[:, None, :] - foot, axis=2)


def polygon_contains(polygon: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """(m,) True for the points inside the polygon (even-odd rule)."""
    x, y = pts[:, 0][:, None], pts[:, 1][:, None]
    x0, y0 = polygon[:, 0][None, :], polygon[:, 1][None, :]
    x1, y1 = np.roll(polygon[:, 0], -1)[None, :], np.roll(polygon[:, 1], -1)[None, :]
    crosses = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return np.count_nonzero(crosses & (x < xc), axis=1) % 2 == 1


def polygon_area_m2(polygon: np.ndarray) -> float:
    """The polygon's area (shoelace formula, m^2)."""
    x, y = polygon[:, 0], polygon[:, 1]
    return float(abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) / 2)


@dataclass(frozen=True, eq=False)
class _Area:
    name: str
    polygon_m: np.ndarray
    z_m: float = 0.0
    border_m: float = 0.0
    step_m: float = AREA_STEP_M

    kind = "area"

    def __post_init__(self):
        what = f"{self.kind} {self.name!r}"
        poly = _plan_points(self.polygon_m, what, 3)
        if polygon_area_m2(poly) <= 1e-9:
            raise InputError(f"{what}: the polygon encloses no area")
        if not (self.border_m >= 0 and math.isfinite(self.border_m)):
            raise InputError(f"{what}: expected a border >= 0 m, found {self.border_m!r}")
        if not (self.step_m > 0 and math.isfinite(self.step_m)):
            raise InputError(f"{what}: expected a spacing > 0 m, found {self.step_m!r}")
        object.__setattr__(self, "polygon_m", poly)
        self.core_points()  # a core with no point is an error now, not in the calculation

    def core_points(self) -> np.ndarray:
        """(n, 2) grid points of the core (the polygon less the border band)."""
        lo = self.polygon_m.min(axis=0) + self.border_m
        hi = self.polygon_m.max(axis=0) - self.border_m
        if np.any(hi < lo - 1e-12):
            raise InputError(f"{self.kind} {self.name!r}: the border of {self.border_m:g} m "
                             "leaves no core")
        nx, ny = (max(1, int(math.ceil((h - low) / self.step_m - 1e-9))) + 1
                  for low, h in zip(lo, hi))
        xx, yy = np.meshgrid(np.linspace(lo[0], hi[0], nx), np.linspace(lo[1], hi[1], ny))
        pts = np.column_stack([xx.ravel(), yy.ravel()])
        keep = polygon_contains(self.polygon_m, pts)
        if self.border_m > 0:
            near = _edge_distances(pts, self.polygon_m, True).min(axis=1)
            keep &= near >= self.border_m * (1 - 1e-9)
        else:  # points on the outline count (the grid's own edge)
            keep |= _edge_distances(pts, self.polygon_m, True).min(axis=1) < 1e-9
        if not keep.any():
            raise InputError(f"{self.kind} {self.name!r}: no grid point in the core (border "
                             f"{self.border_m:g} m, spacing {self.step_m:g} m)")
        return pts[keep]

    @property
    def area_m2(self) -> float:
        return polygon_area_m2(self.polygon_m)

    def distance_m(self, xy) -> float:
        """Distance in plan from ``xy`` to the area (0 inside)."""
        p = np.asarray(xy, dtype=float)[:2]
        if polygon_contains(self.polygon_m, p[None, :])[0]:
            return 0.0
        return distance_to_polyline_m(p, self.polygon_m, closed=True)

    def as_dict(self) -> dict:
        return {"name": self.name, "polygon_m": self.polygon_m.tolist(), "z_m": self.z_m,
                "border_m": self.border_m, "step_m": self.step_m, "area_m2": self.area_m2}


@dataclass(frozen=True, eq=False)
class OpenArea(_Area):
    """An open (anti-panic) area: its floor polygon, the border band left out (default
    0.5 m, EN 1838:2013 4.3.1)."""

    border_m: float = OPEN_AREA_BORDER_M
    kind = "open area"


@dataclass(frozen=True, eq=False)
class HighRiskArea(_Area):
    """A high-risk task area: its polygon on the reference plane at ``z_m`` and the normal
    maintained illuminance of the task (``task_lx``, EN 1838:2013 4.4.1)."""

    task_lx: float = 0.0
    kind = "high-risk area"

    def __post_init__(self):
        super().__post_init__()
        if not (self.task_lx > 0 and math.isfinite(self.task_lx)):
            raise InputError(f"high-risk area {self.name!r}: expected task_illuminance > 0 lx "
                             f"(the normal maintained illuminance of the task), found "
                             f"{self.task_lx!r}")

    def as_dict(self) -> dict:
        return {**super().as_dict(), "task_illuminance_lx": self.task_lx}


@dataclass(frozen=True, eq=False)
class SafetyPoint:
    """A first-aid point, fire-fighting equipment or a call point: ``position_m`` (3,) on
    its face and ``facing`` (3,) the horizontal direction the face looks (the vertical
    illuminance is on that plane, EN 1838:2013 4.1.2 h, i)."""

    name: str
    position_m: np.ndarray
    facing: np.ndarray
    kind: str = "safety equipment"

    def __post_init__(self):
        pos = np.asarray(self.position_m, dtype=float)
        face = np.asarray(self.facing, dtype=float)
        what = f"safety point {self.name!r}"
        if pos.shape != (3,) or face.shape != (3,) or not (np.isfinite(pos).all()
                                                            and np.isfinite(face).all()):
            raise InputError(f"{what}: expected position and facing as 3 finite numbers")
        horizontal = np.array([face[0], face[1], 0.0])
        if np.linalg.norm(horizontal) < 1e-9:
            raise InputError(f"{what}: 'facing' must point sideways (the equipment's face is "
                             f"vertical), found {face.tolist()}")
        if abs(face[2]) > 1e-9:
            raise InputError(f"{what}: 'facing' must be horizontal ([x, y, 0]): the standard "
                             f"asks for the vertical illuminance, found {face.tolist()}")
        object.__setattr__(self, "position_m", pos)
        object.__setattr__(self, "facing", horizontal / np.linalg.norm(horizontal))

    @property
    def z_m(self) -> float:
        return float(self.position_m[2])

    def distance_m(self, xy) -> float:
        return float(np.linalg.norm(np.asarray(xy, dtype=float)[:2] - self.position_m[:2]))

    def as_dict(self) -> dict:
        return {"name": self.name, "position_m": self.position_m.tolist(),
                "facing": self.facing.tolist(), "kind": self.kind}
