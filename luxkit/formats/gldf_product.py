"""GLDF ``product.xml``: the product model, resolved from the XML (no archive access).

What :mod:`luxkit.formats.gldf` reads out of a container's ``product.xml``,
following **Variant -> Emitter -> (Equipment ->) LightSource / Photometry -> File**
(the GLDF 1.0 schema, gldf.io); see that module's docstring for the rules.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from ..errors import InputError, ParseWarning, quote
from ._tokens import parse_number
from ._xml import XmlDocument, local_name

__all__ = ["GldfFile", "GldfEmitter", "GldfVariant", "GldfProduct", "product_from_xml",
           "safe_member_name", "variant_colour", "EMERGENCY_BEHAVIOURS"]

@dataclass(frozen=True)
class GldfFile:
    """A ``File`` of ``GeneralDefinitions/Files``.

    ``kind`` is ``"localFileName"`` or ``"url"``; ``member`` is the archive path
    (None for a URL or a missing member).
    """

    id: str
    content_type: str
    kind: str
    name: str
    member: str | None = None
    language: str | None = None


#: ``emergencyBehaviour`` values (GLDF 1.0): normal light only, both, emergency only.
EMERGENCY_BEHAVIOURS = ("None", "Combined", "EmergencyOnly")


@dataclass(frozen=True)
class GldfEmitter:
    """One emitter reference of a variant, resolved to its photometry and ratings.

    Attributes
    ----------
    id : str
        The ``Emitter`` id.
    kind : str or None
        ``FixedLightEmitter``, ``ChangeableLightEmitter``, ``LightEmitter`` (0.9),
        ``MultiChannelLightEmitter``, ``SensorEmitter``; None when the id is not defined.
    external_name : str or None
        ``EmitterObjectExternalName``: the light-emitting object of the L3D model.
    photometry_id, file : the photometry and its ``File`` (None: no photometry).
    rated_flux_lm, input_power_w : float or None
        Rated luminous flux (emitter, else equipment, else light source) and input
        power (equipment, else light source).
    light_source, cct_k, cri : the light source's name, ``CorrelatedColorTemperature``
        (K) and ``ColorRenderingIndex``.
    emergency : str
        ``emergencyBehaviour``: one of :data:`EMERGENCY_BEHAVIOURS` (default None).
    emergency_factor, emergency_flux_lm : float or None
        ``EmergencyBallastLumenFactor`` / ``EmergencyRatedLuminousFlux`` (emitter,
        equipment or light source).
    rotation_deg : (X, Y, Z, G0) or None
        The emitter's ``Rotation`` in degrees.
    alternatives : int
        Light emitters in the ``Emitter`` (the schema: interchangeable); the first
        with photometry is the one resolved.
    """

    id: str
    kind: str | None = None
    name: str | None = None
    external_name: str | None = None
    photometry_id: str | None = None
    file: GldfFile | None = None
    rated_flux_lm: float | None = None
    input_power_w: float | None = None
    light_source: str | None = None
    cct_k: float | None = None
    cri: float | None = None
    emergency: str = "None"
    emergency_factor: float | None = None
    emergency_flux_lm: float | None = None
    rotation_deg: tuple[float, float, float, float] | None = None
    descriptive: dict = field(default_factory=dict)
    alternatives: int = 1

    @property
    def photometric(self) -> bool:
        """True when the emitter has a photometry file (local or URL)."""
        return self.file is not None

    @property
    def normal(self) -> bool:
        """True when the emitter gives normal light (emergencyBehaviour None or Combined)."""
        return self.emergency != "EmergencyOnly"


@dataclass(frozen=True)
class GldfVariant:
    """A variant: its emitters, and what its first photometric emitter resolves to.

    ``emitters`` holds every emitter reference in document order (an emitter used
    at two light-emitting objects appears twice). ``emitter_id``, ``photometry_id``,
    ``file`` and ``descriptive`` are the first photometric emitter's; ``rated_flux_lm``
    and ``input_power_w`` are the sums over the emitters that give normal light
    (None when one of them has none). ``geometry_id`` / ``geometry_files`` name the
    variant's model geometry (``geo/l3d`` files first). ``warnings`` are the
    product.xml warnings that concern this variant; :attr:`GldfProduct.warnings`
    holds all.
    """

    id: str
    name: str
    emitter_ids: tuple[str, ...]
    emitter_id: str | None = None
    photometry_id: str | None = None
    file: GldfFile | None = None
    rated_flux_lm: float | None = None
    input_power_w: float | None = None
    descriptive: dict = field(default_factory=dict)
    warnings: tuple[ParseWarning, ...] = ()
    emitters: tuple[GldfEmitter, ...] = ()
    product_number: str | None = None
    description: str | None = None
    gtin: str | None = None
    geometry_id: str | None = None
    geometry_files: tuple[GldfFile, ...] = ()

    @property
    def photometric_emitters(self) -> tuple[GldfEmitter, ...]:
        """The variant's emitters that have photometry."""
        return tuple(e for e in self.emitters if e.photometric)


