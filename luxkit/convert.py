"""Writing and converting photometric files, with a report of what could not be kept.

- :func:`write` writes a :class:`~luxkit.Distribution` as IES LM-63-2002/2019
  or EULUMDAT (format from the extension or ``format=``), atomically (a
  temporary file in the target folder, then :func:`os.replace`; on any error
  the temporary file is removed and the target is untouched), and refuses to
  overwrite the file the distribution was read from unless ``force=True``.
- :func:`convert` reads a file and writes it in another format or version.
- :func:`convert_many` converts a folder or a glob. It plans every output
  before writing any: an output that is an input of the batch, or the output of
  two inputs, fails those inputs and nothing is written there; an input is never
  overwritten. A failing file (of any error) never stops the batch and never
  leaves a partial output.

An existing target is replaced only if it is a regular file; a read-only one
only with ``force=True`` (see :func:`luxkit._io.check_target`).

Every conversion returns a :class:`ConversionReport`. Its ``warnings`` list
whatever the target cannot hold (LORL/DFF going to IES, TILT going to
EULUMDAT, type B resampled to C-gamma on a stated grid, ...); ``notes`` list
changes of form only (a multiplier folded in, a 360 plane added). Before the
file is written its text is read back with luxkit's own reader, and the flux
of the result is compared with the source's (``flux_change``).
"""

from __future__ import annotations

import fnmatch
import io
import os
import re
import warnings
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .distribution import Distribution
from ._input import require_regular_file
from ._io import (check_target, is_temp_name, output_conflicts, remove_stale_temps,
                  same_file, write_atomic)
from .errors import InputError, LuxkitError, LuxkitWarning, ParseError
from .formats import decode, parse, read
from .formats.eulumdat_writer import ldt_bytes
from .formats.gldf import GldfContainer, format_gldf, product_spec
from .formats.gldf_writer import format_product
from .formats.ies_writer import ies_bytes
from .formats.tm33_writer import encode_tm33, format_tm33
from .photometry import luminous_flux

__all__ = ["write", "encode", "convert", "convert_product", "convert_many", "expand_inputs",
           "ConversionReport", "BatchResult", "BatchPlan", "plan_batch", "FORMATS",
           "format_from_extension", "glob_paths"]

#: Output formats and their file extension.
FORMATS = {"ies": ".ies", "ldt": ".ldt", "tm33": ".xml", "gldf": ".gldf"}
_EXT = {".ies": "ies", ".ldt": "ldt", ".eul": "ldt", ".xml": "tm33", ".gldf": "gldf"}
_LOSSY = ("warn", "error", "allow")


@dataclass
class ConversionReport:
    """What a conversion did.

    Attributes
    ----------
    source : str or None
        The input file (None when a distribution built in memory was written).
    target : str
        The file written.
    format : str
        ``"ies"`` or ``"ldt"``.
    version : str
        ``"LM-63-2002"``, ``"LM-63-2019"`` or ``"EULUMDAT"``.
    warnings : list of str
        Data the target cannot hold, or changed in value.
    notes : list of str
        Changes of form only.
    flux_source_lm, flux_written_lm : float or None
        Exact flux of luxkit's model of the source and of the file as written
        (read back).
    max_intensity_change : float or None
        Largest change of intensity at the written file's nodes, relative to
        the maximum (None when the data were resampled to another type).
    written : bool
        False until the file has been replaced into place.
    """

    source: str | None
    target: str
    format: str
    version: str = ""
    warnings: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    flux_source_lm: float | None = None
    flux_written_lm: float | None = None
    max_intensity_change: float | None = None
    written: bool = False

    def __post_init__(self) -> None:
        # what warn/note recorded, so that de-duplicating is O(1) per message (a list
        # scan made a file with many read warnings quadratic)
        self._seen_warnings, self._seen_notes = set(self.warnings), set(self.notes)

    def warn(self, message: str) -> None:
        """Record a warning of the loss report (each message once)."""
        if message not in self._seen_warnings:
            self._seen_warnings.add(message)
            self.warnings.append(message)

    def note(self, message: str) -> None:
        """Record a note of the loss report: information, not a loss (each message once)."""
        if message not in self._seen_notes:
            self._seen_notes.add(message)
            self.notes.append(message)

    @property
    def flux_change(self) -> float | None:
        """flux_written / flux_source - 1 (None if unknown or the source emits nothing)."""
        if not self.flux_source_lm or self.flux_written_lm is None:
            return None
        return self.flux_written_lm / self.flux_source_lm - 1.0

    def to_dict(self) -> dict:
        """The report as a JSON-ready dict (what ``luxkit convert --json`` prints per file)."""
        return {"source": self.source, "target": self.target, "format": self.format,
                "version": self.version, "written": self.written, "warnings": self.warnings,
                "notes": self.notes, "flux_source_lm": self.flux_source_lm,
                "flux_written_lm": self.flux_written_lm, "flux_change": self.flux_change,
                "max_intensity_change": self.max_intensity_change}


