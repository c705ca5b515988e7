"""luxkit: goniometric luminaire toolkit and photometric converter.

Public API (see README.md for a tour):

- ``read(path)``, ``parse(text)`` -> :class:`Distribution` (IES LM-63, EULUMDAT)
- :class:`Distribution` -- intensity I(direction) in candela plus metadata
- errors: :class:`LuxkitError`, :class:`ParseError`, :class:`UnitError`,
  :class:`InputError`
"""

from .errors import InputError, LuxkitError, LuxkitWarning, ParseError, ParseWarning, UnitError
from .distribution import Distribution, LampSet, LuminousOpening, Metadata, Tilt
from .formats import detect_format, parse, read

__version__ = "0.1.0"

__all__ = [
    "read",
    "parse",
    "detect_format",
    "Distribution",
    "Metadata",
    "LampSet",
    "Tilt",
    "LuminousOpening",
    "LuxkitError",
    "ParseError",
    "UnitError",
    "InputError",
    "ParseWarning",
    "LuxkitWarning",
]
