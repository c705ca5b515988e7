"""A catalogue table of photometric files: one row per file (per variant for GLDF).

:func:`catalog` walks folders and globs (:func:`luxkit.convert.batch_inputs`),
reads every IES, EULUMDAT, TM-33 and GLDF file it finds and returns one
:mod:`pandas` row per file with its identity (relative path, size, SHA-256)
and the figures of ``luxkit info --json`` (:func:`luxkit.describe`), so the
two cannot differ. A file that does not read is a row too, with the one-line
error in ``error`` and the figures missing; a run never stops on a bad file.

``previous=`` (a catalogue table, or the path of one written earlier) makes an
update: a file whose path and SHA-256 are in it keeps its rows unread. With
``workers=N`` the files are read in batches by N processes forked from this one
(a run of fewer than :data:`PARALLEL_MIN_FILES` files stays in this process, and
``note`` says so); with a ``dask.distributed`` ``client=``, as a dask bag on the
cluster. The table is the same as from one process.

pandas (and pyarrow for Parquet) are the optional extra ``catalog``, dask the
extra ``dask``; they are imported only when used, and a missing one is named
(``pip install luxkit[catalog]``).
"""

from __future__ import annotations

import hashlib
import math
import multiprocessing
import os
from pathlib import Path
from typing import Any, Callable, Iterable

from . import _jit
from ._io import atomic_output
from .convert import batch_inputs, one_line
from .errors import InputError, LuxkitError, printable
from .formats import detect_format, read, read_bytes, read_data
from .formats.gldf import GldfContainer, GldfVariant
from .glare import catalogue_ugr_values, reported_ugr
from .photometry import CATALOGUE_SUMMARY_KEYS, describe

__all__ = ["COLUMNS", "PARALLEL_MIN_FILES", "catalog", "file_rows", "info_row", "read_catalog",
           "write_catalog"]

#: ``catalog(workers=N)`` reads in this process when fewer files than this are to be read.
#: Forking two workers and closing them takes 30-60 ms and a row about 1.6 ms of CPU, so
#: they break even near 100 files on a quiet machine; the margin is for a busy one, where
#: the second core is not free (benchmarks/bench_catalog.py).
PARALLEL_MIN_FILES = 1000
#: At most this many files a worker task (a batch: one message each way per batch).
_BATCH_FILES = 64

_STR, _INT, _FLOAT = "string", "Int64", "float64"

#: The catalogue's columns and their pandas dtypes, in order. An empty text is missing. UGR is CIE 190 for room
#: 4H x 8H, reflectances 0.7/0.5/0.2, SHR 0.25 (missing without a luminous area, below the UGR
#: scale, where ``luxkit info`` says ``< 10``, or without light towards the eye).
#: ``ballast_factor`` is the file's (x the LM-63-1986/1991 ballast-lamp factor; 1 where the
#: format has none), ``ballast_factor_applied`` the factor in the row's flux, intensity and
#: efficacy figures: the same, or 1 with ``ballast=False`` (``--no-ballast``).
COLUMNS: dict[str, str] = {
    "path": _STR, "variant": _STR, "size_bytes": _INT, "sha256": _STR,
    "format": _STR, "version": _STR, "manufacturer": _STR, "catalogue_number": _STR,
    "luminaire": _STR, "lamp_flux_lm": _FLOAT, "luminaire_flux_lm": _FLOAT,
    "ballast_factor": _FLOAT, "ballast_factor_applied": _FLOAT,
    "input_watts": _FLOAT, "efficacy_lm_per_w": _FLOAT,
    "lor": _FLOAT, "dlor": _FLOAT, "ulor": _FLOAT,
    "beam_angle_deg": _FLOAT, "field_angle_deg": _FLOAT, "max_intensity_cd": _FLOAT,
    "cie_flux_code": _STR, "bug_rating": _STR, "cutoff_class": _STR,
    "ugr_4h8h_crosswise": _FLOAT, "ugr_4h8h_endwise": _FLOAT,
    "symmetry": _STR, "photometric_type": _STR, "n_c": _INT, "n_gamma": _INT,
    "warnings": _INT, "error": _STR,
}

