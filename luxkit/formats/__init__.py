"""File formats: one module per format, sharing :mod:`luxkit.formats._tokens`."""

from __future__ import annotations

import os
import re
from pathlib import Path

from ..distribution import Distribution
from ..errors import InputError, quote
from ._tokens import TextReader, decode, parse_number, read_bytes
from .eulumdat import parse_ldt
from .ies import parse_ies
from .tm33 import is_tm33, parse_tm33

__all__ = ["read", "read_data", "parse", "detect_format", "FORMAT_NAMES", "decode", "read_bytes",
           "TextReader", "parse_number"]


#: Formats luxkit reads, by the name ``format=`` takes.
FORMAT_NAMES = ("ies", "ldt", "tm33", "gldf")
_EXTENSIONS = {".ies": "ies", ".ldt": "ldt", ".eul": "ldt", ".xml": "tm33", ".gldf": "gldf"}
_IES_MARK = re.compile(r"^[ \t]*(?:IESNA|IES:|TILT[ \t]*=)", re.I | re.M)
_IES_HEADER = re.compile(r"[ \t]*(?:IESNA|IES:)", re.I)
_NOT_PHOTOMETRIC = ("not a photometric file: expected IES LM-63 text (an IESNA: header or a "
                    "TILT= line), EULUMDAT text, a TM-33 XML document or a GLDF container, "
                    "found {what}")


def _looks_like_ldt(text: str) -> bool:
    """Lines 2-4 and 6 of an EULUMDAT header: Ityp 0-3, Isym 0-4, Mc and Ng whole numbers."""
    text = text.lstrip("\ufeff")
    lines = text[:512].splitlines()
    if len(lines) <= 6:  # the sixth line may go on past the prefix: split it all
        lines = text.splitlines()
    lines = lines[:6]
    if len(lines) < 6:
        return False
    fields = [lines[i].strip() for i in (1, 2, 3, 5)]
    if not all(f.isdigit() for f in fields):
        return False
    return int(fields[0]) <= 3 and int(fields[1]) <= 4


def _has_ies_mark(head: str, raw: bytes | None = None) -> bool:
    """True if a line of ``head`` starts with ``IESNA``, ``IES:`` or ``TILT=`` (any case).

    ``raw``: the bytes ``head`` was decoded from as Latin-1, if it was.
    """
    if _IES_MARK.match(head) is not None:  # most IES files say so on their first line
        return True
    # No line starts so unless the text holds the letters: a fast test that spares most
    # EULUMDAT files the regex, which tries every position. Upper-casing finds every
    # letter the regex matches case-insensitively except U+0130 (dotted I), which
    # Latin-1 bytes cannot hold.
    if raw is not None:
        raw_upper = raw.upper()  # ASCII letters only, as Latin-1 text needs
        found = b"IES" in raw_upper or b"TILT" in raw_upper
    elif head.isascii() or "\u0130" not in head:
        upper = head.upper()
        found = "IES" in upper or "TILT" in upper
    else:
        found = True
    return found and _IES_MARK.search(head) is not None


def _text_head(head: bytes | str) -> str:
    """The first 4096 characters as text (bytes as Latin-1), without a byte-order mark."""
    if isinstance(head, bytes):
        head = head[:4096].removeprefix(b"\xef\xbb\xbf").decode("latin-1")
    return head[:4096].lstrip("\ufeff")


def _content_format(head: bytes | str) -> str | None:
    """The format the first bytes show, ``"binary"``/``"xml"`` for other data, or None."""
    if is_tm33(head):
        return "tm33"
    raw = None
    if isinstance(head, bytes):
        if head[:4] == b"PK\x03\x04":
            return "gldf"
        if b"\x00" in head[:1024]:
            return "binary"
        raw = head.removeprefix(b"\xef\xbb\xbf")
        head = raw.decode("latin-1")
    head = head.lstrip("\ufeff")
    if head.lstrip().startswith("<"):
        return "xml"
    if _has_ies_mark(head, raw):
        return "ldt" if _ldt_with_tilt_text(head) else "ies"
    if _looks_like_ldt(head[:4096]):
        return "ldt"
    return None


