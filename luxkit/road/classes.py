"""Lighting classes and compliance: EN 13201-2:2015 and ANSI/IES RP-8.

EN 13201-2:2015 (maintained values; fTI at initial values):

- M classes (Table 1, motorised traffic, luminance): ``Lavg`` (cd/m^2, minimum),
  ``Uo`` and ``Ul`` (minimum), ``fTI`` (%, maximum), ``REI`` (minimum);
- C classes (Table 2, conflict areas): ``Eavg`` (lx) and ``Uo`` (minimum);
- P classes (Table 3, pedestrians and low speed): ``Eavg`` and ``Emin`` (lx)
  (the table's optional facial-recognition columns, and its note that Eavg should
  not exceed 1.5 times the class's figure, are not checked);
- HS classes (Table 4): hemispherical ``Ehs_avg`` (lx) and ``Uo_hs`` (minimum);
- SC classes (Table 5): semicylindrical ``Esc_min`` (lx);
- EV classes (Table 6): vertical ``Ev_min`` (lx).

[The figures are the commonly quoted ones; no public copy of EN 13201-2:2015 was
available to check them against. Check before relying on a verdict.]

ANSI/IES RP-8 criteria by roadway class and pedestrian conflict (keys such as
``major/high``, ``collector/low``, ``freeway-a``): the luminance method
(``Lavg`` minimum, ``Lavg/Lmin`` and ``Lmax/Lmin`` maximum, ``Lv,max/Lavg``
maximum) and the illuminance method (``Eavg`` minimum by pavement class R1, R2/R3,
R4; ``Eavg/Emin`` and ``Lv,max/Lavg`` maximum). [The figures are RP-8-00's
Tables 2 and 3 as commonly quoted; RP-8-18 revised some of them. Check against the
edition in force.]

A design meets a class when every criterion holds (:func:`check`); the verdict
names the first criterion that fails, in the table's order, and :func:`best_class`
the best class of the family that the same figures meet.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Criterion", "CriterionResult", "Compliance", "EN13201_CLASSES", "RP8_LUMINANCE",
           "RP8_ILLUMINANCE", "criteria", "check", "best_class", "family", "FAMILIES",
           "rp8_keys"]

#: What each figure is, its unit and whether the class gives a minimum ("min") or a
#: maximum ("max").
FIGURES = {
    "Lavg": ("cd/m²", "min"), "Uo": ("", "min"), "Ul": ("", "min"), "fTI": ("%", "max"),
    "REI": ("", "min"), "Eavg": ("lx", "min"), "Emin": ("lx", "min"),
    "Ehs_avg": ("lx", "min"), "Uo_hs": ("", "min"), "Esc_min": ("lx", "min"),
    "Ev_min": ("lx", "min"), "Lavg/Lmin": ("", "max"), "Lmax/Lmin": ("", "max"),
    "Lv,max/Lavg": ("", "max"), "Eavg/Emin": ("", "max"),
}


def _table(names, columns, rows) -> dict[str, dict[str, float]]:
    return {n: dict(zip(columns, r)) for n, r in zip(names, rows)}


#: EN 13201-2:2015 Tables 1-6, by class name.
EN13201_CLASSES: dict[str, dict[str, float]] = {
    **_table([f"M{k}" for k in range(1, 7)], ("Lavg", "Uo", "Ul", "fTI", "REI"),
             [(2.0, 0.40, 0.70, 10, 0.35), (1.5, 0.40, 0.70, 10, 0.35),
              (1.0, 0.40, 0.60, 15, 0.30), (0.75, 0.40, 0.60, 15, 0.30),
              (0.50, 0.35, 0.40, 15, 0.30), (0.30, 0.35, 0.40, 20, 0.30)]),
    **_table([f"C{k}" for k in range(0, 6)], ("Eavg", "Uo"),
             [(50, 0.40), (30, 0.40), (20, 0.40), (15, 0.40), (10, 0.40), (7.5, 0.40)]),
    **_table([f"P{k}" for k in range(1, 7)], ("Eavg", "Emin"),
             [(15, 3.0), (10, 2.0), (7.5, 1.5), (5.0, 1.0), (3.0, 0.6), (2.0, 0.4)]),
    **_table([f"HS{k}" for k in range(1, 4)], ("Ehs_avg", "Uo_hs"),
             [(5.0, 0.15), (2.5, 0.15), (1.0, 0.15)]),
    **_table([f"SC{k}" for k in range(1, 10)], ("Esc_min",),
             [(10,), (7.5,), (5.0,), (3.0,), (2.0,), (1.5,), (1.0,), (0.75,), (0.5,)]),
    **_table([f"EV{k}" for k in range(1, 7)], ("Ev_min",),
             [(50,), (30,), (10,), (7.5,), (5.0,), (0.5,)]),
}

_RP8_ROADS = ["freeway-a", "freeway-b"] + [f"{r}/{c}" for r in ("expressway", "major",
                                                                 "collector", "local")
                                           for c in ("high", "medium", "low")]
#: RP-8 luminance method: Lavg (cd/m^2), Lavg/Lmin, Lmax/Lmin, Lv,max/Lavg.
RP8_LUMINANCE: dict[str, dict[str, float]] = _table(
    _RP8_ROADS, ("Lavg", "Lavg/Lmin", "Lmax/Lmin", "Lv,max/Lavg"),
    [(0.6, 3.5, 6.0, 0.3), (0.4, 3.5, 6.0, 0.3),
     (1.0, 3.0, 5.0, 0.3), (0.8, 3.0, 5.0, 0.3), (0.6, 3.5, 6.0, 0.3),
     (1.2, 3.0, 5.0, 0.3), (0.9, 3.0, 5.0, 0.3), (0.6, 3.5, 6.0, 0.3),
     (0.8, 3.0, 5.0, 0.4), (0.6, 3.5, 6.0, 0.4), (0.4, 4.0, 8.0, 0.4),
     (0.6, 6.0, 10.0, 0.4), (0.5, 6.0, 10.0, 0.4), (0.3, 6.0, 10.0, 0.4)])
#: RP-8 illuminance method: Eavg (lx) for R1, R2/R3, R4; Eavg/Emin; Lv,max/Lavg.
RP8_ILLUMINANCE: dict[str, dict[str, float]] = _table(
    _RP8_ROADS, ("R1", "R2", "R4", "Eavg/Emin", "Lv,max/Lavg"),
    [(6, 9, 8, 3.0, 0.3), (4, 6, 5, 3.0, 0.3),
     (10, 14, 13, 3.0, 0.3), (8, 12, 10, 3.0, 0.3), (6, 9, 8, 3.0, 0.3),
     (12, 17, 15, 3.0, 0.3), (9, 13, 11, 3.0, 0.3), (6, 9, 8, 3.0, 0.3),
     (8, 12, 10, 4.0, 0.4), (6, 9, 8, 4.0, 0.4), (4, 6, 5, 4.0, 0.4),
     (6, 9, 8, 6.0, 0.4), (5, 7, 6, 6.0, 0.4), (3, 4, 4, 6.0, 0.4)])

#: The EN 13201-2 families, in the order their classes are listed (best first).
FAMILIES = ("M", "C", "P", "HS", "SC", "EV")


def rp8_keys() -> tuple[str, ...]:
    """The RP-8 criteria keys (roadway class / pedestrian conflict)."""
    return tuple(_RP8_ROADS)


def family(name: str) -> str:
    """The EN 13201-2 family of a class name ("M3" -> "M", "HS2" -> "HS").

    >>> family("HS2"), family("m3")
    ('HS', 'M')
    """
    key = name.upper()
    for f in sorted(FAMILIES, key=len, reverse=True):
        if key.startswith(f) and key[len(f):].isdigit():
            return f
    raise KeyError(name)


@dataclass(frozen=True)
class Criterion:
    """One requirement: ``figure`` (a key of the achieved figures) at least or at most
    ``limit``."""

    figure: str
    limit: float

    @property
    def unit(self) -> str:
        """The unit of the criterion's figure."""
        return FIGURES[self.figure][0]

    @property
    def sense(self) -> str:
        """``"min"`` (the figure must reach the limit) or ``"max"`` (it must not exceed it)."""
        return FIGURES[self.figure][1]

    def holds(self, value: float | None) -> bool:
        """Whether ``value`` meets the limit (None or NaN: not computable, does not hold)."""
        if value is None or value != value:
            return False
        return value >= self.limit - 1e-12 if self.sense == "min" else value <= self.limit + 1e-12

    def __str__(self) -> str:
        op = ">=" if self.sense == "min" else "<="
        return f"{self.figure} {op} {self.limit:g}{' ' + self.unit if self.unit else ''}"


