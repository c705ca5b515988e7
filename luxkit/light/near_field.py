"""Where an opening must be treated as an area, and how finely: the subdivision rule.

Per calculation point and facet of the luminous surface (:mod:`luxkit.light.area`),
with r the distance from the point to a node's bounding box and s the node's extent
along one of its two parameters (a disc: radius and circumference), the facet is cut
as a quadtree and each leaf gets g Gauss-Legendre points along that parameter:

- s / r <= ORDER_RATIOS[g - 1] gives g points (the midpoint when s / r <= 0.04);
- a node needing more than :data:`LEAF_CELLS` cells of the last ratio is split in
  halves (down to :data:`MAX_DEPTH`; deeper points are counted as ``capped``);
- s / r is raised to the angle the node spans seen from the point, in steps of the
  file's angular grid (:data:`ANGLE_POINTS_DEG`), so a steep distribution is followed
  across the opening, and a node that a planar receiver's horizon cuts (a kink in the
  integrand) counts :data:`HORIZON_FACTOR` times its size and is split down to
  :data:`KINK_FRACTION` of the facet.

A point farther than :func:`far_distance_m` (the opening's size over
:data:`FAR_RATIO`, 16.7 sizes) or where every facet gets one point is **far**: it
gets the luminaire's own point source (the file's photometric centre), bit for bit
as without the area model, so sub-sources are spent only near the opening.

Why these numbers. The error of one point over an extent s seen from r is about
s^2 / (6 r^2) for a Lambertian emitter, and of g Gauss points of order (s / r)^(2g);
the ratios keep each rung below about 1e-3. Measured against the exact integrals
(tests/test_area_sources.py: the disc on its axis, Howell's parallel and
perpendicular rectangles below, beside and off the corner, 0.05 to 10 m) the largest
error of the rule is :data:`MEASURED_ERROR`. Beyond the switch the error is the point
source's own: at 20 sizes below 0.05 % within 20 degrees of the axis and 0.2 % at 85
degrees along a long Lambertian opening.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from . import area
from .area import AreaModel

__all__ = ["POINT_RATIO", "ORDER_RATIOS", "FAR_RATIO", "LEAF_CELLS", "MAX_DEPTH", "PairSet",
           "MEASURED_ERROR", "NearFieldPlan", "plan", "far_distance_m", "AreaSourceRecord",
           "NearFieldLog"]

#: Gauss-Legendre points along a facet parameter by extent / distance: g points
#: (g = 1, 2, ...) up to ORDER_RATIOS[g - 1]; beyond the last, cells of that ratio
#: with that many points each.
ORDER_RATIOS = (0.04, 0.25, 0.6, 1.0)

#: A facet extent at most this times the distance gets one point (the midpoint).
POINT_RATIO = ORDER_RATIOS[0]

#: A point farther from the luminous surface than its size (the diameter of the
#: sphere about the photometric centre that holds it) over FAR_RATIO gets the point
#: source: the point-source error there is below 1e-3 (D^2 / (4 r^2) for a
#: Lambertian disc on its axis, (l^2 + w^2) / (6 r^2) for a rectangle).
FAR_RATIO = 0.06

#: The angle (in steps of the file's grid, AreaModel.step_deg, at least MIN_STEP_DEG)
#: that the last rung of ORDER_RATIOS may span: a node that spans more, seen from the
#: point, is cut finer, so the intensity's variation across the opening is followed.
ANGLE_POINTS_DEG = 6.0
MIN_STEP_DEG = 2.5

#: A node that a planar receiver's horizon cuts (the integrand has a kink there) counts
#: this many times its size.
HORIZON_FACTOR = 2.0

#: A node that a planar receiver's horizon cuts is split until its extent is at most
#: this fraction of its facet's.
KINK_FRACTION = 1.0 / 16.0

#: A node of the quadtree is used whole (its cells) when it needs at most this many
#: cells along each parameter; else it is split in halves.
LEAF_CELLS = 2

#: The deepest split (a node 2**-MAX_DEPTH of the facet along a parameter).
MAX_DEPTH = 12

#: The largest relative error of the rule against the exact area integrals,
#: measured in tests/test_area_sources.py (Lambertian disc and rectangles, every
#: distance from 0.02 m to 20 m, receivers facing the opening or perpendicular).
MEASURED_ERROR = 1e-3


def far_distance_m(model: AreaModel) -> float:
    """The distance from the luminous surface beyond which the luminaire is a point:
    its size (:attr:`AreaModel.size_m`) over :data:`FAR_RATIO`."""
    return model.size_m / FAR_RATIO


class PairSet(NamedTuple):
    """Sub-sources of one facet for the near points: one row per (point, sub-source).

    Attributes
    ----------
    point : (m,) int
        Index into :attr:`NearFieldPlan.near`.
    offset : (m, 3) float
        Sub-source position in the luminaire frame (m).
    share : (m,) float
        Its share of the facet's distribution.
    """

    point: np.ndarray
    offset: np.ndarray
    share: np.ndarray


class NearFieldPlan(NamedTuple):
    """The near points and their sub-sources.

    Attributes
    ----------
    near : (k,) int
        Indices of the near points.
    pairs : list of PairSet
        One per facet of the model.
    capped : int
        Near points where the rule hit MAX_DEPTH (nearer than it can resolve).
    most : int
        The most sub-sources one point got.
    """

    near: np.ndarray
    pairs: list
    capped: int
    most: int


def _box_distance(points: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    gap = np.maximum(np.maximum(lo - points, points - hi), 0.0)
    return np.sqrt(np.einsum("...k,...k->...", gap, gap))


def _cells(ratio: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(cells, Gauss points) along one parameter at effective extent / distance ratios:
    the fewest points of :data:`ORDER_RATIOS` that cover the ratio, else cells of the
    last ratio with its points."""
    points = np.full(len(ratio), len(ORDER_RATIOS), dtype=np.int64)
    for g in range(len(ORDER_RATIOS), 0, -1):
        points[ratio <= ORDER_RATIOS[g - 1]] = g
    last = ORDER_RATIOS[-1]
    with np.errstate(invalid="ignore"):
        cells = np.where(ratio <= last, 1,
                         np.ceil(np.minimum(ratio, 1 << 30) / last)).astype(np.int64)
    return cells, points


