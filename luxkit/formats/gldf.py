"""GLDF (Global Lighting Data Format) containers: list, read, extract, write.

A GLDF file is a zip archive with ``product.xml`` at its root and the assets in
folders named after the first part of each file's ``contentType`` (``ldc/``
for photometry, ``geo/``, ``image/``, ...). Photometry is found by following
**Variant -> Emitter -> (Equipment ->) LightSource / Photometry -> File**
(the GLDF 1.0 schema, gldf.io):

- ``Variant``: every ``emitterId`` under it (``Geometry/EmitterReference``,
  ``SimpleGeometryReference``, ``ModelGeometryReference/EmitterReference``, or
  the 0.9 ``EmitterReference`` directly under the variant);
- ``Emitter``: ``FixedLightEmitter`` (``PhotometryReference``,
  ``LightSourceReference fixedLightSourceId``, ``RatedLuminousFlux``),
  ``ChangeableLightEmitter`` (``PhotometryReference``, ``EquipmentReference``),
  0.9 ``LightEmitter photometryId equipmentId``; sensor and multi-channel
  emitters carry no single photometry and are listed only;
- rated flux: the emitter's ``RatedLuminousFlux``, else the equipment's (0.9),
  else the light source's; input power: the equipment's ``RatedInputPower``,
  else the light source's;
- ``Photometry``: ``PhotometryFileReference fileId`` -> ``File`` (``type``
  ``localFileName``: a member ``<folder>/<name>``; ``url``: listed, **never
  fetched**).

:func:`read_gldf` returns the :class:`~luxkit.Distribution` of a variant's
photometry file, read by luxkit's own LDT/IES/TM-33 reader (``meta.format`` is
that file's); ``meta.extra["gldf"]`` names the container, variant, emitter,
file, rated flux and input power. A relative file is **not** rescaled to the
variant's rated flux; when the two differ a warning says so.

Zip safety (every limit is checked on the archive's directory **before**
anything is decompressed):

- a member name that is absolute, has a drive letter or a ``..`` part (it
  would land outside the archive's folder when extracted) refuses the whole
  container, and so does a ``File`` name that would;
- at most :data:`MAX_MEMBERS` members, a member read at most
  :data:`MAX_MEMBER_BYTES` uncompressed, all members read together at most
  :data:`MAX_TOTAL_BYTES`, and no member larger than 1 MiB whose declared
  size is more than :data:`MAX_RATIO` times its compressed size (a zip bomb);
  reading never goes past the declared size, and the CRC is checked;
- a damaged archive (not a zip, truncated, bad CRC, unsupported compression,
  encrypted) is an :class:`~luxkit.errors.InputError` naming the container.

:func:`format_gldf` writes a minimal container: ``Header`` (FormatVersion
1.0.0-rc.3, a fresh UUID), one file under ``ldc/``, one ``Photometry`` with the
``DescriptivePhotometry`` luxkit computes (LOR, DLOR, ULOR, DFF, efficacy,
half- and tenth-peak divergence, CIE flux code, BUG rating), one
``FixedLightSource``, one ``FixedLightEmitter`` and one ``Variant``.
"""

from __future__ import annotations

import datetime as _dt
import io
import os
import posixpath
import stat
import uuid
import xml.etree.ElementTree as ET
import zipfile
import zlib
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .._io import write_atomic
from .._version import __version__
from ..errors import InputError, LuxkitError, ParseWarning
from ..photometry import (beam_angles, bug_rating, cie_flux_code, efficacy_lm_per_w,
                          input_watts, luminous_flux, output_ratios)
from ._tokens import decode
from ._xml import XmlDocument, local_name, parse_xml
from .eulumdat import parse_ldt
from .eulumdat_writer import ldt_bytes
from .ies import parse_ies
from .ies_writer import WarningReport, ies_bytes

__all__ = ["GldfFile", "GldfVariant", "GldfProduct", "open_gldf", "read_gldf", "gldf_info",
           "extract_photometry", "format_gldf", "is_gldf", "MAX_MEMBERS", "MAX_MEMBER_BYTES",
           "MAX_TOTAL_BYTES", "MAX_RATIO", "MAX_ARCHIVE_BYTES"]