def format_from_extension(path: str | os.PathLike) -> str | None:
    """The output format a file name's extension names, or None (an unknown extension, or
    what only looks like one: ``Philips_SP542P_0.9_DEMO``).

    >>> format_from_extension("a.IES"), format_from_extension("out/Philips_SP542P_0.9_DEMO")
    ('ies', None)
    """
    return _EXT.get(Path(path).suffix.lower())


def _target_format(path: Path, format: str | None) -> str:
    if format is not None:
        f = str(format).lower().lstrip(".")
        f = {"eul": "ldt", "eulumdat": "ldt", "tm-33": "tm33", "xml": "tm33"}.get(f, f)
        if f not in FORMATS:
            raise InputError(f"format must be one of {', '.join(FORMATS)}, found {format!r}")
        return f
    by_ext = format_from_extension(path)
    if by_ext is None:
        raise InputError(f"{path}: cannot tell the format from the extension "
                         f"{path.suffix or '(none)'!r}; use .ies, .ldt, .xml (TM-33) or .gldf, or give format=")
    return by_ext


def _same_file(a: str | os.PathLike | None, b: Path) -> bool:
    if not a or str(a).startswith("<"):
        return False
    return same_file(a, b)


def _max_change(src: Distribution, out: Distribution) -> float | None:
    if src.photometric_type != out.photometric_type:
        return None
    h, v = np.meshgrid(out.h_stored_deg, out.v_stored_deg, indexing="ij")
    if out.photometric_type == "C":
        h = np.mod(h, 360.0)
    a = src.intensity_native(h, v)
    b = out.intensity_native(h, v)
    top = np.nanmax(np.abs(src.stored_cd)) if src.values_stored.size else 0.0
    if not top:
        return 0.0
    return float(np.nanmax(np.abs(a - b)) / top)


def format_text(dist: Distribution, fmt: str, report: ConversionReport, *, version=None,
                symmetry: str = "keep", symmetry_tol: float = 1e-6,
                c_step_deg: float | None = None, gamma_step_deg: float | None = None,
                file_name: str | None = None) -> bytes:
    """The encoded bytes of ``dist`` in format ``fmt`` (losses go to ``report``)."""
    if fmt == "ies":
        return ies_bytes(dist, report, version=version, symmetry=symmetry,
                         symmetry_tol=symmetry_tol)
    if fmt == "tm33":
        report.version = "TM-33-23"
        return encode_tm33(format_tm33(dist, symmetry=symmetry, symmetry_tol=symmetry_tol,
                                       report=report))
    if fmt == "gldf":
        data = format_gldf(dist, report=report, name=file_name or "photometry")
        report.version = "GLDF 1.0.0-rc.3"  # after: the embedded file's writer set its own
        return data
    if version is not None:
        raise InputError(f"version applies to IES output only, found version={version!r} "
                         "for EULUMDAT")
    return ldt_bytes(dist, report, symmetry=symmetry, symmetry_tol=symmetry_tol,
                     c_step_deg=c_step_deg, gamma_step_deg=gamma_step_deg, file_name=file_name)


