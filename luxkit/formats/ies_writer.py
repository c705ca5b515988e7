"""IES LM-63-2002 and LM-63-2019 writer.

What is written (IES LM-63-2002 and LM-63-2019):

- the version line ``IESNA:LM-63-2002`` or ``IES:LM-63-2019``, then the four
  required keywords ``[TEST] [TESTLAB] [ISSUEDATE] [MANUFAC]`` in that order,
  then every other keyword of the source in its order (``[MORE]`` lines for
  multi-line or long values); an EULUMDAT source maps its text fields to
  keywords and keeps what IES has no field for (LORL, DFF, direct ratios,
  luminaire dimensions, Ityp, further lamp sets) as user keywords ``[_LORL]``,
  ``[_DFF]``, ... that :mod:`luxkit.formats.eulumdat_writer` reads back;
- ``TILT=NONE`` or ``TILT=INCLUDE`` with the tilt table (a tilt file is
  embedded);
- the lamp line and the ballast line. For an IES source the stored candela
  values are written unchanged with the original candela multiplier and
  ballast factor, so a round trip is exact; an EULUMDAT source is written
  as its cd/klm values with the multiplier lamp flux / 1000 x CFLI (so the
  values keep their digits), lumens per lamp = set flux / lamp count, and
  -1 for absolute photometry;
- angle sets that close properly: the last horizontal angle is 0, 90, 180 or
  360 (a full set always ends with a 360 plane equal to C0; a 90..270 or
  EULUMDAT Isym 3 set is written in full); a type C vertical list that stops
  short of gamma 90 (0..60, 100..180), which luxkit's reader refuses, gets zeros
  at 90 and just beside the data (:func:`luxkit.resample.closed_gamma`, flux
  change below 1e-9); every list that reaches 90 (0..140, 30..180) is written
  as stored;
- numbers in the shortest form that reads back to the same float, lines of
  at most 256 characters including CR LF (except LM-63-2019 keyword values,
  which that version lets run on one line), CR LF line ends.

Anything the target cannot hold is reported through ``report.warn`` (see
:func:`format_ies`).
"""

from __future__ import annotations

import math
import re
import warnings

import numpy as np

from ..distribution import Distribution, LuminousOpening, gamma_coverage_problem
from ..errors import InputError, LuxkitWarning
from ..geometry import FOOT_M
from ..photometry import input_watts
from ..resample import closed_gamma, detect_symmetry, planes

__all__ = ["format_ies", "encode_ies", "ies_bytes", "format_number", "ies_version", "HEADERS",
           "REQUIRED_KEYWORDS", "LDT_KEYWORDS", "keywords_from_ldt"]

#: First line per target version.
HEADERS = {"2002": "IESNA:LM-63-2002", "2019": "IES:LM-63-2019"}
#: Required keywords of LM-63-2002/2019, in their order.
REQUIRED_KEYWORDS = ("TEST", "TESTLAB", "ISSUEDATE", "MANUFAC")
#: User keywords that carry EULUMDAT fields IES has no place for.
LDT_KEYWORDS = {
    "lorl": "_LORL", "dff": "_DFF", "ratios": "_DIRECTRATIOS", "ityp": "_ITYP",
    "dims": "_LUMINAIREDIMS", "heights": "_LUMINOUSHEIGHTS", "tilt": "_MEASURETILT",
    "color": "_LAMPCOLOR", "cri": "_LAMPCRI", "file": "_LDTFILENAME", "set": "_LAMPSET",
    "isym": "_ISYM", "flux": "_LUMINAIREFLUX",
}
_MAX_LINE = 254  # LM-63-2002: 256 characters including CR LF
_NOT_SPACE = re.compile(r"\S")
#: LM-63-1995 keywords that LM-63-2002/2019 do not have and that make readers open files.
_RETIRED = ("LUMINOUSGEOMETRY",)


# ---------------------------------------------------------------------------
# shared helpers (also used by the EULUMDAT writer)
# ---------------------------------------------------------------------------