@dataclass
class GldfProduct:
    """What ``product.xml`` says, resolved (see the module docstring)."""

    path: str
    manufacturer: str | None
    format_version: str
    name: str | None
    product_number: str | None
    files: dict[str, GldfFile]
    variants: list[GldfVariant]
    warnings: list[ParseWarning]
    description: str | None = None
    unique_id: str | None = None

    def variant(self, key=None) -> GldfVariant:
        """A variant by id, name or 1-based number (or a :class:`GldfVariant` of this
        product); default the first."""
        if not self.variants:
            raise InputError(f"{self.path}: the container has no variants")
        if key is None:
            return self.variants[0]
        if isinstance(key, GldfVariant):
            return key
        if isinstance(key, int) and not isinstance(key, bool):
            if 1 <= key <= len(self.variants):
                return self.variants[key - 1]
        else:
            for v in self.variants:
                if key in (v.id, v.name):
                    return v
            text = str(key).strip()
            if text.isascii() and text.isdigit() and 1 <= int(text) <= len(self.variants):
                return self.variants[int(text) - 1]  # a number given as text (--variant 2)
        names = ", ".join(quote(v.id) for v in self.variants[:10]) + \
            (", ..." if len(self.variants) > 10 else "")
        raise InputError(f"{self.path}: variant must be one of {names} (or 1.."
                         f"{len(self.variants)}), found {key!r}")



def safe_member_name(name: str) -> str | None:
    """The normalised archive path, or None if it would leave the archive's folder."""
    n = name.replace("\\", "/")
    if n.startswith("/") or (len(n) > 1 and n[1] == ":") or "\x00" in n:
        return None
    parts = [p for p in n.split("/") if p not in ("", ".")]
    if any(p == ".." for p in parts):
        return None
    return "/".join(parts)


# ---------------------------------------------------------------------------
# product.xml
# ---------------------------------------------------------------------------

def _kids(elem, name: str) -> list:
    return [c for c in elem if local_name(c.tag) == name] if elem is not None else []


def _kid(elem, name: str):
    found = _kids(elem, name)
    return found[0] if found else None


def _text(elem) -> str | None:
    if elem is None:
        return None
    t = (elem.text or "").strip()
    return t or None


def _locale(elem) -> str | None:
    """The first ``Locale`` text (English preferred) of a translatable element."""
    if elem is None:
        return None
    locales = _kids(elem, "Locale")
    for loc in locales:
        if (loc.get("language") or "").lower().startswith("en") and _text(loc):
            return _text(loc)
    return next((_text(loc) for loc in locales if _text(loc)), _text(elem))


def _number(doc: XmlDocument, elem) -> float | None:
    text = _text(elem)
    if text is None:
        return None
    x = parse_number(text)  # ASCII digits, finite
    if x is None:
        doc.warn(elem, f"expected a number, found {quote(text)}; ignored")
        return None
    if x < 0:
        doc.warn(elem, f"expected a number >= 0, found {quote(text)}; ignored")
        return None
    return x


