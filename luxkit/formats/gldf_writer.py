"""GLDF writing: whole products (every variant and emitter) or one distribution.

:func:`format_product` writes a :class:`ProductSpec`: ``Header`` (FormatVersion
1.0.0-rc.3, a fresh UUID), the product metadata (``UniqueProductId``,
``ProductNumber``, ``Name``, ``Description``), and per variant its emitters:

- each emitter's photometry is a file under ``ldc/`` -- the source file's own
  bytes when the emitter came from a GLDF container unchanged (lossless), else
  the distribution written by luxkit's EULUMDAT or IES writer (losses go to the
  report) -- with a ``Photometry`` holding the ``DescriptivePhotometry`` luxkit
  computes (LOR, DLOR, ULOR, DFF, efficacy, half- and tenth-peak divergence,
  CIE flux code, BUG rating); photometry given by URL stays a ``url`` file;
- a ``FixedLightSource`` (name, ``RatedInputPower``, ``ColorInformation`` with
  CRI and CCT) and a ``FixedLightEmitter`` (``Rotation``, ``RatedLuminousFlux``,
  ``emergencyBehaviour`` and its ``EmergencyBallastLumenFactor``);
- a variant with one emitter references it directly (``Geometry/EmitterReference``);
  a variant with several needs a model geometry (the schema allows one emitter
  reference otherwise): its L3D file is carried and each emitter is referenced
  with its light-emitting object (``ModelGeometryReference``).

Everything is written in the order and with the types of the GLDF 1.0 schema
(checked in the tests against a transcription of the published XSD,
``tests/data/gldf/gldf-subset.xsd``): ratios within 0..1, efficacy 0..683 lm/W,
integer rated flux and rotations. A value the schema cannot hold is left out
with a warning.

:func:`format_gldf` writes one distribution as a product of one variant; a
distribution read from a GLDF container keeps that container's product
metadata and variant name (``meta.extra["gldf"]``).
"""

from __future__ import annotations

import datetime as _dt
import io
import uuid
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._version import __version__
from ..errors import InputError, LuxkitError
from ..photometry import (beam_angles, bug_rating, cie_flux_code, efficacy_lm_per_w,
                          input_watts, luminous_flux, output_ratios)
from .eulumdat_writer import ldt_bytes
from .ies_writer import WarningReport, ies_bytes

__all__ = ["format_gldf", "format_product", "ProductSpec", "VariantSpec", "EmitterSpec",
           "FORMAT_VERSION"]

#: GLDF FormatVersion written (major, minor, pre-release).
FORMAT_VERSION = ("1", "0", "3")
_SCHEMA_URL = "https://gldf.io/xsd/gldf/1.0.0-rc.3/gldf.xsd"


@dataclass
class EmitterSpec:
    """One emitter to write.

    ``dist`` is the photometry (needed for the descriptive photometry); ``data``
    (with ``content_type`` and ``file_name``) the file's bytes to embed as they
    are; ``url`` a photometry given by address (never fetched). Ratings in lm and
    W; ``rotation_deg`` is (X, Y, Z, G0); ``external_name`` the L3D
    light-emitting object.
    """

    dist: Any = None
    data: bytes | None = None
    content_type: str | None = None
    file_name: str | None = None
    url: str | None = None
    name: str | None = None
    rated_flux_lm: float | None = None
    input_power_w: float | None = None
    light_source: str | None = None
    cct_k: float | None = None
    cri: float | None = None
    emergency: str = "None"
    emergency_factor: float | None = None
    rotation_deg: tuple | None = None
    external_name: str | None = None


@dataclass
class VariantSpec:
    """One product variant to write: its id and name, its emitters, and optional product number and description."""
    id: str
    name: str
    emitters: list[EmitterSpec]
    product_number: str | None = None
    description: str | None = None


@dataclass
class ProductSpec:
    """A whole product: metadata, variants, and the L3D file (name, bytes) if any."""

    manufacturer: str | None
    name: str | None
    variants: list[VariantSpec]
    product_number: str | None = None
    description: str | None = None
    unique_id: str | None = None
    geometry: tuple[str, bytes] | None = None
    warnings: list[str] = field(default_factory=list)