def format_number(x: float) -> str:
    """The shortest text that reads back to the same float; integers without '.0'.

    >>> format_number(1000.0), format_number(0.1), format_number(-0.0), format_number(2.5e-7)
    ('1000', '0.1', '0', '2.5e-07')
    """
    x = float(x)
    if not math.isfinite(x):
        raise InputError(f"cannot write the non-finite number {x!r}")
    if x == 0.0:
        return "0"
    text = repr(x)
    if text.endswith(".0"):
        text = text[:-2]
    return text


def clean_number(x: float, digits: int = 12) -> float:
    """x rounded to ``digits`` significant digits (hides unit-conversion noise).

    >>> clean_number(0.1524 / 0.3048)
    0.5
    """
    x = float(x)
    return float(f"{x:.{digits}g}") if math.isfinite(x) and x != 0 else x


class WarningReport:
    """The report used when a writer is called without one: a loss becomes a
    :class:`~luxkit.errors.LuxkitWarning`, a note is dropped."""

    def warn(self, message: str) -> None:
        warnings.warn(message, LuxkitWarning, stacklevel=3)

    def note(self, message: str) -> None:
        pass


def _wrap(tokens: list[str], width: int = _MAX_LINE) -> list[str]:
    lines, cur = [], ""
    for t in tokens:
        if cur and len(cur) + 1 + len(t) > width:
            lines.append(cur)
            cur = t
        else:
            cur = f"{cur} {t}" if cur else t
    if cur:
        lines.append(cur)
    return lines


def ies_version(dist: Distribution, version: str | int | None) -> str:
    """``"2002"`` or ``"2019"``: as asked, else the source's when it is 2019, else 2002."""
    if version is None:
        return "2019" if dist.meta.format == "ies" and dist.meta.version == "LM-63-2019" \
            else "2002"
    v = str(version).upper().replace("LM-63-", "")
    if v not in HEADERS:
        raise InputError(f"IES version must be 2002 or 2019, found {version!r}")
    return v


def _flat(value: str) -> str:
    return " / ".join(part.strip() for part in str(value).splitlines() if part.strip())


# ---------------------------------------------------------------------------
# header
# ---------------------------------------------------------------------------

def _keywords_from_ies(dist: Distribution, version: str, report) -> list[tuple[str, str]]:
    meta = dist.meta
    lines = list(meta.keyword_lines)
    if not lines and meta.keywords:
        lines = [(k, v) for k, v in meta.keywords.items()]
    first: dict[str, str] = {}
    for k, v in lines:
        first.setdefault(k, v)
    out, used = [], set()
    for k in REQUIRED_KEYWORDS:
        if k in first:
            out.append((k, first[k]))
            used.add(k)
        elif k == "ISSUEDATE" and "DATE" in first:
            out.append(("ISSUEDATE", first["DATE"]))
            used.add("DATE")
            report.note("[DATE] written as [ISSUEDATE] (LM-63-2002 replaced [DATE])")
        else:
            fallback = {"MANUFAC": meta.company, "TEST": meta.measurement_report}.get(k)
            out.append((k, fallback or ""))
            report.note(f"required keyword [{k}] missing in the source; written "
                        + ("empty" if not fallback else f"as {fallback!r}"))
    seen_first = set()
    for k, v in lines:
        if k in used and k not in seen_first:
            seen_first.add(k)  # the first occurrence went to the required block
            continue
        if k in _RETIRED:
            report.warn(f"[{k}] is an LM-63-1995 keyword (it names an external file readers "
                        f"such as ies2rad then require); kept as [_{k}]")
            k = "_" + k
        if version == "2002" and k in ("FILEGENINFO",):
            report.warn(f"[{k}] is an LM-63-2019 keyword; kept in the LM-63-2002 file "
                        "(readers treat it as unknown)")
        out.append((k, v))
    if meta.labels:
        report.note(f"{len(meta.labels)} descriptive label line(s) written as [OTHER]")
        out.extend(("OTHER", label) for label in meta.labels if label.strip())
    return out


