"""The ``luxkit`` command line (typer). It calls only luxkit's public API."""