def _index(doc: XmlDocument, root, section: str, names: tuple[str, ...]) -> dict:
    """id -> element for the elements ``names`` of ``GeneralDefinitions/<section>``.

    Raises
    ------
    ParseError
        Two elements of the section with one id (the schema's ids are unique; a
        reference to it would be ambiguous).
    """
    block = _kid(_kid(root, "GeneralDefinitions"), section)
    out: dict = {}
    for child in (block if block is not None else []):
        key = child.get("id")
        if local_name(child.tag) in names and key:
            if key in out:
                line, _ = doc.position(out[key])
                raise doc.error(child, f"expected unique ids in {section}, found id "
                                       f"{quote(key)} again (first at line {line})")
            out[key] = child
    return out


def _files(doc: XmlDocument, root, path: str, members
           ) -> tuple[dict[str, GldfFile], dict[str, tuple[ParseWarning, ...]]]:
    """The ``File`` entries by id, and the warnings each gave."""
    out, told = {}, {}
    for f in _index(doc, root, "Files", ("File",)).values():
        mark = len(doc.warnings)
        kind = f.get("type") or "localFileName"
        ctype = f.get("contentType") or "other"
        name = _text(f) or ""
        member = None
        if kind == "localFileName":
            safe = safe_member_name(name)
            if safe is None or not name:
                raise InputError(f"{path}: refused: File {quote(f.get('id'))} names "
                                 f"{quote(name)}, which would be outside the archive")
            folder = ctype.split("/")[0]
            for cand in (f"{folder}/{safe}", safe):
                if cand in members:
                    member = cand
                    break
            if member is None:
                doc.warn(f, f"File {quote(f.get('id'))}: no archive member {folder}/{safe}")
        out[f.get("id")] = GldfFile(f.get("id"), ctype, kind, name, member, f.get("language"))
        told[f.get("id")] = tuple(doc.warnings[mark:])
    return out, told


class _Defs:
    """The ``GeneralDefinitions`` of a product by id, and each emitter resolved once."""

    def __init__(self, doc: XmlDocument, root, files: dict[str, GldfFile]):
        self.doc, self.files = doc, files
        self.photometries = _index(doc, root, "Photometries", ("Photometry",))
        self.sources = _index(doc, root, "LightSources", ("FixedLightSource",
                                                          "ChangeableLightSource",
                                                          "LightSource",
                                                          "MultiChannelLightSource"))
        self.equipments = _index(doc, root, "Equipments", ("Equipment",))
        self.emitters = _index(doc, root, "Emitters", ("Emitter",))
        self.geometries = _index(doc, root, "Geometries", ("ModelGeometry", "SimpleGeometry"))
        self._resolved: dict[str, GldfEmitter] = {}

    def emitter(self, eid: str) -> GldfEmitter:
        if eid not in self._resolved:
            self._resolved[eid] = _resolve(self, eid)
        return self._resolved[eid]

    def geometry_files(self, gid: str | None) -> tuple[GldfFile, ...]:
        g = self.geometries.get(gid) if gid else None
        found = [self.files[r.get("fileId")] for r in _kids(g, "GeometryFileReference")
                 if r.get("fileId") in self.files]
        return tuple(sorted(found, key=lambda f: f.content_type.lower() != "geo/l3d"))


def _references(v) -> tuple[list[tuple[str, str | None]], str | None]:
    """The variant's emitter references (id, external name) in document order, and its
    model geometry id. Under ``GeometryReferences`` (one variant at two levels of detail)
    the model geometry's references are used, else the simple geometry's."""
    geometry = _kid(v, "Geometry")
    scope = geometry
    refs_block = _kid(geometry, "GeometryReferences")
    if refs_block is not None:
        model = _kid(refs_block, "ModelGeometryReference")
        scope = model if model is not None and _kids(model, "EmitterReference") \
            else _kid(refs_block, "SimpleGeometryReference")
    model_ref = _kid(geometry, "ModelGeometryReference") if refs_block is None else \
        _kid(refs_block, "ModelGeometryReference")
    gid = model_ref.get("geometryId") if model_ref is not None else None
    elems = [scope] if scope is not None and scope.get("emitterId") else []
    elems += [e for e in (scope.iter() if scope is not None else v.iter())
              if e is not scope and e.get("emitterId")]
    if scope is not None and not elems:
        elems = [e for e in v.iter() if e.get("emitterId")]
    return [(e.get("emitterId"), _text(_kid(e, "EmitterObjectExternalName")))
            for e in elems], gid