def criteria(name: str, *, pavement: str = "R3") -> tuple[Criterion, ...]:
    """The criteria of an EN 13201-2 class or an RP-8 key (``rp8:KEY`` or ``rp8-e:KEY`` for
    the luminance / illuminance method; ``pavement`` picks RP-8's Eavg column).

    >>> [str(c) for c in criteria("P4")]
    ['Eavg >= 5 lx', 'Emin >= 1 lx']
    >>> [str(c) for c in criteria("rp8-e:local/low", pavement="R4")][0]
    'Eavg >= 4 lx'
    """
    if name.startswith("rp8:") or name.startswith("rp8-e:"):
        key = name.split(":", 1)[1].lower()
        if name.startswith("rp8:"):
            table = RP8_LUMINANCE
        else:
            table = RP8_ILLUMINANCE
        if key not in table:
            raise KeyError(name)
        row = table[key]
        if table is RP8_LUMINANCE:
            return tuple(Criterion(f, v) for f, v in row.items())
        column = {"R1": "R1", "R2": "R2", "R3": "R2", "R4": "R4"}[pavement]
        return (Criterion("Eavg", row[column]), Criterion("Eavg/Emin", row["Eavg/Emin"]),
                Criterion("Lv,max/Lavg", row["Lv,max/Lavg"]))
    row = EN13201_CLASSES[name.upper()]
    return tuple(Criterion(f, v) for f, v in row.items())


