"""``--variant`` and ``--emitter``: which part of a product file a command reads.

Every command that reads photometry takes them (declared once here):

- ``--variant NAME``: a GLDF product variant by id, name or 1-based number
  (default: the first, with a warning naming the others);
- ``--emitter K``: one emitter (1-based) of a multi-emitter GLDF variant or
  TM-33 file instead of their sum in the luminaire frame.

:func:`read_source` is :func:`cli._app.read_photometry` with these two.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from cli._app import STDIO, read_photometry
from luxkit import InputError

#: ``--variant`` of every command that reads photometry.
Variant = Annotated[Optional[str], typer.Option(
    "--variant", help="GLDF: the product variant to read, by id, name or 1-based number "
                      "(default: the first).")]

#: ``--emitter`` of every command that reads photometry.
Emitter = Annotated[Optional[int], typer.Option(
    "--emitter", min=1, help="GLDF variant or TM-33 file with several emitters: read emitter "
                             "K (1-based) alone instead of their sum.")]


def read_source(spec: str | Path, *, strict: bool = True, allow_paths=None,
                variant: str | None = None, emitter: int | None = None):
    """:func:`luxkit.read` of ``spec`` (``-``: standard input) with ``variant``/``emitter``."""
    if str(spec) == STDIO:
        if variant is not None or emitter is not None:
            raise InputError("--variant and --emitter need a file (a GLDF container or a "
                             "TM-33 file), not standard input")
        return read_photometry(spec, strict=strict, allow_paths=allow_paths)
    return read_photometry(spec, strict=strict, allow_paths=allow_paths, variant=variant,
                           emitter=emitter)