#: Most members a container may list.
MAX_MEMBERS = 10_000
#: Largest uncompressed member luxkit reads (product.xml or a photometry file), bytes.
MAX_MEMBER_BYTES = 64 * 2 ** 20
#: Most uncompressed bytes read from one container in all, bytes.
MAX_TOTAL_BYTES = 256 * 2 ** 20
#: Largest declared uncompressed / compressed size of a member over 1 MiB.
MAX_RATIO = 200
#: Largest container file, bytes.
MAX_ARCHIVE_BYTES = 2 ** 30
_RATIO_FLOOR = 2 ** 20
#: contentType -> luxkit reader format.
_LDC_FORMATS = {"ldc/eulumdat": "ldt", "ldc/ies": "ies", "ldc/iesxml": None}
_FORMAT_VERSION = ("1", "0", "3")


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


@dataclass(frozen=True)
class GldfVariant:
    """A variant and what its first photometric emitter resolves to."""

    id: str
    name: str
    emitter_ids: tuple[str, ...]
    emitter_id: str | None = None
    photometry_id: str | None = None
    file: GldfFile | None = None
    rated_flux_lm: float | None = None
    input_power_w: float | None = None
    descriptive: dict = field(default_factory=dict)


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

    def variant(self, key=None) -> GldfVariant:
        """A variant by id, name or 1-based number; default the first."""
        if not self.variants:
            raise InputError(f"{self.path}: the container has no variants")
        if key is None:
            return self.variants[0]
        if isinstance(key, int) and not isinstance(key, bool):
            if 1 <= key <= len(self.variants):
                return self.variants[key - 1]
        else:
            for v in self.variants:
                if key in (v.id, v.name):
                    return v
        names = ", ".join(repr(v.id) for v in self.variants)
        raise InputError(f"{self.path}: variant must be one of {names} (or 1.."
                         f"{len(self.variants)}), found {key!r}")


# ---------------------------------------------------------------------------
# the archive
# ---------------------------------------------------------------------------

def is_gldf(data: bytes) -> bool:
    """True if ``data`` starts like a zip archive (GLDF containers are zips).

    >>> is_gldf(b"PK\\x03\\x04rest"), is_gldf(b"IESNA:LM-63-2002")
    (True, False)
    """
    return data[:4] == b"PK\x03\x04"


def _safe_member_name(name: str) -> str | None:
    """The normalised archive path, or None if it would leave the archive's folder."""
    n = name.replace("\\", "/")
    if n.startswith("/") or (len(n) > 1 and n[1] == ":") or "\x00" in n:
        return None
    parts = [p for p in n.split("/") if p not in ("", ".")]
    if any(p == ".." for p in parts):
        return None
    return "/".join(parts)


