"""The typer application and the error policy every command shares.

Every error is one line on stderr, ``luxkit: error: ...``: a
:class:`luxkit.LuxkitError` (bad data) with exit code 1, a usage error (a bad
option or argument) with exit code 2 and a pointer to the command's ``-h``. No
command prints a traceback for bad input. Messages from the library name its
Python arguments (``force=True``); on the command line they are translated to
the options (``--force``) by :data:`API_TO_CLI`. ``-h`` is ``--help``; shell
completion is ``luxkit --install-completion``.
"""

from __future__ import annotations

import functools
import inspect
import json
import re
import sys
from pathlib import Path
from typing import Annotated

import typer
from typer.core import TyperGroup

import luxkit
from luxkit import LuxkitError, ParseError
from luxkit._input import read_stream_bytes
from luxkit.formats import read_data
from luxkit.jsonable import json_ready

# typer vendors click in some versions: take its error classes from typer's own BadParameter
_USAGE_ERROR = next(c for c in typer.BadParameter.__mro__ if c.__name__ == "UsageError")
_CLICK_ERROR = next(c for c in typer.BadParameter.__mro__ if c.__name__ == "ClickException")


def _echo_error(text: str) -> None:
    typer.echo(f"luxkit: error: {text}", err=True)


class _OneLineErrors(TyperGroup):
    """The group whose usage errors are one ``luxkit: error:`` line, like data errors."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True,
             **extra):
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        try:
            rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except _USAGE_ERROR as exc:
            path = exc.ctx.command_path if exc.ctx is not None else "luxkit"
            _echo_error(f"{_one_line(exc.format_message())} (see '{path} -h')")
            sys.exit(exc.exit_code)
        except _CLICK_ERROR as exc:
            _echo_error(_one_line(exc.format_message()))
            sys.exit(exc.exit_code)
        except typer.Abort:
            _echo_error("aborted")
            sys.exit(1)
        sys.exit(rv if isinstance(rv, int) else 0)


app = typer.Typer(
    name="luxkit",
    cls=_OneLineErrors,
    help="Goniometric luminaire toolkit: read IES/EULUMDAT files, compute photometric "
         "quantities, convert units and files, and compute illuminance on meshes.",
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)

#: Library argument names as the command line spells them (applied to every error message).
API_TO_CLI = {
    r"\bforce=True\b": "--force",
    r"\ballow_paths=(?:True|\.\.\.)?": "--allow-outside",
    r"\bluminaire_flux_lm\b": "--lumens",
    r"\blimits=": "--limit",
    r"\bstrict=False\b": "--lenient",
}


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def cli_wording(message: str) -> str:
    """``message`` with the library's argument names replaced by the CLI's options.

    >>> cli_wording("refusing to overwrite the input (use force=True / --force)")
    'refusing to overwrite the input (use --force)'
    """
    for pattern, option in API_TO_CLI.items():
        message = re.sub(pattern, option, message)
    return re.sub(r"(--[a-z-]+) / \1\b", r"\1", message)


#: The ``--allow-outside`` option of every command that reads files named inside other files
#: (a TILT file, a scene's meshes and luminaires): allow them outside the naming file's folder.
AllowOutside = Annotated[bool, typer.Option(
    "--allow-outside", help="Read TILT files and scene mesh/luminaire files even when they lie "
                            "outside the folder of the file that names them.")]


def error_line(exc: BaseException, *, lenient_hint: bool = False) -> str:
    """The one-line message for an error, in the CLI's words.

    ``lenient_hint`` adds how to read a malformed file anyway (for commands that
    have ``--lenient``, when it was not given).
    """
    if isinstance(exc, ParseError):
        text = exc.one_line()
        if lenient_hint:
            text += " (--lenient reads what can be read and lists each repair)"
    else:
        text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return cli_wording(text)


def fail(message: str, code: int = 1) -> "typer.Exit":
    """Print ``luxkit: error: message`` on stderr and return the Exit to raise."""
    _echo_error(message)
    return typer.Exit(code)


def command(*args, **kwargs):
    """Like ``app.command`` but turns LuxkitError (and OSError) into one line + exit 1."""

    def decorate(func):
        has_lenient = "lenient" in inspect.signature(func).parameters

        @functools.wraps(func)
        def wrapper(*a, **k):
            try:
                return func(*a, **k)
            except LuxkitError as exc:
                hint = has_lenient and not k.get("lenient", False)
                raise fail(error_line(exc, lenient_hint=hint)) from None
            except OSError as exc:
                name = f"{exc.filename}: " if exc.filename else ""
                raise fail(f"{name}{exc.strerror or exc}") from None

        return app.command(*args, **kwargs)(wrapper)

    return decorate


#: The file name that means standard input (as an input) or standard output (as an output).
STDIO = "-"


def read_photometry(spec: str | Path, *, strict: bool = True, allow_paths=None):
    """:func:`luxkit.read` of the file ``spec``, or of standard input when it is ``-``
    (same size cap; a TILT file is looked up only where ``allow_paths`` allows)."""
    if str(spec) != STDIO:
        return luxkit.read(spec, strict=strict, allow_paths=allow_paths)
    data = read_stream_bytes(sys.stdin.buffer, what="a photometric file")
    return read_data(data, source="<stdin>", strict=strict, allow_paths=allow_paths)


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
