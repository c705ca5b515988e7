"""IES and EULUMDAT writers, symmetry compression and type B -> C resampling.

Oracles: closed forms (isotropic and Lambertian flux, cd/klm = cd x 1000 / lamp flux),
the standards' layout rules (standards.md sections 1 and 2), and independent
numerical integration (scipy) of luxkit's model.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from luxkit.distribution import Distribution, LampSet, LuminousOpening, Metadata, Tilt
from luxkit.errors import InputError, LuxkitWarning
from luxkit.formats import parse
from luxkit.formats.eulumdat_writer import encode_ldt, format_ldt
from luxkit.formats.ies_writer import encode_ies, format_ies, format_number, opening_fields
from luxkit.photometry import luminous_flux, output_ratios
from luxkit.resample import detect_symmetry, planes, resample_to_c


class Report:
    def __init__(self):
        self.warnings, self.notes = [], []

    def warn(self, m):
        self.warnings.append(m)

    def note(self, m):
        self.notes.append(m)


def ies_meta(**kw) -> Metadata:
    m = Metadata("ies", "LM-63-2002", keywords={"TEST": "T1", "TESTLAB": "Lab",
                                                "ISSUEDATE": "2024-01-01", "MANUFAC": "ACME"},
                 keyword_lines=[("TEST", "T1"), ("TESTLAB", "Lab"), ("ISSUEDATE", "2024-01-01"),
                                ("MANUFAC", "ACME")])
    for k, v in kw.items():
        setattr(m, k, v)
    return m


def relative_meta(lamps=2, per=1000.0, **kw) -> Metadata:
    return ies_meta(lamps=[LampSet(lamps, lamps * per)], lumens_per_lamp=per, **kw)


def asymmetric(h, v=(0.0, 30.0, 60.0, 90.0), **kw) -> Distribution:
    h = np.asarray(h, float)
    v = np.asarray(v, float)
    vals = 400 + 3 * h[:, None] + np.arange(len(v))[None, :] * 7.0
    return Distribution.from_arrays(h, v, vals, **kw)


def ies_lines(text: str) -> list[str]:
    assert text.endswith("\r\n")
    return text[:-2].split("\r\n")


def numbers_after_tilt(text: str) -> list[float]:
    lines = ies_lines(text)
    k = next(i for i, ln in enumerate(lines) if ln.startswith("TILT="))
    return [float(t) for ln in lines[k + 1:] for t in ln.split()]


# -- numbers ----------------------------------------------------------------------

@settings(max_examples=300, deadline=None)
@given(st.floats(allow_nan=False, allow_infinity=False))
def test_format_number_round_trips_every_float(x):
    assert float(format_number(x)) == x or (x == 0 and float(format_number(x)) == 0)


def test_format_number_refuses_nan():
    with pytest.raises(InputError, match="non-finite"):
        format_number(float("nan"))


# -- IES layout ---------------------------------------------------------------------

def test_ies_2002_header_required_keywords_and_crlf():
    d = asymmetric([0.0, 90.0, 180.0], meta=relative_meta())
    text = format_ies(d, report=Report())
    lines = ies_lines(text)
    assert lines[0] == "IESNA:LM-63-2002"
    assert [ln.split("]")[0] + "]" for ln in lines[1:5]] == ["[TEST]", "[TESTLAB]", "[ISSUEDATE]",
                                                            "[MANUFAC]"]
    assert "\n" not in text.replace("\r\n", "")
    assert lines[5] == "TILT=NONE"
    line10 = lines[6].split()
    assert line10[:7] == ["2", "1000", "1", "4", "3", "1", "2"]
    assert lines[7].split()[:2] == ["1", "1"]  # BF 1, "future use" 1


def test_ies_2019_header_and_file_generation_type():
    d = asymmetric([0.0, 90.0], meta=relative_meta())
    rep = Report()
    lines = ies_lines(format_ies(d, version="2019", report=rep))
    assert lines[0] == "IES:LM-63-2019"
    bf, filegen, _ = lines[7].split()
    assert filegen == "1.00001"  # undefined: converted (LM-63-2019 table 2)
    assert any("1.00001" in n for n in rep.notes)
    back = parse(format_ies(d, version="2019", report=Report()))
    assert back.meta.version == "LM-63-2019" and back.meta.file_generation_type == 1.00001
    assert back.operating_factor == 1.0  # the file-generation type is never a factor


def test_2019_to_2002_reports_the_dropped_file_generation_type():
    d = asymmetric([0.0, 90.0], meta=relative_meta(version="LM-63-2019",
                                                   file_generation_type=1.1))
    rep = Report()
    format_ies(d, version="2002", report=rep)
    assert any("file generation type" in w and "1.10000" in w for w in rep.warnings)
    assert ies_lines(format_ies(d, report=Report()))[0] == "IES:LM-63-2019"  # default keeps it


def test_missing_required_keywords_are_written_in_order():
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 0.0]],
                                 meta=Metadata("ies", "LM-63-1995", keywords={"DATE": "1999"},
                                               keyword_lines=[("LUMCAT", "X1"),
                                                              ("DATE", "1999")]))
    lines = ies_lines(format_ies(d, report=Report()))
    assert lines[1:6] == ["[TEST]", "[TESTLAB]", "[ISSUEDATE] 1999", "[MANUFAC]", "[LUMCAT] X1"]


def test_long_and_multiline_keywords_use_more_and_lines_stay_within_256():
    long = "x" * 600
    meta = relative_meta()
    meta.keyword_lines = meta.keyword_lines + [("OTHER", long), ("LAMP", "line one\nline two")]
    g = np.linspace(0, 180, 361)
    d = Distribution.from_arrays([0.0, 90.0], g, np.vstack([np.cos(np.radians(g / 2)) * 1234.5678]
                                                            * 2), meta=meta)
    text = format_ies(d, report=Report())
    assert max(len(ln) + 2 for ln in ies_lines(text)) <= 256
    back = parse(text)
    assert back.meta.keywords["OTHER"].replace("\n", "") == long
    assert back.meta.keywords["LAMP"] == "line one\nline two"
    np.testing.assert_array_equal(back.values_stored, d.values_stored)


def test_full_set_ending_at_355_is_closed_with_a_360_plane_equal_to_c0():
    h = np.arange(0.0, 360.0, 5.0)
    d = asymmetric(h, meta=relative_meta())
    rep = Report()
    back = parse(format_ies(d, report=rep))
    assert back.h_stored_deg[0] == 0 and back.h_stored_deg[-1] == 360.0
    np.testing.assert_array_equal(back.values_stored[-1], back.values_stored[0])
    np.testing.assert_array_equal(back.values_stored[:-1], d.values_stored)
    assert any("C360" in n for n in rep.notes)


def test_c90_c270_symmetry_is_written_as_a_closed_full_set():
    # EULUMDAT Isym 3 storage: C270 -> C0 -> C90 as -90..90
    h = np.arange(-90.0, 91.0, 30.0)
    d = asymmetric(h, symmetry="bilateral-c90")
    back = parse(format_ies(d, report=Report()))
    assert back.symmetry == "none" and back.h_stored_deg[-1] == 360.0
    rows = dict(zip(back.h_stored_deg.tolist(), back.values_stored))
    for c, row in zip(h, d.values_stored):
        np.testing.assert_array_equal(rows[c % 360], row)           # the stored plane
        np.testing.assert_array_equal(rows[(180 - c) % 360], row)   # its mirror I(180 - C)


def test_auto_compresses_only_exactly_symmetric_data():
    h = np.arange(0.0, 361.0, 15.0)
    fold = np.where(h % 180 > 90, 180 - h % 180, h % 180)  # quadrant-symmetric pattern
    v = np.array([0.0, 45.0, 90.0])
    vals = 50 + fold[:, None] + v[None, :]
    d = Distribution.from_arrays(h, v, vals, meta=relative_meta())
    back = parse(format_ies(d, symmetry="auto", report=Report()))
    assert back.symmetry == "quadrant" and back.h_stored_deg.tolist() == list(range(0, 91, 15))
    np.testing.assert_array_equal(back.intensity_cd, d.intensity_cd)
    vals2 = vals.copy()
    vals2[3, 1] += 1e-3  # C45 differs from C135 by 1e-3 cd
    d2 = Distribution.from_arrays(h, v, vals2, meta=relative_meta())
    assert parse(format_ies(d2, symmetry="auto", report=Report())).symmetry == "none"


def test_asked_symmetry_the_data_lack_averages_with_a_warning():
    h = np.array([0.0, 90.0, 180.0])
    v = np.array([0.0, 90.0])
    vals = np.array([[10.0, 4.0], [20.0, 6.0], [30.0, 8.0]])
    d = Distribution.from_arrays(h, v, vals, meta=relative_meta())
    rep = Report()
    back = parse(format_ies(d, symmetry="quadrant", report=rep))
    assert back.symmetry == "quadrant"
    # C0 and C180 are one orbit under quadrant symmetry: (10+30)/2, (4+8)/2
    np.testing.assert_allclose(back.values_stored, [[20.0, 6.0], [20.0, 6.0]])
    assert any("not quadrant symmetric" in w and "66.7 %" in w for w in rep.warnings)


def test_writer_without_report_warns():
    h = np.array([0.0, 90.0, 180.0])
    d = Distribution.from_arrays(h, [0.0, 90.0], [[1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
    with pytest.warns(LuxkitWarning, match="not quadrant symmetric"):
        format_ies(d, symmetry="quadrant")


def test_ballast_multiplier_and_tilt_are_written_for_an_exact_round_trip():
    tilt = Tilt(1, np.array([0.0, 45.0, 90.0]), np.array([1.0, 0.9, 0.8]))
    meta = relative_meta(candela_multiplier=0.25, ballast_factor=0.95, tilt=tilt,
                         tilt_spec="INCLUDE", input_watts=42.0)
    d = Distribution("C", "rotational", np.array([0.0]), np.array([0.0, 45.0, 90.0]),
                     np.array([[400.0, 300.0, 10.0]]), candela_factor=0.25,
                     operating_factor=0.95, meta=meta)
    back = parse(format_ies(d, report=Report()))
    assert (back.candela_factor, back.operating_factor) == (0.25, 0.95)
    assert back.meta.input_watts == 42.0
    np.testing.assert_array_equal(back.values_stored, d.values_stored)
    np.testing.assert_array_equal(back.meta.tilt.factors, tilt.factors)
    assert back.meta.tilt.geometry == 1 and back.meta.tilt_spec == "INCLUDE"


def test_type_b_is_written_as_type_b():
    d = Distribution.from_arrays([0.0, 45.0, 90.0], [-90.0, 0.0, 90.0],
                                 [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]],
                                 photometric_type="B")
    assert d.symmetry == "lateral"
    back = parse(format_ies(d, report=Report()))
    assert back.photometric_type == "B" and back.symmetry == "lateral"
    np.testing.assert_array_equal(back.values_stored, d.values_stored)


@pytest.mark.parametrize("shape, dims, signs", [
    ("rectangular", (0.6, 0.3, 0.0), (0.3, 0.6, 0.0)),
    ("circular", (0.2, 0.2, 0.0), (-0.2, -0.2, 0.0)),
    ("vertical cylinder", (0.2, 0.2, 0.5), (-0.2, -0.2, 0.5)),
    ("sphere", (0.1, 0.1, 0.1), (-0.1, -0.1, -0.1)),
    ("horizontal cylinder along x", (1.2, 0.1, 0.1), (-0.1, 1.2, -0.1)),
    ("horizontal cylinder along y", (0.1, 1.2, 0.1), (1.2, -0.1, -0.1)),
    ("vertical circle facing x", (0.0, 0.3, 0.3), (-0.3, 0.0, -0.3)),
])
def test_luminous_opening_signs_follow_lm63_2002_table_1(shape, dims, signs):
    op = LuminousOpening(shape, *dims)
    assert opening_fields(op, units_type=2) == signs
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 0.0]], meta=ies_meta(opening=op))
    back = parse(format_ies(d, report=Report()))
    assert back.meta.opening.shape == shape
    assert np.allclose([back.meta.opening.length_m, back.meta.opening.width_m,
                        back.meta.opening.height_m], dims, rtol=1e-12)


def test_feet_are_kept_as_feet():
    op = LuminousOpening("rectangular", 0.3048 * 2, 0.3048 * 0.5, 0.0)
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 0.0]],
                                 meta=ies_meta(opening=op, units_type=1))
    line10 = ies_lines(format_ies(d, report=Report()))[6].split()
    assert line10[6:] == ["1", "0.5", "2", "0"]


def test_ies_text_encoding():
    meta = ies_meta()
    meta.keyword_lines = meta.keyword_lines + [("LUMINAIRE", "Leuchte Ä")]
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 0.0]], meta=meta)
    rep = Report()
    data = encode_ies(format_ies(d, report=rep), rep)
    assert "Leuchte \xc4".encode("cp1252") in data
    assert any("Windows-1252" in w for w in rep.warnings)
    rep2 = Report()
    assert encode_ies("[LUMINAIRE] \u4e2d\r\n", rep2) == b"[LUMINAIRE] ?\r\n"
    assert any("replaced by '?'" in w for w in rep2.warnings)


# -- EULUMDAT layout -------------------------------------------------------------------

LDT_HEAD = 26  # lines 1..26 (0-based index 25 is line 26, the number of lamp sets)


def ldt_fields(text: str) -> list[str]:
    assert text.endswith("\r\n")
    return text[:-2].split("\r\n")


@pytest.mark.parametrize("h, symmetry, isym, mc, first_planes", [
    ([0.0], "rotational", 1, 24, [0.0]),
    (np.arange(0.0, 91.0, 15.0), "quadrant", 4, 24, list(range(0, 91, 15))),
    (np.arange(0.0, 181.0, 30.0), "bilateral-c0", 2, 12, list(range(0, 181, 30))),
    (np.arange(-90.0, 91.0, 30.0), "bilateral-c90", 3, 12, [270, 300, 330, 0, 30, 60, 90]),
    (np.arange(0.0, 360.0, 45.0), "none", 0, 8, list(range(0, 360, 45))),
])
def test_ldt_isym_and_stored_planes(h, symmetry, isym, mc, first_planes):
    d = asymmetric(h, v=np.arange(0.0, 181.0, 45.0), symmetry=symmetry,
                   meta=relative_meta(lamps=1, per=2000.0))
    f = ldt_fields(format_ldt(d, report=Report()))
    assert (int(f[2]), int(f[3])) == (isym, mc)
    n_sets = int(f[25])
    start = LDT_HEAD + 6 * n_sets + 10
    c_all = [float(x) for x in f[start:start + mc]]
    assert c_all == sorted(c_all) and c_all[0] == 0 and c_all[-1] < 360
    ng = int(f[5])
    assert [float(x) for x in f[start + mc:start + mc + ng]] == [0, 45, 90, 135, 180]
    values = np.array([float(x) for x in f[start + mc + ng:]]).reshape(-1, ng)
    assert len(values) == len(first_planes)
    # stored planes in the order the table of standards.md 2.3 gives, in cd/klm: the
    # source's own plane at that angle (Isym 3 source: C270 stored as -90), x 1000 / 2000 lm
    for row, c in zip(values, first_planes):
        key = c - 360 if symmetry == "bilateral-c90" and c > 180 else c
        src = d.values_stored[np.flatnonzero(d.h_stored_deg == key)[0]]
        np.testing.assert_allclose(row, src * 1000 / 2000, rtol=1e-14)
    back = parse(format_ldt(d, report=Report()), format="ldt")
    assert back.symmetry == symmetry
    np.testing.assert_allclose(back.intensity_cd, d.intensity_cd, rtol=1e-14)


def test_ldt_uneven_angles_write_zero_steps():
    d = asymmetric([0.0, 10.0, 90.0], v=[0.0, 5.0, 20.0, 90.0], symmetry="quadrant",
                   meta=relative_meta())
    f = ldt_fields(format_ldt(d, report=Report()))
    assert float(f[4]) == 0.0 and float(f[6]) == 0.0  # Dc, Dg: not equidistant


def test_relative_ies_to_ldt_cd_per_klm_lor_and_dff():
    # 100 cd over the lower hemisphere, 2 x 1000 lm lamps: flux 200 pi lm, LOR 31.4 %
    d = Distribution.from_arrays([0.0], [0.0, 45.0, 90.0], [[100.0, 100.0, 100.0]],
                                 meta=relative_meta(lamps=2, per=1000.0, input_watts=30.0))
    f = ldt_fields(format_ldt(d, report=Report()))
    assert float(f[21]) == pytest.approx(100.0)  # DFF
    assert float(f[22]) == pytest.approx(100 * 200 * math.pi / 2000, rel=1e-9)  # LORL
    assert f[26:32] == ["2", "", "2000", "", "", "30"]  # lamp set 1
    assert [float(x) for x in f[-3:]] == [50.0, 50.0, 50.0]  # 100 cd x 1000 / 2000 lm


def test_absolute_ies_to_ldt_uses_the_integrated_flux():
    # isotropic 100 cd: 400 pi lm
    d = Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[100.0, 100.0, 100.0]])
    rep = Report()
    f = ldt_fields(format_ldt(d, report=rep))
    assert int(f[26]) == -1
    assert float(f[28]) == pytest.approx(400 * math.pi, rel=1e-11)
    assert float(f[22]) == 100.0  # LORL of absolute photometry
    assert float(f[21]) == pytest.approx(50.0)
    np.testing.assert_allclose([float(x) for x in f[-3:]], 100 * 1000 / (400 * math.pi),
                               rtol=1e-11)
    assert any("absolute photometry" in n for n in rep.notes)
    back = parse(format_ldt(d, report=Report()), format="ldt")
    np.testing.assert_allclose(back.intensity_cd, d.intensity_cd, rtol=1e-11)


def test_tilt_and_ballast_going_to_ldt_are_warned():
    tilt = Tilt(1, np.array([0.0, 90.0]), np.array([1.0, 0.5]))
    meta = relative_meta(tilt=tilt, tilt_spec="INCLUDE", ballast_factor=0.9)
    d = Distribution("C", "rotational", np.array([0.0]), np.array([0.0, 90.0]),
                     np.array([[100.0, 0.0]]), operating_factor=0.9, meta=meta)
    rep = Report()
    f = ldt_fields(format_ldt(d, report=rep))
    assert any("TILT" in w for w in rep.warnings)
    assert any("ballast factor" in w for w in rep.warnings)
    assert float(f[-2]) == pytest.approx(100 * 0.9 * 1000 / 2000)  # BF folded in


def test_ies_upper_only_data_get_a_leading_zero_gamma_with_a_note():
    d = Distribution.from_arrays([0.0], [90.0, 135.0, 180.0], [[0.0, 10.0, 20.0]])
    rep = Report()
    back = parse(format_ldt(d, report=rep), format="ldt")
    # the data are 0 at their first angle: one zero at gamma 0 keeps the model
    assert back.v_stored_deg.tolist() == [0, 90, 135, 180]
    assert any("gamma angles start at 0" in w for w in rep.notes)
    assert not rep.warnings
    # the value at 90 is 0 here, so the model is unchanged
    np.testing.assert_allclose(luminous_flux(back), luminous_flux(d), rtol=1e-12)


def test_ldt_encoding_is_cp1252_and_text_is_one_line():
    meta = ies_meta()
    meta.keywords["LUMINAIRE"] = "Straße\nzwei"
    meta.keyword_lines = meta.keyword_lines + [("LUMINAIRE", "Straße\nzwei")]
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 0.0]], meta=meta)
    rep = Report()
    data = encode_ldt(format_ldt(d, report=rep), rep)
    assert b"\r\nStra\xdfe / zwei\r\n" in data
    assert not rep.warnings or all("Windows-1252" not in w for w in rep.warnings)


def test_ldt_metadata_from_ies_keywords():
    meta = relative_meta(lamps=1, per=3000.0, opening=LuminousOpening("rectangular", 1.2, 0.2,
                                                                     0.0))
    for k, v in [("LUMINAIRE", "Panel"), ("LUMCAT", "P-1"), ("LAMP", "LED 840")]:
        meta.keywords[k] = v
        meta.keyword_lines.append((k, v))
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[300.0, 0.0]], meta=meta)
    back = parse(format_ldt(d, report=Report()), format="ldt")
    m = back.meta
    assert (m.company, m.measurement_report, m.luminaire_name, m.luminaire_number,
            m.date_user) == ("ACME", "T1", "Panel", "P-1", "2024-01-01")
    assert m.lamps[0].lamp_type == "LED 840" and m.lamps[0].flux_lm == 3000.0
    assert (m.opening.length_m, m.opening.width_m) == (1.2, 0.2)


# -- resampling ------------------------------------------------------------------------

def test_model_flux_closed_forms():
    iso = Distribution.from_arrays([0.0], [0.0, 180.0], [[1.0, 1.0]])
    assert luminous_flux(iso) == pytest.approx(4 * math.pi, rel=1e-14)
    assert output_ratios(iso).dff == pytest.approx(0.5, rel=1e-14)
    # a linear-in-gamma ramp I = gamma (rad) over 0..pi: 2 pi * integral of g sin g = 2 pi^2
    ramp = Distribution.from_arrays([0.0], [0.0, 180.0], [[0.0, math.pi]])
    assert luminous_flux(ramp) == pytest.approx(2 * math.pi ** 2, rel=1e-14)


def test_model_flux_matches_independent_quadrature():
    # dense midpoint sums of I(C, gamma) sin(gamma): independent of the cell-wise closed form
    d = asymmetric([0.0, 30.0, 90.0, 200.0, 360.0], v=[0.0, 20.0, 70.0, 120.0])
    c = np.radians(np.arange(0.125, 360.0, 0.25))
    g = np.radians(np.arange(0.05, 180.0, 0.1))
    cc, gg = np.meshgrid(c, g, indexing="ij")
    ref = float(np.sum(d.intensity(np.degrees(cc), np.degrees(gg)) * np.sin(gg))) \
        * np.radians(0.25) * np.radians(0.1)
    assert luminous_flux(d) == pytest.approx(ref, rel=2e-5)


def test_type_b_resampling_is_exact_at_coinciding_nodes_and_keeps_flux():
    h = np.array([-90.0, -45.0, 0.0, 45.0, 90.0])
    v = np.array([-90.0, -45.0, 0.0, 45.0, 90.0])
    vals = 1000 * np.cos(np.radians(h))[:, None] * np.cos(np.radians(v))[None, :] + 10
    d = Distribution.from_arrays(h, v, vals, photometric_type="B")
    r = resample_to_c(d)
    assert "C every" in r.grid_text and abs(r.flux_change) <= 2e-4
    c = r.dist
    # C0 plane, gamma g <-> H = 0, V = g; C90 plane, gamma g <-> H = g, V = 0 (g < 90)
    assert c.values_stored[0, c.v_stored_deg == 45.0][0] == pytest.approx(vals[2, 3], rel=1e-12)
    k90 = int(np.flatnonzero(c.h_stored_deg == 90.0)[0])
    assert c.values_stored[k90, c.v_stored_deg == 45.0][0] == pytest.approx(vals[3, 2],
                                                                           rel=1e-12)
    # type B with H -90..90 is dark above the horizon: the resampled grid stops at 90
    assert c.v_stored_deg[-1] == 90.0


def test_type_b_to_ldt_warns_with_the_grid():
    d = Distribution.from_arrays([0.0, 90.0], [-90.0, 0.0, 90.0], [[1.0, 2.0, 3.0],
                                                                 [1.0, 1.0, 1.0]],
                                 photometric_type="B")
    rep = Report()
    format_ldt(d, c_step_deg=10, gamma_step_deg=5, report=rep)
    w = [x for x in rep.warnings if "resampled" in x]
    assert w and "C every 10 deg, gamma every 5 deg" in w[0] and "flux" in w[0]
    rep = Report()
    back = parse(format_ldt(d, report=rep), format="ldt")
    assert any("resampled" in x for x in rep.warnings)
    assert back.meta.isym == 2  # lateral symmetry of B = bilateral about C0-C180
    assert luminous_flux(back) == pytest.approx(luminous_flux(d), rel=1e-3)


def test_detect_symmetry_and_planes():
    h = np.arange(0.0, 361.0, 30.0)
    v = np.array([0.0, 90.0])
    same = Distribution.from_arrays(h, v, np.tile([5.0, 1.0], (len(h), 1)))
    assert detect_symmetry(same) == "rotational"
    c0 = Distribution.from_arrays(h, v, np.stack([np.abs(np.sin(np.radians(h))) * 0 + np.cos(
        np.radians(h)), np.ones_like(h)], 1) + 2)
    assert detect_symmetry(c0) == "bilateral-c0"  # cos C: I(-C) = I(C) only
    p = planes(c0, "bilateral-c0", close_360=False)
    assert p.h_deg.tolist() == list(range(0, 181, 30)) and p.deviation == 0
    with pytest.raises(InputError, match="cannot store the data as quadrant"):
        planes(asymmetric([0.0, 10.0, 360.0]), "quadrant", close_360=False)


def test_writer_refuses_non_finite_values():
    # a non-finite value no longer reaches a Distribution (nor so a writer)
    with pytest.raises(InputError, match="expected finite candela values, found inf"):
        d = Distribution.from_arrays([0.0], [0.0, 90.0], [[np.inf, 0.0]])
        format_ies(d, report=Report())


# -- audit: keyword wrapping, zero-width openings, C0 != C360 --------------------------------

def test_long_keyword_values_wrap_at_spaces_within_256_for_any_keyword_length():
    # a user keyword shorter than [MORE] used to give 258-character [MORE] lines, and values
    # were cut inside words
    words = " ".join(f"w{k:03d}" for k in range(150))  # 749 characters
    meta = relative_meta()
    meta.keyword_lines = meta.keyword_lines + [("_X", words), ("OTHER", "z" * 300)]
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]], meta=meta)
    rep = Report()
    text = format_ies(d, report=rep)
    lines = ies_lines(text)
    assert max(len(ln) + 2 for ln in lines) <= 256
    k = lines.index(next(ln for ln in lines if ln.startswith("[_X] ")))
    chunk_lines = [lines[k]] + [ln for ln in lines[k + 1:k + 4] if ln.startswith("[MORE] ")]
    pieces = [ln.split("] ", 1)[1] for ln in chunk_lines]
    assert all(not p.startswith(" ") and not p.endswith(" ") for p in pieces)
    back = parse(text)
    # every break is at a space: the words are whole
    assert back.meta.keywords["_X"].split() == words.split()
    assert back.meta.keywords["_X"].replace("\n", " ") == words
    assert back.meta.keywords["OTHER"].replace("\n", "") == "z" * 300
    assert any("[_X]" in n and "[MORE]" in n for n in rep.notes)


def test_lm63_2019_keeps_long_keyword_values_on_one_line():
    long = "word " * 100 + "end"
    meta = relative_meta()
    meta.keyword_lines = meta.keyword_lines + [("LUMINAIRE", long)]
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]], meta=meta)
    text = format_ies(d, version="2019", report=Report())
    assert "[MORE]" not in text
    assert parse(text).meta.keywords["LUMINAIRE"] == long


@pytest.mark.parametrize("shape, height", [("rectangular", 0.0), ("box", 0.05)])
def test_zero_width_opening_to_ldt_is_reported(shape, height):
    # EULUMDAT line 17: width 0 means a circular luminous area
    op = LuminousOpening(shape, 1.2, 0.0, height)
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]],
                                 meta=relative_meta(opening=op))
    rep = Report()
    back = parse(format_ldt(d, report=rep), format="ldt")
    assert back.meta.opening.shape == "circular"  # what any reader makes of it
    assert any("width of 0" in w and "circular" in w for w in rep.warnings)
    # a rectangle with a width is not reported
    rep2 = Report()
    d2 = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]],
                                  meta=relative_meta(opening=LuminousOpening(shape, 1.2, 0.1,
                                                                             height)))
    format_ldt(d2, report=rep2)
    assert not any("opening" in w for w in rep2.warnings)


def test_differing_c0_and_c360_planes_going_to_ldt_are_a_warning():
    h = np.arange(0.0, 361.0, 90.0)
    vals = np.array([[100.0, 50.0], [80.0, 40.0], [60.0, 30.0], [80.0, 40.0], [120.0, 50.0]])
    d = Distribution.from_arrays(h, [0.0, 90.0], vals, meta=relative_meta())
    rep = Report()
    back = parse(format_ldt(d, report=rep), format="ldt")
    assert any("C0 and C360" in w for w in rep.warnings)
    assert back.values_stored[0, 0] == pytest.approx(110.0 * 1000 / 2000)  # the mean, cd/klm
