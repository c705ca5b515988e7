"""IES LM-63 reader: corpus, versions, symmetries, TILT, free format, errors, fuzzing."""

from __future__ import annotations

import random
import re

import numpy as np
import pytest

import luxkit
from luxkit.formats.ies import luminous_opening, parse_ies

from conftest import CORPUS, corpus_entries, corpus_params
from fuzzing import ies_mutations


def ies_text(h, v, cd, *, header="IESNA:LM-63-2002", keywords=None, tilt="NONE",
             lamps=1, lumens=1000.0, multiplier=1.0, ptype=1, units=2, dims=(0, 0, 0),
             bf=1.0, second=1.0, watts=10.0, sep=" ", eol="\n", per_line=None):
    """Format an IES file from arrays (a tiny independent writer for tests)."""
    cd = np.asarray(cd, dtype=float).reshape(len(h), len(v))
    lines = [header] if header else []
    for k, val in (keywords if keywords is not None else {"TEST": "t1", "MANUFAC": "ACME"}).items():
        lines.append(f"[{k}] {val}")
    lines.append(f"TILT={tilt}")
    lines.append(sep.join(str(x) for x in
                          [lamps, lumens, multiplier, len(v), len(h), ptype, units, *dims]))
    lines.append(sep.join(str(x) for x in [bf, second, watts]))

    def emit(values):
        values = [repr(float(x)) for x in values]
        if per_line:
            for i in range(0, len(values), per_line):
                lines.append(sep.join(values[i:i + per_line]))
        else:
            lines.append(sep.join(values))

    emit(v)
    emit(h)
    for row in cd:
        emit(row)
    return eol.join(lines) + eol


G = np.array([0.0, 30.0, 60.0, 90.0])


