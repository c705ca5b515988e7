"""Road lighting (luxkit.road): closed forms, symmetry, Radiance, the optimiser, files and CLI.

Independent truths: the formulas of EN 13201-3 worked by hand (below-luminaire
luminance, constant I and r, TI of one luminaire), the standard's grid rule, the
CIE 144 table values as printed, mirror and superposition symmetry, Radiance with
the r-table as a BRDF (tests/_radiance_road.py), and recomputation of the
optimiser's verdicts.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from conftest import CORPUS
from luxkit import Distribution
from luxkit.errors import InputError
from luxkit.illuminance import Luminaire, illuminance
from luxkit.road import (Road, PoleRow, Strip, calculate, calculate_rp8, check, csv_text,
                         load_road, luminaire_sets, parse_r_table, parse_road, r_table,
                         spacing_table, veiling_luminance, threshold_increment)
from luxkit.road import grids
from luxkit.road.calculation import field_luminaires
from luxkit.road.illuminance import horizontal, semicylindrical, vertical
from luxkit.road.layout import LuminaireSet, pose, street_side
from luxkit.road.luminance import light_pairs, luminance

REPO = Path(__file__).resolve().parents[1]
STREET = REPO / "data" / "roads" / "street.toml"
STREETLIGHT = REPO / "data" / "roads" / "streetlight.ies"


def _iso(cd: float = 1000.0) -> Distribution:
    return Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[cd, cd, cd]])


def _road(dist, *, strips=None, **row) -> Road:
    strips = strips or (Strip("lane", 3.5), Strip("lane", 3.5))
    row.setdefault("spacing_m", 30.0)
    row.setdefault("height_m", 8.0)
    return Road(tuple(strips), (PoleRow(dist, **row),), r_table("R3"), 0.8)


# ---------------------------------------------------------------------------
# r-tables
# ---------------------------------------------------------------------------

def test_cie_tables_hold_the_printed_values_and_s1():
    # CIE 144 R3: r(0, 0) = 294, r(0, 2) = 326 (x 1e-4); S1 of every class as CIE gives it
    r3 = r_table("R3")
    assert r3.r(0.0, 0.0).r == pytest.approx(0.0294, rel=1e-12)
    assert r3.r(0.0, 2.0).r == pytest.approx(0.0326, rel=1e-12)
    assert r3.r(90.0, 1.0).r == pytest.approx(0.0100, rel=1e-12)
    nominal_s1 = {"R1": 0.25, "R2": 0.58, "R3": 1.11, "R4": 1.55, "C1": 0.24, "C2": 0.97}
    for name, s1 in nominal_s1.items():
        assert r_table(name).s1 == pytest.approx(s1, abs=0.01), name


def test_q0_from_the_table_and_scaling():
    r3 = r_table("R3")
    # trapezoidal Q0 over the tabulated cells (blanks 0): 0.0634, below the nominal 0.07
    assert r3.q0 == pytest.approx(0.0634, abs=5e-4)
    scaled = r3.with_q0(0.08)
    assert scaled.scale == pytest.approx(0.08 / 0.07)
    assert scaled.r(10.0, 1.0).r == pytest.approx(r3.r(10.0, 1.0).r * 0.08 / 0.07)
    assert scaled.s1 == pytest.approx(r3.s1)


def test_q0_of_a_constant_table_is_the_closed_form():
    # r = c: Q0 = (2 / Omega0) * pi * c * 12^2 / 2, Omega0 = 2 pi (1 - cos atan 12)
    c = 0.01
    flat = parse_r_table("x 0 90 180\n0 100 100 100\n5 100 100 100\n12 100 100 100\n")
    assert flat.q0 == pytest.approx(72 * c / (1 - 1 / math.sqrt(145)), rel=1e-12)


def test_quadratic_interpolation_is_exact_on_a_quadratic():
    t = np.array([0.0, 0.25, 0.5, 1.0, 2.0, 4.0])
    b = np.array([0.0, 10.0, 30.0, 90.0, 180.0])

    def f(tt, bb):
        return 50 + 3 * tt - 0.5 * tt ** 2 + 0.2 * bb - 0.001 * bb ** 2 + 0.01 * tt * bb

    text = "tan\\beta " + " ".join(f"{x:g}" for x in b) + "\n"
    text += "\n".join(f"{tt:g} " + " ".join(f"{f(tt, bb):.12g}" for bb in b) for tt in t)
    table = parse_r_table(text)
    tq, bq = np.array([0.1, 0.7, 1.5, 3.1]), np.array([5.0, 47.0, 100.0, 170.0])
    assert table.r(bq, tq).r == pytest.approx(f(tq, bq) * 1e-4, rel=1e-10)
    linear = replace(table, interpolation="linear")
    mid = linear.r(5.0, 0.125).r   # linear in both axes: the mean of the four corners
    corners = [f(tt, bb) for tt in (0.0, 0.25) for bb in (0.0, 10.0)]
    assert mid == pytest.approx(np.mean(corners) * 1e-4, rel=1e-12)


def test_blank_cells_and_beyond_the_table():
    r3 = r_table("R3")
    look = r3.r([150.0, 0.0], [8.0, 13.0])
    # R3 at tan 8, beta >= 25 is blank: the row's last value (3.1 at beta 25) is used
    assert look.r[0] == pytest.approx(3.1e-4, rel=1e-9)
    assert look.used_blank.tolist() == [True, False] and look.beyond.tolist() == [False, True]
    assert look.r[1] == 0.0


@pytest.mark.parametrize("text, message", [
    ("x 0 180\n0 1\n", "<r-table>:2: expected tan gamma and 2 values, found 2 cells"),
    ("x 0 90\n0 1 1\n1 1 1\n", "beta increasing from 0 to 180"),
    ("x 0 180\n0 1 a\n", "<r-table>:2: expected numbers (or - for a blank cell)"),
    ("x 0 180\n0 - 1\n1 1 1\n", "a value at beta 0 in every row"),
    ("", "expected a header line"),
])
def test_user_r_table_errors(text, message):
    with pytest.raises(InputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        parse_r_table(text)


# ---------------------------------------------------------------------------
# closed forms
# ---------------------------------------------------------------------------

def _first_candela(path: Path) -> float:
    """The first candela value of an LM-63 file, read from its text."""
    lines = path.read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("TILT"))
    n_v, n_h = (int(x) for x in lines[k + 1].split()[3:5])
    numbers = " ".join(lines[k + 3:]).split()   # vertical, horizontal angles, candela
    return float(numbers[n_v + n_h])


def test_luminance_straight_below_a_luminaire():
    from luxkit import read

    dist = read(STREETLIGHT)
    road = _road(dist, overhang_m=0.5, tilt_deg=0.0)
    sets = luminaire_sets(road, -1.0, 1.0)       # the one luminaire at x = 0
    (lum_xyz,) = [p for s in sets for p in s.positions_m]
    point = np.array([[lum_xyz[0], lum_xyz[1], 0.0]])
    got = luminance(point, (-60.0, 1.75, 1.5), light_pairs(point, sets), road.surface)
    i00 = _first_candela(STREETLIGHT)             # I(0, 0) as the file writes it: 2039.91 cd
    assert i00 == 2039.91
    assert got.cd_m2[0] == pytest.approx(i00 * 0.0294 / 8.0 ** 2 * 0.8, rel=1e-12)


def test_constant_intensity_over_a_constant_r_table():
    flat = parse_r_table("x 0 180\n0 100 100\n12 100 100\n")   # r = 0.01 everywhere
    road = Road((Strip("lane", 3.5), Strip("lane", 3.5)),
                (PoleRow(_iso(1000.0), 20.0, 10.0, overhang_m=1.0),), flat, 0.8)
    res = calculate(road)
    # luminaires within 5 H = 50 m of the field 0..20 m: x = -40, -20, 0, 20, 40, 60
    assert res.luminaires_counted == 6
    for lum in res.luminance_cd_m2:
        assert lum == pytest.approx(6 * 1000.0 * 0.01 / 10.0 ** 2 * 0.8, rel=1e-12)
    assert res.figures["Uo"] == pytest.approx(1.0) and res.figures["Ul"] == pytest.approx(1.0)


def test_threshold_increment_of_one_luminaire_by_hand():
    s = LuminaireSet(0, Luminaire(_iso(1000.0), (0, 0, 0)), np.array([[50.0, 0.0, 10.0]]),
                     1.0, 0.0, 1.0)
    veil = veiling_luminance([[0.0, 0.0, 1.5]], [s])
    # by hand: in the vertical plane of the line of sight, theta = elevation + 1 deg
    d = math.hypot(50.0, 8.5)
    theta = math.degrees(math.atan(8.5 / 50.0)) + 1.0
    e_eye = 1000.0 * math.cos(math.radians(theta)) / d ** 2
    k = 9.86 * (1 + (23 / 66.4) ** 4)
    assert veil.lv_cd_m2[0] == pytest.approx(k * e_eye / theta ** 2, rel=1e-12)
    assert float(threshold_increment(veil.lv_cd_m2[0], 0.8)) == pytest.approx(
        65 * k * e_eye / theta ** 2 / 0.8 ** 0.8, rel=1e-12)
    assert float(threshold_increment(0.2, 6.0)) == pytest.approx(95 * 0.2 / 6.0 ** 1.05)
    # screened above 20 deg (atan(8.5 / 20) = 23 deg) and behind the eye: nothing
    near = replace(s, positions_m=np.array([[20.0, 0.0, 10.0], [-30.0, 0.0, 10.0]]))
    assert veiling_luminance([[0.0, 0.0, 1.5]], [near]).lv_cd_m2[0] == 0.0


@pytest.mark.parametrize("spacing, expected", [
    (25.0, 1.25 + 2.5 * np.arange(10)),
    (30.0, 1.5 + 3.0 * np.arange(10)),
    (36.0, 1.5 + 3.0 * np.arange(12)),
    (50.0, 50 / 34 + 50 / 17 * np.arange(17)),
])
def test_grid_positions_follow_the_standard(spacing, expected):
    res = calculate(_road(_iso(), spacing_m=spacing, offset_m=0.0))
    assert res.grid.x_m == pytest.approx(expected, abs=1e-12)
    # three points per 3.5 m lane at 1/6, 1/2, 5/6 of it; observers 60 m back, 1.5 m, centre
    assert res.grid.y_m == pytest.approx([0.5833333, 1.75, 2.9166667, 4.0833333, 5.25,
                                          6.4166667], abs=1e-6)
    assert [x.observer_m for x in res.lanes] == [(-60.0, 1.75, 1.5), (-60.0, 5.25, 1.5)]
    assert grids.ti_observer_start_m(0.0, 8.0) == pytest.approx(-2.75 * 6.5)


# ---------------------------------------------------------------------------
# the pose and symmetry
# ---------------------------------------------------------------------------

def test_pose_puts_the_street_side_over_the_road_and_tilt_towards_it():
    # light only on the C0 side (IES street side): a right-kerb luminaire lights +y only
    g = np.array([0.0, 30.0, 60.0, 89.0, 90.0])
    c = np.array([0.0, 90.0, 180.0, 270.0])
    cd = np.array([[100, 100, 100, 100, 0], [100, 0, 0, 0, 0], [100, 0, 0, 0, 0],
                   [100, 0, 0, 0, 0]], dtype=float)
    dist = Distribution.from_arrays(c, g, cd)
    assert street_side(dist)[0] == 0.0
    road = _road(dist, overhang_m=0.0, tilt_deg=10.0)
    (s,) = luminaire_sets(road, -1, 1)
    e = horizontal(light_pairs([[0, 6.0, 0], [0, -6.0, 0]], [s]))
    assert e[0] > 0 and e[1] == 0
    direction, spin = pose(+1, 10.0, 0.0)
    assert direction[1] == pytest.approx(math.sin(math.radians(10)))  # towards the road


def _mirror_pair():
    from luxkit import read

    dist = read(STREETLIGHT)   # bilateral about C0-C180: a mirror of itself across the road
    strips = (Strip("footway", 2.0), Strip("lane", 3.5), Strip("lane", 3.0), Strip("verge", 1.5))
    a = _road(dist, strips=strips, side="right", overhang_m=0.5, tilt_deg=5.0)
    b = _road(dist, strips=strips[::-1], side="left", overhang_m=0.5, tilt_deg=5.0)
    return calculate(a), calculate(b)


def test_a_mirrored_layout_gives_mirrored_values():
    ra, rb = _mirror_pair()
    width = 10.0
    assert rb.grid.y_m == pytest.approx(width - ra.grid.y_m[::-1])
    for k in (0, 1):
        la = ra.luminance_cd_m2[k].reshape(ra.grid.shape)
        lb = rb.luminance_cd_m2[1 - k].reshape(rb.grid.shape)[::-1]
        assert lb == pytest.approx(la, rel=1e-9)
        assert rb.lanes[1 - k].ti_pct == pytest.approx(ra.lanes[k].ti_pct, rel=1e-9)
    for key in ("Lavg", "Uo", "Ul", "fTI"):
        assert rb.figures[key] == pytest.approx(ra.figures[key], rel=1e-9)


def test_staggered_is_the_sum_of_two_shifted_single_rows():
    from luxkit import read

    dist = read(STREETLIGHT)
    stag = _road(dist, arrangement="staggered", overhang_m=0.5, tilt_deg=5.0)
    res = calculate(stag)
    right = _road(dist, side="right", overhang_m=0.5, tilt_deg=5.0)
    left = _road(dist, side="left", overhang_m=0.5, tilt_deg=5.0, offset_m=15.0)
    lo, hi = -5 * 8.0, 30.0 + 5 * 8.0
    pts = res.grid.points
    for k, lane in enumerate(res.lanes):
        parts = [luminance(pts, lane.observer_m, light_pairs(pts, luminaire_sets(r, lo, hi)),
                           stag.surface).cd_m2 for r in (right, left)]
        assert res.luminance_cd_m2[k] == pytest.approx(parts[0] + parts[1], rel=1e-12)


def test_twin_central_is_symmetric_about_the_median():
    from luxkit import read

    strips = (Strip("lane", 3.5), Strip("lane", 3.5), Strip("median", 2.0), Strip("lane", 3.5),
              Strip("lane", 3.5))
    road = _road(read(STREETLIGHT), strips=strips, arrangement="twin-central", height_m=10.0,
                 overhang_m=1.0, tilt_deg=5.0)
    sets = luminaire_sets(road, -1, 1)
    # one pole at the median centre (y = 8): luminaires 1 m over each carriageway
    assert sorted(p[1] for s in sets for p in s.positions_m) == [6.0, 10.0]
    assert sorted(s.facing_y for s in sets) == [-1.0, 1.0]
    res = calculate(road)
    assert res.grid.y_m == pytest.approx(16.0 - res.grid.y_m[::-1])
    for k in range(4):
        a = res.luminance_cd_m2[k].reshape(res.grid.shape)
        b = res.luminance_cd_m2[3 - k].reshape(res.grid.shape)[::-1]
        assert a == pytest.approx(b, rel=1e-9)


def test_rp8_observer_is_83_m_before_each_point_at_1_45_m():
    road = load_road(STREET)
    rp8 = calculate_rp8(road)
    pts = rp8.grid.points
    sets = field_luminaires(road)
    k = 13
    eye = (pts[k, 0] - 83.07, pts[k, 1], 1.45)
    one = luminance(pts[k:k + 1], eye, light_pairs(pts[k:k + 1], sets), road.surface)
    assert rp8.luminance_cd_m2[k] == pytest.approx(one.cd_m2[0], rel=1e-12)
    assert sorted(set(rp8.grid.y_m.round(6))) == [2.875, 4.625, 6.375, 8.125]  # quarter lines


def test_road_illuminance_agrees_with_luxkits_kernel():
    from luxkit import read

    road = _road(read(STREETLIGHT), arrangement="opposite", overhang_m=1.0, tilt_deg=10.0)
    sets = field_luminaires(road)
    # EN 13201-3 computes with point sources, as luxkit.road does: the kernel's too
    lums = [Luminaire(s.prototype.dist, position=p, direction=s.prototype.aim_direction,
                      spin_deg=s.prototype.spin_deg, maintenance_factor=s.maintenance_factor,
                      point_source=True)
            for s in sets for p in s.positions_m]
    pts = np.array([[3.0, 1.0, 0.0], [12.0, 4.0, 0.0], [27.0, 6.5, 0.0]])
    pairs = light_pairs(pts, sets)
    assert horizontal(pairs) == pytest.approx(illuminance(pts, [0, 0, 1], lums), rel=1e-9)
    up = pts + [0, 0, 1.5]
    pairs = light_pairs(up, sets)
    assert semicylindrical(pairs, (1, 0)) == pytest.approx(
        illuminance(up, [1, 0, 0], lums, mode="semicylindrical"), rel=1e-9)
    assert vertical(pairs, (-1, 0)) == pytest.approx(illuminance(up, [-1, 0, 0], lums),
                                                     rel=1e-9)


# ---------------------------------------------------------------------------
# Radiance: the r-table as a BRDF (tests/_radiance_road.py)
# ---------------------------------------------------------------------------

def test_luminance_matches_radiance(tmp_path):
    """Radiance with the r-table as the road's BRDF: plasdata over a data file (linear
    interpolation) and plasfunc over a function file doing the three-point Lagrange
    interpolation in Radiance's own expression language. benchmarks/road_radiance.py runs
    three layouts (single, opposite, staggered; IES and EULUMDAT files; R1, R3, R4): every
    point within 2.4e-6 for both interpolations, Lavg and Uo within 1e-6."""
    import _radiance_road as rr

    if not rr.available():
        pytest.skip("pyradiance (Radiance binaries) not installed")
    road = load_road(STREET)
    linear = replace(road, surface=replace(road.surface, interpolation="linear"))
    sets = field_luminaires(road)
    pts = res_pts = calculate(road).grid.points
    for method, r in (("quadratic", road), ("linear", linear)):
        res = calculate(r)
        assert np.array_equal(res.grid.points, res_pts)
        for k, lane in enumerate(res.lanes):
            ref = rr.radiance_luminance(sets, road.surface, STREETLIGHT,
                                        np.tile(lane.observer_m, (len(pts), 1)), pts,
                                        tmp_path / f"{method}{k}", interpolation=method)
            mine = res.luminance_cd_m2[k]
            assert mine == pytest.approx(ref, rel=1e-4)
            assert mine.mean() == pytest.approx(ref.mean(), rel=1e-5)
            assert mine.min() / mine.mean() == pytest.approx(ref.min() / ref.mean(), rel=1e-5)


# ---------------------------------------------------------------------------
# the optimiser on corpus street lights
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["luxcore/ASA_15M_R2.ies", "eulumdat-plot/sample_23_isym3.ldt"])
def test_spacing_table_meets_and_the_next_step_fails(name):
    path = CORPUS / name
    if not path.is_file():
        pytest.skip("corpus not present")
    from conftest import read_quietly

    road = Road((Strip("verge", 2.0), Strip("lane", 3.5), Strip("lane", 3.5), Strip("verge", 2.0)),
                (PoleRow(read_quietly(path), 30.0, 10.0, overhang_m=1.0),), r_table("R3"), 0.8)
    steps = list(range(10, 42, 2))
    table = spacing_table(road, "M4", spacings_m=steps, heights_m=[10.0])
    (row,) = table.rows
    assert row.spacing_m is not None and row.next_spacing_m == row.spacing_m + 2
    at = calculate(replace(road, lighting_class="M4").with_row(0, spacing_m=row.spacing_m))
    beyond = calculate(replace(road, lighting_class="M4").with_row(0, spacing_m=row.next_spacing_m))
    assert at.compliance[0].meets and not beyond.compliance[0].meets
    assert row.next_failure.startswith("M4 " + beyond.compliance[0].first_failure.criterion.figure)


def test_spacing_table_needs_a_class():
    road = _road(_iso())
    with pytest.raises(InputError, match="needs a class"):
        spacing_table(road, spacings_m=[20, 30])


# ---------------------------------------------------------------------------
# classes
# ---------------------------------------------------------------------------

def test_compliance_names_the_first_failure_and_the_best_class():
    c = check("M2", {"Lavg": 1.2, "Uo": 0.45, "Ul": 0.65, "fTI": 12, "REI": 0.4})
    assert not c.meets and c.first_failure.criterion.figure == "Lavg"
    assert c.best == "M3"   # M3: Lavg >= 1.0, Uo >= 0.4, Ul >= 0.6, fTI <= 15, REI >= 0.3
    assert check("P3", {"Eavg": 8.0, "Emin": 1.6}).meets
    assert check("SC4", {"Esc_min": 2.9}).first_failure.criterion.figure == "Esc_min"


# ---------------------------------------------------------------------------
# road files
# ---------------------------------------------------------------------------

_GOOD = """
surface = "R3"
[[strip]]
kind = "lane"
width = 3.5
[[pole_row]]
file = "streetlight.ies"
spacing = 30
height = 8
"""


@pytest.mark.parametrize("edit, message", [
    (("spacing = 30", "spacing = -3"), "road.toml:8: [[pole_row]] #1: expected 'spacing' > 0, found -3"),
    (("kind = \"lane\"", "kind = \"road\""), "road.toml:4: [[strip]] #1: expected 'kind' as one of"),
    (("height = 8", "height = 8\ncolour = 1"), "road.toml:10: [[pole_row]] #1: unknown key 'colour'"),
    (("surface = \"R3\"", "surface = \"R9\""), "road.toml:2: unknown road surface 'R9'"),
    (("spacing = 30", "spacing = 30\narrangement = \"twin-central\""),
     "road.toml: a twin-central row needs a 'median' strip between lanes"),
    (("[[pole_row]]", "[[pole_row]\n"), "road.toml: invalid TOML"),
    (("surface = \"R3\"", "surface = \"R3\"\nclass = \"M9\""),
     "road.toml:3: the carriageway's class must be one of M1, M2"),
    (("width = 3.5", "width = 3.5\nclass = \"P2\""),
     "road.toml:6: [[strip]] #1: a lane takes the road's class"),
    (("surface = \"R3\"", "rp8_class = \"major\""), "road.toml:2: unknown RP-8 class 'major'"),
])
def test_road_file_errors_name_the_line_and_key(tmp_path, edit, message):
    (tmp_path / "streetlight.ies").write_bytes(STREETLIGHT.read_bytes())
    f = tmp_path / "road.toml"
    f.write_text(_GOOD.replace(*edit))
    with pytest.raises(InputError) as exc:
        load_road(f)
    assert str(exc.value).startswith(message), str(exc.value)


def test_road_file_luminaire_must_lie_in_its_folder(tmp_path):
    f = tmp_path / "road.toml"
    f.write_text(_GOOD.replace("streetlight.ies", str(STREETLIGHT)))
    with pytest.raises(InputError, match="outside the road file's folder"):
        load_road(f)
    assert load_road(f, allow_paths=True).rows[0].dist.max_intensity_cd > 0


def test_sample_street_and_rp8():
    road = load_road(STREET)
    res = calculate(road)
    assert [c.target for c in res.compliance] == ["M4", "P4"]
    assert res.compliance[0].summary().startswith("M4: not met (first failing: Uo >= 0.4")
    rp8 = calculate_rp8(road)
    assert rp8.grid.shape == (4, 20)       # quarter lines of 2 lanes; 20 points for 30 m
    assert [c.target for c in rp8.compliance] == ["rp8:collector/medium",
                                                  "rp8-e:collector/medium"]
    text = csv_text(res).splitlines()
    assert text[0].startswith("grid,area,x_m,y_m,z_m,illuminance_lx,luminance_cd_m2_lane_1")
    assert len(text) == 1 + 60 + 60 + 30   # luminance points, carriageway E, footway E


# ---------------------------------------------------------------------------
# outputs: CLI, plan, report
# ---------------------------------------------------------------------------

def test_cli_road_json_and_files(tmp_path):
    from typer.testing import CliRunner

    from cli.main import app

    csv_p, plan, rep = tmp_path / "g.csv", tmp_path / "plan.png", tmp_path / "r.html"
    out = CliRunner().invoke(app, ["road", str(STREET), "--json", "--csv", str(csv_p),
                                   "--plan", str(plan), "--report", str(rep),
                                   "--spacings", "20:30:5"])
    assert out.exit_code == 0, out.output
    doc = json.loads(out.stdout)
    assert doc["figures"]["Lavg"] == pytest.approx(calculate(load_road(STREET)).figures["Lavg"])
    assert doc["rp8"]["figures"]["Lavg/Lmin"] > 1 and len(doc["spacing_table"]["rows"]) == 1
    assert [o["path"] for o in doc["outputs"]] == [str(csv_p), str(plan), str(rep)]
    assert "<svg" in rep.read_text() and "Compliance" in rep.read_text()
    assert plan.stat().st_size > 10_000


def test_cli_road_error_is_one_line(tmp_path):
    from typer.testing import CliRunner

    from cli.main import app

    bad = tmp_path / "road.toml"
    bad.write_text("[[strip]]\nkind = 'lane'\nwidth = 0\n[[pole_row]]\nfile = 'x.ies'\n")
    out = CliRunner().invoke(app, ["road", str(bad)])
    assert out.exit_code == 1
    assert out.stderr.strip() == ("luxkit: error: road.toml:3: [[strip]] #1: expected 'width' "
                                  "> 0, found 0")


def test_plan_picture_draws_isoluminance_lines():
    from luxkit.road.plan import plan_luminance, plan_picture

    res = calculate(load_road(STREET))
    fig = plan_picture(res)
    ax = fig.axes[0]
    assert ax.collections and len(ax.texts) > 4   # contours, labels and strip names
    x, y, lum = plan_luminance(res)
    # the picture's grid holds the calculation's own value where they share a point:
    # x = 1.5 m, the centre line of lane 1 (y = 3.75 m)
    j, i = int(np.argmin(abs(x - 1.5))), int(np.argmin(abs(y - 3.75)))
    assert (x[j], y[i]) == (pytest.approx(res.grid.x_m[0]), pytest.approx(res.grid.y_m[1]))
    assert lum[i, j] == pytest.approx(res.luminance_cd_m2[0].reshape(res.grid.shape)[1, 0],
                                      rel=1e-12)
    assert np.isnan(lum[0, 0]) is np.False_ or np.isfinite(lum).sum() == lum.size