class _Archive:
    """A zip opened with the checks of the module docstring."""

    def __init__(self, path: str | os.PathLike):
        self.path = str(path)
        p = Path(path)
        try:
            st = os.stat(p)
        except FileNotFoundError:
            raise InputError(f"{p}: no such file") from None
        except OSError as exc:
            raise InputError(f"{p}: cannot read ({exc.strerror or exc})") from None
        if not stat.S_ISREG(st.st_mode):
            raise InputError(f"{p}: expected a GLDF container (a regular file), found "
                             "something else")
        if st.st_size > MAX_ARCHIVE_BYTES:
            raise InputError(f"{p}: expected a GLDF container of at most "
                             f"{MAX_ARCHIVE_BYTES >> 20} MB, found {st.st_size >> 20} MB")
        try:
            self.zip = zipfile.ZipFile(p)
            infos = self.zip.infolist()
        except (zipfile.BadZipFile, zipfile.LargeZipFile, OSError, EOFError, ValueError,
                NotImplementedError) as exc:
            raise self.damaged(exc) from None
        if len(infos) > MAX_MEMBERS:
            raise InputError(f"{p}: expected at most {MAX_MEMBERS} archive members, found "
                             f"{len(infos)}")
        self.members: dict[str, zipfile.ZipInfo] = {}
        for info in infos:
            safe = _safe_member_name(info.filename)
            if safe is None:
                raise InputError(f"{p}: refused: the archive member {info.filename!r} would "
                                 "be outside the archive's folder when extracted")
            if not info.is_dir():
                self.members.setdefault(safe, info)
        self.read_total = 0

    def damaged(self, exc: BaseException) -> InputError:
        reason = str(exc) or type(exc).__name__
        return InputError(f"{self.path}: expected a GLDF container (a zip archive), found a "
                          f"damaged or unreadable archive ({reason})")

    def close(self) -> None:
        self.zip.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def read(self, member: str) -> bytes:
        """The bytes of a member, within the size and ratio limits (checked first)."""
        info = self.members.get(member)
        if info is None:
            raise InputError(f"{self.path}: expected the archive member {member!r}, found none")
        size, packed = info.file_size, info.compress_size
        if size > MAX_MEMBER_BYTES:
            raise InputError(f"{self.path}: {member}: expected at most "
                             f"{MAX_MEMBER_BYTES >> 20} MB uncompressed, the archive declares "
                             f"{size} bytes")
        if size > _RATIO_FLOOR and size > MAX_RATIO * max(packed, 1):
            raise InputError(f"{self.path}: {member}: refused as a zip bomb: {size} bytes "
                             f"from {packed} compressed (ratio over {MAX_RATIO})")
        if self.read_total + size > MAX_TOTAL_BYTES:
            raise InputError(f"{self.path}: expected at most {MAX_TOTAL_BYTES >> 20} MB "
                             "uncompressed in all, the members read declare more")
        try:
            with self.zip.open(info) as fh:
                data = fh.read(size + 1)
        except (zipfile.BadZipFile, OSError, EOFError, zlib.error, ValueError,
                NotImplementedError, RuntimeError) as exc:
            raise self.damaged(exc) from None
        if len(data) != size:
            raise self.damaged(ValueError(f"{member}: {len(data)} bytes where the directory "
                                          f"declares {size}"))
        self.read_total += size
        return data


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
    try:
        x = float(text)
    except ValueError:
        doc.warn(elem, f"expected a number, found {text[:40]!r}; ignored")
        return None
    if x != x or x in (float("inf"), float("-inf")) or x < 0:
        doc.warn(elem, f"expected a number >= 0, found {text[:40]!r}; ignored")
        return None
    return x


def _index(root, section: str, names: tuple[str, ...]) -> dict:
    """id -> element for the elements ``names`` of ``GeneralDefinitions/<section>``."""
    block = _kid(_kid(root, "GeneralDefinitions"), section)
    out: dict = {}
    for child in (block if block is not None else []):
        if local_name(child.tag) in names and child.get("id"):
            out.setdefault(child.get("id"), child)
    return out


def _files(doc: XmlDocument, root, archive: _Archive) -> dict[str, GldfFile]:
    out = {}
    for f in _index(root, "Files", ("File",)).values():
        kind = f.get("type") or "localFileName"
        ctype = f.get("contentType") or "other"
        name = _text(f) or ""
        member = None
        if kind == "localFileName":
            safe = _safe_member_name(name)
            if safe is None or not name:
                raise InputError(f"{archive.path}: refused: File {f.get('id')!r} names "
                                 f"{name!r}, which would be outside the archive")
            folder = ctype.split("/")[0]
            for cand in (f"{folder}/{safe}", safe):
                if cand in archive.members:
                    member = cand
                    break
            if member is None:
                doc.warn(f, f"File {f.get('id')!r}: no archive member {folder}/{safe}")
        out[f.get("id")] = GldfFile(f.get("id"), ctype, kind, name, member, f.get("language"))
    return out


