"""Tests of luxkit.classification: CIE flux code, BUG, cutoff, spacing criterion, luminance.

Oracles: closed forms and hand-built files whose zone lumens are known from
scipy.quad of the analytic shape.
"""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
from scipy import integrate

import luxkit
from luxkit.classification import (BUG_LIMITS_LM, bug_rating, cie_flux_code, cutoff_class,
                                   luminance_table, projected_area_m2, spacing_criterion)
from luxkit.distribution import Distribution, LampSet, LuminousOpening, Metadata
from luxkit.errors import InputError
from luxkit.photometry import summary

from conftest import REPO, read_quietly

RAD = math.pi / 180.0


def rel_meta(lamp_lm=1000.0, **kw):
    return Metadata("ies", "LM-63-2002", lamps=[LampSet(1, lamp_lm)], **kw)


# ---------------------------------------------------------------------------
# CIE flux code
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("n", [0, 1, 3])
def test_flux_code_of_cos_n_downlights(n):
    # flux in the cone 0..t is proportional to 1 - cos^(n+1) t
    g = np.arange(0.0, 90.01, 0.25)
    lamp = 10000.0
    d = Distribution.from_arrays([0.0], g, [1000 * np.cos(np.radians(g)) ** n],
                                 meta=rel_meta(lamp))
    code = cie_flux_code(d)
    for value, cos_t in ((code.n1, 0.75), (code.n2, 0.5), (code.n3, 0.25)):
        assert value == pytest.approx(100 * (1 - cos_t ** (n + 1)), abs=0.01)
    assert code.n4 == pytest.approx(100.0)
    assert code.n5 == pytest.approx(100 * 2 * math.pi * 1000 / (n + 1) / lamp, rel=1e-4)
    parts = str(code).split()
    assert len(parts) == 5 and parts[3] == "100"


def test_flux_code_with_uplight_and_absolute_photometry():
    g = np.array([0.0, 90.0, 180.0])
    d = Distribution.from_arrays([0.0], g, [[1.0, 1.0, 1.0]])  # absolute, isotropic
    code = cie_flux_code(d)
    assert (code.n1, code.n2, code.n3) == pytest.approx((25.0, 50.0, 75.0), abs=1e-9)
    assert code.n4 == pytest.approx(50.0)
    assert code.n5 == 100.0  # LOR taken as 1 for absolute photometry
    assert str(code) == "25 50 75 50 100"


# ---------------------------------------------------------------------------
# BUG: hand-built files just below and just above each threshold
# ---------------------------------------------------------------------------

C_NODES = np.array([0.0, 90.0, 180.0, 270.0, 360.0])
C_TENTS = {"F": np.array([1.0, 0.0, 0.0, 0.0, 1.0]),  # C 270 -> 0 -> 90
           "B": np.array([0.0, 0.0, 1.0, 0.0, 0.0]),  # C 90 -> 180 -> 270
           "U": np.ones(5)}
C_TENT_INTEGRAL = {"F": math.pi / 2, "B": math.pi / 2, "U": 2 * math.pi}
BANDS = {"L": (0.0, 30.0), "M": (30.0, 60.0), "H": (60.0, 80.0), "VH": (80.0, 90.0)}
ZONES = {f"{s}{b}": (s, lo, hi) for s in "FB" for b, (lo, hi) in BANDS.items()}
ZONES.update({"UL": ("U", 90.0, 100.0), "UH": ("U", 100.0, 180.0)})


def zone_file(zone: str, lumens: float) -> Distribution:
    """A distribution that puts ``lumens`` into one BUG zone and nothing elsewhere."""
    side, lo, hi = ZONES[zone]
    mid = 0.5 * (lo + hi)
    g = np.unique([0.0, lo, mid, hi, 180.0])
    tent = np.interp(g, [lo, mid, hi], [0.0, 1.0, 0.0], left=0.0, right=0.0)
    ring, _ = integrate.quad(lambda x: np.interp(x, [lo * RAD, mid * RAD, hi * RAD],
                                                 [0.0, 1.0, 0.0]) * math.sin(x),
                             lo * RAD, hi * RAD, epsabs=1e-14, epsrel=1e-13)
    scale = lumens / (C_TENT_INTEGRAL[side] * ring)
    vals = scale * C_TENTS[side][:, None] * tent[None, :]
    return Distribution.from_arrays(C_NODES, g, vals)


# which rating letter each zone drives, with its limits
ZONE_LETTERS = {zone: [(letter, limits[zone]) for letter, limits in BUG_LIMITS_LM.items()
                       if zone in limits] for zone in ZONES}


