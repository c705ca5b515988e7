"""Photometric and radiometric units, by quantity kind, and conversions between kinds.

Every unit belongs to one **quantity kind** and converts to the kind's SI unit
by an exact factor derived in code from its definition (1 ft = 0.3048 m
exactly; CIE S 017 ILV, NIST SP 811 appendix B):

======================  =========  =========================================
kind                    SI unit    other units (definition)
======================  =========  =========================================
luminous intensity      cd         mcd, kcd
luminous flux           lm         mlm, klm
illuminance             lx         mlx = nox (1e-3 lx), klx, fc (lm/ft^2 =
                                   1/0.3048^2 lx = 10.7639104 lx), phot (lm/cm^2
                                   = 1e4 lx)
luminance               cd/m2      nit, kcd/m2, sb = stilb (cd/cm^2 = 1e4),
                                   L = lambert (1e4/pi), mL (10/pi),
                                   fL = foot-lambert (1/(pi 0.3048^2) =
                                   3.4262591), asb = apostilb = blondel (1/pi),
                                   skot (1e-3/pi), cd/ft2 (1/0.3048^2),
                                   cd/in2 (1/0.0254^2)
luminous energy         lm s       talbot (1 lm s), lm min (60), lm h (3600),
                                   klm h (3.6e6)
luminous exposure       lx s       lx min (60), lx h (3600)
luminous efficacy       lm/W       (only itself)
radiant intensity       W/sr       mW/sr
radiant flux            W          uW, mW, kW
irradiance              W/m2       mW/m2, uW/cm2 (1e-2), mW/cm2 (10)
radiance                W/(sr m2)  mW/(sr m2), W/(sr cm2) (1e4)
radiant energy          J          mJ, kJ, Wh (3600), kWh (3.6e6)
radiant exposure        J/m2       mJ/cm2 (10), J/cm2 (1e4)
======================  =========  =========================================

Within a kind a conversion needs nothing else. Across kinds it needs what
links the two (the inverse-square and cosine laws, the Lambertian
surface L = rho E / pi, the cone solid angle), and :class:`~luxkit.UnitError`
names what is missing:

============================  ==================  ====================================
link                          given by            relation
============================  ==================  ====================================
cd <-> lx                     ``distance_m``,     E = I cos(theta) / d^2
                              ``incidence_deg``
cd <-> lm                     ``solid_angle_sr``  Phi = I Omega; a uniform cone of full
                              or                  angle theta has
                              ``beam_angle_deg``  Omega = 2 pi (1 - cos(theta / 2))
lm <-> lx                     ``area_m2``         E = Phi / A (flux spread uniformly)
cd <-> cd/m2                  ``area_m2``         L = I / A_p (A_p: projected area)
lx <-> cd/m2                  ``reflectance``     L = rho E / pi (Lambertian surface)
lm <-> lm s, lx <-> lx s      ``duration_s``      Q = Phi t (constant in time)
photometric <-> radiometric   ``spectrum``        X_v = K X_e, K the luminous efficacy
                                                  of the spectrum (luxkit.spectrum)
============================  ==================  ====================================

The radiometric kinds have the same geometric links (W/sr <-> W/m2 by a
distance, ...). Each photometric kind pairs with its radiometric counterpart
(lm - W, cd - W/sr, lx - W/m2, cd/m2 - W/(sr m2), lm s - J, lx s - J/m2).
A conversion may chain links when every one is given (cd -> cd/m2 from a
distance and a reflectance goes through lx); the shortest chain is used, each
link at most once, and two shortest chains that disagree are an error.

Strings parse leniently: case does not matter, ``^``, ``²``, ``·``, ``*`` and
negative exponents are understood (``"cd/m^2"``, ``"cd m-2"``, ``"W/(sr m2)"``,
``"W sr-1 m-2"``), names and plurals work (``"nits"``, ``"footcandles"``,
``"foot-lambert"``, ``"lumens"``). An unknown unit suggests close matches.
"""

from __future__ import annotations

import difflib
import math
import re
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ._checks import split_number_unit
from .errors import EXCERPT_CHARS, UnitError, quote
from .geometry import FOOT_M, inverse_square_cosine
from .spectrum import Spectrum

__all__ = [
    "Unit",
    "Quantity",
    "Conversion",
    "KINDS",
    "UNITS",
    "convert",
    "unit",
    "parse_unit",
    "parse_quantity",
    "parse_length",
    "parse_area",
    "parse_angle",
    "parse_solid_angle",
    "parse_duration",
    "list_units",
    "solid_angle_of_cone",
    "FOOT_M",
]

_FT = FOOT_M
_IN = 0.0254  # m, exact


@dataclass(frozen=True)
class Unit:
    """One unit of one quantity kind.

    Attributes
    ----------
    symbol : str
        The canonical symbol (``"fc"``).
    kind : str
        The quantity kind (a key of :data:`KINDS`).
    factor : float
        The value of one of this unit in the kind's SI unit (1 fc = 10.7639... lx).
    definition : str
        The definition the factor is computed from.
    names : tuple of str
        Other spellings that parse to this unit (plurals are added automatically).
    """

    symbol: str
    kind: str
    factor: float
    definition: str
    names: tuple[str, ...] = ()

    @property
    def si_unit(self) -> str:
        """The SI unit of the unit's kind."""
        return KINDS[self.kind][0]