def _cuts_box(p: np.ndarray, normals: np.ndarray, lo: np.ndarray, hi: np.ndarray
              ) -> np.ndarray:
    """(n,) True where the plane through each point with its normal cuts the box."""
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                        for z in (lo[2], hi[2])])
    side = normals @ corners.T - np.einsum("nd,nd->n", normals, p)[:, None]
    return (side.min(axis=1) < 0.0) & (side.max(axis=1) > 0.0)


def _single(model: AreaModel, p: np.ndarray) -> np.ndarray:
    """True where the rule gives every facet one point (a flat opening: its centre, the
    point source itself)."""
    one = np.ones(len(p), dtype=bool)
    for f in model.facets:
        r = _box_distance(p, f.lo, f.hi)
        one &= max(f.extent_m) <= POINT_RATIO * r
    return one & model.flat


def plan(model: AreaModel, local_points: np.ndarray, local_normals: np.ndarray | None = None
         ) -> NearFieldPlan:
    """The rule applied to points (n, 3) in the luminaire frame (metres).

    ``local_normals`` (n, 3), unit, in the luminaire frame: planar receivers, whose
    horizon (the plane through the point) may cut the opening; None for the
    cylindrical kinds, which have none.

    >>> from luxkit.distribution import Distribution, LuminousOpening, Metadata
    >>> meta = Metadata("ies", "LM-63-2002", opening=LuminousOpening("rectangular", 1.2, 0.2, 0))
    >>> from luxkit.light.area import area_model
    >>> m = area_model(Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 0.0]], meta=meta))
    >>> p = plan(m, np.array([[0.0, 0.0, -1.45], [0.0, 0.0, -30.0]]))
    >>> p.near.tolist(), p.most
    ([0], 8)
    """
    pts = np.asarray(local_points, dtype=float).reshape(-1, 3)
    close = _box_distance(pts, model.lo, model.hi) < far_distance_m(model)
    cut = np.zeros(len(pts), dtype=bool)
    if local_normals is not None:   # a receiver's plane through the opening: never a point
        cut = _cuts_box(pts, np.asarray(local_normals, dtype=float), model.lo, model.hi)
    near = np.flatnonzero(close | cut)
    near = near[~_single(model, pts[near]) | cut[near]]
    if model.dark_side:
        near = near[model.dark_side * pts[near, 2] <= 0.0]
    p = pts[near]
    nrm = None if local_normals is None else np.asarray(local_normals, dtype=float)[near]
    capped = np.zeros(len(near), dtype=bool)
    counts = np.zeros(len(near), dtype=np.int64)
    pairs = []
    walk = _Walk(p, nrm, ANGLE_POINTS_DEG * max(model.step_deg, MIN_STEP_DEG), capped)
    for f in model.facets:
        rows: list = []
        walk.leaves(f, area.root(f), np.arange(len(near)), 0, rows)
        if rows:
            point = np.concatenate([r[0] for r in rows])
            offset = np.vstack([r[1] for r in rows])
            share = np.concatenate([r[2] for r in rows])
        else:
            point, offset, share = np.zeros(0, np.int64), np.zeros((0, 3)), np.zeros(0)
        counts += np.bincount(point, minlength=len(near))
        pairs.append(PairSet(point, offset, share))
    return NearFieldPlan(near, pairs, int(capped.sum()), int(counts.max(initial=0)))


