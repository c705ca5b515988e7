"""``luxkit catalog DIR|GLOB... -o catalogue.parquet``: one table row per photometric file.

The rows are :func:`luxkit.catalog.catalog`'s (the figures of ``luxkit info
--json``); a file that does not read is a row with its error, never a stopped
run. ``--workers N`` reads on N processes forked from this one (fewer than
:data:`luxkit.catalog.PARALLEL_MIN_FILES` files: in this one, with a note on
stderr), ``--scheduler`` on an existing dask cluster (the extra
``luxkit[dask]``). It prints one
summary line (``--json``: ``outputs``, ``rows``, ``errors``, ``files_read``,
``warnings``; ``-q``: nothing).
"""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Annotated, Iterator, Optional

import typer

from cli._app import Json, Quiet, command, emit, fail, outputs
from cli._ballast import NoBallast
from cli._progress import Progress
from luxkit._dask import client as dask_client, usage_problem as dask_usage_problem
from luxkit.catalog import catalog as build_catalog, write_catalog


@contextlib.contextmanager
def _client(workers: int | None, scheduler: str | None) -> Iterator[object | None]:
    """The dask client of ``--scheduler`` (None without it), closed afterwards."""
    problem = dask_usage_problem(workers, scheduler)
    if problem is not None:
        raise fail(problem, code=2)
    with dask_client(None, scheduler) as client:
        yield client


def _note(text: str) -> None:
    typer.echo(f"luxkit catalog: {text}", err=True)


@command("catalog")
def catalog(
    sources: Annotated[list[str], typer.Argument(
        help="Folders (walked recursively), glob patterns or files.")],
    output: Annotated[Path, typer.Option(
        "--output", "-o", help="The table to write: .parquet or .csv.")],
    update: Annotated[bool, typer.Option(
        "--update", help="Read only files whose SHA-256 is not in the existing output.")]
        = False,
    strict: Annotated[bool, typer.Option(
        "--strict/--lenient", help="Refuse malformed files (an error row), or read what "
                                   "can be read and count the repairs.")] = True,
    workers: Annotated[Optional[int], typer.Option(
        "--workers", help="Read on N processes (a run of fewer files than pay off for "
                          "it stays in one, and says so).")] = None,
    scheduler: Annotated[Optional[str], typer.Option(
        "--scheduler", help="Read on an existing dask cluster (tcp://HOST:PORT).")] = None,
    force: Annotated[bool, typer.Option("--force", help="Allow replacing a read-only output.")]
        = False,
    json: Json = False,
    quiet: Quiet = False,
    no_ballast: NoBallast = False,
) -> None:
    """Write one table row per photometric file (per variant for GLDF), errors included."""
    if output.suffix.lower() not in (".parquet", ".csv"):
        raise fail(f"{output}: the catalogue is written as .parquet or .csv", code=2)
    previous = output if update and output.exists() else None
    with _client(workers, scheduler) as client, Progress() as bar:
        files = bar.counter("cataloguing")
        df = build_catalog(sources, strict=strict, ballast=not no_ballast, previous=previous,
                           workers=workers, client=client,
                           progress=lambda n: files.step(n=n), start=files.start,
                           note=None if quiet else _note)
    write_catalog(df, output, force=force)
    errors = int(df["error"].notna().sum())
    doc = {"outputs": outputs([output]), "rows": len(df), "errors": errors,
           "files_read": files.done}
    emit(doc, json=json, quiet=quiet, text=f"luxkit catalog: {len(df)} rows ({errors} errors), "
                                           f"{files.done} files read, wrote {output}")