#: Catalogue columns taken as they are from the ``luxkit info --json`` object.
_INFO_KEYS = ("format", "version", "manufacturer", "luminaire", "lamp_flux_lm", "input_watts",
              "efficacy_lm_per_w", "lor", "dlor", "ulor", "beam_angle_deg", "field_angle_deg",
              "max_intensity_cd", "cie_flux_code", "bug_rating", "cutoff_class", "symmetry",
              "photometric_type", "n_c", "n_gamma")


def _pandas():
    try:
        import pandas
    except ImportError:
        raise InputError("the catalogue needs pandas: pip install 'luxkit[catalog]'") from None
    return pandas


def _sha256(path: Path) -> tuple[int, str]:
    """(size in bytes, hex SHA-256) of a file."""
    h = hashlib.sha256()
    size = 0
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
            size += len(block)
    return size, h.hexdigest()


def _catalogue_number(info: dict[str, Any]) -> str | None:
    """The IES ``[LUMCAT]`` keyword, else the EULUMDAT luminaire number."""
    number = (info.get("keywords") or {}).get("LUMCAT")
    return number or (info.get("ldt") or {}).get("luminaire_number") or None


def _ugr_4h8h(dist, zonal_lm: dict[str, float]) -> tuple[float | None, float | None]:
    """UGR crosswise and endwise, room 4H x 8H, 0.7/0.5/0.2 (:meth:`UGRTable.value`); None
    without a luminous area, below the UGR scale (``< 10``) or without light to the eye.
    ``zonal_lm``: the zonal lumens of ``dist`` (its summary's)."""
    try:
        pair = catalogue_ugr_values(dist, zonal_lm=zonal_lm)  # cells of ugr_table(dist)
    except InputError:
        return None, None
    cross, end = (reported_ugr(x) for x in pair)
    return (cross if isinstance(cross, float) else None), (end if isinstance(end, float) else None)


def _text_or_none(x: Any) -> str | None:
    """Text as it is, an empty text as missing (a CSV cell cannot tell them apart)."""
    return None if x is None or x == "" else str(x)


def info_row(info: dict[str, Any]) -> dict[str, Any]:
    """The catalogue figures of one ``luxkit info --json`` object (:func:`luxkit.describe`)."""
    row = {k: _text_or_none(info.get(k)) if COLUMNS[k] == _STR else info.get(k)
           for k in _INFO_KEYS}
    row["photometric_type"] = str(info["photometric_type"])
    row["luminaire_flux_lm"] = info.get("total_flux_lm")
    row["catalogue_number"] = _catalogue_number(info)
    row["warnings"] = len(info.get("warnings") or ())
    return row


def _variant_row(path: Path, variant: GldfVariant | None = None, *, strict: bool,
                 ballast: bool, box: GldfContainer | None = None,
                 data: bytes | None = None) -> dict[str, Any]:
    """The catalogue figures of one file (its bytes ``data`` if read already), or of one
    variant of the open container ``box``."""
    try:
        if box is not None:
            dist = box.read(variant, strict=strict)
        elif data is not None:  # what read(path) does with the bytes it reads
            dist = read_data(data, source=str(path), strict=strict, base_dir=path.parent)
        else:
            dist = read(path, strict=strict)
        declared = dist.meta.ballast_factor * dist.meta.ballast_lamp_factor
        dist = dist.with_ballast(ballast)
        info = describe(dist, keys=CATALOGUE_SUMMARY_KEYS)
        row = info_row(info)
        row["ballast_factor"], row["ballast_factor_applied"] = declared, dist.operating_factor
        row["ugr_4h8h_crosswise"], row["ugr_4h8h_endwise"] = _ugr_4h8h(dist,
                                                                       info["zonal_lumens"])
    except Exception as exc:  # noqa: BLE001  (an error is a row; one_line marks luxkit bugs)
        return {"error": printable(one_line(exc))}
    return row


