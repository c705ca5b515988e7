"""Spacing tables: the largest spacing of emergency luminaires that meets a rule set, per
mounting height, for the three cases manufacturers publish.

- ``"route"``: luminaires on the centre line of a straight route of width W, one every S
  (the C plane ``c_along_deg`` along the route); the route between two of them must
  meet the rule set's route criteria. The row repeats, so one span [0, S] stands for
  the whole route.
- ``"end_wall"``: from a luminaire to the end wall of the route, the distance D over
  which the route from the wall to the luminaire meets them, lit by that luminaire
  alone (the next luminaire adds a little there; leaving it out is on the safe side).
- ``"open_area"``: luminaires on a square grid S x S over an open area; one cell stands
  for the whole area (no border: the grid is away from the walls).

The criterion is the calculation of :mod:`luxkit.emergency.calculation` (the same
points and figures as ``luxkit emergency``: along and across a route at most
:data:`~luxkit.emergency.targets.ROUTE_STEP_M` or S/40 apart, whichever is smaller, but
no more than 200 steps a span; an area cell on a 13 x 13 grid (:data:`CELL_STEPS`);
direct light), on the
floor at the given
heights below the luminaire. The luminaires counted are those within
:data:`REACH_MH` mounting heights (in plan) of the points evaluated; a row's light is
the sum of the luminaire's light at the points moved by each luminaire's offset (the
engine's :func:`luxkit.illuminance` for one luminaire, exact for identical luminaires
in one pose). Every spacing of one round, over all heights and cases, is one engine
call.

The search: spacings h, 2h, 4h, ... 64h (from h/2 down while even h fails), then,
between the last that meets and the first that fails, two spacings one step apart each
round about the estimate of where the criteria's margin crosses 0 (the secant of the
last pair, in log S and log(1 + margin), or the false position of the bracket), until
the bracket is :data:`SPACING_RESOLUTION_M` wide (every spacing tried there on that
grid). The spacing given meets the criteria and the spacing one
resolution step above fails (the row names its first failing criterion).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from ..distribution import Distribution
from ..errors import InputError
from ..illuminance import Luminaire, illuminance
from ..photometry import luminous_flux
from .calculation import figures, point_sets
from .rules import RuleSet, rule_set
from .targets import ROUTE_STEP_M, EscapeRoute, OpenArea

__all__ = ["SPACING_CASES", "SpacingRow", "SpacingTable", "spacing_table", "REACH_MH",
           "SPACING_RESOLUTION_M", "MAX_SPACING_MH", "MAX_TABLE_POINTS", "case_luminaires"]

#: The cases of a spacing table.
SPACING_CASES = ("route", "end_wall", "open_area")
#: Luminaires farther than this many mounting heights (in plan) from the points are not
#: counted (a room's walls stop the light of an endless array).
REACH_MH = 10.0
#: The resolution of the spacing found (m).
SPACING_RESOLUTION_M = 0.01
#: The largest spacing tried, in mounting heights.
MAX_SPACING_MH = 64.0
#: Most relative points (points x luminaires) one engine call of a table may take; raise
#: it for very weak luminaires at small spacings.
MAX_TABLE_POINTS = 4_000_000
#: An open-area cell is sampled on a grid of this many steps a side (its centre a point).
CELL_STEPS = 12
_TARGET_KIND = {"route": "route", "end_wall": "route", "open_area": "open_area"}


@dataclass(frozen=True)
class SpacingRow:
    """One height and case: ``spacing_m`` the largest that meets (None: not even the
    smallest tried, ``spacing_m`` then the first failing), the ``figures`` there, and at
    ``next_spacing_m`` (one resolution step above) the first failing criterion."""

    height_m: float
    case: str
    spacing_m: float | None
    figures: dict | None
    next_spacing_m: float | None
    next_failure: str | None
    note: str = ""

    def as_dict(self) -> dict:
        return {"height_m": self.height_m, "case": self.case, "spacing_m": self.spacing_m,
                "figures": self.figures, "next_spacing_m": self.next_spacing_m,
                "next_failure": self.next_failure, "note": self.note}


@dataclass(frozen=True)
class SpacingTable:
    """The rows of a spacing table and how it was computed."""

    file: str
    rules: str
    width_m: float
    c_along_deg: float
    maintenance_factor: float
    flux_lm: float
    resolution_m: float
    reach_mh: float
    rows: tuple[SpacingRow, ...]
    engine_calls: int = 0

    def row(self, height_m: float, case: str) -> SpacingRow:
        for r in self.rows:
            if r.case == case and abs(r.height_m - height_m) < 1e-9:
                return r
        raise InputError(f"no row for height {height_m:g} m, case {case!r}")

    def as_dict(self) -> dict:
        return {"file": self.file, "rules": self.rules, "width_m": self.width_m,
                "c_along_deg": self.c_along_deg, "maintenance_factor": self.maintenance_factor,
                "flux_lm": self.flux_lm, "resolution_m": self.resolution_m,
                "reach_mh": self.reach_mh, "engine_calls": self.engine_calls,
                "rows": [r.as_dict() for r in self.rows]}


def case_luminaires(case: str, spacing_m: float, height_m: float,
                    reach_mh: float = REACH_MH) -> np.ndarray:
    """(m, 3) luminaire positions of a case at one spacing: the row along +x (route), the
    one luminaire at x = D (end wall), the grid (open area), within the reach."""
    s, h, reach = float(spacing_m), float(height_m), reach_mh * float(height_m)
    if case == "end_wall":
        return np.array([[s, 0.0, h]])
    k = np.arange(-math.floor(reach / s), math.floor((s + reach) / s) + 1)
    x = k * s
    if case == "route":
        x = x[(x >= -reach - 1e-9) & (x <= s + reach + 1e-9)]
        return np.column_stack([x, np.zeros(len(x)), np.full(len(x), h)])
    xx, yy = np.meshgrid(x, x)
    # in plan within the reach of the cell [0, s]^2
    dx = np.maximum(0.0, np.maximum(-xx, xx - s))
    dy = np.maximum(0.0, np.maximum(-yy, yy - s))
    keep = np.hypot(dx, dy) <= reach + 1e-9
    return np.column_stack([xx[keep], yy[keep], np.full(int(keep.sum()), h)])


def _case_target(case: str, spacing_m: float, width_m: float):
    s = float(spacing_m)
    if case == "open_area":
        return OpenArea("cell", np.array([[0, 0], [s, 0], [s, s], [0, s]]), border_m=0.0,
                        step_m=s / CELL_STEPS)
    step = max(min(ROUTE_STEP_M, s / 40), s / 200)
    return EscapeRoute(case, np.array([[0.0, 0.0], [s, 0.0]]), width_m, step_m=step)


@dataclass
class _Job:
    """One (height, case) search: its bracket and the spacings tried."""

    height_m: float
    case: str
    tried: dict = field(default_factory=dict)  # spacing -> (meets, figures, failure, margin)
    good: float | None = None
    bad: float | None = None
    weights: tuple[float, float] = (1.0, 1.0)
    last: tuple = ()


class _Evaluator:
    """Criteria of many (height, case, spacing) at once: one engine call per round."""

    def __init__(self, lum: Luminaire, rules: RuleSet, width_m: float, reach_mh: float,
                 end_factor: float):
        self.lum, self.rules, self.width_m, self.reach_mh = lum, rules, width_m, reach_mh
        self.end_factor = end_factor
        self.calls = 0

    def _relative(self, case: str, spacing: float, height: float):
        target = _case_target(case, spacing, self.width_m)
        sets = point_sets(target)
        lums = case_luminaires(case, spacing, height, self.reach_mh)
        rel = []
        for pts, _ in sets.values():
            rel.append((pts[None, :, :] - lums[:, None, :]).reshape(-1, 3))
        return target, sets, len(lums), rel

    def run(self, asks: list[tuple[_Job, float]]) -> None:
        """Evaluate each (job, spacing) and record it in the job."""
        built = [self._relative(job.case, s, job.height_m) for job, s in asks]
        chunks = [r for b in built for r in b[3]]
        total = sum(len(c) for c in chunks)
        if total > MAX_TABLE_POINTS:
            raise InputError(f"{total:,} point-luminaire pairs in one round of the spacing "
                             f"table, above MAX_TABLE_POINTS = {MAX_TABLE_POINTS:,} "
                             "(luxkit.emergency.spacing): the luminaire is very weak for "
                             "these heights; raise the limit or try greater heights")
        lux = illuminance(np.concatenate(chunks), (0.0, 0.0, 1.0), [self.lum])
        self.calls += 1
        at = 0
        for (job, s), (target, sets, n_lum, _) in zip(asks, built):
            named, ends = {}, {}
            for name, (pts, _) in sets.items():
                e = lux[at:at + n_lum * len(pts)].reshape(n_lum, len(pts)).sum(axis=0)
                at += n_lum * len(pts)
                named[name] = (pts, e)
                ends[name] = e * self.end_factor
            figs = figures(target, named, ends)
            job.tried[s] = self._verdict(job.case, figs)

    def _verdict(self, case: str, figs: dict) -> tuple[bool, dict, str | None, float]:
        """(meets, figures, the first failing criterion, the margin: the smallest of
        found/limit - 1 (>=) and limit/found - 1 (<=), negative when one fails)."""
        failure, margin = None, math.inf
        for c in self.rules.for_target(_TARGET_KIND[case]):
            found = float(figs[c.figure])
            m = found / c.limit - 1 if c.op == ">=" else (c.limit / found - 1 if found > 0
                                                           else math.inf)
            margin = min(margin, m)
            if failure is None and not c.holds(found):
                failure = c.failure(found)
        return failure is None, figs, failure, margin


def _scan_round(jobs: list[_Job]) -> list[tuple[_Job, float]]:
    """The next spacings of the coarse scan, or [] once every job has a bracket."""
    asks = []
    for job in jobs:
        if not job.tried:
            steps = [job.height_m * 2.0 ** k for k in range(int(math.log2(MAX_SPACING_MH)) + 1)]
            asks += [(job, s) for s in steps]
        elif job.good is None:  # even the smallest tried fails: halve below it
            s = min(job.tried) / 2
            if s >= SPACING_RESOLUTION_M:
                asks.append((job, s))
        # else bracketed, or it meets up to the largest spacing: done
    return asks


def _update_bracket(job: _Job) -> None:
    """good: the largest spacing that meets below the first that fails (bad); the
    Illinois weights halve the margin of an end that stays."""
    order = sorted(job.tried)
    first_bad = next((s for s in order if not job.tried[s][0]), None)
    below = [s for s in order if job.tried[s][0] and (first_bad is None or s < first_bad)]
    good = below[-1] if below else None
    job.weights = (job.weights[0] / 2 if good == job.good and good is not None else 1.0,
                   job.weights[1] / 2 if first_bad == job.bad and first_bad is not None
                   else 1.0)
    job.bad, job.good = first_bad, good


def _snap(x: float, resolution: float) -> float:
    return round(round(x / resolution) * resolution, 9)


def _log_level(margin: float) -> float:
    """log(1 + margin): the criteria's level, nearly linear in log S."""
    return math.log(max(1.0 + margin, 1e-9))


