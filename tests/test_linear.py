"""Large inputs that used to take minutes (quadratic paths) read and write correctly.

No timing is asserted: each test checks the result at a size the old code could
not finish in reasonable time. A ``deadline`` (SIGALRM, 20 s) turns such a hang
into a failure instead of a stuck suite; the tests take well under a second or
two each now. Timings are in ``benchmarks/bench_linear.py``.
"""

from __future__ import annotations

import signal
from contextlib import contextmanager

import numpy as np
import pytest

from luxkit import Distribution
from luxkit.convert import convert
from luxkit.errors import ParseError
from luxkit.formats._tokens import parse_number
from luxkit.formats.eulumdat import parse_ldt
from luxkit.formats.ies import _TILT, parse_ies
from luxkit.formats.ies_writer import format_ies

pytestmark = pytest.mark.skipif(not hasattr(signal, "SIGALRM"), reason="needs SIGALRM")

TAIL = "TILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n100 70.7 0\n"
NUMBERS = "IESNA:LM-63-2002\n[TEST] x\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n"
BAD_LINE = 8  # the 1-based line of NUMBERS + the first bad token


@contextmanager
def deadline(seconds: int = 20):
    """Fail (rather than hang) if the block runs longer than ``seconds``."""
    def expired(signum, frame):
        raise TimeoutError(f"still running after {seconds} s: a quadratic path?")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def bad_tokens(n: int, per_line: int) -> tuple[str, list[str]]:
    """NUMBERS + ``n`` non-numbers of 10 characters, ``per_line`` to a line, + the values."""
    tokens = [f"x{i:09d}" for i in range(n)]
    rows = [" ".join(tokens[i:i + per_line]) for i in range(0, n, per_line)]
    return NUMBERS + "\n".join(rows) + "\n100 70.7 0\n", tokens


# -- reading ---------------------------------------------------------------------

def test_400k_more_lines_make_one_keyword_value():
    parts = [f"part {i}" for i in range(400_000)]
    text = "IESNA:LM-63-2002\n[TEST] start\n" + "".join(f"[MORE] {p}\n" for p in parts) \
        + "[LAMP] led\n" + TAIL
    with deadline():
        d = parse_ies(text)
    assert d.meta.keywords["TEST"] == "\n".join(["start"] + parts)
    assert d.meta.keyword_lines == [("TEST", d.meta.keywords["TEST"]), ("LAMP", "led")]
    assert float(d.intensity(0.0, 45.0)) == pytest.approx(70.7)


def test_more_lines_continue_a_repeated_keyword_in_both_views():
    text = ("IESNA:LM-63-2002\n[OTHER] a\n[MORE] b\n[TEST] t\n[OTHER] c\n[MORE] d\n[MORE] e\n"
            + TAIL)
    m = parse_ies(text).meta
    assert m.keywords == {"OTHER": "a\nb\nc\nd\ne", "TEST": "t"}
    assert m.keyword_lines == [("OTHER", "a\nb"), ("TEST", "t"), ("OTHER", "c\nd\ne")]


