"""Tests of the EULUMDAT reader (luxkit.formats.eulumdat)."""

from __future__ import annotations

import random
import re

import numpy as np
import pytest

from luxkit.errors import InputError, ParseError
from luxkit.formats import read
from luxkit.formats._tokens import decode
from luxkit.formats.eulumdat import parse_ldt

from conftest import CORPUS, corpus_entries, corpus_params
from fuzzing import ldt_mutation


# ---------------------------------------------------------------------------
# a tiny LDT writer for hand-made test files
# ---------------------------------------------------------------------------

def make_ldt(isym, c_all, gamma, values, *, lamps=((1, "LED", 2000.0, "3000K", "80", 20.0),),
             layout="set-major", ityp=1, dc=None, dg=None, cfli=1.0, texts=None,
             dims=(600, 0, 80), area=(500, 0), heights=(0, 0, 0, 0), dff=100, lorl=85,
             tilt=0, ratios=None, decimal_comma=False, newline="\n", bom=False,
             trailer=""):
    """The text of an LDT file from arrays (values: stored planes x gamma).

    One field per line (lines 1-26f), then direct ratios, angles and
    intensities, one value per line.
    """
    def num(x):
        s = repr(float(x)) if not isinstance(x, int) else str(x)
        return s.replace(".", ",") if decimal_comma else s

    c_all = list(c_all)
    gamma = list(gamma)
    texts = texts or {}
    lines = [texts.get(1, "Test company"), str(ityp), str(isym), str(len(c_all)),
             num(dc if dc is not None else (c_all[1] - c_all[0] if len(c_all) > 1 else 0)),
             str(len(gamma)),
             num(dg if dg is not None else (gamma[1] - gamma[0] if len(gamma) > 1 else 0)),
             texts.get(8, "REP-1"), texts.get(9, "Test luminaire"), texts.get(10, "TL-1"),
             texts.get(11, "tl1.ldt"), texts.get(12, "2024-01-01 tester")]
    lines += [num(v) for v in dims] + [num(v) for v in area] + [num(v) for v in heights]
    lines += [num(dff), num(lorl), num(cfli), num(tilt), str(len(lamps))]
    fields = [[str(s[0]), s[1], num(s[2]), s[3], s[4], num(s[5])] for s in lamps]
    if layout == "set-major":
        for f in fields:
            lines += f
    else:
        for k in range(6):
            lines += [f[k] for f in fields]
    ratios = ratios if ratios is not None else [0.1 * (k + 1) for k in range(10)]
    lines += [num(v) for v in ratios]
    lines += [num(v) for v in c_all] + [num(v) for v in gamma]
    lines += [num(v) for v in np.asarray(values, dtype=float).ravel()]
    text = newline.join(lines) + newline + trailer
    return ("\ufeff" + text) if bom else text


def table(n_planes, gamma):
    """Distinctive values: plane i, gamma j -> 100 (i + 1) + j + 0.25."""
    return np.array([[100.0 * (i + 1) + j + 0.25 for j in range(len(gamma))]
                     for i in range(n_planes)])


GAMMA = [0.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0]
C15 = [15.0 * k for k in range(24)]


def grid_value(dist, c, g):
    """The expanded grid at (C, gamma), looked up by angle (not interpolated)."""
    rows = np.flatnonzero(np.isclose(dist.h_deg, np.mod(c, 360.0)))
    if np.isclose(np.mod(c, 360.0), 0.0):
        rows = np.flatnonzero(np.isclose(dist.h_deg, 0.0) | np.isclose(dist.h_deg, 360.0))
    cols = np.flatnonzero(np.isclose(dist.v_deg, g))
    assert rows.size and cols.size, f"C{c} / gamma {g} missing from the expanded grid"
    return dist.grid[np.ix_(rows, cols)]


def mirrors(isym, c):
    """All C angles whose intensity equals that of stored plane C (c in 0..360)."""
    c = c % 360.0
    return {0: [c], 2: [c, 360.0 - c], 3: [c, 180.0 - c],
            4: [c, 180.0 - c, 180.0 + c, 360.0 - c]}[isym]


# ---------------------------------------------------------------------------
# corpus
# ---------------------------------------------------------------------------

def _manifest_row(path):
    for row in corpus_entries():
        if CORPUS / row["file"] == path:
            return row
    raise AssertionError(f"{path} not in MANIFEST")


