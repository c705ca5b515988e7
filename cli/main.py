"""Entry point of the ``luxkit`` command: importing the command modules registers them."""

from __future__ import annotations

from cli._app import app
from cli import info  # noqa: F401  (registers `luxkit info`)
from cli import plot  # noqa: F401  (registers `luxkit plot` and `luxkit render`)
from cli import units  # noqa: F401  (registers `luxkit units`)
from cli import convert  # noqa: F401  (registers `luxkit convert`)
from cli import illuminance  # noqa: F401  (registers `luxkit illuminance`)
from cli import ugr, cu  # noqa: F401  (registers `luxkit ugr` and `luxkit cu`)
from cli import report  # noqa: F401  (registers `luxkit report`)
from cli import catalog  # noqa: F401  (registers `luxkit catalog`)
from cli import validate  # noqa: F401  (registers `luxkit validate`)


def main() -> None:
    app()


if __name__ == "__main__":
    main()
