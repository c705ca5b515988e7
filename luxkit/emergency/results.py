"""The verdicts: each rule set's criteria on the calculated figures, the glare check per
luminaire and the rated durations; :func:`check` runs the whole emergency assessment.

An :class:`Assessment` is one rule set's verdict (the result names the edition used):
a :class:`Check` per criterion and target, a :class:`~luxkit.emergency.glare.GlareCheck`
per luminaire (EN 1838 only; NFPA 101 7.9.2 sets no glare limit) and a
:class:`DurationCheck` per luminaire. :class:`EmergencyResult` holds the calculation and
one assessment per rule set asked.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any

from ..errors import LuxkitWarning
from ..jsonable import json_ready
from .calculation import EmergencyCalculation, TargetResult, calculate
from .glare import GlareCheck, glare_check
from .parse import EmergencyPlan
from .rules import MIN_MOUNTING_HEIGHT_M, Criterion, RuleSet, rule_set

__all__ = ["Check", "DurationCheck", "Assessment", "EmergencyResult", "assess", "check"]


@dataclass(frozen=True)
class Check:
    """One criterion on one target: what is required and what was found."""

    target: str
    kind: str
    criterion: Criterion
    required: float
    found: float
    passed: bool
    task_lx: float | None = None

    def as_dict(self) -> dict:
        c = self.criterion
        return {"target": self.target, "kind": self.kind, "criterion": c.label,
                "figure": c.figure, "op": c.op, "required": self.required,
                "found": self.found, "unit": c.unit, "clause": c.clause, "source": c.source,
                "passed": self.passed}


@dataclass(frozen=True)
class DurationCheck:
    """A luminaire's rated duration against the duration required (None: not given)."""

    luminaire: str
    rated_h: float | None
    required_h: float
    clause: str

    @property
    def passed(self) -> bool | None:
        return None if self.rated_h is None else self.rated_h >= self.required_h

    def as_dict(self) -> dict:
        return {"luminaire": self.luminaire, "rated_h": self.rated_h,
                "required_h": self.required_h, "clause": self.clause, "passed": self.passed}


@dataclass(frozen=True)
class Assessment:
    """One rule set's verdict on the calculation."""

    rules: RuleSet
    checks: tuple[Check, ...]
    glare: tuple[GlareCheck, ...]
    durations: tuple[DurationCheck, ...]

    @property
    def passed(self) -> bool:
        return (all(c.passed for c in self.checks) and all(g.passed for g in self.glare)
                and all(d.passed is not False for d in self.durations))

    def failures(self) -> list[str]:
        """One line per failed criterion, glare limit or duration."""
        out = [f"{c.target}: {c.criterion.failure(c.found, c.task_lx)}"
               for c in self.checks if not c.passed]
        out += [f"{g.luminaire}: {g.max_cd:.0f} cd at {g.at_polar_deg:g} deg from the downward "
                f"vertical, above {g.limit_cd:g} cd for {g.mounting_height_m:.2f} m "
                f"({self.rules.glare_clause})" for g in self.glare if not g.passed]
        out += [f"{d.luminaire}: rated {d.rated_h:g} h, below {d.required_h:g} h ({d.clause})"
                for d in self.durations if d.passed is False]
        return out

    def summary(self) -> str:
        n = len(self.failures())
        return f"{self.rules.name}: " + ("PASS" if self.passed else f"FAIL ({n} failing)")

    def as_dict(self) -> dict:
        return {"rules": self.rules.key, "edition": self.rules.name, "passed": self.passed,
                "checks": [c.as_dict() for c in self.checks],
                "glare": [g.as_dict() for g in self.glare],
                "durations": [d.as_dict() for d in self.durations],
                "failures": self.failures(), "notes": list(self.rules.notes)}


@dataclass(eq=False)
class EmergencyResult:
    """The calculation and one :class:`Assessment` per rule set."""

    calculation: EmergencyCalculation
    assessments: tuple[Assessment, ...]
    warnings: list[str] = field(default_factory=list)

    @property
    def plan(self) -> EmergencyPlan:
        return self.calculation.plan

    @property
    def targets(self) -> list[TargetResult]:
        return self.calculation.targets

    @property
    def passed(self) -> bool:
        return all(a.passed for a in self.assessments)

    def target_passed(self, name: str, kind: str, assessment: Assessment) -> bool | None:
        """True / False for a target under one rule set; None when it sets no limit there."""
        mine = [c for c in assessment.checks if c.target == name and c.kind == kind]
        return None if not mine else all(c.passed for c in mine)

    def as_dict(self) -> dict:
        return json_ready({
            "source": self.plan.scene.source, "passed": self.passed,
            "rules": [a.rules.key for a in self.assessments],
            "targets": [t.as_dict() for t in self.targets],
            "assessments": [a.as_dict() for a in self.assessments],
            "luminaires": [e.as_dict() for e in self.plan.luminaires],
            "shadows": self.calculation.shadows, "notes": list(self.calculation.notes),
            "warnings": list(self.warnings)})


