"""The luxkit version, importable from every layer (``luxkit.__version__``)."""

__version__ = "0.1.0"
