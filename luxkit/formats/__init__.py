"""File formats: one module per format, sharing :mod:`luxkit.formats._tokens`."""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ._tokens import TextReader, decode, parse_number, read_bytes

__all__ = ["read", "parse", "detect_format", "decode", "read_bytes", "TextReader", "parse_number"]


def detect_format(text: str, name: str = "") -> str:
    """``"ies"`` or ``"ldt"`` from the file name's extension, else from the content."""
    ext = Path(name).suffix.lower()
    if ext == ".ies":
        return "ies"
    if ext in (".ldt", ".eul"):
        return "ldt"
    head = text.lstrip("\ufeff")[:4096].upper()
    if "TILT" in head or "IESNA" in head or "LM-63" in head:
        return "ies"
    return "ldt"


def parse(text: str, *, format: str | None = None, source: str = "<string>",
          strict: bool = True, base_dir: str | Path | None = None, encoding: str = "utf-8",
          allow_paths=None):
    """Parse the text of a photometric file into a :class:`~luxkit.Distribution`.

    Parameters
    ----------
    text : str
        The whole file.
    format : {"ies", "ldt"}, optional
        Detected from ``source``'s extension or the content when omitted.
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
        from .ies import parse_ies

        return parse_ies(text, source=source, strict=strict, base_dir=base_dir,
                         encoding=encoding, allow_paths=allow_paths)
    if fmt == "ldt":
        from .eulumdat import parse_ldt

        return parse_ldt(text, source=source, strict=strict, encoding=encoding)
    raise InputError(f"format must be 'ies' or 'ldt', found {fmt!r}")


def read(path: str | Path, *, format: str | None = None, strict: bool = True,
         allow_paths=None):
    """Read an IES LM-63 or EULUMDAT file into a :class:`~luxkit.Distribution`.

    Only a regular file of at most 64 MB is read (``LUXKIT_MAX_INPUT_MB``, see
    :mod:`luxkit._input`). A ``TILT=<file>`` is read from the IES file's folder;
    ``allow_paths`` (as for :func:`parse`) allows other folders.

    Examples
    --------
    >>> import luxkit, pathlib
    >>> d = luxkit.read(next(pathlib.Path("data/ies_samples").glob("*.ies")))  # doctest: +SKIP
    """
    p = Path(path)
    text, encoding = decode(read_bytes(p))
    return parse(text, format=format, source=str(p), strict=strict, base_dir=p.parent,
                 encoding=encoding, allow_paths=allow_paths)