def _variants(doc: XmlDocument, root, files: dict[str, GldfFile],
              file_warnings: dict[str, tuple[ParseWarning, ...]]) -> list[GldfVariant]:
    defs = _Defs(doc, root, files)
    products = _kid(root, "ProductDefinitions")
    out: list[GldfVariant] = []
    for v in _kids(_kid(products, "Variants"), "Variant"):
        mark = len(doc.warnings)
        refs, gid = _references(v)
        emitters = []
        for eid, external in refs:
            if eid not in defs.emitters:
                doc.warn(v, f"variant {quote(v.get('id'))}: emitter {quote(eid)} is not "
                            "defined")
            e = defs.emitter(eid)
            emitters.append(replace(e, external_name=external) if external else e)
        first = next((e for e in emitters if e.photometric), None)
        normal = [e for e in emitters if e.photometric and e.normal]
        told = tuple(doc.warnings[mark:])
        for f in {e.file.id for e in emitters if e.file is not None}:
            told += file_warnings.get(f, ())
        out.append(GldfVariant(
            v.get("id") or f"variant-{len(out) + 1}",
            _locale(_kid(v, "Name")) or v.get("id") or "",
            tuple(eid for eid, _ in refs),
            emitter_id=first.id if first else None,
            photometry_id=first.photometry_id if first else None,
            file=first.file if first else None,
            rated_flux_lm=_total([e.rated_flux_lm for e in normal]),
            input_power_w=_total([e.input_power_w for e in normal]),
            descriptive=dict(first.descriptive) if first else {},
            warnings=told, emitters=tuple(emitters),
            product_number=_locale(_kid(v, "ProductNumber")),
            description=_locale(_kid(v, "Description")), gtin=_text(_kid(v, "GTIN")),
            geometry_id=gid, geometry_files=defs.geometry_files(gid)))
    return out


def _total(values: list[float | None]) -> float | None:
    known = [x for x in values if x is not None]
    return float(sum(known)) if values and len(known) == len(values) else None


def _first_number(doc, elems, tag: str) -> float | None:
    return next((x for x in (_number(doc, _kid(e, tag)) for e in elems) if x is not None),
                None)


_LIGHT_EMITTERS = ("FixedLightEmitter", "ChangeableLightEmitter", "LightEmitter")