def keywords_from_ldt(dist: Distribution, report) -> list[tuple[str, str]]:
    """The IES keywords for a distribution read from EULUMDAT (the four required ones first, from the file's report number, date and company); what cannot be carried is noted on ``report``."""
    meta = dist.meta
    kw = [("TEST", meta.measurement_report or ""), ("TESTLAB", ""),
          ("ISSUEDATE", meta.date_user or ""), ("MANUFAC", meta.company or "")]
    if meta.luminaire_name:
        kw.append(("LUMINAIRE", meta.luminaire_name))
    if meta.luminaire_number:
        kw.append(("LUMCAT", meta.luminaire_number))
    lamps = meta.lamps
    if lamps and lamps[0].lamp_type:
        kw.append(("LAMP", lamps[0].lamp_type))
    kept = []
    if lamps and lamps[0].color:
        kw.append((LDT_KEYWORDS["color"], lamps[0].color))
    if lamps and lamps[0].cri:
        kw.append((LDT_KEYWORDS["cri"], lamps[0].cri))
    if meta.lorl_pct is not None:
        kw.append((LDT_KEYWORDS["lorl"], format_number(meta.lorl_pct)))
        kept.append(f"LORL {meta.lorl_pct:g} %")
    if meta.dff_pct is not None:
        kw.append((LDT_KEYWORDS["dff"], format_number(meta.dff_pct)))
        kept.append(f"DFF {meta.dff_pct:g} %")
    if meta.direct_ratios is not None:
        kw.append((LDT_KEYWORDS["ratios"], " ".join(format_number(x)
                                                   for x in meta.direct_ratios)))
        if any(meta.direct_ratios):
            kept.append("the direct ratios")
    if meta.ityp is not None:
        kw.append((LDT_KEYWORDS["ityp"], str(meta.ityp)))
    if meta.isym is not None:
        kw.append((LDT_KEYWORDS["isym"], str(meta.isym)))
    if lamps and lamps[0].flux_lm is None and lamps[0].count < 0:
        # absolute photometry: the luminaire flux of 26c, which the cd/klm values use
        cfli = meta.conversion_factor or 1.0
        kw.append((LDT_KEYWORDS["flux"], format_number(clean_number(
            dist.candela_factor / cfli * 1000.0))))
    if meta.luminaire_dims_m is not None:
        kw.append((LDT_KEYWORDS["dims"], " ".join(format_number(clean_number(x * 1000))
                                                 for x in meta.luminaire_dims_m)))
        if any(meta.luminaire_dims_m):
            kept.append("the luminaire dimensions")
    if meta.luminous_heights_m is not None:
        kw.append((LDT_KEYWORDS["heights"], " ".join(format_number(clean_number(x * 1000))
                                                    for x in meta.luminous_heights_m)))
        if len(set(meta.luminous_heights_m)) > 1:
            kept.append("the four luminous heights")
    if meta.measurement_tilt_deg:
        kw.append((LDT_KEYWORDS["tilt"], format_number(meta.measurement_tilt_deg)))
        kept.append(f"the measurement tilt {meta.measurement_tilt_deg:g} deg")
    if meta.file_name:
        kw.append((LDT_KEYWORDS["file"], meta.file_name))
    for i, s in enumerate(lamps[1:], start=2):
        flux = "" if s.flux_lm is None else format_number(s.flux_lm)
        watts = "" if s.watts is None else format_number(s.watts)
        kw.append((f"{LDT_KEYWORDS['set']}{i}",
                   ";".join([str(s.count), _flat(s.lamp_type), flux, _flat(s.color),
                             _flat(s.cri), watts])))
    if len(lamps) > 1:
        kept.append(f"lamp sets 2..{len(lamps)}")
    if kept:
        report.warn("IES has no field for " + ", ".join(kept) + "; kept as user keywords ["
                    + "], [".join(sorted({k for k, _ in kw if k.startswith("_")}))
                    + "] (other readers ignore them)")
    return kw


def _split_value(text: str, first_room: int, room: int) -> list[str]:
    """``text`` in pieces of at most ``first_room`` (the first) and ``room`` characters,
    broken at spaces where possible (the space at a break is dropped).

    Works with an index into ``text`` (never a copy of the rest), so it is linear in
    the length of ``text``.

    >>> _split_value("aaa bbb  ccc", 5, 4)
    ['aaa', 'bbb', 'ccc']
    >>> _split_value("abcdefgh", 3, 3)
    ['abc', 'def', 'gh']
    """
    pieces = []
    start, limit = 0, first_room
    while len(text) - start > limit:
        cut = text.rfind(" ", start + 1, start + limit + 1)
        if cut < 0:  # one word longer than a line: break it
            pieces.append(text[start:start + limit])
            start += limit
        else:
            pieces.append(text[start:cut].rstrip())
            rest = _NOT_SPACE.search(text, cut + 1)  # the rest without its leading blanks
            start = rest.start() if rest else len(text)
        limit = room
    pieces.append(text[start:])
    return pieces


