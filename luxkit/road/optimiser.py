"""Spacing tables: the largest pole spacing that meets a class, per mounting height, overhang
and tilt.

For a road (its cross-section, surface and first pole row's luminaire) and the
class of its carriageway, :func:`spacing_table` computes the road
(:func:`luxkit.road.calculation.calculate`, EN 13201-3) at every spacing of a
list of steps, for every combination of the given heights, overhangs and tilts,
and keeps for each combination the **largest spacing at which every class of
the road is met** (the carriageway's and those of its classed strips). Every step
is computed (no early stop), so the next step above the one kept fails even where
the figures are not monotonic in the spacing; the row says which criterion fails
there first. This is the table manufacturers publish as a "spacing table".

``best`` is the combination with the largest spacing (ties: the lower mounting
height, then the smaller overhang and tilt).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace
from typing import Callable, Sequence

import numpy as np

from ..errors import InputError
from .calculation import calculate
from .classes import Compliance
from .layout import Road

__all__ = ["SpacingRow", "SpacingTable", "spacing_table", "MAX_EVALUATIONS"]

#: Most road calculations one spacing table may run.
MAX_EVALUATIONS = 20000


@dataclass(frozen=True)
class SpacingRow:
    """One combination: ``spacing_m`` the largest step that meets (None: no step does),
    ``figures`` there, and at the next step ``next_spacing_m`` (None past the last step)
    the first failing criterion ``next_failure``."""

    height_m: float
    overhang_m: float
    tilt_deg: float
    spacing_m: float | None
    figures: dict | None
    next_spacing_m: float | None
    next_failure: str | None

    def as_dict(self) -> dict:
        """The row as a JSON-ready dict (m, degrees)."""
        return {"height_m": self.height_m, "overhang_m": self.overhang_m,
                "tilt_deg": self.tilt_deg, "spacing_m": self.spacing_m,
                "figures": self.figures, "next_spacing_m": self.next_spacing_m,
                "next_failure": self.next_failure}


@dataclass(frozen=True)
class SpacingTable:
    """The rows of a spacing table, the steps tried and the classes checked."""

    classes: tuple[str, ...]
    spacings_m: tuple[float, ...]
    rows: tuple[SpacingRow, ...]

    @property
    def best(self) -> SpacingRow | None:
        """The row with the largest spacing that meets the classes (None: none does)."""
        ok = [r for r in self.rows if r.spacing_m is not None]
        if not ok:
            return None
        return min(ok, key=lambda r: (-(r.spacing_m or 0.0), r.height_m, r.overhang_m,
                                      r.tilt_deg))

    def as_dict(self) -> dict:
        """The table as a JSON-ready dict (m)."""
        best = self.best
        return {"classes": list(self.classes), "spacings_m": list(self.spacings_m),
                "rows": [r.as_dict() for r in self.rows],
                "best": None if best is None else best.as_dict()}


def _failure(compliance: tuple[Compliance, ...]) -> str | None:
    for c in compliance:
        f = c.first_failure
        if f is not None:
            return f"{c.target} {f.criterion}" + ("" if f.achieved is None
                                                  else f" (found {f.achieved:.3g})")
    return None


def _figures(result) -> dict:
    figs = dict(result.figures)
    for a in result.areas:
        if a.lighting_class:
            figs.update({f"{a.name}: {k}": v for k, v in a.figures.items()})
    return figs


def _steps(values, what: str, default: float) -> list[float]:
    if values is None:
        return [default]
    out = [float(v) for v in np.atleast_1d(values)]
    if not out or not all(np.isfinite(out)):
        raise InputError(f"{what} must be finite numbers, found {values!r}")
    return out


def spacing_table(road: Road, lighting_class: str | None = None, *,
                  spacings_m: Sequence[float] | None = None,
                  heights_m: Sequence[float] | None = None,
                  overhangs_m: Sequence[float] | None = None,
                  tilts_deg: Sequence[float] | None = None,
                  progress: Callable[[int, int], None] | None = None) -> SpacingTable:
    """The spacing table of ``road``'s first pole row for its classes.

    Parameters
    ----------
    road : Road
    lighting_class : str, optional
        The carriageway's class (default ``road.lighting_class``); the road's classed
        strips are checked as well.
    spacings_m : sequence of float, optional
        Spacing steps (default 10 m to 5 H in steps of 1 m).
    heights_m, overhangs_m, tilts_deg : sequence of float, optional
        The combinations to try (default: the row's own values).
    progress : callable(done, total), optional
        Called after each road calculation.

    Examples
    --------
    >>> from luxkit.road import load_road
    >>> t = spacing_table(load_road("data/roads/street.toml"), "M5",
    ...                   spacings_m=[20, 25, 30])   # doctest: +SKIP
    """
    row = road.rows[0]
    if lighting_class is not None:
        road = replace(road, lighting_class=lighting_class)
    has_class = road.lighting_class or any(s.lighting_class for s in road.strips)
    if not has_class:
        raise InputError("a spacing table needs a class: give lighting_class (--class) or "
                         "'class' in the road file")
    heights = _steps(heights_m, "heights_m", row.height_m)
    overhangs = _steps(overhangs_m, "overhangs_m", row.overhang_m)
    tilts = _steps(tilts_deg, "tilts_deg", row.tilt_deg)
    if spacings_m is None:
        spacings = list(np.arange(10.0, 5.0 * max(heights) + 0.5, 1.0))
    else:
        spacings = sorted(_steps(spacings_m, "spacings_m", row.spacing_m))
    if any(s <= 0 for s in spacings):
        raise InputError(f"spacings_m must be > 0, found {spacings}")
    combos = list(itertools.product(heights, overhangs, tilts))
    total = len(combos) * len(spacings)
    if total > MAX_EVALUATIONS:
        raise InputError(f"{total} road calculations, above MAX_EVALUATIONS = {MAX_EVALUATIONS} "
                         "(luxkit.road.optimiser): use fewer steps or raise it")
    done = 0
    rows = []
    classes_checked: tuple[str, ...] = ()
    for h, o, t in combos:
        verdicts = []
        for s in spacings:
            res = calculate(road.with_row(0, spacing_m=s, height_m=h, overhang_m=o, tilt_deg=t))
            verdicts.append((s, res))
            classes_checked = tuple(c.target for c in res.compliance)
            done += 1
            if progress is not None:
                progress(done, total)
        passing = [k for k, (_, res) in enumerate(verdicts)
                   if all(c.meets for c in res.compliance)]
        if passing:
            k = passing[-1]
            best_s, best_res = verdicts[k]
            nxt = verdicts[k + 1] if k + 1 < len(verdicts) else None
            rows.append(SpacingRow(h, o, t, best_s, _figures(best_res),
                                   None if nxt is None else nxt[0],
                                   None if nxt is None else _failure(nxt[1].compliance)))
        else:
            first = verdicts[0]
            rows.append(SpacingRow(h, o, t, None, None, first[0], _failure(first[1].compliance)))
    return SpacingTable(classes_checked, tuple(spacings), tuple(rows))
