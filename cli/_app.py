"""The typer application and the error policy every command shares.

A :class:`luxkit.LuxkitError` becomes one line on stderr and exit code 1;
usage errors are typer's (exit code 2). No command prints a traceback for bad
input.
"""

from __future__ import annotations

import functools
import json
import sys
from typing import Annotated

import typer

import luxkit
from luxkit import LuxkitError, ParseError
from luxkit.jsonable import json_ready

app = typer.Typer(
    name="luxkit",
    help="Goniometric luminaire toolkit: read IES/EULUMDAT files, compute photometric "
         "quantities, convert units and files, and compute illuminance on meshes.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


#: The ``--allow-outside`` option of every command that reads files named inside other files
#: (a TILT file, a scene's meshes and luminaires): allow them outside the naming file's folder.
AllowOutside = Annotated[bool, typer.Option(
    "--allow-outside", help="Read TILT files and scene mesh/luminaire files even when they lie "
                            "outside the folder of the file that names them.")]


def error_line(exc: BaseException) -> str:
    """The one-line message for an error."""
    if isinstance(exc, ParseError):
        return exc.one_line()
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def fail(message: str, code: int = 1) -> "typer.Exit":
    """Print ``luxkit: error: message`` on stderr and return the Exit to raise."""
    typer.echo(f"luxkit: error: {message}", err=True)
    return typer.Exit(code)


def command(*args, **kwargs):
    """Like ``app.command`` but turns LuxkitError (and OSError) into one line + exit 1."""

    def decorate(func):
        @functools.wraps(func)
        def wrapper(*a, **k):
            try:
                return func(*a, **k)
            except LuxkitError as exc:
                raise fail(error_line(exc)) from None
            except OSError as exc:
                name = f"{exc.filename}: " if exc.filename else ""
                raise fail(f"{name}{exc.strerror or exc}") from None

        return app.command(*args, **kwargs)(wrapper)

    return decorate


def print_json(obj) -> None:
    """Print one JSON object on stdout (NaN/inf become null)."""
    typer.echo(json.dumps(json_ready(obj), indent=2, ensure_ascii=False))


def stderr_is_tty() -> bool:
    return sys.stderr.isatty()


def _print_version(value: bool) -> None:
    if value:
        typer.echo(f"luxkit {luxkit.__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", callback=_print_version, is_eager=True,
                                 help="Print the version and exit."),
) -> None:
    """Goniometric luminaire toolkit: read IES/EULUMDAT files, compute photometric
    quantities, convert units and files, and compute illuminance on meshes."""