def _threshold_cases():
    for zone, letters in ZONE_LETTERS.items():
        for letter, limits in letters:
            for i, limit in enumerate(limits):
                yield pytest.param(zone, letter, i, float(limit), id=f"{zone}-{letter}{i}")


@pytest.mark.parametrize("zone,letter,index,limit", list(_threshold_cases()))
def test_bug_just_below_and_above_each_threshold(zone, letter, index, limit):
    attr = letter.lower()
    if limit > 0:
        below = bug_rating(zone_file(zone, limit * (1 - 1e-4)))
        assert getattr(below, attr) == index
        assert below.zone_lumens[zone] == pytest.approx(limit * (1 - 1e-4), rel=1e-9)
        above = bug_rating(zone_file(zone, limit * (1 + 1e-4)))
    else:
        assert getattr(bug_rating(zone_file(zone, 0.0)), attr) == 0
        above = bug_rating(zone_file(zone, 1e-3))
    assert getattr(above, attr) == index + 1
    # the other zones are dark, and letters the zone does not drive stay 0
    others = {z: v for z, v in above.zone_lumens.items() if z != zone}
    assert max(others.values()) == pytest.approx(0.0, abs=1e-9)
    driven = {lt for lt, _ in ZONE_LETTERS[zone]}
    for lt in "BUG":
        if lt not in driven:
            assert getattr(above, lt.lower()) == 0


@pytest.mark.parametrize("zone", ["FL", "FM"])
def test_bug_forward_low_and_mid_zones_rate_nothing(zone):
    r = bug_rating(zone_file(zone, 50000.0))
    assert (r.b, r.u, r.g) == (0, 0, 0)
    assert r.zone_lumens[zone] == pytest.approx(50000.0, rel=1e-9)


def test_bug_quadrilateral_luminaires_use_fh_limits_for_bh():
    # rotational: FH = BH = 900 lm. BH limits (500, 1000): G2; FH limits (660, 1800): G1
    g = np.array([0.0, 60.0, 70.0, 80.0, 180.0])
    ring, _ = integrate.quad(lambda x: np.interp(x, [60 * RAD, 70 * RAD, 80 * RAD], [0, 1, 0])
                             * math.sin(x), 60 * RAD, 80 * RAD, epsabs=1e-14)
    vals = 1800.0 / (2 * math.pi * ring) * np.array([[0.0, 0.0, 1.0, 0.0, 0.0]])
    d = Distribution.from_arrays([0.0], g, vals)
    auto = bug_rating(d)
    assert auto.zone_lumens["BH"] == pytest.approx(900.0, rel=1e-9)
    assert auto.zone_lumens["FH"] == pytest.approx(900.0, rel=1e-9)
    assert auto.g == 1 and auto.b == 2
    assert bug_rating(d, quadrilateral=False).g == 2
    assert str(auto) == "B2 U0 G1"


def test_bug_forward_direction_can_be_turned_for_cie_road_data():
    d = zone_file("FH", 1000.0)  # light around C0
    assert bug_rating(d).zone_lumens["FH"] == pytest.approx(1000.0, rel=1e-9)
    turned = bug_rating(d, forward_c_deg=180.0)
    assert turned.zone_lumens["BH"] == pytest.approx(1000.0, rel=1e-9)
    # street side C90: the light at C0 is split evenly between the two sides
    side = bug_rating(d, forward_c_deg=90.0)
    assert side.zone_lumens["FH"] == pytest.approx(500.0, rel=1e-9)
    assert side.zone_lumens["BH"] == pytest.approx(500.0, rel=1e-9)


def test_bug_from_an_ies_file_with_relative_photometry():
    # a Lambertian 1000 cd downlight: BM = 1000 pi (sin^2 60 - sin^2 30)/2 = 785 lm
    g = np.arange(0.0, 90.1, 0.5)
    cd = 1000.0 * np.cos(np.radians(g))
    text = "\r\n".join(["IESNA:LM-63-2002", "[TEST] t", "TILT=NONE",
                        f"1 5000 1 {len(g)} 1 1 2 0 0 0", "1 1 50",
                        " ".join(map(repr, g.tolist())), "0", " ".join(map(repr, cd.tolist()))])
    d = luxkit.parse(text, format="ies")
    r = bug_rating(d)
    assert r.zone_lumens["BM"] == pytest.approx(1000 * math.pi * 0.5 / 2, rel=1e-4)
    assert r.zone_lumens["FVH"] == pytest.approx(1000 * math.pi * (1 - math.sin(80 * RAD) ** 2)
                                                 / 2, rel=1e-3)
    assert str(r) == "B1 U0 G1"
    assert summary(d)["bug_rating"] == "B1 U0 G1"