def _secant(xa: float, ga: float, xb: float, gb: float) -> float | None:
    """Where the line through (log x, g) at a and b crosses g = 0 (None: flat)."""
    if ga == gb:
        return None
    la, lb = math.log(xa), math.log(xb)
    return math.exp(la - ga * (lb - la) / (gb - ga))


def _estimate(job: _Job) -> float:
    """Where the margin crosses 0: the secant of the last pair tried (one step apart: the
    local slope) when it falls inside the bracket, else the false position of the bracket
    ends (Illinois weights), else the middle."""
    good, bad = job.good, job.bad
    assert good is not None and bad is not None
    level = {s: _log_level(v[3]) for s, v in job.tried.items()}
    if len(job.last) == 2:
        a, b = job.last
        est = _secant(a, level[a], b, level[b])
        if est is not None and good < est < bad:
            return est
    est = _secant(good, level[good] * job.weights[0], bad, level[bad] * job.weights[1])
    return est if est is not None and good < est < bad else (good + bad) / 2


def _refine_round(jobs: list[_Job], resolution: float) -> list[tuple[_Job, float]]:
    """Two spacings one resolution step apart about the estimate of where the criteria's
    margin crosses 0 (:func:`_estimate`), inside the bracket; once the bracket is one
    step wide the job is done."""
    asks = []
    for job in jobs:
        if job.good is None or job.bad is None or \
                job.bad - job.good <= resolution * (1 + 1e-6):
            continue
        lo = _snap(_estimate(job) - resolution / 2, resolution)
        lo = min(max(lo, _snap(job.good, resolution) + resolution),
                 _snap(job.bad, resolution) - resolution)
        picks = [x for x in (lo, _snap(lo + resolution, resolution))
                 if job.good < x < job.bad and x not in job.tried]
        if not picks:  # both tried: halve the bracket
            picks = [_snap((job.good + job.bad) / 2, resolution)]
        picks = [x for x in picks if job.good < x < job.bad]
        job.last = tuple(picks)
        asks += [(job, x) for x in picks]
    return asks