def _keyword_lines(kw: list[tuple[str, str]], version: str, report=None) -> list[str]:
    """``[KEY] value`` lines; multi-line values continue with ``[MORE]``, and so do values
    too long for one LM-63-2002 line (broken at spaces), each line <= 256 characters with
    CR LF. LM-63-2019 sets no line length, so its long values stay on one line."""
    out = []
    more_room = _MAX_LINE - len("[MORE] ")
    for key, value in kw:
        parts = str(value).splitlines() or [""]
        first = True
        for part in parts:
            part = part.strip()
            tag = key if first else "MORE"
            room = _MAX_LINE - len(f"[{tag}] ")
            if not part:
                chunks = [""]
            elif version == "2019":  # LM-63-2019 sets no line length: keep the value whole
                chunks = [part]
            else:
                chunks = _split_value(part, room, more_room)
            if len(chunks) > 1 and report is not None:
                report.note(f"[{key}]: a value of {len(part)} characters continued on "
                            f"{len(chunks) - 1} [MORE] line(s) (LM-63-2002 lines hold 256 "
                            "characters); it reads back with line breaks there")
            for chunk in chunks:
                out.append(f"[{tag}] {chunk}".rstrip() if chunk else f"[{tag}]")
                tag = "MORE"
            first = False
    return out


# ---------------------------------------------------------------------------
# luminous opening
# ---------------------------------------------------------------------------

def opening_fields(opening: LuminousOpening | None, *, units_type: int) -> tuple[float, ...]:
    """(width, length, height) of line 10 in the file's units, with the LM-63-2002 signs.

    >>> opening_fields(LuminousOpening("circular", 0.3, 0.3, 0.0), units_type=2)
    (-0.3, -0.3, 0.0)
    """
    if opening is None:
        return 0.0, 0.0, 0.0
    k = 1.0 / FOOT_M if units_type == 1 else 1.0
    L, W, H = (clean_number(abs(x) * k) for x in (opening.length_m, opening.width_m,
                                                 opening.height_m))
    s = opening.shape
    if s == "point":
        return 0.0, 0.0, 0.0
    if s in ("rectangular", "box"):
        return W, L, H
    if s in ("circular", "ellipse"):
        return -W, -L, H  # an LDT "circular" area with heights is a vertical cylinder
    if s in ("vertical cylinder", "vertical ellipsoidal cylinder"):
        return -W, -L, H
    if s in ("sphere", "ellipsoidal spheroid"):
        return -W, -L, -H
    if s.startswith("horizontal") and s.endswith("along x"):
        return -W, L, -H
    if s.startswith("horizontal") and s.endswith("along y"):
        return W, -L, -H
    if s.startswith("vertical circle") or s.startswith("vertical ellipse"):
        return -W, 0.0, -H
    return W, L, H


# ---------------------------------------------------------------------------
# the writer
# ---------------------------------------------------------------------------

