"""The lint rule catalogue: every rule as data, in one place.

Each :class:`Rule` has a code (``IES`` LM-63 rules, ``LDT`` EULUMDAT rules,
``PHO`` rules on the photometry of any format), a severity (``error``: the file
breaks the standard or cannot be right; ``warning``: doubtful; ``info``: worth
knowing), the formats it applies to, a one-line title, a citation (the
standard's clause as luxkit's background notes, shared/docs/standards.md, state
it), the check that looks for it (:mod:`luxkit.edit.checks`) and the safe repair
``luxkit lint --fix`` applies (:mod:`luxkit.edit.fixes`; None: no safe repair).

The list was drawn up from the LM-63 and EULUMDAT rules in luxkit's background
notes and from the ideas of other validators' rule lists (written anew here).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Rule", "RULES", "RULES_BY_CODE", "SEVERITIES", "rule_table"]

#: Severities, most severe first.
SEVERITIES = ("error", "warning", "info")


@dataclass(frozen=True)
class Rule:
    """One lint rule: its code, severity, the formats it applies to, its title, the citation it rests on, the check that runs it and the ``--fix`` repair (None: none)."""
    code: str
    severity: str
    formats: tuple[str, ...]
    title: str
    citation: str
    check: str
    fix: str | None = None

    def as_dict(self) -> dict:
        """The rule as a JSON-ready dict (``luxkit lint --rules --json``)."""
        return {"code": self.code, "severity": self.severity, "formats": list(self.formats),
                "title": self.title, "citation": self.citation, "fix": self.fix}


_IES, _LDT, _ANY = ("ies",), ("ldt",), ("ies", "ldt", "tm33")

RULES: tuple[Rule, ...] = (
    # -- IES LM-63 -------------------------------------------------------------------
    Rule("IES001", "error", _IES, "required keywords present",
         "LM-63-2002/2019: [TEST] [TESTLAB] [ISSUEDATE] [MANUFAC] required; LM-63-1991: "
         "[TEST] [MANUFAC] (standards.md 1.2)", "required_keywords", "rewrite"),
    Rule("IES002", "warning", _IES, "required keywords first and in order",
         "LM-63-2002/2019: the four required keywords come first, in that order "
         "(standards.md 1.2)", "keyword_order", "rewrite"),
    Rule("IES003", "error", _IES, "file generation type is an LM-63-2019 code",
         "LM-63-2019 Table 2: line 11, second value (standards.md 1.10)",
         "file_generation_type", "generation_type"),
    Rule("IES004", "warning", _IES, "line 11 'future use' value is 1",
         "LM-63-1995/2002: line 11, second value reserved, must be 1 (standards.md 1.6)",
         "future_use_value", "rewrite"),
    Rule("IES005", "warning", _IES, "luminous opening shape fits the distribution",
         "LM-63-2002/2019 Table 1: a flat opening (height 0) emits downward only "
         "(standards.md 1.5)", "luminous_shape"),
    Rule("IES006", "warning", _IES, "TILT as the version allows",
         "LM-63-2019: TILT=NONE or TILT=INCLUDE only; TILT=<file> removed (standards.md 1.3)",
         "tilt", "tilt"),
    Rule("IES007", "warning", _IES, "[MORE] follows the keyword line it continues",
         "LM-63-2019: [MORE] continues the keyword line directly before it "
         "(standards.md 1.2)", "more_usage", "rewrite"),
    Rule("IES008", "warning", _IES, "line lengths within the version's limit",
         "LM-63-1986..1995: 80 characters (labels, TILT), 132 after; LM-63-2002: 256 with "
         "CR LF; LM-63-2019: none (standards.md 1.1)", "line_lengths", "rewrite"),
    Rule("IES009", "error", _IES, "angle sets per photometric type and symmetry",
         "LM-63-2002 (Autodesk/LM-63-1991 text): type C vertical 0..90/90..180/0..180, "
         "horizontal from 0 to 0/90/180/360; types A/B -90..90 or 0..90 (standards.md 1.7)",
         "angle_sets", "rewrite"),
    Rule("IES010", "warning", _IES, "keywords in LM-63 form",
         "LM-63-2002: upper case, at most 18 characters; user keywords start with _ "
         "(standards.md 1.2)", "keyword_syntax", "keywords"),
    Rule("IES011", "warning", _IES, "a ballast factor other than 1 is applied",
         "LM-63: the ballast factor multiplies every candela value; apply it once "
         "(standards.md 1.6, 1.11)", "ballast_factor"),
    Rule("IES012", "warning", _IES, "absolute photometry written as -1 lumens per lamp",
         "LM-63-2002: lumens per lamp -1 = absolute photometry (standards.md 1.4)",
         "lumens_per_lamp", "rewrite"),
    # -- EULUMDAT ---------------------------------------------------------------------
    Rule("LDT001", "warning", _LDT, "Isym fits the stored planes and the data",
         "EULUMDAT Isym 0-4 and Mc1..Mc2 (standards.md 2.3)", "isym_planes", "symmetry"),
    Rule("LDT002", "warning", _LDT, "LORL agrees with the intensities' integral",
         "EULUMDAT: luminaire flux = lamp flux x LORL / 100 (standards.md 2.4)",
         "lorl_integral", "lorl"),
    Rule("LDT003", "warning", _LDT, "DFF agrees with the intensities",
         "EULUMDAT: DFF = downward flux / luminaire flux x 100 (standards.md 2.4)",
         "dff_integral", "dff"),
    Rule("LDT004", "warning", _LDT, "lamp sets complete",
         "EULUMDAT lines 26a-26f; absolute photometry: 26a < 0, LORL 100 % "
         "(standards.md 2.1, 2.2)", "lamp_sets", "lamp_sets"),
    Rule("LDT005", "warning", _LDT, "direct ratios present and consistent",
         "EULUMDAT line 27: direct ratios for k = 0.60 .. 5.00, from the distribution "
         "(standards.md 2.1)", "direct_ratios_check", "direct_ratios"),
    Rule("LDT006", "warning", _LDT, "Dg agrees with the gamma angles",
         "EULUMDAT lines 5/7: Dc/Dg the steps, 0 = not equidistant (standards.md 2.1)",
         "steps", "rewrite"),
    Rule("LDT007", "warning", _LDT, "Ityp agrees with Isym",
         "EULUMDAT line 2: Ityp 1 = point source symmetric about the vertical axis "
         "(standards.md 2.1)", "ityp", "ityp"),
    Rule("LDT008", "info", _LDT, "text fields within their widths",
         "EULUMDAT field widths: lines 1, 8-10, 12 at most 78 characters, line 11 at most 8 "
         "(standards.md 2.1)", "ldt_fields"),
    Rule("LDT009", "info", _LDT, "CFLI is 1",
         "EULUMDAT line 24: conversion factor, normally 1 (standards.md 2.4)", "cfli"),
    # -- any format ------------------------------------------------------------------
    Rule("PHO001", "warning", _ANY, "efficacy within what real luminaires reach",
         "luminaire efficacy = flux / input watts (IES LM-79); 683 lm/W is the maximum of "
         "any radiation (standards.md 4.11, 5.1)", "efficacy"),
    Rule("PHO002", "warning", _ANY, "declared lumens agree with the candela integral",
         "LOR = integrated flux / rated lamp flux <= 1; a declared luminaire flux equals "
         "the integral (standards.md 1.11, 2.4)", "rated_lumens"),
    Rule("PHO003", "warning", _ANY, "field angle at most 180 deg",
         "IES beam/field angle: full angle between the 50 %/10 % crossings through the axis "
         "(standards.md 7, item 15)", "field_angle"),
    Rule("PHO004", "error", _ANY, "the file emits light", "a photometric file with all "
         "intensities 0 describes no luminaire", "no_light"),
    Rule("PHO005", "warning", _ANY, "one value at the poles",
         "At gamma 0 and 180 every C plane meets: the planes' values must agree "
         "(standards.md 3.2, 7 item 11)", "pole_values", "poles"),
    Rule("PHO006", "warning", _ANY, "the file reads without repairs",
         "the format's own rules as luxkit's strict reader applies them (each repair of "
         "the lenient reading listed)", "reader_repairs", "rewrite"),
)

#: code -> Rule
RULES_BY_CODE = {r.code: r for r in RULES}


def rule_table() -> str:
    """The catalogue as a Markdown table (docs/lint.md)."""
    lines = ["| code | severity | formats | rule | citation | --fix |",
             "|---|---|---|---|---|---|"]
    for r in RULES:
        lines.append(f"| {r.code} | {r.severity} | {', '.join(r.formats)} | {r.title} | "
                     f"{r.citation} | {r.fix or '-'} |")
    return "\n".join(lines)