@dataclass(frozen=True)
class CriterionResult:
    """One criterion checked: the criterion, the value achieved (None: not computable) and whether it holds."""
    criterion: Criterion
    achieved: float | None
    holds: bool

    def as_dict(self) -> dict:
        """The result as a JSON-ready dict: figure, limit, sense, unit, achieved, verdict."""
        return {"figure": self.criterion.figure, "required": self.criterion.limit,
                "sense": self.criterion.sense, "unit": self.criterion.unit,
                "achieved": self.achieved, "holds": self.holds}


@dataclass(frozen=True)
class Compliance:
    """The verdict on one class: each criterion, whether all hold, the first that fails,
    and the best class of the family the same figures meet (None if none)."""

    target: str
    area: str
    results: tuple[CriterionResult, ...]
    best: str | None

    @property
    def meets(self) -> bool:
        """Whether every criterion of the class holds."""
        return all(r.holds for r in self.results)

    @property
    def first_failure(self) -> CriterionResult | None:
        """The first criterion that fails (None: all hold)."""
        return next((r for r in self.results if not r.holds), None)

    def summary(self) -> str:
        """One line: ``M3: met`` or ``M3: not met (first failing: Uo >= 0.4, found 0.31)``."""
        if self.meets:
            text = f"{self.target}: met"
        else:
            f = self.first_failure
            assert f is not None
            got = "none" if f.achieved is None else f"{f.achieved:.3g}"
            text = f"{self.target}: not met (first failing: {f.criterion}, found {got})"
        if not self.target.startswith("rp8"):
            text += f"; best class met: {self.best or 'none'}"
        return text

    def as_dict(self) -> dict:
        """The verdict as a JSON-ready dict: class, area, whether it is met, the first failure."""
        f = self.first_failure
        return {"class": self.target, "area": self.area, "meets": self.meets,
                "first_failure": None if f is None else f.criterion.figure,
                "best_class_met": self.best, "criteria": [r.as_dict() for r in self.results]}


def best_class(fam: str, achieved: dict, *, pavement: str = "R3") -> str | None:
    """The best (lowest-numbered) class of EN 13201-2 family ``fam`` that ``achieved`` meets."""
    names = [n for n in EN13201_CLASSES if family(n) == fam]
    for n in names:  # listed best first
        if all(c.holds(achieved.get(c.figure)) for c in criteria(n, pavement=pavement)):
            return n
    return None


def check(target: str, achieved: dict, *, area: str = "", pavement: str = "R3") -> Compliance:
    """The :class:`Compliance` of figures ``achieved`` (figure -> value) with a class.

    >>> c = check("M3", {"Lavg": 1.1, "Uo": 0.45, "Ul": 0.5, "fTI": 9, "REI": 0.6})
    >>> c.meets, str(c.first_failure.criterion), c.best
    (False, 'Ul >= 0.6', 'M5')
    """
    crits = criteria(target, pavement=pavement)
    results = tuple(CriterionResult(c, achieved.get(c.figure), c.holds(achieved.get(c.figure)))
                    for c in crits)
    best = None
    if not target.startswith("rp8"):
        best = best_class(family(target), achieved, pavement=pavement)
    return Compliance(target, area, results, best)