def _ldt_with_tilt_text(head: str) -> bool:
    """An EULUMDAT header whose free text holds a line starting ``TILT=``.

    The IES mark there is text (a luminaire name written from an IES keyword,
    ``[LUMINAIRE] TILT=INCLUDE ...``), not an IES TILT line: no IES file has
    whole numbers on lines 2-4 and 6, and one that starts with an ``IESNA:``
    header stays IES.
    """
    return _IES_HEADER.match(head) is None and _looks_like_ldt(head[:4096])


def detect_format(data: bytes | str, name: str = "") -> str:
    """``"ies"``, ``"ldt"``, ``"tm33"`` or ``"gldf"``, from the extension and the content.

    An extension that names a format (``.ies``, ``.ldt``/``.eul``) decides when
    the content has that format's shape (an EULUMDAT header, an IES mark): the
    file is then read as what it is called, even if its text also shows the
    other format's mark (an EULUMDAT luminaire name ``TILT=INCLUDE ...``).
    Otherwise the content decides where it is clear (a zip is GLDF; an
    ``IESTM33`` root is TM-33; an ``IESNA`` header or a ``TILT=`` line is IES,
    unless the text has an EULUMDAT header and no ``IESNA`` header; an
    EULUMDAT header is EULUMDAT), so a misnamed file is read by its content;
    the extension alone decides where the content shows nothing. Data that is
    none of these (a picture, other XML, a scene file) is an
    :class:`~luxkit.errors.InputError`.

    >>> detect_format("IESNA:LM-63-2002\\nTILT=NONE\\n", "lamp.ldt")
    'ies'
    >>> detect_format("Maker\\n1\\n1\\n24\\n15\\n3\\n45\\nTILT=A\\n", "lamp.ldt")
    'ldt'
    >>> detect_format(b"\\x89PNG\\r\\n\\x1a\\n\\x00\\x00", "x.ies")
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: x.ies: not a photometric file: expected IES LM-63 text (an IESNA: header or a TILT= line), EULUMDAT text, a TM-33 XML document or a GLDF container, found binary data
    """
    head = data[:65536]
    found = _content_format(head)
    by_name = _EXTENSIONS.get(os.path.splitext(name)[1].lower())  # no Path: 10 us a read
    if found in FORMAT_NAMES:
        if found == "ies" and by_name == "ldt" and _looks_like_ldt(_text_head(head)):
            return by_name
        return found
    label = f"{name}: " if name else ""
    if found == "binary":
        raise InputError(label + _NOT_PHOTOMETRIC.format(what="binary data"))
    if found == "xml":
        raise InputError(label + _NOT_PHOTOMETRIC.format(what="an XML document without an "
                                                                "IESTM33 root element"))
    if by_name in ("ies", "ldt"):
        return by_name  # the reader says what is wrong with it, with a position
    text = data if isinstance(data, str) else data[:4096].decode("latin-1")
    first = text.strip().splitlines()[0][:40] if text.strip() else ""
    raise InputError(label + _NOT_PHOTOMETRIC.format(
        what=f"text starting {quote(first)}" if first else "an empty file"))


def parse(text: str, *, format: str | None = None, source: str = "<string>",
          strict: bool = True, base_dir: str | Path | None = None, encoding: str = "utf-8",
          allow_paths=None) -> Distribution:
    """Parse the text of a photometric file into a :class:`~luxkit.Distribution`.

    Parameters
    ----------
    text : str
        The whole file.
    format : {"ies", "ldt", "tm33"}, optional
        Detected from the content (then ``source``'s extension) when omitted
        (:func:`detect_format`).
    source : str
        Name used in messages.
    strict : bool
        Strict (default) raises ParseError on anything irregular; lenient reads
        what can sensibly be read and records each repair in ``dist.warnings``.
    base_dir : path, optional
        The folder of the file the text came from: a ``TILT=<file>`` (IES) is
        looked up there and must lie inside it. Without it no tilt file is
        read unless ``allow_paths`` allows it.
    allow_paths : None, True, folder or iterable of folders
        Where else a ``TILT=<file>`` may be read from: None (default) nowhere
        else, True anywhere, else these folders (see :mod:`luxkit._input`).
        A refused tilt file is an error (strict) or a warning, tilt not applied
        (lenient); it is never opened.
    """
    fmt = format or detect_format(text, source)
    if fmt == "ies":
        return parse_ies(text, source=source, strict=strict, base_dir=base_dir,
                         encoding=encoding, allow_paths=allow_paths)
    if fmt == "ldt":
        return parse_ldt(text, source=source, strict=strict, encoding=encoding)
    if fmt == "tm33":
        return parse_tm33(text, source=source, strict=strict)
    raise InputError(f"format must be 'ies', 'ldt' or 'tm33' for text, found {fmt!r}")