def _variant_rows(path: Path, *, strict: bool, ballast: bool,
                  data: bytes | None = None) -> list[dict[str, Any]]:
    """``variant`` and the figures of each variant of a GLDF container (product.xml parsed
    once for all of them), or of the one model of any other file (``data``: its bytes)."""
    if data is not None:
        head = data[:4096]
    else:
        with open(path, "rb") as fh:
            head = fh.read(4096)
    if detect_format(head, str(path)) == "gldf":
        with GldfContainer(path, strict=strict) as box:
            if box.product.variants:
                return [{"variant": v.id, **_variant_row(path, v, strict=strict, ballast=ballast,
                                                             box=box)}
                        for v in box.product.variants]
    return [{"variant": None, **_variant_row(path, strict=strict, ballast=ballast, data=data)}]


def _file_bytes(path: Path) -> bytes | None:
    """The bytes of ``path`` as :func:`luxkit.read` reads them, or None where it would refuse
    (too large, not a regular file: the slow path then says why, as before)."""
    try:
        return read_bytes(path)
    except InputError:
        return None


def file_rows(path: str | os.PathLike, rel: str | os.PathLike | None = None, *,
              strict: bool = True, ballast: bool = True) -> list[dict[str, Any]]:
    """The catalogue rows of one file: one, or one per variant of a GLDF container.

    Parameters
    ----------
    path : path
        The file.
    rel : path, optional
        The ``path`` column (default: ``path`` as given).
    strict : bool
        Passed to :func:`luxkit.read`.
    ballast : bool
        Keep the file's ballast factor in the figures (default, as LM-63 applies
        it); False gives them without it.

    Returns
    -------
    list of dict
        Keys from :data:`COLUMNS`; a file or variant that does not read has
        its one-line message under ``"error"`` and no figures. The path and
        the error are :func:`luxkit.errors.printable`: a file name that is not
        UTF-8 keeps its row, each undecodable byte written ``\\xNN``.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> bad = pathlib.Path(tempfile.mkdtemp()) / "bad.ies"
    >>> _ = bad.write_text("not a photometric file")
    >>> row, = file_rows(bad, "bad.ies")
    >>> row["path"], row["size_bytes"], row["error"] is not None
    ('bad.ies', 22, True)
    """
    p = Path(path)
    base: dict[str, Any] = {"path": printable(str(rel if rel is not None else path))}
    try:
        data = _file_bytes(p)  # read once: hashed, told by its head and parsed
        if data is None:
            base["size_bytes"], base["sha256"] = _sha256(p)
        else:
            base["size_bytes"], base["sha256"] = len(data), hashlib.sha256(data).hexdigest()
        rows = _variant_rows(p, strict=strict, ballast=ballast, data=data)
    except (OSError, LuxkitError) as exc:
        return [{**base, "error": printable(one_line(exc))}]
    return [{**base, **row} for row in rows]


def _rows_of(item: tuple[str, str, bool, bool]) -> list[dict[str, Any]]:
    """:func:`file_rows` of one (path, relative path, strict, ballast) item of a run (dask)."""
    path, rel, strict, ballast = item
    return file_rows(path, rel, strict=strict, ballast=ballast)


def _frame(rows: Iterable[dict[str, Any]]):
    """The catalogue DataFrame of rows: every column of :data:`COLUMNS`, its dtype."""
    pd = _pandas()
    df = pd.DataFrame(list(rows), columns=list(COLUMNS))
    return df.astype(COLUMNS)


#: The columns without which a table is not a catalogue (an update matches rows by them).
_KEY_COLUMNS = ("path", "sha256")


def read_catalog(path: str | os.PathLike):
    """A catalogue table written by :func:`write_catalog` (``.parquet`` or ``.csv``).

    A file that does not read as one (damaged, truncated, another table, the key
    columns ``path`` and ``sha256`` missing) is an :class:`~luxkit.InputError`
    naming it and what pandas or pyarrow found.
    """
    pd = _pandas()
    p = Path(path)
    try:
        if p.suffix.lower() == ".parquet":
            df = pd.read_parquet(p)
        else:
            df = pd.read_csv(p, dtype=COLUMNS,
                             keep_default_na=False, na_values={k: [""] for k in COLUMNS})
        missing = [k for k in _KEY_COLUMNS if k not in df.columns]
        if missing:
            raise ValueError(f"no column {', '.join(missing)}")
        return _frame(df.to_dict("records"))
    except (FileNotFoundError, PermissionError, IsADirectoryError):
        raise
    except Exception as exc:  # noqa: BLE001  (pandas and pyarrow raise many kinds)
        reason = printable(str(exc).splitlines()[0][:200] if str(exc) else type(exc).__name__)
        raise InputError(f"{p}: not a catalogue table that can be read ({reason}); write a "
                         "new one (without --update, previous=None)") from None


