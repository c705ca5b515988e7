"""Emergency lighting: escape routes, open areas, high-risk task areas and safety points per
EN 1838:2013, EN 1838:2024 and NFPA 101, and the spacing tables manufacturers publish.

- :mod:`~luxkit.emergency.targets`: routes (centre line through the bends, the central
  band and zone), areas (the core without its border) and points, and their points;
- :mod:`~luxkit.emergency.rules`: the rule sets as data, every limit with its clause and
  what it was checked against;
- :mod:`~luxkit.emergency.luminaires`: the luminaires in emergency mode (an
  ``emergency_file``, an emergency ballast lumen factor, a GLDF's emergency emitters);
- :mod:`~luxkit.emergency.parse`: the scene file's emergency tables (a
  :class:`~luxkit.scene.ParseHook`) and :func:`load_emergency`;
- :mod:`~luxkit.emergency.calculation`: direct light only, shadows, the figures;
- :mod:`~luxkit.emergency.glare`: the largest intensity in the 60-90 deg zone against
  EN 1838 Table 1 for the mounting height;
- :mod:`~luxkit.emergency.results`: the verdict per rule set (:func:`check`);
- :mod:`~luxkit.emergency.spacing`: spacing tables (:func:`spacing_table`);
- :mod:`luxkit.emergency.plan` (the plan picture) and :mod:`luxkit.emergency.report` (the
  report section) draw, and are imported on their own.

>>> from luxkit.emergency import load_emergency, check   # doctest: +SKIP
>>> check(load_emergency("corridor.toml")).passed          # doctest: +SKIP
"""

from __future__ import annotations

from .calculation import EmergencyCalculation, TargetResult, calculate
from .glare import GlareCheck, glare_check, zone_max_intensity
from .luminaires import EmergencyLuminaire
from .parse import (DEFAULT_RULES, EMERGENCY_HOOK, EmergencyPlan, load_emergency,
                    parse_emergency, plan_problem)
from .results import Assessment, Check, DurationCheck, EmergencyResult, assess, check
from .rules import EN1838_GLARE_CD, RULE_SETS, Criterion, RuleSet, glare_limit_cd, rule_set
from .spacing import SPACING_CASES, SpacingRow, SpacingTable, spacing_table
from .targets import EscapeRoute, HighRiskArea, OpenArea, SafetyPoint

__all__ = ["load_emergency", "parse_emergency", "plan_problem", "EmergencyPlan", "EMERGENCY_HOOK",
           "DEFAULT_RULES", "calculate", "EmergencyCalculation", "TargetResult", "check",
           "assess", "EmergencyResult", "Assessment", "Check", "DurationCheck", "GlareCheck",
           "glare_check", "zone_max_intensity", "EmergencyLuminaire", "RULE_SETS", "RuleSet",
           "Criterion", "rule_set", "glare_limit_cd", "EN1838_GLARE_CD", "spacing_table",
           "SpacingTable", "SpacingRow", "SPACING_CASES", "EscapeRoute", "OpenArea",
           "HighRiskArea", "SafetyPoint"]