def table(h, v, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(10, 100, size=(len(h), len(v)))


# -- corpus --------------------------------------------------------------------

@pytest.mark.parametrize("path", corpus_params(fmt="ies"))
def test_corpus_file_reads_strictly(path):
    d = luxkit.read(path)
    row = next(r for r in corpus_entries() if CORPUS / r["file"] == path)
    assert d.meta.format == "ies"
    assert len(d.v_stored_deg) == int(row["n_vertical"])
    assert len(d.h_stored_deg) == int(row["n_horizontal"])
    assert d.photometric_type == row["photometric_type"][3]
    declared = float(row["declared_lumens"])
    if declared > 0:
        assert d.lamp_flux_lm == pytest.approx(declared * d.meta.lamps[0].count
                                               if d.meta.lamps[0].count > 0 else declared)
    else:
        assert d.is_absolute
    assert np.isfinite(d.intensity_cd).all()
    assert d.intensity_cd.min() >= 0
    # the expanded grid covers the whole sphere
    lo, hi = (0.0, 360.0) if d.photometric_type == "C" else (-180.0, 180.0)
    assert d.h_deg[0] == lo and d.h_deg[-1] == hi
    tilt = row["tilt"]
    assert (d.meta.tilt is None) == (tilt == "NONE")


@pytest.mark.parametrize("path", corpus_params(broken=True, fmt="ies"))
def test_broken_corpus_file_names_the_line(path):
    with pytest.raises(luxkit.ParseError) as info:
        luxkit.read(path)
    err = info.value
    assert err.line > 0 and err.column > 0
    assert str(err).startswith(f"{path}:{err.line}:{err.column}: expected ")
    assert "found" in err.message
    assert err.line_text == path.read_text().splitlines()[err.line - 1]
    lenient = luxkit.read(path, strict=False)
    assert any(w.line == err.line for w in lenient.warnings)
    assert np.isfinite(lenient.intensity_cd).all()


def test_format_error_file_names_the_garbage_line():
    path = CORPUS / "mdl-sdk/test_file_format_error.ies"
    if not path.is_file():
        pytest.skip("corpus not present")
    with pytest.raises(luxkit.ParseError) as info:
        luxkit.read(path)
    assert info.value.line_text.strip() == "file format error"
    assert "found 'file'" in info.value.message
    d = luxkit.read(path, strict=False)
    skipped = [w for w in d.warnings if "skipped it" in w.message]
    assert [(w.line, w.column) for w in skipped] == [(3, 1), (3, 6), (3, 13)]
    # the rest of the file reads as if the garbage line were not there
    assert d.values_stored.shape == (5, 2) and d.values_stored[0, 0] == pytest.approx(0.1)


# -- versions and headers ------------------------------------------------------

@pytest.mark.parametrize("header,version", [
    ("IESNA91", "LM-63-1991"),
    ("IESNA:LM-63-1995", "LM-63-1995"),
    ("IESNA:LM-63-2002", "LM-63-2002"),
    ("IES:LM-63-2019", "LM-63-2019"),
    ("IESNA: LM-63-2002", "LM-63-2002"),
    ("  iesna:lm-63-2002  ", "LM-63-2002"),
    ("IESNA95", "LM-63-1995"),
])
def test_version_headers(header, version):
    d = parse_ies(ies_text([0.0], G, [[4, 3, 2, 1]], header=header))
    assert d.meta.version == version


def test_1986_file_without_header_keeps_labels():
    text = ies_text([0.0], G, [[4, 3, 2, 1]], header="", keywords={})
    text = "ACME LIGHTING\nMODEL 123 DOWNLIGHT\n" + text
    d = parse_ies(text)
    assert d.meta.version == "LM-63-1986"
    assert d.meta.labels == ["ACME LIGHTING", "MODEL 123 DOWNLIGHT"]
    assert d.meta.keywords == {}


def test_keywords_more_and_repeats():
    kw_text = ("IESNA:LM-63-2002\n[TEST] 123\n[MANUFAC] ACME\n[OTHER] first\n[MORE] second\n"
               "[OTHER] again\n[_USERKEY] mine\n")
    body = ies_text([0.0], G, [[4, 3, 2, 1]], header="", keywords={})
    d = parse_ies(kw_text + body)
    assert d.meta.keywords["TEST"] == "123"
    assert d.meta.keywords["OTHER"] == "first\nsecond\nagain"
    assert d.meta.keywords["_USERKEY"] == "mine"
    assert ("OTHER", "first\nsecond") in d.meta.keyword_lines


def test_more_before_any_keyword_is_an_error_in_strict_mode():
    text = "IESNA:LM-63-2002\n[MORE] orphan\n" + ies_text([0.0], G, [[1, 1, 1, 1]], header="",
                                                          keywords={})
    with pytest.raises(luxkit.ParseError) as info:
        parse_ies(text)
    assert info.value.line == 2
    d = parse_ies(text, strict=False)
    assert any("[MORE]" in str(w) for w in d.warnings)


# -- scaling fields --------------------------------------------------------------

def test_2019_file_generation_type_is_never_a_factor():
    d = parse_ies(ies_text([0.0], G, [[100, 80, 50, 0]], header="IES:LM-63-2019",
                           second=1.111, bf=0.9, multiplier=2.0))
    assert d.meta.file_generation_type == pytest.approx(1.111)
    assert float(d.intensity(0, 0)) == pytest.approx(100 * 2.0 * 0.9)


def test_1991_ballast_lamp_factor_applies():
    d = parse_ies(ies_text([0.0], G, [[100, 80, 50, 0]], header="IESNA91", second=0.95, bf=0.9))
    assert d.meta.ballast_lamp_factor == pytest.approx(0.95)
    assert float(d.intensity(0, 0)) == pytest.approx(100 * 0.9 * 0.95)
    assert float(d.with_ballast(False).intensity(0, 0)) == pytest.approx(100)


def test_2002_future_use_value_is_ignored_with_a_warning():
    d = parse_ies(ies_text([0.0], G, [[100, 80, 50, 0]], second=0.5))
    assert float(d.intensity(0, 0)) == pytest.approx(100)
    assert any("future use" in str(w) for w in d.warnings)


def test_absolute_and_relative_photometry():
    rel = parse_ies(ies_text([0.0], G, [[1, 1, 1, 1]], lamps=2, lumens=1500))
    assert rel.lamp_flux_lm == 3000 and not rel.is_absolute
    ab = parse_ies(ies_text([0.0], G, [[1, 1, 1, 1]], lumens=-1))
    assert ab.lamp_flux_lm is None and ab.is_absolute


def test_feet_become_metres():
    d = parse_ies(ies_text([0.0], G, [[1, 1, 1, 1]], units=1, dims=(2.0, 4.0, 0.0)))
    assert d.meta.opening.shape == "rectangular"
    assert d.meta.opening.width_m == pytest.approx(2 * 0.3048)
    assert d.meta.opening.length_m == pytest.approx(4 * 0.3048)


@pytest.mark.parametrize("w,l,h,year,shape", [
    (0, 0, 0, "2002", "point"),
    (0.3, 0.6, 0, "2002", "rectangular"),
    (0.3, 0.6, 0.1, "2002", "box"),
    (-0.2, -0.2, 0, "2002", "circular"),
    (-0.2, -0.3, 0, "2002", "ellipse"),
    (-0.2, -0.2, 0.4, "2002", "vertical cylinder"),
    (-0.2, -0.2, -0.2, "2019", "sphere"),
    (-0.2, 1.2, -0.2, "2002", "horizontal cylinder along x"),
    (1.2, -0.2, -0.2, "2002", "horizontal cylinder along y"),
    (-0.2, 0, -0.2, "2002", "vertical circle facing x"),
    (-0.1, 0, 0, "1991", "circular"),
    (-0.1, 0, 0.3, "1986", "vertical cylinder"),
    (-0.1, 0, -0.1, "1995", "sphere"),
])
def test_luminous_opening_signs(w, l, h, year, shape):
    op = luminous_opening(w, l, h, year)
    assert op.shape == shape
    assert min(op.length_m, op.width_m, op.height_m) >= 0


# -- symmetries: the expansion reproduces stored values and their mirrors ----------

@pytest.mark.parametrize("h,mirrors", [
    ([0.0], lambda c: [c, 90.0, 180.0, 270.0, 33.0]),
    ([0.0, 30.0, 90.0], lambda c: [c, 180 - c, 180 + c, (360 - c) % 360]),
    ([0.0, 45.0, 100.0, 180.0], lambda c: [c, (360 - c) % 360]),
    ([180.0, 200.0, 300.0, 360.0], lambda c: [c % 360, (360 - c) % 360]),
    ([90.0, 120.0, 200.0, 270.0], lambda c: [c, (180 - c) % 360]),
    ([0.0, 100.0, 200.0, 300.0], lambda c: [c]),
    ([0.0, 90.0, 180.0, 270.0, 360.0], lambda c: [c % 360]),
])
def test_expansion_reproduces_stored_values_and_mirrors(h, mirrors):
    h = np.array(h)
    v = np.array([0.0, 20.0, 50.0, 90.0])
    cd = table(h, v)
    cd[:, 0] = 77.0  # consistent nadir
    if h[0] == 0 and h[-1] == 360:
        cd[-1] = cd[0]  # C360 is C0
    d = parse_ies(ies_text(h, v, cd))
    for i, c in enumerate(h):
        for m in mirrors(c):
            got = d.intensity(np.full(len(v), m), v)
            np.testing.assert_allclose(got, cd[i], rtol=1e-12, err_msg=f"C{c} mirrored to C{m}")
            if d.symmetry == "rotational":
                continue  # two planes, 0 and 360, carry the whole distribution
            # the expanded grid holds the value at the mirror angle too
            k = np.flatnonzero(np.isclose(d.h_deg, m))
            assert k.size, f"mirror angle {m} missing from the expanded grid"
            np.testing.assert_allclose(d.grid[k[0], :len(v)], cd[i], rtol=1e-12)


def test_legacy_90_270_is_mirrored_not_shifted():
    h = np.array([90.0, 180.0, 270.0])
    cd = np.array([[5, 5, 5, 5], [7, 7, 7, 7], [9, 9, 9, 9.0]])
    d = parse_ies(ies_text(h, G, cd))
    assert d.symmetry == "bilateral-c90"
    assert float(d.intensity(0.0, 30.0)) == pytest.approx(7.0)   # mirror of C180
    assert float(d.intensity(270.0, 30.0)) == pytest.approx(9.0)


def test_upper_and_lower_hemisphere_only():
    down = parse_ies(ies_text([0.0], G, [[40, 30, 20, 10]]))
    assert float(down.intensity(0, 90)) == pytest.approx(10)
    assert float(down.intensity(0, 91)) == 0.0 and float(down.intensity(0, 180)) == 0.0
    up = parse_ies(ies_text([0.0], [90.0, 120.0, 180.0], [[10, 20, 30]]))
    assert float(up.intensity(0, 45)) == 0.0
    assert float(up.intensity(0, 150)) == pytest.approx(25)


def test_interpolation_is_periodic_across_360_and_single_valued_at_poles():
    h = np.array([0.0, 90.0, 180.0, 270.0])
    cd = np.array([[10, 0, 0, 0], [20, 4, 0, 0], [30, 0, 0, 0], [40, 8, 0, 0.0]])
    d = parse_ies(ies_text(h, G, cd))
    # halfway between C270 (8) and C360 = C0 (0)
    assert float(d.intensity(315.0, 30.0)) == pytest.approx(4.0)
    assert float(d.intensity(-45.0, 30.0)) == pytest.approx(4.0)
    pole = d.intensity(np.array([0.0, 90.0, 200.0]), 0.0)
    assert np.ptp(pole) == 0.0 and pole[0] == pytest.approx(25.0)


def test_c0_and_c360_differing_is_warned_and_averaged():
    h = np.array([0.0, 180.0, 360.0])
    cd = np.array([[10, 10, 10, 10], [20, 20, 20, 20], [14, 14, 14, 14.0]])
    d = parse_ies(ies_text(h, G, cd))
    assert any("C360" in str(w) for w in d.warnings)
    assert float(d.intensity(0.0, 30.0)) == pytest.approx(12.0)
    assert float(d.intensity(359.999999, 30.0)) == pytest.approx(12.0, abs=1e-4)


def test_type_b_lateral_symmetry_and_directions():
    h = np.array([0.0, 30.0, 90.0])
    v = np.array([-90.0, -45.0, 0.0, 45.0, 90.0])
    cd = table(h, v, seed=3)
    cd[:, 0], cd[:, -1] = 5.0, 6.0  # V = -90 and +90 are poles (the -x and +x directions)
    d = parse_ies(ies_text(h, v, cd, ptype=2))
    assert d.photometric_type == "B" and d.symmetry == "lateral"
    np.testing.assert_allclose(d.intensity_native(-30.0, v), cd[1])
    np.testing.assert_allclose(d.intensity_native(30.0, v), cd[1])
    # H = V = 0 is nadir: the C-gamma lookup at gamma 0 gives the same value
    assert float(d.intensity(0.0, 0.0)) == pytest.approx(cd[0, 2])
    # H = 0, V = 45 lies in the C0 plane at gamma 45
    assert float(d.intensity(0.0, 45.0)) == pytest.approx(cd[0, 3])


def test_type_a_photometric_zero_is_plus_x():
    h = np.array([-90.0, 0.0, 90.0])
    v = np.array([-90.0, 0.0, 90.0])
    cd = np.array([[1, 2, 3], [4, 5, 6], [7, 8, 9.0]])
    d = parse_ies(ies_text(h, v, cd, ptype=3))
    assert d.photometric_type == "A"
    assert float(d.intensity_at([1.0, 0.0, 0.0])) == pytest.approx(5.0)
    assert float(d.intensity_at([0.0, 1.0, 0.0])) == pytest.approx(8.0)   # H = +90


# -- TILT ------------------------------------------------------------------------

TILT_BLOCK = "1\n3\n0 45 90\n1.0 0.8 0.5\n"


def test_tilt_include():
    text = ies_text([0.0], G, [[1, 1, 1, 1]], tilt="INCLUDE").replace(
        "TILT=INCLUDE\n", "TILT=INCLUDE\n" + TILT_BLOCK)
    d = parse_ies(text)
    assert d.meta.tilt.geometry == 1
    np.testing.assert_allclose(d.meta.tilt.angles_deg, [0, 45, 90])
    assert float(d.meta.tilt.factor(67.5)) == pytest.approx(0.65)


def test_tilt_file_next_to_the_ies_file(tmp_path):
    (tmp_path / "lamp.tlt").write_text(TILT_BLOCK)
    path = tmp_path / "lum.ies"
    path.write_text(ies_text([0.0], G, [[1, 1, 1, 1]], tilt="lamp.tlt"))
    d = luxkit.read(path)
    assert d.meta.tilt is not None and d.meta.tilt_spec == "lamp.tlt"
    assert float(d.meta.tilt.factor(90)) == pytest.approx(0.5)


def test_missing_tilt_file_is_a_clear_error(tmp_path):
    path = tmp_path / "lum.ies"
    path.write_text(ies_text([0.0], G, [[1, 1, 1, 1]], tilt="missing.tlt"))
    with pytest.raises(luxkit.ParseError) as info:
        luxkit.read(path)
    assert "missing.tlt" in info.value.message and info.value.line == 4
    d = luxkit.read(path, strict=False)
    assert d.meta.tilt is None and any("missing.tlt" in str(w) for w in d.warnings)


# -- free format, line ends, encodings --------------------------------------------

@pytest.mark.parametrize("eol", ["\n", "\r\n", "\r"])
@pytest.mark.parametrize("sep", [" ", ",", ", ", "\t", "  "])
def test_separators_and_line_ends(eol, sep):
    h = np.array([0.0, 45.0, 90.0])
    cd = table(h, G, seed=1)
    d = parse_ies(ies_text(h, G, cd, sep=sep, eol=eol, per_line=3))
    np.testing.assert_array_equal(d.values_stored, cd)


def test_mixed_line_ends_and_wrapping_anywhere():
    h = np.array([0.0, 90.0])
    cd = table(h, G, seed=2)
    text = ies_text(h, G, cd, per_line=1)
    lines = text.split("\n")
    text = "".join(line + ("\r\n" if i % 3 == 0 else "\r" if i % 3 == 1 else "\n")
                   for i, line in enumerate(lines))
    d = parse_ies(text)
    np.testing.assert_array_equal(d.values_stored, cd)


def test_number_forms_bom_ctrl_z_and_end():
    text = ("\ufeffIESNA:LM-63-2002\n[TEST] x\nTILT=NONE\n1 1000. 1 3 1 1 2 0 0 0\n1 1 10\n"
            "0 45. 90\n.0\n2228. .5 1E+01\nEND\n\x1agarbage")
    d = parse_ies(text)
    np.testing.assert_array_equal(d.values_stored, [[2228.0, 0.5, 10.0]])
    assert d.warnings == ()


def test_cp1252_bytes_decode(tmp_path):
    text = ies_text([0.0], G, [[1, 1, 1, 1]], keywords={"TEST": "x", "MANUFAC": "Lumière ÄÖ"})
    path = tmp_path / "latin.ies"
    path.write_bytes(text.encode("cp1252"))
    d = luxkit.read(path)
    assert d.meta.keywords["MANUFAC"] == "Lumière ÄÖ"
    assert d.meta.encoding == "cp1252"


# -- errors -------------------------------------------------------------------------

def test_truncated_file_says_how_many_were_found():
    text = ies_text([0.0, 90.0], G, table([0, 90], G))
    cut = text[: text.rindex(" ")]
    with pytest.raises(luxkit.ParseError) as info:
        parse_ies(cut, source="cut.ies")
    assert "expected 8 candela values, found 7" in info.value.message
    assert str(info.value).startswith("cut.ies:")


def test_bad_token_position():
    text = ies_text([0.0], G, [[1, 2, 3, 4]]).replace("3.0", "x3", 1)
    with pytest.raises(luxkit.ParseError) as info:
        parse_ies(text, source="bad.ies")
    lines = text.split("\n")
    assert lines[info.value.line - 1][info.value.column - 1:].startswith("x3")
    assert "found 'x3'" in info.value.message


def test_missing_tilt_line():
    with pytest.raises(luxkit.ParseError) as info:
        parse_ies("IESNA:LM-63-2002\n[TEST] x\n1 2 3\n")
    assert "TILT=" in info.value.message


@pytest.mark.parametrize("field,value,expected", [
    (3, "0", "number of vertical angles"),
    (5, "7", "photometric type"),
    (6, "3", "units type"),
])
def test_bad_counts_and_codes(field, value, expected):
    text = ies_text([0.0], G, [[1, 2, 3, 4]])
    lines = text.split("\n")
    i = next(k for k, line in enumerate(lines) if line.startswith("TILT")) + 1
    parts = lines[i].split()
    parts[field] = value
    lines[i] = " ".join(parts)
    with pytest.raises(luxkit.ParseError) as info:
        parse_ies("\n".join(lines))
    assert expected in info.value.message


def test_decreasing_angles_strict_error_lenient_sorted():
    v = np.array([0.0, 60.0, 30.0, 90.0])
    text = ies_text([0.0], v, [[1, 2, 3, 4]])
    with pytest.raises(luxkit.ParseError):
        parse_ies(text)
    d = parse_ies(text, strict=False)
    np.testing.assert_array_equal(d.v_stored_deg, [0, 30, 60, 90])
    np.testing.assert_array_equal(d.values_stored, [[1, 3, 2, 4]])
    assert d.warnings


def test_parse_error_pickles():
    import pickle

    try:
        parse_ies("IESNA:LM-63-2002\n", source="p.ies")
    except luxkit.ParseError as err:
        again = pickle.loads(pickle.dumps(err))
        assert str(again) == str(err)
        assert isinstance(again, ValueError)


# -- fuzzing: nothing but ParseError, never a hang ------------------------------------



def test_fuzzed_corpus_files_raise_only_parse_errors():
    rng = random.Random(1234)
    files = [p for p in sorted(CORPUS.glob("*/*")) if p.suffix.lower() == ".ies"
             and p.stat().st_size < 60_000]
    if not files:
        pytest.skip("corpus not present")
    count = 0
    for path in files:
        text = path.read_text(encoding="latin-1")
        for mutated in ies_mutations(text, rng, 25):
            for strict in (True, False):
                try:
                    d = parse_ies(mutated, strict=strict)
                    assert np.isfinite(d.intensity_cd).all()
                except luxkit.ParseError:
                    pass
                count += 1
    assert count > 500


def test_hypothesis_random_text_raises_only_parse_errors():
    pytest.importorskip("hypothesis")
    from hypothesis import given, settings
    from hypothesis import strategies as st

    base = ies_text([0.0, 90.0], G, table([0, 90], G))

    @settings(max_examples=150, deadline=None)
    @given(st.integers(0, len(base)), st.text(max_size=12))
    def check(pos, insert):
        text = base[:pos] + insert + base[pos:]
        try:
            parse_ies(text, strict=False)
        except luxkit.ParseError:
            pass

    check()


# -- audit: version lines, positions of line-10/11 errors, irregular sets -------------------

@pytest.mark.parametrize("header,version", [
    ("LM-63-2002", "LM-63-2002"),
    ("lm-63-1995", "LM-63-1995"),
    ("ANSI/IES LM-63-2019", "LM-63-2019"),
    ("IESNA:LM-63-2002 Standard", "LM-63-2002"),
    ("IES:LM-63-2019-ANSI", "LM-63-2019"),
])
def test_loose_version_lines_are_read_as_their_version_with_a_warning(header, version):
    # read as LM-63-1986 these would apply line 11's second value as a ballast-lamp factor
    # (in 2019 the file-generation type 1.11100: +11 %)
    text = ies_text([0.0], G, [[4, 3, 2, 1]], header=header, bf=0.9, second=1.111)
    d = parse_ies(text)
    assert d.meta.version == version
    assert d.operating_factor == pytest.approx(0.9)
    assert float(d.intensity(0.0, 30.0)) == pytest.approx(3 * 0.9)
    assert d.meta.labels == [] and d.meta.keywords["TEST"] == "t1"
    assert any(w.line == 1 and "version line" in w.message for w in d.warnings)


def test_exact_version_lines_give_no_version_warning():
    for header in ("IESNA:LM-63-2002", "IESNA: LM-63-2002", "IES:LM-63-2019", "IESNA91"):
        d = parse_ies(ies_text([0.0], G, [[4, 3, 2, 1]], header=header))
        assert not any("version line" in w.message for w in d.warnings)


def test_a_1991_ballast_lamp_factor_of_zero_is_not_repaired_silently():
    text = ies_text([0.0], G, [[4, 3, 2, 1]], header="IESNA91", bf=0.9, second=0.0)
    with pytest.raises(luxkit.ParseError) as info:
        parse_ies(text)
    err = info.value
    assert "ballast-lamp" in err.message and "found 0" in err.message
    assert err.line_text == "0.9 0.0 10.0" and err.column == 5
    d = parse_ies(text, strict=False)
    assert d.operating_factor == pytest.approx(0.9)
    assert any("ballast-lamp" in w.message and "used 1" in w.message for w in d.warnings)


@pytest.mark.parametrize("field, kwargs, line_text, token", [
    ("candela multiplier", dict(multiplier=0), "1 1000.0 0 4 1 1 2 0 0 0", 2),
    ("ballast factor", dict(bf=-1), "-1 1.0 10.0", 0),
    ("photometric type", dict(ptype=4), "1 1000.0 1.0 4 1 4 2 0 0 0", 5),
    ("units type", dict(units=7), "1 1000.0 1.0 4 1 1 7 0 0 0", 6),
])
def test_line_10_and_11_errors_point_at_the_value(field, kwargs, line_text, token):
    text = ies_text([0.0], G, [[4, 3, 2, 1]], **kwargs)
    with pytest.raises(luxkit.ParseError) as info:
        parse_ies(text)
    err = info.value
    assert field in err.message
    # the line shown is the one holding the value, and the column is the value's
    column = [m.start() + 1 for m in re.finditer(r"\S+", line_text)][token]
    assert err.line_text == line_text and err.column == column
    assert text.splitlines()[err.line - 1] == line_text


def test_lenient_irregular_full_set_is_periodic_across_the_seam():
    # C 10..280 is not a legal set; lenient mode reads it "periodic across 0/360": the
    # direction C0 (= C360) lies between the planes C280 and C370 (= C10)
    h = [10.0, 100.0, 190.0, 280.0]
    text = ies_text(h, [0.0, 90.0], [[100, 0], [200, 0], [300, 0], [400, 0]])
    d = parse_ies(text, strict=False)
    assert any("periodic" in w.message for w in d.warnings)
    for c in (0.0, 5.0, 355.0, 360.0):
        t = (np.mod(c - 280.0, 360.0)) / 90.0
        expected = (1 - t) * 400 + t * 100
        assert float(d.intensity(c, 45.0)) == pytest.approx(expected / 2)
