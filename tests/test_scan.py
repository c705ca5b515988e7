"""The compiled number scanner (luxkit.formats._scan) and the reader with and without it.

The scanner is checked token by token against the grammar of parse_number and
float() (bit for bit, signed zeros included); the reader is checked on every
corpus and sample file, and on mutated files, to give the same nodes, metadata,
warnings and errors with the scanner (numba loaded) as with numpy.
"""

from __future__ import annotations

import math
import random
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import luxkit
from luxkit.formats import _scan
from luxkit.formats._tokens import parse_number

from conftest import SAMPLES, corpus_params
from fuzzing import ies_mutations, ldt_mutation

numba = pytest.importorskip("numba")  # the scanner is for processes that have numba loaded

_SEPARATORS = re.compile(rb"[\t\n\x0b\x0c\r\x1c-\x1f ,]+")
_SEPARATORS_COMMA_DECIMAL = re.compile(rb"[\t\n\x0b\x0c\r\x1c-\x1f ]+")


def reference(block: bytes, decimal_comma: bool) -> tuple[list[float], int]:
    """What the scanner must give, from parse_number token by token."""
    pattern = _SEPARATORS_COMMA_DECIMAL if decimal_comma else _SEPARATORS
    values: list[float] = []
    # tokens: maximal runs of non-separators
    cuts = [(m.start(), m.end()) for m in pattern.finditer(block)]
    starts = [0] + [e for _, e in cuts]
    stops = [s for s, _ in cuts] + [len(block)]
    for a, b in zip(starts, stops):
        if a == b:
            continue
        token = block[a:b].decode("latin-1")
        value = parse_number(token.replace(",", ".") if decimal_comma else token)
        if value is None:
            return values, a
        values.append(value)
    return values, len(block)


def same_floats(got: np.ndarray, want: list[float]) -> bool:
    return len(got) == len(want) and all(
        math.copysign(1.0, g) == math.copysign(1.0, w) and (g == w)
        for g, w in zip(got.tolist(), want))


EDGE_TOKENS = [
    "2228.", ".5", "-.5", "+.5", "+0", "-0", "-0.0", "0", "007", "1e999", "-1e999", "1e-999",
    "1E+03", "1e22", "1e23", "1e-22", "1e-23", "4.9e-324", "2.2250738585072014e-308",
    "0.1234567890123456789", "9007199254740992", "9007199254740993", "9007199254740995",
    "123456789012345678901234567890", "0.000000000000000000000000001", "1_0", "nan", "inf",
    "5e", "e5", ".", "-", "+", "1.2.3", "1..2", "--1", "+-1", "1e+", "1e-5.5", "5.e3", ".e3",
    "1,5", ",5", "1,", "0x10", "1e0005", "1e100000", "99999999999999999999e-20", "12a",
    "\x00", "1\x002", "3.14159265358979323846", "0.1", "0.2", "0.3", "123.456e-7",
    # more than 2**53 in the digits: m / 10**k of the rounded m is one rounding too many
    "7765.6932377469143", "0.0000011190076616912537", "18235103037.151806", "730838445913.76900",
]


@pytest.mark.parametrize("decimal_comma", [False, True])
def test_scanner_matches_parse_number_on_edge_tokens(decimal_comma):
    for token in EDGE_TOKENS:
        for block in (token, f"1 {token} 2", f"{token}\n", f"  {token}  7  "):
            data = block.encode("latin-1")
            values, tail = _scan.leading_numbers(data, decimal_comma)
            want, want_tail = reference(data, decimal_comma)
            assert same_floats(values, want) and tail == want_tail, (block, values, tail,
                                                                    want, want_tail)


_TOKEN = st.one_of(
    st.text(alphabet="0123456789.+-eE,_x ", min_size=1, max_size=8),
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
    st.floats(allow_nan=False, allow_infinity=False, width=32).map(lambda x: f"{x:.6g}"),
    st.integers(-10 ** 20, 10 ** 20).map(str),
    st.decimals(allow_nan=False, allow_infinity=False, places=8).map(str),
)
_GAP = st.sampled_from([" ", "  ", "\n", "\r\n", "\t", ", ", ",", "\x0c", "\x1e"])


@settings(max_examples=400, deadline=None)
@given(st.lists(st.tuples(_TOKEN, _GAP), max_size=20), st.booleans())
def test_scanner_matches_parse_number_on_random_streams(parts, decimal_comma):
    data = "".join(t + g for t, g in parts).encode("ascii")
    values, tail = _scan.leading_numbers(data, decimal_comma)
    want, want_tail = reference(data, decimal_comma)
    assert same_floats(values, want) and tail == want_tail


@pytest.mark.parametrize("batch", [1, 3, 4096])
def test_scanner_resumes_when_it_has_handed_back_a_batch_of_tokens(batch, monkeypatch):
    """Tokens past the exact fast path come back to numpy in batches of _SLOW_BATCH; the scan
    resumes after each batch, and a non-finite token in a later batch still ends the numbers."""
    monkeypatch.setattr(_scan, "_SLOW_BATCH", batch)
    long = ["%.17g" % (1 / k) for k in range(3, 40)]  # 17 significant digits: handed back
    tokens = [t for pair in zip(long, map(str, range(len(long)))) for t in pair]
    for stream in (tokens, tokens[:50] + ["1e999"] + tokens[50:]):
        data = " ".join(stream).encode()
        for decimal_comma in (False, True):
            values, tail = _scan.leading_numbers(data, decimal_comma)
            want, want_tail = reference(data, decimal_comma)
            assert same_floats(values, want) and tail == want_tail


