"""IES LM-63 reader: 1986 (no header line), 1991, 1995, 2002 and 2019.

Layout (IES LM-63-2002; LM-63-2019)::

    <version line>          absent in LM-63-1986
    <keyword/label lines>   [KEYWORD] value, [MORE] continues the previous keyword
    TILT=NONE | INCLUDE | <file>
    [tilt block]            geometry, n, n angles, n factors (INCLUDE or the file)
    10 numbers              lamps, lm/lamp, multiplier, nV, nH, type, units, w, l, h
    3 numbers               ballast factor, 2nd value (see below), input watts
    nV vertical angles, nH horizontal angles, nH x nV candela values

From the TILT line on the file is free format: values are separated by
whitespace and/or commas and may wrap anywhere. The second value of the
3-number line is the ballast-lamp photometric factor in 1986/1991 (applied
with the ballast factor), "future use" in 1995/2002 (ignored, must be 1) and
the file-generation type in 2019 (never a factor).

Type C vertical angles must reach gamma 90 from one side: a list that starts
within 0..90 and ends within 90..180 reads (0..140 or 30..180 with a note on
``Distribution.warnings`` that the model emits nothing outside it); one that
stops short of the horizon (0..60, 100..180) is a problem.

Example
-------
>>> text = '''IESNA:LM-63-2002
... [TEST] demo
... [MANUFAC] ACME
... TILT=NONE
... 1 1000 1 3 1 1 2 0 0 0
... 1 1 10
... 0 45 90
... 0
... 100 70.7 0'''
>>> d = parse_ies(text)
>>> d.meta.version, d.symmetry, float(d.intensity(33.0, 45.0))
('LM-63-2002', 'rotational', 70.7)
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..distribution import (Distribution, LampSet, LuminousOpening, Metadata, Tilt,
                            angle_range_problem, gamma_coverage_note, gamma_coverage_problem,
                            increasing_problem, infer_symmetry, intensity_problem)
from ..geometry import FOOT_M
from .._input import confined_path, read_input_bytes
from ..errors import EXCERPT_CHARS, InputError, quote
from ._tokens import StreamMark, TextReader, decode

__all__ = ["parse_ies", "VERSIONS"]

#: Versions luxkit reads, by the year in the header line.
VERSIONS = {"1986": "LM-63-1986", "1991": "LM-63-1991", "1995": "LM-63-1995",
            "2002": "LM-63-2002", "2019": "LM-63-2019"}

_HEADER = re.compile(r"^\s*IES(?:NA)?\s*[:\s]?\s*(?:LM\s*-?\s*63\s*-?\s*)?(\d{2,4})\s*$", re.I)
# a looser version line: an LM-63-YYYY tag, preceded by nothing but IES/IESNA (or ANSI/IES)
# and perhaps followed by other text ("LM-63-2002", "ANSI/IES LM-63-2019", "IESNA:LM-63-1995 x")
_HEADER_LOOSE = re.compile(r"^\s*(?:ANSI\s*/\s*)?(?:IES(?:NA)?\s*[:\s]?\s*)?"
                           r"LM\s*-?\s*63\s*[-\s]?\s*(\d{4}|\d{2})(?!\d)(.*)$", re.I)
_KEYWORD = re.compile(r"^\s*\[([^\]]*)\]\s?(.*)$")
_TILT = re.compile(r"^\s*TILT\s*=(.*)$", re.I)  # the spec is group 1, stripped
_EXACT_TAGS = {"1986": "(none)", "1991": "IESNA91", "1995": "IESNA:LM-63-1995",
               "2002": "IESNA:LM-63-2002", "2019": "IES:LM-63-2019"}
_TYPES = {1: "C", 2: "B", 3: "A"}


def _version(first_line: str) -> tuple[str | None, bool]:
    """(year of the version line or None for LM-63-1986, True if the line is a loose form)."""
    # whitespace runs as one space: each pattern matches the same lines either way, and
    # the patterns' adjacent \s* runs then cannot backtrack quadratically on a long run
    line = " ".join(first_line.lstrip("\ufeff").split())
    m = _HEADER.match(line)
    loose = False
    if not m:
        m = _HEADER_LOOSE.match(line)
        if not m:
            return None, False
        loose = True
    year = m.group(1)
    year = {"86": "1986", "91": "1991", "95": "1995", "02": "2002", "19": "2019"}.get(year, year)
    return year, loose


def parse_ies(text: str, *, source: str = "<string>", strict: bool = True,
              base_dir: str | Path | None = None, encoding: str = "utf-8",
              allow_paths=None) -> Distribution:
    """Parse the text of an IES LM-63 file.

    Parameters
    ----------
    text : str
        The whole file (any line ends).
    source : str
        Name for messages.
    strict : bool
        Raise ParseError on anything irregular (default); lenient mode reads on
        and records each repair in ``Distribution.warnings``.
    base_dir : path, optional
        The IES file's folder: a ``TILT=<file>`` is looked up there (LM-63) and
        must not leave it. Without it no tilt file is read unless
        ``allow_paths`` allows it.
    allow_paths : None, True, folder or iterable of folders
        Where else a tilt file may be: None (default) nowhere else, True
        anywhere (see :func:`luxkit._input.confined_path`). A refused tilt file
        is never opened: strict mode raises ParseError, lenient mode warns and
        reads without tilt data.

    Returns
    -------
    Distribution
    """
    r = TextReader(text.lstrip("\ufeff"), source, strict=strict)
    if r.at_end or not any(line.strip() for line in r.lines):
        raise r.error("expected an IES LM-63 file, found an empty file", 0)
    meta = Metadata("ies", "", source=source, encoding=encoding)
    year = _read_version(r, meta)
    tilt_index = _read_header(r, meta, year)
    _read_tilt_spec(r, meta, year, tilt_index, base_dir, allow_paths)
    lines = _read_lines_10_11(r, meta, year)
    ptype = _TYPES[lines.ptype_code]
    v_line = r.stream_mark(column=False)
    v = r.numbers(lines.n_v, "vertical angles")
    h_line = r.stream_mark(column=False)
    h = r.numbers(lines.n_h, "horizontal angles")
    values_line = r.stream_mark(column=False)
    values = r.numbers(lines.n_h * lines.n_v, "candela values").reshape(lines.n_h, lines.n_v)
    _check_end(r, lines.n_h * lines.n_v)
    v, h, values = _check_angles(r, ptype, v, h, values, v_line, h_line)
    values = _check_values(r, values, values_line)
    # the factors must keep the largest intensity finite and physical (MAX_INTENSITY_CD)
    too_bright = intensity_problem(values.max(), meta.candela_multiplier * meta.ballast_factor
                                   * meta.ballast_lamp_factor)
    if too_bright:
        at = lines.multiplier_at if intensity_problem(values.max(), meta.candela_multiplier) \
            else lines.ballast_at
        raise r.error(too_bright, at)
    symmetry = infer_symmetry(ptype, h)
    _warn_seam_and_half(r, ptype, symmetry, v, h, values, v_line)
    return Distribution(ptype, symmetry, h, v, values, candela_factor=meta.candela_multiplier,
                        operating_factor=meta.ballast_factor * meta.ballast_lamp_factor,
                        meta=meta, warnings=tuple(r.warnings))


def _read_version(r: TextReader, meta: Metadata) -> str:
    """The LM-63 year of the version line (``"1986"`` without one); sets ``meta.version``."""
    first = r.lines[0]
    year, loose = _version(first)
    if year is None:
        year = "1986"
    else:
        r.next_line("the version line")
        if loose and year in VERSIONS:
            # not the exact tag, but unmistakably one: reading it as LM-63-1986 would apply
            # line 11's second value (2019: the file-generation type) as a factor
            r.warn(f"expected the version line {_EXACT_TAGS[year]!r}, found {first.strip()!r}; "
                   f"read as {VERSIONS[year]}", 0, 1)
        if year not in VERSIONS:
            r.problem(f"expected a version of LM-63-1986/1991/1995/2002/2019, found "
                      f"{first.strip()!r}", 0, 1, "read as LM-63-2002")
            year = "2002"
    meta.version = VERSIONS[year]
    return year


def _read_header(r: TextReader, meta: Metadata, year: str) -> int:
    """Keywords and labels up to the TILT= line; sets ``meta.tilt_spec``, returns its index."""
    tilt_spec = None
    tilt_index = 0
    keywords = _KeywordText()
    while not r.at_end:
        index = r.pos
        line = r.next_line("a TILT= line")
        m = _TILT.match(line)
        if m:
            tilt_spec = m.group(1).strip()
            tilt_index = index
            break
        if year == "1986":
            meta.labels.append(line.rstrip())
            continue
        km = _KEYWORD.match(line)
        if km:
            _header_keyword(r, meta, keywords, km, index, line)
        elif line.strip():
            meta.labels.append(line.rstrip())
            r.warn(f"expected a [KEYWORD] line in an {meta.version} header, found "
                   f"{line.strip()[:40]!r}; kept as descriptive text", index, 1)
    meta.keywords, meta.keyword_lines = keywords.joined()
    if tilt_spec is None:
        raise r.error("expected a TILT= line (TILT=NONE, TILT=INCLUDE or TILT=<file>), "
                      "found end of file", len(r.lines))
    meta.tilt_spec = tilt_spec
    return tilt_index


def _header_keyword(r: TextReader, meta: Metadata, keywords: "_KeywordText", km, index: int,
                    line: str) -> None:
    """One ``[KEYWORD] value`` line (``[MORE]`` continues the previous one)."""
    key = km.group(1).strip().upper()
    value = km.group(2).strip()
    if key == "MORE":
        if not keywords.lines:
            r.problem("expected [MORE] after a keyword line, found it first", index, 1,
                      "kept as a label")
            meta.labels.append(value)
            return
        keywords.more(value)
        return
    if not key:
        r.problem("expected a keyword name inside [ ], found '[]'", index, 1,
                  "kept as a label")
        meta.labels.append(line.rstrip())
        return
    keywords.add(key, value)


def _read_tilt_spec(r: TextReader, meta: Metadata, year: str, tilt_index: int,
                    base_dir: str | Path | None, allow_paths) -> None:
    """The tilt data of ``TILT=INCLUDE`` or ``TILT=<file>``; sets ``meta.tilt``."""
    tilt_spec = meta.tilt_spec or ""
    spec = tilt_spec.upper()
    if spec == "INCLUDE":
        meta.tilt = _read_tilt(r, "INCLUDE")
    elif spec == "NONE":
        pass
    elif spec == "":
        r.problem("expected NONE, INCLUDE or a file name after TILT=, found nothing",
                  tilt_index, len(r.lines[tilt_index]) + 1, "read as TILT=NONE")
    else:
        if year == "2019":
            r.problem(f"expected TILT=NONE or TILT=INCLUDE (LM-63-2019 has no tilt files), "
                      f"found TILT={tilt_spec}", tilt_index, 1, "read the tilt file anyway")
        meta.tilt = _read_tilt_file(r, tilt_spec, tilt_index, base_dir, allow_paths)


class _Lines10And11(NamedTuple):
    """What the angle and candela blocks need from lines 10 and 11 (the rest is in meta)."""

    n_v: int
    n_h: int
    ptype_code: int
    multiplier_at: StreamMark
    ballast_at: StreamMark


def _read_lines_10_11(r: TextReader, meta: Metadata, year: str) -> _Lines10And11:
    """Lines 10 (lamps, multiplier, counts, type, units, opening) and 11 (ballast, watts)."""
    line10 = r.numbers(10, "values of the lamp line (lamps, lm/lamp, multiplier, nV, nH, "
                           "type, units, width, length, height)")
    n_lamps = _whole(r, line10[0], "the number of lamps", low=0, back=10)
    lumens_per_lamp = float(line10[1])
    multiplier = float(line10[2])
    multiplier_at = r.stream_mark(back=8)
    n_v = _whole(r, line10[3], "the number of vertical angles", low=1, back=7)
    n_h = _whole(r, line10[4], "the number of horizontal angles", low=1, back=6)
    ptype_code = _whole(r, line10[5], "the photometric type (1, 2 or 3)", low=1, high=3,
                        back=5)
    units = _whole(r, line10[6], "the units type (1 feet, 2 metres)", low=1, high=2, back=4)
    width, length, height = (float(x) for x in line10[7:10])
    line11 = r.numbers(3, "values of the ballast line (ballast factor, "
                          + ("ballast-lamp factor" if year in ("1986", "1991") else
                             "file-generation type" if year == "2019" else "future use")
                          + ", input watts)")
    ballast_factor, second, watts = (float(x) for x in line11)
    ballast_at, second_at = r.stream_mark(back=3), r.stream_mark(back=2)

    if multiplier <= 0:
        r.problem(f"expected a candela multiplier > 0, found {multiplier:g}",
                  multiplier_at, repair="used 1")
        multiplier = 1.0
    if ballast_factor <= 0:
        r.problem(f"expected a ballast factor > 0, found {ballast_factor:g}",
                  ballast_at, repair="used 1")
        ballast_factor = 1.0 if ballast_factor <= 0 else ballast_factor

    meta.candela_multiplier = multiplier
    meta.ballast_factor = ballast_factor
    meta.input_watts = watts if watts > 0 else None
    meta.units_type = units
    meta.lumens_per_lamp = lumens_per_lamp
    _second_value(r, meta, year, second, second_at)
    meta.lamps = [_lamp_set(r, meta, n_lamps, lumens_per_lamp)]
    to_m = FOOT_M if units == 1 else 1.0
    meta.opening = luminous_opening(width * to_m, length * to_m, height * to_m, year)
    return _Lines10And11(n_v, n_h, ptype_code, multiplier_at, ballast_at)


def _second_value(r: TextReader, meta: Metadata, year: str, second: float,
                  second_at: StreamMark) -> None:
    """Line 11's second value: the ballast-lamp factor (1986/1991), the file-generation type
    (2019), else 'future use' (1)."""
    if year in ("1986", "1991"):
        if second <= 0:
            r.problem(f"expected a ballast-lamp photometric factor > 0, found {second:g}",
                      second_at, repair="used 1")
        meta.ballast_lamp_factor = second if second > 0 else 1.0
    elif year == "2019":
        meta.file_generation_type = second
    elif abs(second - 1.0) > 1e-9:
        r.warn(f"the second value of the ballast line is 'future use' in {meta.version} and "
               f"must be 1, found {second:g}; not applied")


def _lamp_set(r: TextReader, meta: Metadata, n_lamps: int, lumens_per_lamp: float) -> LampSet:
    """The one lamp set of line 10 (absolute photometry: no flux)."""
    if lumens_per_lamp > 0:
        flux = n_lamps * lumens_per_lamp if n_lamps > 0 else lumens_per_lamp
        return LampSet(n_lamps, flux, meta.input_watts, meta.keywords.get("LAMP", ""))
    if lumens_per_lamp != -1:
        r.warn(f"lumens per lamp is {lumens_per_lamp:g}; read as absolute photometry "
               "(LM-63 writes -1 for that)")
    return LampSet(n_lamps, None, meta.input_watts, meta.keywords.get("LAMP", ""))


def _check_end(r: TextReader, n_values: int) -> None:
    """Warn of tokens after the candela values (an ``END`` is allowed)."""
    trailing = r.trailing_tokens()
    if trailing and not (len(trailing) == 1 and trailing[0].upper() == "END"):
        end_line, end_col = r.stream_position()
        r.warn(f"expected the end of the file after {n_values} candela values, found "
               f"{len(trailing)} more token(s) starting {trailing[0]!r}; ignored "
               "(luxkit reads the first luminaire data set only)", end_line, end_col)


def _warn_seam_and_half(r: TextReader, ptype: str, symmetry: str, v: np.ndarray,
                        h: np.ndarray, values: np.ndarray, v_line: StreamMark) -> None:
    """Warn where the model reads across what the file leaves open: differing C0/C360
    planes, and a type A/B file with vertical angles 0..90 only."""
    if ptype == "C" and symmetry == "none" and len(h) > 1:
        if abs(h[0]) < 1e-9 and abs(h[-1] - 360.0) < 1e-9:
            diff = np.abs(values[0] - values[-1]).max()
            if diff > 1e-9 * max(values.max(), 1.0):
                r.warn(f"the C0 and C360 planes differ by up to {diff:g} (stored units); "
                       "the model uses their mean for that direction")
    if ptype in ("A", "B") and v[0] >= 0 and v[-1] > 0:
        r.warn(f"type {ptype} vertical angles cover only 0..{v[-1]:g}; LM-63 does not say what "
               "the other half holds: mirrored, I(-V) = I(V)", v_line)


# ---------------------------------------------------------------------------

class _KeywordText:
    """The header's keyword values, collected line by line and joined once at the end
    (a value continued on many [MORE] lines is then read in linear time)."""

    def __init__(self):
        self.lines: list[tuple[str, list[str]]] = []  # per [KEYWORD] line: key, its lines
        self.by_key: dict[str, list[str]] = {}  # per key, in first-seen order: all its lines

    def add(self, key: str, value: str) -> None:
        """A ``[KEY] value`` line (a repeated key continues the key's text on a new line)."""
        self.lines.append((key, [value]))
        self.by_key.setdefault(key, []).append(value)

    def more(self, value: str) -> None:
        """A ``[MORE] value`` line: continues the last keyword line."""
        key, parts = self.lines[-1]
        parts.append(value)
        self.by_key[key].append(value)

    def joined(self) -> tuple[dict[str, str], list[tuple[str, str]]]:
        """(``Metadata.keywords``, ``Metadata.keyword_lines``), lines joined with newlines."""
        return ({k: "\n".join(v) for k, v in self.by_key.items()},
                [(k, "\n".join(v)) for k, v in self.lines])


def _whole(r: TextReader, value: float, what: str, *, low: int | None = None,
           high: int | None = None, back: int = 1) -> int:
    """``value`` (the number read ``back`` tokens ago) as an int, checked against [low, high]."""
    at = r.stream_mark(back)
    if value != round(value):
        r.problem(f"expected {what} as a whole number, found {value:g}", at,
                  repair=f"rounded to {round(value)}")
    n = int(round(value))
    if (low is not None and n < low) or (high is not None and n > high):
        rng = f"{low}..{high}" if high is not None else f">= {low}"
        raise r.error(f"expected {what} in {rng}, found {value:g}", at)
    return n


def _check_angles(r: TextReader, ptype: str, v, h, values, v_line: StreamMark,
                  h_line: StreamMark):
    for name, a, line, axis in (("vertical", v, v_line, 1), ("horizontal", h, h_line, 0)):
        order = increasing_problem(name, a)
        if order:
            r.problem(order, line, repair="sorted them and dropped repeats")
            a2, idx = np.unique(a, return_index=True)
            if axis == 1:
                values = values[:, idx]
                v = a2
            else:
                values = values[idx]
                h = a2
    if ptype == "C":
        problem = angle_range_problem(ptype, "vertical", v)
        if problem:
            raise r.error(problem, v_line)
        _check_gamma_coverage(r, v, v_line)
        first, last = h[0], h[-1]
        problem = angle_range_problem(ptype, "horizontal", h)
        if problem:
            raise r.error(problem, h_line)
        legal = (len(h) == 1 or _near(first, 0) and (_near(last, 90) or _near(last, 180)
                                                     or 180 < last <= 360 + 1e-9)
                 or _near(first, 90) and _near(last, 270)
                 or _near(first, 180) and _near(last, 360))
        if not legal:
            r.problem(f"expected type C horizontal angles 0, 0..90, 0..180, 0..(180-360], "
                      f"90..270 or 180..360, found {first:g}..{last:g}", h_line,
                      repair="read as a full set, periodic across 0/360")
            if not _near(first, 0):
                # shift nothing: the model is periodic in C; the stored range is kept
                pass
        if len(h) == 1 and not _near(h[0], 0):
            r.warn(f"a single horizontal angle should be 0, found {h[0]:g}; read as rotationally "
                   "symmetric", h_line)
    else:
        for name, a, a_line in (("vertical", v, v_line), ("horizontal", h, h_line)):
            problem = angle_range_problem(ptype, name, a)
            if problem:
                raise r.error(problem, a_line)
        if h[0] > 1e-9 or (h[0] < -1e-9 and h[-1] < -1e-9):
            r.problem(f"expected type {ptype} horizontal angles -90..90 or 0..90, found "
                      f"{h[0]:g}..{h[-1]:g}", h_line, repair="no light outside that range")
    return v, h, values


def _check_gamma_coverage(r: TextReader, v: np.ndarray, line: StreamMark) -> None:
    """A type C vertical list that reaches gamma 90 (e.g. 0..140, 30..180) reads with a
    note that nothing is emitted outside it; one that stops short of 90 is a problem."""
    problem = gamma_coverage_problem(v)
    if problem:
        r.problem(problem, line, repair="no light outside that range")
    else:
        note = gamma_coverage_note(v)
        if note:
            r.warn(note, line)


def _check_values(r: TextReader, values: np.ndarray, line: StreamMark) -> np.ndarray:
    if values.size == 0:
        return values
    vmin = float(values.min())
    if vmin < 0:
        scale = max(float(np.abs(values).max()), 1e-30)
        if vmin < -1e-6 * scale:
            r.problem(f"expected candela values >= 0, found {vmin:g}", line,
                      repair="negative values set to 0")
            values = np.maximum(values, 0.0)
        else:
            values = np.maximum(values, 0.0)  # -0 and rounding noise
    return values


def _near(a: float, b: float, tol: float = 1e-6) -> bool:
    return abs(a - b) <= tol


def _read_tilt(r: TextReader, source: str) -> Tilt:
    geometry = _whole(r, r.number("the TILT lamp-to-luminaire geometry (1, 2 or 3)"),
                      "the TILT lamp-to-luminaire geometry", low=1, high=3)
    n = _whole(r, r.number("the number of TILT angles"), "the number of TILT angles", low=1)
    angles = r.numbers(n, "TILT angles")
    factors = r.numbers(n, "TILT multiplying factors")
    if (np.diff(angles) <= 0).any():
        r.problem("expected increasing TILT angles", *r.stream_position(),
                  repair="sorted them")
        order = np.argsort(angles, kind="stable")
        angles, factors = angles[order], factors[order]
    return Tilt(geometry, angles, factors, source)


def _read_tilt_file(r: TextReader, name: str, line: int, base_dir, allow_paths) -> Tilt | None:
    """The tilt data of ``TILT=name``: confined to ``base_dir`` (or ``allow_paths``),
    read size-capped; any refusal is a problem at the TILT line of the IES file."""
    column = len(r.lines[line]) - len(name) + 1
    try:
        path = confined_path(name, base_dir, allow_paths, what="the tilt file",
                             named_in="the IES file")
        try:
            found = path.exists()
        except OSError as exc:  # e.g. a name too long for the file system
            raise InputError(f"expected a tilt file name, found {quote(name, EXCERPT_CHARS)} "
                             f"({exc.strerror or exc})") from None
        if not found:
            raise InputError(f"expected the tilt file {quote(name, EXCERPT_CHARS)} next to the "
                             f"IES file (in {base_dir or '.'}), found no such file")
        data = read_input_bytes(path, what="a tilt file")
    except InputError as exc:
        r.problem(str(exc), line, column, repair="read without tilt data")
        return None
    text, _ = decode(data)
    tr = TextReader(text, str(path), strict=r.strict)
    tilt = _read_tilt(tr, str(path))
    r.warnings.extend(tr.warnings)
    return tilt


# ---------------------------------------------------------------------------
# luminous opening shapes (the signs of LM-63 line 10: width, length, height)
# ---------------------------------------------------------------------------

def _sign(x: float, tol: float = 1e-9) -> int:
    return 0 if abs(x) <= tol else (1 if x > 0 else -1)


def _eq(a: float, b: float) -> bool:
    return abs(abs(a) - abs(b)) <= 1e-6 * max(abs(a), abs(b), 1e-12)


def luminous_opening(width_m: float, length_m: float, height_m: float,
                     year: str = "2002") -> LuminousOpening:
    """Shape and size of the luminous opening from the signed LM-63 dimensions.

    ``width`` is along y (C90-C270), ``length`` along x (C0-C180), ``height``
    along z; a negative value is a diameter. The sign patterns changed between
    versions; 1986/1991 and 1995 patterns are tried first for those versions,
    then the 2002/2019 table.

    >>> luminous_opening(-0.2, -0.2, 0.0).shape
    'circular'
    >>> luminous_opening(-0.1, 0.0, 0.0, "1991").shape
    'circular'
    """
    w, l, h = width_m, length_m, height_m
    sw, sl, sh = _sign(w), _sign(l), _sign(h)
    W, L, H = abs(w), abs(l), abs(h)
    pattern = (sl, sw, sh)
    shape = None
    if year in ("1986", "1991"):
        shape = {(0, -1, 0): "circular", (0, -1, 1): "vertical cylinder",
                 (1, -1, 0): "ellipse", (1, -1, 1): "ellipsoidal spheroid"}.get(pattern)
        if shape in ("circular", "vertical cylinder"):
            L = W
    elif year == "1995":
        shape = {(0, -1, 0): "circular", (0, -1, -1): "sphere", (0, -1, 1): "vertical cylinder",
                 (1, 0, -1): "horizontal cylinder along x",
                 (0, 1, -1): "horizontal cylinder along y",
                 (-1, 1, 1): "vertical ellipsoidal cylinder",
                 (1, -1, 1): "vertical ellipsoidal cylinder",
                 (-1, 1, -1): "ellipsoidal spheroid",
                 (1, -1, -1): "ellipsoidal spheroid"}.get(pattern)
        if shape in ("circular", "sphere", "vertical cylinder"):
            L = W
        if shape == "horizontal cylinder along x":
            W = H
        if shape == "horizontal cylinder along y":
            L = H
        if shape == "sphere":
            H = W
    if shape is None:
        if sw >= 0 and sl >= 0 and sh >= 0:
            if sw == sl == sh == 0:
                shape = "point"
            elif sh == 0:
                shape = "rectangular"
            else:
                shape = "box"
        elif sw < 0 and sl < 0 and sh == 0:
            shape = "circular" if _eq(w, l) else "ellipse"
        elif sw < 0 and sl < 0 and sh > 0:
            shape = "vertical cylinder" if _eq(w, l) else "vertical ellipsoidal cylinder"
        elif sw < 0 and sl < 0 and sh < 0:
            shape = "sphere" if _eq(w, l) and _eq(l, h) else "ellipsoidal spheroid"
        elif sw < 0 and sl > 0 and sh < 0:
            shape = ("horizontal cylinder along x" if _eq(w, h)
                     else "horizontal ellipsoidal cylinder along x")
        elif sw > 0 and sl < 0 and sh < 0:
            shape = ("horizontal cylinder along y" if _eq(l, h)
                     else "horizontal ellipsoidal cylinder along y")
        elif sw < 0 and sl == 0 and sh < 0:
            shape = "vertical circle facing x" if _eq(w, h) else "vertical ellipse facing x"
        elif sw < 0 and sl == 0 and sh == 0:
            shape, L = "circular", W
        else:
            shape = "box" if sh else "rectangular"
    return LuminousOpening(shape, L, W, H)
