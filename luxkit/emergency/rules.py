"""The rule sets as data: EN 1838:2013, EN 1838:2024 and NFPA 101, each limit with its clause.

A :class:`RuleSet` lists :class:`Criterion` rows (the target kind, the figure of the
calculation it reads, ``>=`` or ``<=``, the limit, the clause) and the glare table
(:data:`EN1838_GLARE_CD`). :func:`rule_set` looks one up by key (:data:`RULE_SETS`),
naming the valid keys when it is not there.

What each limit was checked against (``source`` of every criterion):

- EN 1838:2013 4.2.1, 4.2.2, 4.2.5, 4.2.6, 4.3.1: the clause texts in BSI's contents
  listing of BS EN 1838:2013 (asmedoc.com product page); 4.3.2 (40:1), 4.4.1-4.4.2
  (10 % and 15 lx, 10:1) and the 0.5 m border: AWEX's planning pages (awex.eu, "open area
  illumination", "high risk task areas"), whose wording follows the standard; the clause
  numbers 4.3.2, 4.4.1, 4.4.2 follow the numbering of 4.2.x in the listing (not seen).
- 4.1.2 h) and i) (5 lx vertical at first-aid points, fire-fighting equipment and call
  points; "near" = within 2 m horizontally): the German text of the clause as quoted by
  Glamox ("Hervorzuhebende Stellen"). AWEX still writes "5 lx on the floor" (the 1999
  wording).
- EN 1838:2024 (the route rule): 1 lx over the central zone of the route, an edge strip of
  W/4 per side left out for routes up to 2 m and 0.5 m for wider ones: Liteplan's and
  Lixit's notes on the revision; the clause number was not seen (cited as "4.2, 2024").
  The other 2024 limits are taken as unchanged from 2013 [not checked].
- The glare table (Table 1, clause 4.2.3 / 4.3.3 / 4.4.3): NOT checked against a source
  (no public copy was found); the values are the project's notes (docs/wave3.md), the
  high-risk column twice the route column.
- NFPA 101 7.9.2.1.1-7.9.2.1.3 (1.5 h; initially an average of 1 fc = 10.8 lx and 0.1 fc
  = 1.1 lx at any point along the path of egress at floor level; at the end 0.6 fc = 6.5
  lx and 0.06 fc = 0.65 lx; max/min <= 40): the clause text as Signify (Bodine) quotes it.

References
----------
EN 1838:2013, Lighting applications - Emergency lighting (= ISO 30061:2007 / CIE S 020).
EN 1838:2024 (revision). NFPA 101, Life Safety Code, 7.9.2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError

__all__ = ["Criterion", "RuleSet", "RULE_SETS", "rule_set", "EN1838_GLARE_CD", "glare_limit_cd",
           "MIN_MOUNTING_HEIGHT_M", "ROUTE_STRIP_MAX_M", "found_text"]

#: EN 1838:2013 4.1.1: emergency luminaires at least 2 m above the floor (a recommendation:
#: AWEX, "placement of emergency escape luminaires").
MIN_MOUNTING_HEIGHT_M = 2.0

#: EN 1838:2013 4.2.1: the rule is for routes up to 2 m wide; wider ones are checked as
#: strips of at most this width (or as open areas).
ROUTE_STRIP_MAX_M = 2.0

#: EN 1838 Table 1 (disability glare): ``(height from m, route/open-area cd, high-risk cd)``,
#: each row from its height up to the next. NOT checked against the standard (see the
#: module docstring).
EN1838_GLARE_CD = (
    (0.0, 500.0, 1000.0),
    (2.5, 900.0, 1800.0),
    (3.0, 1600.0, 3200.0),
    (3.5, 2500.0, 5000.0),
    (4.0, 3500.0, 7000.0),
    (4.5, 5000.0, 10000.0),
)

_GLARE_SOURCE = "not checked: the project's notes (docs/wave3.md); no public copy found"
_BSI = "BSI contents listing of BS EN 1838:2013 (clause text)"
_AWEX = "AWEX planning pages (awex.eu), wording of the standard"
_GLAMOX = "Glamox, the clause quoted (German)"
_EN2024 = "Liteplan and Lixit notes on the 2024 revision"
_SIGNIFY = "Signify (Bodine) quoting NFPA 101 7.9.2.1-7.9.2.1.3"


@dataclass(frozen=True)
class Criterion:
    """One limit: ``figure`` of a ``target`` kind ("route", "open_area", "high_risk",
    "safety_point") compared (``op``) with ``limit``.

    ``task_fraction`` (high-risk areas): the limit is ``max(limit, task_fraction *
    task_illuminance)``. Figures ending ``_end_lx`` are those at the end of the rated
    duration (NFPA 101's declined levels); ``source`` says what the limit was checked
    against.
    """

    target: str
    figure: str
    label: str
    op: str
    limit: float
    clause: str
    source: str
    unit: str = "lx"
    task_fraction: float = 0.0

    def required(self, task_lx: float | None = None) -> float:
        """The limit, for a high-risk area of normal task illuminance ``task_lx``."""
        if self.task_fraction and task_lx is not None:
            return max(self.limit, self.task_fraction * task_lx)
        return self.limit

    def holds(self, value: float, task_lx: float | None = None) -> bool:
        need = self.required(task_lx)
        return bool(value >= need) if self.op == ">=" else bool(value <= need)

    def failure(self, value: float, task_lx: float | None = None) -> str:
        """``label found (op required, clause)``: what a failing value reads."""
        unit = f" {self.unit}" if self.unit else ""
        need = self.required(task_lx)
        return (f"{self.label} {found_text(value, need)}{unit} (required {self.op} "
                f"{need:g}{unit}, {self.clause})")


@dataclass(frozen=True)
class RuleSet:
    """A standard's limits: criteria per target kind, the least duration, the glare table
    (None: no glare limit) and the route's central zone of the edition."""

    key: str
    name: str
    criteria: tuple[Criterion, ...]
    duration_h: float
    duration_clause: str
    glare_table: tuple | None
    glare_clause: str
    #: How the route rule reads the central zone: "band" (2013: the centre line and the
    #: band of half the width), "zone" (2024: the width less an edge strip of
    #: min(W/4, 0.5 m) a side), "path" (NFPA: the centre line of the path of egress).
    route_rule: str
    notes: tuple[str, ...] = ()

    def for_target(self, kind: str) -> tuple[Criterion, ...]:
        return tuple(c for c in self.criteria if c.target == kind)


_EN_COMMON = (
    Criterion("open_area", "min_lx", "Emin on the core area", ">=", 0.5,
              "EN 1838:2013 4.3.1", _BSI),
    Criterion("open_area", "ratio", "Emax/Emin on the core area", "<=", 40.0,
              "EN 1838:2013 4.3.2", _AWEX, unit=""),
    Criterion("high_risk", "min_lx", "Emin on the reference plane", ">=", 15.0,
              "EN 1838:2013 4.4.1", _AWEX, task_fraction=0.10),
    Criterion("high_risk", "ratio", "Emax/Emin on the reference plane", "<=", 10.0,
              "EN 1838:2013 4.4.2", _AWEX, unit=""),
    Criterion("safety_point", "ev_lx", "vertical E at the equipment", ">=", 5.0,
              "EN 1838:2013 4.1.2 h), i)", _GLAMOX),
)

EN1838_2013 = RuleSet(
    "en1838-2013", "EN 1838:2013", (
        Criterion("route", "centre_min_lx", "Emin on the centre line", ">=", 1.0,
                  "EN 1838:2013 4.2.1", _BSI),
        Criterion("route", "band_min_lx", "Emin on the central band (half the width)", ">=",
                  0.5, "EN 1838:2013 4.2.1", _BSI),
        Criterion("route", "centre_ratio", "Emax/Emin on the centre line", "<=", 40.0,
                  "EN 1838:2013 4.2.2", _BSI, unit=""),
        *_EN_COMMON),
    1.0, "EN 1838:2013 4.2.5, 4.3.5", EN1838_GLARE_CD, "EN 1838:2013 4.2.3, Table 1", "band",
    ("Routes wider than 2 m are checked as strips of equal width up to 2 m (4.2.1).",))

EN1838_2024 = RuleSet(
    "en1838-2024", "EN 1838:2024", (
        Criterion("route", "zone_min_lx",
                  "Emin on the central zone (edge strips of min(W/4, 0.5 m) left out)", ">=",
                  1.0, "EN 1838:2024 4.2 (route rule)", _EN2024),
        Criterion("route", "path_ratio", "Emax/Emin on the centre line", "<=", 40.0,
                  "EN 1838:2024 (as 2013 4.2.2) [not checked]", _BSI, unit=""),
        *(Criterion(c.target, c.figure, c.label, c.op, c.limit,
                    c.clause.replace("2013", "2024") + " (as 2013) [not checked]", c.source,
                    c.unit, c.task_fraction) for c in _EN_COMMON)),
    1.0, "EN 1838:2024 (as 2013 4.2.5) [not checked]", EN1838_GLARE_CD,
    "EN 1838:2024 (as 2013 Table 1) [not checked]", "zone",
    ("Only the route rule is known to differ from 2013 (1 lx over the central zone); the "
     "other limits are those of 2013.",))

NFPA_101 = RuleSet(
    "nfpa101", "NFPA 101", (
        Criterion("route", "path_avg_lx", "initial Eavg along the path of egress", ">=", 10.8,
                  "NFPA 101 7.9.2.1.2", _SIGNIFY),
        Criterion("route", "path_min_lx", "initial Emin along the path of egress", ">=", 1.1,
                  "NFPA 101 7.9.2.1.2", _SIGNIFY),
        Criterion("route", "path_avg_end_lx", "Eavg at the end of the duration", ">=", 6.5,
                  "NFPA 101 7.9.2.1.2", _SIGNIFY),
        Criterion("route", "path_min_end_lx", "Emin at the end of the duration", ">=", 0.65,
                  "NFPA 101 7.9.2.1.2", _SIGNIFY),
        Criterion("route", "path_ratio", "Emax/Emin along the path of egress", "<=", 40.0,
                  "NFPA 101 7.9.2.1.3", _SIGNIFY, unit=""),
    ),
    1.5, "NFPA 101 7.9.2.1.1", None, "", "path",
    ("Measured along the path of egress at floor level: luxkit takes the route's centre "
     "line (its points, weighted by length, for the average).",
     "Open areas, high-risk areas and safety points have no NFPA 101 7.9.2 limit."))

#: The rule sets by key.
RULE_SETS = {r.key: r for r in (EN1838_2013, EN1838_2024, NFPA_101)}


def rule_set(key: "str | RuleSet") -> RuleSet:
    """The rule set ``key`` (``"en1838-2013"``, ``"en1838-2024"``, ``"nfpa101"``).

    >>> rule_set("nfpa101").name
    'NFPA 101'
    """
    if isinstance(key, RuleSet):
        return key
    found = RULE_SETS.get(str(key).strip().lower())
    if found is None:
        raise InputError(f"unknown rule set {key!r} (valid: {', '.join(RULE_SETS)})")
    return found


def glare_limit_cd(height_m: float, *, high_risk: bool = False,
                   table: tuple = EN1838_GLARE_CD) -> float:
    """The largest intensity (cd) EN 1838 Table 1 allows for a mounting height (m).

    >>> glare_limit_cd(2.8), glare_limit_cd(2.8, high_risk=True), glare_limit_cd(6.0)
    (900.0, 1800.0, 5000.0)
    """
    limit = table[0]
    for row in table:
        if height_m >= row[0]:
            limit = row
    return float(limit[2] if high_risk else limit[1])


def found_text(value: float, limit: float) -> str:
    """``value`` to 4 significant digits, more when it would read as the limit it misses.

    >>> found_text(0.49996, 0.5), found_text(0.4321, 0.5), found_text(float("inf"), 40.0)
    ('0.49996', '0.4321', 'inf')
    """
    if math.isinf(value):
        return "inf"
    for digits in range(4, 10):
        text = f"{value:.{digits}g}"
        if value == limit or float(text) != limit:
            return text
    return repr(value)