#: Quantity kinds: name -> (SI unit symbol, counterpart kind, photometric?).
KINDS: dict[str, tuple[str, str | None, bool]] = {
    "luminous intensity": ("cd", "radiant intensity", True),
    "luminous flux": ("lm", "radiant flux", True),
    "illuminance": ("lx", "irradiance", True),
    "luminance": ("cd/m2", "radiance", True),
    "luminous energy": ("lm s", "radiant energy", True),
    "luminous exposure": ("lx s", "radiant exposure", True),
    "luminous efficacy": ("lm/W", None, True),
    "radiant intensity": ("W/sr", "luminous intensity", False),
    "radiant flux": ("W", "luminous flux", False),
    "irradiance": ("W/m2", "illuminance", False),
    "radiance": ("W/(sr m2)", "luminance", False),
    "radiant energy": ("J", "luminous energy", False),
    "radiant exposure": ("J/m2", "luminous exposure", False),
}


def _u(symbol, kind, factor, definition, *names):
    return Unit(symbol, kind, float(factor), definition, tuple(names))


_PI = math.pi
_TABLE: tuple[Unit, ...] = (
    # luminous intensity
    _u("cd", "luminous intensity", 1, "SI base unit", "candela", "lm/sr"),
    _u("mcd", "luminous intensity", 1e-3, "1e-3 cd", "millicandela"),
    _u("kcd", "luminous intensity", 1e3, "1e3 cd", "kilocandela"),
    # luminous flux
    _u("lm", "luminous flux", 1, "cd sr", "lumen", "cd sr"),
    _u("mlm", "luminous flux", 1e-3, "1e-3 lm", "millilumen"),
    _u("klm", "luminous flux", 1e3, "1e3 lm", "kilolumen"),
    # illuminance
    _u("lx", "illuminance", 1, "lm/m^2", "lux", "lm/m2", "lumen per square metre",
       "lumen per square meter"),
    _u("mlx", "illuminance", 1e-3, "1e-3 lx", "millilux", "nox"),
    _u("klx", "illuminance", 1e3, "1e3 lx", "kilolux"),
    _u("fc", "illuminance", 1 / _FT ** 2, "lm/ft^2 = 1/0.3048^2 lx", "footcandle",
       "foot-candle", "foot candle", "ft-c", "ftc", "lm/ft2"),
    _u("phot", "illuminance", 1e4, "lm/cm^2 = 1e4 lx", "ph", "lm/cm2"),
    # luminance
    _u("cd/m2", "luminance", 1, "SI: cd/m^2", "nit", "nt", "candela per square metre",
       "candela per square meter"),
    _u("kcd/m2", "luminance", 1e3, "1e3 cd/m^2"),
    _u("sb", "luminance", 1e4, "cd/cm^2 = 1e4 cd/m^2", "stilb", "cd/cm2"),
    _u("L", "luminance", 1e4 / _PI, "(1/pi) cd/cm^2 = 1e4/pi cd/m^2", "lambert", "la"),
    _u("mL", "luminance", 10 / _PI, "1e-3 L = 10/pi cd/m^2", "millilambert"),
    _u("fL", "luminance", 1 / (_PI * _FT ** 2), "(1/pi) cd/ft^2 = 1/(pi 0.3048^2) cd/m^2",
       "foot-lambert", "footlambert", "foot lambert", "ft-L", "ftL", "ft-la"),
    _u("asb", "luminance", 1 / _PI, "(1/pi) cd/m^2", "apostilb", "blondel"),
    _u("skot", "luminance", 1e-3 / _PI, "1e-3 asb = 1e-3/pi cd/m^2", "sk"),
    _u("cd/ft2", "luminance", 1 / _FT ** 2, "1/0.3048^2 cd/m^2"),
    _u("cd/in2", "luminance", 1 / _IN ** 2, "1/0.0254^2 cd/m^2"),
    # luminous energy
    _u("lm s", "luminous energy", 1, "lm s", "talbot", "lumen second"),
    _u("lm min", "luminous energy", 60, "60 lm s", "lumen minute"),
    _u("lm h", "luminous energy", 3600, "3600 lm s", "lumen hour"),
    _u("klm h", "luminous energy", 3.6e6, "3.6e6 lm s", "kilolumen hour"),
    # luminous exposure
    _u("lx s", "luminous exposure", 1, "lx s", "lux second"),
    _u("lx min", "luminous exposure", 60, "60 lx s", "lux minute"),
    _u("lx h", "luminous exposure", 3600, "3600 lx s", "lux hour"),
    # luminous efficacy
    _u("lm/W", "luminous efficacy", 1, "lm/W", "lumen per watt", "lumens per watt"),
    # radiometric
    _u("W/sr", "radiant intensity", 1, "W/sr", "watt per steradian"),
    _u("mW/sr", "radiant intensity", 1e-3, "1e-3 W/sr"),
    _u("W", "radiant flux", 1, "SI: J/s", "watt"),
    _u("uW", "radiant flux", 1e-6, "1e-6 W", "microwatt"),
    _u("mW", "radiant flux", 1e-3, "1e-3 W", "milliwatt"),
    _u("kW", "radiant flux", 1e3, "1e3 W", "kilowatt"),
    _u("W/m2", "irradiance", 1, "W/m^2", "watt per square metre", "watt per square meter"),
    _u("mW/m2", "irradiance", 1e-3, "1e-3 W/m^2"),
    _u("uW/cm2", "irradiance", 1e-2, "1e-6 W/cm^2 = 1e-2 W/m^2"),
    _u("mW/cm2", "irradiance", 10, "1e-3 W/cm^2 = 10 W/m^2"),
    _u("W/(sr m2)", "radiance", 1, "W/(sr m^2)", "W/sr/m2", "W/m2/sr"),
    _u("mW/(sr m2)", "radiance", 1e-3, "1e-3 W/(sr m^2)"),
    _u("W/(sr cm2)", "radiance", 1e4, "1e4 W/(sr m^2)"),
    _u("J", "radiant energy", 1, "SI: W s", "joule", "W s"),
    _u("mJ", "radiant energy", 1e-3, "1e-3 J", "millijoule"),
    _u("kJ", "radiant energy", 1e3, "1e3 J", "kilojoule"),
    _u("Wh", "radiant energy", 3600, "3600 J", "W h", "watt hour"),
    _u("kWh", "radiant energy", 3.6e6, "3.6e6 J", "kW h", "kilowatt hour"),
    _u("J/m2", "radiant exposure", 1, "J/m^2"),
    _u("mJ/cm2", "radiant exposure", 10, "1e-3 J/cm^2 = 10 J/m^2"),
    _u("J/cm2", "radiant exposure", 1e4, "1e4 J/m^2"),
)

