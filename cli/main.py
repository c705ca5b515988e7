"""Entry point of the ``luxkit`` command: importing the command modules registers them."""

from __future__ import annotations

from cli._app import app
from cli import info  # noqa: F401  (registers `luxkit info`)


def main() -> None:
    app()


if __name__ == "__main__":
    main()
