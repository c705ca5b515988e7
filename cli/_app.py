"""The typer application and the error policy every command shares.

Every error is one line on stderr, ``luxkit: error: ...``: a
:class:`luxkit.LuxkitError` (bad data) with exit code 1, a usage error (a bad
option or argument) with exit code 2 and a pointer to the command's ``-h``. No
command prints a traceback for bad input. Messages from the library name its
Python arguments (``force=True``); on the command line they are translated to
the options (``--force``) by :data:`API_TO_CLI`. ``-h`` is ``--help``; shell
completion is ``luxkit --install-completion``.

Every command that prints takes the same two options, :data:`Quiet` and
:data:`Json`, and prints its result through :func:`emit`:

- ``-q/--quiet``: nothing on stdout or stderr but errors; the exit status tells
  the result (a command whose product is a file writes it silently);
- ``--json``: one JSON document on stdout (files written: ``outputs``, each
  ``{"path", "bytes"}``; the run's warnings: ``warnings``), nothing on stderr but
  errors; with ``-q`` too, the JSON alone. A command that fails before printing
  its result prints :func:`error_document` instead, ``{"error": {"message",
  "exit_code"}, "warnings": [...]}`` (usage errors too, exit code 2), besides its
  error line on stderr.

Text shown from a file (names, keywords, file names) goes through
:func:`luxkit.errors.printable`: a terminal never receives its control characters,
and a name with a newline stays one line.

A warning is one line ``luxkit: warning: ...`` on stderr (:func:`warn`), or an
entry of the JSON's ``warnings``: the Python warnings a command raises
(:class:`luxkit.LuxkitWarning` and any other) are caught by :func:`command` and
reported so, never as Python's ``file.py:12: UserWarning:`` lines. Progress
(:mod:`cli._progress`) and notices (:func:`notice`) go to stderr only when
:func:`progress_allowed`.
"""

from __future__ import annotations

import contextlib
import functools
import inspect
import json
import os
import re
import sys
import warnings
from contextvars import ContextVar
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from typer.core import TyperGroup

import luxkit
from luxkit import InputError, LuxkitError, LuxkitWarning, ParseError
from luxkit.errors import printable
from luxkit._input import read_stream_bytes
from luxkit.formats import read_data
from luxkit.jsonable import json_ready

# typer vendors click in some versions: take its error classes from typer's own BadParameter
_USAGE_ERROR = next(c for c in typer.BadParameter.__mro__ if c.__name__ == "UsageError")
_CLICK_ERROR = next(c for c in typer.BadParameter.__mro__ if c.__name__ == "ClickException")


def print_error(text: str) -> None:
    """One ``luxkit: error: text`` line on stderr (control characters escaped)."""
    typer.echo(f"luxkit: error: {printable(text)}", err=True)


def error_document(message: str, exit_code: int, warnings=()) -> dict:
    """The JSON a ``--json`` run prints when it fails before printing its result: the
    error line's message, the exit code, and the warnings given before the error.

    >>> error_document("x.ies: no such file", 1)
    {'error': {'message': 'x.ies: no such file', 'exit_code': 1}, 'warnings': []}
    """
    return {"error": {"message": message, "exit_code": exit_code}, "warnings": list(warnings)}