def _variants(doc: XmlDocument, root, files: dict[str, GldfFile]) -> list[GldfVariant]:
    photometries = _index(root, "Photometries", ("Photometry",))
    sources = _index(root, "LightSources", ("FixedLightSource", "ChangeableLightSource",
                                            "LightSource", "MultiChannelLightSource"))
    equipments = _index(root, "Equipments", ("Equipment",))
    emitters = _index(root, "Emitters", ("Emitter",))
    products = _kid(root, "ProductDefinitions")
    out: list[GldfVariant] = []
    for v in _kids(_kid(products, "Variants"), "Variant"):
        ids = tuple(e.get("emitterId") for e in v.iter() if e.get("emitterId"))
        resolved = None
        for eid in ids:
            resolved = _resolve(doc, emitters.get(eid), photometries, sources, equipments, files)
            if resolved is not None:
                resolved["emitter_id"] = eid
                break
            if eid not in emitters:
                doc.warn(v, f"variant {v.get('id')!r}: emitter {eid!r} is not defined")
        out.append(GldfVariant(v.get("id") or f"variant-{len(out) + 1}",
                               _locale(_kid(v, "Name")) or v.get("id") or "", ids,
                               **(resolved or {})))
    return out


def _resolve(doc, emitter, photometries, sources, equipments, files) -> dict | None:
    """photometry, file, rated flux and input power of one emitter (None: no photometry)."""
    if emitter is None:
        return None
    for kind in emitter:
        name = local_name(kind.tag)
        ref = _kid(kind, "PhotometryReference")
        photometry_id = ref.get("photometryId") if ref is not None else kind.get("photometryId")
        if name not in ("FixedLightEmitter", "ChangeableLightEmitter", "LightEmitter") or \
                not photometry_id:
            continue
        equipment_ref = _kid(kind, "EquipmentReference")
        equipment = equipments.get(equipment_ref.get("equipmentId") if equipment_ref is not None
                                   else kind.get("equipmentId"))
        source_ref = _kid(kind, "LightSourceReference")
        if source_ref is None and equipment is not None:
            source_ref = _kid(equipment, "LightSourceReference")
        source = None
        if source_ref is not None:
            sid = (source_ref.get("fixedLightSourceId") or source_ref.get("changeableLightSourceId")
                   or source_ref.get("lightSourceId"))
            source = sources.get(sid)
        flux = next((x for x in (_number(doc, _kid(kind, "RatedLuminousFlux")),
                                 _number(doc, _kid(equipment, "RatedLuminousFlux")),
                                 _number(doc, _kid(source, "RatedLuminousFlux")))
                     if x is not None), None)
        power = next((x for x in (_number(doc, _kid(equipment, "RatedInputPower")),
                                  _number(doc, _kid(source, "RatedInputPower")))
                      if x is not None), None)
        photometry = photometries.get(photometry_id)
        file = None
        descriptive = {}
        if photometry is None:
            doc.warn(kind, f"photometry {photometry_id!r} is not defined")
        else:
            fref = _kid(photometry, "PhotometryFileReference")
            file = files.get(fref.get("fileId")) if fref is not None else None
            desc = _kid(photometry, "DescriptivePhotometry")
            for d in (desc if desc is not None else []):
                if len(d):
                    for sub in d:
                        descriptive[f"{local_name(d.tag)}/{local_name(sub.tag)}"] = _text(sub)
                else:
                    descriptive[local_name(d.tag)] = _text(d)
        return {"photometry_id": photometry_id, "file": file, "rated_flux_lm": flux,
                "input_power_w": power, "descriptive": descriptive}
    return None


def _product(doc: XmlDocument, archive: _Archive) -> GldfProduct:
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
    files = _files(doc, root, archive)
    meta = _kid(_kid(root, "ProductDefinitions"), "ProductMetaData")
    return GldfProduct(archive.path, _text(_kid(header, "Manufacturer")), version,
                       _locale(_kid(meta, "Name")), _locale(_kid(meta, "ProductNumber")),
                       files, _variants(doc, root, files), doc.warnings)