def write_catalog(df, path: str | os.PathLike, *, force: bool = False) -> Path:
    """Write a catalogue table atomically, as Parquet (pyarrow) or CSV by the suffix."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in (".parquet", ".csv"):
        raise InputError(f"{p}: the catalogue is written as .parquet or .csv, found "
                         f"{suffix or 'no suffix'!r}")
    if suffix == ".parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise InputError("Parquet needs pyarrow: pip install 'luxkit[catalog]'") from None
    with atomic_output(p, force=force) as tmp:
        if suffix == ".parquet":
            df.to_parquet(tmp, index=False)
        else:
            df.to_csv(tmp, index=False)
    return p


def _kept_rows(previous, ballast: bool) -> dict[tuple[str, str], list[dict[str, Any]]]:
    """Rows of an earlier table by (path, sha256), those whose ballast factor was applied
    as ``ballast`` asks (a row without the ballast columns is read again)."""
    if previous is None:
        return {}
    df = previous if hasattr(previous, "to_dict") else read_catalog(previous)
    kept: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for row in _frame(df.to_dict("records")).to_dict("records"):
        if isinstance(row["sha256"], str):
            kept.setdefault((row["path"], row["sha256"]), []).append(row)
    return {key: rows for key, rows in kept.items()
            if all(_ballast_as_asked(row, ballast) for row in rows)}


def _kept_for(kept: dict[tuple[str, str], list[dict[str, Any]]], path: Path,
              rel) -> list[dict[str, Any]] | None:
    """The earlier rows of ``path`` if its relative path and SHA-256 are in ``kept``."""
    if not kept:
        return None
    try:
        _, digest = _sha256(path)
    except OSError:
        return None
    return kept.get((printable(str(rel)), digest))


def _ballast_as_asked(row: dict[str, Any], ballast: bool) -> bool:
    """An error row, or one whose figures include the ballast factor as ``ballast`` asks."""
    if isinstance(row["error"], str):
        return True
    declared, applied = row["ballast_factor"], row["ballast_factor_applied"]
    return applied == (declared if ballast else 1.0)


def _read_serial(items, progress) -> list[list[dict[str, Any]]]:
    out = []
    for item in items:
        out.append(_rows_of(item))
        if progress is not None:
            progress(1)
    return out


def _rows_of_batch(batch: list[tuple[str, str, bool, bool]]) -> list[list[dict[str, Any]]]:
    """:func:`_rows_of` of each item of a batch (one task of a worker process)."""
    return [_rows_of(item) for item in batch]


def _batches(items: list, workers: int) -> list[list]:
    """``items`` in order, cut into batches of at most :data:`_BATCH_FILES`, at least
    eight a worker (so that a slow batch at the end does not leave the others idle)."""
    size = max(1, min(_BATCH_FILES, math.ceil(len(items) / (8 * workers))))
    return [items[i:i + size] for i in range(0, len(items), size)]


def _read_forked(items, workers: int, progress) -> list[list[dict[str, Any]]]:
    """:func:`_rows_of` over the items on ``workers`` processes, in batches, in order.

    The processes are forked from this one where the platform can (luxkit, numpy and
    the compiled kernels are then loaded already: a pool starts in tens of
    milliseconds), else spawned.
    """
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
    out: list[list[dict[str, Any]]] = []
    with multiprocessing.get_context(method).Pool(workers) as pool:
        for rows in pool.imap(_rows_of_batch, _batches(items, workers)):
            out.extend(rows)
            if progress is not None:
                progress(len(rows))
    return out


def _read_dask(items, client, progress) -> list[list[dict[str, Any]]]:
    """:func:`_rows_of` over the items as a dask bag on ``client``, in order."""
    try:
        import dask.bag as db
        from distributed import as_completed
    except ImportError:
        raise InputError("reading on a cluster needs dask: pip install 'luxkit[dask]'") from None
    if not items:
        return []
    n_parts = min(len(items), 4 * max(1, len(client.nthreads())))
    parts = db.from_sequence(items, npartitions=n_parts).map(_rows_of).to_delayed()
    futures = client.compute(parts)
    sizes = {f.key: 0 for f in futures}
    for future in as_completed(futures):
        sizes[future.key] = len(future.result())
        if progress is not None:
            progress(sizes[future.key])
    return [rows for part in client.gather(futures) for rows in part]


def catalog(paths, *, strict: bool = True, ballast: bool = True, previous=None,
            workers: int | None = None, client=None,
            progress: Callable[[int], None] | None = None, start: Callable[[int], None]
            | None = None, note: Callable[[str], None] | None = None):
    """The catalogue table of the photometric files under ``paths``.

    Parameters
    ----------
    paths : path, glob or list of them
        Folders (walked recursively), glob patterns or files, as for
        :func:`luxkit.convert.batch_inputs`.
    strict : bool
        Passed to :func:`luxkit.read` (``False``: lenient, repairs counted in
        ``warnings``).
    ballast : bool
        Keep each file's ballast factor in its figures (default, as LM-63
        applies it); False gives them without it. The columns
        ``ballast_factor`` and ``ballast_factor_applied`` say which.
    previous : DataFrame or path, optional
        An earlier catalogue: a file with the same path and SHA-256 keeps its
        rows without being read again (unless its ballast factor was applied
        otherwise than ``ballast`` asks).
    workers : int, optional
        Read the files on this many processes, in batches. With fewer than
        :data:`PARALLEL_MIN_FILES` files to read the run stays in this process,
        where it is faster, and ``note`` is told so.
    client : dask.distributed.Client, optional
        Read the files as a dask bag on this cluster (not with ``workers``).
    progress : callable, optional
        Called with the number of files done after each file (or chunk).
    start : callable, optional
        Called once with the number of files to read.
    note : callable, optional
        Called with a one-line text about how the run was done (the CLI prints
        it on stderr): that ``workers`` was not used, and why.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS`, rows sorted by path (variants in file order).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "bad.ldt").write_text("")
    >>> df = catalog(d)
    >>> list(df["path"]), bool(df["error"].notna().all())
    (['bad.ldt'], True)
    """
    if workers is not None and (workers < 1 or client is not None):
        raise InputError(f"workers must be at least 1 and not given with a client, found "
                         f"workers={workers!r}, client={client!r}")
    kept = _kept_rows(previous, ballast)
    inputs = batch_inputs(paths)
    found: list[list[dict[str, Any]] | None] = []
    todo: list[tuple[int, tuple[str, str, bool, bool]]] = []
    for f, rel in inputs:
        rows = _kept_for(kept, f, rel)  # a file is hashed here only for an update
        found.append(rows)
        if rows is None:
            todo.append((len(found) - 1, (str(f), str(rel), strict, ballast)))
    if start is not None:
        start(len(todo))
    items = [item for _, item in todo]
    if workers is not None and workers > 1 and len(items) < PARALLEL_MIN_FILES:
        if note is not None:
            note(f"{len(items)} files to read: read in this process, not on {workers} workers "
                 f"(they pay off from {PARALLEL_MIN_FILES} files)")
        workers = None
    if len(items) >= _jit.BULK_FILES:  # the compiled reader and beam walk pay off
        if client is None:
            _jit.load_numba()  # before the workers fork: they have it too
        else:
            client.run(_jit.load_numba)
    if client is not None:
        done = _read_dask(items, client, progress)
    elif workers is not None and workers > 1:
        done = _read_forked(items, workers, progress)
    else:
        done = _read_serial(items, progress)
    for (i, _), rows in zip(todo, done):
        found[i] = rows
    return _frame(row for rows in found for row in rows or ())