def _lamp_fields(dist: Distribution, report) -> tuple[int, float, float, float, float]:
    """(lamps, lumens per lamp, multiplier, ballast factor, input watts)."""
    meta = dist.meta
    lamp = meta.lamps[0] if meta.lamps else None
    multiplier = dist.candela_factor * dist.scale
    if dist.scale != 1.0:
        report.note(f"scale {dist.scale:g} folded into the candela multiplier")
    bf = dist.operating_factor
    watts = input_watts(dist) or 0.0
    if meta.format == "ldt":
        if meta.conversion_factor not in (None, 1.0):
            report.note(f"CFLI {meta.conversion_factor:g} folded into the candela multiplier")
        if lamp is None or lamp.flux_lm is None:
            n = abs(lamp.count) if lamp is not None and lamp.count else 1
            return n, -1.0, multiplier, bf, watts
        n = lamp.count
        per_set = lamp.flux_lm / n if n > 0 else lamp.flux_lm
        return max(n, 0), clean_number(per_set), multiplier, bf, watts
    expected = meta.ballast_factor * meta.ballast_lamp_factor
    if meta.ballast_lamp_factor != 1.0:
        report.note(f"ballast-lamp factor {meta.ballast_lamp_factor:g} (LM-63-1986/1991) "
                    "folded into the ballast factor")
    if abs(bf - expected) > 1e-12 * max(expected, 1.0):
        report.note(f"ballast factor written as {bf:g} (the distribution's operating factor; "
                    f"the source said {expected:g})")
    n = lamp.count if lamp is not None else 1
    per = meta.lumens_per_lamp
    if lamp is None or lamp.flux_lm is None or per is None or per <= 0:
        return n, -1.0, multiplier, bf, watts
    return n, per, multiplier, bf, watts


def _filegen_text(x: float) -> str:
    t = f"{x:.5f}"
    return t if float(t) == x else format_number(x)


def _gamma_to_horizon(dist: Distribution, v, values, report):
    """(v, values) with a type C vertical list that stops short of gamma 90 (0..60,
    100..180: luxkit's reader refuses those) closed with zeros at 90 and just beside
    the data (:func:`luxkit.resample.closed_gamma`; flux change below 1e-9)."""
    if not gamma_coverage_problem(v):
        return v, values
    z = closed_gamma(dist, v, values, start_deg=90.0, end_deg=90.0)
    report.note(f"vertical angles {v[0]:g}..{v[-1]:g} stop short of gamma 90: zeros added at "
                f"gamma {', '.join(format_number(a) for a in z.added_deg)} (the model is "
                f"unchanged outside that sliver; flux change at most "
                f"{z.flux_change_bound:.1e})")
    return z.gamma_deg, z.values


def format_ies(dist: Distribution, *, version: str | int | None = None,
               symmetry: str = "keep", symmetry_tol: float = 1e-6, report=None) -> str:
    """The text of an IES LM-63-2002/2019 file for a distribution.

    Parameters
    ----------
    dist : Distribution
        Any photometric type; an EULUMDAT source is mapped as described in the
        module docstring.
    version : {"2002", "2019"}, optional
        Default: LM-63-2019 for a 2019 source, else LM-63-2002.
    symmetry : str
        ``"keep"`` (default: the stored symmetry, written in full where IES
        cannot express it), ``"auto"`` (the highest symmetry the data have
        within ``symmetry_tol``), or a symmetry name (``"rotational"``,
        ``"quadrant"``, ``"bilateral-c0"``, ``"none"``; ``"lateral"`` for types
        A/B); data that lack an asked symmetry are averaged, with a warning.
    symmetry_tol : float
        Relative tolerance (of the maximum value) for ``"auto"``.
    report : object with ``warn(str)`` and ``note(str)``, optional
        Receives what the target cannot hold (``warn``) and what was changed
        in form only (``note``). Without one, losses are issued as
        :class:`~luxkit.errors.LuxkitWarning`.

    Returns
    -------
    str
        The file text with CR LF line ends.

    Examples
    --------
    >>> from luxkit import Distribution
    >>> d = Distribution.from_arrays([0.0], [0.0, 45.0, 90.0], [[100.0, 70.5, 0.0]])
    >>> print(format_ies(d).replace("\\r", ""))  # doctest: +NORMALIZE_WHITESPACE
    IESNA:LM-63-2002
    [TEST]
    [TESTLAB]
    [ISSUEDATE]
    [MANUFAC]
    TILT=NONE
    1 -1 1 3 1 1 2 0 0 0
    1 1 0
    0 45 90
    0
    100 70.5 0
    """
    report = report if report is not None else WarningReport()
    v_out = ies_version(dist, version)
    lines = _header_lines(dist, v_out, report) + _tilt_lines(dist, v_out, report)
    if dist.photometric_type == "C":
        h, v, values = _type_c_planes(dist, symmetry, symmetry_tol, report)
        v, values = _gamma_to_horizon(dist, v, values, report)
    else:
        h, v, values = _type_ab_planes(dist, symmetry, symmetry_tol, report)
    lines += _lines_10_11(dist, v_out, len(h), len(v), report)
    lines += _wrap([format_number(a) for a in v])
    lines += _wrap([format_number(a) for a in h])
    for row in np.asarray(values, dtype=float):
        lines += _wrap([format_number(x) for x in row])
    return "\r\n".join(lines) + "\r\n"