@pytest.mark.parametrize("ptype", ["B", "A"])
def test_bug_zones_of_types_a_b(ptype):
    # Lambertian about nadir with a cos C asymmetry, sampled on a 1-degree B/A grid:
    # I = I0 cos g (1 + a sin g cos C); forward FL..FVH = I0 [(pi/2) S2 + a (2/3) S3]
    from luxkit import geometry

    i0, a = 1000.0, 0.6
    h = np.arange(-90.0, 90.1, 1.0) if ptype == "B" else np.arange(-180.0, 180.1, 1.0)
    v = np.arange(-90.0, 90.1, 1.0)
    dirs = geometry.direction_from_angles(ptype, h[:, None], v[None, :])
    cg = np.clip(-dirs[..., 2], 0.0, None)
    sg_cosc = dirs[..., 0]
    vals = i0 * cg * (1 + a * sg_cosc)
    d = Distribution.from_arrays(h, v, vals, photometric_type=ptype, symmetry="none")
    r = bug_rating(d)
    for band, (lo, hi) in BANDS.items():
        s2 = math.sin(hi * RAD) ** 2 - math.sin(lo * RAD) ** 2
        s3 = math.sin(hi * RAD) ** 3 - math.sin(lo * RAD) ** 3
        fwd = i0 * (math.pi / 2 * s2 + a * 2 / 3 * s3)
        back = i0 * (math.pi / 2 * s2 - a * 2 / 3 * s3)
        assert r.zone_lumens["F" + band] == pytest.approx(fwd, rel=2e-3), band
        assert r.zone_lumens["B" + band] == pytest.approx(back, rel=2e-3), band


# ---------------------------------------------------------------------------
# IES cutoff classes
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("i80,i90,expected", [
    (100.0, 0.0, "full cutoff"),
    (100.1, 0.0, "semi-cutoff"),
    (100.0, 25.0, "cutoff"),
    (100.0, 25.1, "semi-cutoff"),
    (200.0, 50.0, "semi-cutoff"),
    (200.1, 50.0, "non-cutoff"),
    (150.0, 50.1, "non-cutoff"),
])
def test_cutoff_classes_at_their_limits(i80, i90, expected):
    # 2000 lamp lumens: cd/klm = cd / 2
    g = np.array([0.0, 60.0, 80.0, 90.0])
    vals = np.array([[4000.0, 2000.0, 2 * i80, 2 * i90]])
    d = Distribution.from_arrays([0.0], g, vals, meta=rel_meta(2000.0))
    assert cutoff_class(d) == expected


def test_cutoff_sees_the_model_between_samples():
    # no sample at or above 80 is bright, but the model is 1000/3 cd/klm at exactly 80
    g = np.array([0.0, 70.0, 85.0, 90.0])
    d = Distribution.from_arrays([0.0], g, [[1000.0, 1000.0, 0.0, 0.0]], meta=rel_meta())
    assert cutoff_class(d) == "non-cutoff"
    d2 = Distribution.from_arrays([0.0], g, [[1000.0, 250.0, 0.0, 0.0]], meta=rel_meta())
    assert cutoff_class(d2) == "full cutoff"  # 250/3 = 83 cd/klm at 80


def test_cutoff_uplight_counts_and_absolute_photometry_uses_luminaire_flux():
    g = np.array([0.0, 90.0, 180.0])
    up = Distribution.from_arrays([0.0], g, [[1000.0, 0.0, 30.0]], meta=rel_meta())
    assert cutoff_class(up) == "semi-cutoff"  # 30 cd/klm straight up
    # absolute isotropic source: I / flux * 1000 = 1000 / (4 pi) = 79.6 cd/klm everywhere
    iso = Distribution.from_arrays([0.0], g, [[1.0, 1.0, 1.0]])
    assert cutoff_class(iso) == "non-cutoff"


# ---------------------------------------------------------------------------
# spacing criterion
# ---------------------------------------------------------------------------

def sc_closed_form(n, k):
    # I0 cos^n t = I0 / (k cos^3 t)  ->  cos t = k^(-1/(n+3))
    return 2 * math.tan(math.acos(k ** (-1.0 / (n + 3))))