def _resolve(defs: _Defs, eid: str) -> GldfEmitter:
    """One emitter: its first light emitter with photometry, its light source, ratings."""
    doc = defs.doc
    emitter = defs.emitters.get(eid)
    if emitter is None:
        return GldfEmitter(eid)
    kinds = [k for k in emitter if local_name(k.tag) in _LIGHT_EMITTERS
             or local_name(k.tag) in ("MultiChannelLightEmitter", "SensorEmitter")]
    if not kinds:
        return GldfEmitter(eid)
    chosen = next((k for k in kinds if local_name(k.tag) in _LIGHT_EMITTERS
                   and _photometry_id(k)), kinds[0])
    name = local_name(chosen.tag)
    if len(kinds) > 1:
        doc.warn(emitter, f"emitter {quote(eid)} has {len(kinds)} interchangeable light "
                          f"emitters; the first with photometry ({name}) is read")
    base = GldfEmitter(eid, name, _locale(_kid(chosen, "Name")), alternatives=len(kinds))
    photometry_id = _photometry_id(chosen) if name in _LIGHT_EMITTERS else None
    if not photometry_id:
        return base
    equipment_ref = _kid(chosen, "EquipmentReference")
    equipment = defs.equipments.get(equipment_ref.get("equipmentId")
                                    if equipment_ref is not None
                                    else chosen.get("equipmentId"))
    source_ref = _kid(chosen, "LightSourceReference")
    if source_ref is None and equipment is not None:
        source_ref = _kid(equipment, "LightSourceReference")
    source = None
    if source_ref is not None:
        sid = (source_ref.get("fixedLightSourceId")
               or source_ref.get("changeableLightSourceId") or source_ref.get("lightSourceId"))
        source = defs.sources.get(sid)
    colour = _kid(source, "ColorInformation")
    behaviour = chosen.get("emergencyBehaviour") or "None"
    if behaviour not in EMERGENCY_BEHAVIOURS:
        doc.warn(chosen, f"expected emergencyBehaviour None, Combined or EmergencyOnly, found "
                         f"{quote(behaviour)}; read as None")
        behaviour = "None"
    file, descriptive = _photometry(defs, chosen, photometry_id)
    return replace(
        base, photometry_id=photometry_id, file=file, descriptive=descriptive,
        rated_flux_lm=_first_number(doc, (chosen, equipment, source), "RatedLuminousFlux"),
        input_power_w=_first_number(doc, (equipment, source), "RatedInputPower"),
        light_source=_locale(_kid(source, "Name")),
        cct_k=_number(doc, _kid(colour, "CorrelatedColorTemperature")),
        cri=_number(doc, _kid(colour, "ColorRenderingIndex")),
        emergency=behaviour,
        emergency_factor=_first_number(doc, (chosen, equipment, source),
                                       "EmergencyBallastLumenFactor"),
        emergency_flux_lm=_first_number(doc, (chosen, equipment, source),
                                        "EmergencyRatedLuminousFlux"),
        rotation_deg=_rotation(doc, _kid(chosen, "Rotation")))


def _photometry_id(kind) -> str | None:
    ref = _kid(kind, "PhotometryReference")
    return ref.get("photometryId") if ref is not None else kind.get("photometryId")


def _photometry(defs: _Defs, kind, photometry_id: str) -> tuple[GldfFile | None, dict]:
    photometry = defs.photometries.get(photometry_id)
    if photometry is None:
        defs.doc.warn(kind, f"photometry {photometry_id!r} is not defined")
        return None, {}
    fref = _kid(photometry, "PhotometryFileReference")
    file = defs.files.get(fref.get("fileId")) if fref is not None else None
    descriptive: dict = {}
    desc = _kid(photometry, "DescriptivePhotometry")
    for d in (desc if desc is not None else []):
        if len(d):
            for sub in d:
                descriptive[f"{local_name(d.tag)}/{local_name(sub.tag)}"] = _text(sub)
        else:
            descriptive[local_name(d.tag)] = _text(d)
    return file, descriptive


def _rotation(doc, elem) -> tuple[float, float, float, float] | None:
    if elem is None:
        return None
    values = tuple(_number(doc, _kid(elem, axis)) or 0.0 for axis in ("X", "Y", "Z", "G0"))
    return values if any(values) else None  # type: ignore[return-value]