#: Every unit by canonical symbol.
UNITS: dict[str, Unit] = {u.symbol: u for u in _TABLE}


# -- parsing unit strings --------------------------------------------------------
#: Longest unit text read, characters, a number before it included (the longest known
#: spelling, "candela per square metre", has 24): longer is refused unread.
MAX_UNIT_CHARS = 100
#: Deepest nesting of parentheses in a unit text ("W/(sr m2)" has 1).
MAX_UNIT_NESTING = 4


def _shown(text: str) -> str:
    """A unit text as errors quote it: escaped, at most 60 characters."""
    return quote(text, EXCERPT_CHARS)


def _bounded(text) -> str:
    """``text`` as a string, refused when longer than :data:`MAX_UNIT_CHARS` or nested
    deeper than :data:`MAX_UNIT_NESTING` (the parsing below is not linear in either)."""
    s = str(text)
    if len(s) > MAX_UNIT_CHARS:
        raise UnitError(f"expected a unit of at most MAX_UNIT_CHARS = {MAX_UNIT_CHARS} "
                        f"characters, found {len(s)}: {_shown(s.strip())} (raise "
                        "luxkit.units.MAX_UNIT_CHARS to read longer ones)")
    depth = deepest = 0
    for ch in s:
        depth += (ch == "(") - (ch == ")")
        deepest = max(deepest, depth)
    if deepest > MAX_UNIT_NESTING:
        raise UnitError(f"expected parentheses nested at most MAX_UNIT_NESTING = "
                        f"{MAX_UNIT_NESTING} deep in a unit, found {deepest}: "
                        f"{_shown(s.strip())} (raise luxkit.units.MAX_UNIT_NESTING to read "
                        "deeper ones)")
    return s


_SUPERSCRIPTS = str.maketrans({"²": "2", "³": "3", "¹": "1", "⁻": "-", "−": "-", "·": " ",
                               "⋅": " ", "*": " ", "µ": "u", "μ": "u", "°": "deg"})
_NEG_POWER = re.compile(r"^([a-z]+)-(\d)$")
_POWER = re.compile(r"^([a-z]+)(\d)$")


def _normalise(text: str) -> str:
    """A canonical key for a unit spelling: case, powers, separators and order removed."""
    s = str(text).strip().lower().translate(_SUPERSCRIPTS).replace("^", "")
    s = re.sub(r"\s+", " ", s.replace("(", " ").replace(")", " "))  # "\s*/" stays linear
    s = re.sub(r"\bsquare (\w+)", r"\g<1>2", s)
    s = re.sub(r"\s*/\s*", "/", s)
    s = re.sub(r"\s+", " ", s).strip()
    parts = s.split("/")
    num = parts[0].split() if parts[0] else []
    den = [t for p in parts[1:] for t in p.split()]
    top, bottom = [], []
    for t in num:
        m = _NEG_POWER.match(t)
        if m:  # m-2 -> 1/m2, sr-1 -> 1/sr
            bottom.append(m.group(1) + ("" if m.group(2) == "1" else m.group(2)))
        else:
            top.append(t)
    for t in den:
        m = _POWER.match(t)
        bottom.append(m.group(1) if m and m.group(2) == "1" else t)
    key = " ".join(sorted(top))
    if bottom:
        key += "/" + " ".join(sorted(bottom))
    return key


def _plurals(name: str) -> list[str]:
    # words only ("nit" -> "nits", "lumen hour" -> "lumen hours"), not "lm" or "lux"
    if " per " in name or len(name) < 3 or not re.fullmatch(r"[A-Za-z][A-Za-z -]*", name):
        return []
    if name.endswith(("s", "x")):
        return []
    return [name + "s"]


def _build_lookup() -> tuple[dict[str, str], dict[str, str]]:
    lookup: dict[str, str] = {}
    shown: dict[str, str] = {}  # key -> spelling to show in suggestions
    for u in _TABLE:
        spellings = [u.symbol, *u.names]
        for name in list(spellings):
            spellings += _plurals(name)
        for sp in spellings:
            key = _normalise(sp)
            if key in lookup and lookup[key] != u.symbol:  # pragma: no cover - table bug
                raise RuntimeError(f"unit spelling {sp!r} is ambiguous")
            lookup[key] = u.symbol
            shown.setdefault(key, sp)
    return lookup, shown