@pytest.mark.parametrize("n", [0, 1, 4])
def test_spacing_criterion_closed_forms(n):
    g = np.arange(0.0, 90.1, 0.5)
    d = Distribution.from_arrays([0.0], g, [np.cos(np.radians(g)) ** n])
    sc = spacing_criterion(d)
    assert sc.c0_c180 == pytest.approx(sc_closed_form(n, 2), abs=2e-4)
    assert sc.c90_c270 == pytest.approx(sc_closed_form(n, 2), abs=2e-4)
    assert sc.diagonal == pytest.approx(sc_closed_form(n, 4), abs=2e-4)
    if n == 1:
        assert sc.c0_c180 == pytest.approx(1.287, abs=1e-3)  # standards.md appendix A
    if n == 0:
        assert sc.c0_c180 == pytest.approx(1.533, abs=1e-3)


def test_spacing_criterion_per_plane_of_an_elliptic_beam():
    c = np.arange(0.0, 90.1, 5.0)
    g = np.arange(0.0, 90.1, 0.25)
    n = 2 * np.cos(np.radians(c)) ** 2 + 8 * np.sin(np.radians(c)) ** 2
    d = Distribution.from_arrays(c, g, np.cos(np.radians(g))[None, :] ** n[:, None])
    sc = spacing_criterion(d)
    assert sc.c0_c180 == pytest.approx(sc_closed_form(2, 2), abs=1e-3)
    assert sc.c90_c270 == pytest.approx(sc_closed_form(8, 2), abs=1e-3)
    assert sc.diagonal == pytest.approx(sc_closed_form(5, 4), abs=1e-3)


def test_spacing_criterion_needs_light_at_nadir():
    d = Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[0.0, 0.0, 1.0]])
    with pytest.raises(InputError, match="nadir"):
        spacing_criterion(d)


# ---------------------------------------------------------------------------
# luminance and projected area
# ---------------------------------------------------------------------------

def with_opening(shape, l, w, h, vals=None, g=None):
    g = np.arange(0.0, 90.1, 5.0) if g is None else g
    vals = np.full((1, len(g)), 100.0) if vals is None else vals
    return Distribution.from_arrays([0.0], g, vals, meta=Metadata(
        "ies", "LM-63-2002", opening=LuminousOpening(shape, l, w, h)))


@pytest.mark.parametrize("shape,dims,area_fn", [
    ("rectangular", (0.6, 0.3, 0.0), lambda c, g: 0.18 * math.cos(g)),
    ("box", (0.6, 0.3, 0.1), lambda c, g: 0.18 * math.cos(g) + 0.03 * math.sin(g) * abs(math.cos(c))
     + 0.06 * math.sin(g) * abs(math.sin(c))),
    ("circular", (0.2, 0.2, 0.0), lambda c, g: math.pi * 0.01 * math.cos(g)),
    ("vertical cylinder", (0.2, 0.2, 0.5),
     lambda c, g: 0.2 * 0.5 * math.sin(g) + math.pi * 0.01 * math.cos(g)),
    ("sphere", (0.2, 0.2, 0.2), lambda c, g: math.pi * 0.01),
    ("horizontal cylinder along x", (1.0, 0.1, 0.1),
     lambda c, g: 0.1 * math.hypot(math.sin(g) * math.sin(c), math.cos(g))
     + math.pi * 0.0025 * math.sin(g) * abs(math.cos(c))),
    ("vertical circle facing x", (0.0, 0.2, 0.2),
     lambda c, g: math.pi * 0.01 * math.sin(g) * abs(math.cos(c))),
])
def test_projected_area_closed_forms(shape, dims, area_fn):
    d = with_opening(shape, *dims)
    for c in (0.0, 30.0, 90.0, 200.0):
        for g in (0.0, 45.0, 70.0, 90.0):
            got = float(projected_area_m2(d, c, g))
            assert got == pytest.approx(area_fn(c * RAD, g * RAD), abs=1e-12), (c, g)


def test_luminance_table_of_a_lambertian_panel_is_uniform():
    g = np.arange(0.0, 90.1, 5.0)
    d = with_opening("rectangular", 0.6, 0.6, 0.0, vals=[1000 * np.cos(np.radians(g))], g=g)
    t = luminance_table(d)
    assert t.luminance_cd_m2.shape == (4, 9)
    np.testing.assert_allclose(t.luminance_cd_m2, 1000 / 0.36, rtol=1e-12)
    assert set(t.as_dict()) == {"C0", "C90", "C180", "C270"}