def _open(path) -> tuple[_Archive, GldfProduct]:
    archive = _Archive(path)
    try:
        if "product.xml" not in archive.members:
            raise InputError(f"{archive.path}: expected a GLDF container with product.xml at "
                             "its root, found none")
        data = archive.read("product.xml")
        doc = parse_xml(data, source=f"{archive.path}!product.xml", what="GLDF product.xml")
        return archive, _product(doc, archive)
    except BaseException:
        archive.close()
        raise


def open_gldf(path: str | os.PathLike) -> GldfProduct:
    """Read and resolve a container's ``product.xml`` (no photometry file is read).

    Raises
    ------
    InputError
        Not a zip, damaged, over a limit, a path outside the archive.
    ParseError
        ``product.xml`` is not well-formed (or has a DOCTYPE).
    """
    archive, product = _open(path)
    archive.close()
    return product


def gldf_info(path: str | os.PathLike) -> dict:
    """The JSON object for ``luxkit info x.gldf``: product, variants, their photometry.

    Each variant lists its emitter, photometry, file (``url`` files with their
    address, never fetched), rated flux in lm and input power in W.
    """
    p = open_gldf(path)

    def file_dict(f: GldfFile | None):
        if f is None:
            return None
        return {"id": f.id, "content_type": f.content_type, "type": f.kind, "name": f.name,
                "member": f.member}

    return {
        "file": p.path, "format": "gldf", "format_version": p.format_version,
        "manufacturer": p.manufacturer, "product": p.name, "product_number": p.product_number,
        "variants": [{"id": v.id, "name": v.name, "emitters": list(v.emitter_ids),
                      "emitter": v.emitter_id, "photometry": v.photometry_id,
                      "file": file_dict(v.file), "rated_flux_lm": v.rated_flux_lm,
                      "input_power_w": v.input_power_w, "descriptive_photometry": v.descriptive}
                     for v in p.variants],
        "files": [file_dict(f) for f in p.files.values()],
        "warnings": [str(w) for w in p.warnings],
    }


def _photometry_format(archive_path: str, file: GldfFile) -> str:
    fmt = _LDC_FORMATS.get(file.content_type.lower())
    if fmt is None:
        if file.content_type.lower() == "ldc/iesxml":
            raise InputError(f"{archive_path}: {file.name}: ldc/iesxml photometry is not read "
                             "by luxkit (IES LM-74 XML); extract it with luxkit convert")
        raise InputError(f"{archive_path}: File {file.id!r} has contentType "
                         f"{file.content_type!r}, expected ldc/eulumdat or ldc/ies")
    return fmt


def read_gldf(path: str | os.PathLike, *, variant=None, strict: bool = True):
    """The :class:`~luxkit.Distribution` of a variant's photometry.

    Parameters
    ----------
    path : path
    variant : str or int, optional
        Variant id, name or 1-based number; default: the first (a warning lists
        the others).
    strict : bool
        Passed to the photometry file's reader.

    Raises
    ------
    InputError
        No such variant, a variant without photometry, photometry only at a URL
        (luxkit never fetches), or any container problem (see :func:`open_gldf`).
    """
    archive, product = _open(path)
    with archive:
        v = product.variant(variant)
        if v.file is None:
            raise InputError(f"{archive.path}: variant {v.id!r} has no photometry file")
        if v.file.kind == "url":
            raise InputError(f"{archive.path}: variant {v.id!r}: its photometry is at the URL "
                             f"{v.file.name!r}; luxkit does not fetch files (download it and "
                             "read it directly)")
        if v.file.member is None:
            raise InputError(f"{archive.path}: variant {v.id!r}: the photometry file "
                             f"{v.file.name!r} is not in the archive")
        fmt = _photometry_format(archive.path, v.file)
        text, encoding = decode(archive.read(v.file.member))
    source_name = f"{archive.path}!{v.file.member}"
    if fmt == "ies":  # no TILT file is read from inside a container
        dist = parse_ies(text, source=source_name, strict=strict, encoding=encoding)
    else:
        dist = parse_ldt(text, source=source_name, strict=strict, encoding=encoding)
    notes = list(product.warnings)
    source = str(path)
    if variant is None and len(product.variants) > 1:
        notes.append(ParseWarning(f"{len(product.variants)} variants "
                                  f"({', '.join(x.id for x in product.variants)}); read "
                                  f"{v.id!r} (variant= picks another)", source))
    if v.rated_flux_lm and dist.lamp_flux_lm and \
            abs(v.rated_flux_lm - dist.lamp_flux_lm) > 1e-6 * v.rated_flux_lm:
        notes.append(ParseWarning(f"variant {v.id!r} rates {v.rated_flux_lm:g} lm, the file's "
                                  f"lamp flux is {dist.lamp_flux_lm:g} lm: the file's is used "
                                  "(luxkit.rescale(dist, lamp_flux_lm=...) applies the other)",
                                  source))
    dist.meta.extra["gldf"] = {
        "container": source, "format_version": product.format_version,
        "manufacturer": product.manufacturer, "product": product.name,
        "product_number": product.product_number, "variant": v.id, "variant_name": v.name,
        "emitter": v.emitter_id, "photometry": v.photometry_id, "file": v.file.member,
        "rated_flux_lm": v.rated_flux_lm, "input_power_w": v.input_power_w,
        "descriptive_photometry": dict(v.descriptive)}
    return replace(dist, warnings=tuple(dist.warnings) + tuple(notes)) if notes else dist