def _sub(parent, tag: str, text=None, **attrs):
    e = ET.SubElement(parent, tag, {k.replace("_", "-"): str(v) for k, v in attrs.items()})
    if text is not None:
        e.text = str(text)
    return e


def _locale_el(parent, tag: str, text: str):
    _sub(_sub(parent, tag), "Locale", text, language="en")


def _fraction(x) -> str:
    return repr(round(float(x), 6))


def _bounded(d, tag: str, value, hi: float, report, what: str) -> None:
    """``<tag>value</tag>`` when 0 <= value <= hi (the schema's range), else a warning."""
    if value is None:
        return
    if 0.0 <= value <= hi:
        _sub(d, tag, _fraction(value))
    else:
        report.warn(f"GLDF {tag} holds 0..{hi:g}; {what} {value:.6g} not written")


def _descriptive(parent, dist, report) -> None:
    """``DescriptivePhotometry`` from luxkit's own photometry (fractions, degrees, lm/W)."""
    d = _sub(parent, "DescriptivePhotometry")
    r = output_ratios(dist)
    _bounded(d, "LightOutputRatio", r.lor, 1.0, report, "LOR")
    _bounded(d, "LuminousEfficacy", efficacy_lm_per_w(dist), 683.0, report, "the efficacy")
    _bounded(d, "DownwardFluxFraction", r.dff, 1.0, report, "DFF")
    _bounded(d, "DownwardLightOutputRatio", r.dlor, 1.0, report, "DLOR")
    _bounded(d, "UpwardLightOutputRatio", r.ulor, 1.0, report, "ULOR")
    beams = beam_angles(dist, planes_deg=[0.0, 90.0] if dist.photometric_type == "C" else None)
    for tag, values in (("TenthPeakDivergence", beams.field_deg),
                        ("HalfPeakDivergence", beams.beam_deg)):
        if len(values) >= 2 and np.all(np.isfinite(values[:2])):
            e = _sub(d, tag)
            _sub(e, "C0-C180", _fraction(values[0]))
            _sub(e, "C90-C270", _fraction(values[1]))
    _sub(d, "CIE-FluxCode", str(cie_flux_code(dist)))
    try:
        _sub(d, "LightDistributionBUG-Rating", str(bug_rating(dist)).replace(" ", "-"))
    except LuxkitError as exc:  # pragma: no cover (types with no BUG zones)
        report.note(f"no BUG rating: {exc}")


def _photometry_file(dist, report, stem: str) -> tuple[bytes, str, str]:
    """(bytes, content type, file name) of the photometry file to embed."""
    fmt = dist.meta.format
    if fmt not in ("ies", "ldt"):
        fmt = "ldt" if dist.photometric_type == "C" else "ies"
        report.note(f"photometry embedded as {'EULUMDAT' if fmt == 'ldt' else 'IES'} "
                    f"(GLDF holds ldc/eulumdat or ldc/ies)")
    data = (ldt_bytes(dist, report, file_name=stem[:8]) if fmt == "ldt"
            else ies_bytes(dist, report))
    return data, {"ldt": "ldc/eulumdat", "ies": "ldc/ies"}[fmt], f"{stem}.{fmt}"


def _safe_id(text: str, fallback: str) -> str:
    """An xs:ID (NCName): letters, digits, '-', '_', '.', not starting with a digit."""
    out = "".join(ch if ch.isascii() and (ch.isalnum() or ch in "-_.") else "_"
                  for ch in (text or ""))
    if not out or not (out[0].isalpha() or out[0] == "_"):
        out = f"{fallback}_{out}" if out else fallback
    return out


def _stem(text: str) -> str:
    return "".join(ch if ch.isascii() and (ch.isalnum() or ch in "-_.") else "_"
                   for ch in text) or "photometry"