def _asks_for_json(args) -> bool:
    return "--json" in (sys.argv[1:] if args is None else list(args))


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
            self._exit(f"{_one_line(exc.format_message())} (see '{path} -h')", exc.exit_code,
                       args)
        except _CLICK_ERROR as exc:
            self._exit(_one_line(exc.format_message()), exc.exit_code, args)
        except typer.Abort:
            self._exit("aborted", 1, args)
        sys.exit(rv if isinstance(rv, int) else 0)

    @staticmethod
    def _exit(message: str, code: int, args) -> None:
        """An error the command could not report itself (options not parsed, a usage
        error, an interrupt): the error line, and its JSON when ``--json`` was given."""
        print_error(message)
        if _asks_for_json(args):
            print_json(error_document(message, code))
        sys.exit(code)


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
    r" \(command line\) or limits=ResourceLimits\(\w+=N\)": "",
    r"\bstrict=False\b": "--lenient",
}


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def cli_wording(message: str) -> str:
    """``message`` with the library's argument names replaced by the CLI's options
    (:data:`API_TO_CLI`, and the running command's own ``wording=``).

    >>> cli_wording("refusing to overwrite the input (use force=True / --force)")
    'refusing to overwrite the input (use --force)'
    >>> cli_wording("raise it with --limit points=N (command line) or "
    ...             "limits=ResourceLimits(points=N)")
    'raise it with --limit points=N'
    """
    for pattern, option in {**API_TO_CLI, **_current().wording}.items():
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
    have ``--lenient``, when it was not given), unless lenient reading cannot help
    (``exc.repairable`` is False: not well-formed XML, a DOCTYPE, a limit).
    """
    if isinstance(exc, ParseError):
        text = exc.one_line()
        if lenient_hint and exc.repairable:
            text += " (--lenient reads what can be read and lists each repair)"
    else:
        text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return cli_wording(text)


def fail(message: str, code: int = 1) -> "typer.Exit":
    """Print ``luxkit: error: message`` on stderr and return the Exit to raise (with
    ``--json``, :func:`command` prints the :func:`error_document` when it is raised)."""
    print_error(message)
    run = _RUN.get()
    if run is not None and run.error is None:
        run.error = (message, code)
    return typer.Exit(code)


#: ``-q/--quiet`` of every command that prints.
Quiet = Annotated[bool, typer.Option(
    "--quiet", "-q", help="Print nothing but errors (no results, warnings or progress); "
                          "the exit status tells the result.")]

#: ``--json`` of every command that prints.
Json = Annotated[bool, typer.Option(
    "--json", help="Print the result as JSON on stdout: files written under 'outputs', "
                   "warnings under 'warnings' (not on stderr).")]


@dataclass
class _Run:
    """What one command invocation was asked for, and the warnings it gave so far."""

    json: bool = False
    quiet: bool = False
    warnings: list[str] = field(default_factory=list)
    error: tuple[str, int] | None = None  # the first fail(): message, exit code
    printed_json: bool = False
    wording: dict[str, str] = field(default_factory=dict)  # the command's own API_TO_CLI


_RUN: ContextVar[_Run | None] = ContextVar("luxkit_cli_run", default=None)


def _current() -> _Run:
    run = _RUN.get()
    return _Run() if run is None else run


def warn(message: str) -> None:
    """Report a warning: one ``luxkit: warning: ...`` line on stderr; with ``--json`` an
    entry of the JSON's ``warnings`` instead; with ``-q`` (alone) nothing."""
    run = _current()
    text = printable(cli_wording(_one_line(message)))
    run.warnings.append(text)
    if not (run.json or run.quiet):
        typer.echo(f"luxkit: warning: {text}", err=True)


def notice(text: str) -> None:
    """A status line on stderr (what is happening), unless ``-q`` or ``--json``."""
    run = _current()
    if not (run.json or run.quiet):
        typer.echo(text, err=True)