def _header_lines(dist: Distribution, v_out: str, report) -> list[str]:
    """The version line and the keyword lines."""
    meta = dist.meta
    if meta.format == "ldt":
        kw = keywords_from_ldt(dist, report)
    else:
        kw = _keywords_from_ies(dist, v_out, report)
    if meta.format == "ies" and meta.version == "LM-63-2019" and v_out == "2002" \
            and meta.file_generation_type is not None:
        report.warn(f"LM-63-2002 has no file generation type; {meta.file_generation_type:.5f} "
                    "dropped")
    return [HEADERS[v_out]] + _keyword_lines(kw, v_out, report)


def _tilt_lines(dist: Distribution, v_out: str, report) -> list[str]:
    """``TILT=NONE``, or ``TILT=INCLUDE`` with the tilt data, or a kept file reference."""
    meta = dist.meta
    tilt = meta.tilt
    spec = (meta.tilt_spec or "NONE").strip()
    if tilt is not None:
        if spec.upper() not in ("INCLUDE", "NONE"):
            report.note(f"tilt file {spec!r} embedded as TILT=INCLUDE")
        return (["TILT=INCLUDE", str(int(tilt.geometry)), str(len(tilt.angles_deg))]
                + _wrap([format_number(a) for a in tilt.angles_deg])
                + _wrap([format_number(f) for f in tilt.factors]))
    if spec.upper() in ("NONE", "INCLUDE", ""):
        return ["TILT=NONE"]
    if v_out == "2019":
        report.warn(f"the tilt file {spec!r} was not read and LM-63-2019 cannot refer to "
                    "one; written TILT=NONE")
        return ["TILT=NONE"]
    report.warn(f"the tilt file {spec!r} was not read; the reference is kept")
    return [f"TILT={spec}"]


def _type_c_planes(dist: Distribution, symmetry: str, symmetry_tol: float, report):
    """(h, v, values) of a type C file in the symmetry asked for (IES angle sets)."""
    if symmetry == "keep":
        target = dist.symmetry
    elif symmetry == "auto":
        target = detect_symmetry(dist, tol=symmetry_tol)
    else:
        target = symmetry
    if target == "bilateral-c90":
        report.note("symmetry about C90-C270 has no properly closed IES angle set; "
                    "written as the full 0..360 set")
        target = "none"
    if target not in ("rotational", "quadrant", "bilateral-c0", "none"):
        raise InputError(f"symmetry for an IES type C file must be keep, auto, rotational, "
                         f"quadrant, bilateral-c0 or none; found {symmetry!r}")
    h_st = dist.h_stored_deg
    proper = (target == dist.symmetry and abs(h_st[0]) < 1e-9
              and any(abs(h_st[-1] - e) < 1e-9 for e in (0.0, 90.0, 180.0, 360.0)))
    if proper:
        return h_st, dist.v_stored_deg, dist.values_stored
    p = planes(dist, target, close_360=True, tol=symmetry_tol)
    if p.deviation:
        report.warn(f"the data are not {target} symmetric (planes differ by up to "
                    f"{100 * p.deviation:.3g} % of the maximum); mirrored planes "
                    "averaged")
    if dist.symmetry == "none" and abs(h_st[-1] - 360.0) > 1e-9 and target == "none":
        report.note(f"horizontal angles closed with a C360 plane equal to C0 (the "
                    f"source ended at {h_st[-1]:g})")
    return p.h_deg, p.v_deg, p.values