def read(path: str | Path, *, format: str | None = None, strict: bool = True,
         allow_paths=None, variant=None, emitter: int | None = None) -> Distribution:
    """Read an IES LM-63, EULUMDAT, TM-33 or GLDF file into a :class:`~luxkit.Distribution`.

    The format comes from the content (:func:`detect_format`) unless ``format``
    names it. ``variant`` picks a GLDF product variant (id, name or 1-based
    number; default the first), ``emitter`` one emitter (1-based) of a TM-33 file
    or of a GLDF variant (default: the sum of all, in the luminaire frame).

    Only a regular file of at most 64 MB is read (``LUXKIT_MAX_INPUT_MB``, see
    :mod:`luxkit._input`). A ``TILT=<file>`` is read from the IES file's folder;
    ``allow_paths`` (as for :func:`parse`) allows other folders.

    Reading many files: once a process has read about 16 MB of IES and EULUMDAT
    numbers (or has numba loaded), they are scanned by a compiled kernel, which
    luxkit loads then by itself (numba; 0.7-1.4 s once, repaid by then; about 3.5x
    the files per second on the corpus, 8x on large files; the same values bit for
    bit). A single read never imports numba.

    Examples
    --------
    >>> import luxkit, pathlib
    >>> d = luxkit.read(next(pathlib.Path("data/ies_samples").glob("*.ies")))  # doctest: +SKIP
    """
    p = path if isinstance(path, Path) else Path(path)
    data = read_bytes(p)
    fmt = _format_of(data, str(p), format)
    if variant is not None and fmt != "gldf":
        raise InputError(f"{p}: variant= applies to GLDF containers, found a {fmt} file")
    if fmt == "gldf":
        from .gldf import read_gldf  # zipfile and the XML reader, only for a container

        return read_gldf(p, variant=variant, emitter=emitter, strict=strict)
    return read_data(data, format=fmt, source=str(p), strict=strict, base_dir=p.parent,
                     allow_paths=allow_paths, emitter=emitter)


def _format_of(data: bytes, source: str, format: str | None) -> str:
    fmt = format or detect_format(data, source)
    if fmt not in FORMAT_NAMES:
        raise InputError(f"format must be one of {', '.join(FORMAT_NAMES)}, found {format!r}")
    return fmt


def read_data(data: bytes, *, format: str | None = None, source: str = "<stdin>",
              strict: bool = True, base_dir: str | Path | None = None, allow_paths=None,
              emitter: int | None = None) -> Distribution:
    r"""A :class:`~luxkit.Distribution` from the bytes of an IES, EULUMDAT or TM-33 file.

    For data that come from no file (standard input): ``source`` names it in
    messages; the text is decoded as :func:`read` decodes a file; ``base_dir``,
    ``allow_paths`` and ``emitter`` are as for :func:`parse` and :func:`read`.
    A GLDF container (a zip) is only read from a file (:func:`read`).

    Examples
    --------
    >>> d = read_data(b"IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 10\n0 90\n0\n"
    ...               b"100 0\n")
    >>> d.meta.format, d.meta.source
    ('ies', '<stdin>')
    """
    fmt = _format_of(data, source, format)
    if fmt == "gldf":
        raise InputError(f"{source}: a GLDF container is read from a file only; give its "
                         "file name")
    if fmt == "tm33":
        return parse_tm33(data, source=source, strict=strict, emitter=emitter)
    text, encoding = decode(data)
    return parse(text, format=fmt, source=source, strict=strict, base_dir=base_dir,
                 encoding=encoding, allow_paths=allow_paths)