_LOOKUP, _SHOWN = _build_lookup()


def _suggest(text: str, lookup: dict[str, str], shown: dict[str, str]) -> str:
    key = _normalise(text)
    close = difflib.get_close_matches(key, list(lookup), n=8, cutoff=0.6)
    seen: list[tuple[str, str]] = []
    for k in close:
        sym = lookup[k]
        label = shown[k] if shown[k] == sym else f"{shown[k]} ({sym})"
        if sym not in [s for s, _ in seen]:
            seen.append((sym, label))
    if not seen:
        return ""
    return "; did you mean " + ", ".join(label for _, label in seen[:4]) + "?"


def unit(text: str | Unit) -> Unit:
    """The :class:`Unit` a string names.

    Parameters
    ----------
    text : str or Unit
        A symbol or name in any of the accepted spellings.

    Returns
    -------
    Unit

    Raises
    ------
    UnitError
        Unknown unit; the message suggests the closest known spellings.

    Examples
    --------
    >>> unit("footcandles").symbol, unit("cd m-2").symbol, unit("W sr-1 m-2").symbol
    ('fc', 'cd/m2', 'W/(sr m2)')
    >>> unit("nitz")
    Traceback (most recent call last):
    ...
    luxkit.errors.UnitError: unknown unit 'nitz'; did you mean nit (cd/m2)?
    """
    if isinstance(text, Unit):
        return text
    text = _bounded(text)
    _reject_mega(text)
    symbol = _LOOKUP.get(_normalise(text))
    if symbol is None:
        hint = _suggest(text, _LOOKUP, _SHOWN) or " (luxkit units --list shows the known units)"
        raise UnitError(f"unknown unit {_shown(text.strip())}{hint}")
    return UNITS[symbol]


#: Alias of :func:`unit`.
parse_unit = unit

# a capital M before a unit symbol is the prefix mega: case-insensitive matching would
# read it as milli (mW, mlm, mcd, mJ, mL, mlx), off by 1e9
_MEGA = re.compile(r"(?<![A-Za-z])M(?i:cd|lm|lx|l|w|j)(?![A-Za-z])")


def _reject_mega(text) -> None:
    s = str(text).translate(_SUPERSCRIPTS)
    m = _MEGA.search(s)
    if m:
        token = m.group(0)
        raise UnitError(f"unknown unit {_shown(str(text).strip())}: {token!r} has the prefix M "
                        f"(mega, 1e6), and luxkit has no mega units; for milli (1e-3) write "
                        f"{'m' + token[1:]!r}")

def _split_number(text: str, what: str, example: str) -> tuple[float, str]:
    text = _bounded(text)
    got = split_number_unit(text)
    if got is None:
        raise UnitError(f"expected {what} such as {example!r}, found {_shown(text.strip())}")
    if not math.isfinite(got[0]):
        raise UnitError(f"{what} must be finite, found {_shown(text.strip())}")
    return got


# -- quantities and results ------------------------------------------------------
@dataclass(frozen=True)
class Quantity:
    """A value with a unit.

    Attributes
    ----------
    value : float or ndarray
    unit : str
        Canonical unit symbol (a key of :data:`UNITS`).

    Examples
    --------
    >>> q = parse_quantity("3.2kcd")
    >>> q.value, q.unit, q.kind
    (3.2, 'kcd', 'luminous intensity')
    >>> round(q.to("cd/m2", area_m2=0.5).value, 6)
    6400.0
    """

    value: float | np.ndarray
    unit: str

    @property
    def kind(self) -> str:
        """The quantity kind of the value's unit."""
        return UNITS[self.unit].kind

    def to(self, to_unit: str, **links) -> "Conversion":
        """:func:`convert` this quantity (same keyword links)."""
        return convert(self.value, self.unit, to_unit, **links)

    def __str__(self) -> str:
        return f"{_fmt(self.value)} {self.unit}"


@dataclass(frozen=True)
class Conversion:
    """The result of :func:`convert`.

    Attributes
    ----------
    value : float or ndarray
        The converted value (an array when any input was one).
    unit : str
        Canonical symbol of the target unit.
    assumptions : tuple of str
        What the conversion assumed, one sentence per link (empty within a kind).
    path : tuple of str
        The quantity kinds passed through, from the source to the target kind.
    """

    value: float | np.ndarray
    unit: str
    assumptions: tuple[str, ...] = ()
    path: tuple[str, ...] = field(default=())

    def __str__(self) -> str:
        return f"{_fmt(self.value)} {self.unit}"


def parse_quantity(text: str) -> Quantity:
    """A :class:`Quantity` from ``"500 lx"``, ``"3.2kcd"``, ``"1200 lumens"``.

    Examples
    --------
    >>> parse_quantity("500 lx")
    Quantity(value=500.0, unit='lx')
    >>> parse_quantity("2.5 footcandles").unit
    'fc'
    """
    value, rest = _split_number(text, "a value with a unit", "500 lx")
    if not rest:
        raise UnitError(f"{_shown(str(text).strip())} has no unit; write e.g. '{value:g} lx'")
    return Quantity(value, unit(rest).symbol)