def progress_allowed() -> bool:
    """Whether progress may be drawn: stderr is a terminal and neither ``-q`` nor ``--json``
    was given (a bar redrawn into a log or a pipe is noise)."""
    run = _current()
    return stderr_is_tty() and not (run.json or run.quiet)


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A luxkit warning is a :func:`warn` line; any other (numpy's RuntimeWarning, a
    library's deprecation) is not luxkit's word on the user's data: never a ``luxkit:
    warning:`` line nor a JSON ``warnings`` entry, but one line naming its category and
    origin on stderr (nothing with ``-q`` or ``--json``), so that it is seen and reported."""
    if issubclass(category, LuxkitWarning):
        warn(str(message))
        return
    run = _current()
    if not (run.json or run.quiet):
        where = f"{Path(filename).name}:{lineno}"
        typer.echo(printable(f"luxkit: {category.__name__} from {where} (not a finding "
                             f"about the file; please report it): {_one_line(str(message))}"),
                   err=True)


@contextlib.contextmanager
def _warnings_reported():
    """Python warnings raised inside as :func:`warn` lines (luxkit's own always shown)."""
    with warnings.catch_warnings():
        warnings.simplefilter("always", LuxkitWarning)
        warnings.showwarning = _show_warning
        yield


def plain(value):
    """A rich table cell or title that shows ``value`` as it is: no markup (``[red]``), control
    characters escaped (:func:`luxkit.errors.printable`)."""
    from rich.text import Text

    return Text(printable(str(value)))


def outputs(paths) -> list[dict]:
    """``[{"path": str, "bytes": int}]`` of files written (the ``outputs`` of ``--json``)."""
    return [{"path": str(p), "bytes": os.stat(p).st_size} for p in paths]


def emit(result, *, json: bool, quiet: bool, text=None) -> None:
    """Print a command's result the one way every command does.

    Parameters
    ----------
    result : dict or list
        The machine-readable result. With ``json`` it is printed as JSON (floats
        cleaned by :func:`luxkit.jsonable.json_ready`); a dict gets the run's
        warnings appended to its ``warnings`` list.
    json, quiet : bool
        The command's ``--json`` and ``-q``: ``json`` wins; ``quiet`` alone prints
        nothing.
    text : str or callable, optional
        The human form: a string, or a function that prints it or returns the string
        (called only when it is shown).
    """
    if json:
        print_json(_with_warnings(result))
    elif not quiet and text is not None:
        shown = text() if callable(text) else text
        if shown is not None:
            typer.echo("\n".join(printable(line) for line in str(shown).split("\n")))


def _with_warnings(result):
    run = _current()
    if isinstance(result, dict):
        own = list(result.get("warnings") or [])
        return {**result, "warnings": own + [w for w in run.warnings if w not in own]}
    for w in run.warnings:  # a JSON array has no place for them
        typer.echo(f"luxkit: warning: {w}", err=True)
    return result


def command(*args, wording: dict[str, str] | None = None, **kwargs):
    """Like ``app.command``, with the CLI's policies: LuxkitError (and OSError) become one
    line + exit 1, and Python warnings become :func:`warn` lines (or JSON entries).
    ``wording`` adds this command's translations to :data:`API_TO_CLI` (``format=`` is
    ``--to`` for ``convert``)."""

    def decorate(func):
        has_lenient = "lenient" in inspect.signature(func).parameters

        @functools.wraps(func)
        def wrapper(*a, **k):
            run = _Run(json=bool(k.get("json")), quiet=bool(k.get("quiet")),
                       wording=dict(wording or {}))
            token = _RUN.set(run)
            try:
                with _warnings_reported():
                    return func(*a, **k)
            except LuxkitError as exc:
                hint = has_lenient and not k.get("lenient", False)
                raise fail(error_line(exc, lenient_hint=hint)) from None
            except OSError as exc:
                name = f"{exc.filename}: " if exc.filename else ""
                raise fail(f"{name}{exc.strerror or exc}") from None
            finally:
                _RUN.reset(token)
                _print_json_error(run)

        return app.command(*args, **kwargs)(wrapper)

    return decorate


def _print_json_error(run: _Run) -> None:
    """A ``--json`` run that failed before printing its result: the error document, with
    the warnings given so far."""
    if run.json and run.error is not None and not run.printed_json:
        message, code = run.error
        print_json(error_document(message, code, run.warnings))


#: The file name that means standard input (as an input) or standard output (as an output).
STDIO = "-"


def read_photometry(spec: str | Path, *, strict: bool = True, allow_paths=None, **pick):
    """:func:`luxkit.read` of the file ``spec`` (``pick``: its ``variant`` / ``emitter``),
    or of standard input when it is ``-`` (same size cap; a TILT file is looked up only
    where ``allow_paths`` allows). A strict read that fails is tried once leniently:
    when that fails too, the error is marked not ``repairable``, so that its line does
    not suggest ``--lenient`` (:func:`error_line`)."""
    if str(spec) != STDIO:
        return lenient_verdict(lambda s: luxkit.read(spec, strict=s, allow_paths=allow_paths,
                                                     **pick), strict)
    data = read_stream_bytes(sys.stdin.buffer, what="a photometric file")
    return lenient_verdict(lambda s: read_data(data, source="<stdin>", strict=s,
                                               allow_paths=allow_paths), strict)


def lenient_verdict(read, strict: bool):
    """``read(strict)``; a :class:`~luxkit.ParseError` of a strict read is marked
    ``repairable = False`` when ``read(False)`` fails as well (only then is it read twice)."""
    try:
        return read(strict)
    except ParseError as exc:
        if strict and exc.repairable:
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    read(False)
            except LuxkitError:
                exc.repairable = False
        raise


def _escape_for_json(match: re.Match) -> str:
    return "".join(c if c.isprintable() else f"\\u{ord(c):04x}" for c in match.group())


def print_json(obj) -> None:
    """Print one JSON object on stdout (NaN/inf become null; characters a terminal must not
    get raw, the non-ASCII controls, format characters and lone surrogates that JSON
    leaves as they are, written as ``\\uXXXX`` escapes, which every JSON reader decodes)."""
    text = json.dumps(json_ready(obj), indent=2, ensure_ascii=False)
    typer.echo(re.sub(r"[^\x00-\x7e]+", _escape_for_json, text))
    run = _RUN.get()
    if run is not None:
        run.printed_json = True


def number_list(text: str | None, option: str) -> list[float] | None:
    """``A,B,C`` or ``FROM:TO:STEP`` (TO included when the steps reach it)."""
    if text is None:
        return None
    try:
        if ":" in text:
            lo, hi, step = (float(p) for p in text.split(":"))
            if not step > 0 or hi < lo:
                raise ValueError
            return [float(v) for v in np.arange(lo, hi + step * 1e-6, step)]
        return [float(p) for p in text.split(",") if p.strip()]
    except ValueError:
        raise InputError(f"{option}: expected numbers A,B,C or FROM:TO:STEP (STEP > 0), found "
                         f"{text!r}") from None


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