def encode(dist: Distribution, format: str, *, version: str | int | None = None,
           symmetry: str = "keep", symmetry_tol: float = 1e-6,
           c_step_deg: float | None = None, gamma_step_deg: float | None = None,
           source: str | os.PathLike | None = None,
           target: str | os.PathLike = "-") -> tuple[bytes, ConversionReport]:
    """The bytes of ``dist`` in ``format`` and the report of what they lose (nothing written).

    Options as for :func:`write`; ``target`` names the destination in the report
    (``"-"``: standard output) and, for EULUMDAT and GLDF, the file name stored inside.

    Examples
    --------
    >>> import luxkit
    >>> d = luxkit.Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]])
    >>> data, report = encode(d, "ies")
    >>> data.startswith(b"IESNA:LM-63-2002"), report.target, report.written
    (True, '-', False)
    """
    if not isinstance(dist, Distribution):
        raise InputError(f"encode expects a Distribution, found {type(dist).__name__}")
    fmt = _target_format(Path("x"), format)
    src = source if source is not None else dist.meta.source
    stem = Path(target).stem if str(target) != "-" else Path(str(src or "photometry")).stem
    report = ConversionReport(str(src) if src and not str(src).startswith("<") else None,
                              str(target), fmt)
    data = format_text(dist, fmt, report, version=version, symmetry=symmetry,
                       symmetry_tol=symmetry_tol, c_step_deg=c_step_deg,
                       gamma_step_deg=gamma_step_deg,
                       file_name=stem[:8] if fmt == "ldt" else stem if fmt == "gldf" else None)
    _verify(dist, data, fmt, report)
    return data, report


def write(dist: Distribution, path: str | os.PathLike, *, format: str | None = None,
          version: str | int | None = None, symmetry: str = "keep",
          symmetry_tol: float = 1e-6, c_step_deg: float | None = None,
          gamma_step_deg: float | None = None, force: bool = False, lossy: str = "warn",
          source: str | os.PathLike | None = None) -> ConversionReport:
    """Write a distribution as an IES or EULUMDAT file, atomically.

    Parameters
    ----------
    dist : Distribution
    path : path
        The file to write; its extension (``.ies``, ``.ldt``, ``.eul``) sets
        the format unless ``format`` is given.
    format : {"ies", "ldt"}, optional
    version : {"2002", "2019"}, optional
        IES version (default: 2019 for a 2019 source, else 2002).
    symmetry : str
        ``"keep"`` (the stored symmetry), ``"auto"`` (compress to the highest
        symmetry the data have within ``symmetry_tol``) or a symmetry name;
        see :func:`luxkit.formats.ies_writer.format_ies` and
        :func:`luxkit.formats.eulumdat_writer.format_ldt`.
    c_step_deg, gamma_step_deg : float, optional
        Grid for resampling type A/B data to C-gamma (EULUMDAT output).
    force : bool
        Allow ``path`` to be the file the distribution was read from, or a
        read-only file. A symbolic link, device, FIFO or folder is refused
        whatever ``force`` says.
    lossy : {"warn", "error", "allow"}
        What to do when the target cannot hold everything: issue each report
        warning as a :class:`~luxkit.errors.LuxkitWarning` (default), raise
        :class:`~luxkit.errors.InputError` without writing, or only record it
        in the report.
    source : path, optional
        The input file, if not ``dist.meta.source``.

    Returns
    -------
    ConversionReport

    Examples
    --------
    >>> import tempfile, pathlib, luxkit
    >>> d = luxkit.Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]])
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "lamp.ies"
    >>> r = write(d, out)
    >>> r.version, r.written, luxkit.read(out).values_stored.tolist()
    ('LM-63-2002', True, [[100.0, 0.0]])
    """
    if not isinstance(dist, Distribution):
        raise InputError(f"write expects a Distribution, found {type(dist).__name__}")
    if lossy not in _LOSSY:
        raise InputError(f"lossy must be one of {', '.join(_LOSSY)}; found {lossy!r}")
    target = Path(path)
    fmt = _target_format(target, format)
    src = source if source is not None else dist.meta.source
    if not force and target.exists() and _same_file(src, target):
        raise InputError(f"{target}: refusing to overwrite the input file (use "
                         "force=True)")
    check_target(target, force=force)  # before the work; checked again at the rename
    data, report = encode(dist, fmt, version=version, symmetry=symmetry,
                          symmetry_tol=symmetry_tol, c_step_deg=c_step_deg,
                          gamma_step_deg=gamma_step_deg, source=src, target=target)
    return _write_checked(target, data, report, force=force, lossy=lossy)