# -- lengths, areas, angles, durations -------------------------------------------
_LENGTHS = {
    "m": 1.0, "metre": 1.0, "meter": 1.0, "metres": 1.0, "meters": 1.0,
    "cm": 1e-2, "mm": 1e-3, "km": 1e3,
    "ft": _FT, "foot": _FT, "feet": _FT, "'": _FT,
    "in": _IN, "inch": _IN, "inches": _IN, '"': _IN,
    "yd": 3 * _FT, "yard": 3 * _FT, "yards": 3 * _FT,
}
_ANGLES = {"deg": 1.0, "degree": 1.0, "degrees": 1.0, "rad": 180 / _PI, "radian": 180 / _PI,
           "radians": 180 / _PI, "mrad": 0.18 / _PI}
_SOLID = {"sr": 1.0, "steradian": 1.0, "steradians": 1.0, "msr": 1e-3,
          "deg2": (_PI / 180) ** 2, "sq deg": (_PI / 180) ** 2}
_DURATIONS = {"s": 1.0, "sec": 1.0, "second": 1.0, "seconds": 1.0, "ms": 1e-3,
              "min": 60.0, "minute": 60.0, "minutes": 60.0, "h": 3600.0, "hr": 3600.0,
              "hour": 3600.0, "hours": 3600.0, "d": 86400.0, "day": 86400.0,
              "days": 86400.0}


def _parse_with(text, table: dict[str, float], what: str, example: str, default: str):
    if not isinstance(text, str):
        return text
    value, rest = _split_number(text, what, example)
    key = re.sub(r"\s+", " ", rest.lower().translate(_SUPERSCRIPTS).replace("^", "")).strip()
    key = key or default
    if key not in table:
        close = difflib.get_close_matches(key, list(table), n=3, cutoff=0.5)
        hint = f"; did you mean {', '.join(close)}?" if close else \
            f"; known: {', '.join(table)}"
        raise UnitError(f"unknown unit {_shown(rest)} for {what}{hint}")
    return value * table[key]


def parse_length(text: str | float) -> float:
    """A length in m from ``"3m"``, ``"10ft"``, ``"250 mm"`` (a bare number is metres).

    >>> parse_length("10ft")
    3.048
    """
    return _parse_with(text, _LENGTHS, "a length", "3m", "m")


def parse_area(text: str | float) -> float:
    """An area in m^2 from ``"2m2"``, ``"10 ft^2"``, ``"sq ft"`` forms (bare number: m^2).

    >>> round(parse_area("1 ft2"), 8)
    0.09290304
    """
    if not isinstance(text, str):
        return text
    value, rest = _split_number(text, "an area", "2m2")
    key = rest.lower().translate(_SUPERSCRIPTS).replace("^", "").strip()
    key = re.sub(r"^(sq|square)\s+", "", key)
    if key.endswith("2"):
        key = key[:-1].strip()
    elif key in ("sq ft", "sqft"):
        key = "ft"
    key = {"feet": "ft", "foot": "ft", "inches": "in", "inch": "in"}.get(key, key) or "m"
    if key not in _LENGTHS:
        raise UnitError(f"unknown unit {_shown(rest)} for an area; write e.g. '2m2', '10ft2', "
                        f"'50cm2'")
    return value * _LENGTHS[key] ** 2


def parse_angle(text: str | float) -> float:
    """An angle in degrees from ``"30deg"``, ``"30°"``, ``"0.5rad"`` (bare number: degrees).

    >>> parse_angle("30deg"), round(parse_angle("0.5 rad"), 6)
    (30.0, 28.64789)
    """
    return _parse_with(text, _ANGLES, "an angle", "30deg", "deg")


def parse_solid_angle(text: str | float) -> float:
    """A solid angle in sr from ``"0.5sr"``, ``"20 msr"``, ``"100 deg2"`` (bare: sr).

    >>> parse_solid_angle("20 msr")
    0.02
    """
    return _parse_with(text, _SOLID, "a solid angle", "0.5sr", "sr")


def parse_duration(text: str | float) -> float:
    """A duration in s from ``"30s"``, ``"2h"``, ``"15 min"`` (bare number: seconds).

    >>> parse_duration("2h")
    7200.0
    """
    return _parse_with(text, _DURATIONS, "a duration", "2h", "s")


def solid_angle_of_cone(beam_angle_deg):
    """Solid angle (sr) of a cone of full angle ``beam_angle_deg``: 2 pi (1 - cos(theta/2)).

    >>> [round(solid_angle_of_cone(t) / math.pi, 12) for t in (180.0, 360.0)]
    [2.0, 4.0]
    """
    theta = np.asarray(beam_angle_deg, dtype=float)
    out = 2 * _PI * (1 - np.cos(np.radians(theta) / 2))
    return out if out.ndim else float(out)


def list_units() -> dict[str, list[Unit]]:
    """The units by quantity kind, in table order (SI unit first).

    >>> [u.symbol for u in list_units()["illuminance"]]
    ['lx', 'mlx', 'klx', 'fc', 'phot']
    """
    out: dict[str, list[Unit]] = {k: [] for k in KINDS}
    for u in _TABLE:
        out[u.kind].append(u)
    return out


# -- the links between kinds -----------------------------------------------------
@dataclass(frozen=True)
class _Link:
    a: str  # kind
    b: str  # kind; value_b = value_a * factor
    param: str  # which given parameter it needs
    needs: str  # how to name it when missing
    role: str  # "geometry" key used by the assumption builder