def test_scanner_reads_a_large_stream_like_numpy():
    rng = np.random.default_rng(5)
    x = rng.uniform(-1e5, 1e5, 200_000)
    text = " ".join(f"{v:.{k}f}" for v, k in zip(x, rng.integers(0, 9, x.size)))
    values, tail = _scan.leading_numbers(text.encode(), False)
    want = np.array(text.split(), dtype=float)
    assert tail == len(text) and np.array_equal(values.view(np.int64), want.view(np.int64))


# -- the reader with and without the scanner -------------------------------------------

def outcome(read, monkeypatch, loaded: bool):
    """What reading gives with the scanner on or off: nodes, metadata and warnings, or
    the error text."""
    monkeypatch.setattr(_scan, "kernel_wanted", lambda n_bytes: loaded)
    try:
        d = read()
    except luxkit.LuxkitError as exc:
        return ("error", type(exc).__name__, str(exc))
    return ("ok", d.photometric_type, d.symmetry, d.h_stored_deg.tobytes(),
            d.v_stored_deg.tobytes(), d.values_stored.tobytes(), d.candela_factor,
            d.operating_factor, d.scale, repr(d.meta), [str(w) for w in d.warnings])


def _files():
    params = corpus_params(broken=None)
    samples = sorted(p for p in SAMPLES.glob("*") if p.suffix.lower() in (".ies", ".ldt"))
    return params + [pytest.param(p, id=f"samples/{p.name}") for p in samples]


@pytest.mark.parametrize("path", _files())
@pytest.mark.parametrize("strict", [True, False])
def test_reader_gives_the_same_with_and_without_the_scanner(path, strict, monkeypatch):
    if path.suffix.lower() not in (".ies", ".ldt"):
        pytest.skip("not a text format")
    read = lambda: luxkit.read(path, strict=strict)  # noqa: E731
    with_scanner = outcome(read, monkeypatch, True)
    assert with_scanner == outcome(read, monkeypatch, False)


@pytest.mark.parametrize("name", ["downlight.ies", "office.ldt", "streetlight.ies"])
def test_mutated_files_read_the_same_with_and_without_the_scanner(name, monkeypatch):
    path = SAMPLES / name
    text = path.read_text(encoding="utf-8", errors="replace")
    rng = random.Random(11)
    if path.suffix == ".ies":
        texts = list(ies_mutations(text, rng, 150))
    else:
        texts = [ldt_mutation(rng, text) for _ in range(150)]
    for strict in (True, False):
        for t in texts:
            read = lambda: luxkit.parse(t, strict=strict, format=path.suffix[1:])  # noqa: E731
            assert outcome(read, monkeypatch, True) == outcome(read, monkeypatch, False), t


@pytest.mark.parametrize("name", ["downlight.ies", "office.ldt", "streetlight.ies"])
def test_lines_found_on_demand_give_the_same_reading_as_lines_split_at_once(name, monkeypatch):
    """Large texts keep their lines as _tokens.Lines (offsets found on demand); every
    mutated sample (CRLF and CR line ends too) reads the same, errors and warnings
    included, whichever way its lines are held."""
    from luxkit.formats import _tokens

    text = (SAMPLES / name).read_text(encoding="utf-8", errors="replace")
    rng = random.Random(5)
    texts = list(ies_mutations(text, rng, 100)) if name.endswith(".ies") else \
        [ldt_mutation(rng, text) for _ in range(100)]
    texts += [t.replace("\n", "\r\n") for t in texts[:30]] + [t.replace("\n", "\r")
                                                             for t in texts[30:50]]
    for t in texts:
        for strict in (True, False):
            read = lambda: luxkit.parse(t, strict=strict, format=name[-3:])  # noqa: E731
            monkeypatch.setattr(_tokens, "_EAGER_LINES_CHARS", 0)
            lazy = outcome(read, monkeypatch, False)
            monkeypatch.setattr(_tokens, "_EAGER_LINES_CHARS", 10 ** 9)
            assert lazy == outcome(read, monkeypatch, False), t


# -- the scanner loaded without the caller asking --------------------------------------

def _read_in_child(setup: str, env: dict | None = None) -> str:
    """Run a child that reads every sample file twice after ``setup``; it prints whether numba
    got imported and whether the kernel was used."""
    import os
    import subprocess
    import sys

    code = ("import sys, pathlib, luxkit\n"
            "from luxkit.formats import _scan\n" + setup + "\n"
            f"files = sorted(p for p in pathlib.Path({str(SAMPLES)!r}).iterdir() "
            "if p.suffix in ('.ies', '.ldt'))\n"
            "for _ in range(2):\n"
            "    for p in files:\n"
            "        luxkit.read(p)\n"
            "print('numba' in sys.modules, _scan._KERNEL is not None)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, **(env or {})}, check=True)
    return out.stdout.strip()


def test_a_loop_over_files_loads_the_scanner_once_it_has_read_enough():
    """Past AUTO_LOAD_BYTES of number blocks read with numpy, the process imports numba and
    scans with the kernel; below it, numba stays out (a single ``luxkit info``)."""
    # (the kernel compiled or not: the other tests of this file have compiled it)
    assert _read_in_child("_scan.AUTO_LOAD_BYTES = _scan.AUTO_COMPILE_BYTES = 2000") == \
        "True True"
    assert _read_in_child("_scan.AUTO_LOAD_BYTES = 10 ** 12") == "False False"


def test_an_uncompiled_scanner_waits_for_more_reading(tmp_path):
    """With no compiled kernel in the cache (an empty LUXKIT_CACHE_DIR) the threshold is
    AUTO_COMPILE_BYTES: compiling (10-20 s) pays only for a much longer run."""
    setup = "_scan.AUTO_LOAD_BYTES = 2000; _scan.AUTO_COMPILE_BYTES = 10 ** 12"
    assert _read_in_child(setup, {"LUXKIT_CACHE_DIR": str(tmp_path)}) == "False False"
