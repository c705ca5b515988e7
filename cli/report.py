"""``luxkit report FILE -o sheet.pdf|sheet.html``: a photometric datasheet; a folder gives
one sheet per file."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

import luxkit
from cli._app import AllowOutside, Json, Quiet, command, emit, fail, outputs, print_error
from cli._ballast import NoBallast
from cli._progress import Progress
from cli._source import Emitter, Variant, read_source
from luxkit._input import require_regular_file
from luxkit.report import REPORT_FORMATS, report_many


class Units(str, Enum):
    si = "si"
    imperial = "imperial"


class Paper(str, Enum):
    a4 = "a4"
    letter = "letter"


class Format(str, Enum):
    pdf = "pdf"
    html = "html"


def _is_batch(source: str) -> bool:
    return Path(source).is_dir() or any(ch in source for ch in "*?[")


@command("report")
def report_command(
    source: Annotated[str, typer.Argument(
        help="A photometric file, or a folder (walked recursively) or quoted glob pattern.")],
    output: Annotated[Path, typer.Option(
        "-o", "--output", help="sheet.pdf or sheet.html; a folder for a batch.")],
    lumens: Annotated[Optional[float], typer.Option(
        "--lumens", help="Rescale to this luminaire flux (lm) first.")] = None,
    units: Annotated[Units, typer.Option(
        "--units", help="si (m, lx) or imperial (ft, in, fc).")] = Units.si,
    paper: Annotated[Paper, typer.Option("--paper", help="PDF page size.")] = Paper.a4,
    format: Annotated[Optional[Format], typer.Option(
        "--format", help="Sheet format of a batch, or when -o is a folder (default pdf).")]
    = None,
    lenient: Annotated[bool, typer.Option(
        "--lenient", help="Read irregular files, listing each repair on the sheet.")] = False,
    force: Annotated[bool, typer.Option(
        "--force", help="Allow replacing a read-only output.")] = False,
    json: Json = False,
    quiet: Quiet = False,
    allow_outside: AllowOutside = False,
    no_ballast: NoBallast = False,
    variant: Variant = None,
    emitter: Emitter = None,
) -> None:
    """Write a photometric datasheet: identity, key figures, curves, cone and isolux
    diagrams, zonal lumens, UGR, CU and luminance tables, the intensity table, warnings.

    PDF (vector, A4 or Letter) or one self-contained HTML file, from the suffix of -o.
    With a folder or glob, -o is a folder and every file gets a sheet (the tree is kept);
    a file that fails is reported and the others go on (exit code 1 if any failed).
    JSON: ``outputs`` (``source``, ``path``, ``bytes`` per sheet), ``failed`` (``source``,
    ``reason``), ``warnings``.
    """
    options = dict(units=units.value, paper=paper.value, lumens=lumens, ballast=not no_ballast)
    allow = allow_outside or None
    if _is_batch(source):
        if variant is not None or emitter is not None:
            raise typer.BadParameter("--variant and --emitter apply to one input file",
                                     param_hint="--variant")
        _batch(source, output, (format or Format.pdf).value, options, strict=not lenient,
               allow=allow, force=force, json=json, quiet=quiet)
        return
    src = Path(source)
    require_regular_file(src, what="a photometric file")
    if output.is_dir():
        output = output / (src.stem + "." + (format or Format.pdf).value)
    elif output.suffix.lower() not in REPORT_FORMATS:
        raise typer.BadParameter(f"{output.name}: give a .pdf or .html file (or a folder)",
                                 param_hint="-o")
    dist = read_source(src, strict=not lenient, allow_paths=allow, variant=variant,
                       emitter=emitter)
    luxkit.report(dist, output, force=force, **options)
    emit({"outputs": _sheets([(str(src), output)]), "failed": []}, json=json, quiet=quiet,
         text=f"wrote {output}")


def _sheets(written) -> list[dict]:
    """``outputs`` of the JSON: ``{"source", "path", "bytes"}`` per sheet written."""
    return [{"source": src, **out} for (src, _), out in zip(written, outputs(
        dst for _, dst in written))]


def _batch(source: str, out_dir: Path, fmt: str, options: dict, *, strict: bool, allow,
           force: bool, json: bool, quiet: bool) -> None:
    from luxkit.convert import expand_inputs  # loads the writers: for batches only

    files = expand_inputs(source)
    if not files:
        raise fail(f"{source}: no photometric files (.ies, .ldt, .eul, .xml, .gldf) found")
    with Progress() as bar:
        sheets = bar.counter("writing sheets", total=len(files))
        result = report_many(source, out_dir, format=fmt, strict=strict, allow_paths=allow,
                             force=force, progress=sheets.step, **options)
    for src, why in result.failed:
        print_error(f"{src}: {why}")
    doc = {"outputs": _sheets(result.written),
           "failed": [{"source": s, "reason": why} for s, why in result.failed]}
    emit(doc, json=json, quiet=quiet, text=lambda: "\n".join(
        [f"wrote {dst}" for _, dst in result.written]
        + [f"luxkit report: {len(result.written)} written, {len(result.failed)} failed"]))
    if result.failed:
        raise typer.Exit(1)