def _write_checked(target: Path, data: bytes, report: ConversionReport, *, force: bool,
                   lossy: str) -> ConversionReport:
    """Write ``data`` atomically as the report's policy ``lossy`` allows (see :func:`write`)."""
    if report.warnings and lossy == "error":
        raise InputError(f"{target}: not written, the target cannot hold everything: "
                         + "; ".join(report.warnings))
    write_atomic(target, data, force=force)
    report.written = True
    if lossy == "warn":
        for w in report.warnings:
            warnings.warn(f"{target.name}: {w}", LuxkitWarning, stacklevel=3)
    return report


def _verify(dist: Distribution, data: bytes, fmt: str, report: ConversionReport) -> None:
    """Read the written bytes back and compare flux and intensities."""
    if fmt == "gldf":  # read the embedded file back (luxkit's own container layout)
        with zipfile.ZipFile(io.BytesIO(data)) as z:
            member = next(n for n in z.namelist() if n.startswith("ldc/"))
            data = z.read(member)
        fmt = "ldt" if member.endswith(".ldt") else "ies"
    text, enc = decode(data)
    if fmt == "ies":
        # the writer keeps a TILT=<file> reference only when the source's tilt file was not
        # read (lenient mode): there is no tilt data to compare, and the file need not be
        # next to the output, so check the rest of the file without it
        text = re.sub(r"(?im)^([ \t]*TILT[ \t]*=)(?![ \t]*(?:NONE|INCLUDE)[ \t\r]*$)[^\r\n]*",
                      r"\1NONE", text, count=1)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            back = parse(text, format=fmt, source=report.target, strict=True, encoding=enc,
                         base_dir=Path(report.target).parent)
    except LuxkitError as exc:  # a writer bug: never write such a file
        raise LuxkitError(f"{report.target}: not written, the output does not read back: "
                          f"{str(exc).splitlines()[0]}") from None
    report.flux_source_lm = luminous_flux(dist)
    report.flux_written_lm = luminous_flux(back)
    report.max_intensity_change = _max_change(dist, back)
    change = report.flux_change
    if change is not None and abs(change) > 1e-3:
        report.warn(f"the flux changed by {100 * change:+.3f} % "
                    f"({report.flux_source_lm:.6g} -> {report.flux_written_lm:.6g} lm)")