class _Writer:
    """Builds product.xml and the member list of one container."""

    def __init__(self, spec: ProductSpec, report, stem: str):
        self.spec, self.report, self.stem = spec, report, stem
        self.members: dict[str, bytes] = {}
        self.files: list[tuple[str, str, str, str]] = []  # (id, content type, type, name)
        self.photometries: list[tuple[str, str, Any]] = []  # (id, file id, dist)
        self.sources: list[tuple[str, EmitterSpec]] = []
        self.emitters: list[tuple[str, str, str, EmitterSpec]] = []  # id, photometry, source
        self._by_source: dict[int, str] = {}

    def _file_name(self, wanted: str) -> str:
        name, k = wanted, 1
        while f"ldc/{name}".lower() in {m.lower() for m in self.members}:
            k += 1
            base, dot, ext = wanted.rpartition(".")
            name = f"{base}_{k}.{ext}" if dot else f"{wanted}_{k}"
        return name

    def photometry(self, e: EmitterSpec) -> str:
        """The Photometry id for an emitter (one per distinct photometry)."""
        key = id(e.data) if e.data is not None else id(e.dist) if e.dist is not None else None
        if key is not None and key in self._by_source:
            return self._by_source[key]
        k = len(self.photometries) + 1
        file_id = f"photometryFile{k if k > 1 else ''}"
        if e.url is not None:
            self.files.append((file_id, e.content_type or "ldc/eulumdat", "url", e.url))
        elif e.data is not None:
            name = self._file_name(e.file_name or f"{self.stem}_{k}.ldt")
            self.members[f"ldc/{name}"] = e.data
            self.files.append((file_id, e.content_type or "ldc/eulumdat", "localFileName",
                               name))
        else:
            if e.dist is None:
                raise InputError("a GLDF emitter needs a distribution, a file or a URL")
            stem = self.stem if k == 1 else f"{self.stem}_{k}"
            data, ctype, name = _photometry_file(e.dist, self.report, stem)
            name = self._file_name(name)
            self.members[f"ldc/{name}"] = data
            self.files.append((file_id, ctype, "localFileName", name))
        pid = f"photometry{k if k > 1 else ''}"
        self.photometries.append((pid, file_id, e.dist))
        if key is not None:
            self._by_source[key] = pid
        return pid

    def emitter(self, e: EmitterSpec) -> str:
        pid = self.photometry(e)
        k = len(self.emitters) + 1
        sid, eid = f"lightSource{k if k > 1 else ''}", f"emitter{k if k > 1 else ''}"
        self.sources.append((sid, e))
        self.emitters.append((eid, pid, sid, e))
        return eid


def _watts(e: EmitterSpec) -> float | None:
    if e.input_power_w is not None:
        return e.input_power_w
    return input_watts(e.dist) if e.dist is not None else None


def _rated(e: EmitterSpec) -> float | None:
    if e.rated_flux_lm is not None:
        return e.rated_flux_lm
    d = e.dist
    if d is None:
        return None
    return d.lamp_flux_lm if d.lamp_flux_lm else luminous_flux(d)


def _header(root, spec: ProductSpec, report) -> None:
    header = _sub(root, "Header")
    if not spec.manufacturer:
        report.warn("GLDF requires Header/Manufacturer; the source names none: written "
                    "'unknown'")
    _sub(header, "Manufacturer", spec.manufacturer or "unknown")
    major, minor, pre = FORMAT_VERSION
    _sub(header, "FormatVersion", major=major, minor=minor, pre_release=pre)
    _sub(header, "CreatedWithApplication", f"luxkit {__version__}")
    _sub(header, "GldfCreationTimeCode",
         _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
         .replace("+00:00", "Z"))
    _sub(header, "UniqueGldfId", str(uuid.uuid4()))