def extract_photometry(path: str | os.PathLike, out_dir: str | os.PathLike, *,
                       force: bool = False) -> tuple[list[Path], list[GldfFile]]:
    """Write every photometry file (``ldc/...``) of a container into ``out_dir``.

    Returns
    -------
    written : list of Path
        One file per local photometry ``File``, named after its base name.
    urls : list of GldfFile
        Photometry given by URL: listed, not fetched.

    Raises
    ------
    InputError
        Two files with the same base name, or an existing output (unless ``force``).
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out}: expected an output folder, found a file")
    archive, product = _open(path)
    written: list[Path] = []
    urls: list[GldfFile] = []
    names: dict = {}
    with archive:
        for f in product.files.values():
            if not f.content_type.lower().startswith("ldc/"):
                continue
            if f.kind == "url":
                urls.append(f)
                continue
            if f.member is None:
                continue
            base = posixpath.basename(f.member)
            if base in names:
                raise InputError(f"{archive.path}: {f.member} and {names[base]} would both be "
                                 f"extracted as {base}")
            names[base] = f.member
            target = out / base
            if target.exists() and not force:
                raise InputError(f"{target}: exists (use force=True / --force to replace it)")
            data = archive.read(f.member)
            out.mkdir(parents=True, exist_ok=True)
            written.append(write_atomic(target, data))
    return written, urls


# ---------------------------------------------------------------------------
# writing
# ---------------------------------------------------------------------------

def _sub(parent, tag: str, text=None, **attrs):
    e = ET.SubElement(parent, tag, {k.replace("_", "-"): str(v) for k, v in attrs.items()})
    if text is not None:
        e.text = str(text)
    return e


def _locale_el(parent, tag: str, text: str):
    _sub(_sub(parent, tag), "Locale", text, language="en")


def _fraction(x) -> str:
    return repr(round(float(x), 6))


def _descriptive(parent, dist, report) -> None:
    """``DescriptivePhotometry`` from luxkit's own photometry (fractions, degrees, lm/W)."""
    d = _sub(parent, "DescriptivePhotometry")
    r = output_ratios(dist)
    if r.lor is not None:
        _sub(d, "LightOutputRatio", _fraction(r.lor))
    eff = efficacy_lm_per_w(dist)
    if eff is not None:
        _sub(d, "LuminousEfficacy", _fraction(eff))
    if r.dff is not None:
        _sub(d, "DownwardFluxFraction", _fraction(r.dff))
    if r.dlor is not None:
        _sub(d, "DownwardLightOutputRatio", _fraction(r.dlor))
        _sub(d, "UpwardLightOutputRatio", _fraction(r.ulor))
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