def test_luminance_table_ldt_side_faces():
    # luminous area 500 x 250 mm with a 100 mm high luminous C0 face only
    text_lines = ["t", "1", "1", "4", "90", "19", "5", "r", "n", "no", "f", "d",
                  "600", "300", "100", "500", "250", "100", "0", "0", "0", "100", "100", "1",
                  "0", "1", "1", "LED", "1000", "3000K", "80", "10"]
    text_lines += ["0.5"] * 10 + ["0", "90", "180", "270"]
    text_lines += [str(5 * k) for k in range(19)] + ["500"] * 19
    d = luxkit.parse("\n".join(text_lines) + "\n", format="ldt")
    t = luminance_table(d, gamma_deg=[60.0])
    s, co = math.sin(60 * RAD), math.cos(60 * RAD)
    by = dict(zip(t.c_deg.tolist(), t.luminance_cd_m2[:, 0].tolist()))
    assert by[0.0] == pytest.approx(500.0 / (0.5 * 0.25 * co + 0.25 * 0.1 * s), rel=1e-9)
    assert by[180.0] == pytest.approx(500.0 / (0.5 * 0.25 * co), rel=1e-9)
    assert by[90.0] == pytest.approx(500.0 / (0.5 * 0.25 * co), rel=1e-9)


def test_luminance_table_needs_an_area():
    d = with_opening("point", 0.0, 0.0, 0.0)
    with pytest.raises(InputError, match="luminous area"):
        luminance_table(d)


def test_projected_area_broadcasts_and_bad_arguments_are_input_errors():
    d = with_opening("box", 0.6, 0.3, 0.1)
    c = np.array([0.0, 45.0, 90.0])
    g = np.array([10.0, 50.0])
    grid = projected_area_m2(d, c[:, None], g[None, :])
    assert grid.shape == (3, 2)
    for i, ci in enumerate(c):
        for j, gj in enumerate(g):
            assert float(projected_area_m2(d, ci, gj)) == grid[i, j]
    with pytest.raises(InputError, match="forward_c_deg"):
        bug_rating(d, forward_c_deg="north")
    with pytest.raises(InputError, match="gamma_deg"):
        luminance_table(d, gamma_deg=[45.0, float("nan")])


# ---------------------------------------------------------------------------
# audit additions
# ---------------------------------------------------------------------------

def test_cutoff_is_per_operating_lamp_lumens_under_a_ballast_factor():
    # 120 cd/klm at 80 deg at test conditions (semi-cutoff). A ballast factor of 0.5
    # halves candela and lamp lumens alike: cd per 1000 lamp lumens, hence the
    # class, do not change
    g = np.array([0.0, 80.0, 90.0])
    vals = [[1000.0, 120.0, 0.0]]
    meta = rel_meta(1000.0, ballast_factor=0.5)
    d = Distribution(photometric_type="C", symmetry="rotational", h_stored_deg=np.array([0.0]),
                     v_stored_deg=g, values_stored=np.array(vals), operating_factor=0.5,
                     meta=meta)
    assert cutoff_class(d) == "semi-cutoff"
    assert cutoff_class(d.with_ballast(False)) == "semi-cutoff"


def test_projected_area_of_a_round_ldt_luminous_area_with_side_heights():
    # a circular luminous area of 200 mm with 50 mm luminous sides all round is a
    # vertical cylinder: A_p = (pi/4) D^2 |cos g| + D h sin g, the same for every C
    text_lines = ["t", "1", "1", "4", "90", "19", "5", "r", "n", "no", "f", "d",
                  "300", "0", "100", "200", "0", "50", "50", "50", "50", "100", "100", "1",
                  "0", "1", "1", "LED", "1000", "3000K", "80", "10"]
    text_lines += ["0.5"] * 10 + ["0", "90", "180", "270"]
    text_lines += [str(5 * k) for k in range(19)] + ["500"] * 19
    d = luxkit.parse("\n".join(text_lines) + "\n", format="ldt")
    for c in (0.0, 30.0, 45.0, 90.0, 135.0, 250.0):
        for g in (0.0, 40.0, 75.0, 90.0):
            expected = (math.pi / 4 * 0.2 ** 2 * abs(math.cos(g * RAD))
                        + 0.2 * 0.05 * math.sin(g * RAD))
            assert float(projected_area_m2(d, c, g)) == pytest.approx(expected, abs=1e-12), (c, g)