def _light_source(parent, sid: str, e: EmitterSpec, report) -> None:
    source = _sub(parent, "FixedLightSource", id=sid)
    _locale_el(source, "Name", e.light_source or e.name or "light source")
    watts = _watts(e)
    if watts is None:
        report.warn("GLDF FixedLightSource/RatedInputPower: the source gives no input power: "
                    "written 0")
    _sub(source, "RatedInputPower", repr(round(float(watts or 0.0), 6)))
    if e.cri is not None or e.cct_k is not None:
        colour = _sub(source, "ColorInformation")
        if e.cri is not None:
            if 0 <= e.cri <= 100:
                _sub(colour, "ColorRenderingIndex", str(int(round(e.cri))))
            else:
                report.warn(f"GLDF ColorRenderingIndex holds 0..100; {e.cri:g} not written")
        if e.cct_k is not None:
            _sub(colour, "CorrelatedColorTemperature", str(int(round(e.cct_k))))


def _emitter_el(parent, eid: str, pid: str, sid: str, e: EmitterSpec, report) -> None:
    attrs = {"emergencyBehaviour": e.emergency} if e.emergency != "None" else {}
    fixed = _sub(_sub(parent, "Emitter", id=eid), "FixedLightEmitter", **attrs)
    if e.name:
        _locale_el(fixed, "Name", e.name)
    if e.rotation_deg is not None and any(e.rotation_deg):
        rot = _sub(fixed, "Rotation")
        for axis, angle in zip(("X", "Y", "Z", "G0"), e.rotation_deg):
            a = float(angle) % 360.0
            if abs(a - round(a)) > 1e-9:
                report.warn(f"GLDF Rotation/{axis} holds whole degrees; {angle:g} written as "
                            f"{round(a) % 360}")
            _sub(rot, axis, str(int(round(a)) % 360))
    _sub(fixed, "PhotometryReference", photometryId=pid)
    _sub(fixed, "LightSourceReference", fixedLightSourceId=sid)
    rated = _rated(e)
    _sub(fixed, "RatedLuminousFlux", str(int(round(rated or 0.0))))
    if e.emergency != "None" and e.emergency_factor is not None:
        _bounded(fixed, "EmergencyBallastLumenFactor", e.emergency_factor, 1.0, report,
                 "the emergency ballast lumen factor")


def _variants(products, spec: ProductSpec, ids: dict, report, geometry_id: str | None) -> None:
    variants = _sub(products, "Variants")
    for v, refs in zip(spec.variants, ids.values()):
        el = _sub(variants, "Variant", id=_safe_id(v.id, "variant"))
        if v.product_number:
            _locale_el(el, "ProductNumber", v.product_number)
        _locale_el(el, "Name", v.name or v.id)
        if v.description:
            _locale_el(el, "Description", v.description)
        geometry = _sub(el, "Geometry")
        if len(refs) == 1 and (geometry_id is None or not refs[0][1]):
            _sub(geometry, "EmitterReference", emitterId=refs[0][0])
            continue
        model = _sub(geometry, "ModelGeometryReference", geometryId=geometry_id)
        for eid, external in refs:
            ref = _sub(model, "EmitterReference", emitterId=eid)
            _sub(ref, "EmitterObjectExternalName", external or eid)