def _row(job: _Job, resolution: float, no_limit: bool) -> SpacingRow:
    if no_limit:
        return SpacingRow(job.height_m, job.case, None, None, None, None,
                          "the rule set has no limit for this case")
    if job.good is None:
        s = min(job.tried) if job.tried else None
        fail = job.tried[s][2] if s is not None else None
        return SpacingRow(job.height_m, job.case, None, None, s, fail,
                          "no spacing tried meets the criteria")
    good = job.tried[job.good]
    if job.bad is None:
        return SpacingRow(job.height_m, job.case, job.good, good[1], None, None,
                          f"meets up to the largest spacing tried ({MAX_SPACING_MH:g} h)")
    return SpacingRow(job.height_m, job.case, job.good, good[1], job.bad,
                      job.tried[job.bad][2])


def spacing_table(dist: Distribution, heights_m: Sequence[float], width_m: float = 2.0, *,
                  rules="en1838-2013", cases: Sequence[str] = SPACING_CASES,
                  c_along_deg: float = 0.0, maintenance_factor: float = 1.0,
                  flux_lm: float | None = None, end_factor: float = 1.0,
                  resolution_m: float = SPACING_RESOLUTION_M, reach_mh: float = REACH_MH,
                  progress: Callable[[int, int], None] | None = None) -> SpacingTable:
    """The spacing table of an emergency luminaire (its emergency-mode ``dist``).

    Parameters
    ----------
    dist : Distribution
        The emergency light (read a GLDF with ``emergency=True``).
    heights_m : sequence of float
        Mounting heights above the floor (m).
    width_m : float
        The route width W (m).
    rules : str or RuleSet
        The rule set (default EN 1838:2013).
    cases : sequence of str
        Of :data:`SPACING_CASES`.
    c_along_deg : float
        The C plane that points along the route (0: C0-C180 along it).
    maintenance_factor : float
        Multiplies the light (ageing of the emergency source).
    flux_lm : float, optional
        The emergency flux (lm), replacing the file's (e.g. the EBLF times the normal
        flux).
    end_factor : float
        NFPA 101: the light at the end of the duration over the light at its start.
    resolution_m, reach_mh : float
        :data:`SPACING_RESOLUTION_M`, :data:`REACH_MH`.
    progress : callable(done, total), optional
        Called after each engine round (total: an estimate).

    Returns
    -------
    SpacingTable
        A row per height and case (heights in the order given, cases within).

    Examples
    --------
    >>> from luxkit import read
    >>> t = spacing_table(read("data/ies_samples/downlight.ies"), [2.5, 3.0],
    ...                   flux_lm=100.0)        # doctest: +SKIP
    """
    rs = rule_set(rules)
    bad_cases = [c for c in cases if c not in SPACING_CASES]
    if bad_cases or not cases:
        raise InputError(f"unknown spacing case {bad_cases[0] if bad_cases else '(none)'!r} "
                         f"(valid: {', '.join(SPACING_CASES)})")
    heights = [float(h) for h in np.atleast_1d(np.asarray(heights_m, dtype=float))]
    if not heights or not all(math.isfinite(h) and h > 0 for h in heights):
        raise InputError(f"heights_m must be numbers > 0 m, found {heights_m!r}")
    if not (width_m > 0 and math.isfinite(width_m)):
        raise InputError(f"width_m must be > 0 m, found {width_m!r}")
    if not (resolution_m > 0 and reach_mh > 0):
        raise InputError("resolution_m and reach_mh must be > 0")
    lum = Luminaire(dist, position=(0.0, 0.0, 0.0), spin_deg=c_along_deg, flux_lm=flux_lm,
                    maintenance_factor=maintenance_factor, name="spacing")
    ev = _Evaluator(lum, rs, float(width_m), float(reach_mh), float(end_factor))
    jobs = [_Job(h, c) for h in heights for c in cases]
    live = [j for j in jobs if rs.for_target(_TARGET_KIND[j.case])]
    live_ids = {id(j) for j in live}
    rounds_guess = 3 + int(math.log2(MAX_SPACING_MH * max(heights) / resolution_m))
    done = 0
    for next_round in (_scan_round, lambda js: _refine_round(js, resolution_m)):
        while True:
            asks = next_round(live)
            if not asks:
                break
            ev.run(asks)
            for j in {id(j): j for j, _ in asks}.values():
                _update_bracket(j)
            done += 1
            if progress is not None:
                progress(done, max(done, rounds_guess))
    rows = tuple(_row(j, resolution_m, id(j) not in live_ids) for j in jobs)
    flux = float(lum.scale / maintenance_factor * luminous_flux(dist))
    return SpacingTable(str(dist.meta.source), rs.key, float(width_m), float(c_along_deg),
                        float(maintenance_factor), flux, float(resolution_m), float(reach_mh),
                        rows, ev.calls)