def test_bug_of_relative_and_absolute_photometry_agree_in_lumens():
    # the same real candela, once relative to 2 x 3000 lm lamps (IES values are candela
    # either way; EULUMDAT cd/klm x 6 klm), once absolute: the zone lumens are equal
    g = np.arange(0.0, 180.1, 5.0)
    cd = np.where(g < 90.0, 800.0 * np.cos(np.radians(g)), 20.0)  # 20 cd from 90 up

    def ies(lumens_per_lamp, n):
        lines = ["IESNA:LM-63-2002", "[TEST] t", "TILT=NONE",
                 f"{n} {lumens_per_lamp} 1 {len(g)} 1 1 2 0 0 0", "1 1 50",
                 " ".join(map(repr, g.tolist())), "0", " ".join(map(repr, cd.tolist()))]
        return luxkit.parse("\r\n".join(lines), format="ies")

    rel, absolute = ies(3000, 2), ies(-1, 1)
    assert not rel.is_absolute and absolute.is_absolute
    zr, za = bug_rating(rel).zone_lumens, bug_rating(absolute).zone_lumens
    for zone in zr:
        assert zr[zone] == pytest.approx(za[zone], rel=1e-12, abs=1e-9), zone
    # UL: 20 cd over 90..100: 2 pi 20 (cos 90 - cos 100)
    assert zr["UL"] == pytest.approx(2 * math.pi * 20 * math.cos(80 * RAD), rel=1e-9)
    assert str(bug_rating(rel)) == str(bug_rating(absolute))


# ---------------------------------------------------------------------------
# BUG quadrilateral rule and IES lateral type on measured-like data (issue 22, item 10)
# ---------------------------------------------------------------------------

SQUARE_C = np.arange(0.0, 181.0, 5.0)              # stored C0-C180, as Lithonia's files
SQUARE_G = np.append(np.arange(0.0, 90.01, 2.5), 180.0)


def square_reflector(dip_deg=None, bh_lm=3000.0) -> Distribution:
    """A Type V-square area luminaire as a goniophotometer measures one: 1 cd up to 60 deg,
    a high-angle band peaking at 70 deg (2 cd, four-fold, x (1 + 0.12 cos 4C)) with a
    plane-to-plane ripple of 10 % of the peak (sin 7C: not four-fold plane by plane), dark
    from 80 deg. ``dip_deg``: C planes (C0..C180 side) whose band peak is cut to 0.4 cd, so
    they never reach half the maximum. Scaled so that BH holds ``bh_lm``."""
    c = SQUARE_C
    peak = 2.0 * (1.0 + 0.12 * np.cos(np.radians(4 * c))) + 0.2 * np.sin(np.radians(7 * c))
    if dip_deg is not None:
        peak = np.where((c >= dip_deg[0]) & (c <= dip_deg[1]), 0.4, peak)
    g = SQUARE_G
    band = np.interp(g, [0.0, 60.0, 70.0, 80.0, 90.0, 180.0], [1.0, 1.0, 1.0, 0.0, 0.0, 0.0])
    bump = np.interp(g, [0.0, 60.0, 70.0, 80.0, 180.0], [0.0, 0.0, 1.0, 0.0, 0.0])
    cd = band[None, :] + (peak[:, None] - 1.0) * bump[None, :]
    unit = Distribution.from_arrays(c, g, cd)
    scale = bh_lm / bug_rating(unit, quadrilateral=False).zone_lumens["BH"]
    return Distribution.from_arrays(c, g, cd * scale)


def test_a_measured_square_reflector_is_type_vs_and_rated_with_the_fh_limits():
    # Lithonia KSF2 400S R5S ("TYPE VS ... B5 - U0 - G3"): its candela values differ by 26 %
    # of the peak a quarter turn apart, so the old candela test called it asymmetric (IV, G5)
    d = square_reflector()
    assert luxkit.photometry.ies_classification(d).ies_type == "VS"
    assert luxkit.photometry.is_quadrilateral(d)
    r = bug_rating(d)
    assert r.zone_lumens["BH"] == pytest.approx(3000.0, rel=1e-9)
    assert r.zone_lumens["FH"] == pytest.approx(3000.0, rel=0.05)
    # TM-15-11 Addendum A: BH 3000 lm is G4 under the BH limits (2500 < 3000 <= 5000) and G2
    # under the FH limits that quadrilateral (Type V / VS) luminaires take (1800 < 3000 <= 5000)
    assert r.g == 2
    strict = bug_rating(d, quadrilateral=False)
    assert (strict.g, strict.limiting["G"]) == (4, "BH")