def _links() -> tuple[_Link, ...]:
    links = []
    for photometric in (True, False):
        i, f, e, l_, q, h = (("luminous intensity", "luminous flux", "illuminance", "luminance",
                              "luminous energy", "luminous exposure") if photometric else
                             ("radiant intensity", "radiant flux", "irradiance", "radiance",
                              "radiant energy", "radiant exposure"))
        links += [
            _Link(i, e, "distance", "a distance", "distance"),
            _Link(i, f, "solid_angle", "a solid angle (or beam angle)", "solid_angle"),
            _Link(f, e, "area", "an area", "area_flux"),
            _Link(i, l_, "area", "a projected area", "area_projected"),
            _Link(e, l_, "reflectance", "a reflectance", "reflectance"),
            _Link(f, q, "duration", "a duration", "duration"),
            _Link(e, h, "duration", "a duration", "duration"),
            _Link(q, h, "area", "an area", "area_flux"),
        ]
    for kind, (_, counterpart, photometric) in KINDS.items():
        if not photometric and counterpart:
            links.append(_Link(kind, counterpart, "spectrum",
                               "a spectrum", "spectrum"))
    return tuple(links)


_LINKS = _links()


@lru_cache(maxsize=None)
def _paths(start: str, goal: str, max_len: int = 5):
    """Every simple path start -> goal as a tuple of (link, forward), each parameter once."""
    out = []

    def walk(kind, used_kinds, used_params, steps):
        if kind == goal:
            out.append(tuple(steps))
            return
        if len(steps) >= max_len:
            return
        for link in _LINKS:
            for forward, here, there in ((True, link.a, link.b), (False, link.b, link.a)):
                if here != kind or there in used_kinds or link.param in used_params:
                    continue
                roles = {lk.role for lk, _ in steps} | {link.role}
                if {"area_projected", "reflectance"} <= roles:
                    # a source's luminance (I / A_p) and a lit surface's (rho E / pi) are
                    # different luminances: no chain goes from one to the other
                    continue
                steps.append((link, forward))
                walk(there, used_kinds | {there}, used_params | {link.param}, steps)
                steps.pop()

    walk(start, {start}, frozenset(), [])
    return tuple(out)


def _fmt(x) -> str:
    a = np.asarray(x, dtype=float)
    if a.ndim == 0:
        return f"{float(a):.6g}"
    if a.size == 0:
        return "[]"
    lo, hi = float(np.min(a)), float(np.max(a))
    if lo == hi:
        return f"{lo:.6g}"
    return f"{lo:.6g}..{hi:.6g} ({a.size} values)"


def _check(value, what: str, unit_text: str, *, low=None, high=None, low_open=False,
           high_open=False):
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise UnitError(f"{what} must be a number, got {value!r}") from None
    if not np.isfinite(a).all():
        raise UnitError(f"{what} must be finite, got {_fmt(a)}")
    bad = np.zeros(a.shape, bool)
    if low is not None:
        bad |= (a <= low) if low_open else (a < low)
    if high is not None:
        bad |= (a >= high) if high_open else (a > high)
    if bad.any():
        worst = float(a[bad].flat[0])
        lo = "" if low is None else f"{'>' if low_open else '>='} {low:g}"
        hi = "" if high is None else f"{'<' if high_open else '<='} {high:g}"
        rule = " and ".join(s for s in (lo, hi) if s)
        raise UnitError(f"{what} must be {rule}{unit_text}, got {worst:g}{unit_text}")
    return a if a.ndim else float(a)