@pytest.mark.parametrize("path", corpus_params(fmt="ldt"))
def test_corpus_file_reads_strictly(path):
    row = _manifest_row(path)
    dist = read(path)
    meta = dist.meta
    assert meta.format == "ldt" and meta.version == "EULUMDAT"
    assert meta.keywords == {}
    isym = int(re.search(r"Isym=(\d)", row["photometric_type"]).group(1))
    ityp = int(re.search(r"Ityp=(\d)", row["photometric_type"]).group(1))
    assert meta.isym == isym and meta.ityp == ityp
    mc, stored = map(int, re.match(r"Mc=(\d+) \(stored (\d+)\)", row["n_horizontal"]).groups())
    assert len(dist.h_stored_deg) == stored
    # the count the Isym implies, from the manifest's Mc
    assert stored == {0: mc, 1: 1, 2: mc // 2 + 1, 3: mc // 2 + 1, 4: mc // 4 + 1}[isym]
    assert len(dist.v_stored_deg) == int(row["n_vertical"])
    assert dist.values_stored.shape == (stored, int(row["n_vertical"]))
    # stored range "stored C270..C90": first and last stored angle
    lo, hi = map(float, re.search(r"stored C([\d.]+)\.\.C([\d.]+)",
                                  row["horizontal_range"]).groups())
    first = dist.h_stored_deg[0] % 360.0
    assert first == pytest.approx(lo) and dist.h_stored_deg[-1] == pytest.approx(hi)
    assert dist.symmetry == {0: "none", 1: "rotational", 2: "bilateral-c0",
                             3: "bilateral-c90", 4: "quadrant"}[isym]
    # lamp flux: 26c per set; the first set normalises (absolute: luminaire flux)
    declared = [float(x) for x in row["declared_lumens"].split(";")]
    assert len(meta.lamps) == len(declared)
    for lamp, flux in zip(meta.lamps, declared):
        if lamp.count < 0:
            assert lamp.flux_lm is None
        else:
            assert lamp.flux_lm == pytest.approx(flux)
    absolute = "absolute" in row["notes"]
    assert dist.is_absolute == absolute
    assert (meta.lamps[0].count < 0) == absolute
    assert dist.candela_factor == pytest.approx(declared[0] / 1000.0 * meta.conversion_factor)
    assert len(meta.direct_ratios) == 10
    assert dist.warnings == ()
    # every stored value at its own angle (poles excluded: they are plane means)
    f = dist.candela_factor
    inner = (dist.v_stored_deg > 0) & (dist.v_stored_deg < 180)
    c = np.repeat(dist.h_stored_deg, inner.sum())
    g = np.tile(dist.v_stored_deg[inner], len(dist.h_stored_deg))
    got = dist.intensity(c, g)
    np.testing.assert_allclose(got, dist.values_stored[:, inner].ravel() * f, rtol=1e-9,
                               atol=1e-9)


def test_corpus_metadata_fields():
    path = CORPUS / "photometric-viewer" / "metadata.ldt"
    if not path.is_file():
        pytest.skip("corpus not present")
    m = read(path).meta
    assert m.company == "ACME Inc."
    assert m.measurement_report == "TESTREP1"
    assert m.luminaire_name == "Dummy LDT file"
    assert m.luminaire_number == "BD0150"
    assert m.file_name == "BD0150.ldt"
    assert m.date_user == "2023-05-01 Photometry"
    assert m.luminaire_dims_m == pytest.approx((0.12, 0.0, 0.12))
    assert m.dff_pct == 100 and m.lorl_pct == 100 and m.conversion_factor == 1.0
    assert m.measurement_tilt_deg == 0.0
    assert m.lamps[0].lamp_type == "LED Module" and m.lamps[0].color == "3000"
    assert m.lamps[0].cri == "90" and m.lamps[0].watts == 15


def test_corpus_round_opening_with_heights():
    path = CORPUS / "photometric-viewer" / \
        "rectangular_luminaire_round_luminous_opening_with_heights.ldt"
    if not path.is_file():
        pytest.skip("corpus not present")
    m = read(path).meta
    assert m.luminaire_dims_m == pytest.approx((0.12, 0.06, 0.03))
    assert m.opening.shape == "circular"
    assert (m.opening.length_m, m.opening.width_m) == pytest.approx((0.05, 0.05))
    assert m.luminous_heights_m == pytest.approx((0.011, 0.012, 0.013, 0.014))
    assert m.opening.height_m == pytest.approx(0.014)


def test_corpus_multiple_lamp_sets():
    path = CORPUS / "photometric-viewer" / "multiple_lamp_sets.ldt"
    if not path.is_file():
        pytest.skip("corpus not present")
    d = read(path)
    assert [s.count for s in d.meta.lamps] == [1, 2, 1]
    assert [s.flux_lm for s in d.meta.lamps] == [500, 1200, 500]
    assert [s.watts for s in d.meta.lamps] == [15, 30, 15]
    assert [s.lamp_type for s in d.meta.lamps] == ["Single Lamp", "Double Lamp",
                                                   "Single Alternative Lamp"]
    # the first set normalises; 26c is not multiplied by the lamp count
    assert d.lamp_flux_lm == 500 and d.candela_factor == pytest.approx(0.5)
    assert d.warnings == ()


def test_corpus_bom_file_encoding():
    path = CORPUS / "eulumdat-py" / "sample5.ldt"
    if not path.is_file():
        pytest.skip("corpus not present")
    d = read(path)
    assert d.meta.encoding == "utf-8-sig"
    assert d.meta.company == "ERCO GmbH"


ANOMALOUS = CORPUS / "wei-lim-lighting" / "0_CIE-2010-Table7.ldt"


def _line_of_token(text, start_line, k):
    """1-based line of the k-th (0-based) whitespace token from 1-based start_line on."""
    seen = 0
    for n, line in enumerate(text.splitlines()[start_line - 1:], start=start_line):
        toks = line.split()
        if seen + len(toks) > k:
            return n
        seen += len(toks)
    return None


def test_anomalous_file_strict_names_the_line():
    if not ANOMALOUS.is_file():
        pytest.skip("corpus not present")
    text, _ = decode(ANOMALOUS.read_bytes())
    # one lamp set: the direct ratios start at line 26 + 6 + 1; then 24 C angles,
    # 37 gamma angles and 24 x 37 intensities; the next token is the first extra one
    expected_line = _line_of_token(text, 33, 10 + 24 + 37 + 24 * 37)
    with pytest.raises(ParseError) as info:
        read(ANOMALOUS)
    err = info.value
    assert err.line == expected_line
    assert "expected end of file after 888 intensities, found" in err.message
    assert f":{expected_line}:" in str(err)


def test_anomalous_file_lenient_warns():
    if not ANOMALOUS.is_file():
        pytest.skip("corpus not present")
    d = read(ANOMALOUS, strict=False)
    assert d.values_stored.shape == (24, 37)
    assert len(d.warnings) == 1
    assert "expected end of file after 888 intensities" in d.warnings[0].message
    assert d.warnings[0].line > 0


# ---------------------------------------------------------------------------
# symmetries, hand-made
# ---------------------------------------------------------------------------

def test_isym0_full_sphere():
    vals = table(24, GAMMA)
    d = parse_ldt(make_ldt(0, C15, GAMMA, vals))
    assert d.symmetry == "none"
    np.testing.assert_array_equal(d.h_stored_deg, C15)
    for i, c in enumerate(C15):
        for j, g in enumerate(GAMMA[1:-1], start=1):
            assert np.all(grid_value(d, c, g) == vals[i, j])
            assert d.intensity(c, g) == pytest.approx(vals[i, j] * 2.0)


def test_isym1_rotational():
    vals = table(1, GAMMA)
    d = parse_ldt(make_ldt(1, [0.0], GAMMA, vals, dc=0))
    assert d.symmetry == "rotational"
    for c in (0.0, 37.0, 90.0, 200.0, 359.0):
        for j, g in enumerate(GAMMA):
            assert d.intensity(c, g) == pytest.approx(vals[0, j] * 2.0)
    for j, g in enumerate(GAMMA):
        assert np.all(d.grid[:, np.flatnonzero(d.v_deg == g)] == vals[0, j])


def test_isym1_with_all_planes_listed():
    """Mc = 24 angles on line 28, but only the C0 plane is stored."""
    vals = table(1, GAMMA)
    d = parse_ldt(make_ldt(1, C15, GAMMA, vals))
    assert d.h_stored_deg.tolist() == [0.0]
    assert d.intensity(123.0, 60.0) == pytest.approx(vals[0, 2] * 2.0)


@pytest.mark.parametrize("isym,stored", [
    (2, [15.0 * k for k in range(13)]),
    (4, [15.0 * k for k in range(7)]),
])
def test_isym2_and_4_mirrors(isym, stored):
    vals = table(len(stored), GAMMA)
    d = parse_ldt(make_ldt(isym, C15, GAMMA, vals))
    np.testing.assert_array_equal(d.h_stored_deg, stored)
    for i, c in enumerate(stored):
        for j, g in enumerate(GAMMA):
            for m in mirrors(isym, c):
                assert np.all(grid_value(d, m, g) == vals[i, j]), (c, m, g)
                if 0 < g < 180:
                    assert d.intensity(m, g) == pytest.approx(vals[i, j] * 2.0)


def test_isym3_first_plane_is_c270():
    # stored order C270, C285, ..., C345, C0, C15, ..., C90 (13 planes)
    stored_c = [270.0 + 15.0 * k for k in range(6)] + [15.0 * k for k in range(7)]
    vals = table(13, GAMMA)
    vals[0] = [7770.0 + j for j in range(len(GAMMA))]  # the C270 plane stands out
    d = parse_ldt(make_ldt(3, C15, GAMMA, vals))
    assert d.symmetry == "bilateral-c90"
    np.testing.assert_array_equal(d.h_stored_deg, [-90.0 + 15.0 * k for k in range(13)])
    for j, g in enumerate(GAMMA[1:-1], start=1):
        assert d.intensity(270.0, g) == pytest.approx((7770.0 + j) * 2.0)
        # C90 is the last stored plane, not the mirror of C270
        assert d.intensity(90.0, g) == pytest.approx(vals[12, j] * 2.0)
        # C180 mirrors C0 (the 7th stored plane)
        assert d.intensity(180.0, g) == pytest.approx(vals[6, j] * 2.0)
    for i, c in enumerate(stored_c):
        for j, g in enumerate(GAMMA):
            for m in mirrors(3, c):
                assert np.all(grid_value(d, m, g) == vals[i, j]), (c, m, g)


def test_isym3_c270_found_by_angle_with_uneven_planes():
    # Mc = 6, symmetric about C90-C270, but C270 is not at index 3 Mc / 4
    c_all = [0.0, 10.0, 90.0, 170.0, 180.0, 270.0]
    vals = table(4, GAMMA)  # C270, C0, C10, C90
    d = parse_ldt(make_ldt(3, c_all, GAMMA, vals, dc=0))
    np.testing.assert_array_equal(d.h_stored_deg, [-90.0, 0.0, 10.0, 90.0])
    assert d.intensity(270.0, 60.0) == pytest.approx(vals[0, 2] * 2.0)
    assert d.intensity(170.0, 60.0) == pytest.approx(vals[2, 2] * 2.0)
    assert d.intensity(180.0, 60.0) == pytest.approx(vals[1, 2] * 2.0)


def test_dc_zero_uneven_c_angles_isym2():
    c_all = [0.0, 10.0, 45.0, 90.0, 135.0, 170.0, 180.0, 190.0, 225.0, 270.0, 315.0, 350.0]
    stored = c_all[:7]
    vals = table(7, GAMMA)
    d = parse_ldt(make_ldt(2, c_all, GAMMA, vals, dc=0))
    np.testing.assert_array_equal(d.h_stored_deg, stored)
    for i, c in enumerate(stored):
        for m in mirrors(2, c):
            assert d.intensity(m, 60.0) == pytest.approx(vals[i, 2] * 2.0)


def test_dc_zero_uneven_c_angles_isym0():
    c_all = [0.0, 5.0, 20.0, 90.0, 200.0, 300.0]
    vals = table(6, GAMMA)
    d = parse_ldt(make_ldt(0, c_all, GAMMA, vals, dc=0))
    np.testing.assert_array_equal(d.h_stored_deg, c_all)
    for i, c in enumerate(c_all):
        assert d.intensity(c, 120.0) == pytest.approx(vals[i, 4] * 2.0)
    # halfway between C300 and C360 (= C0), linear in C
    assert d.intensity(330.0, 120.0) == pytest.approx((vals[5, 4] + vals[0, 4]))


def test_dg_zero_uneven_gamma():
    gamma = [0.0, 5.0, 20.0, 60.0, 90.0]
    vals = table(1, gamma)
    d = parse_ldt(make_ldt(1, [0.0], gamma, vals, dg=0))
    np.testing.assert_array_equal(d.v_stored_deg, gamma)
    assert d.intensity(0.0, 20.0) == pytest.approx(vals[0, 2] * 2.0)
    # halfway between 20 and 60
    assert d.intensity(0.0, 40.0) == pytest.approx((vals[0, 2] + vals[0, 3]))
    # downward-only data: nothing above 90
    assert d.intensity(0.0, 120.0) == 0.0


# ---------------------------------------------------------------------------
# lamps, scaling, absolute photometry
# ---------------------------------------------------------------------------

def test_cd_per_klm_scaling_by_lamp_flux():
    vals = table(1, GAMMA)
    d = parse_ldt(make_ldt(1, [0.0], GAMMA, vals,
                           lamps=[(3, "T5", 3 * 1250.0, "840", "1B", 3 * 28.0)]))
    assert d.lamp_flux_lm == 3750.0  # 26c is the set's total: not x 3
    assert d.meta.lamps[0].count == 3
    assert not d.is_absolute
    assert d.intensity(0.0, 60.0) == pytest.approx(vals[0, 2] * 3750.0 / 1000.0)


def test_cfli_applied_once_with_warning():
    vals = table(1, GAMMA)
    d = parse_ldt(make_ldt(1, [0.0], GAMMA, vals, cfli=1.1))
    assert d.meta.conversion_factor == 1.1
    assert d.intensity(0.0, 60.0) == pytest.approx(vals[0, 2] * 2000.0 / 1000.0 * 1.1)
    assert any("CFLI" in w.message for w in d.warnings)


def test_negative_lamp_count_is_absolute():
    vals = table(1, GAMMA)
    d = parse_ldt(make_ldt(1, [0.0], GAMMA, vals,
                           lamps=[(-1, "LED module", 1534.0, "4000K", "80", 12.5)]))
    assert d.is_absolute
    assert d.meta.lamps[0].count == -1 and d.meta.lamps[0].flux_lm is None
    assert d.meta.lamps[0].watts == 12.5
    assert d.candela_factor == pytest.approx(1.534)
    assert d.intensity(0.0, 30.0) == pytest.approx(vals[0, 1] * 1.534)


LAMPS3 = [(1, "LED A", 1000.0, "3000K", "80", 10.0),
          (2, "LED B", 2500.0, "4000K", "90", 22.0),
          (1, "LED C", 800.0, "", "", 8.0)]


@pytest.mark.parametrize("layout", ["set-major", "field-major"])
def test_several_lamp_sets_both_layouts(layout):
    vals = table(1, GAMMA)
    d = parse_ldt(make_ldt(1, [0.0], GAMMA, vals, lamps=LAMPS3, layout=layout))
    got = [(s.count, s.lamp_type, s.flux_lm, s.color, s.cri, s.watts) for s in d.meta.lamps]
    assert got == LAMPS3
    assert d.lamp_flux_lm == 1000.0
    assert d.intensity(0.0, 60.0) == pytest.approx(vals[0, 2] * 1.0)
    assert d.warnings == ()
    # the data after the lamp sets are read in the right place
    assert d.meta.direct_ratios == pytest.approx([0.1 * (k + 1) for k in range(10)])


def test_ambiguous_lamp_layout_prefers_set_major_and_warns():
    # every lamp line is a number, so both layouts parse, and they differ
    lamps = [(1, "7", 1000.0, "3000", "80", 10.0), (2, "8", 2000.0, "4000", "90", 20.0)]
    vals = table(1, GAMMA)
    d = parse_ldt(make_ldt(1, [0.0], GAMMA, vals, lamps=lamps))
    assert [(s.count, s.flux_lm, s.watts) for s in d.meta.lamps] == [(1, 1000, 10),
                                                                     (2, 2000, 20)]
    assert len(d.warnings) == 1
    assert "ambiguous" in d.warnings[0].message
    assert d.warnings[0].line == 27  # the first line of the lamp sets


def test_lamp_sets_that_parse_neither_way():
    lamps = [(1, "A", 1000.0, "", "", 10.0), (2, "B", 2000.0, "", "", 20.0)]
    text = make_ldt(1, [0.0], GAMMA, table(1, GAMMA), lamps=lamps)
    lines = text.split("\n")
    lines[26 + 8] = "lots"  # second set's 26c (set-major)
    with pytest.raises(ParseError) as info:
        parse_ldt("\n".join(lines))
    assert info.value.line == 35
    assert "expected luminous flux of lamp set 2 (line 26c) (a number), found 'lots'" \
        in info.value.message


# ---------------------------------------------------------------------------
# text quirks
# ---------------------------------------------------------------------------

def test_decimal_commas():
    gamma = [0.0, 2.5, 5.0, 7.5, 90.0]
    vals = np.array([[12.5, 11.75, 10.5, 9.25, 0.5]])
    text = make_ldt(1, [0.0], gamma, vals, decimal_comma=True,
                    lamps=[(1, "LED", 1234.5, "3000K", "80", 12.5)])
    assert "12,5" in text and "1234,5" in text
    d = parse_ldt(text)
    np.testing.assert_allclose(d.v_stored_deg, gamma)
    np.testing.assert_allclose(d.values_stored[0], vals[0])
    assert d.lamp_flux_lm == 1234.5 and d.meta.lamps[0].watts == 12.5
    assert d.intensity(0.0, 2.5) == pytest.approx(11.75 * 1.2345)


def test_utf8_bom_in_text_and_file(tmp_path):
    vals = table(1, GAMMA)
    text = make_ldt(1, [0.0], GAMMA, vals, bom=True)
    assert parse_ldt(text).meta.company == "Test company"
    f = tmp_path / "bom.ldt"
    f.write_bytes(text.encode("utf-8"))
    d = read(f)
    assert d.meta.company == "Test company" and d.meta.encoding == "utf-8-sig"
    assert d.meta.source == str(f)


def test_crlf_line_ends():
    vals = table(13, GAMMA)
    lf = parse_ldt(make_ldt(2, C15, GAMMA, vals))
    crlf = parse_ldt(make_ldt(2, C15, GAMMA, vals, newline="\r\n"))
    np.testing.assert_array_equal(crlf.values_stored, vals)
    np.testing.assert_array_equal(crlf.h_stored_deg, lf.h_stored_deg)
    assert crlf.meta.luminaire_name == "Test luminaire"
    assert crlf.meta.lamps == lf.meta.lamps


def test_blank_text_lines_are_fields():
    vals = table(1, GAMMA)
    texts = {1: "", 8: "", 9: "", 10: "", 11: "", 12: ""}
    d = parse_ldt(make_ldt(1, [0.0], GAMMA, vals, texts=texts,
                           lamps=[(1, "", 1500.0, "", "", 15.0)]))
    m = d.meta
    assert (m.company, m.measurement_report, m.luminaire_name, m.luminaire_number,
            m.file_name, m.date_user) == ("", "", "", "", "", "")
    assert m.lamps[0].lamp_type == "" and m.lamps[0].color == "" and m.lamps[0].cri == ""
    assert m.lamps[0].flux_lm == 1500.0 and m.lamps[0].watts == 15.0
    np.testing.assert_array_equal(d.values_stored, vals)


def test_dimensions_and_rectangular_opening():
    vals = table(1, GAMMA)
    d = parse_ldt(make_ldt(1, [0.0], GAMMA, vals, dims=(1200, 150, 70), area=(1100, 60),
                           heights=(5, 0, 5, 12), dff=93.5, lorl=78.25, tilt=15))
    m = d.meta
    assert m.luminaire_dims_m == pytest.approx((1.2, 0.15, 0.07))
    assert m.opening.shape == "rectangular"
    assert (m.opening.length_m, m.opening.width_m, m.opening.height_m) == \
        pytest.approx((1.1, 0.06, 0.012))
    assert m.luminous_heights_m == pytest.approx((0.005, 0.0, 0.005, 0.012))
    assert (m.dff_pct, m.lorl_pct, m.measurement_tilt_deg) == (93.5, 78.25, 15.0)


def test_trailing_blank_lines_are_fine():
    vals = table(1, GAMMA)
    d = parse_ldt(make_ldt(1, [0.0], GAMMA, vals, trailer="\n\n   \n\n"))
    assert d.warnings == ()


def test_several_values_per_line_after_the_lamp_sets():
    vals = table(1, GAMMA)
    lines = make_ldt(1, [0.0], GAMMA, vals).split("\n")
    head, tail = lines[:32], [x for x in lines[32:] if x]
    text = "\n".join(head + [" ".join(tail[:10]), " ".join(tail[10:13]),
                             "  ".join(tail[13:])])
    d = parse_ldt(text)
    np.testing.assert_array_equal(d.values_stored, vals)


# ---------------------------------------------------------------------------
# errors
# ---------------------------------------------------------------------------

def _replace_line(text, line_no, new):
    lines = text.split("\n")
    lines[line_no - 1] = new
    return "\n".join(lines)


BASE = make_ldt(2, C15, GAMMA, table(13, GAMMA))


@pytest.mark.parametrize("line_no,new,message", [
    (3, "5", "expected symmetry indicator Isym (line 3) in 0..4, found 5"),
    (4, "0", "expected number of C planes Mc (line 4) >= 1, found 0"),
    (4, "many", "expected number of C planes Mc (line 4) (a number), found 'many'"),
    (6, "", "expected number of intensities per C plane Ng (line 6) (a number), "
            "found a blank line"),
    (4, "24.5", "expected number of C planes Mc (line 4) (a whole number), found '24.5'"),
    (26, "-1", "expected number of lamp sets n (line 26) >= 0, found -1"),
])
def test_header_errors_name_the_line(line_no, new, message):
    with pytest.raises(ParseError) as info:
        parse_ldt(_replace_line(BASE, line_no, new), source="t.ldt")
    assert info.value.message == message
    assert info.value.line == line_no
    assert str(info.value).startswith(f"t.ldt:{line_no}:")


def test_ityp_out_of_range_strict_and_lenient():
    text = _replace_line(BASE, 2, "7")
    with pytest.raises(ParseError, match=r"expected type indicator Ityp \(line 2\) in 0\.\.3"):
        parse_ldt(text)
    d = parse_ldt(text, strict=False)
    assert d.meta.ityp == 7 and d.warnings[0].line == 2


def test_isym2_without_c180_plane():
    # Mc = 24 but the 13th listed angle is not 180
    c_all = C15[:12] + [185.0] + C15[13:]
    text = make_ldt(2, c_all, GAMMA, table(13, GAMMA))
    with pytest.raises(ParseError, match="expected the 13 stored planes of Isym 2 to span "
                                         "C0..C180, found the last at C185"):
        parse_ldt(text)
    d = parse_ldt(text, strict=False)
    assert len(d.warnings) == 1 and d.h_stored_deg[-1] == 185.0


def test_isym3_without_c270_plane():
    c_all = [0.0, 90.0, 180.0, 260.0]
    text = make_ldt(3, c_all, GAMMA, table(3, GAMMA), dc=0)
    with pytest.raises(ParseError, match="expected a C270 plane"):
        parse_ldt(text)


def test_isym4_needs_mc_divisible_by_4():
    c_all = [0.0, 60.0, 120.0, 180.0, 240.0, 300.0]
    text = make_ldt(4, c_all, GAMMA, table(2, GAMMA))
    with pytest.raises(ParseError, match="expected Mc \\(line 4\\) divisible by 4 for Isym 4, "
                                         "found 6") as info:
        parse_ldt(text)
    assert info.value.line == 4


def test_c_angles_not_increasing():
    c_all = list(C15)
    c_all[3], c_all[4] = c_all[4], c_all[3]
    with pytest.raises(ParseError, match="expected increasing C angles") as info:
        parse_ldt(make_ldt(0, c_all, GAMMA, table(24, GAMMA)))
    assert info.value.line == 33 + 10  # the first C angle


def test_gamma_not_increasing_or_out_of_range():
    with pytest.raises(ParseError, match="expected increasing gamma angles"):
        parse_ldt(make_ldt(1, [0.0], [0.0, 30.0, 20.0], table(1, [0, 1, 2])))
    with pytest.raises(ParseError, match=r"expected gamma angles \(line 29\) in 0\.\.180, "
                                         r"found 190"):
        parse_ldt(make_ldt(1, [0.0], [0.0, 90.0, 190.0], table(1, [0, 1, 2])))


def test_too_few_intensities():
    text = make_ldt(1, [0.0], GAMMA, table(1, GAMMA))
    text = text.rstrip("\n").rsplit("\n", 2)[0]  # drop the last two values
    with pytest.raises(ParseError, match=r"expected 7 luminous intensities .*found 5 before "
                                         r"the end of file"):
        parse_ldt(text)


def test_trailing_data_strict_and_lenient():
    text = make_ldt(1, [0.0], GAMMA, table(1, GAMMA), trailer="\n99 98\n")
    n_lines = 32 + 10 + 1 + 7 + 7
    with pytest.raises(ParseError) as info:
        parse_ldt(text, source="x.ldt")
    assert info.value.message == "expected end of file after 7 intensities, found '99' and " \
                                 "1 more values"
    assert info.value.line == n_lines + 2
    d = parse_ldt(text, strict=False)
    assert d.warnings[0].line == n_lines + 2
    np.testing.assert_array_equal(d.values_stored, table(1, GAMMA))


def test_negative_intensity():
    vals = table(1, GAMMA)
    vals[0, 3] = -4.0
    text = make_ldt(1, [0.0], GAMMA, vals)
    with pytest.raises(ParseError, match="expected luminous intensities >= 0, found -4"):
        parse_ldt(text)
    assert parse_ldt(text, strict=False).values_stored[0, 3] == 0.0


def test_overflowing_number_is_a_parse_error():
    with pytest.raises(ParseError, match="found '1e999'"):
        parse_ldt(_replace_line(BASE, 4, "1e999"))
    vals = table(1, GAMMA)
    text = make_ldt(1, [0.0], GAMMA, vals).replace("\n100.25\n", "\n1e999\n")
    with pytest.raises(ParseError, match="found '1e999'"):
        parse_ldt(text)


def test_non_text_input():
    with pytest.raises(InputError):
        parse_ldt(b"bytes")  # type: ignore[arg-type]


def test_empty_and_truncated_header():
    with pytest.raises(ParseError, match="expected type indicator Ityp \\(line 2\\), found "
                                         "end of file"):
        parse_ldt("ACME\n")
    with pytest.raises(ParseError, match="expected company identification"):
        parse_ldt("")


# ---------------------------------------------------------------------------
# fuzz
# ---------------------------------------------------------------------------

def _fuzz_sources():
    texts = [make_ldt(3, C15, GAMMA, table(13, GAMMA)),
             make_ldt(1, [0.0], GAMMA, table(1, GAMMA), lamps=LAMPS3, layout="field-major")]
    for p in corpus_params(fmt="ldt", broken=None):
        path = p.values[0]
        if path is not None and path.is_file():
            texts.append(decode(path.read_bytes())[0])
    return texts




def test_fuzz_only_luxkit_errors():
    rng = random.Random(20240611)
    sources = _fuzz_sources()
    n_ok = n_err = 0
    for k in range(1500):
        text = ldt_mutation(rng, rng.choice(sources))
        if rng.random() < 0.3:
            text = ldt_mutation(rng, text)
        for strict in (True, False):
            try:
                d = parse_ldt(text, source="fuzz.ldt", strict=strict)
            except (ParseError, InputError) as exc:
                assert exc.args  # a message
                n_err += 1
                continue
            n_ok += 1
            # the result is usable: finite values on the expanded grid
            assert np.all(np.isfinite(d.grid))
            assert np.isfinite(d.intensity(33.0, 47.0))
    assert n_ok > 100 and n_err > 100


# ---------------------------------------------------------------------------
# lenient repairs
# ---------------------------------------------------------------------------

def test_isym0_with_c360_plane_and_seam_warning():
    c_all = [0.0, 90.0, 180.0, 270.0, 360.0]
    vals = table(5, GAMMA)
    d = parse_ldt(make_ldt(0, c_all, GAMMA, vals))
    # C0 and C360 differ in the file: one direction, the model uses the mean (warned)
    assert any("C0 and C360" in w.message for w in d.warnings)
    assert d.intensity(0.0, 60.0) == pytest.approx((vals[0, 2] + vals[4, 2]) / 2 * 2.0)
    assert d.intensity(90.0, 60.0) == pytest.approx(vals[1, 2] * 2.0)
    vals[4] = vals[0]
    assert parse_ldt(make_ldt(0, c_all, GAMMA, vals)).warnings == ()


def test_no_lamp_sets():
    text = make_ldt(1, [0.0], GAMMA, table(1, GAMMA), lamps=[])
    with pytest.raises(ParseError, match=r"expected at least 1 lamp set \(line 26\), found 0"):
        parse_ldt(text)
    d = parse_ldt(text, strict=False)
    assert d.meta.lamps == [] and d.candela_factor == 1.0 and len(d.warnings) == 1


def test_zero_lamp_flux():
    text = make_ldt(1, [0.0], GAMMA, table(1, GAMMA), lamps=[(1, "LED", 0.0, "", "", 1.0)])
    with pytest.raises(ParseError, match=r"expected a lamp flux of lamp set 1 \(line 26c\) > 0"
                                         r", found 0") as info:
        parse_ldt(text)
    assert info.value.line == 29
    d = parse_ldt(text, strict=False)
    assert d.candela_factor == 1.0 and d.warnings[0].line == 29


def test_number_with_unit_text_lenient_only():
    text = make_ldt(1, [0.0], GAMMA, table(1, GAMMA)).replace("\n2000.0\n", "\n2000 lm\n")
    with pytest.raises(ParseError, match=r"expected luminous flux of lamp set 1 \(line 26c\) "
                                         r"\(a number\), found '2000 lm'") as info:
        parse_ldt(text)
    assert info.value.line == 29
    d = parse_ldt(text, strict=False)
    assert d.lamp_flux_lm == 2000.0
    assert len(d.warnings) == 1 and d.warnings[0].line == 29


def test_blank_numeric_header_field_lenient_default():
    text = _replace_line(BASE, 23, "")  # LORL
    with pytest.raises(ParseError, match=r"LORL in % \(line 23\) \(a number\), found a blank"):
        parse_ldt(text)
    d = parse_ldt(text, strict=False)
    assert d.meta.lorl_pct == 100.0 and d.warnings[0].line == 23