def test_a_square_reflector_with_a_dark_plane_is_a_two_way_type():
    # Lithonia KSF2 250M R5S (PROBE) ("TYPE IV ... G4"): the same square reflector, but
    # planes around C15 never reach half the maximum, so the trace does not surround the
    # luminaire: typed by its street side (IV), BH keeps its own glare limits
    d = square_reflector(dip_deg=(10.0, 20.0))
    road = luxkit.photometry.ies_classification(d)
    assert road.ies_type == "IV"
    assert not luxkit.photometry.is_quadrilateral(d)
    assert bug_rating(d).g == 4


def test_a_lobe_elongated_along_the_road_is_not_quadrilateral():
    # Lithonia MR1 2/42TRT SR3 HS ("TYPE I"): every plane reaches half the maximum, but the
    # trace reaches 2.9 MH along the road and 1.0 MH across it, not alike in four directions
    g = np.append(np.degrees(np.arctan(np.arange(0.0, 6.01, 0.05))), 180.0)
    c = np.arange(0.0, 181.0, 5.0)
    r = np.tan(np.radians(np.minimum(g, 89.999)))
    cc, ss = np.cos(np.radians(c)), np.sin(np.radians(c))
    reach = 1.0 / np.sqrt((cc / 0.95) ** 2 + (ss / 2.9) ** 2)  # ellipse: 0.95 MH x 2.9 MH
    cd = np.where(g[None, :] <= 90, np.clip(1.0 - 0.5 * r[None, :] / reach[:, None], 0, 1), 0)
    d = Distribution.from_arrays(c, g, cd)
    road = luxkit.photometry.ies_classification(d)
    assert road.lateral_reach_mh == pytest.approx(0.95, abs=0.01)
    assert road.ies_type == "I"
    assert not luxkit.photometry.is_quadrilateral(d)


def test_a_forward_throw_trace_enclosing_the_pole_is_not_type_vs():
    # Lithonia KVE2 250M ASY ("TYPE IV, MEDIUM, SEMICUTOFF"): every plane reaches half the
    # maximum and the farthest reaches street / house / along the road are alike (3.8, 4.4,
    # 3.8 MH), but the lobes near the street-side diagonals (C +-45: 5.4 MH) face 2.4 MH on
    # the house side behind them: not symmetric, so typed by its street side, not VS
    c = np.arange(0.0, 181.0, 5.0)
    g = np.append(np.degrees(np.arctan(np.arange(0.0, 8.01, 0.05))), 180.0)

    def bump(centre):
        return np.where(np.abs(c - centre) < 20.0, np.cos(np.radians(c - centre) * 4.5) ** 2, 0)

    reach = 2.4 + 3.0 * bump(45.0) + 2.0 * bump(180.0)
    u = np.tan(np.radians(np.minimum(g, 89.999)))[None, :] / reach[:, None]
    cd = np.where(g[None, :] < 90, 1.0 / (1.0 + u ** 4), 0.0)  # half maximum at u = 1
    d = Distribution.from_arrays(c, g, cd)
    trace = luxkit.photometry.half_maximum_trace(d)
    assert trace.reach_mh.min() == pytest.approx(2.4, abs=0.01)
    road = luxkit.photometry.ies_classification(d)
    assert road.lateral_reach_mh == pytest.approx(2.4, abs=0.05)
    assert road.ies_type == "III"
    assert not luxkit.photometry.is_quadrilateral(d)
    # the same trace made symmetric (C45 <-> C225 alike: lobes on all four diagonals) is VS
    sym = 2.4 + 3.0 * (bump(45.0) + bump(135.0)) + 2.0 * (bump(0.0) + bump(180.0))
    u = np.tan(np.radians(np.minimum(g, 89.999)))[None, :] / sym[:, None]
    d = Distribution.from_arrays(c, g, np.where(g[None, :] < 90, 1.0 / (1.0 + u ** 4), 0.0))
    assert luxkit.photometry.ies_classification(d).ies_type == "VS"


def two_half_ellipses(street_mh, house_mh, road_mh) -> Distribution:
    """A trace that surrounds the pole: half ellipses street x road and house x road (MH)."""
    c = np.arange(0.0, 181.0, 5.0)
    g = np.append(np.degrees(np.arctan(np.arange(0.0, 6.01, 0.02))), 180.0)
    cc, ss = np.cos(np.radians(c)), np.sin(np.radians(c))
    across = np.where(cc >= 0, street_mh, house_mh)
    reach = 1.0 / np.sqrt((cc / across) ** 2 + (ss / road_mh) ** 2)
    u = np.tan(np.radians(np.minimum(g, 89.999)))[None, :] / reach[:, None]
    return Distribution.from_arrays(c, g, np.where(g[None, :] < 90, 1.0 / (1.0 + u ** 4), 0.0))