def _type_ab_planes(dist: Distribution, symmetry: str, symmetry_tol: float, report):
    """(h, v, values) of a type A/B file, ``"none"`` or ``"lateral"``."""
    target = dist.symmetry if symmetry in ("keep",) else symmetry
    if symmetry == "auto":
        target = detect_symmetry(dist, tol=symmetry_tol)
    if target not in ("none", "lateral"):
        raise InputError(f"symmetry for an IES type {dist.photometric_type} file must be keep, "
                         f"auto, none or lateral; found {symmetry!r}")
    p = planes(dist, target, close_360=False, tol=symmetry_tol)
    if p.deviation:
        report.warn(f"the data are not laterally symmetric (planes differ by up to "
                    f"{100 * p.deviation:.3g} % of the maximum); mirrored planes averaged")
    return p.h_deg, p.v_deg, p.values


def _lines_10_11(dist: Distribution, v_out: str, n_h: int, n_v: int, report) -> list[str]:
    """LM-63 lines 10 (lamps, multiplier, angle counts, type, units, opening) and 11."""
    meta = dist.meta
    n_lamps, per_lamp, multiplier, bf, watts = _lamp_fields(dist, report)
    units = meta.units_type if meta.format == "ies" and meta.units_type in (1, 2) else 2
    width, length, height = opening_fields(meta.opening, units_type=units)
    ptype_code = {"C": 1, "B": 2, "A": 3}[dist.photometric_type]
    line10 = [str(int(n_lamps)), format_number(per_lamp), format_number(multiplier),
              str(n_v), str(n_h), str(ptype_code), str(units),
              format_number(width), format_number(length), format_number(height)]
    if v_out == "2019":
        fg = meta.file_generation_type if meta.format == "ies" and \
            meta.version == "LM-63-2019" and meta.file_generation_type is not None else 1.00001
        if fg == 1.00001 and not (meta.format == "ies" and meta.version == "LM-63-2019"):
            report.note("file generation type 1.00001 (undefined: converted from another "
                        "format or version)")
        second = _filegen_text(fg)
    else:
        second = "1"
    return [" ".join(line10), " ".join([format_number(bf), second, format_number(watts or 0.0)])]


def ies_bytes(dist: Distribution, report, *, version: str | int | None = None,
              symmetry: str = "keep", symmetry_tol: float = 1e-6) -> bytes:
    """The encoded IES file of ``dist`` (:func:`format_ies` then :func:`encode_ies`).

    ``report.version`` is set to the LM-63 version written; losses go to ``report``.
    """
    v = ies_version(dist, version)
    report.version = "LM-63-" + v
    text = format_ies(dist, version=v, symmetry=symmetry, symmetry_tol=symmetry_tol,
                      report=report)
    return encode_ies(text, report)


def encode_ies(text: str, report=None) -> bytes:
    """Bytes of an IES file: ASCII as LM-63 specifies; other characters as Windows-1252
    (what real files and readers use), with a warning; characters Windows-1252 lacks
    become '?', with a warning."""
    report = report if report is not None else WarningReport()
    try:
        return text.encode("ascii")
    except UnicodeEncodeError:
        pass
    data = encode_cp1252(text, report)
    if data is not None and not data.startswith(b"\xef\xbb\xbf"):
        report.warn("non-ASCII text written in Windows-1252 (LM-63 specifies ASCII)")
    return data


def encode_cp1252(text: str, report) -> bytes:
    """Windows-1252 bytes; characters it lacks become '?' (warned). Text whose
    Windows-1252 bytes would read back as different UTF-8 text (mojibake such as
    'Ã\u0153' in the source) is written as UTF-8 with a BOM instead (warned), so that
    it reads back unchanged."""
    try:
        data = text.encode("cp1252")
    except UnicodeEncodeError:
        bad = sorted(ch for ch in set(text) if not _cp1252_ok(ch))
        report.warn(f"characters not in Windows-1252 replaced by '?': {''.join(bad)!r}")
        return text.encode("cp1252", errors="replace")
    try:
        as_utf8 = data.decode("utf-8")
    except UnicodeDecodeError:
        return data
    if as_utf8 != text:
        report.warn("the text's Windows-1252 bytes would read as different UTF-8 text; "
                    "written as UTF-8 (with a BOM) to keep it unchanged")
        return b"\xef\xbb\xbf" + text.encode("utf-8")
    return data


def _cp1252_ok(ch: str) -> bool:
    try:
        ch.encode("cp1252")
        return True
    except UnicodeEncodeError:
        return False