def convert(source: str | os.PathLike, target: str | os.PathLike, *,
            strict: bool = True, allow_paths=None, variant=None, emitter: int | None = None,
            **options) -> ConversionReport:
    """Read ``source`` and write it to ``target`` (options as for :func:`write`).

    ``allow_paths``, ``variant`` (a GLDF variant) and ``emitter`` (one emitter of a
    GLDF variant or TM-33 file) are passed to :func:`luxkit.read`.

    Examples
    --------
    >>> import tempfile, pathlib, luxkit
    >>> tmp = pathlib.Path(tempfile.mkdtemp())
    >>> d = luxkit.Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]])
    >>> _ = write(d, tmp / "a.ies")
    >>> r = convert(tmp / "a.ies", tmp / "a.ldt", lossy="allow")
    >>> r.format, round(r.flux_change, 12)
    ('ldt', 0.0)
    """
    src = Path(source)
    if variant is None and emitter is None and _is_container(src) and \
            _target_format(Path(target), options.get("format")) == "gldf":
        return convert_product(src, target, strict=strict, force=options.get("force", False),
                               lossy=options.get("lossy", "warn"))
    dist = read(src, strict=strict, allow_paths=allow_paths, variant=variant, emitter=emitter)
    report = write(dist, target, source=src, **options)
    for w in dist.warnings:
        report.note(f"read: {w.message}")
    return report


def _is_container(path: Path) -> bool:
    try:
        with open(require_regular_file(path, what="a photometric file"), "rb") as fh:
            return fh.read(4) == b"PK\x03\x04"
    except OSError:
        return False


def convert_product(source: str | os.PathLike, target: str | os.PathLike, *,
                    strict: bool = True, force: bool = False, lossy: str = "warn"
                    ) -> ConversionReport:
    """Write every variant of the GLDF container ``source`` into the container ``target``.

    The photometry files keep their bytes (nothing is lost there); product
    metadata, variants, emitters (ratings, light sources, CCT, CRI, rotations,
    emergency behaviour) and the L3D geometry are written again
    (:func:`luxkit.formats.gldf_writer.format_product`). Before writing, the
    new container is read back: each variant's flux must equal the source's
    (``flux_source_lm`` / ``flux_written_lm`` are the first variant's; a change
    in any variant is a warning).
    """
    src, out = Path(source), Path(target)
    if lossy not in _LOSSY:
        raise InputError(f"lossy must be one of {', '.join(_LOSSY)}; found {lossy!r}")
    if not force and out.exists() and _same_file(src, out):
        raise InputError(f"{out}: refusing to overwrite the input file (use force=True)")
    check_target(out, force=force)
    spec = product_spec(src, strict=strict)
    report = ConversionReport(str(src), str(out), "gldf", version="GLDF 1.0.0-rc.3")
    data = format_product(spec, report=report, name=out.stem)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LuxkitWarning)
        with GldfContainer(src, strict=strict) as a, GldfContainer(out, data=data) as b:
            for v in a.product.variants:
                if not any(e.photometric and e.file.kind != "url" for e in v.emitters
                           if e.file is not None):
                    continue
                f_src, f_out = luminous_flux(a.read(v.id)), luminous_flux(b.read(v.id))
                if report.flux_source_lm is None:
                    report.flux_source_lm, report.flux_written_lm = f_src, f_out
                report.note(f"variant {v.id}: {f_src:.6g} lm -> {f_out:.6g} lm")
                if f_src and abs(f_out / f_src - 1.0) > 1e-9:
                    report.warn(f"variant {v.id}: the flux changed from {f_src:.6g} to "
                                f"{f_out:.6g} lm")
    return _write_checked(out, data, report, force=force, lossy=lossy)


@dataclass
class BatchResult:
    """Outcome of :func:`convert_many`.

    Attributes
    ----------
    converted : list of ConversionReport
    failed : list of (str, str)
        (input file, one-line reason).
    """

    converted: list[ConversionReport] = field(default_factory=list)
    failed: list[tuple[str, str]] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """Whether no file of the batch failed."""
        return not self.failed


_PHOTOMETRIC_EXT = (".ies", ".ldt", ".eul", ".xml", ".gldf")


