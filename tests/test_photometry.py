"""Tests of luxkit.photometry (flux, zones, ratios, beam angles, scaling) and of the
intensity model it integrates (luxkit.distribution.Distribution.intensity).

Oracles are closed forms (integrals done by hand or by scipy.quad on the analytic
function), never earlier output of the code.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, optimize

import luxkit
from luxkit import geometry
from luxkit.distribution import Distribution, LampSet, Metadata
from luxkit.errors import InputError
from luxkit.photometry import (beam_angles, efficacy_lm_per_w, luminous_flux, output_ratios,
                               rescale, summary, tilted, zonal_lumens)

from conftest import corpus_params

RAD = math.pi / 180.0


# ---------------------------------------------------------------------------
# tiny file formatters (IES LM-63-2002 and EULUMDAT), independent of luxkit's writers
# ---------------------------------------------------------------------------

def _nums(values) -> str:
    return " ".join(repr(float(x)) for x in np.ravel(values))


def ies_text(h_deg, v_deg, candela, *, photometric_type="C", lumens_per_lamp=-1.0, n_lamps=1,
             multiplier=1.0, ballast=1.0, second=1.0, watts=0.0, version="IESNA:LM-63-2002",
             dims_m=(0.0, 0.0, 0.0), tilt="NONE", tilt_block=()):
    """LM-63 text; ``candela`` (n_h, n_v) are the numbers written to the file."""
    h = np.atleast_1d(np.asarray(h_deg, dtype=float))
    v = np.atleast_1d(np.asarray(v_deg, dtype=float))
    cd = np.asarray(candela, dtype=float).reshape(len(h), len(v))
    w, l, ht = dims_m
    code = {"C": 1, "B": 2, "A": 3}[photometric_type]
    lines = [version] if version else []
    lines += ["[TEST] photometry test", "[TESTLAB] luxkit", "[ISSUEDATE] 2024-01-01",
              "[MANUFAC] luxkit", f"TILT={tilt}", *tilt_block,
              f"{n_lamps} {lumens_per_lamp!r} {multiplier!r} {len(v)} {len(h)} {code} 2 "
              f"{w!r} {l!r} {ht!r}",
              f"{ballast!r} {second!r} {watts!r}", _nums(v), _nums(h)]
    lines += [_nums(row) for row in cd]
    return "\r\n".join(lines) + "\r\n"


def ldt_planes(isym, c_all):
    """Stored C planes of an Isym in file order (Isym 3: C270 -> 360/0 -> C90)."""
    c = np.asarray(c_all, dtype=float)
    if isym == 0:
        return c
    if isym == 1:
        return c[:1]
    if isym == 2:
        return c[c <= 180.0 + 1e-9]
    if isym == 4:
        return c[c <= 90.0 + 1e-9]
    return np.concatenate([c[c >= 270.0 - 1e-9], c[c <= 90.0 + 1e-9]])


def ldt_text(isym, c_all, gamma_deg, cd_per_klm, *, lamp_flux_lm=1000.0, n_lamps=1, watts=10.0,
             lorl_pct=100.0, dff_pct=100.0, area_mm=(0.0, 0.0), heights_mm=(0, 0, 0, 0)):
    """EULUMDAT text; ``cd_per_klm(c_deg, gamma_deg)`` gives the values written."""
    c_all = np.asarray(c_all, dtype=float)
    g = np.asarray(gamma_deg, dtype=float)
    dc = c_all[1] - c_all[0] if len(c_all) > 1 else 0.0
    if len(c_all) > 1 and not np.allclose(np.diff(c_all), dc):
        dc = 0.0
    dg = g[1] - g[0]
    if not np.allclose(np.diff(g), dg):
        dg = 0.0
    lines = ["luxkit test", "1" if isym == 1 else "3", str(isym), str(len(c_all)), f"{dc:g}",
             str(len(g)), f"{dg:g}", "report", "luminaire", "number", "file", "date",
             "600", "600", "100", f"{area_mm[0]:g}", f"{area_mm[1]:g}",
             *(f"{x:g}" for x in heights_mm), f"{dff_pct:g}", f"{lorl_pct:g}", "1", "0",
             "1", str(n_lamps), "LED", repr(float(lamp_flux_lm)), "3000K", "80",
             repr(float(watts))]
    lines += ["0.5"] * 10
    lines += [repr(float(x)) for x in c_all] + [repr(float(x)) for x in g]
    for c in ldt_planes(isym, c_all):
        lines += [repr(float(x)) for x in cd_per_klm(np.full(len(g), c % 360.0), g)]
    return "\r\n".join(lines) + "\r\n"


def parse(text, fmt):
    return luxkit.parse(text, format=fmt, source=f"test.{fmt}")


# ---------------------------------------------------------------------------
# analytic distributions and their flux
# ---------------------------------------------------------------------------

def tri(c_deg):
    """Piecewise-linear in C with knots at 0, 90, 180, 270: symmetric about both planes."""
    return np.abs(np.mod(c_deg, 180.0) - 90.0) / 90.0


def linear_ring(g_deg, p=2.0, q=3.0):
    return p + q * np.radians(g_deg)


def exact_model_function(c_deg, g_deg, r=0.5, top=180.0):
    """(p + q g)(1 + r tri(C)) for g <= top, else 0: bilinear on grids with the knots."""
    return np.where(g_deg <= top + 1e-12, linear_ring(g_deg) * (1.0 + r * tri(c_deg)), 0.0)


def exact_model_flux(r=0.5, top=180.0, p=2.0, q=3.0):
    t = top * RAD
    ring = p * (1 - math.cos(t)) + q * (math.sin(t) - t * math.cos(t))
    return ring * (2 * math.pi + r * math.pi)  # integral of 1 + r tri(C) over C is 2 pi + r pi


def cos_n(g_deg, n):
    return np.where(g_deg <= 90.0, np.cos(np.radians(np.minimum(g_deg, 90.0))) ** n, 0.0)


def asym(c_deg, g_deg, a=0.4, b=0.3):
    g = np.radians(np.minimum(g_deg, 90.0))
    c = np.radians(c_deg)
    return np.where(g_deg <= 90.0, np.cos(g) * (1 + a * np.sin(g) * np.cos(c)
                                                 + b * np.sin(g) * np.sin(c)), 0.0)


UNIFORM_G = np.arange(0.0, 180.1, 2.5)
UNEVEN_G = np.array([0.0, 0.7, 2.0, 3.5, 6.0, 9.0, 13.0, 17.5, 22.0, 27.0, 33.0, 38.0, 45.0,
                     51.0, 57.5, 63.0, 70.0, 75.0, 80.0, 84.5, 88.0, 90.0, 96.0, 105.0, 118.0,
                     130.0, 141.0, 152.0, 163.0, 171.0, 176.5, 180.0])


def c_set(symmetry, uneven):
    """Stored C angles for a symmetry, containing the knots 0/90/180/270 of tri()."""
    if symmetry == "rotational":
        return np.array([0.0])
    if uneven:
        q = np.array([0.0, 7.0, 20.0, 33.0, 50.0, 71.0, 90.0])
    else:
        q = np.arange(0.0, 90.1, 15.0)
    if symmetry == "quadrant":
        return q
    half = np.unique(np.concatenate([q, 180.0 - q]))
    if symmetry == "bilateral-c0":
        return half
    if symmetry == "bilateral-c90":
        return half + 90.0
    return np.unique(np.concatenate([half, 360.0 - half]))


SYMMETRIES = ["none", "rotational", "quadrant", "bilateral-c0", "bilateral-c90"]


# ---------------------------------------------------------------------------
# total flux: model-exact distributions (1e-6) via from_arrays, IES and LDT
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("uneven", [False, True], ids=["uniform", "uneven"])
@pytest.mark.parametrize("symmetry", SYMMETRIES)
def test_flux_exact_for_model_functions_from_arrays(symmetry, uneven):
    c = c_set(symmetry, uneven)
    g = UNEVEN_G if uneven else UNIFORM_G
    r = 0.0 if symmetry == "rotational" else 0.5
    d = Distribution.from_arrays(c, g, exact_model_function(c[:, None], g[None, :], r=r))
    assert d.symmetry == symmetry
    assert luminous_flux(d) == pytest.approx(exact_model_flux(r=r), rel=1e-9)


@pytest.mark.parametrize("uneven", [False, True], ids=["uniform", "uneven"])
@pytest.mark.parametrize("symmetry", SYMMETRIES)
def test_flux_exact_written_as_ies(symmetry, uneven):
    c = c_set(symmetry, uneven)
    g = UNEVEN_G if uneven else UNIFORM_G
    r = 0.0 if symmetry == "rotational" else 0.5
    # a candela multiplier of 2 on half the values: the reader must apply it
    text = ies_text(c, g, 0.5 * exact_model_function(c[:, None], g[None, :], r=r), multiplier=2.0)
    d = parse(text, "ies")
    assert d.symmetry == symmetry
    assert luminous_flux(d) == pytest.approx(exact_model_flux(r=r), rel=1e-6)


@pytest.mark.parametrize("uneven", [False, True], ids=["uniform", "uneven"])
@pytest.mark.parametrize("isym", [0, 1, 2, 3, 4])
def test_flux_exact_written_as_ldt(isym, uneven):
    c_all = (np.array([0.0, 7.0, 20.0, 33.0, 50.0, 71.0, 90.0]) if uneven
             else np.arange(0.0, 90.1, 15.0))
    c_all = np.unique(np.concatenate([c_all, 180 - c_all, 180 + c_all, 360 - c_all]))
    c_all = c_all[c_all < 360.0]
    g = UNEVEN_G if uneven else UNIFORM_G
    r = 0.0 if isym == 1 else 0.5
    lamp = 2500.0
    text = ldt_text(isym, c_all, g, lambda cc, gg: exact_model_function(cc, gg, r=r) * 1000 / lamp,
                    lamp_flux_lm=lamp)
    d = parse(text, "ldt")
    assert luminous_flux(d) == pytest.approx(exact_model_flux(r=r), rel=1e-6)


@pytest.mark.parametrize("top", [90.0, 180.0])
def test_flux_of_partial_gamma_range_is_zero_above_the_data(top):
    g = UNIFORM_G[UNIFORM_G <= top]
    d = Distribution.from_arrays([0.0], g, [linear_ring(g)])
    assert luminous_flux(d) == pytest.approx(exact_model_flux(r=0.0, top=top), rel=1e-12)
    # and an upper-hemisphere-only file (gamma 90..180) is zero below
    gu = UNIFORM_G[UNIFORM_G >= 90.0]
    du = Distribution.from_arrays([0.0], gu, [linear_ring(gu)])
    assert luminous_flux(du) == pytest.approx(
        exact_model_flux(r=0.0) - exact_model_flux(r=0.0, top=90.0), rel=1e-12)


def test_flux_of_isotropic_source_in_every_storage():
    for symmetry in SYMMETRIES:
        c = c_set(symmetry, True)
        d = Distribution.from_arrays(c, UNEVEN_G, np.full((len(c), len(UNEVEN_G)), 7.0))
        assert luminous_flux(d) == pytest.approx(4 * math.pi * 7.0, rel=1e-12)


def test_flux_none_symmetry_ending_short_of_360_closes_the_seam():
    # C 0..345 stored: the 345..360 cell interpolates back to C0
    c = np.arange(0.0, 346.0, 15.0)
    g = UNIFORM_G
    d = Distribution.from_arrays(c, g, exact_model_function(c[:, None], g[None, :]))
    assert d.symmetry == "none"
    assert luminous_flux(d) == pytest.approx(exact_model_flux(), rel=1e-9)


def test_flux_isotropic_types_a_and_b():
    h = np.array([-90.0, -40.0, 0.0, 25.0, 90.0])
    v = np.array([-90.0, -60.0, -5.0, 0.0, 30.0, 90.0])
    db = Distribution.from_arrays(h, v, np.full((5, 6), 3.0), photometric_type="B",
                                  symmetry="none")
    # H -90..90 covers the lower hemisphere
    assert luminous_flux(db) == pytest.approx(2 * math.pi * 3.0, rel=1e-12)
    ha = np.array([-180.0, -100.0, 0.0, 60.0, 180.0])
    da = Distribution.from_arrays(ha, v, np.full((5, 6), 3.0), photometric_type="A",
                                  symmetry="none")
    assert luminous_flux(da) == pytest.approx(4 * math.pi * 3.0, rel=1e-12)


def _ab_model(h_deg, v_deg, p=2.0, q=3.0, r=0.5):
    """(p + q (V + 90 deg)) (1 + r |H| / 90): bilinear on grids with the knot H = 0."""
    return (p + q * np.radians(v_deg + 90.0)) * (1 + r * np.abs(h_deg) / 90.0)


@pytest.mark.parametrize("ptype", ["A", "B"])
@pytest.mark.parametrize("lateral", [False, True])
@pytest.mark.parametrize("via", ["arrays", "ies"])
def test_flux_exact_types_a_b(ptype, lateral, via):
    # the V integral: int (p + q (V + pi/2)) cos V dV over [-pi/2, pi/2] = 2p + q pi
    p, q, r = 2.0, 3.0, 0.5
    h = np.array([0.0, 10.0, 35.0, 60.0, 90.0]) if lateral else \
        np.array([-90.0, -50.0, -20.0, 0.0, 15.0, 60.0, 90.0])
    v = np.array([-90.0, -70.0, -30.0, -10.0, 0.0, 12.0, 45.0, 80.0, 90.0])
    vals = _ab_model(h[:, None], v[None, :], p, q, r)
    if via == "ies":
        d = parse(ies_text(h, v, vals, photometric_type=ptype), "ies")
    else:
        d = Distribution.from_arrays(h, v, vals, photometric_type=ptype)
    assert d.symmetry == ("lateral" if lateral else "none")
    h_int = math.pi + r * math.pi / 2  # int over H in [-pi/2, pi/2] of 1 + r |H|/(pi/2)
    assert luminous_flux(d) == pytest.approx((2 * p + q * math.pi) * h_int, rel=1e-6)


# ---------------------------------------------------------------------------
# total flux: smooth distributions within the sampling error
# ---------------------------------------------------------------------------

def bilinear_error_bound(h_step_deg, v_step_deg, d2h, d2v, solid_angle):
    """Bound on |flux(model) - flux(f)|: |f - bilinear f| <= hx^2/8 |f_xx| + hy^2/8 |f_yy|."""
    return solid_angle * ((h_step_deg * RAD) ** 2 * d2h + (v_step_deg * RAD) ** 2 * d2v) / 8.0


@pytest.mark.parametrize("n", [1, 2, 5, 20])
@pytest.mark.parametrize("step", [1.0, 5.0])
def test_flux_cos_n_within_sampling_error(n, step):
    g = np.arange(0.0, 90.0 + step / 2, step)
    i0 = 1000.0
    d = Distribution.from_arrays([0.0], g, [i0 * cos_n(g, n)])
    expected = 2 * math.pi * i0 / (n + 1)
    # |d2/dg2 cos^n| <= n^2 (every term of n(n-1)cos^(n-2) sin^2 - n cos^n is <= n^2)
    bound = bilinear_error_bound(0.0, step, 0.0, i0 * n * n, 2 * math.pi)
    err = abs(luminous_flux(d) - expected)
    assert err <= bound
    # the model is the interpolant: the error shrinks like step^2
    if step == 5.0:
        fine = np.arange(0.0, 90.0 + 0.5, 1.0)
        df = Distribution.from_arrays([0.0], fine, [i0 * cos_n(fine, n)])
        assert abs(luminous_flux(df) - expected) < err / 10


def test_lambertian_flux_is_pi_i0():
    g = np.arange(0.0, 90.01, 0.5)
    d = Distribution.from_arrays([0.0], g, [250.0 * np.cos(np.radians(g))])
    assert luminous_flux(d) == pytest.approx(math.pi * 250.0, rel=2e-5)


# (a, b) of the asymmetric shape that each symmetry can hold, and the LDT Isym
ASYM_BY_SYMMETRY = {"none": ((0.4, 0.3), 0), "bilateral-c0": ((0.5, 0.0), 2),
                    "bilateral-c90": ((0.0, 0.5), 3), "quadrant": ((0.0, 0.0), 4),
                    "rotational": ((0.0, 0.0), 1)}


def _stored_c(symmetry, full):
    if symmetry == "rotational":
        return np.array([0.0])
    if symmetry == "quadrant":
        return full[full <= 90.0]
    if symmetry == "bilateral-c0":
        return full[full <= 180.0]
    if symmetry == "bilateral-c90":
        return full[(full >= 90.0) & (full <= 270.0)]
    return full


@pytest.mark.parametrize("via", ["arrays", "ies", "ldt"])
@pytest.mark.parametrize("uneven", [False, True], ids=["uniform", "uneven"])
@pytest.mark.parametrize("symmetry", SYMMETRIES)
def test_flux_asymmetric_distribution(symmetry, via, uneven):
    # I = cos g (1 + a sin g cos C + b sin g sin C): the C terms integrate to 0, flux = pi
    (a, b), isym = ASYM_BY_SYMMETRY[symmetry]
    if uneven:
        q = np.array([0.0, 4.0, 11.0, 20.0, 32.0, 45.0, 53.0, 67.0, 80.0, 90.0])
        g = np.unique(np.concatenate([np.arange(0.0, 90.1, 2.0), [0.5, 41.0, 77.7, 89.0]]))
    else:
        q = np.arange(0.0, 90.1, 7.5)
        g = np.arange(0.0, 90.1, 2.5)
    full = np.unique(np.concatenate([q, 180 - q, 180 + q, 360 - q]))  # 0 .. 360
    i0 = 800.0
    if via == "ldt":
        d = parse(ldt_text(isym, full[:-1], g, lambda cc, gg: i0 * asym(cc, gg, a, b),
                           lamp_flux_lm=1000.0), "ldt")
    else:
        c = _stored_c(symmetry, full)
        vals = i0 * asym(c[:, None], g[None, :], a, b)
        d = (parse(ies_text(c, g, vals), "ies") if via == "ies"
             else Distribution.from_arrays(c, g, vals))
    assert d.symmetry == symmetry
    hc = np.max(np.diff(full))
    hg = np.max(np.diff(g))
    # |d2I/dC2| <= I0 (|a| + |b|); |d2I/dg2| <= I0 (1 + 4 (|a| + |b|))
    ab = abs(a) + abs(b)
    bound = bilinear_error_bound(hc, hg, i0 * ab, i0 * (1 + 4 * ab), 2 * math.pi)
    assert abs(luminous_flux(d) - math.pi * i0) <= bound
    # forward (C 270..90) flux I0 (pi/2 + 2a/3), back I0 (pi/2 - 2a/3): difference 4 a I0 / 3
    from luxkit.classification import bug_rating

    z = bug_rating(d).zone_lumens
    fwd = sum(z["F" + k] for k in ("L", "M", "H", "VH"))
    back = sum(z["B" + k] for k in ("L", "M", "H", "VH"))
    assert fwd - back == pytest.approx(4 * a * i0 / 3, abs=2 * bound + 1e-9)


def test_asymmetric_distribution_as_type_b_and_type_a():
    # the same luminaire-frame function sampled on B and A grids
    def f(dirs):
        c, g = geometry.c_gamma_from_direction(dirs)
        return 500.0 * asym(c, g)

    hb = np.arange(-90.0, 90.1, 1.0)
    vb = np.arange(-90.0, 90.1, 1.0)
    db = Distribution.from_arrays(hb, vb, f(geometry.direction_from_type_b(hb[:, None],
                                                                           vb[None, :])),
                                  photometric_type="B", symmetry="none")
    ha = np.arange(-180.0, 180.1, 1.0)
    va = np.arange(-90.0, 90.1, 1.0)
    da = Distribution.from_arrays(ha, va, f(geometry.direction_from_type_a(ha[:, None],
                                                                           va[None, :])),
                                  photometric_type="A", symmetry="none")
    for d in (db, da):
        assert luminous_flux(d) == pytest.approx(math.pi * 500.0, rel=2e-4)


def test_zonal_method_is_a_named_alternative():
    g = np.arange(0.0, 90.1, 5.0)
    d = Distribution.from_arrays([0.0], g, [np.cos(np.radians(g))])
    # midpoint rule per 10-degree zone: int cos g sin g over each zone, approximated
    # by cos(mid) (cos a - cos b); sum by hand
    edges = np.radians(np.arange(0.0, 91.0, 10.0))
    mids = np.arange(5.0, 90.0, 10.0)
    # the model's I at 5, 15, ... is exactly the linear interpolation of the 5-deg samples
    expected = sum(2 * math.pi * math.cos(math.radians(m)) * (math.cos(a) - math.cos(b))
                   for m, a, b in zip(mids, edges[:-1], edges[1:]))
    assert luminous_flux(d, method="zonal") == pytest.approx(expected, rel=1e-12)
    assert luminous_flux(d, method="zonal") != pytest.approx(luminous_flux(d), rel=1e-4)


def test_flux_method_error_lists_the_choices():
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 1.0]])
    with pytest.raises(InputError, match="'exact', 'zonal'"):
        luminous_flux(d, method="simpson")
    with pytest.raises(InputError, match="Distribution"):
        luminous_flux(np.ones(3))


# ---------------------------------------------------------------------------
# zonal lumens and output ratios
# ---------------------------------------------------------------------------

def test_zonal_lumens_isotropic_are_the_zone_solid_angles():
    d = Distribution.from_arrays([0.0, 90.0], UNEVEN_G, np.full((2, len(UNEVEN_G)), 1.0))
    z = zonal_lumens(d)
    table = [0.0955, 0.2835, 0.4629, 0.6282, 0.7744, 0.8972, 0.9926, 1.0579, 1.0911]
    for k, omega in enumerate(table):
        lo = 10 * k
        exact = 2 * math.pi * (math.cos(lo * RAD) - math.cos((lo + 10) * RAD))
        assert z[f"{lo}-{lo + 10}"] == pytest.approx(exact, rel=1e-12)
        assert z[f"{lo}-{lo + 10}"] == pytest.approx(omega, abs=6e-5)  # standards.md table
        # 90-180 mirrors 0-90
        assert z[f"{170 - lo}-{180 - lo}"] == pytest.approx(exact, rel=1e-12)
    assert z["0-90"] == pytest.approx(2 * math.pi, rel=1e-12)
    assert z["0-180"] == pytest.approx(4 * math.pi, rel=1e-12)
    assert z["0-40"] == pytest.approx(2 * math.pi * (1 - math.cos(40 * RAD)), rel=1e-12)
    assert z["90-180"] == pytest.approx(2 * math.pi, rel=1e-12)


def test_zonal_lumens_piecewise_linear_exact():
    # I = p + q g on a grid whose knots are not at the zone edges
    g = np.array([0.0, 3.0, 14.0, 26.0, 41.0, 58.0, 77.0, 90.0, 123.0, 180.0])
    d = Distribution.from_arrays([0.0], g, [linear_ring(g)])
    z = zonal_lumens(d)
    for lo in range(0, 180, 10):
        exact, _ = integrate.quad(lambda x: linear_ring(x / RAD) * math.sin(x), lo * RAD,
                                  (lo + 10) * RAD, epsabs=1e-13)
        assert z[f"{lo}-{lo + 10}"] == pytest.approx(2 * math.pi * exact, rel=1e-9)


@pytest.mark.parametrize("ptype", ["C", "B", "A"])
def test_zonal_lumens_lambertian_every_type(ptype):
    i0 = 1000.0
    if ptype == "C":
        g = np.arange(0.0, 90.1, 1.0)
        d = Distribution.from_arrays([0.0], g, [i0 * np.cos(np.radians(g))])
    elif ptype == "B":
        h = np.arange(-90.0, 90.1, 1.0)
        v = np.arange(-90.0, 90.1, 1.0)
        d = Distribution.from_arrays(h, v, i0 * np.cos(np.radians(h))[:, None]
                                     * np.cos(np.radians(v))[None, :], photometric_type="B",
                                     symmetry="none")
    else:
        h = np.arange(-180.0, 180.1, 2.0)
        v = np.arange(-90.0, 90.1, 1.0)
        d = Distribution.from_arrays(h, v, np.tile(i0 * np.maximum(0, -np.sin(np.radians(v))),
                                                   (len(h), 1)), photometric_type="A",
                                     symmetry="none")
    z = zonal_lumens(d)
    for lo in range(0, 90, 10):
        exact = math.pi * i0 * (math.sin((lo + 10) * RAD) ** 2 - math.sin(lo * RAD) ** 2)
        assert z[f"{lo}-{lo + 10}"] == pytest.approx(exact, rel=2e-4), lo
    assert z["90-180"] == pytest.approx(0.0, abs=1e-9)
    r = output_ratios(d)
    assert r.dff == pytest.approx(1.0, abs=1e-12) and r.up_lm == pytest.approx(0.0, abs=1e-9)


def test_output_ratios_relative_photometry():
    # isotropic 10 cd below, 4 cd above: down 20 pi, up 8 pi; lamps 100 pi lm
    g = np.array([0.0, 45.0, 90.0, 90.0000001, 135.0, 180.0])
    vals = np.array([10.0, 10.0, 10.0, 4.0, 4.0, 4.0])
    meta = Metadata("ies", "LM-63-2002", lamps=[LampSet(2, 100.0 * math.pi)])
    d = Distribution.from_arrays([0.0], g, [vals], meta=meta)
    r = output_ratios(d)
    assert r.dlor == pytest.approx(0.2, rel=1e-6)
    assert r.ulor == pytest.approx(0.08, rel=1e-6)
    assert r.lor == pytest.approx(r.dlor + r.ulor, rel=1e-12)
    assert r.dff == pytest.approx(20 / 28, rel=1e-6)
    assert r.flux_lm == pytest.approx(luminous_flux(d), rel=1e-12)


def test_output_ratios_absolute_photometry_have_no_lor():
    text = ies_text([0.0], [0.0, 90.0, 180.0], [[5.0, 5.0, 5.0]], lumens_per_lamp=-1.0)
    d = parse(text, "ies")
    assert d.is_absolute
    r = output_ratios(d)
    assert r.lor is None and r.dlor is None and r.ulor is None
    assert r.dff == pytest.approx(0.5, rel=1e-12)
    assert summary(d)["lor"] is None


def test_output_ratios_type_b_split_at_h_90_is_exact():
    # isotropic 1 cd on the whole B sphere (H -180..180) with 2 cd where |H| < 90
    h = np.array([-180.0, -90.0, -90.0 + 1e-9, 90.0 - 1e-9, 90.0, 180.0])
    v = np.array([-90.0, 0.0, 90.0])
    vals = np.where(np.abs(h) < 90.0, 2.0, 1.0)[:, None] * np.ones((1, 3))
    d = Distribution.from_arrays(h, v, vals, photometric_type="B", symmetry="none")
    r = output_ratios(d)
    # the 1e-9-degree ramps at H = +-90 carry a few 1e-11 of the flux
    assert r.down_lm == pytest.approx(4 * math.pi, rel=1e-9)
    assert r.up_lm == pytest.approx(2 * math.pi, rel=1e-9)


# ---------------------------------------------------------------------------
# beam and field angles
# ---------------------------------------------------------------------------

def cos_n_beam(n, frac):
    return 2 * math.degrees(math.acos(frac ** (1.0 / n)))


@pytest.mark.parametrize("n", [1.0, 2.0, 7.3, 30.0, math.log(0.5) / math.log(math.cos(30 * RAD))])
@pytest.mark.parametrize("definition", ["IES", "CIE"])
def test_beam_and_field_angles_of_cos_n(n, definition):
    g = np.arange(0.0, 180.1, 1.0)
    c = np.arange(0.0, 360.0, 30.0)
    d = Distribution.from_arrays(c, g, np.tile(100.0 * cos_n(g, n), (len(c), 1)))
    b = beam_angles(d, definition=definition)
    assert b.planes[0] == "C0-C180"
    assert len(b.planes) == 6  # C0, 30, ..., 150
    np.testing.assert_allclose(b.beam_deg, cos_n_beam(n, 0.5), atol=0.05)
    np.testing.assert_allclose(b.field_deg, cos_n_beam(n, 0.1), atol=0.05)


def test_beam_angle_when_half_maximum_falls_exactly_on_a_sample():
    # n such that cos^n(30) = 1/2: the 50 % point is the 30-degree sample itself
    n = math.log(0.5) / math.log(math.cos(30 * RAD))
    g = np.arange(0.0, 90.1, 5.0)
    vals = np.cos(np.radians(g)) ** n
    vals[g == 30.0] = 0.5  # exactly
    d = Distribution.from_arrays([0.0], g, [vals])
    assert float(beam_angles(d).beam_deg[0]) == pytest.approx(60.0, abs=1e-9)
    assert float(beam_angles(d, definition="CIE").beam_deg[0]) == pytest.approx(60.0, abs=1e-9)


def test_beam_angles_per_plane_of_an_elliptic_beam():
    # cos^n with n = 2 in C0-C180 and n = 8 in C90-C270 (n(C) = 2 cos^2 C + 8 sin^2 C)
    c = np.arange(0.0, 90.1, 5.0)
    g = np.arange(0.0, 90.1, 0.5)
    n = 2 * np.cos(np.radians(c)) ** 2 + 8 * np.sin(np.radians(c)) ** 2
    d = Distribution.from_arrays(c, g, np.cos(np.radians(g))[None, :] ** n[:, None])
    assert d.symmetry == "quadrant"
    b = beam_angles(d)
    by = dict(zip(b.planes, b.beam_deg))
    assert by["C0-C180"] == pytest.approx(cos_n_beam(2, 0.5), abs=0.05)
    assert by["C90-C270"] == pytest.approx(cos_n_beam(8, 0.5), abs=0.05)
    # asked-for planes between stored ones come from the model
    b45 = beam_angles(d, planes_deg=[45.0])
    assert b45.planes == ("C45-C225",)
    assert b45.beam_deg[0] == pytest.approx(cos_n_beam(5, 0.5), abs=0.05)


def test_ies_and_cie_differ_for_a_batwing():
    # I = cos g (1 + 3 sin^2 g): maximum off axis, centre value 1
    def f(g):
        return np.cos(g) * (1 + 3 * np.sin(g) ** 2)

    gmax = optimize.minimize_scalar(lambda x: -f(x), bounds=(0, 1.5), method="bounded").x
    imax = f(gmax)
    g_ies = optimize.brentq(lambda x: f(x) - 0.5 * imax, gmax, math.pi / 2)
    g_cie = optimize.brentq(lambda x: f(x) - 0.5, gmax, math.pi / 2)
    gd = np.arange(0.0, 90.1, 0.5)
    d = Distribution.from_arrays([0.0], gd, [f(np.radians(gd))])
    assert float(beam_angles(d).beam_deg[0]) == pytest.approx(2 * math.degrees(g_ies), abs=0.05)
    assert float(beam_angles(d, definition="CIE").beam_deg[0]) == pytest.approx(
        2 * math.degrees(g_cie), abs=0.05)


@pytest.mark.parametrize("ptype", ["B", "A"])
def test_beam_angles_types_a_b_about_their_axis(ptype):
    # a cos^n beam about the photometric axis (B: -z, A: +x) with n = 4
    n = 4.0
    h = np.arange(-90.0, 90.1, 0.5)
    v = np.arange(-90.0, 90.1, 0.5)
    axis = geometry.photometric_axis(ptype)
    dirs = geometry.direction_from_angles(ptype, h[:, None], v[None, :])
    vals = np.maximum(dirs @ axis, 0.0) ** n
    d = Distribution.from_arrays(h, v, vals, photometric_type=ptype, symmetry="none")
    b = beam_angles(d)
    assert b.planes == (("C0-C180", "C90-C270") if ptype == "B" else ("H=0", "V=0"))
    np.testing.assert_allclose(b.beam_deg, cos_n_beam(n, 0.5), atol=0.05)
    np.testing.assert_allclose(b.field_deg, cos_n_beam(n, 0.1), atol=0.05)


def test_beam_definition_error_and_dark_plane():
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[0.0, 0.0]])
    assert np.isnan(beam_angles(d).beam_deg[0])
    with pytest.raises(InputError, match="'IES', 'CIE'"):
        beam_angles(d, definition="NEMA")
    with pytest.raises(InputError, match="planes_deg"):
        beam_angles(d, planes_deg=["C0"])
    db = Distribution.from_arrays([0.0, 90.0], [-90.0, 90.0], np.ones((2, 2)),
                                  photometric_type="B")
    with pytest.raises(InputError, match="type C"):
        beam_angles(db, planes_deg=[0.0])


# ---------------------------------------------------------------------------
# the vectorised beam search against a per-plane reference loop
# ---------------------------------------------------------------------------

def _reference_width(theta, prof, start, thr):
    """Full angle between the first samples below ``thr`` walking out from ``start``.

    One plane, plain Python: the crossing is linear between the last sample not
    below and the first one below (a sample exactly at ``thr`` is not below).
    A profile from theta -180 to +180 is a full circle (both ends are one
    direction): the walk goes on through an end to the sample after the other
    end, the angle running on by 360 deg, for at most one turn; with none below
    on a side, that side's end of the walk stands in (an open profile: its end),
    and no angle exceeds 360 deg.
    """
    m = len(prof)
    closed = float(theta[0]) == -180.0 and float(theta[-1]) == 180.0

    def side(step):
        k, turn, angle = start, 0.0, float(theta[start])
        for _ in range(m - 1 if closed else m):
            nxt = k + step
            if closed and nxt == m:
                nxt, turn = 1, turn + 360.0
            elif closed and nxt == -1:
                nxt, turn = m - 2, turn - 360.0
            elif not 0 <= nxt < m:
                break
            a_t, b_t = angle, float(theta[nxt]) + turn
            if prof[nxt] < thr:
                a, b = float(prof[k]), float(prof[nxt])
                t = min(max((a - thr) / (a - b), 0.0), 1.0) if a > b else 0.0
                return a_t + t * (b_t - a_t)
            k, angle = nxt, b_t
        return angle

    return min(side(+1) - side(-1), 360.0)


def _reference_beams(dist, definition, planes_deg=None):
    """(beam, field) per plane: profiles built from dist.intensity, searched plane by plane."""
    from luxkit.photometry.beam import plane_profiles

    names, theta, prof, centre_idx, centre = plane_profiles(dist, planes_deg)
    if dist.photometric_type == "C":
        # the profile is the model along C+180 (as -gamma) then C; the files below have
        # one value at each pole, so every plane's own pole limit is the model's; at a
        # repeated gamma (the data stop) the two samples are the two one-sided limits
        v = dist.v_deg
        at = v.copy()
        rep = np.nonzero(np.diff(v) == 0)[0]
        at[rep] -= 1e-9
        at[rep + 1] += 1e-9
        at = np.clip(at, 0.0, 180.0)
        planes = ([float(p[1:p.index("-")]) for p in names] if planes_deg is None
                  else np.mod(planes_deg, 180.0).tolist())
        own = np.array([np.concatenate([dist.intensity(p + 180.0, at)[::-1],
                                        dist.intensity(p, at)]) for p in planes])
        np.testing.assert_allclose(prof, own, rtol=0, atol=1e-6)
        np.testing.assert_array_equal(theta, np.concatenate([-v[::-1], v]))
        assert centre == float(dist.intensity(0.0, 0.0))
    beam, field = [], []
    for row in prof:
        if definition == "IES":
            start = int(np.argmax(row))  # the first maximum
            ref = float(row[start])
        else:
            start, ref = centre_idx, centre
        out = []
        for frac in (0.5, 0.1):
            thr = frac * ref
            out.append(_reference_width(theta, row, start, thr) if thr > 0 else math.nan)
        beam.append(out[0])
        field.append(out[1])
    return names, np.array(beam), np.array(field)


def _random_c_file(rng, symmetry, *, steps=False):
    """A type C file: random angles, values on a 10-cd lattice (exact 50 % / 10 % hits)."""
    h = {"none": np.sort(rng.choice(np.arange(0.0, 360.0, 7.5), 9, replace=False)),
         "quadrant": np.array([0.0, 20.0, 45.0, 90.0]),
         "bilateral-c0": np.array([0.0, 30.0, 100.0, 180.0]),
         "bilateral-c90": np.array([90.0, 150.0, 200.0, 270.0]),
         "rotational": np.array([0.0])}[symmetry]
    top = 180.0 if rng.random() < 0.5 else 90.0
    g = np.unique(np.concatenate([[0.0, top], np.round(rng.uniform(0.0, top, 14), 1)]))
    vals = rng.integers(0, 11, (len(h), len(g))) * 10.0
    vals[:, 0] = 100.0  # one value at nadir (the model's pole)
    if g[-1] == 180.0:
        vals[:, -1] = 20.0
    if steps:  # flat tops: long runs exactly at the reference and at 50 %
        vals[:, 1:4] = 100.0
        vals[:, 4:6] = 50.0
    return Distribution.from_arrays(h, g, vals, symmetry=symmetry)


def _check_against_reference(d, planes_deg=None):
    for definition in ("IES", "CIE"):
        b = beam_angles(d, definition=definition, planes_deg=planes_deg)
        names, beam, field = _reference_beams(d, definition, planes_deg)
        assert b.planes == names
        np.testing.assert_allclose(b.beam_deg, beam, rtol=0, atol=1e-9)
        np.testing.assert_allclose(b.field_deg, field, rtol=0, atol=1e-9)


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("symmetry", ["none", "quadrant", "bilateral-c0", "bilateral-c90",
                                      "rotational"])
def test_vectorised_beam_angles_equal_a_per_plane_reference(seed, symmetry):
    rng = np.random.default_rng(seed)
    d = _random_c_file(rng, symmetry, steps=seed % 2 == 1)
    _check_against_reference(d)
    if symmetry != "rotational":  # planes between the stored ones (interpolated in C)
        _check_against_reference(d, planes_deg=rng.uniform(0.0, 360.0, 5))


def test_beam_reference_cases_exact_half_and_never_below_half():
    g = np.array([0.0, 10.0, 20.0, 30.0, 40.0, 90.0, 180.0])
    rows = np.array([
        [100, 80, 50, 40, 10, 0, 50],     # C0: 50 % and 10 % exactly on samples
        [100, 100, 90, 70, 60, 55, 50],   # C90: never below 50 %, up to the zenith
        [100, 50, 50, 50, 5, 0, 50],      # C180: a run exactly at 50 %, then a drop
        [100, 60, 100, 60, 40, 30, 50],   # C270: the maximum twice
    ], dtype=float)
    d = Distribution.from_arrays([0.0, 90.0, 180.0, 270.0], g, rows, symmetry="none")
    _check_against_reference(d)
    for definition in ("IES", "CIE"):
        b = beam_angles(d, definition=definition, planes_deg=[0.0, 90.0])
        # a sample at exactly 50 % is not below it: C0 crosses at its 20-degree sample,
        # C180 at the end of its run at 50 (30 deg, the next sample being 5)
        assert b.beam_deg[0] == pytest.approx(20.0 + 30.0, abs=1e-9)
        # 10 %: C0 at its 40-degree sample (10 exactly, then 0); C180 between 30 and 40
        assert b.field_deg[0] == pytest.approx(40.0 + 30.0 + 10.0 * 40.0 / 45.0, abs=1e-9)
        # C90 never drops below 50 %: its side reaches theta = 180; C270 crosses half-way
        # between 30 (60) and 40 (40), from the IES start at 20 as from the axis
        assert b.beam_deg[1] == pytest.approx(180.0 + 35.0, abs=1e-9)


@pytest.mark.parametrize("ptype", ["A", "B"])
@pytest.mark.parametrize("seed", range(3))
def test_vectorised_beam_angles_types_a_b_equal_the_reference(ptype, seed):
    rng = np.random.default_rng(100 + seed)
    h = np.array([-90.0, -40.0, 0.0, 25.0, 90.0])
    v = np.array([-90.0, -30.0, 0.0, 15.0, 60.0, 90.0])
    vals = rng.integers(0, 11, (len(h), len(v))) * 10.0
    vals[2, 2] = 100.0
    d = Distribution.from_arrays(h, v, vals, photometric_type=ptype, symmetry="none")
    _check_against_reference(d)


def test_summary_beam_tables_equal_beam_angles_and_scale_free():
    from luxkit.photometry._engine import grid_cache

    rng = np.random.default_rng(7)
    d = _random_c_file(rng, "none")
    s = summary(d)
    assert s["beam_angles"] == beam_angles(d).as_dict()
    assert s["beam_angles_cie"] == beam_angles(d, definition="CIE").as_dict()
    # a rescaled copy: same angles, twice the flux, and no cache carried over
    d2 = d.with_scale(2.0)
    assert grid_cache(d) and not grid_cache(d2)
    s2 = summary(d2)
    assert s2["total_flux_lm"] == pytest.approx(2 * s["total_flux_lm"], rel=1e-12)
    assert s2["max_intensity_cd"] == pytest.approx(2 * s["max_intensity_cd"], rel=1e-15)
    assert s2["beam_angles"] == s["beam_angles"]
    fresh = Distribution.from_arrays(d.h_stored_deg, d.v_stored_deg, 2 * d.values_stored)
    assert summary(fresh)["total_flux_lm"] == pytest.approx(s2["total_flux_lm"], rel=1e-12)
    # a second summary of the same instance (warm caches) gives the same numbers
    assert summary(d) == s


def test_fast_model_paths_equal_the_model():

    rng = np.random.default_rng(3)
    for symmetry in ("none", "quadrant", "bilateral-c90", "rotational"):
        d = _random_c_file(rng, symmetry)
        c = np.concatenate([rng.uniform(-400.0, 800.0, 6), [0.0, 90.0, 360.0]])
        g = np.concatenate([rng.uniform(-5.0, 185.0, 7), [0.0, 45.0, 180.0]])
        np.testing.assert_array_equal(d.intensity_grid(c, g),
                                      d.intensity_native(c[:, None], g[None, :]))
        mid = np.arange(5.0, 180.0, 10.0)
        np.testing.assert_array_equal(d.intensity_grid(d.h_deg, mid),
                                      d.intensity_native(d.h_deg[:, None], mid[None, :]))


# ---------------------------------------------------------------------------
# scaling: multiplier, ballast, 2019 file-generation type, lumen override, tilt
# ---------------------------------------------------------------------------

ISO_G = [0.0, 90.0, 180.0]


def test_candela_multiplier_and_ballast_factor_apply():
    d = parse(ies_text([0.0], ISO_G, [[10.0] * 3], multiplier=2.0, ballast=0.9), "ies")
    assert luminous_flux(d) == pytest.approx(4 * math.pi * 10 * 2 * 0.9, rel=1e-12)
    off = d.with_ballast(False)
    assert luminous_flux(off) == pytest.approx(4 * math.pi * 10 * 2, rel=1e-12)


def test_ballast_lamp_factor_applies_for_1991_only():
    old = parse(ies_text([0.0], ISO_G, [[10.0] * 3], ballast=0.9, second=0.8,
                         version="IESNA91"), "ies")
    assert luminous_flux(old) == pytest.approx(4 * math.pi * 10 * 0.9 * 0.8, rel=1e-12)
    new = parse(ies_text([0.0], ISO_G, [[10.0] * 3], ballast=0.9, second=1.11100,
                         version="IES:LM-63-2019"), "ies")
    # the 2019 file-generation type is never a factor
    assert luminous_flux(new) == pytest.approx(4 * math.pi * 10 * 0.9, rel=1e-12)


def test_rescale_to_luminaire_and_lamp_flux():
    text = ies_text([0.0], ISO_G, [[10.0] * 3], lumens_per_lamp=500.0, n_lamps=2)
    d = parse(text, "ies")
    assert d.lamp_flux_lm == pytest.approx(1000.0)
    lor = output_ratios(d).lor
    assert lor == pytest.approx(40 * math.pi / 1000.0, rel=1e-12)
    r1 = rescale(d, luminaire_flux_lm=3000.0)
    assert luminous_flux(r1) == pytest.approx(3000.0, rel=1e-12)
    r2 = rescale(d, lamp_flux_lm=4000.0)
    assert luminous_flux(r2) == pytest.approx(4 * 40 * math.pi, rel=1e-12)
    assert r2.lamp_flux_lm == pytest.approx(4000.0)
    assert output_ratios(r2).lor == pytest.approx(lor, rel=1e-12)
    assert d.lamp_flux_lm == pytest.approx(1000.0)  # the original is unchanged
    # scales compose
    assert luminous_flux(rescale(r1, luminaire_flux_lm=10.0)) == pytest.approx(10.0)


def test_rescale_errors():
    d = parse(ies_text([0.0], ISO_G, [[10.0] * 3]), "ies")
    with pytest.raises(InputError, match="absolute"):
        rescale(d, lamp_flux_lm=1000.0)
    with pytest.raises(InputError, match="exactly one"):
        rescale(d)
    with pytest.raises(InputError, match="> 0"):
        rescale(d, luminaire_flux_lm=-5)
    dark = Distribution.from_arrays([0.0], ISO_G, [[0.0] * 3])
    with pytest.raises(InputError, match="no light"):
        rescale(dark, luminaire_flux_lm=5.0)


def test_tilt_factor_at_installed_tilt():
    block = ["1", "3", "0 45 90", "1.0 0.9 0.6"]
    d = parse(ies_text([0.0], ISO_G, [[10.0] * 3], tilt="INCLUDE", tilt_block=block), "ies")
    assert luminous_flux(tilted(d, 0.0)) == pytest.approx(4 * math.pi * 10, rel=1e-12)
    assert luminous_flux(tilted(d, 67.5)) == pytest.approx(4 * math.pi * 10 * 0.75, rel=1e-12)
    plain = Distribution.from_arrays([0.0], ISO_G, [[1.0] * 3])
    assert tilted(plain, 30.0) is plain
    with pytest.raises(InputError):
        tilted(d, float("nan"))


def test_efficacy_ies_and_ldt():
    d = parse(ies_text([0.0], ISO_G, [[10.0] * 3], watts=8.0), "ies")
    assert efficacy_lm_per_w(d) == pytest.approx(40 * math.pi / 8.0, rel=1e-12)
    g = np.arange(0.0, 180.1, 10.0)
    ldt = parse(ldt_text(1, np.arange(0.0, 360.0, 15.0), g, lambda c, gg: np.full(len(gg), 100.0),
                         lamp_flux_lm=2000.0, watts=25.0), "ldt")
    # 100 cd/klm x 2 klm = 200 cd everywhere: 800 pi lm over 25 W
    assert efficacy_lm_per_w(ldt) == pytest.approx(800 * math.pi / 25.0, rel=1e-9)
    assert efficacy_lm_per_w(Distribution.from_arrays([0.0], ISO_G, [[1.0] * 3])) is None


# ---------------------------------------------------------------------------
# summary (the data of `luxkit info --json`)
# ---------------------------------------------------------------------------

def test_summary_keys_and_values_are_json():
    import json

    g = np.arange(0.0, 90.1, 1.0)
    meta = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 4000.0)], input_watts=30.0)
    d = Distribution.from_arrays(np.arange(0.0, 180.1, 15.0), g,
                                 np.tile(1000 * np.cos(np.radians(g)), (13, 1)), meta=meta)
    s = summary(d)
    for key in ("total_flux_lm", "lor", "dlor", "ulor", "beam_angle_deg", "field_angle_deg",
                "beam_angles", "cie_flux_code", "bug_rating", "zonal_lumens",
                "efficacy_lm_per_w", "dff", "cutoff_class", "spacing_criterion"):
        assert key in s
    json.dumps(s)  # JSON-able
    assert s["total_flux_lm"] == pytest.approx(1000 * math.pi, rel=1e-4)
    assert s["lor"] == pytest.approx(1000 * math.pi / 4000, rel=1e-4)
    assert s["beam_angle_deg"] == pytest.approx(120.0, abs=0.05)
    assert s["efficacy_lm_per_w"] == pytest.approx(1000 * math.pi / 30, rel=1e-4)
    assert set(s["beam_angles"]) == {f"C{c:g}-C{c + 180:g}" for c in range(0, 180, 15)}
    assert s["zonal_lumens"]["0-90"] == pytest.approx(s["total_flux_lm"], rel=1e-12)
    assert s["bug_rating"].startswith("B") and len(s["bug_rating"].split()) == 3


def test_summary_after_rescale():
    g = np.arange(0.0, 90.1, 1.0)
    d = Distribution.from_arrays([0.0], g, [np.cos(np.radians(g))])
    s = summary(rescale(d, luminaire_flux_lm=5000.0))
    assert s["total_flux_lm"] == pytest.approx(5000.0, rel=1e-12)


# ---------------------------------------------------------------------------
# the intensity model (luxkit.distribution) that everything above integrates
# ---------------------------------------------------------------------------

def test_intensity_is_bilinear_and_broadcasts():
    c = c_set("none", True)
    g = UNEVEN_G
    d = Distribution.from_arrays(c, g, exact_model_function(c[:, None], g[None, :]))
    rng = np.random.default_rng(3)
    cq = rng.uniform(-720.0, 720.0, (7, 1))
    gq = rng.uniform(0.0, 180.0, (1, 5))
    out = d.intensity(cq, gq)
    assert out.shape == (7, 5)
    np.testing.assert_allclose(out, exact_model_function(np.mod(cq, 360.0), gq), rtol=1e-12)
    assert np.ndim(d.intensity(10.0, 20.0)) == 0
    assert d.intensity(np.zeros(4), 20.0).shape == (4,)
    assert d.intensity(np.zeros((2, 3)), np.full((2, 3), 5.0)).shape == (2, 3)


def test_intensity_periodic_across_the_seam():
    # stored 0..350: between 350 and 360 the model interpolates towards C0
    c = np.arange(0.0, 351.0, 10.0)
    g = np.array([0.0, 90.0])
    vals = np.tile([[1.0, 1.0]], (len(c), 1))
    vals[0] = [1.0, 3.0]  # C0 plane brighter at 90
    d = Distribution.from_arrays(c, g, vals)
    assert float(d.intensity(355.0, 90.0)) == pytest.approx(2.0)
    assert float(d.intensity(-5.0, 90.0)) == pytest.approx(2.0)
    assert float(d.intensity(360.0, 90.0)) == pytest.approx(3.0)
    assert float(d.intensity(5.0, 90.0)) == pytest.approx(2.0)


@pytest.mark.parametrize("symmetry", ["quadrant", "bilateral-c0", "bilateral-c90"])
def test_intensity_mirrors_of_the_symmetries(symmetry):
    c = c_set(symmetry, False)
    g = UNIFORM_G
    # any function of the stored planes; values differ per plane
    vals = 1.0 + np.arange(len(c))[:, None] + 0.1 * g[None, :]
    d = Distribution.from_arrays(c, g, vals)
    cq = np.array([10.0, 37.0, 80.0, 100.0, 170.0, 200.0, 260.0, 300.0, 350.0])
    base = d.intensity(cq, 33.0)
    if symmetry in ("quadrant", "bilateral-c0"):
        np.testing.assert_allclose(d.intensity(360.0 - cq, 33.0), base)
    if symmetry in ("quadrant", "bilateral-c90"):
        np.testing.assert_allclose(d.intensity(180.0 - cq, 33.0), base)
    # stored planes are reproduced exactly (off the poles, where the model takes the
    # span-weighted mean of the planes)
    for k, ck in enumerate(c):
        np.testing.assert_allclose(d.intensity(ck, g[1:-1]), vals[k, 1:-1], rtol=1e-12)


def test_intensity_single_valued_at_the_poles():
    c = np.arange(0.0, 360.0, 45.0)
    g = np.array([0.0, 90.0, 180.0])
    vals = np.column_stack([1.0 + np.arange(8), np.full(8, 5.0), 10.0 + np.arange(8)])
    d = Distribution.from_arrays(c, g, vals)
    nadir = d.intensity(np.arange(0.0, 360.0, 7.0), 0.0)
    zenith = d.intensity(np.arange(0.0, 360.0, 7.0), 180.0)
    # equal spans: the plain mean
    np.testing.assert_allclose(nadir, np.mean(1.0 + np.arange(8)))
    np.testing.assert_allclose(zenith, np.mean(10.0 + np.arange(8)))
    np.testing.assert_allclose(d.intensity_at([[0.0, 0.0, -1.0], [0.0, 0.0, 2.0]]),
                               [nadir[0], zenith[0]])


def test_intensity_zero_above_the_data_and_nan_outside():
    g = np.arange(0.0, 90.1, 10.0)
    d = Distribution.from_arrays([0.0], g, [np.full(len(g), 4.0)])
    assert float(d.intensity(0.0, 90.0)) == 4.0
    assert float(d.intensity(0.0, 90.0 + 1e-9)) == 0.0
    assert float(d.intensity(123.0, 150.0)) == 0.0
    assert np.isnan(d.intensity(0.0, 181.0))
    assert np.isnan(d.intensity(np.nan, 10.0))


@pytest.mark.parametrize("ptype", ["A", "B"])
def test_intensity_types_a_b_at_grid_nodes_and_from_vectors(ptype):
    h = np.arange(-90.0, 90.1, 15.0)
    v = np.arange(-90.0, 90.1, 15.0)
    vals = 1.0 + (h[:, None] + 90.0) / 10.0 + (v[None, :] + 90) ** 2 / 100.0
    d = Distribution.from_arrays(h, v, vals, photometric_type=ptype, symmetry="none")
    hh, vv = np.meshgrid(h[1:-1], v[1:-1], indexing="ij")
    dirs = geometry.direction_from_angles(ptype, hh, vv)
    # the same directions as type C angles, converted with the standards.md formulas
    if ptype == "B":
        hr, vr = np.radians(hh), np.radians(vv)
        gamma = np.degrees(np.arccos(np.cos(vr) * np.cos(hr)))
        c = np.degrees(np.arctan2(np.cos(vr) * np.sin(hr), np.sin(vr))) % 360.0
    else:
        c, gamma = geometry.c_gamma_from_direction(dirs)
    np.testing.assert_allclose(d.intensity(c, gamma), vals[1:-1, 1:-1], rtol=1e-9)
    np.testing.assert_allclose(d.intensity_at(3.0 * dirs), vals[1:-1, 1:-1], rtol=1e-9)


# ---------------------------------------------------------------------------
# corpus
# ---------------------------------------------------------------------------

def _read_or_skip(path):
    try:
        return luxkit.read(path, strict=False)
    except ImportError as exc:  # a reader not written yet
        pytest.skip(f"reader missing: {exc}")
    except luxkit.LuxkitError as exc:
        pytest.skip(f"not readable: {exc}")


@pytest.mark.filterwarnings("ignore::luxkit.errors.LuxkitWarning")
@pytest.mark.parametrize("path", corpus_params())
def test_corpus_flux_finite_and_positive(path):
    d = _read_or_skip(path)
    flux = luminous_flux(d)
    assert np.isfinite(flux) and flux > 0
    s = summary(d)
    assert s["total_flux_lm"] == pytest.approx(flux, rel=1e-12)
    z = s["zonal_lumens"]
    assert z["0-180"] == pytest.approx(flux, rel=1e-6)


# files whose declared LORL disagrees with the data (see the report for each reason)
LOR_OUTLIERS = {
    "relative.ldt": "synthetic photometric-viewer fixture: LORL 100 is a placeholder; its "
                    "intensities (2200 cd/klm at nadir falling to 0 at 90) integrate to "
                    "905 lm per 1000 lamp lm (the IES zonal method: 925)",
    "multiple_lamp_sets.ldt": "synthetic photometric-viewer fixture, the same intensities as "
                              "relative.ldt: LORL 100 is a placeholder (data: LOR 0.905)",
    "ldt_min_example.ldt": "synthetic 5-sample example (gamma every 45 deg): LORL 100 and "
                           "DFF 90 are not what its intensities give (LOR 0.971, DFF 0.80 "
                           "on the linear model; 0.970 by the zonal method)",
}


@pytest.mark.filterwarnings("ignore::luxkit.errors.LuxkitWarning")
@pytest.mark.parametrize("path", corpus_params(fmt="ldt"))
def test_corpus_ldt_lor_agrees_with_declared_lorl(path):
    d = _read_or_skip(path)
    lorl = d.meta.lorl_pct
    if d.is_absolute or not lorl or lorl <= 0:
        pytest.skip("no declared LORL (absolute photometry or LORL 0)")
    if path.name in LOR_OUTLIERS:
        pytest.xfail(LOR_OUTLIERS[path.name])
    lor = output_ratios(d).lor
    assert lor == pytest.approx(lorl / 100.0, rel=0.02)


# ---------------------------------------------------------------------------
# audit: output ratios under the operating factors, lumen overrides, tilt
# ---------------------------------------------------------------------------

def test_lor_does_not_depend_on_the_ballast_factor():
    # 10 cd isotropic = 40 pi lm at test conditions from 2 x 500 lm lamps: LOR = 0.04 pi.
    # A ballast factor of 0.5 halves the lamps' output and the luminaire's alike
    # (standards.md 1.11, 4.2): the operating flux halves, LOR does not.
    text = ies_text([0.0], ISO_G, [[10.0] * 3], lumens_per_lamp=500.0, n_lamps=2,
                    ballast=0.5, watts=20.0)
    d = parse(text, "ies")
    r = output_ratios(d)
    assert r.flux_lm == pytest.approx(20 * math.pi, rel=1e-12)  # operating flux
    assert r.lor == pytest.approx(40 * math.pi / 1000.0, rel=1e-12)
    assert r.dlor == pytest.approx(20 * math.pi / 1000.0, rel=1e-12)
    assert output_ratios(d.with_ballast(False)).lor == pytest.approx(r.lor, rel=1e-12)
    s = summary(d)
    assert s["lor"] == pytest.approx(r.lor, rel=1e-12)
    assert s["cie_flux_code"].split()[4] == str(round(100 * 40 * math.pi / 1000.0))
    # efficacy: the operating luminaire flux over the luminaire's input watts
    assert efficacy_lm_per_w(d) == pytest.approx(20 * math.pi / 20.0, rel=1e-12)
    # 1991: the ballast-lamp factor is an operating factor too
    old = parse(ies_text([0.0], ISO_G, [[10.0] * 3], lumens_per_lamp=1000.0, ballast=0.9,
                         second=0.8, version="IESNA91"), "ies")
    assert output_ratios(old).lor == pytest.approx(40 * math.pi / 1000.0, rel=1e-12)


def test_luminaire_flux_override_of_relative_photometry_keeps_lor():
    # the same optics with brighter lamps: LOR stays, the rated lamp flux follows
    text = ies_text([0.0], ISO_G, [[10.0] * 3], lumens_per_lamp=1000.0)
    d = parse(text, "ies")
    lor = 40 * math.pi / 1000.0
    big = rescale(d, luminaire_flux_lm=5000.0)
    assert luminous_flux(big) == pytest.approx(5000.0, rel=1e-12)
    assert output_ratios(big).lor == pytest.approx(lor, rel=1e-12)
    assert big.lamp_flux_lm == pytest.approx(5000.0 / lor, rel=1e-12)
    # keep_lor=False: the same lamps, a different luminaire flux (LOR follows the flux)
    same = rescale(d, luminaire_flux_lm=500.0, keep_lor=False)
    assert same.lamp_flux_lm == pytest.approx(1000.0)
    assert output_ratios(same).lor == pytest.approx(0.5, rel=1e-12)
    # LDT: the same, through the lamp set of line 26
    g = np.arange(0.0, 180.1, 10.0)
    ldt = parse(ldt_text(1, np.arange(0.0, 360.0, 15.0), g,
                         lambda c, gg: np.full(len(gg), 50.0), lamp_flux_lm=2000.0), "ldt")
    lor_ldt = 4 * math.pi * 100.0 / 2000.0  # 50 cd/klm x 2 klm = 100 cd
    r = rescale(ldt, luminaire_flux_lm=1000.0)
    assert luminous_flux(r) == pytest.approx(1000.0, rel=1e-9)
    assert output_ratios(r).lor == pytest.approx(lor_ldt, rel=1e-9)


def test_tilt_factor_keeps_lor_of_relative_photometry():
    # the TILT factor is the lamp's output at its burning position: the luminaire
    # flux follows it, its output ratio does not
    block = ["1", "2", "0 90", "1.0 0.6"]
    d = parse(ies_text([0.0], ISO_G, [[10.0] * 3], lumens_per_lamp=1000.0, tilt="INCLUDE",
                       tilt_block=block), "ies")
    t = tilted(d, 45.0)
    assert luminous_flux(t) == pytest.approx(40 * math.pi * 0.8, rel=1e-12)
    assert output_ratios(t).lor == pytest.approx(40 * math.pi / 1000.0, rel=1e-12)


# ---------------------------------------------------------------------------
# Plausibility bounds (issue 22, item 3)
# ---------------------------------------------------------------------------

def _isotropic(cd, watts):
    meta = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, -1.0, watts=watts)])
    return Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[cd] * 3], meta=meta)


def test_an_efficacy_above_the_luminous_efficacy_of_any_radiation_is_called_impossible():
    from luxkit.photometry.report import describe

    # 4 pi x 216.8 cd = 2724 lm from 0.485 W: 5618 lm/W (Lithonia 2SP5 2 24T5HO A12125),
    # eight times K_m = 683 lm/W, the efficacy of monochromatic 555 nm light
    d = describe(_isotropic(216.8, 0.485))
    assert d["efficacy_lm_per_w"] == pytest.approx(4 * math.pi * 216.8 / 0.485, rel=1e-9)
    notes = [n for n in d["warnings"] if n.startswith("efficacy")]
    assert len(notes) == 1
    assert "above 683 lm/W" in notes[0] and "impossible" in notes[0] and "0.485 W" in notes[0]
    # between white light's bound and K_m: implausible for white light, not impossible
    mid = [n for n in describe(_isotropic(10.0, 0.4))["warnings"] if n.startswith("efficacy")]
    assert len(mid) == 1 and "above 250 lm/W" in mid[0] and "impossible" not in mid[0]


@pytest.mark.parametrize("walk", ["numpy", "loop"])
def test_beam_and_field_angles_of_an_up_light_about_the_zenith(walk, monkeypatch):
    from luxkit.photometry import beam
    from luxkit.photometry.report import describe

    # cos^4 about the zenith, nothing below the horizontal: the profile through the axis runs
    # from the zenith (theta -180) through nadir to the zenith (+180), the beam lies across
    # its ends; the closed forms are 2 acos(0.5^(1/4)) = 65.53 and 2 acos(0.1^(1/4)) = 111.56
    # deg (the walk used to stop at the profile's end: 32.77 and 55.78, half of each)
    if walk == "loop":
        monkeypatch.setattr(beam, "_beam_pass", lambda n: beam._beam_kernel())
    g = np.arange(0.0, 180.01, 0.25)
    c = np.arange(0.0, 360.0, 45.0)
    up = Distribution.from_arrays(c, g, np.tile(np.where(g > 90, 800 * cos_n(180 - g, 4), 0.0),
                                                (len(c), 1)))
    b = beam_angles(up)
    np.testing.assert_allclose(b.beam_deg, cos_n_beam(4, 0.5), atol=0.005)
    np.testing.assert_allclose(b.field_deg, cos_n_beam(4, 0.1), atol=0.005)
    summary = describe(up)
    assert summary["beam_angle_deg"] == pytest.approx(cos_n_beam(4, 0.5), abs=0.005)
    assert summary["field_angle_deg"] == pytest.approx(cos_n_beam(4, 0.1), abs=0.005)
    # the same lobe about nadir: the same angles (to the rounding of theta + 360)
    down = Distribution.from_arrays(c, g, np.tile(np.where(g < 90, 800 * cos_n(g, 4), 0.0),
                                                  (len(c), 1)))
    np.testing.assert_allclose(beam_angles(down).beam_deg, b.beam_deg, rtol=0, atol=1e-9)
    np.testing.assert_allclose(beam_angles(down).field_deg, b.field_deg, rtol=0, atol=1e-9)


def test_field_angle_of_an_omnidirectional_lobe_is_explained():
    from luxkit.photometry.report import describe

    # a uniform sphere: the intensity never falls to 50 % or 10 % of its maximum, so the IES
    # definition has no crossing; luxkit reports the whole plane, 360 deg, and says so
    g = np.arange(0.0, 180.01, 5.0)
    d = describe(Distribution.from_arrays([0.0], g, [np.full(g.shape, 100.0)]))
    assert (d["beam_angle_deg"], d["field_angle_deg"]) == (360.0, 360.0)
    notes = [n for n in d["warnings"] if " angle " in n]
    assert [n.split(" ")[0] for n in notes] == ["beam", "field"]
    assert all("never falls" in n and "gives no angle" in n for n in notes)


def test_field_angle_wider_than_a_hemisphere_is_the_closed_form_and_noted():
    from luxkit.photometry.report import describe

    # I = 1 + cos(gamma): half its maximum at 90 deg (beam 180), a tenth where cos = -0.8
    # (field 2 acos(-0.8) = 286.26 deg, the 10 % contour 53 deg behind the luminaire)
    g = np.arange(0.0, 180.01, 1.0)
    dist = Distribution.from_arrays([0.0], g, [1.0 + np.cos(np.radians(g))])
    ies = beam_angles(dist)
    assert ies.beam_deg[0] == pytest.approx(180.0, abs=1e-9)
    assert ies.field_deg[0] == pytest.approx(2 * math.degrees(math.acos(-0.8)), abs=0.01)
    notes = [n for n in describe(dist)["warnings"] if " angle " in n]
    assert len(notes) == 1 and notes[0].startswith("field angle 286.")
    assert "lies behind the luminaire" in notes[0]
