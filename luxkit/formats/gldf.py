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

- the end-of-central-directory record (and its zip64 form) is read first: a
  directory that declares more than :data:`MAX_MEMBERS` entries or more than
  :data:`MAX_DIRECTORY_BYTES` is refused before :mod:`zipfile` parses any of
  it (3,000,000 entries would take 1.5 GB and over a minute to list);
- a member name that is absolute, has a drive letter or a ``..`` part (it
  would land outside the archive's folder when extracted) refuses the whole
  container, and so does a ``File`` name that would; so do two members of one
  name (tools disagree on which one counts) and two definitions of one id in
  ``product.xml`` (the schema's ids are unique);
- at most :data:`MAX_MEMBERS` members, a member read at most
  :data:`MAX_MEMBER_BYTES` uncompressed, all members read together at most
  :data:`MAX_TOTAL_BYTES`, and no member larger than 1 MiB whose declared
  size is more than :data:`MAX_RATIO` times its compressed size (a zip bomb);
  reading never goes past the declared size, and the CRC is checked;
- each limit's error names it and the environment variable that raises it
  (``LUXKIT_GLDF_MAX_MEMBERS``, ``LUXKIT_GLDF_MAX_MEMBER_MB``, ...);
- a damaged archive (not a zip, truncated, bad CRC, unsupported compression)
  or an encrypted member is an :class:`~luxkit.errors.InputError` naming the
  container.

:func:`extract_photometry` is all or nothing: every name clash, existing
output, size limit and member is checked and read before the first file is
written.

:func:`format_gldf` (:mod:`luxkit.formats.gldf_writer`) writes containers; the
product model (:class:`GldfProduct`, :class:`GldfVariant`, :class:`GldfFile`) and
its resolution from ``product.xml`` are in :mod:`luxkit.formats.gldf_product`.
"""

from __future__ import annotations

import io
import os
import posixpath
import stat
import struct
import zipfile
import zlib
from dataclasses import replace
from pathlib import Path
from typing import BinaryIO

from .._io import check_target, write_atomic
from ..errors import InputError, LuxkitError, ParseWarning, quote
from ._tokens import decode
from ._xml import env_limit, limit_hint, parse_xml
from .gldf_emitters import read_member, variant_distribution
from .gldf_product import (GldfFile, GldfProduct, GldfVariant, product_from_xml,
                           safe_member_name, variant_colour)
from .gldf_writer import EmitterSpec, ProductSpec, VariantSpec
from .gldf_writer import format_gldf  # noqa: F401  (luxkit.formats.gldf.format_gldf)
from .l3d import L3dModel, model_from_archive, structure_from_archive

__all__ = ["GldfFile", "GldfVariant", "GldfProduct", "GldfContainer", "open_gldf", "read_gldf",
           "read_l3d", "luminaire_mesh", "product_spec", "light_source_colour",
           "gldf_info", "extract_photometry", "format_gldf", "is_gldf", "MAX_MEMBERS",
           "MAX_MEMBER_BYTES", "MAX_TOTAL_BYTES", "MAX_RATIO", "MAX_ARCHIVE_BYTES",
           "MAX_DIRECTORY_BYTES"]

#: Most members a container may list.
MAX_MEMBERS = 10_000
#: Largest central directory (the archive's list of members), bytes.
MAX_DIRECTORY_BYTES = 8 * 2 ** 20
#: Largest uncompressed member luxkit reads (product.xml or a photometry file), bytes.
MAX_MEMBER_BYTES = 64 * 2 ** 20
#: Most uncompressed bytes read from one container in all, bytes.
MAX_TOTAL_BYTES = 256 * 2 ** 20
#: Largest declared uncompressed / compressed size of a member over 1 MiB.
MAX_RATIO = 200
#: Largest container file, bytes.
MAX_ARCHIVE_BYTES = 2 ** 30
_RATIO_FLOOR = 2 ** 20
#: limit constant -> (environment variable, its unit in bytes or 1, the unit's name)
_LIMIT_ENV = {"MAX_MEMBERS": ("LUXKIT_GLDF_MAX_MEMBERS", 1, ""),
              "MAX_DIRECTORY_BYTES": ("LUXKIT_GLDF_MAX_DIRECTORY_MB", 2 ** 20, " (in MB)"),
              "MAX_MEMBER_BYTES": ("LUXKIT_GLDF_MAX_MEMBER_MB", 2 ** 20, " (in MB)"),
              "MAX_TOTAL_BYTES": ("LUXKIT_GLDF_MAX_TOTAL_MB", 2 ** 20, " (in MB)"),
              "MAX_RATIO": ("LUXKIT_GLDF_MAX_RATIO", 1, ""),
              "MAX_ARCHIVE_BYTES": ("LUXKIT_GLDF_MAX_ARCHIVE_MB", 2 ** 20, " (in MB)")}
#: contentType -> luxkit reader format.


# ---------------------------------------------------------------------------
# the archive
# ---------------------------------------------------------------------------

def is_gldf(data: bytes) -> bool:
    """True if ``data`` starts like a zip archive (GLDF containers are zips).

    >>> is_gldf(b"PK\\x03\\x04rest"), is_gldf(b"IESNA:LM-63-2002")
    (True, False)
    """
    return data[:4] == b"PK\x03\x04"

def _limit(name: str) -> int:
    """The limit ``name`` (a module constant) or what its environment variable sets."""
    env, unit, _ = _LIMIT_ENV[name]
    return env_limit(env, globals()[name], unit=unit)


def _hint(name: str) -> str:
    env, _, unit = _LIMIT_ENV[name]
    return limit_hint(name, env, unit)


_EOCD = struct.Struct("<4s4H2LH")  # end of central directory: signature .. comment length
_EOCD64_LOCATOR = struct.Struct("<4sLQL")
_EOCD64 = struct.Struct("<4sQ2H2L4Q")
_EOCD_SIG, _LOCATOR_SIG, _EOCD64_SIG = b"PK\x05\x06", b"PK\x06\x07", b"PK\x06\x06"


def _declared_directory(fh, size: int) -> tuple[int, int] | None:
    """(entries, bytes) of the central directory as the archive's end records declare them.

    The record is found as :mod:`zipfile` finds it (at the very end, else the
    last signature within the 64 KiB a comment may take); zip64 counts replace
    the 16/32-bit ones when the zip64 record stands before it. None if there is
    no end record (zipfile then reports the damage).
    """
    tail_at = max(size - (_EOCD.size + 0xFFFF + _EOCD64_LOCATOR.size + _EOCD64.size), 0)
    fh.seek(tail_at)
    tail = fh.read()
    at = len(tail) - _EOCD.size
    if at < 0 or tail[at:at + 4] != _EOCD_SIG or tail[-2:] != b"\x00\x00":
        at = tail.rfind(_EOCD_SIG, max(len(tail) - _EOCD.size - 0xFFFF, 0))
        if at < 0 or at + _EOCD.size > len(tail):
            return None
    record = _EOCD.unpack_from(tail, at)
    entries, directory = record[4], record[5]
    loc = at - _EOCD64_LOCATOR.size
    if loc >= 0 and tail[loc:loc + 4] == _LOCATOR_SIG:
        z64 = loc - _EOCD64.size
        candidates = [z64] if z64 >= 0 else []
        offset = _EOCD64_LOCATOR.unpack_from(tail, loc)[2] - tail_at
        if 0 <= offset <= len(tail) - _EOCD64.size:
            candidates.append(offset)
        for c in candidates:
            if tail[c:c + 4] == _EOCD64_SIG:
                z = _EOCD64.unpack_from(tail, c)
                entries, directory = max(entries, z[6], z[5]), max(directory, z[7])
    return entries, directory


class _Archive:
    """A zip opened with the checks of the module docstring."""

    def __init__(self, path: str | os.PathLike, *, data: bytes | None = None):
        """Open the file ``path``, or (``data``) a zip held in memory that ``path`` names
        (an L3D inside a container: the same checks apply to it)."""
        self.path = str(path)
        self._file: BinaryIO
        if data is not None:
            self._file = io.BytesIO(data)
            size = len(data)
        else:
            size = self._open_file(Path(path))
        try:
            self._check_directory(size)
            try:
                self.zip = zipfile.ZipFile(self._file)
            except (zipfile.BadZipFile, zipfile.LargeZipFile, OSError, EOFError, ValueError,
                    NotImplementedError) as exc:
                raise self.damaged(exc) from None
            self.members = self._members(self.zip.infolist())
        except BaseException:
            self.close()
            raise
        self.read_total = 0
        self._counted: set[str] = set()  # members whose size is in read_total

    def _open_file(self, p: Path) -> int:
        """Open the container file (a regular file within the size limit); its size."""
        try:
            st = os.stat(p)
        except FileNotFoundError:
            raise InputError(f"{p}: no such file") from None
        except OSError as exc:
            raise InputError(f"{p}: cannot read ({exc.strerror or exc})") from None
        if not stat.S_ISREG(st.st_mode):
            raise InputError(f"{p}: expected a GLDF container (a regular file), found "
                             "something else")
        if st.st_size > _limit("MAX_ARCHIVE_BYTES"):
            raise InputError(f"{p}: expected a GLDF container of at most "
                             f"{_limit('MAX_ARCHIVE_BYTES') >> 20} MB, found "
                             f"{st.st_size >> 20} MB {_hint('MAX_ARCHIVE_BYTES')}")
        try:
            self._file = open(p, "rb")
        except OSError as exc:
            raise InputError(f"{p}: cannot read ({exc.strerror or exc})") from None
        return st.st_size

    def _check_directory(self, size: int) -> None:
        """Refuse a directory whose end record declares more than the limits allow."""
        declared = _declared_directory(self._file, size)
        self._file.seek(0)
        if declared is None:
            return
        entries, directory = declared
        if entries > _limit("MAX_MEMBERS"):
            raise InputError(f"{self.path}: expected at most {_limit('MAX_MEMBERS')} archive "
                             f"members, the archive's directory declares {entries} "
                             f"{_hint('MAX_MEMBERS')}")
        if directory > _limit("MAX_DIRECTORY_BYTES"):
            raise InputError(f"{self.path}: expected an archive directory of at most "
                             f"{_limit('MAX_DIRECTORY_BYTES')} bytes, the archive declares "
                             f"{directory} bytes {_hint('MAX_DIRECTORY_BYTES')}")

    def _members(self, infos: list[zipfile.ZipInfo]) -> dict[str, zipfile.ZipInfo]:
        """Normalised name -> member (folders left out), refusing unsafe and repeated names."""
        if len(infos) > _limit("MAX_MEMBERS"):
            raise InputError(f"{self.path}: expected at most {_limit('MAX_MEMBERS')} archive "
                             f"members, found {len(infos)} {_hint('MAX_MEMBERS')}")
        members: dict[str, zipfile.ZipInfo] = {}
        for info in infos:
            safe = safe_member_name(info.filename)
            if safe is None:
                raise InputError(f"{self.path}: refused: the archive member "
                                 f"{quote(info.filename)} would be outside the archive's "
                                 "folder when extracted")
            if info.is_dir():
                continue
            if safe in members:
                raise InputError(f"{self.path}: refused: two archive members are named "
                                 f"{quote(safe)} (zip tools disagree on which one counts)")
            members[safe] = info
        return members

    def damaged(self, exc: BaseException) -> InputError:
        reason = str(exc) or type(exc).__name__
        return InputError(f"{self.path}: expected a GLDF container (a zip archive), found a "
                          f"damaged or unreadable archive ({reason})")

    def close(self) -> None:
        zf = getattr(self, "zip", None)
        if zf is not None:
            zf.close()
        self._file.close()  # zipfile leaves a file object it was given to its caller

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def check(self, member: str) -> zipfile.ZipInfo:
        """The member's entry, once its declared sizes are within the limits."""
        info = self.members.get(member)
        if info is None:
            raise InputError(f"{self.path}: expected the archive member {quote(member)}, "
                             "found none")
        size, packed = info.file_size, info.compress_size
        if info.flag_bits & 0x1:
            raise InputError(f"{self.path}: {member}: the archive member is encrypted; luxkit "
                             "reads no encrypted containers")
        if size > _limit("MAX_MEMBER_BYTES"):
            raise InputError(f"{self.path}: {member}: expected at most "
                             f"{_limit('MAX_MEMBER_BYTES') >> 20} MB uncompressed, the "
                             f"archive declares {size} bytes {_hint('MAX_MEMBER_BYTES')}")
        ratio = _limit("MAX_RATIO")
        if size > _RATIO_FLOOR and size > ratio * max(packed, 1):
            raise InputError(f"{self.path}: {member}: refused as a zip bomb: {size} bytes "
                             f"from {packed} compressed (ratio over {ratio}) "
                             f"{_hint('MAX_RATIO')}")
        return info

    def reserve(self, members) -> None:
        """Check ``members`` (see :meth:`check`) and count their sizes against the total
        limit, all before any is read; a member already counted is not counted again."""
        new = {m: self.check(m).file_size for m in dict.fromkeys(members)
               if m not in self._counted}
        total = self.read_total + sum(new.values())
        if total > _limit("MAX_TOTAL_BYTES"):
            raise InputError(f"{self.path}: expected at most "
                             f"{_limit('MAX_TOTAL_BYTES') >> 20} MB uncompressed in all, the "
                             f"members to read declare {total} bytes {_hint('MAX_TOTAL_BYTES')}")
        self.read_total = total
        self._counted.update(new)

    def read(self, member: str) -> bytes:
        """The bytes of a member, within the size and ratio limits (checked first)."""
        self.reserve([member])
        info = self.members[member]
        size = info.file_size
        try:
            with self.zip.open(info) as fh:
                data = fh.read(size + 1)
        except (zipfile.BadZipFile, OSError, EOFError, zlib.error, ValueError,
                NotImplementedError, RuntimeError) as exc:
            raise self.damaged(exc) from None
        if len(data) != size:
            raise self.damaged(ValueError(f"{member}: {len(data)} bytes where the directory "
                                          f"declares {size}"))
        return data

def _open(path, *, strict: bool = True, data: bytes | None = None
          ) -> tuple[_Archive, GldfProduct]:
    archive = _Archive(path, data=data)
    try:
        if "product.xml" not in archive.members:
            raise InputError(f"{archive.path}: expected a GLDF container with product.xml at "
                             "its root, found none")
        data = archive.read("product.xml")
        doc = parse_xml(data, source=f"{archive.path}!product.xml", what="GLDF product.xml",
                        strict=strict)
        return archive, product_from_xml(doc, archive.path, archive.members)
    except BaseException:
        archive.close()
        raise


def open_gldf(path: str | os.PathLike, *, strict: bool = True) -> GldfProduct:
    """Read and resolve a container's ``product.xml`` (no photometry file is read).

    ``strict=False`` reads a product.xml whose elements are in an XML namespace
    (with a warning).

    Raises
    ------
    InputError
        Not a zip, damaged, over a limit, a path outside the archive, two
        members of one name.
    ParseError
        ``product.xml`` is not well-formed (or has a DOCTYPE, or passes an XML
        limit), or defines an id twice.
    """
    archive, product = _open(path, strict=strict)
    archive.close()
    return product


class GldfContainer:
    """An open GLDF container: ``product.xml`` read once, each variant's photometry on demand.

    For reading many variants of one container (a catalogue): :func:`read_gldf`
    would parse ``product.xml`` again for each.

    >>> import tempfile, pathlib, luxkit
    >>> d = luxkit.read(pathlib.Path(luxkit.__file__).parents[1] / "data/ies_samples/office.ldt")
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "x.gldf"
    >>> _ = path.write_bytes(format_gldf(d))
    >>> with GldfContainer(path) as box:
    ...     [box.read(v).meta.extra["gldf"]["variant"] for v in box.product.variants]
    ['variant-1']
    """

    def __init__(self, path: str | os.PathLike, *, strict: bool = True,
                 data: bytes | None = None):
        """Open the container file ``path`` (or, with ``data``, the container held in memory
        that ``path`` names in messages: a container before it is written)."""
        self.path = str(path)
        self._archive, self.product = _open(path, strict=strict, data=data)

    def close(self) -> None:
        """Close the container's zip archive."""
        self._archive.close()

    def __enter__(self) -> "GldfContainer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def read(self, variant=None, *, emitter: int | None = None, emergency: bool = False,
             strict: bool = True):
        """The :class:`~luxkit.Distribution` of a variant (see :func:`read_gldf`)."""
        v = self.product.variant(variant)
        positions, notes = self._positions(v)
        dist = variant_distribution(self._archive, self.product, v,
                                    chosen=variant is not None, emitter=emitter,
                                    emergency=emergency, strict=strict, positions=positions)
        return replace(dist, warnings=dist.warnings + notes) if notes else dist

    def member_bytes(self, member: str) -> bytes:
        """The bytes of an archive member (the container's limits apply)."""
        return self._archive.read(member)

    def file_distribution(self, file: GldfFile, *, strict: bool = True):
        """The :class:`~luxkit.Distribution` of one photometry ``File`` of the container."""
        return read_member(self._archive, file, strict=strict)

    def geometry(self, variant=None, *, meshes: bool = True) -> L3dModel:
        """The variant's L3D model (``meshes=False``: its light-emitting objects only).

        Raises
        ------
        InputError
            The variant has no local ``geo/l3d`` file, or the L3D is damaged or over a
            limit.
        """
        v = self.product.variant(variant)
        local = [f for f in v.geometry_files if f.content_type.lower() == "geo/l3d"
                 and f.kind != "url" and f.member is not None]
        if not local:
            urls = [f.name for f in v.geometry_files if f.kind == "url"]
            where = f" (only at {', '.join(urls)}; luxkit does not fetch files)" if urls else ""
            raise InputError(f"{self.path}: variant {quote(v.id)} has no L3D geometry (a "
                             f"geo/l3d file){where}")
        member = local[0].member
        assert member is not None
        inner = _Archive(f"{self.path}!{member}", data=self._archive.read(member))
        with inner:
            return model_from_archive(inner) if meshes else structure_from_archive(inner)

    def _positions(self, v: GldfVariant) -> tuple[dict, tuple]:
        """Emitter positions (external name -> m) from the variant's L3D, if it has one."""
        if not any(e.external_name for e in v.emitters) or not v.geometry_files:
            return {}, ()
        try:
            model = self.geometry(v, meshes=False)
        except LuxkitError as exc:
            return {}, (ParseWarning(f"variant {quote(v.id)}: its L3D geometry was not read "
                                     f"({str(exc).splitlines()[0]}); no emitter positions",
                                     self.path),)
        return {name: list(e.position_m) for name, e in model.emitters.items()}, ()


def _file_dict(f: GldfFile | None):
    if f is None:
        return None
    return {"id": f.id, "content_type": f.content_type, "type": f.kind, "name": f.name,
            "member": f.member}


def _emitter_dict(k: int, e) -> dict:
    return {"number": k, "id": e.id, "kind": e.kind, "name": e.name,
            "external_name": e.external_name, "photometry": e.photometry_id,
            "file": _file_dict(e.file), "rated_flux_lm": e.rated_flux_lm,
            "input_power_w": e.input_power_w, "light_source": e.light_source,
            "cct_k": e.cct_k, "cri": e.cri, "emergency": e.emergency,
            "emergency_factor": e.emergency_factor, "emergency_flux_lm": e.emergency_flux_lm,
            "rotation_deg": list(e.rotation_deg) if e.rotation_deg else None}


def gldf_info(path: str | os.PathLike) -> dict:
    """The JSON object for ``luxkit info x.gldf``: product, variants, their emitters.

    Each variant lists its emitters (number, photometry file -- ``url`` files with
    their address, never fetched --, rated flux in lm, input power in W, light
    source, CCT in K, CRI, emergency behaviour, rotation), the totals over the
    emitters that give normal light (``rated_flux_lm``, ``input_power_w``) and its
    model geometry; ``urls`` lists every file given by URL.
    """
    p = open_gldf(path)
    return {
        "file": p.path, "format": "gldf", "format_version": p.format_version,
        "manufacturer": p.manufacturer, "product": p.name, "product_number": p.product_number,
        "description": p.description,
        "variants": [{"id": v.id, "name": v.name, "product_number": v.product_number,
                      "emitters": list(v.emitter_ids),
                      "emitter": v.emitter_id, "photometry": v.photometry_id,
                      "file": _file_dict(v.file), "rated_flux_lm": v.rated_flux_lm,
                      "input_power_w": v.input_power_w, "descriptive_photometry": v.descriptive,
                      "emitter_details": [_emitter_dict(k, e)
                                          for k, e in enumerate(v.emitters, 1)],
                      "geometry": [_file_dict(f) for f in v.geometry_files]}
                     for v in p.variants],
        "files": [_file_dict(f) for f in p.files.values()],
        "urls": [{"id": f.id, "content_type": f.content_type, "url": f.name}
                 for f in p.files.values() if f.kind == "url"],
        "warnings": [str(w) for w in p.warnings],
    }


def light_source_colour(path: str | os.PathLike, variant=None) -> dict:
    """The spectrum and declared colour of a variant's light source (for :mod:`luxkit.colour`).

    The light source is the one the variant's photometric emitter references
    (directly or through its equipment). Its ``SpectrumReference`` names a
    ``GeneralDefinitions/Spectrums/Spectrum``: ``Intensity wavelength=`` values,
    or a ``SpectrumFileReference`` to a member (returned as text). Its
    ``ColorInformation`` gives the declared values.

    Returns
    -------
    dict
        ``light_source`` (id or None), ``spectrum`` (``{"id", "wavelengths_nm",
        "values"}`` or None), ``spectrum_file`` (``{"id", "name", "text"}`` or
        None), ``declared`` (``cct_k``, ``ra``, ``rf``, ``rg``,
        ``melanopic_factor``, each None when absent) and ``warnings``.
    """
    with GldfContainer(path, strict=False) as box:
        doc = parse_xml(box.member_bytes("product.xml"), source=f"{box.path}!product.xml",
                        what="GLDF product.xml", strict=False)
        return variant_colour(doc, box.product.variant(variant), box.product.files,
                              lambda member: decode(box.member_bytes(member))[0])


def read_gldf(path: str | os.PathLike, *, variant=None, emitter: int | None = None,
              emergency: bool = False, strict: bool = True):
    """The :class:`~luxkit.Distribution` of a variant's photometry.

    A variant with several emitters reads as their sum in the luminaire frame,
    each turned by its ``Rotation`` (:mod:`luxkit.formats.gldf_emitters`).

    Parameters
    ----------
    path : path
    variant : str or int, optional
        Variant id, name or 1-based number; default: the first (a warning lists
        the others).
    emitter : int, optional
        One emitter reference of the variant (1-based) instead of the sum.
    emergency : bool
        The emergency light (``EmergencyOnly`` emitters, ``Combined`` ones at their
        emergency factor) instead of the normal light.
    strict : bool
        Passed to the photometry file's reader; lenient also reads a
        product.xml in an XML namespace (with a warning).

    Returns
    -------
    Distribution
        Its warnings are the photometry file's and those of product.xml that
        concern the variant (:attr:`GldfVariant.warnings`).

    Raises
    ------
    InputError
        No such variant, a variant without photometry, photometry only at a URL
        (luxkit never fetches), or any container problem (see :func:`open_gldf`).
    """
    with GldfContainer(path, strict=strict) as box:
        return box.read(variant, emitter=emitter, emergency=emergency, strict=strict)


def read_l3d(path: str | os.PathLike, *, variant=None, meshes: bool = True) -> L3dModel:
    """The L3D model of an ``.l3d`` file, or of a GLDF container's variant.

    The archive is opened with every limit of this module (the L3D inside a
    container too) and :mod:`luxkit.formats.l3d`'s face and depth limits.
    """
    archive = _Archive(path)
    with archive:
        if "structure.xml" in archive.members and "product.xml" not in archive.members:
            return model_from_archive(archive) if meshes else structure_from_archive(archive)
    with GldfContainer(path) as box:
        return box.geometry(variant, meshes=meshes)


def luminaire_mesh(path: str | os.PathLike, *, variant=None):
    """The luminaire's 3-D model (a :class:`trimesh.Trimesh`, metres) of an ``.l3d`` file
    or a GLDF variant: for a scene's ``[[mesh]] file = "x.gldf"``."""
    return read_l3d(path, variant=variant).mesh()


def product_spec(path: str | os.PathLike, *, strict: bool = True) -> ProductSpec:
    """Everything of a container that luxkit can write again: every variant, its emitters
    (the photometry files' own bytes, parsed for the descriptive photometry; URL files as
    URLs), their ratings, light sources, rotations and emergency behaviour, and the first
    local L3D geometry (for :func:`luxkit.formats.gldf_writer.format_product`)."""
    box = GldfContainer(path, strict=strict)
    with box:
        product = box.product
        cache: dict[str, tuple] = {}
        geometry = None
        variants = []
        for v in product.variants:
            emitters = []
            for e in v.emitters:
                if not e.photometric:
                    continue
                emitters.append(_emitter_spec(box, e, cache, strict))
            if not emitters:
                continue
            local = [f for f in v.geometry_files if f.content_type.lower() == "geo/l3d"
                     and f.kind != "url" and f.member is not None]
            if geometry is None and local and (len(emitters) > 1 or any(
                    x.external_name for x in emitters)):
                member = local[0].member
                assert member is not None
                geometry = (posixpath.basename(member), box._archive.read(member))
            variants.append(VariantSpec(v.id, v.name, emitters, v.product_number,
                                        v.description))
        if not variants:
            raise InputError(f"{box.path}: no variant has photometry to write")
        return ProductSpec(product.manufacturer, product.name, variants,
                           product.product_number, product.description, product.unique_id,
                           geometry)


def _emitter_spec(box: GldfContainer, e, cache: dict, strict: bool) -> EmitterSpec:
    f = e.file
    spec = EmitterSpec(name=e.name, rated_flux_lm=e.rated_flux_lm,
                       input_power_w=e.input_power_w, light_source=e.light_source,
                       cct_k=e.cct_k, cri=e.cri, emergency=e.emergency,
                       emergency_factor=e.emergency_factor, rotation_deg=e.rotation_deg,
                       external_name=e.external_name, content_type=f.content_type)
    if f.kind == "url":
        spec.url = f.name
        return spec
    if f.member is None:
        raise InputError(f"{box.path}: the photometry file {quote(f.name)} is not in the "
                         "archive")
    if f.member not in cache:
        data = box._archive.read(f.member)
        cache[f.member] = (data, read_member(box._archive, f, strict=strict))
    spec.data, spec.dist = cache[f.member]
    spec.file_name = posixpath.basename(f.member)
    return spec


def extract_photometry(path: str | os.PathLike, out_dir: str | os.PathLike, *,
                       force: bool = False) -> tuple[list[Path], list[GldfFile]]:
    """Write every photometry file (``ldc/...``) of a container into ``out_dir``: all or none.

    Before the first file is written, every output name is checked (no two
    files of one base name, letter case ignored, as a case-insensitive file
    system would clash; no existing output unless ``force``; no link, folder or
    read-only file), every member's declared size against the limits, and
    every member is read and its CRC checked. Should writing still fail (a
    full disk), the files this call created are removed again.

    Returns
    -------
    written : list of Path
        One file per local photometry ``File``, named after its base name.
    urls : list of GldfFile
        Photometry given by URL: listed, not fetched.

    Raises
    ------
    InputError
        Two files with the same base name, an existing output (unless
        ``force``), a limit, or any container problem (see :func:`open_gldf`).
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out}: expected an output folder, found a file")
    archive, product = _open(path)
    with archive:
        local, urls = _photometry_files(product)
        targets = _extraction_targets(archive.path, local, out, force=force)
        archive.reserve([f.member for f in local])
        data = [archive.read(f.member) for f in local]  # type: ignore[arg-type]
    return _write_all(list(zip(targets, data)), out, force=force), urls


def _photometry_files(product: GldfProduct) -> tuple[list[GldfFile], list[GldfFile]]:
    """(photometry files in the archive, photometry files given by URL)."""
    ldc = [f for f in product.files.values() if f.content_type.lower().startswith("ldc/")]
    return ([f for f in ldc if f.kind != "url" and f.member is not None],
            [f for f in ldc if f.kind == "url"])


def _extraction_targets(archive_path: str, files: list[GldfFile], out: Path, *,
                        force: bool) -> list[Path]:
    """The output path of each file, once none clashes with another or may not be written."""
    names: dict[str, str] = {}
    targets = []
    for f in files:
        assert f.member is not None
        base = posixpath.basename(f.member)
        key = base.casefold()
        if key in names:
            raise InputError(f"{archive_path}: {f.member} and {names[key]} would both be "
                             f"extracted as {base}")
        names[key] = f.member
        target = out / base
        if target.exists() and not force:
            raise InputError(f"{target}: exists (use force=True / --force to replace it)")
        check_target(target, force=force)
        targets.append(target)
    return targets


def _write_all(outputs: list[tuple[Path, bytes]], out: Path, *, force: bool) -> list[Path]:
    """Write each (path, data) atomically; on a failure remove the files this call created."""
    if outputs:
        out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    created: list[Path] = []
    try:
        for target, data in outputs:
            new = not target.exists()
            written.append(write_atomic(target, data, force=force))
            if new:
                created.append(target)
    except BaseException:
        for p in created:
            p.unlink(missing_ok=True)
        raise
    return written

