"""IES TM-33 reader: ANSI/IES TM-33-18 (= ATLA S001 = UNI 11733) and TM-33-23.

Roots and versions (ANSI/IES TM-33-18, ATLA S001, UNI 11733, TM-33-23):

========================  ===========  ======================
root element              Version      ``meta.version``
========================  ===========  ======================
``IESTM33``               1.0          ``"TM-33-18"``
``IESTM33``               1.1          ``"TM-33-23"`` (the DLC template's form)
``IESTM33-22``            1.1          ``"TM-33-23"``
========================  ===========  ======================

What is read:

- ``Header`` -> IES-style keywords, so the IES writer and ``meta.manufacturer``
  work unchanged: ``ReportNumber`` [TEST], ``Laboratory`` [TESTLAB],
  ``ReportDate`` [ISSUEDATE], ``Manufacturer`` [MANUFAC], ``CatalogNumber``
  [LUMCAT], ``Description`` [LUMINAIRE], ``Comment`` [OTHER]; the other header
  fields go to ``meta.extra["header"]``;
- ``Luminaire/Dimensions`` (metres; housing, not the luminous opening) ->
  ``meta.luminaire_dims_m``; ``Shape`` -> ``meta.extra["shape"]``;
- ``Equipment/Gonioradiometer/Type`` -> the photometric type: ``IES_C`` and
  ``CIE_C`` are type C; ``IES_B``/``IES_A`` are luxkit's (LM-63) types B/A;
  ``CIE_B``/``CIE_A`` are read as the same with a warning (the CIE A-alpha
  system may be turned 90 deg about the vertical, CIE 121:1996);
  ``CUSTOM`` has no defined axes and is an error; no gonioradiometer: type C,
  with a warning;
- every ``Emitter`` (:class:`Emitter` in ``meta.extra["emitters"]``: quantity,
  description, input wattage, rated lumens, CCT, CRI, TM-30, Duv, S/P, and its
  ``LuminousData/LuminousIntensity`` grid). The model is the **sum of all
  emitters** (each with its own multiplier and ballast factor) unless
  ``emitter=k`` (1-based) picks one; with several emitters a warning says so;
- ``LuminousIntensity``: ``IntData h= v=`` values in any order form a full
  (h, v) grid (a missing or repeated node is an error); ``Multiplier`` ->
  ``candela_factor``; ``BallastFactor`` -> ``operating_factor`` (applied, as
  LM-63's ballast factor); ``NumberHorz``/``NumberVert``/``NumberMeasured``
  are checked against the nodes found (never used to allocate anything);
  ``Symm`` is checked against the angle set (``Symm_Full`` = rotational,
  ``Symm_Quad`` = quadrant, ``Symm_Bi_0`` = bilateral about C0-C180 (types
  A/B: lateral), ``Symm_Bi_90`` = bilateral about C90-C270, ``Symm_None``,
  ``Symm_Arbitrary`` = as the angles imply);
- ``AbsolutePhotometry`` false: the values are candela at the rated lumens
  (``RatedLumens`` per emitter x ``Quantity``, as LM-63's lumens per lamp);
  true, or absent: absolute candela;
- what the intensity model does not use (spectral, radiant, photon, colour,
  planar grids, channels, emission areas, regulatory data, and every
  ``CustomData``) is kept as XML text in ``meta.extra["kept"]`` (element path
  -> XML), with a warning naming it, so the TM-33 writer can carry it on.

A ``CustomData`` named ``luxkit`` (written by :mod:`luxkit.formats.tm33_writer`)
restores the source's IES keywords, labels, luminous opening and TILT data,
so IES -> TM-33 -> IES keeps the header as well as every value.

Reading is lenient about element order (every element is found by name) and
about the enumeration spellings of the PDF extraction (``Symm _ Full``,
``CIE _ C``, case), with a warning; ``True``/``False`` booleans are accepted.
Anything else irregular raises :class:`~luxkit.errors.ParseError` in strict
mode (the element path and ``line:col``) or is repaired with a warning.

Units and meanings that the standard's public description leaves open
[unverified]: ``InputWattage`` is the emitter block's total input power (as
LM-63's input watts), ``RatedLumens`` is per emitter (as LM-63's lumens per
lamp), the intensity data describe the whole emitter block as measured.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from typing import Any
from pathlib import Path

import numpy as np

from ..distribution import Distribution, LampSet, LuminousOpening, Metadata, Tilt, infer_symmetry
from ..errors import InputError
from ._xml import XmlDocument, local_name, parse_xml, read_capped

__all__ = ["parse_tm33", "read_tm33", "is_tm33", "Emitter", "ROOTS", "SYMM", "GONIO_TYPES",
           "LUXKIT_CUSTOM_NAME"]

#: Root element names and the version each implies by default.
ROOTS = {"IESTM33": "1.0", "IESTM33-22": "1.1"}
_VERSIONS = {"1.0": "TM-33-18", "1.1": "TM-33-23"}
#: TM-33 ``Symm`` values -> luxkit symmetry for type C (None: from the angles).
SYMM = {"Symm_None": "none", "Symm_Full": "rotational", "Symm_Quad": "quadrant",
        "Symm_Bi_0": "bilateral-c0", "Symm_Bi_90": "bilateral-c90", "Symm_Arbitrary": None}
#: Gonioradiometer types -> luxkit photometric type.
GONIO_TYPES = {"IES_C": "C", "CIE_C": "C", "IES_B": "B", "CIE_B": "B", "IES_A": "A",
               "CIE_A": "A", "CUSTOM": None}
#: ``CustomData/Name`` of the block luxkit writes with the source's metadata.
LUXKIT_CUSTOM_NAME = "luxkit"
#: Emitter children the intensity model does not use (kept as XML text).
_KEPT_EMITTER = ("TiltAngles", "DataGeneration", "RadiantData", "PhotonData", "SpectralData",
                 "AngularColor", "IllumData", "IrradData", "PFDData", "SpecIrradData",
                 "Channels", "EmissionAreas", "EmitterCenter", "Regulatory")
#: An xs:float/xs:decimal literal; ASCII digits only (``\d`` would take Arabic-Indic ones).
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z")


@dataclass(frozen=True, eq=False)
class Emitter:
    """One TM-33 ``Emitter`` block.

    Attributes
    ----------
    index : int
        1-based position in the document.
    quantity : int
    description : str
    catalog_number : str or None
    rated_lumens : float or None
        Per emitter, lm.
    input_watts : float or None
        ``InputWattage``, W.
    ballast_factor, power_factor : float or None
    cct_k : float or None
        ``ColorTemperature/FixedCCT``; ``cct_range_k`` holds (MinCCT, MaxCCT).
    cri_ra, cri_r9, tm30_rf, tm30_rg : float or None
    duv, sp_ratio : float or None
        ``Duv`` and ``SPRatio`` as declared.
    absolute : bool or None
        ``AbsolutePhotometry`` (None when absent).
    symm : str or None
        The ``Symm`` value, normalised (``Symm_Full``).
    multiplier : float
    h_deg, v_deg : (n_h,), (n_v,) float or None
        The stored angles (None: no luminous intensity data).
    values : (n_h, n_v) float or None
        The ``IntData`` values as written (before the multiplier).
    luminous_flux_lm : float or None
        ``LuminousFlux`` as declared.
    kept : tuple of str
        Names of the children the intensity model does not use.
    """

    index: int
    quantity: int
    description: str
    catalog_number: str | None = None
    rated_lumens: float | None = None
    input_watts: float | None = None
    ballast_factor: float | None = None
    power_factor: float | None = None
    cct_k: float | None = None
    cct_range_k: tuple[float | None, float | None] | None = None
    cri_ra: float | None = None
    cri_r9: float | None = None
    tm30_rf: float | None = None
    tm30_rg: float | None = None
    duv: float | None = None
    sp_ratio: float | None = None
    absolute: bool | None = None
    symm: str | None = None
    multiplier: float = 1.0
    h_deg: np.ndarray | None = None
    v_deg: np.ndarray | None = None
    values: np.ndarray | None = None
    luminous_flux_lm: float | None = None
    kept: tuple[str, ...] = field(default_factory=tuple)

    @property
    def candela(self) -> np.ndarray | None:
        """Values x multiplier x ballast factor, cd (None without intensity data; inf where
        the product overflows, which a Distribution refuses)."""
        if self.values is None:
            return None
        with np.errstate(over="ignore"):
            return self.values * self.multiplier * (self.ballast_factor or 1.0)


def is_tm33(data: bytes | str) -> bool:
    """True if the text looks like a TM-33 document (an ``IESTM33`` root element).

    >>> is_tm33(b'<?xml version="1.0"?>\\n<IESTM33-22><Version>1.1</Version></IESTM33-22>')
    True
    >>> is_tm33("IESNA:LM-63-2002")
    False
    """
    head = data[:65536]
    if isinstance(head, bytes):
        # UTF-16 text holds NUL bytes: the second search only where there are any
        return b"<IESTM33" in head or (b"\x00" in head and
                                       b"<\x00I\x00E\x00S\x00T\x00M\x003\x003" in head)
    return "<IESTM33" in head


def read_tm33(path: str | Path, *, strict: bool = True, emitter: int | None = None
              ) -> Distribution:
    """Read a TM-33 file (size-capped); see :func:`parse_tm33`."""
    p = Path(path)
    return parse_tm33(read_capped(p, what="a TM-33 file"), source=str(p), strict=strict,
                      emitter=emitter)


# ---------------------------------------------------------------------------
# element access
# ---------------------------------------------------------------------------

def _norm(text: str) -> str:
    """An enumeration value without spaces (``Symm _ Bi _90`` -> ``Symm_Bi_90``)."""
    return re.sub(r"\s+", "", text)


class _Reader:
    """Typed, positioned access to the elements of one TM-33 document."""

    def __init__(self, doc: XmlDocument, strict: bool):
        self.doc = doc
        self.strict = strict
        self._told: set[str] = set()
        #: emitter index -> its LuminousIntensity element (or the Emitter), for messages
        self.elements: dict[int, ET.Element] = {}

    # -- problems -----------------------------------------------------------
    def error(self, elem, message: str):
        return self.doc.error(elem, message)

    def warn(self, elem, message: str) -> None:
        self.doc.warn(elem, message)

    def warn_once(self, key: str, elem, message: str) -> None:
        if key not in self._told:
            self._told.add(key)
            self.warn(elem, message)

    def problem(self, elem, message: str, repair: str) -> None:
        if self.strict:
            raise self.doc.error(elem, message, repairable=True)
        self.warn(elem, f"{message}; {repair}")

    # -- children -------------------------------------------------------------
    def children(self, elem, name: str) -> list[ET.Element]:
        return [c for c in elem if local_name(c.tag) == name]

    def child(self, elem, name: str, *, required: bool = False, what: str = ""
              ) -> ET.Element | None:
        found = self.children(elem, name)
        if len(found) > 1:
            self.problem(found[1], f"expected one <{name}>, found {len(found)}",
                         "used the first")
        if not found:
            if required:
                raise self.error(elem, f"expected a <{name}> element{what}, found none")
            return None
        return found[0]

    def text(self, elem, name: str, *, required: bool = False) -> str | None:
        e = self.child(elem, name, required=required)
        if e is None:
            return None
        return (e.text or "").strip()

    def number(self, elem, name: str, *, required: bool = False, integer: bool = False,
               positive: bool = False) -> float | None:
        e = self.child(elem, name, required=required)
        if e is None:
            return None
        return self.value(e, (e.text or "").strip(), f"<{name}>", integer=integer,
                          positive=positive)

    def value(self, elem, raw: str, what: str, *, integer: bool = False,
              positive: bool = False) -> float:
        if not _NUMBER.match(raw):
            raise self.error(elem, f"expected {what} to be a number, found {raw[:40]!r}")
        x = float(raw)
        if not np.isfinite(x):
            raise self.error(elem, f"expected {what} to be a finite number, found {raw[:40]!r}")
        if integer and x != round(x):
            self.problem(elem, f"expected {what} to be a whole number, found {raw!r}",
                         f"rounded to {round(x)}")
            x = float(round(x))
        if positive and x <= 0:
            raise self.error(elem, f"expected {what} > 0, found {raw!r}")
        return x

    def boolean(self, elem, name: str) -> bool | None:
        e = self.child(elem, name)
        if e is None:
            return None
        raw = (e.text or "").strip()
        if raw in ("true", "1"):
            return True
        if raw in ("false", "0"):
            return False
        if raw.lower() in ("true", "false"):
            self.warn_once("bool", e, f"expected xs:boolean 'true'/'false', found {raw!r}; "
                                      "read case-insensitively")
            return raw.lower() == "true"
        raise self.error(e, f"expected <{name}> to be true or false, found {raw[:40]!r}")

    def enum(self, elem, name: str, allowed) -> str | None:
        e = self.child(elem, name)
        if e is None:
            return None
        raw = (e.text or "").strip()
        plain = _norm(raw)
        by_lower = {a.lower(): a for a in allowed}
        value = by_lower.get(plain.lower())
        if value is None:
            raise self.error(e, f"expected <{name}> to be one of {', '.join(allowed)}; found "
                                f"{raw[:40]!r}")
        if value != raw:
            self.warn_once(f"enum-{name}", e, f"<{name}> {raw!r} read as {value!r} (the "
                                               "standard's values have plain underscores)")
        return value


# ---------------------------------------------------------------------------
# the document
# ---------------------------------------------------------------------------

def parse_tm33(data: bytes | str, *, source: str = "<string>", strict: bool = True,
               emitter: int | None = None) -> Distribution:
    """Parse a TM-33 document into a :class:`~luxkit.Distribution`.

    Parameters
    ----------
    data : bytes or str
        The document (bytes are decoded as their XML declaration says).
    source : str
        Name for messages.
    strict : bool
        Raise on anything irregular (default); lenient mode repairs what has a
        clear reading and lists each repair in ``dist.warnings``.
    emitter : int, optional
        1-based emitter to read; default: the sum of all emitters.

    Returns
    -------
    Distribution
        ``meta.format == "tm33"``; ``meta.extra`` holds ``"emitters"`` (list of
        :class:`Emitter`), ``"root"``, ``"header"`` and ``"kept"`` (XML text of
        what the model does not use).

    Examples
    --------
    >>> doc = '''<IESTM33-22><Version>1.1</Version>
    ... <Header><Description>Demo</Description><Laboratory>Lab</Laboratory>
    ... <ReportNumber>R1</ReportNumber><ReportDate>2024-01-15</ReportDate></Header>
    ... <Equipment><Gonioradiometer><Type>CIE_C</Type></Gonioradiometer></Equipment>
    ... <Emitter><Quantity>1</Quantity><Description>LED</Description>
    ... <InputWattage>10</InputWattage><LuminousData><LuminousIntensity>
    ... <AbsolutePhotometry>true</AbsolutePhotometry><Symm>Symm_Full</Symm>
    ... <NumberMeasured>3</NumberMeasured><NumberHorz>1</NumberHorz><NumberVert>3</NumberVert>
    ... <IntData h="0" v="0">100</IntData><IntData h="0" v="45">70</IntData>
    ... <IntData h="0" v="90">0</IntData></LuminousIntensity></LuminousData></Emitter>
    ... </IESTM33-22>'''
    >>> d = parse_tm33(doc)
    >>> d.meta.version, d.symmetry, float(d.intensity(10.0, 45.0)), d.meta.input_watts
    ('TM-33-23', 'rotational', 70.0, 10.0)
    """
    doc = parse_xml(data, source=source, what="a TM-33 document", strict=strict)
    r = _Reader(doc, strict)
    root = doc.root
    root_name = local_name(root.tag)
    if root_name not in ROOTS:
        raise r.error(root, f"expected a TM-33 root element <IESTM33> or <IESTM33-22>, found "
                            f"<{root_name}>")
    version = _version(r, root, root_name)
    meta = Metadata("tm33", _VERSIONS[version], source=source, encoding="utf-8")
    meta.extra["root"] = root_name
    meta.extra["kept"] = {}

    _header(r, root, meta)
    _luminaire(r, root, meta)
    ptype, kind = _photometric_type(r, root)
    if kind:
        meta.extra["gonioradiometer"] = kind
    emitters = [_emitter(r, e, k + 1, ptype, meta)
                for k, e in enumerate(r.children(root, "Emitter"))]
    if not emitters:
        raise r.error(root, "expected at least one <Emitter>, found none")
    meta.extra["emitters"] = emitters
    n_declared = meta.extra.pop("_num_emitter", None)
    if n_declared is not None and int(n_declared) != len(emitters):
        r.warn(r.child(r.child(root, "Luminaire"), "NumEmitter"),
               f"NumEmitter says {int(n_declared)}, found {len(emitters)} <Emitter> blocks; "
               "read those found")
    custom = _custom_data(r, root, meta)
    dist = _model(r, root, emitters, emitter, ptype, meta)
    if custom is not None:
        _restore_luxkit(r, custom, meta)
    kept = meta.extra["kept"]
    if kept:
        r.warn(None, "kept as metadata, not used by the intensity model: "
                     + ", ".join(sorted(kept)))
    return Distribution(dist["ptype"], dist["symmetry"], dist["h"], dist["v"], dist["values"],
                        candela_factor=dist["candela_factor"],
                        operating_factor=dist["operating_factor"], meta=meta,
                        warnings=tuple(doc.warnings))


def _version(r: _Reader, root, root_name: str) -> str:
    raw = r.text(root, "Version")
    if raw is None:
        default = ROOTS[root_name]
        r.problem(root, "expected a <Version> element, found none",
                  f"read as version {default}")
        return default
    if raw not in _VERSIONS:
        raise r.error(r.child(root, "Version"), f"expected <Version> 1.0 or 1.1, found "
                                                f"{raw[:20]!r}")
    if root_name == "IESTM33-22" and raw != "1.1":
        r.problem(r.child(root, "Version"), f"expected <Version> 1.1 under <IESTM33-22>, "
                                            f"found {raw!r}", "read as TM-33-23")
        return "1.1"
    return raw


_HEADER_KEYWORDS = (("ReportNumber", "TEST"), ("Laboratory", "TESTLAB"),
                    ("ReportDate", "ISSUEDATE"), ("Manufacturer", "MANUFAC"),
                    ("CatalogNumber", "LUMCAT"), ("Description", "LUMINAIRE"))


def _header(r: _Reader, root, meta: Metadata) -> None:
    header = r.child(root, "Header", required=True)
    assert header is not None  # required=True raises instead
    for name in ("Description", "Laboratory", "ReportNumber", "ReportDate"):
        if r.child(header, name) is None:
            r.problem(header, f"expected the required <{name}> in <Header>, found none",
                      "read without it")
    for name, key in _HEADER_KEYWORDS:
        value = r.text(header, name)
        if value is not None:
            meta.keyword_lines.append((key, value))
            meta.keywords[key] = value
    for c in r.children(header, "Comment"):
        text = (c.text or "").strip()
        if text:
            meta.keyword_lines.append(("OTHER", text))
            meta.keywords["OTHER"] = (meta.keywords["OTHER"] + "\n" + text
                                      if "OTHER" in meta.keywords else text)
    used = {n for n, _ in _HEADER_KEYWORDS} | {"Comment"}
    meta.extra["header"] = {local_name(c.tag): (c.text or "").strip() for c in header
                            if local_name(c.tag) not in used}
    meta.measurement_report = meta.keywords.get("TEST")
    meta.luminaire_name = meta.keywords.get("LUMINAIRE")
    meta.luminaire_number = meta.keywords.get("LUMCAT")


def _luminaire(r: _Reader, root, meta: Metadata) -> None:
    lum = r.child(root, "Luminaire")
    if lum is None:
        if meta.version == "TM-33-18":
            r.problem(root, "expected a <Luminaire> element (required in TM-33-18), found none",
                      "read without luminaire dimensions")
        return
    dims = r.child(lum, "Dimensions")
    if dims is not None:
        values = []
        for name in ("Length", "Width", "Height"):
            x = r.number(dims, name, required=True)
            assert x is not None  # required=True raises instead
            if x < 0:
                r.problem(r.child(dims, name), f"expected <{name}> >= 0, found {x:g}",
                          f"used {-x:g}")
                x = -x
            values.append(x)
        meta.luminaire_dims_m = (values[0], values[1], values[2])
    shape = r.enum(lum, "Shape", ("Align_X", "Align_Y", "Align_Z"))
    if shape is not None:
        meta.extra["shape"] = shape
    n = r.number(lum, "NumEmitter", integer=True)
    if n is not None:
        meta.extra["_num_emitter"] = n


def _photometric_type(r: _Reader, root) -> tuple[str, str | None]:
    """(luxkit photometric type, the gonioradiometer type as written or None)."""
    equipment = r.child(root, "Equipment")
    gonio = r.child(equipment, "Gonioradiometer") if equipment is not None else None
    if gonio is None:
        r.warn(equipment if equipment is not None else root,
               "no <Equipment/Gonioradiometer/Type>: read as type C (CIE_C)")
        return "C", None
    kind = r.enum(gonio, "Type", tuple(GONIO_TYPES))
    if kind is None:
        raise r.error(gonio, "expected a <Type> in <Gonioradiometer>, found none")
    if kind == "CUSTOM":
        raise r.error(r.child(gonio, "Type"), "expected a gonioradiometer type CIE_A/B/C or "
                                              "IES_A/B/C, found CUSTOM (no defined axes: "
                                              "luxkit cannot place the intensities)")
    if kind in ("CIE_A", "CIE_B"):
        r.warn(r.child(gonio, "Type"), f"{kind} read as luxkit's type {kind[-1]} (the LM-63 "
                                       "axes, luxkit.geometry); the CIE A-alpha system may be "
                                       "turned 90 deg about the vertical")
    ptype = GONIO_TYPES[kind]
    assert ptype is not None  # CUSTOM is refused above
    return ptype, kind


def _keep(r: _Reader, elem, meta: Metadata) -> None:
    meta.extra["kept"][r.doc.path(elem)] = ET.tostring(elem, encoding="unicode").strip()


def _emitter(r: _Reader, e, index: int, ptype: str, meta: Metadata) -> Emitter:
    quantity = r.number(e, "Quantity", integer=True)
    if quantity is None:
        r.problem(e, "expected the required <Quantity>, found none", "used 1")
        quantity = 1.0
    description = r.text(e, "Description")
    if description is None:
        r.problem(e, "expected the required <Description>, found none", "read without it")
    watts = r.number(e, "InputWattage")
    if watts is None:
        r.problem(e, "expected the required <InputWattage>, found none", "input power unknown")
    kw: dict[str, Any] = {}
    kw["rated_lumens"] = r.number(e, "RatedLumens")
    kw["power_factor"] = r.number(e, "PowerFactor")
    bf = r.number(e, "BallastFactor")
    if bf is not None and bf <= 0:
        r.problem(r.child(e, "BallastFactor"), f"expected <BallastFactor> > 0, found {bf:g}",
                  "used 1")
        bf = None
    kw["ballast_factor"] = bf
    cct = r.child(e, "ColorTemperature")
    if cct is not None:
        kw["cct_k"] = r.number(cct, "FixedCCT")
        lo, hi = r.number(cct, "MinCCT"), r.number(cct, "MaxCCT")
        if lo is not None or hi is not None:
            kw["cct_range_k"] = (lo, hi)
    rendering = r.child(e, "ColorRendering")
    if rendering is not None:
        cri = _child_enum_name(r, rendering, "CIE_CRI")
        if cri is not None:
            kw["cri_ra"] = r.number(cri, "Ra")
            kw["cri_r9"] = r.number(cri, "R9")
        tm30 = _child_enum_name(r, rendering, "IES_TM30")
        if tm30 is not None:
            kw["tm30_rf"] = r.number(tm30, "Rf")
            kw["tm30_rg"] = r.number(tm30, "Rg")
    kw["duv"], kw["sp_ratio"] = r.number(e, "Duv"), r.number(e, "SPRatio")
    kept = []
    for c in e:
        name = local_name(c.tag)
        if name in _KEPT_EMITTER:
            kept.append(name)
            _keep(r, c, meta)
    grid: dict[str, Any] = {}
    at = e
    data = r.child(e, "LuminousData")
    if data is not None:
        grid, at = _intensity(r, data, ptype)
    r.elements[index] = at
    return Emitter(index=index, quantity=int(quantity), description=description or "",
                   catalog_number=r.text(e, "CatalogNumber"), input_watts=watts,
                   kept=tuple(kept), **kw, **grid)


def _child_enum_name(r: _Reader, elem, name: str):
    """A child whose element name is ``name`` (``CIE_CRI``); the PDF's ``CIE _ CRI`` cannot be
    an XML name, so only case differs in the wild."""
    for c in elem:
        if local_name(c.tag).lower() == name.lower():
            return c
    return None


def _intensity(r: _Reader, data, ptype: str) -> tuple[dict[str, Any], ET.Element]:
    li = r.child(data, "LuminousIntensity", required=True, what=" in <LuminousData>")
    assert li is not None  # required=True raises instead
    out: dict[str, Any] = {"absolute": r.boolean(li, "AbsolutePhotometry"),
           "symm": r.enum(li, "Symm", tuple(SYMM))}
    mult = r.number(li, "Multiplier")
    if mult is not None and mult <= 0:
        r.problem(r.child(li, "Multiplier"), f"expected <Multiplier> > 0, found {mult:g}",
                  "used it as it is")
    out["multiplier"] = 1.0 if mult is None else mult
    points = r.children(li, "IntData")
    if not points:
        raise r.error(li, "expected <IntData h=.. v=..> values, found none")
    n = len(points)
    h = _numbers(r, points, [p.get("h") for p in points], "attribute h=")
    v = _numbers(r, points, [p.get("v") for p in points], "attribute v=")
    val = _numbers(r, points, [p.text for p in points], "the <IntData> value")
    hs, ih = np.unique(h, return_inverse=True)
    vs, iv = np.unique(v, return_inverse=True)
    node = ih.astype(np.int64) * len(vs) + iv
    _check_nodes(r, li, points, node, hs, vs, h, v)
    _check_declared(r, li, len(hs), len(vs), n)
    values: np.ndarray = np.zeros(len(hs) * len(vs))  # at most n: _check_nodes found them all
    values[node] = val
    values = values.reshape(len(hs), len(vs))
    if values.min() < 0:
        k = int(np.argmin(val))
        r.problem(points[k], f"expected intensities >= 0, found {val[k]:g}",
                  "negative values set to 0")
        values = np.maximum(values, 0.0)
    out.update(h_deg=hs, v_deg=vs, values=values, luminous_flux_lm=r.number(data, "LuminousFlux"))
    return out, li


def _check_nodes(r: _Reader, li, points, node: np.ndarray, hs, vs, h, v) -> None:
    """Every (h, v) node of the grid ``hs`` x ``vs`` once; memory O(points), never O(grid).

    ``node`` is each point's flat grid index. A repeated node is a problem (the
    last is used); a missing one an error naming it.
    """
    n = len(node)
    nodes, first, counts = np.unique(node, return_index=True, return_counts=True)
    if len(nodes) < n:
        repeat = np.ones(n, dtype=bool)
        repeat[first] = False
        k = int(np.flatnonzero(repeat)[0])  # the first point that repeats an earlier one
        times = int(counts[np.searchsorted(nodes, node[k])])
        r.problem(points[k], f"expected one <IntData> per (h, v), found h={h[k]:g} v={v[k]:g} "
                             f"{times} times", "used the last")
    if len(nodes) < len(hs) * len(vs):
        gaps = np.flatnonzero(nodes != np.arange(len(nodes)))
        miss = int(gaps[0]) if len(gaps) else len(nodes)  # the lowest node no point names
        raise r.error(li, f"expected a full grid of {len(hs)} x {len(vs)} = "
                          f"{len(hs) * len(vs)} <IntData> values (every h with every v), found "
                          f"{n}; missing h={hs[miss // len(vs)]:g} v={vs[miss % len(vs)]:g}")


def _numbers(r: _Reader, elems, raw: list, what: str) -> np.ndarray:
    """Floats from many texts at once; the first bad one is reported at its element."""
    try:
        if None in raw:
            raise ValueError
        joined = "".join(raw)
        # numpy, like float(), takes '1_000' and non-ASCII digits ('\u0661'): not xs:float
        if "_" in joined or not joined.isascii():
            raise ValueError
        out = np.array(raw, dtype=float)
        if np.isfinite(out).all():
            return out
    except (ValueError, TypeError):
        pass
    for e, t in zip(elems, raw):  # slow path: find and report the first bad one
        if t is None:
            raise r.error(e, f"expected {what} (a number), found none")
        r.value(e, t.strip(), what)
    raise r.error(elems[0], f"expected {what} to be numbers")  # pragma: no cover


def _check_declared(r: _Reader, li, n_h: int, n_v: int, n: int) -> None:
    for name, found in (("NumberHorz", n_h), ("NumberVert", n_v), ("NumberMeasured", n)):
        declared = r.number(li, name, integer=True)
        if declared is None:
            r.problem(li, f"expected the required <{name}>, found none",
                      f"used the {found} found")
        elif int(declared) != found:
            r.problem(r.child(li, name), f"expected <{name}> to match the data, found "
                                         f"{int(declared)} where the <IntData> hold {found}",
                      f"used the {found} found")



# ---------------------------------------------------------------------------
# the intensity model
# ---------------------------------------------------------------------------

def _chosen(r: _Reader, root, emitters: list[Emitter], emitter: int | None) -> list[Emitter]:
    with_data = [e for e in emitters if e.values is not None]
    if emitter is not None:
        if isinstance(emitter, bool) or not isinstance(emitter, (int, np.integer)) or \
                not 1 <= emitter <= len(emitters):
            raise InputError(f"{r.doc.source}: emitter must be 1..{len(emitters)} (1-based), "
                             f"found {emitter!r}")
        e = emitters[emitter - 1]
        if e.values is None:
            raise r.error(r.elements[e.index], f"expected LuminousData/LuminousIntensity in "
                                               f"emitter {emitter}, found none")
        return [e]
    if not with_data:
        other = sorted({k for e in emitters for k in e.kept if k in ("RadiantData",
                                                                      "PhotonData")})
        found = f"only {' and '.join(other)}" if other else "none"
        raise r.error(root, "expected LuminousData/LuminousIntensity in an <Emitter> (luxkit's "
                            f"model is luminous intensity in cd), found {found}")
    if len(emitters) > 1:
        skipped = [e.index for e in emitters if e.values is None]
        note = (f"; emitter(s) {', '.join(map(str, skipped))} have no luminous intensity and "
                "are not in it" if skipped else "")
        r.warn(root, f"{len(emitters)} emitters: the model is the sum of their intensities "
                     f"(read one with emitter=1..{len(emitters)}){note}")
    return with_data


def _model(r: _Reader, root, emitters, emitter, ptype: str, meta: Metadata) -> dict:
    chosen = _chosen(r, root, emitters, emitter)
    first = chosen[0]
    at = r.elements[first.index]
    # every chosen emitter holds intensity data (_chosen keeps those only)
    h, v = np.asarray(first.h_deg), np.asarray(first.v_deg)
    if len(chosen) == 1:
        values = np.asarray(first.values)
        candela_factor, operating = first.multiplier, first.ballast_factor or 1.0
    else:
        for e in chosen[1:]:
            eh, ev = np.asarray(e.h_deg), np.asarray(e.v_deg)
            if eh.shape != h.shape or ev.shape != v.shape or \
                    not (np.array_equal(eh, h) and np.array_equal(ev, v)):
                raise r.error(r.elements[e.index], f"expected the emitters' angle grids to "
                                                   f"match to add them, found emitter "
                                                   f"{e.index} differs from emitter "
                                                   f"{first.index}; read one with emitter=k")
        with np.errstate(over="ignore"):  # an overflow to inf is refused by Distribution
            values = np.sum([np.asarray(e.candela) for e in chosen], axis=0)
        candela_factor, operating = 1.0, 1.0
    symms = {e.symm for e in chosen}
    declared = first.symm if len(symms) == 1 else None
    if ptype == "C":
        h, values, symmetry = _type_c(r, at, h, v, values, declared)
    else:
        symmetry = _type_ab(r, at, ptype, h, v, declared)
    _lamps(r, at, chosen, meta)
    meta.candela_multiplier = candela_factor
    meta.ballast_factor = operating
    return {"ptype": ptype, "symmetry": symmetry, "h": h, "v": v, "values": values,
            "candela_factor": candela_factor, "operating_factor": operating}


def _type_c(r: _Reader, at, h, v, values, declared):
    if v[0] < -1e-9 or v[-1] > 180 + 1e-9:
        raise r.error(at, f"expected type C vertical angles within 0..180, found "
                          f"{v[0]:g}..{v[-1]:g}")
    wanted = SYMM.get(declared) if declared else None
    if h[0] < -90 - 1e-9 or h[-1] > 360 + 1e-9 or (h[0] < -1e-9 and
                                                    wanted not in ("bilateral-c90", None)):
        raise r.error(at, f"expected type C horizontal angles within 0..360, found "
                          f"{h[0]:g}..{h[-1]:g}")
    if h[0] < -1e-9 and h[-1] > 90 + 1e-9:
        raise r.error(at, f"expected type C horizontal angles -90..90 (C270..C90) or "
                          f"0..360, found {h[0]:g}..{h[-1]:g}")
    if wanted == "bilateral-c90" and h[-1] > 270 + 1e-9:
        # C270..C360 and C0..C90 stored as angles 0..360: the increasing set -90..90
        order = np.argsort(np.where(h > 180.0, h - 360.0, h), kind="stable")
        h = np.where(h > 180.0, h - 360.0, h)[order]
        values = values[order]
    inferred = infer_symmetry("C", h)
    if wanted is not None and wanted != inferred:
        r.problem(at, f"expected the horizontal angles of {declared} ({wanted}), found "
                      f"{h[0]:g}..{h[-1]:g} ({len(h)} angles), which imply {inferred}",
                  f"read as {inferred}")
    elif declared == "Symm_Arbitrary":
        r.warn(at, f"Symm_Arbitrary: read by the stored angles as {inferred}")
    if inferred == "none" and len(h) > 1 and not (abs(h[0]) < 1e-9 and h[-1] > 180 - 1e-9):
        r.problem(at, f"expected type C horizontal angles 0, 0..90, 0..180, 0..360, 90..270 "
                      f"or 180..360, found {h[0]:g}..{h[-1]:g}",
                  "read as a full set, periodic across 0/360")
    if len(v) > 1 and not ((abs(v[0]) < 1e-9 or abs(v[0] - 90) < 1e-9)
                           and (abs(v[-1] - 90) < 1e-9 or abs(v[-1] - 180) < 1e-9)):
        r.warn(at, f"vertical angles {v[0]:g}..{v[-1]:g}: the model emits nothing outside "
                   "that range")
    return h, values, inferred


def _type_ab(r: _Reader, at, ptype: str, h, v, declared) -> str:
    if v[0] < -90 - 1e-9 or v[-1] > 90 + 1e-9:
        raise r.error(at, f"expected type {ptype} vertical angles within -90..90, found "
                          f"{v[0]:g}..{v[-1]:g}")
    if h[0] < -180 - 1e-9 or h[-1] > 180 + 1e-9:
        raise r.error(at, f"expected type {ptype} horizontal angles within -180..180, found "
                          f"{h[0]:g}..{h[-1]:g}")
    inferred = infer_symmetry(ptype, h)
    wanted = {"Symm_None": "none", "Symm_Bi_0": "lateral"}.get(declared)
    if declared in ("Symm_Full", "Symm_Quad", "Symm_Bi_90"):
        r.problem(at, f"expected Symm_None or Symm_Bi_0 for type {ptype} data, found "
                      f"{declared}", f"read as the angles imply ({inferred})")
    elif wanted is not None and wanted != inferred:
        r.problem(at, f"expected the horizontal angles of {declared} ({wanted}), found "
                      f"{h[0]:g}..{h[-1]:g}, which imply {inferred}", f"read as {inferred}")
    if h[0] > 1e-9 or (h[0] < -1e-9 and h[-1] < -1e-9):
        r.problem(at, f"expected type {ptype} horizontal angles -90..90 or 0..90, found "
                      f"{h[0]:g}..{h[-1]:g}", "no light outside that range")
    if v[0] >= 0 and v[-1] > 0:
        r.warn(at, f"type {ptype} vertical angles cover only 0..{v[-1]:g}: mirrored, "
                   "I(-V) = I(V) (as luxkit reads such IES files)")
    return inferred


def _fmt_opt(x, unit: str = "") -> str:
    return "" if x is None else f"{x:g}{unit}"


def _relative_flux(r: _Reader, e: Emitter) -> float | None:
    """Rated flux of an emitter block for relative photometry, None for absolute."""
    at = r.elements[e.index]
    absolute = e.absolute
    if absolute is None:
        if e.rated_lumens:
            r.warn(at, f"no <AbsolutePhotometry>: read as absolute candela (RatedLumens "
                       f"{e.rated_lumens:g} kept as the emitter's rated flux)")
        return None
    if absolute:
        return None
    if not e.rated_lumens or e.rated_lumens <= 0:
        r.problem(at, "expected <RatedLumens> > 0 for relative photometry "
                      "(AbsolutePhotometry false), found none", "read as absolute candela")
        return None
    return e.quantity * e.rated_lumens if e.quantity > 0 else e.rated_lumens


def _lamps(r: _Reader, at, chosen: list[Emitter], meta: Metadata) -> None:
    fluxes = [_relative_flux(r, e) for e in chosen]
    relative = all(f is not None for f in fluxes)
    if len(chosen) > 1 and not relative and any(f is not None for f in fluxes):
        r.warn(at, "relative and absolute emitters added: the sum is read as absolute candela")
    watts = [e.input_watts for e in chosen]
    total_watts = sum(w for w in watts if w is not None) \
        if all(w is not None for w in watts) else None
    count = sum(e.quantity for e in chosen)
    flux = sum(f for f in fluxes if f is not None) if relative else None
    first = chosen[0]
    lamp = LampSet(count=count, flux_lm=flux, watts=total_watts,
                   lamp_type=" + ".join(e.description for e in chosen if e.description),
                   color=_fmt_opt(first.cct_k, "K") if len(chosen) == 1 else "",
                   cri=_fmt_opt(first.cri_ra) if len(chosen) == 1 else "")
    meta.lamps = [lamp]
    meta.input_watts = total_watts if total_watts and total_watts > 0 else None
    if flux is not None:
        meta.lumens_per_lamp = (first.rated_lumens if len(chosen) == 1
                                else flux / count if count > 0 else flux)
    else:
        meta.lumens_per_lamp = -1.0
        declared = [e.luminous_flux_lm for e in chosen]
        if all(f is not None for f in declared):
            meta.luminaire_flux_lm = float(sum(f for f in declared if f is not None))


# ---------------------------------------------------------------------------
# CustomData
# ---------------------------------------------------------------------------

def _custom_data(r: _Reader, root, meta: Metadata):
    """luxkit's own CustomData block (None if absent); every other one is kept as XML."""
    ours = None
    for c in r.children(root, "CustomData"):
        name = r.text(c, "Name")
        if name is None or r.child(c, "UniqueIdentifier") is None:
            r.problem(c, "expected <Name> and <UniqueIdentifier> in <CustomData>, found "
                         "them missing", "kept it as it is")
        if name == LUXKIT_CUSTOM_NAME and ours is None:
            ours = c
        else:
            _keep(r, c, meta)
    return ours