@pytest.mark.parametrize("per_line", [20_000, 7], ids=["one-line", "7-per-line"])
def test_20k_bad_tokens_in_lenient_mode_give_20k_positioned_warnings(per_line):
    n = 20_000
    text, tokens = bad_tokens(n, per_line)
    with deadline():
        d = parse_ies(text, source="bad.ies", strict=False)
    skipped = [w for w in d.warnings if "skipped it" in w.message]
    assert len(skipped) == n
    for k in (0, 1, per_line - 1, n // 2 + 3, n - 1):
        w = skipped[k]
        assert (w.line, w.column) == (BAD_LINE + k // per_line, 1 + 11 * (k % per_line))
        assert w.message == f"expected candela values (numbers), found {tokens[k]!r}; skipped it"
    assert str(skipped[-1]).startswith(f"bad.ies:{BAD_LINE + (n - 1) // per_line}:")
    np.testing.assert_allclose(d.values_stored, [[100.0, 70.7, 0.0]])


def test_bad_tokens_between_lamp_line_values_keep_each_values_position():
    # each _whole() check reports the position of its own value, skipped tokens not counted
    text = ("IESNA:LM-63-2002\n[TEST] x\nTILT=NONE\n1 junk 1000 1 3 what 1 1 2.4 0 0 0\n"
            "1 1 10\n0 45 90\n0\n100 70.7 0\n")
    d = parse_ies(text, source="f.ies", strict=False)
    assert [str(w) for w in d.warnings] == [
        "f.ies:4:3: expected values of the lamp line (lamps, lm/lamp, multiplier, nV, nH, type, "
        "units, width, length, height) (numbers), found 'junk'; skipped it",
        "f.ies:4:17: expected values of the lamp line (lamps, lm/lamp, multiplier, nV, nH, "
        "type, units, width, length, height) (numbers), found 'what'; skipped it",
        "f.ies:4:26: expected the units type (1 feet, 2 metres) as a whole number, found 2.4; "
        "rounded to 2",
    ]


def test_strict_mode_stops_at_the_first_of_20k_bad_tokens():
    text, _ = bad_tokens(20_000, 20_000)
    with pytest.raises(ParseError) as err:
        parse_ies(text, source="bad.ies")
    assert (err.value.line, err.value.column) == (BAD_LINE, 1)
    assert err.value.message == "expected candela values (numbers), found 'x000000000'"


def test_20k_bad_eulumdat_intensities_in_lenient_mode():
    n = 20_000
    head = ["ACME", "1", "1", "1", "0", "3", "0", "", "", "", "", "",
            "100", "0", "30", "80", "0", "0", "0", "0", "0", "100", "85", "1", "0",
            "1", "1", "LED", "2000", "3000K", "80", "20"] + ["0.5"] * 10 + ["0", "0 45 90"]
    bad = [f"n/a{i}" for i in range(n)]
    text = "\n".join(head + bad + ["300 200 0"])
    with deadline():
        d = parse_ldt(text, source="bad.ldt", strict=False)
    skipped = [w for w in d.warnings if "skipped it" in w.message]
    assert len(skipped) == n
    assert (skipped[0].line, skipped[-1].line) == (len(head) + 1, len(head) + n)
    assert skipped[-1].message.endswith(f"found {bad[-1]!r}; skipped it")
    np.testing.assert_allclose(d.values_stored, [[300.0, 200.0, 0.0]])


def test_20k_eulumdat_lamp_sets():
    n = 20_000
    head = ["ACME", "1", "1", "1", "0", "3", "0", "", "", "", "", "",
            "100", "0", "30", "80", "0", "0", "0", "0", "0", "100", "85", "1", "0", str(n)]
    sets = []
    for k in range(n):
        sets += [str(k + 1), f"LED {k}", str(1000 + k), "3000K", "80", "20"]
    text = "\n".join(head + sets + ["0.5"] * 10 + ["0", "0 45 90", "300 200 0"])
    with deadline():
        d = parse_ldt(text)
    lamps = d.meta.lamps
    assert len(lamps) == n
    assert (lamps[-1].count, lamps[-1].lamp_type, lamps[-1].flux_lm) == (n, f"LED {n - 1}",
                                                                         999.0 + n)


def test_long_whitespace_runs_in_the_version_and_tilt_lines():
    first = "IES" + " " * 200_000 + "x"  # not a version line: LM-63-1986, a label
    with deadline():
        d = parse_ies(first + "\n" + TAIL)
    assert (d.meta.version, d.meta.labels) == ("LM-63-1986", [first])
    # (the pattern alone: a 200 kB name would go on to the tilt-file lookup)
    spec = "NONE" + " " * 200_000 + "x"  # a tilt file name, not NONE
    with deadline():
        assert _TILT.match("  TILT = " + spec + "  ").group(1).strip() == spec


def test_a_long_non_number_is_found_quickly():
    token = "0" * 1_000_000 + "x"
    with deadline():
        assert parse_number(token) is None
        assert parse_number(token[:-1] + ".5e3") == float(token[:-1] + ".5e3")
        with pytest.raises(ParseError) as err:
            parse_ies(NUMBERS + token + " 70.7 0\n")
    assert (err.value.line, err.value.column) == (BAD_LINE, 1)


# -- writing ----------------------------------------------------------------------

def _with_keyword(value: str) -> Distribution:
    d = Distribution.from_arrays([0.0], [0.0, 45.0, 90.0], [[100.0, 70.7, 0.0]])
    d.meta.keywords["TEST"] = value
    d.meta.keyword_lines.append(("TEST", value))
    return d


@pytest.mark.parametrize("words", [True, False], ids=["words", "one-word"])
def test_8mb_keyword_written_as_lm63_2002_and_read_back(words):
    value = " ".join(f"w{i:07d}" for i in range(900_000)) if words else "x" * 8_000_000
    notes = []
    report = type("R", (), {"warn": lambda self, m: notes.append(m),
                            "note": lambda self, m: notes.append(m)})()
    with deadline():
        text = format_ies(_with_keyword(value), version="2002", report=report)
        back = parse_ies(text).meta.keywords["TEST"]
    lines = text.split("\r\n")
    assert lines[1].startswith("[TEST] ") and lines[2].startswith("[MORE] ")
    assert max(len(line) for line in lines) <= 254  # 256 with CR LF
    # broken at spaces (each dropped) or, for one long word, at the line length
    assert back.replace("\n", " " if words else "") == value
    assert back.count("\n") == len(back.splitlines()) - 1 == sum(
        line.startswith("[MORE]") for line in lines)
    assert any("[MORE] line(s)" in n for n in notes)


def test_8mb_keyword_written_as_lm63_2019_stays_on_one_line():
    value = " ".join(f"w{i:07d}" for i in range(900_000))
    with deadline():
        text = format_ies(_with_keyword(value), version="2019")
        back = parse_ies(text).meta.keywords["TEST"]
    assert back == value
    assert "[MORE]" not in text


def test_lenient_convert_keeps_every_read_warning_once(tmp_path):
    # the conversion report de-duplicated its notes with a list scan (quadratic)
    n = 60_000
    text, tokens = bad_tokens(n, 1000)
    src = tmp_path / "bad.ies"
    src.write_text(text)
    with deadline():
        report = convert(src, tmp_path / "out.ldt", strict=False, lossy="allow")
    read = [m for m in report.notes if m.startswith("read: ") and "skipped it" in m]
    assert len(read) == n
    assert read[-1] == f"read: expected candela values (numbers), found {tokens[-1]!r}; skipped it"
    report.note(read[0])  # a repeat is not added again
    assert len([m for m in report.notes if m.startswith("read: ")]) == n