def format_gldf(dist, *, report=None, name: str = "photometry") -> bytes:
    """The bytes of a minimal GLDF container holding ``dist`` (see the module docstring).

    Parameters
    ----------
    dist : Distribution
    report : ConversionReport-like, optional
        Receives each default and loss (``warn``) and changes of form (``note``).
    name : str
        Base name of the embedded file (``ldc/<name>.ldt``).
    """
    report = report if report is not None else WarningReport()
    meta = dist.meta
    stem = "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in name) or "photometry"
    data, content_type, file_name = _photometry_file(dist, report, stem)

    root = ET.Element("Root", {
        "xmlns:xsi": "http://www.w3.org/2001/XMLSchema-instance",
        "xsi:noNamespaceSchemaLocation": "https://gldf.io/xsd/gldf/1.0.0-rc.3/gldf.xsd"})
    header = _sub(root, "Header")
    manufacturer = meta.manufacturer
    if not manufacturer:
        report.warn("GLDF requires Header/Manufacturer; the source names none: written "
                    "'unknown'")
    _sub(header, "Manufacturer", manufacturer or "unknown")
    major, minor, pre = _FORMAT_VERSION
    _sub(header, "FormatVersion", major=major, minor=minor, pre_release=pre)
    _sub(header, "CreatedWithApplication", f"luxkit {__version__}")
    _sub(header, "GldfCreationTimeCode",
         _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
         .replace("+00:00", "Z"))
    _sub(header, "UniqueGldfId", str(uuid.uuid4()))

    general = _sub(root, "GeneralDefinitions")
    _sub(_sub(general, "Files"), "File", file_name, id="photometryFile",
         contentType=content_type, type="localFileName")
    photometry = _sub(_sub(general, "Photometries"), "Photometry", id="photometry")
    _sub(photometry, "PhotometryFileReference", fileId="photometryFile")
    _descriptive(photometry, dist, report)
    luminaire = meta.luminaire or "luminaire"
    source = _sub(_sub(general, "LightSources"), "FixedLightSource", id="lightSource")
    lamp = meta.lamps[0] if meta.lamps else None
    _locale_el(source, "Name", (lamp.lamp_type if lamp and lamp.lamp_type else luminaire))
    watts = input_watts(dist)
    if watts is None:
        report.warn("GLDF FixedLightSource/RatedInputPower: the source gives no input power: "
                    "written 0")
    _sub(source, "RatedInputPower", repr(round(float(watts or 0.0), 6)))
    emitter = _sub(_sub(_sub(general, "Emitters"), "Emitter", id="emitter"), "FixedLightEmitter")
    _sub(emitter, "PhotometryReference", photometryId="photometry")
    _sub(emitter, "LightSourceReference", fixedLightSourceId="lightSource")
    flux = dist.lamp_flux_lm if dist.lamp_flux_lm else luminous_flux(dist)
    _sub(emitter, "RatedLuminousFlux", str(int(round(flux))))

    products = _sub(root, "ProductDefinitions")
    pm = _sub(products, "ProductMetaData")
    _sub(pm, "UniqueProductId", meta.keywords.get("LUMCAT") or meta.luminaire_number
         or luminaire)
    _locale_el(pm, "ProductNumber", meta.keywords.get("LUMCAT") or meta.luminaire_number
               or luminaire)
    _locale_el(pm, "Name", luminaire)
    variant = _sub(_sub(products, "Variants"), "Variant", id="variant-1")
    _locale_el(variant, "Name", luminaire)
    _sub(_sub(variant, "Geometry"), "EmitterReference", emitterId="emitter")
    if not meta.luminaire:
        report.warn("the source names no luminaire: product and variant named 'luminaire'")
    ET.indent(root, space=" ")
    product_xml = ('<?xml version="1.0" encoding="UTF-8"?>\n'
                   + ET.tostring(root, encoding="unicode") + "\n").encode("utf-8")
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as z:
        z.writestr("product.xml", product_xml)
        z.writestr(f"ldc/{file_name}", data)
    return buf.getvalue()