def convert(value, from_unit: str | Unit, to_unit: str | Unit, *,
            distance_m=None, incidence_deg=0.0, solid_angle_sr=None, beam_angle_deg=None,
            area_m2=None, reflectance=None, duration_s=None,
            spectrum: Spectrum | float | None = None, scotopic: bool = False) -> Conversion:
    """Convert ``value`` from one unit to another, across kinds when the links are given.

    Parameters
    ----------
    value : float or array_like
        The value(s) in ``from_unit``; arrays broadcast with array links.
    from_unit, to_unit : str or Unit
        Any accepted spelling (``"lx"``, ``"footcandles"``, ``"cd/m^2"``).
    distance_m : float or array_like, optional
        Source-to-surface distance (m, > 0) linking intensity and illuminance.
    incidence_deg : float or array_like
        Angle of incidence at the surface (deg, 0..90), with ``distance_m``.
    solid_angle_sr : float or array_like, optional
        Solid angle (sr, 0 < Omega <= 4 pi) linking intensity and flux.
    beam_angle_deg : float or array_like, optional
        Instead of ``solid_angle_sr``: full angle (deg, 0 < theta <= 360) of a
        cone of uniform intensity.
    area_m2 : float or array_like, optional
        Area (m^2, > 0): the illuminated area for flux <-> illuminance, the
        projected source area for intensity <-> luminance.
    reflectance : float or array_like, optional
        Reflectance (0..1) of a Lambertian surface, illuminance <-> luminance.
    duration_s : float or array_like, optional
        Exposure time (s, > 0), flux <-> energy and illuminance <-> exposure.
    spectrum : Spectrum or float, optional
        The spectrum linking photometric and radiometric kinds; a number is a
        wavelength in nm.
    scotopic : bool
        Use V'(lambda) and K'_m = 1700 lm/W instead of the photopic V(lambda).

    Returns
    -------
    Conversion
        ``value`` in ``to_unit``, the canonical ``unit``, the ``assumptions``
        made and the ``path`` of kinds.

    Raises
    ------
    UnitError
        Unknown unit; kinds that need a link not given (the message names it);
        links out of range (negative distance or area, reflectance outside
        [0, 1], angles out of range, non-finite numbers); a link that cannot be
        inverted (reflectance 0, incidence 90 deg, zero luminous efficacy); two
        different shortest chains.

    References
    ----------
    CIE S 017:2020 ILV; BIPM SI Brochure, 9th ed. (definition of the candela);
    NIST SP 811 (2008), appendix B.

    Examples
    --------
    >>> round(convert(1, "fc", "lx").value, 9)
    10.763910417
    >>> r = convert(1000, "cd", "lx", distance_m=2, incidence_deg=60)
    >>> round(r.value, 9), r.unit
    (125.0, 'lx')
    >>> round(convert(1, "W", "lm", spectrum=555).value, 3)
    683.002
    >>> convert(1000, "cd", "lm")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    luxkit.errors.UnitError: cannot convert cd (luminous intensity) to lm (luminous flux) ...
    """
    src, dst = unit(from_unit), unit(to_unit)
    x = _check(value, "the value to convert", "")

    given: dict[str, object] = {}
    if distance_m is not None:
        given["distance"] = _check(distance_m, "distance", " m", low=0, low_open=True)
    incidence = _check(incidence_deg, "angle of incidence", " deg", low=0, high=90)
    if solid_angle_sr is not None and beam_angle_deg is not None:
        raise UnitError("give a solid angle or a beam angle, not both")
    if solid_angle_sr is not None:
        given["solid_angle"] = _check(solid_angle_sr, "solid angle", " sr", low=0,
                                      low_open=True, high=4 * _PI)
    if beam_angle_deg is not None:
        beam = _check(beam_angle_deg, "beam angle", " deg", low=0, low_open=True, high=360)
        given["solid_angle"] = solid_angle_of_cone(beam)
    else:
        beam = None
    if area_m2 is not None:
        given["area"] = _check(area_m2, "area", " m^2", low=0, low_open=True)
    if reflectance is not None:
        given["reflectance"] = _check(reflectance, "reflectance", "", low=0, high=1)
    if duration_s is not None:
        given["duration"] = _check(duration_s, "duration", " s", low=0, low_open=True)
    if spectrum is not None:
        if not isinstance(spectrum, Spectrum):
            spectrum = Spectrum.monochromatic(spectrum)
        given["spectrum"] = spectrum

    with np.errstate(over="ignore", invalid="ignore"):
        x_si = np.asarray(x, dtype=float) * src.factor
    if src.kind == dst.kind:
        out = _finite(x_si / dst.factor, x, src, dst)
        return Conversion(_result(out, x), dst.symbol, tuple(_unused(given, set(), incidence)),
                          (src.kind,))

    path = _choose_path(src, dst, given, incidence)
    factor = np.asarray(1.0)
    assumptions: list[str] = []
    for link, forward in path:
        g, note = _link_factor(link, given, incidence, scotopic, beam_deg=beam)
        if forward:
            factor = factor * g
        else:
            if np.any(np.asarray(g) == 0):
                raise UnitError(_no_inverse(link, given, incidence))
            factor = factor / g
        if note not in assumptions:
            assumptions.append(note)
    assumptions += _unused(given, {lk.param for lk, _ in path}, incidence)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        out = _finite(x_si * factor / dst.factor, x, src, dst)
    kinds = [src.kind]
    for link, forward in path:
        kinds.append(link.b if forward else link.a)
    return Conversion(_result(out, x, *given.values(), incidence), dst.symbol,
                      tuple(assumptions), tuple(kinds))


_PARAM_NAMES = {"distance": "distance", "solid_angle": "solid angle", "area": "area",
                "reflectance": "reflectance", "duration": "duration", "spectrum": "spectrum"}


def _unused(given: dict, used: set, incidence) -> list[str]:
    notes = [f"{_PARAM_NAMES[p]} not used" for p in given if p not in used]
    if "distance" not in used and np.any(np.asarray(incidence) != 0):
        notes.insert(0, f"angle of incidence {_fmt(incidence)} deg not used")
    return notes


def _finite(out, x, src: Unit, dst: Unit):
    """``out``, or a UnitError when a converted value is not a finite float."""
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        out = np.asarray(out, dtype=float)
    if np.isfinite(out).all():
        return out
    bad = np.flatnonzero(~np.isfinite(out.ravel()))[0]
    shown = np.asarray(x, dtype=float).ravel()[bad] if np.ndim(x) else x
    raise UnitError(f"{_fmt(shown)} {src.symbol} in {dst.symbol} is {out.ravel()[bad]:g}: "
                    f"beyond the range of floating-point numbers (about 1.8e308)")


def _result(out, *inputs):
    arrays = any(isinstance(v, np.ndarray) and v.ndim > 0 for v in inputs)
    out = np.asarray(out, dtype=float)
    if arrays or out.ndim:
        return out
    return float(out)


def _describe(u: Unit) -> str:
    return f"{u.symbol} ({u.kind})"