def _walk(folder: Path, skip: Path | None = None) -> list[Path]:
    """The photometric files under ``folder``, recursively, hidden files and folders skipped,
    and the folder ``skip`` (a batch's output folder inside its input folder) not entered."""
    found = []
    skip_key = skip.resolve() if skip is not None and skip.is_dir() else None
    for root, dirs, names in os.walk(folder):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".")
                         and (Path(root) / d).resolve() != skip_key)
        found += [Path(root) / n for n in names if not n.startswith(".")
                  and Path(n).suffix.lower() in _PHOTOMETRIC_EXT
                  and (Path(root) / n).is_file()]
    return found


def _has_magic(part: str) -> bool:
    return any(ch in part for ch in "*?[")


def _split_glob(pattern: str) -> tuple[Path, tuple[str, ...]]:
    """The folder part of a glob pattern before its first wildcard, and the components
    from there on."""
    parts = Path(pattern).parts
    k = next(i for i, part in enumerate(parts) if _has_magic(part))
    return (Path(*parts[:k]) if k else Path(".")), parts[k:]


def _entries(folder: Path, part: str) -> list[Path]:
    """The entries of ``folder`` whose name matches one pattern component, as :mod:`glob`
    matches them (a wildcard does not match a leading dot; an unreadable folder is empty)."""
    if not _has_magic(part):
        return [folder / part] if os.path.lexists(folder / part) else []
    try:
        names = os.listdir(folder)
    except OSError:
        return []
    hidden_ok = part.startswith(".")
    return [folder / n for n in names if (hidden_ok or not n.startswith("."))
            and fnmatch.fnmatchcase(n, part)]


def glob_paths(pattern: str) -> list[Path]:
    """The paths ``glob.glob(pattern, recursive=True)`` matches, but a folder reached again
    through a link (``ln -s . loop``) is not walked again, so a link loop ends.

    Each real folder is visited at most once per pattern component; a file is found
    through the first way there (the batch keeps one path per file anyway).

    >>> import os, pathlib, tempfile
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "a.ies").write_text("")
    >>> os.symlink(".", d / "l1"); os.symlink(".", d / "l2")
    >>> [p.name for p in glob_paths(f"{d}/**/*.ies")]
    ['a.ies']
    """
    root, rest = _split_glob(pattern)
    found: list[Path] = []
    seen: set[tuple[str, int]] = set()

    def visit(folder: Path, i: int) -> None:
        key = (os.path.realpath(folder), i)
        if key in seen:
            return
        seen.add(key)
        part, last = rest[i], i == len(rest) - 1
        if part == "**":
            below = [p for p in _entries(folder, "*") if p.is_dir()]
            if last:
                found.extend(_entries(folder, "*"))
            else:
                visit(folder, i + 1)
            for sub in below:
                visit(sub, i)
            return
        for p in _entries(folder, part):
            if last:
                found.append(p)
            elif p.is_dir():
                visit(p, i + 1)

    visit(root, 0)
    return found


def batch_inputs(specs, *, skip: str | os.PathLike | None = None) -> list[tuple[Path, Path]]:
    """(file, path relative to its root) for every input a batch names, sorted by file.

    ``specs`` is one spec or a list of them; each is a folder (its photometric
    files, ``.ies``/``.ldt``/``.eul``/``.xml``/``.gldf``, walked recursively,
    hidden files and folders skipped), a glob pattern (the files it matches
    except luxkit's temporary files, :func:`luxkit._io.is_temp_name`) or a file.
    The relative path keeps the tree under a folder or below a glob's fixed
    part; plain files are taken relative to their common folder. A folder
    ``skip`` (the output folder of a batch) is not walked into, so a second run
    never takes the first run's outputs as inputs.

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> for name in ("a.ies", "sub/b.ldt", ".hidden/c.ies", "sub/.d.ies", "e.txt"):
    ...     (d / name).parent.mkdir(exist_ok=True)
    ...     _ = (d / name).write_text("")
    >>> [str(rel) for _, rel in batch_inputs(d)]
    ['a.ies', 'sub/b.ldt']
    """
    specs = [specs] if isinstance(specs, (str, os.PathLike)) else list(specs)
    pairs, loose = [], []
    for spec in specs:
        s, p = str(spec), Path(spec)
        if p.is_dir():
            pairs += [(f, f.relative_to(p)) for f in _walk(p, Path(skip) if skip else None)]
        elif any(ch in s for ch in "*?["):
            root = _split_glob(s)[0]
            pairs += [(f, Path(os.path.relpath(f, root))) for f in glob_paths(s)
                      if not is_temp_name(str(f)) and f.is_file()]
        elif p.exists():
            loose.append(require_regular_file(p, what="a photometric file"))
        else:
            raise InputError(f"{s}: no such file, folder or matching pattern")
    if loose:
        common = Path(os.path.commonpath([str(f.resolve().parent) for f in loose]))
        pairs += [(f, f.resolve().relative_to(common)) for f in loose]
    seen, unique = set(), []
    for f, rel in sorted(pairs):
        key = f.resolve()
        if key not in seen:
            seen.add(key)
            unique.append((f, rel))
    return unique