def _checks(calc: EmergencyCalculation, rules: RuleSet) -> list[Check]:
    out = []
    for t in calc.targets:
        task = t.figures.get("task_lx")
        for c in rules.for_target(t.kind):
            found = float(t.figures[c.figure])
            out.append(Check(t.name, t.kind, c, c.required(task), found, c.holds(found, task),
                             task))
    return out


def _served(plan: EmergencyPlan, xy) -> tuple[object, str] | None:
    """The route or area nearest in plan to ``xy`` (the one a luminaire serves)."""
    found: list[tuple[float, Any, str]] = [(r.distance_m(xy), r, "route") for r in plan.routes]
    found += [(a.distance_m(xy), a, "open_area") for a in plan.open_areas]
    found += [(a.distance_m(xy), a, "high_risk") for a in plan.high_risk_areas]
    if not found:
        return None
    _, target, kind = min(found, key=lambda f: f[0])
    return target, kind


def _glare(plan: EmergencyPlan, rules: RuleSet) -> list[GlareCheck]:
    if rules.glare_table is None:
        return []
    out = []
    for e in plan.luminaires:
        served = _served(plan, e.luminaire.position)
        if served is None:
            continue
        target, kind = served
        out.append(glare_check(e.luminaire, floor_z_m=target.z_m,  # type: ignore[attr-defined]
                               target=target.name,  # type: ignore[attr-defined]
                               target_kind=kind, level=getattr(target, "level", True),
                               table=rules.glare_table, clause=rules.glare_clause,
                               scale=e.initial_scale))
    return out


def _durations(plan: EmergencyPlan, rules: RuleSet) -> list[DurationCheck]:
    need = max(rules.duration_h, plan.duration_h or 0.0)
    clause = rules.duration_clause if need == rules.duration_h else \
        "[emergency] duration_h of the scene file"
    return [DurationCheck(e.name, e.rated_duration_h, need, clause) for e in plan.luminaires]


def assess(calc: EmergencyCalculation, rules: "str | RuleSet") -> Assessment:
    """One rule set's verdict on ``calc``."""
    rs = rule_set(rules)
    return Assessment(rs, tuple(_checks(calc, rs)), tuple(_glare(calc.plan, rs)),
                      tuple(_durations(calc.plan, rs)))


def _warnings(plan: EmergencyPlan, assessments) -> list[str]:
    out: list[str] = []
    lums = plan.luminaires
    no_hours = [e.name for e in lums if e.rated_duration_h is None]
    if no_hours:
        out.append(f"rated_duration_h not given for {len(no_hours)} emergency luminaire(s) "
                   f"({', '.join(no_hours[:3])}{', ...' if len(no_hours) > 3 else ''}): "
                   "their duration is not checked")
    keys = {a.rules.key for a in assessments}
    if "nfpa101" in keys and plan.routes:
        no_end = [e.name for e in lums if e.end_factor is None]
        if no_end:
            out.append(f"end_of_duration_factor not given for {len(no_end)} emergency "
                       "luminaire(s): NFPA 101's end-of-duration levels take their light as "
                       "at the start")
    if keys & {"en1838-2013", "en1838-2024"}:
        for g in next(a.glare for a in assessments if a.rules.glare_table is not None):
            if g.low_mounting:
                out.append(f"{g.luminaire}: mounted {g.mounting_height_m:.2f} m above the "
                           f"floor of {g.target!r}, below {MIN_MOUNTING_HEIGHT_M:g} m "
                           "(EN 1838:2013 4.1.1)")
    return out


def check(plan: EmergencyPlan, rules=None, *, shadows: bool = True) -> EmergencyResult:
    """Calculate ``plan`` and assess it by each rule set (default: the scene file's
    ``[emergency] rules``, else EN 1838:2013 and 2024). Every warning is also issued as a
    :class:`~luxkit.LuxkitWarning`.

    >>> from luxkit.emergency import load_emergency
    >>> result = check(load_emergency("corridor.toml"), ["nfpa101"])   # doctest: +SKIP
    """
    keys = plan.rules if rules is None else ([rules] if isinstance(rules, str) else rules)
    sets = list(dict.fromkeys(rule_set(k) for k in keys))
    calc = calculate(plan, shadows=shadows)
    assessments = tuple(assess(calc, r) for r in sets)
    notes = _warnings(plan, assessments)
    for note in notes:
        warnings.warn(note, LuxkitWarning, stacklevel=2)
    return EmergencyResult(calc, assessments, notes)
