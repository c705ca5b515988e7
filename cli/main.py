"""Entry point of the ``luxkit`` command.

Importing a command module registers its commands on the typer app of
:mod:`cli._app`. The command line imports only the module of the command it
runs, so ``luxkit info`` or ``luxkit units`` does not load the scene, report or
plotting code and typer builds the options of that one command; ``luxkit -h``,
shell completion and anything not starting with a command name load them all.
``cli.main.app`` (tests, embedding) is the app with every command registered.
"""

from __future__ import annotations

import importlib
import os
import sys

from cli import _app

#: The module that registers each command (``tests/test_lazy_imports.py`` checks it is complete).
COMMAND_MODULES = {
    "info": "cli.info",
    "plot": "cli.plot",
    "render": "cli.plot",
    "view": "cli.view",
    "texture": "cli.texture",
    "units": "cli.units",
    "convert": "cli.convert",
    "illuminance": "cli.illuminance",
    "ugr": "cli.ugr",
    "cu": "cli.cu",
    "report": "cli.report",
    "catalog": "cli.catalog",
    "validate": "cli.validate",
    "road": "cli.road",
    "emergency": "cli.emergency",
    "emergency-spacing": "cli.emergency",
    "edit": "cli.edit",
    "lint": "cli.lint",
}


def register(names=None) -> None:
    """Register the commands ``names`` (default: all) by importing their modules."""
    for name in COMMAND_MODULES if names is None else names:
        importlib.import_module(COMMAND_MODULES[name])


def command_to_run(argv: list[str]) -> str | None:
    """The command ``argv`` (without the program name) runs, if it starts with one.

    >>> command_to_run(["info", "a.ies"]), command_to_run(["--version"]), command_to_run([])
    ('info', None, None)
    """
    if argv and argv[0] in COMMAND_MODULES:
        return argv[0]
    return None


def main() -> None:
    completing = any(key.startswith("_LUXKIT_COMPLETE") for key in os.environ)
    name = None if completing else command_to_run(sys.argv[1:])
    register(None if name is None else [name])
    _app.app()


def __getattr__(name: str):
    if name == "app":
        register()
        return _app.app
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


if __name__ == "__main__":
    main()
