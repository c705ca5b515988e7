"""The emergency tables of a scene file, read through the scene's :class:`ParseHook`.

:data:`EMERGENCY_HOOK` hands the scene parser the tables below; :func:`load_emergency`
loads a scene file with it and returns the :class:`EmergencyPlan`::

    [emergency]                 # optional
    rules = ["en1838-2013", "en1838-2024"]   # the rule sets checked (RULE_SETS); default
                                # both EN 1838 editions
    duration_h = 3              # the duration the building's rules ask (h); default the
                                # rule set's own (EN 1838: 1 h, NFPA 101: 1.5 h)

    [[escape_route]]
    name = "corridor"
    points = [[0.5, 1.0], [20.0, 1.0], [20.0, 12.0]]   # centre line on the floor (m)
    width = 2.0                 # m
    z = 0.0                     # optional: the floor level (m)
    level = true                # optional: false for stairs and ramps
    step = 0.1                  # optional: spacing of the points (m)

    [[open_area]]
    name = "hall"
    polygon = [[0, 0], [12, 0], [12, 8], [0, 8]]
    border = 0.5                # optional (default 0.5 m, EN 1838:2013 4.3.1)
    spacing = 0.25              # optional grid spacing (m); z optional

    [[high_risk_area]]
    name = "lathe"
    polygon = [[2, 2], [4, 2], [4, 3], [2, 3]]
    task_illuminance = 500      # lx: the normal maintained illuminance of the task
    z = 0.85                    # optional: the reference plane (m, default 0)

    [[safety_point]]
    name = "extinguisher 1"
    position = [6.0, 0.0, 1.2]  # on the equipment's face
    facing = [0, 1, 0]          # the horizontal direction its face looks
    kind = "fire-fighting"      # optional: "first aid", "call point", ...

and in ``[[luminaire]]`` tables the keys of :mod:`luxkit.emergency.luminaires`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from ..scene import ParseHook, ResourceLimits, Scene, load_scene, parse_scene
from .luminaires import LUMINAIRE_KEYS, EmergencyLuminaire, emergency_luminaires
from .rules import RULE_SETS, rule_set
from .targets import (AREA_STEP_M, OPEN_AREA_BORDER_M, ROUTE_STEP_M, EscapeRoute, HighRiskArea,
                      OpenArea, SafetyPoint)

__all__ = ["EmergencyPlan", "EMERGENCY_HOOK", "load_emergency", "parse_emergency", "plan_problem",
           "DEFAULT_RULES"]

#: The rule sets checked when neither the scene file nor the caller names any.
DEFAULT_RULES = ("en1838-2013", "en1838-2024")

_ROUTE_KEYS = {"name", "points", "width", "z", "level", "step"}
_AREA_KEYS = {"name", "polygon", "z", "border", "spacing"}
_RISK_KEYS = _AREA_KEYS | {"task_illuminance"}
_POINT_KEYS = {"name", "position", "facing", "kind"}
_SETTINGS_KEYS = {"rules", "duration_h"}


@dataclass(eq=False)
class EmergencyPlan:
    """The emergency content of a scene: its emergency luminaires and what they must
    light, and the rule sets and duration asked."""

    scene: Scene
    luminaires: tuple[EmergencyLuminaire, ...]
    routes: tuple[EscapeRoute, ...] = ()
    open_areas: tuple[OpenArea, ...] = ()
    high_risk_areas: tuple[HighRiskArea, ...] = ()
    safety_points: tuple[SafetyPoint, ...] = ()
    rules: tuple[str, ...] = DEFAULT_RULES
    duration_h: float | None = None

    @property
    def targets(self) -> tuple:
        """Every target: the routes, open areas, high-risk areas and safety points, in that
        order."""
        return (*self.routes, *self.open_areas, *self.high_risk_areas, *self.safety_points)

    def as_dict(self) -> dict:
        """The plan as a JSON-ready dict: source, rule sets, duration, luminaires, targets."""
        return {"source": self.scene.source, "rules": list(self.rules),
                "duration_h": self.duration_h,
                "luminaires": [e.as_dict() for e in self.luminaires],
                "routes": [r.as_dict() for r in self.routes],
                "open_areas": [a.as_dict() for a in self.open_areas],
                "high_risk_areas": [a.as_dict() for a in self.high_risk_areas],
                "safety_points": [p.as_dict() for p in self.safety_points]}


def _name(reader, where: str, table: dict, default: str) -> str:
    return reader.string(where, "name", table["name"]) if "name" in table else default


def _plan_list(reader, where: str, key: str, value, minimum: int):
    if not isinstance(value, list) or len(value) < minimum:
        raise reader.error(where, f"expected {key!r} as at least {minimum} points [x, y], "
                                  f"found {value!r}")
    return [reader.numbers(where, f"{key}[{k}]", p, 2) for k, p in enumerate(value)]


def _built(reader, where: str, make):
    """``make()``, its InputError named after the table (once)."""
    try:
        return make()
    except InputError as exc:
        if str(exc).startswith(reader.source):
            raise
        raise reader.error(where, str(exc)) from None


def _route(reader, where: str, t: dict, k: int) -> EscapeRoute:
    reader.keys(where, t, _ROUTE_KEYS, ("points", "width"))
    level = t.get("level", True)
    if not isinstance(level, bool):
        raise reader.error(where, f"expected 'level' as true or false, found {level!r}")
    pts = _plan_list(reader, where, "points", t["points"], 2)
    return _built(reader, where, lambda: EscapeRoute(
        _name(reader, where, t, f"route {k}"), pts,
        reader.number(where, "width", t["width"], positive=True),
        reader.number(where, "z", t.get("z", 0.0)), level,
        reader.number(where, "step", t.get("step", ROUTE_STEP_M), positive=True)))


def _area(reader, where: str, t: dict, k: int, cls, border: float):
    risk = cls is HighRiskArea
    reader.keys(where, t, _RISK_KEYS if risk else _AREA_KEYS,
                ("polygon", "task_illuminance") if risk else ("polygon",))
    poly = _plan_list(reader, where, "polygon", t["polygon"], 3)
    args = dict(z_m=reader.number(where, "z", t.get("z", 0.0)),
                border_m=reader.number(where, "border", t.get("border", border), low=0.0),
                step_m=reader.number(where, "spacing", t.get("spacing", AREA_STEP_M),
                                     positive=True))
    if risk:
        args["task_lx"] = reader.number(where, "task_illuminance", t["task_illuminance"],
                                        positive=True)
    default = f"{'high-risk area' if risk else 'open area'} {k}"
    return _built(reader, where, lambda: cls(_name(reader, where, t, default), poly, **args))


def _point(reader, where: str, t: dict, k: int) -> SafetyPoint:
    reader.keys(where, t, _POINT_KEYS, ("position", "facing"))
    kind = reader.string(where, "kind", t["kind"]) if "kind" in t else "safety equipment"
    return _built(reader, where, lambda: SafetyPoint(
        _name(reader, where, t, f"safety point {k}"),
        reader.numbers(where, "position", t["position"]),
        reader.numbers(where, "facing", t["facing"]), kind))


def _settings(reader, value) -> tuple[tuple[str, ...], float | None]:
    where = "[emergency]"
    reader.keys(where, value, _SETTINGS_KEYS)
    rules = value.get("rules", list(DEFAULT_RULES))
    rules = [rules] if isinstance(rules, str) else rules
    if not isinstance(rules, list) or not rules or not all(isinstance(r, str) for r in rules):
        raise reader.error(where, f"expected 'rules' as a rule set or a list of them "
                                  f"({', '.join(RULE_SETS)}), found {rules!r}")
    for r in rules:
        if r.strip().lower() not in RULE_SETS:
            raise reader.error(where, f"unknown rule set {r!r} (valid: {', '.join(RULE_SETS)})")
    hours = value.get("duration_h")
    if hours is not None:
        hours = reader.number(where, "duration_h", hours, positive=True)
    return tuple(dict.fromkeys(rule_set(r).key for r in rules)), hours


def _where(table: str, k: int) -> str:
    return f"[[{table}]] #{k}"


def _read(reader, values: dict, luminaires: list, scene: Scene) -> None:
    """The hook: every emergency table of the scene into ``scene.extensions['emergency']``."""
    lums = []
    for where, table, entry in luminaires:
        lums.extend(emergency_luminaires(reader, where, table, entry))
    routes = [_route(reader, _where("escape_route", k), t, k) for k, t in
              enumerate(reader.tables(values, "escape_route"), 1)]
    opens = [_area(reader, _where("open_area", k), t, k, OpenArea, OPEN_AREA_BORDER_M)
             for k, t in enumerate(reader.tables(values, "open_area"), 1)]
    risks = [_area(reader, _where("high_risk_area", k), t, k, HighRiskArea, 0.0)
             for k, t in enumerate(reader.tables(values, "high_risk_area"), 1)]
    points = [_point(reader, _where("safety_point", k), t, k) for k, t in
              enumerate(reader.tables(values, "safety_point"), 1)]
    rules, hours = _settings(reader, values["emergency"]) if "emergency" in values else \
        (DEFAULT_RULES, None)
    scene.extensions["emergency"] = EmergencyPlan(scene, tuple(lums), tuple(routes),
                                                  tuple(opens), tuple(risks), tuple(points),
                                                  rules, hours)


#: The scene parser's hook for the emergency tables.
EMERGENCY_HOOK = ParseHook("emergency", ("emergency", "escape_route", "open_area",
                                         "high_risk_area", "safety_point"),
                           LUMINAIRE_KEYS, _read,
                           {"emergency": frozenset(_SETTINGS_KEYS),
                            "escape_route": frozenset(_ROUTE_KEYS),
                            "open_area": frozenset(_AREA_KEYS),
                            "high_risk_area": frozenset(_RISK_KEYS),
                            "safety_point": frozenset(_POINT_KEYS)})


def plan_problem(plan: EmergencyPlan) -> str | None:
    """Why ``plan`` has nothing to check (no target, or no emergency luminaire), or None."""
    if not plan.targets:
        return ("no [[escape_route]], [[open_area]], [[high_risk_area]] or [[safety_point]]: "
                "nothing to check")
    if not plan.luminaires:
        return ("no emergency luminaire: give a [[luminaire]] emergency = true, "
                "emergency_file or emergency_factor (or a .gldf with emergency emitters)")
    return None


def _plan_of(scene: Scene) -> EmergencyPlan:
    plan = scene.extensions["emergency"]
    problem = plan_problem(plan)
    if problem is not None:
        raise InputError(f"{scene.source}: {problem}")
    return plan


def parse_emergency(text: str, *, source: str = "<scene>", base_dir: str | Path = ".",
                    reader=None, allow_paths=None,
                    limits: ResourceLimits | None = None) -> EmergencyPlan:
    """:func:`luxkit.scene.parse_scene` with the emergency tables: the
    :class:`EmergencyPlan` (its ``scene`` the scene)."""
    return _plan_of(parse_scene(text, source=source, base_dir=base_dir, reader=reader,
                                allow_paths=allow_paths, limits=limits,
                                hooks=(EMERGENCY_HOOK,)))


def load_emergency(path: str | Path, *, reader=None, allow_paths=None,
                   limits: ResourceLimits | None = None) -> EmergencyPlan:
    """Load a scene file with its emergency tables (:func:`luxkit.scene.load_scene`).

    >>> plan = load_emergency("corridor.toml")     # doctest: +SKIP
    """
    return _plan_of(load_scene(path, reader=reader, allow_paths=allow_paths, limits=limits,
                               hooks=(EMERGENCY_HOOK,)))