class _Walk:
    """The quadtree walk of :func:`plan` over one set of points."""

    def __init__(self, p, normals, angle_deg: float, capped):
        self.p, self.normals, self.capped = p, normals, capped
        # the ratio of a node that spans angle_deg per ORDER_RATIOS[-1] (its points)
        self.per_radian = ORDER_RATIOS[-1] / np.radians(angle_deg)

    def ratios(self, f, node, idx):
        """The effective extent / distance along both parameters at points ``idx``."""
        p = self.p[idx]
        lo, hi = area.node_bounds(f, node)
        r = _box_distance(p, lo, hi)
        su, sv = area.node_extent(f, node)
        with np.errstate(divide="ignore", invalid="ignore"):
            ru, rv = np.where(r > 0, su / r, np.inf), np.where(r > 0, sv / r, np.inf)
        au, av = area.node_spans(f, node, p)
        ru, rv = np.maximum(ru, au * self.per_radian), np.maximum(rv, av * self.per_radian)
        if self.normals is not None:
            # the receiver's horizon cuts the node: the integrand has a kink there, whose
            # error does not shrink with distance, so such nodes are split down to
            # KINK_FRACTION of the facet whatever the distance
            kink = area.node_straddles(f, node, p, self.normals[idx])
            big_u = su > KINK_FRACTION * f.extent_m[0]
            big_v = sv > KINK_FRACTION * f.extent_m[1]
            split = (LEAF_CELLS + 1) * ORDER_RATIOS[-1]
            ru = np.where(kink, np.maximum(ru * HORIZON_FACTOR, split if big_u else 0.0), ru)
            rv = np.where(kink, np.maximum(rv * HORIZON_FACTOR, split if big_v else 0.0), rv)
        return ru, rv

    def leaves(self, f, node, idx: np.ndarray, depth: int, rows: list) -> None:
        """Points ``idx`` at ``node``: leaves where the node needs at most LEAF_CELLS cells
        per parameter (its sub-sources, each point x each), the rest down the quadtree."""
        ru, rv = self.ratios(f, node, idx)
        nu, gu = _cells(ru)
        nv, gv = _cells(rv)
        leaf = (nu <= LEAF_CELLS) & (nv <= LEAF_CELLS)
        if depth >= MAX_DEPTH:
            self.capped[idx[~leaf]] = True
            nu, nv = np.minimum(nu, LEAF_CELLS), np.minimum(nv, LEAF_CELLS)
            leaf[:] = True
        if leaf.any():
            # one code per (cells, points) pair of both parameters (cells <= LEAF_CELLS,
            # points <= len(ORDER_RATIOS) at a leaf)
            base_c, base_g = LEAF_CELLS + 1, len(ORDER_RATIOS) + 1
            code = ((nu * base_g + gu) * base_c + nv) * base_g + gv
            at_leaf, code = idx[leaf], code[leaf]
            for c in np.unique(code):
                at = at_leaf[code == c]
                c = int(c)
                cells = (c // (base_g * base_c * base_g), (c // (base_c * base_g)) % base_g,
                         (c // base_g) % base_c, c % base_g)
                pos, share = area.node_points(f, node, cells)
                rows.append((np.repeat(at, len(share)), np.tile(pos, (len(at), 1)),
                             np.tile(share, len(at))))
        rest = ~leaf
        if rest.any():
            split_u = bool((nu[rest] > LEAF_CELLS).any())
            split_v = bool((nv[rest] > LEAF_CELLS).any())
            for child in area.split(f, node, split_u, split_v):
                self.leaves(f, child, idx[rest], depth + 1, rows)


@dataclass
class AreaSourceRecord:
    """One luminaire treated as an area source in an illuminance computation.

    Attributes
    ----------
    luminaire : int
        Its index in the luminaires given.
    name : str
    points : int
        Points that got the area model (nearer than :func:`far_distance_m`).
    capped : int
        Of those, points nearer than the rule can resolve.
    sub_sources : int
        The most sub-sources one point used.
    correction_lx : float
        The largest change the area model made at one point, E_area - E_point (lux,
        signed; 0 when no point was near).
    correction_pct : float or None
        That change in percent of the point's direct illuminance under the point
        model (all luminaires); None where that was 0.
    at : (3,) float or None
        The point (world metres).
    where : str
        What the point belongs to (a scene's surface name; set by the caller).
    note : str or None
        The opening's :attr:`~luxkit.light.area.AreaModel.note` (implausible for its
        file, used as given).
    """

    luminaire: int
    name: str
    points: int = 0
    capped: int = 0
    sub_sources: int = 0
    correction_lx: float = 0.0
    correction_pct: float | None = None
    at: np.ndarray | None = None
    where: str = ""
    note: str | None = None

    def merge(self, other: "AreaSourceRecord") -> None:
        """Add another computation's record of the same luminaire (more points)."""
        self.points += other.points
        self.capped += other.capped
        self.sub_sources = max(self.sub_sources, other.sub_sources)
        if abs(other.correction_lx) > abs(self.correction_lx):
            self.correction_lx = other.correction_lx
            self.correction_pct = other.correction_pct
            self.at = other.at
            self.where = other.where
        self.note = self.note or other.note

    def as_dict(self) -> dict:
        """The record as JSON-ready values (lx, %, m; ``--json``'s ``area_sources`` rows)."""
        return {"luminaire": self.luminaire, "name": self.name, "points": self.points,
                "capped_points": self.capped, "max_sub_sources": self.sub_sources,
                "max_correction_lx": self.correction_lx,
                "max_correction_pct": self.correction_pct,
                "at": None if self.at is None else [float(x) for x in self.at],
                "where": self.where, "note": self.note}


@dataclass
class NearFieldLog:
    """Records of the luminaires treated as area sources, by luminaire index.

    Pass one to :func:`luxkit.illuminance` (``near_field=``); several calls over
    the same luminaires (a scene's surfaces) merge into it.
    """

    records: dict = field(default_factory=dict)

    def add(self, record: AreaSourceRecord) -> None:
        """Keep ``record``, merged into the one of the same luminaire if there is one."""
        got = self.records.get(record.luminaire)
        if got is None:
            self.records[record.luminaire] = record
        else:
            got.merge(record)

    def extend(self, other: "NearFieldLog", where: str | None = None) -> None:
        """Merge another log of the same luminaires (``where``: name its points)."""
        for rec in other.records.values():
            copy = AreaSourceRecord(**vars(rec))
            if where is not None:
                copy.where = where
            self.add(copy)

    def as_list(self) -> list[AreaSourceRecord]:
        """The records in luminaire order."""
        return [self.records[k] for k in sorted(self.records)]


def record(luminaire: int, name: str, model: AreaModel, plan_: NearFieldPlan,
           points_world: np.ndarray, e_area: np.ndarray, e_point: np.ndarray,
           point_total: np.ndarray) -> AreaSourceRecord:
    """The :class:`AreaSourceRecord` of one luminaire over the near points of a plan.

    ``e_area``, ``e_point``: its illuminance at ``plan_.near`` under each model;
    ``point_total``: every luminaire's point-model sum there.
    """
    rec = AreaSourceRecord(luminaire, name, len(plan_.near), plan_.capped, plan_.most,
                           note=model.note)
    if len(plan_.near):
        delta = e_area - e_point
        k = int(np.argmax(np.abs(delta)))
        rec.correction_lx = float(delta[k])
        rec.correction_pct = (100.0 * float(delta[k] / point_total[k]) if point_total[k] > 0
                              else None)
        rec.at = np.array(points_world[plan_.near[k]], dtype=float)
    return rec