def _choose_path(src: Unit, dst: Unit, given: dict, incidence=0.0):
    everything = _paths(src.kind, dst.kind)
    if not everything:
        if "luminous efficacy" in (src.kind, dst.kind):
            raise UnitError(f"cannot convert {_describe(src)} to {_describe(dst)}: luminous "
                            f"efficacy converts only to units of luminous efficacy")
        raise UnitError(f"cannot convert {_describe(src)} to {_describe(dst)}: no relation "
                        f"links these quantity kinds")  # pragma: no cover - graph is connected
    viable = [p for p in everything if all(lk.param in given for lk, _ in p)]
    if not viable:
        raise UnitError(f"cannot convert {_describe(src)} to {_describe(dst)} without "
                        f"{_missing_text(everything, given)}")
    shortest = min(len(p) for p in viable)
    best = [p for p in viable if len(p) == shortest]
    if len(best) > 1:
        probe = {}
        for p in best:
            g = np.asarray(1.0)
            for link, forward in p:
                v, _ = _link_factor(link, given, incidence, False, quiet=True)
                g = g * v if forward else g / np.where(np.asarray(v) == 0, np.nan, v)
            probe[id(p)] = g
        ref = probe[id(best[0])]
        if any(not np.allclose(probe[id(p)], ref, rtol=1e-12, equal_nan=True) for p in best[1:]):
            routes = "; or ".join(
                "via " + " -> ".join(_via(p)) + " (" + ", ".join(
                    _PARAM_NAMES[lk.param] for lk, _ in p) + ")" for p in best[:3])
            raise UnitError(f"ambiguous conversion from {src.symbol} to {dst.symbol}: "
                            f"{routes}; leave out the links you do not mean")
    return best[0]


def _via(path) -> list[str]:
    kinds = []
    for link, forward in path[:-1]:
        kinds.append(link.b if forward else link.a)
    return kinds or ["direct"]


def _missing_text(paths, given: dict) -> str:
    options: dict[frozenset, tuple[int, tuple[str, ...]]] = {}
    for p in paths:
        missing = tuple(dict.fromkeys(lk.needs for lk, _ in p if lk.param not in given))
        key = frozenset(missing)
        if key not in options or options[key][0] > len(p):
            options[key] = (len(p), missing)
    ranked = sorted(options, key=lambda k: (len(k), options[k][0]))
    fewest = len(ranked[0])
    # the simplest option, and one alternative that needs at most one thing more
    chosen = [k for k in ranked if len(k) <= fewest + 1
              and not any(o < k for o in ranked)][:2]
    texts = [_and(options[k][1]) for k in chosen]
    text = texts[0] if len(texts) == 1 else f"{texts[0]}; or else {texts[1]}"
    if any("spectrum" in k for k in options[chosen[0]][1]):
        text += " (give a wavelength, a blackbody temperature, a CIE illuminant or an " \
                "SPD file)"
    return text


def _and(items) -> str:
    items = list(items)
    if len(items) <= 2:
        return " and ".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def _link_factor(link: _Link, given: dict, incidence, scotopic: bool, *, quiet: bool = False,
                 beam_deg=None):
    """(factor b/a, assumption sentence) of one link."""
    role = link.role
    if role == "distance":
        d = given["distance"]
        g = inverse_square_cosine(d, incidence)
        note = (f"point source at {_fmt(d)} m, angle of incidence {_fmt(incidence)} deg "
                f"(E = I cos(theta) / d^2)")
        return g, note
    if role == "solid_angle":
        om = given["solid_angle"]
        if beam_deg is not None:
            return om, (f"uniform intensity in a cone of full angle {_fmt(beam_deg)} deg, "
                        f"solid angle 2 pi (1 - cos(theta/2)) = {_fmt(om)} sr "
                        f"(flux = intensity x solid angle)")
        return om, f"uniform intensity over {_fmt(om)} sr (flux = intensity x solid angle)"
    if role == "area_flux":
        a = given["area"]
        return 1 / np.asarray(a), f"flux spread uniformly over {_fmt(a)} m^2 (E = flux / A)"
    if role == "area_projected":
        a = given["area"]
        return 1 / np.asarray(a), f"projected source area {_fmt(a)} m^2 (L = I / A)"
    if role == "reflectance":
        rho = given["reflectance"]
        return np.asarray(rho) / _PI, (f"Lambertian surface of reflectance {_fmt(rho)} "
                                       f"(L = rho E / pi)")
    if role == "duration":
        t = given["duration"]
        return np.asarray(t), f"constant over {_fmt(t)} s (energy = flux x time)"
    if role == "spectrum":
        spec: Spectrum = given["spectrum"]
        k = spec.luminous_efficacy(scotopic=scotopic)
        note = "" if quiet else spec.efficacy_assumption(scotopic=scotopic)
        return np.asarray(k), note
    raise AssertionError(role)  # pragma: no cover


def _no_inverse(link: _Link, given: dict, incidence) -> str:
    if link.role == "distance":
        return "light at 90 deg incidence gives no illuminance; the intensity cannot be " \
               "recovered from it"
    if link.role == "reflectance":
        return "a surface of reflectance 0 has no luminance; the illuminance cannot be " \
               "recovered from it"
    if link.role == "spectrum":
        return (f"the spectrum {given['spectrum'].description} has no luminous efficacy "
                f"(V(lambda) = 0 there); the radiometric quantity cannot be recovered")
    return f"{link.needs} of 0 cannot be inverted"  # pragma: no cover