def expand_inputs(spec) -> list[Path]:
    """The photometric files a folder, glob, file or list of them names (:func:`batch_inputs`).

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> for name in ("a.ies", ".b.ies", ".a.ies.x1y2z3w4.luxkit-tmp", "c.txt"):
    ...     _ = (d / name).write_text("")
    >>> [p.name for p in expand_inputs(d)], [p.name for p in expand_inputs(f"{d}/.*")]
    (['a.ies'], ['.b.ies'])
    """
    return [f for f, _ in batch_inputs(spec)]


def plan_outputs(inputs: list[tuple[Path, Path]], out_dir: Path, ext: str) -> list[Path]:
    """The output of each (file, relative path): ``out_dir / relative`` with the target's
    extension ``ext`` (``".ldt"``, ``".pdf"``, ...). Where several inputs would share an
    output (``lamp.ies`` and ``lamp.ldt`` to EULUMDAT), an input already in the target
    format keeps the plain name and each other keeps its own extension too
    (``lamp.ies.ldt``).

    >>> from pathlib import Path
    >>> [str(p) for p in plan_outputs([(Path("a/l.ies"), Path("l.ies")),
    ...     (Path("a/l.ldt"), Path("l.ldt")), (Path("a/m.ies"), Path("s/m.ies"))], Path("o"), ".ldt")]
    ['o/l.ies.ldt', 'o/l.ldt', 'o/s/m.ldt']
    """
    plain = [out_dir / rel.with_suffix(ext) for _, rel in inputs]
    count: dict[Path, int] = {}
    for t in plain:
        count[t] = count.get(t, 0) + 1
    return [t if count[t] == 1 or rel.suffix.lower() == ext
            else out_dir / rel.with_name(rel.name + ext)
            for t, (_, rel) in zip(plain, inputs)]