def product_from_xml(doc: XmlDocument, path: str, members) -> GldfProduct:
    """The resolved product of a parsed ``product.xml`` (``members``: the archive's member
    names, ``path``: the container, for messages)."""
    root = doc.root
    if local_name(root.tag) != "Root":
        raise doc.error(root, f"expected the GLDF root element <Root>, found "
                              f"<{local_name(root.tag)}>")
    header = _kid(root, "Header")
    if header is None:
        raise doc.error(root, "expected a <Header>, found none")
    fv = _kid(header, "FormatVersion")
    if fv is not None and fv.get("major") is not None:
        version = f"{fv.get('major')}.{fv.get('minor', '0')}"
        if fv.get("pre-release"):
            version += f".0-rc.{fv.get('pre-release')}"
    else:
        version = _text(fv) or "unknown"
    general = tuple(doc.warnings)  # the document's own (a namespace read leniently)
    files, file_warnings = _files(doc, root, path, members)
    meta = _kid(_kid(root, "ProductDefinitions"), "ProductMetaData")
    variants = _variants(doc, root, files, file_warnings)
    if general:
        variants = [replace(v, warnings=general + v.warnings) for v in variants]
    return GldfProduct(path, _text(_kid(header, "Manufacturer")), version,
                       _locale(_kid(meta, "Name")), _locale(_kid(meta, "ProductNumber")),
                       files, variants, doc.warnings,
                       description=_locale(_kid(meta, "Description")),
                       unique_id=_text(_kid(meta, "UniqueProductId")))


def variant_colour(doc: XmlDocument, v: GldfVariant, files: dict[str, GldfFile],
                   member_text) -> dict:
    """The spectrum and declared colour of the light source of variant ``v``
    (:func:`luxkit.formats.gldf.light_source_colour`, which opens the container);
    ``member_text(member)`` gives an archive member as text (a spectrum file)."""
    root = doc.root
    kinds = list(_index(doc, root, "Emitters", ("Emitter",)).get(v.emitter_id or "", []))
    equipments = _index(doc, root, "Equipments", ("Equipment",))
    refs = [_kid(k, "LightSourceReference") for k in kinds] + [
        _kid(equipments.get(r.get("equipmentId")), "LightSourceReference")
        for k in kinds for r in _kids(k, "EquipmentReference")]
    ids = [r.get("fixedLightSourceId") or r.get("changeableLightSourceId")
           or r.get("lightSourceId") for r in refs if r is not None]
    sources = _index(doc, root, "LightSources", ("FixedLightSource", "ChangeableLightSource",
                                                 "LightSource"))
    source_id = next((i for i in ids if i in sources), None)
    source = sources.get(source_id or "")
    info = _kid(source, "ColorInformation")
    tm30 = next((c for c in (info if info is not None else [])
                 if local_name(c.tag).startswith("IES-TM-30")), None)
    out: dict = {"light_source": source_id, "spectrum": None, "spectrum_file": None,
                 "declared": {"cct_k": _number(doc, _kid(info, "CorrelatedColorTemperature")),
                              "ra": _number(doc, _kid(info, "ColorRenderingIndex")),
                              "rf": _number(doc, _kid(tm30, "Rf")),
                              "rg": _number(doc, _kid(tm30, "Rg")),
                              "melanopic_factor": _number(doc, _kid(info, "MelanopicFactor"))}}
    ref = _kid(source, "SpectrumReference")
    spectrum = _index(doc, root, "Spectrums", ("Spectrum",)).get(
        ref.get("spectrumId") if ref is not None else "")
    file_ref = _kid(spectrum, "SpectrumFileReference")
    if spectrum is not None and file_ref is not None:
        f = files.get(file_ref.get("fileId"))
        if f is not None and f.member is not None:
            out["spectrum_file"] = {"id": spectrum.get("id"), "name": f.member,
                                    "text": member_text(f.member)}
        else:
            doc.warn(file_ref, f"spectrum file {quote(file_ref.get('fileId'))} is not in "
                               "the archive")
    elif spectrum is not None:
        pairs = [(parse_number((i.get("wavelength") or "").strip()),
                  parse_number(_text(i) or "")) for i in _kids(spectrum, "Intensity")]
        good = [(w, x) for w, x in pairs if w is not None and x is not None]
        if len(good) < len(pairs):
            doc.warn(spectrum, f"{len(pairs) - len(good)} <Intensity> values of spectrum "
                               f"{quote(spectrum.get('id'))} are not numbers; left out")
        out["spectrum"] = {"id": spectrum.get("id"), "wavelengths_nm": [w for w, _ in good],
                           "values": [x for _, x in good]}
    out["warnings"] = [str(w) for w in doc.warnings]
    return out