def format_product(spec: ProductSpec, *, report=None, name: str = "photometry") -> bytes:
    """The bytes of a GLDF container holding every variant of ``spec`` (module docstring).

    Raises
    ------
    InputError
        A variant with no emitter, or with several emitters and no L3D geometry to
        place them (the schema then allows one emitter reference).
    """
    report = report if report is not None else WarningReport()
    if not spec.variants:
        raise InputError("a GLDF product needs at least one variant, found none")
    w = _Writer(spec, report, _stem(name))
    ids: dict[str, list[tuple[str, str | None]]] = {}
    for v in spec.variants:
        if not v.emitters:
            raise InputError(f"variant {v.id!r} has no emitter to write")
        if len(v.emitters) > 1 and spec.geometry is None:
            raise InputError(f"variant {v.id!r} has {len(v.emitters)} emitters: GLDF places "
                             "several emitters through a model geometry (L3D), and there is "
                             "none; combine them into one distribution first")
        ids[v.id] = [(w.emitter(e), e.external_name) for e in v.emitters]

    root = ET.Element("Root", {"xmlns:xsi": "http://www.w3.org/2001/XMLSchema-instance",
                               "xsi:noNamespaceSchemaLocation": _SCHEMA_URL})
    _header(root, spec, report)
    general = _sub(root, "GeneralDefinitions")
    files = _sub(general, "Files")
    for fid, ctype, kind, fname in w.files:
        _sub(files, "File", fname, id=fid, contentType=ctype, type=kind)
    geometry_id = None
    if spec.geometry is not None:
        gname, gdata = spec.geometry
        w.members[f"geo/{gname}"] = gdata
        _sub(files, "File", gname, id="geometryFile", contentType="geo/l3d",
             type="localFileName")
        geometry_id = "geometry"
    photometries = _sub(general, "Photometries")
    for pid, fid, dist in w.photometries:
        p = _sub(photometries, "Photometry", id=pid)
        _sub(p, "PhotometryFileReference", fileId=fid)
        if dist is not None:
            _descriptive(p, dist, report)
    sources = _sub(general, "LightSources")
    for sid, e in w.sources:
        _light_source(sources, sid, e, report)
    emitters = _sub(general, "Emitters")
    for eid, pid, sid, e in w.emitters:
        _emitter_el(emitters, eid, pid, sid, e, report)
    if geometry_id is not None:
        g = _sub(_sub(general, "Geometries"), "ModelGeometry", id=geometry_id)
        _sub(g, "GeometryFileReference", fileId="geometryFile")

    products = _sub(root, "ProductDefinitions")
    pm = _sub(products, "ProductMetaData")
    title = spec.name or "luminaire"
    _sub(pm, "UniqueProductId", spec.unique_id or spec.product_number or title)
    _locale_el(pm, "ProductNumber", spec.product_number or title)
    _locale_el(pm, "Name", title)
    if spec.description:
        _locale_el(pm, "Description", spec.description)
    _variants(products, spec, ids, report, geometry_id)
    for message in spec.warnings:
        report.warn(message)
    ET.indent(root, space=" ")
    product_xml = ('<?xml version="1.0" encoding="UTF-8"?>\n'
                   + ET.tostring(root, encoding="unicode") + "\n").encode("utf-8")
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as z:
        z.writestr("product.xml", product_xml)
        for member, data in w.members.items():
            z.writestr(member, data)
    return buf.getvalue()


def _spec_of(dist) -> ProductSpec:
    """A one-variant product of ``dist``; a distribution read from GLDF keeps its product."""
    meta = dist.meta
    g = meta.extra.get("gldf") or {}
    luminaire = meta.luminaire
    emitter = EmitterSpec(dist=dist, light_source=(meta.lamps[0].lamp_type if meta.lamps
                                                   and meta.lamps[0].lamp_type else luminaire))
    if len(g.get("emitters") or []) == 1:
        e = g["emitters"][0]
        emitter.rated_flux_lm = e.get("rated_flux_lm")
    variant = VariantSpec(g.get("variant") or "variant-1",
                          g.get("variant_name") or luminaire or "luminaire", [emitter])
    warnings = [] if (luminaire or g.get("product")) else [
        "the source names no luminaire: product and variant named 'luminaire'"]
    number = g.get("product_number") or meta.keywords.get("LUMCAT") or meta.luminaire_number
    return ProductSpec(g.get("manufacturer") or meta.manufacturer,
                       g.get("product") or luminaire, [variant], product_number=number,
                       unique_id=number, warnings=warnings)


def format_gldf(dist, *, report=None, name: str = "photometry") -> bytes:
    """The bytes of a GLDF container holding ``dist`` as one variant with one emitter.

    Parameters
    ----------
    dist : Distribution
    report : ConversionReport-like, optional
        Receives each default and loss (``warn``) and changes of form (``note``).
    name : str
        Base name of the embedded file (``ldc/<name>.ldt``).
    """
    return format_product(_spec_of(dist), report=report, name=name)