def convert_many(sources, out_dir: str | os.PathLike, *, to: str, strict: bool = True,
                 progress=None, **options) -> BatchResult:
    """Convert many files into ``out_dir`` (created if needed) in the format ``to``.

    ``sources`` is a folder (walked recursively), a glob pattern, a file, or a
    list of these (see :func:`batch_inputs`). Outputs keep the inputs' relative
    tree under ``out_dir`` with the target's extension (:func:`plan_outputs`).
    Every output is planned before any is written: an input
    whose output would be an input of the batch (itself included), or the
    output of another input too, fails with the reason and nothing is written
    there, ``force`` or not (``force`` only allows replacing read-only
    outputs). A file that fails for any reason (an ``Exception``; an interrupt
    still stops the batch) is listed in ``failed`` with a one-line reason and
    leaves no output; the others go on. Stale temporary files of killed runs
    in ``out_dir`` are removed first (:func:`luxkit._io.remove_stale_temps`).
    ``progress(path)`` is called after each file. Losses are only recorded in
    each report (``lossy="allow"`` unless given).

    Examples
    --------
    >>> import tempfile, pathlib, luxkit
    >>> tmp = pathlib.Path(tempfile.mkdtemp())
    >>> _ = write(luxkit.Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 0.0]]), tmp / "a.ies")
    >>> (tmp / "b.ies").write_text("not a photometric file")
    22
    >>> res = convert_many(tmp, tmp / "out", to="ldt")
    >>> [pathlib.Path(r.target).name for r in res.converted]
    ['a.ldt']
    >>> [pathlib.Path(f).name for f, _ in res.failed]
    ['b.ies']
    >>> res = convert_many(tmp / "a.ies", tmp, to="ies")  # the output would be the input
    >>> "a.ies is this input file; not overwritten" in res.failed[0][1]
    True
    """
    fmt = _target_format(Path("x"), to)
    plan = plan_batch(sources, out_dir, FORMATS[fmt])
    options.setdefault("lossy", "allow")
    result = BatchResult()
    for k, (f, dst) in enumerate(zip(plan.files, plan.targets)):
        try:
            if k in plan.refused:
                raise InputError(plan.refused[k])
            dst.parent.mkdir(parents=True, exist_ok=True)
            result.converted.append(convert(f, dst, strict=strict, **options))
        except Exception as exc:  # noqa: BLE001 - one file's error never stops the batch
            result.failed.append((str(f), one_line(exc)))
        if progress is not None:
            progress(f)
    return result


@dataclass(frozen=True)
class BatchPlan:
    """The inputs of a batch, the output planned for each and the refused ones.

    ``refused[k]`` says why input ``k``'s output may not be written (it is an
    input of the batch, itself included, or the output of another input too).
    """

    files: list[Path]
    targets: list[Path]
    refused: dict[int, str]


def plan_batch(sources, out_dir: str | os.PathLike, ext: str) -> BatchPlan:
    """Plan a batch into ``out_dir`` before anything is written.

    The folder must not be a file; it is created, stale temporary files of
    killed runs in it are removed (:func:`luxkit._io.remove_stale_temps`), the
    sources are walked (:func:`batch_inputs`, never into ``out_dir``) and each
    input gets its output (:func:`plan_outputs`, extension ``ext``) and, where
    that output may not be written, the reason.
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out}: expected an output folder, found a file")
    inputs = batch_inputs(sources, skip=out)
    files = [f for f, _ in inputs]
    out.mkdir(parents=True, exist_ok=True)
    remove_stale_temps(out)
    targets = plan_outputs(inputs, out, ext)
    return BatchPlan(files, targets, _refusals(files, targets))


def _refusals(files: list[Path], targets: list[Path]) -> dict[int, str]:
    """Why the planned output of input ``k`` may not be written, by ``k``."""
    why = {}
    for c in output_conflicts(targets, files):
        dst = targets[c.index]
        if c.input is not None and same_file(c.input, files[c.index]):
            why[c.index] = f"output {dst} is this input file; not overwritten (write to " \
                           "another folder)"
        elif c.input is not None:
            why[c.index] = f"output {dst} is the input {c.input} of this batch; not overwritten"
        else:
            assert c.other is not None
            why[c.index] = f"output {dst} is also the output of {files[c.other]}; rename " \
                           "one of them"
    return why


def one_line(exc: BaseException) -> str:
    """The one-line message of an error in a batch report (a ParseError with its position)."""
    if isinstance(exc, ParseError):
        return exc.one_line()
    if isinstance(exc, OSError):
        return f"{exc.filename + ': ' if exc.filename else ''}{exc.strerror or exc}"
    text = str(exc).splitlines()[0] if str(exc) else ""
    if isinstance(exc, LuxkitError):
        return text or type(exc).__name__
    return f"unexpected {type(exc).__name__} (a luxkit bug){': ' + text if text else ''}"