def _restore_luxkit(r: _Reader, c, meta: Metadata) -> None:
    """The source metadata luxkit's TM-33 writer stored (keywords, labels, opening, tilt)."""
    src = r.child(c, "Source")
    if src is not None:
        meta.extra["source_format"] = (src.get("format", ""), src.get("version", ""))
    lines = []
    for k in r.children(c, "Keyword"):
        name = (k.get("name") or "").strip().upper()
        if name:
            lines.append((name, k.text or ""))
    # the source's own header (possibly empty) replaces the one the Header defaults gave
    meta.keyword_lines = lines
    meta.keywords = {}
    for key, value in lines:
        meta.keywords[key] = (meta.keywords[key] + "\n" + value
                              if key in meta.keywords else value)
    meta.measurement_report = meta.keywords.get("TEST")
    meta.luminaire_name = meta.keywords.get("LUMINAIRE")
    meta.luminaire_number = meta.keywords.get("LUMCAT")
    meta.labels = [(x.text or "") for x in r.children(c, "Label")]
    units = r.number(c, "UnitsType", integer=True)
    if units in (1.0, 2.0):
        meta.units_type = int(units)
    meta.file_generation_type = r.number(c, "FileGenerationType")
    opening = r.child(c, "LuminousOpening")
    if opening is not None:
        try:
            size = [float(opening.get(a, "0")) for a in ("length", "width", "height")]
        except ValueError:
            raise r.error(opening, "expected numbers in length=, width=, height=") from None
        if all(np.isfinite(size)) and min(size) >= 0:
            meta.opening = LuminousOpening(opening.get("shape", "point"), *size)
    tilt = r.child(c, "Tilt")
    if tilt is not None:
        pairs = [(r.value(f, (f.get("angle") or "").strip(), "attribute angle="),
                  r.value(f, (f.text or "").strip(), "a tilt factor"))
                 for f in r.children(tilt, "Factor")]
        geometry = r.value(tilt, (tilt.get("geometry") or "").strip(), "attribute geometry=",
                           integer=True)
        if pairs and geometry in (1.0, 2.0, 3.0):
            a, f = (np.array(x, dtype=float) for x in zip(*pairs))
            meta.tilt = Tilt(int(geometry), a, f, tilt.get("source", "INCLUDE"))
            meta.tilt_spec = "INCLUDE"
