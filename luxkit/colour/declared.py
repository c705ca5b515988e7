"""Declared colour values (what a file states) and their check against a spectrum.

Where they come from:

- EULUMDAT: each lamp set's "colour appearance / colour temperature" and
  "colour rendering group / index" fields (the first set that has them);
- IES LM-63: the keywords ``[COLORTEMP]`` (or ``[CCT]``) and ``[CRI]``, which
  LM-63 does not define but files carry;
- TM-33: an emitter's ``ColorTemperature/FixedCCT`` (and MinCCT/MaxCCT),
  ``ColorRendering/CIE_CRI`` (Ra, R9), ``IES_TM30`` (Rf, Rg), ``Duv`` and
  ``SPRatio``;
- GLDF: the variant's light source ``ColorInformation``
  (:func:`luxkit.formats.gldf.light_source_colour`): ColorRenderingIndex,
  CorrelatedColorTemperature, IES-TM-30 Rf/Rg, MelanopicFactor (CEN/TR 16791,
  D65 based: compared with the CIE S 026 DER).

Text fields are read as: ``3000K``, ``3000 K``, ``3000`` -> CCT; a three-digit
code ``830`` -> Ra >= 80 and 3000 K (the first digit is Ra / 10, the last two
CCT / 100); ``Ra80``, ``80``, ``>80``, ``Ra>=80`` -> Ra (``>`` a minimum); the
CIE 29.2 / EN 12464-1 groups 1A (Ra >= 90), 1B (80-89), 2A (70-79), 2B (60-69),
3 (40-59), 4 (20-39) -> a range. Any other text is reported as it is and not
checked. Declared values are never recomputed or replaced.

A declared value that disagrees with the computed one is a warning:
abs(computed CCT - declared) > :data:`CCT_TOLERANCE` x declared CCT (a nominal
3000 K names a bin, ANSI C78.377); Ra, R9, Rf, Rg more than
:data:`INDEX_TOLERANCE` points off (or outside a declared range by more than
that); Duv more than :data:`DUV_TOLERANCE` off; an S/P ratio more than
:data:`SP_TOLERANCE` x declared off; a melanopic factor more than
:data:`DER_TOLERANCE` off the DER.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..distribution import Distribution
from .metrics import ColourMetrics

__all__ = ["DeclaredColour", "declared_colour", "declared_warnings", "parse_cct_text",
           "parse_cri_text", "CCT_TOLERANCE", "INDEX_TOLERANCE", "DER_TOLERANCE",
           "DUV_TOLERANCE", "SP_TOLERANCE",
           "CRI_GROUPS"]

#: A declared CCT may differ from the computed one by this fraction of it.
CCT_TOLERANCE = 0.05
#: A declared Ra, R9, Rf or Rg may differ from the computed one by this many points.
INDEX_TOLERANCE = 3.0
#: A declared melanopic factor may differ from the computed DER by this much.
DER_TOLERANCE = 0.05
#: A declared Duv may differ from the computed one by this much.
DUV_TOLERANCE = 0.002
#: A declared S/P ratio may differ from the computed one by this fraction of it.
SP_TOLERANCE = 0.05
#: CIE 29.2 colour rendering groups -> (lowest Ra, highest Ra).
CRI_GROUPS = {"1A": (90.0, 100.0), "1B": (80.0, 90.0), "2A": (70.0, 80.0),
              "2B": (60.0, 70.0), "3": (40.0, 60.0), "4": (20.0, 40.0)}
_CODE = re.compile(r"(?:CRI\s*)?([5-9])([0-9]{2})\Z")
_KELVIN = re.compile(r"([0-9]{4,5}(?:\.[0-9]+)?)\s*K?\Z", re.IGNORECASE)
_RA = re.compile(r"(?:C?RI|Ra)?\s*(>=|>|\u2265)?\s*([0-9]{1,3}(?:\.[0-9]+)?)\Z", re.IGNORECASE)
_CCT_RANGE_K = (1000.0, 25000.0)


@dataclass(frozen=True)
class DeclaredColour:
    """Colour values a file declares; ``text`` keeps each field as written."""

    source: str
    cct_k: float | None = None
    cct_range_k: tuple | None = None
    ra: float | None = None
    ra_range: tuple | None = None
    r9: float | None = None
    rf: float | None = None
    rg: float | None = None
    duv: float | None = None
    sp_ratio: float | None = None
    melanopic_der: float | None = None
    text: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        """The JSON object (``luxkit info --json`` key ``colour.declared``)."""
        return {"source": self.source, "cct_k": self.cct_k,
                "cct_range_k": None if self.cct_range_k is None else list(self.cct_range_k),
                "ra": self.ra,
                "ra_range": None if self.ra_range is None else list(self.ra_range),
                "r9": self.r9, "tm30_rf": self.rf, "tm30_rg": self.rg, "duv": self.duv,
                "sp_ratio": self.sp_ratio, "melanopic_der": self.melanopic_der,
                "text": dict(self.text)}

    @property
    def empty(self) -> bool:
        """Whether the file declares no colour value at all."""
        return not self.text and all(v is None for v in (
            self.cct_k, self.cct_range_k, self.ra, self.ra_range, self.r9, self.rf, self.rg,
            self.duv, self.sp_ratio, self.melanopic_der))


def parse_cct_text(text: str) -> tuple[float | None, tuple | None]:
    """(CCT in K, Ra range) from a colour-temperature field; (None, None) if not read.

    >>> parse_cct_text("3000K"), parse_cct_text("830"), parse_cct_text("warm white")
    ((3000.0, None), (3000.0, (80.0, 90.0)), (None, None))
    """
    t = text.strip()
    code = _CODE.match(t)
    if code:
        ra = 10.0 * int(code.group(1))
        return 100.0 * int(code.group(2)), (ra, ra + 10.0)
    kelvin = _KELVIN.match(t)
    if kelvin:
        k = float(kelvin.group(1))
        if _CCT_RANGE_K[0] <= k <= _CCT_RANGE_K[1]:
            return k, None
    return None, None


def parse_cri_text(text: str) -> tuple[float | None, tuple | None]:
    """(Ra, Ra range) from a colour-rendering field; (None, None) if not read.

    >>> parse_cri_text("Ra 85"), parse_cri_text(">80"), parse_cri_text("1B")
    ((85.0, None), (None, (80.0, 100.0)), (None, (80.0, 90.0)))
    """
    t = text.strip()
    group = CRI_GROUPS.get(t.upper())
    if group is not None:
        return None, group
    ra = _RA.match(t)
    if ra is None or float(ra.group(2)) > 100.0:
        return None, None
    value = float(ra.group(2))
    return (None, (value, 100.0)) if ra.group(1) else (value, None)


def _from_texts(source: str, cct_text: str, cri_text: str) -> DeclaredColour:
    cct, ra_range = parse_cct_text(cct_text) if cct_text else (None, None)
    ra, cri_range = parse_cri_text(cri_text) if cri_text else (None, None)
    text = {k: v for k, v in (("colour_temperature", cct_text), ("colour_rendering", cri_text))
            if v}
    return DeclaredColour(source, cct_k=cct, ra=ra, ra_range=cri_range or ra_range, text=text)


def _ldt(dist: Distribution) -> DeclaredColour | None:
    for k, lamp in enumerate(dist.meta.lamps, 1):
        if lamp.color.strip() or lamp.cri.strip():
            return _from_texts(f"EULUMDAT lamp set {k}", lamp.color.strip(), lamp.cri.strip())
    return None


def _ies(dist: Distribution) -> DeclaredColour | None:
    kw = dist.meta.keywords
    cct = (kw.get("COLORTEMP") or kw.get("CCT") or "").strip()
    cri = (kw.get("CRI") or "").strip()
    if not (cct or cri):
        return None
    return _from_texts("IES keywords [COLORTEMP]/[CRI]", cct, cri)


def _tm33(dist: Distribution) -> DeclaredColour | None:
    for e in dist.meta.extra.get("emitters", ()):
        found = DeclaredColour(f"TM-33 emitter {e.index}", cct_k=e.cct_k,
                               cct_range_k=e.cct_range_k, ra=e.cri_ra, r9=e.cri_r9,
                               rf=e.tm30_rf, rg=e.tm30_rg, duv=e.duv, sp_ratio=e.sp_ratio)
        if not found.empty:
            return found
    return None


def _gldf(found: dict | None) -> DeclaredColour | None:
    values = (found or {}).get("declared") or {}
    if not any(v is not None for v in values.values()):
        return None
    assert found is not None
    return DeclaredColour(f"GLDF light source {found.get('light_source')!r}",
                          cct_k=values.get("cct_k"), ra=values.get("ra"),
                          rf=values.get("rf"), rg=values.get("rg"),
                          melanopic_der=values.get("melanopic_factor"))


def declared_colour(dist: Distribution, gldf: dict | None = None) -> DeclaredColour | None:
    """What ``dist``'s file declares about its colour (None: nothing).

    ``gldf`` is :func:`luxkit.formats.gldf.light_source_colour` of the variant
    when the file came from a GLDF container; its ColorInformation wins over
    the photometry file's lamp data.
    """
    found = _gldf(gldf)
    if found is None:
        reader = {"ldt": _ldt, "ies": _ies, "tm33": _tm33}.get(dist.meta.format)
        found = reader(dist) if reader else None
    return None if found is None or found.empty else found


def _off(name: str, declared: float | None, computed: float | None, tolerance: float,
         unit: str = "") -> str | None:
    if declared is None or computed is None or abs(computed - declared) <= tolerance:
        return None
    return (f"declared {name} {declared:g}{unit} but the spectrum gives {computed:.4g}{unit} "
            f"(off by more than {tolerance:.3g}{unit})")


def _outside(name: str, bounds: tuple | None, computed: float | None) -> str | None:
    if bounds is None or computed is None:
        return None
    lo, hi = bounds
    lo = -1e300 if lo is None else lo
    hi = 1e300 if hi is None else hi
    if lo - INDEX_TOLERANCE <= computed <= hi + INDEX_TOLERANCE:
        return None
    return (f"declared {name} {lo:g}-{hi:g} but the spectrum gives {computed:.4g} (outside by "
            f"more than {INDEX_TOLERANCE:g})")


def declared_warnings(declared: DeclaredColour, computed: ColourMetrics) -> list[str]:
    """One warning per declared value that disagrees with the spectrum's (see the module
    docstring for the tolerances), each naming where the value was declared."""
    cct_tol = CCT_TOLERANCE * (declared.cct_k or 0.0)
    found = [
        _off("CCT", declared.cct_k, computed.cct_k, cct_tol, " K"),
        _off("Ra", declared.ra, computed.ra, INDEX_TOLERANCE),
        _outside("Ra", declared.ra_range, computed.ra),
        _off("R9", declared.r9, computed.r9, INDEX_TOLERANCE),
        _off("TM-30 Rf", declared.rf, computed.rf, INDEX_TOLERANCE),
        _off("TM-30 Rg", declared.rg, computed.rg, INDEX_TOLERANCE),
        _off("Duv", declared.duv, computed.duv, DUV_TOLERANCE),
        _off("S/P ratio", declared.sp_ratio, computed.sp_ratio,
             SP_TOLERANCE * (declared.sp_ratio or 0.0)),
        _off("melanopic factor", declared.melanopic_der, computed.melanopic_der,
             DER_TOLERANCE)]
    return [f"{declared.source}: {w}" for w in found if w is not None]