@pytest.mark.parametrize("street, house, road", [
    (1.21, 0.95, 1.00),    # Lithonia KAC 400M FP: declared "TYPE II" (street 1.27 x house)
    (1.61, 1.14, 1.15),    # KAC 400M DP PULSE START: declared "TYPE II" (1.41 x)
    (0.91, 1.05, 0.96),    # KAC 175M FP: declared "TYPE VS" (house 1.15 x street)
    (2.60, 3.49, 2.92),    # AS1 42TRT SR5S: declared "TYPE VS" (house 1.34 x street)
])
def test_a_surrounding_symmetric_trace_is_type_vs_whatever_its_street_house_ratio(street, house,
                                                                                  road):
    # RP-8's Type V / VS ("essentially the same candlepower at all lateral angles") gives no
    # number for the street / house reaches, and luxkit sets none (docs/classification.md: a
    # 1.2:1 tolerance fitted to the first two Lithonia cases failed on the held-out files, the
    # last case). These traces surround the pole, four-fold and symmetric within 2:1.
    road_class = luxkit.photometry.ies_classification(two_half_ellipses(street, house, road))
    assert road_class.lateral_reach_mh == pytest.approx(street, abs=0.02)
    assert road_class.house_reach_mh == pytest.approx(house, abs=0.02)
    assert road_class.ies_type == "VS"


LITHONIA = REPO.parent / "shared" / "photometry" / "lithonia"


def _declared_rows():
    manifest = LITHONIA / "MANIFEST.tsv"
    if not manifest.is_file():
        return []
    with manifest.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh, delimiter="\t"))


#: The sample's documented differences (docs/classification.md). Type: Lithonia types the KAC
#: 400M traces (surrounding, four-fold, symmetric within 2:1; street reach 1.27-1.41 x the
#: house side) Type II, luxkit VS; three square reflectors declared VS leave C planes below half
#: the maximum (KVE3 750S R5S: 26 planes, its 750M / 1000M R5S siblings as dark are declared
#: III; AS2 / AST2 250S SR5S, one test: 128 planes). BUG: the KAC 400M FP PULSE START and AS2 /
#: AST2 250S SR5S G follow from that type (the BH zone's limits); three files' 80-90 deg zone is
#: just over a G limit (BVH 388 / 350, FVH 536 / 500, FVH 365 / 350 lm).
KNOWN_TYPE_DIFFERENCES = {"KAC_400M_FP_(PROBE).ies", "KAC_400M_FP_(PULSE_START).ies",
                          "KAC_400M_DP_(PULSE_START).ies", "KVE3_750S_R5S.ies",
                          "AS2_250S_SR5S.ies", "AST2_250S_SR5S.ies"}
KNOWN_BUG_DIFFERENCES = {"KAC_400M_FP_(PULSE_START).ies", "KAC_400M_DP_(PULSE_START).ies",
                         "KAC_400S_DP.ies", "MRT2_400S_SR4W_HS.ies",
                         "AS2_250S_SR5S.ies", "AST2_250S_SR5S.ies"}


@pytest.mark.skipif(not _declared_rows(), reason="the Lithonia sample is not present")
def test_bug_and_lateral_type_agree_with_lithonia_declarations():
    # Lithonia's [DISTRIBUTION] keyword declares both (e.g. "TYPE VS, FULL CUTOFF, BUG
    # RATING: B5 - U0 - G3"); benchmarks/compare_declared_classes.py lists the differences.
    # Every difference must be a documented one, and the type agrees on >= 97 % of the files
    bug_n = type_n = 0
    bug_bad, type_bad = set(), set()
    for row in _declared_rows():
        d = read_quietly(LITHONIA / row["path"])
        name = row["path"].rsplit("/", 1)[-1]
        if row["declared_bug"]:
            bug_n += 1
            if str(bug_rating(d)) != row["declared_bug"]:
                bug_bad.add(name)
        if row["declared_type"]:
            road = luxkit.photometry.ies_classification(d)
            type_n += 1
            if road is None or road.ies_type != row["declared_type"]:
                type_bad.add(name)
    assert bug_bad <= KNOWN_BUG_DIFFERENCES, f"BUG differs on {sorted(bug_bad)} of {bug_n}"
    assert type_bad <= KNOWN_TYPE_DIFFERENCES, f"type differs on {sorted(type_bad)} of {type_n}"
    assert type_n - len(type_bad) >= 0.97 * type_n
    assert bug_n - len(bug_bad) >= 0.97 * bug_n
