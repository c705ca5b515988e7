"""Emergency lighting (issue 27): routes, areas and points per EN 1838 / NFPA 101, the glare
check, the spacing tables, the scene tables, the CLI, the plan and the report section.

The truths are closed forms (an isotropic source: E = I h / d^3 on the floor, I x / d^3 on
a vertical face), the standards' limits, and the engine's own multi-luminaire calculation
of a layout placed luminaire by luminaire (for the spacing tables, which sum one
luminaire's light moved by each offset).
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import trimesh
from typer.testing import CliRunner

import luxkit
from luxkit import Distribution, InputError
from luxkit.emergency import (EmergencyPlan, EscapeRoute, HighRiskArea, OpenArea, SafetyPoint,
                              check, glare_limit_cd, load_emergency, parse_emergency, rule_set,
                              spacing_table, zone_max_intensity)
from luxkit.emergency.luminaires import EmergencyLuminaire
from luxkit.emergency.spacing import REACH_MH
from luxkit.illuminance import Luminaire
from luxkit.scene import Scene

from conftest import CORPUS

SCENES = Path(__file__).resolve().parent.parent / "data" / "scenes"


def _iso(cd: float = 1000.0) -> Distribution:
    return Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[cd, cd, cd]])


def _plan(lums, *, routes=(), opens=(), risks=(), points=(), scene=None, end=None,
          hours=3.0) -> EmergencyPlan:
    em = tuple(EmergencyLuminaire(lum, "test", "test", hours, end) for lum in lums)
    return EmergencyPlan(scene or Scene(), em, tuple(routes), tuple(opens), tuple(risks),
                         tuple(points))


def _check(plan, rules=("en1838-2013",), **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", luxkit.LuxkitWarning)
        return check(plan, list(rules), **kw)


def _e_floor(cd, lum_xyz, pt_xyz) -> float:
    """Inverse-square-cosine on a horizontal floor, by hand."""
    dx, dy, dz = (np.asarray(lum_xyz, float) - np.asarray(pt_xyz, float))
    return cd * dz / (dx * dx + dy * dy + dz * dz) ** 1.5


# -- closed forms ----------------------------------------------------------------------------

def test_one_isotropic_luminaire_over_a_straight_route_by_hand():
    """Centre-line minimum and its position, and the band's, equal I h / d^3 by hand."""
    h, x0, length, width = 3.0, 2.0, 10.0, 2.0
    route = EscapeRoute("r", [[0.0, 0.0], [length, 0.0]], width)
    res = _check(_plan([Luminaire(_iso(), position=(x0, 0, h))], routes=[route]))
    f = res.targets[0].figures
    # the farthest centre-line point is the end x = 10: E = 1000 * 3 / (9 + 64)^1.5
    assert f["centre_min_at"] == pytest.approx([length, 0.0, 0.0])
    assert f["centre_min_lx"] == pytest.approx(3000.0 / 73.0 ** 1.5, rel=1e-9)
    assert f["centre_min_lx"] == pytest.approx(4.8099, abs=1e-4)
    assert f["centre_max_lx"] == pytest.approx(1000.0 / 9.0, rel=1e-9)  # at the foot
    # the band's edge W/4 = 0.5 m aside at the far end
    assert f["band_min_lx"] == pytest.approx(3000.0 / (73.0 + 0.25) ** 1.5, rel=1e-9)
    assert abs(f["band_min_at"][1]) == pytest.approx(0.5)
    assert f["centre_ratio"] == pytest.approx((1000 / 9) / (3000 / 73 ** 1.5), rel=1e-9)


def test_two_luminaires_at_spacing_s_the_midpoint_is_the_sum_of_the_two():
    h, s = 2.8, 7.0
    a, b = Luminaire(_iso(), position=(0, 0, h)), Luminaire(_iso(), position=(s, 0, h))
    route = EscapeRoute("r", [[0.0, 0.0], [s, 0.0]], 1.0)
    f = _check(_plan([a, b], routes=[route])).targets[0].figures
    one = _e_floor(1000, (0, 0, h), (s / 2, 0, 0))
    assert f["centre_min_at"] == pytest.approx([s / 2, 0.0, 0.0])
    assert f["centre_min_lx"] == pytest.approx(2 * one, rel=1e-9)
    alone = [_check(_plan([lum], routes=[route])).targets[0].points["centre line"]
             for lum in (a, b)]
    mid = int(np.argmin(np.abs(alone[0][0][:, 0] - s / 2)))
    assert alone[0][1][mid] + alone[1][1][mid] == pytest.approx(f["centre_min_lx"], rel=1e-12)


def test_an_l_shaped_route_is_sampled_through_the_bend():
    """A luminaire at the corner lights the centre-line points on both legs alike."""
    h = 3.0
    route = EscapeRoute("L", [[0.0, 0.0], [5.0, 0.0], [5.0, 5.0]], 2.0)
    res = _check(_plan([Luminaire(_iso(), position=(5, 0, h))], routes=[route]))
    pts, lux = res.targets[0].points["centre line"]
    leg1, leg2 = pts[:, 1] < 1e-9, pts[:, 0] > 5 - 1e-9
    assert leg1.sum() > 40 and leg2.sum() > 40 and np.all(lux > 0)
    assert np.all(np.diff(pts[:, 0][leg1]) > 0)   # in order along the first leg
    for d in (0.5, 2.0, 4.5):  # symmetric about the corner, by hand
        e1 = lux[np.argmin(np.hypot(pts[:, 0] - (5 - d), pts[:, 1]))]
        e2 = lux[np.argmin(np.hypot(pts[:, 0] - 5, pts[:, 1] - d))]
        assert e1 == pytest.approx(e2, rel=1e-12)
        assert e1 == pytest.approx(_e_floor(1000, (5, 0, h), (5 - d, 0, 0)), rel=1e-12)
    # the band round the outer side of the bend: points W/4 from the vertex
    band = res.targets[0].points["central band"][0]
    outer = (band[:, 0] > 5 + 1e-6) & (band[:, 1] < -1e-6)
    assert outer.any()
    assert np.hypot(band[outer, 0] - 5, band[outer, 1]).max() == pytest.approx(0.5)
    assert res.targets[0].figures["length_m"] == pytest.approx(10.0)


def test_an_open_area_core_leaves_the_border_out_closed_form():
    """Emin of an open area is at the core's corner, 0.5 m in from the walls."""
    h, cd = 3.0, 500.0
    area = OpenArea("hall", [[0, 0], [4, 0], [4, 4], [0, 4]], step_m=0.25)
    f = _check(_plan([Luminaire(_iso(cd), position=(2, 2, h))], opens=[area])).targets[0].figures
    assert f["min_lx"] == pytest.approx(_e_floor(cd, (2, 2, h), (0.5, 0.5, 0)), rel=1e-9)
    assert f["max_lx"] == pytest.approx(cd / h ** 2, rel=1e-9)
    assert f["ratio"] == pytest.approx(f["max_lx"] / f["min_lx"])


def test_a_safety_point_gets_the_vertical_illuminance_by_hand():
    lum = Luminaire(_iso(), position=(0, 0, 3))
    p = SafetyPoint("first aid", [2.0, 0.0, 1.2], [-1.0, 0.0, 0.0])   # faces the luminaire
    f = _check(_plan([lum], points=[p])).targets[0].figures
    d = math.hypot(2.0, 1.8)
    assert f["ev_lx"] == pytest.approx(1000 * 2.0 / d ** 3, rel=1e-9)  # I cos / d^2


def test_obstructions_cast_shadows_and_reflectances_are_not_counted(tmp_path):
    """A wall across the route darkens the far side; a reflecting floor adds nothing."""
    wall = trimesh.creation.box(extents=(0.1, 4.0, 2.5))
    wall.apply_translation((3.0, 0.0, 1.25))
    scene = Scene(occluders=[wall], reflectance={})
    lum = Luminaire(_iso(), position=(1, 0, 2.4))
    route = EscapeRoute("r", [[0.0, 0.0], [6.0, 0.0]], 1.0)
    res = _check(_plan([lum], routes=[route], scene=scene))
    pts, lux = res.targets[0].points["centre line"]
    assert np.all(lux[pts[:, 0] > 3.2] == 0.0) and np.all(lux[pts[:, 0] < 2.8] > 0)
    free = _check(_plan([lum], routes=[route], scene=scene), shadows=False)
    assert free.targets[0].figures["centre_min_lx"] > 0
    # reflectances are ignored: the same result as without them, and said so
    scene.meshes["wall"] = wall
    scene.reflectance["wall"] = np.full(len(wall.faces), 0.8)
    again = _check(_plan([lum], routes=[route], scene=scene))
    assert np.array_equal(again.targets[0].points["centre line"][1], lux)
    assert "reflectances are not used" in " ".join(again.calculation.notes)


# -- the rule sets ---------------------------------------------------------------------------

def _corridor_result(cd, h=3.0, s=6.0, width=2.0, rules=("en1838-2013",), end=None):
    lums = [Luminaire(_iso(cd), position=(x, 0, h)) for x in (0.0, s)]
    route = EscapeRoute("r", [[0.0, 0.0], [s, 0.0]], width)
    return _check(_plan(lums, routes=[route], end=end), rules)


def test_en1838_2013_route_limits_and_clauses():
    # midpoint: 2 I h / (h^2 + 9)^1.5 = 0.1179 I / 10 ... pick I for exactly 1 lx there
    cd = 1.0 / (2 * 3.0 / (9.0 + 9.0) ** 1.5)
    ok = _corridor_result(cd * 1.001).assessments[0]
    bad = _corridor_result(cd * 0.999).assessments[0]
    assert ok.passed
    assert not bad.passed
    (fail,) = [c for c in bad.checks if not c.passed]
    assert fail.criterion.clause == "EN 1838:2013 4.2.1" and fail.required == 1.0
    assert fail.criterion.label == "Emin on the centre line"


def test_the_2024_edition_asks_1_lx_over_the_central_zone():
    """Centre line 1 lx passes 2013; the band's edge at 0.9 lx fails 2024 (1 lx there)."""
    res = _corridor_result(1.0 / (2 * 3.0 / 18.0 ** 1.5) * 1.001,
                           rules=("en1838-2013", "en1838-2024"))
    y13, y24 = res.assessments
    assert y13.rules.name == "EN 1838:2013" and y24.rules.name == "EN 1838:2024"
    assert y13.passed and not y24.passed
    assert [c.criterion.figure for c in y24.checks if not c.passed] == ["zone_min_lx"]
    f = res.targets[0].figures
    assert f["zone_border_m"] == 0.5 and f["zone_min_lx"] < 1.0 <= f["centre_min_lx"]


def test_zone_border_and_wide_routes_as_strips():
    from luxkit.emergency.targets import zone_border_m
    assert zone_border_m(1.2) == pytest.approx(0.3) and zone_border_m(3.0) == 0.5
    route = EscapeRoute("wide", [[0, 0], [10, 0]], 4.5)
    assert [(round(c, 6), round(w, 6)) for c, w in route.strips(2.0)] == \
        [(-1.5, 1.5), (0.0, 1.5), (1.5, 1.5)]
    res = _check(_plan([Luminaire(_iso(), position=(5, 0, 3))], routes=[route]))
    f = res.targets[0].figures
    assert f["strips"] == 3
    # the worst strip is an outer one: its centre line 1.5 m aside, at the route's end
    assert f["centre_min_lx"] == pytest.approx(_e_floor(1000, (5, 0, 3), (0, 1.5, 0)),
                                               rel=1e-9)


def test_nfpa_101_average_minimum_ratio_and_end_of_duration():
    res = _corridor_result(200.0, rules=("nfpa101",), end=0.6)
    f = res.targets[0].figures
    assert f["path_avg_end_lx"] == pytest.approx(0.6 * f["path_avg_lx"], rel=1e-12)
    assert f["path_min_end_lx"] == pytest.approx(0.6 * f["path_min_lx"], rel=1e-12)
    nfpa = res.assessments[0]
    limits = {c.criterion.figure: c.required for c in nfpa.checks}
    assert limits == {"path_avg_lx": 10.8, "path_min_lx": 1.1, "path_avg_end_lx": 6.5,
                      "path_min_end_lx": 0.65, "path_ratio": 40.0}
    assert nfpa.glare == () and all(d.required_h == 1.5 for d in nfpa.durations)
    # the average is length-weighted along the centre line: the trapezoid rule, by hand
    x = np.linspace(0, 6, 61)
    e = np.array([_e_floor(200, (0, 0, 3), (xi, 0, 0)) + _e_floor(200, (6, 0, 3), (xi, 0, 0))
                  for xi in x])
    assert f["path_avg_lx"] == pytest.approx(np.trapezoid(e, x) / 6, rel=1e-12)


def test_high_risk_area_ten_percent_never_below_15_lx():
    rs = rule_set("en1838-2013")
    (emin, ratio_limit) = rs.for_target("high_risk")
    assert emin.required(500.0) == pytest.approx(50.0) and emin.required(100.0) == 15.0
    assert ratio_limit.limit == 10.0 and ratio_limit.op == "<="
    area = HighRiskArea("lathe", [[0, 0], [1, 0], [1, 1], [0, 1]], task_lx=500.0,
                        step_m=0.1)
    res = _check(_plan([Luminaire(_iso(400.0), position=(0.5, 0.5, 3.0))], risks=[area]))
    c = [c for c in res.assessments[0].checks if c.criterion.figure == "min_lx"][0]
    # the corners, by hand: 400 * 3 / (9 + 0.5)^1.5 = 40.98 lx, below 10 % of 500 lx
    assert c.found == pytest.approx(_e_floor(400, (0.5, 0.5, 3), (0, 0, 0)), rel=1e-9)
    assert c.required == pytest.approx(50.0) and not c.passed


def test_rated_duration_against_the_rule_set_and_the_scene():
    lum = Luminaire(_iso(), position=(0, 0, 3))
    route = EscapeRoute("r", [[0, 0], [1, 0]], 1.0)
    res = _check(_plan([lum], routes=[route], hours=1.0), ("en1838-2013", "nfpa101"))
    en, nfpa = res.assessments
    assert en.durations[0].passed and nfpa.durations[0].passed is False
    assert "rated 1 h, below 1.5 h (NFPA 101 7.9.2.1.1)" in nfpa.failures()[-1]


def test_an_unknown_rule_set_names_the_valid_ones():
    with pytest.raises(InputError, match=r"unknown rule set 'en1838' \(valid: en1838-2013, "
                                         r"en1838-2024, nfpa101\)"):
        rule_set("en1838")


# -- glare -----------------------------------------------------------------------------------

@pytest.mark.parametrize("h, limit", [(2.4, 500.0), (2.8, 900.0), (3.2, 1600.0),
                                      (3.7, 2500.0), (4.2, 3500.0), (6.0, 5000.0)])
def test_glare_flags_a_luminaire_above_the_table_value_not_one_just_below(h, limit):
    assert glare_limit_cd(h) == limit
    route = EscapeRoute("r", [[0, 0], [4, 0]], 2.0)
    for cd, flagged in ((limit * 1.01, True), (limit * 0.99, False)):
        res = _check(_plan([Luminaire(_iso(cd), position=(2, 0, h))], routes=[route]))
        (g,) = res.assessments[0].glare
        assert g.max_cd == pytest.approx(cd) and g.limit_cd == limit
        assert g.mounting_height_m == pytest.approx(h)
        assert g.passed is (not flagged)


def test_glare_reads_the_60_to_90_zone_in_the_world_frame():
    """Only 60-90 deg from the downward vertical counts on a level route; a stair (level =
    false) counts every angle; a tilted luminaire's zone is the world's, not its own."""
    d = Distribution.from_arrays([0.0], [0.0, 60.0, 90.0, 180.0],
                                 [[3000.0, 100.0, 100.0, 0.0]])
    lum = Luminaire(d, position=(0, 0, 3))
    cd, polar, _ = zone_max_intensity(lum)
    assert cd == pytest.approx(100.0, rel=1e-12) and polar == 60.0
    assert zone_max_intensity(lum, (0.0, 180.0))[0] == pytest.approx(3000.0, rel=1e-12)
    stair = EscapeRoute("stair", [[0, 0], [4, 0]], 1.2, level=False)
    (g,) = _check(_plan([lum], routes=[stair])).assessments[0].glare
    assert g.zone_deg == (0.0, 180.0) and g.max_cd == pytest.approx(3000.0) and not g.passed
    # aimed 45 deg from down towards +x: world polar 60 deg towards +x is its own gamma 15,
    # the zone's direction nearest its axis: I = 3000 - 2900 * 15 / 60, by hand
    tilted = Luminaire(d, position=(0, 0, 3), aim=(3, 0, 0))
    cd, polar, az = zone_max_intensity(tilted)
    assert cd == pytest.approx(3000.0 - 2900.0 * 15.0 / 60.0, rel=1e-9)
    assert (polar, az) == (60.0, 0.0)


def test_glare_of_a_high_risk_area_uses_its_column_and_the_initial_light():
    area = HighRiskArea("press", [[0, 0], [2, 0], [2, 2], [0, 2]], task_lx=500.0)
    lum = Luminaire(_iso(1500.0), position=(1, 1, 2.8), maintenance_factor=0.5)
    (g,) = _check(_plan([lum], risks=[area])).assessments[0].glare
    assert g.limit_cd == 1800.0 and g.column == "high-risk task area"
    assert g.max_cd == pytest.approx(1500.0)  # initial: no maintenance factor


# -- the scene file --------------------------------------------------------------------------

def _scene(tmp_path: Path, body: str, *, ies="downlight.ies") -> Path:
    luxkit_samples = Path(__file__).resolve().parent.parent / "data" / "ies_samples"
    (tmp_path / ies).write_bytes((luxkit_samples / "downlight.ies").read_bytes())
    p = tmp_path / "s.toml"
    p.write_text(body)
    return p


_ROUTE = '[[escape_route]]\nname = "c"\npoints = [[0, 0], [6, 0]]\nwidth = 2.0\n'


def test_the_scene_tables_and_the_emergency_factor(tmp_path):
    p = _scene(tmp_path, '[[luminaire]]\nfile = "downlight.ies"\nposition = [3, 0, 3]\n'
                         'emergency_factor = 0.1\nrated_duration_h = 3\n'
                         'end_of_duration_factor = 0.8\n\n'
                         '[[luminaire]]\nname = "normal"\nfile = "downlight.ies"\n'
                         'position = [9, 0, 3]\n\n' + _ROUTE +
                         '[[open_area]]\npolygon = [[0, 2], [4, 2], [4, 6], [0, 6]]\n'
                         '[[high_risk_area]]\npolygon = [[5, 5], [6, 5], [6, 6]]\n'
                         'task_illuminance = 200\nz = 0.9\n'
                         '[[safety_point]]\nposition = [3, 1, 1.5]\nfacing = [0, -1, 0]\n'
                         '[emergency]\nrules = "nfpa101"\nduration_h = 2\n')
    plan = load_emergency(p)
    assert len(plan.luminaires) == 1  # the "normal" luminaire is off in emergency mode
    e = plan.luminaires[0]
    assert e.rated_duration_h == 3 and e.end_factor == 0.8
    normal_lm = luxkit.luminous_flux(e.luminaire.dist)
    assert normal_lm * e.initial_scale == pytest.approx(0.1 * normal_lm, rel=1e-12)
    assert plan.rules == ("nfpa101",) and plan.duration_h == 2
    assert [t.name for t in plan.targets] == ["c", "open area 1", "high-risk area 1",
                                              "safety point 1"]
    assert plan.high_risk_areas[0].z_m == 0.9
    # E = 0.1 x the normal light of the file, the same point
    res = _check(plan, ("nfpa101",))
    normal = luxkit.illuminance([[3, 0, 0]], [0, 0, 1], plan.scene.luminaires[:1])[0]
    pts, lux = res.targets[0].points["centre line"]
    assert lux[np.argmin(np.hypot(pts[:, 0] - 3, pts[:, 1]))] == pytest.approx(0.1 * normal)
    assert res.assessments[0].durations[0].required_h == 2.0


def test_an_emergency_file_in_the_same_pose(tmp_path):
    p = _scene(tmp_path, '[[luminaire]]\nfile = "downlight.ies"\nposition = [3, 0, 3]\n'
                         'emergency_file = "em.ies"\nspin_deg = 30\n' + _ROUTE)
    (tmp_path / "em.ies").write_bytes((tmp_path / "downlight.ies").read_bytes())
    plan = load_emergency(p)
    (e,) = plan.luminaires
    assert e.source == "emergency_file em.ies" and e.luminaire.spin_deg == 30
    assert (tmp_path / "em.ies").resolve() in [Path(f).resolve() for f in plan.scene.input_files]


def test_a_gldf_emergency_emitter_is_picked_up(tmp_path):
    from gldf_builder import DOWN_LM, EMERGENCY_LM, two_emitter_product

    two_emitter_product(tmp_path / "p.gldf")
    body = '[[luminaire]]\nfile = "p.gldf"\nposition = [3, 0, 3]\nrated_duration_h = 1\n' \
        + _ROUTE
    (tmp_path / "s.toml").write_text(body)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", luxkit.LuxkitWarning)  # the variants' notice
        plan = load_emergency(tmp_path / "s.toml")
        (e,) = plan.luminaires
        # EmergencyOnly in full, the Combined down light at its EBLF 0.1
        assert luxkit.luminous_flux(e.luminaire.dist) == pytest.approx(
            EMERGENCY_LM + 0.1 * DOWN_LM, rel=1e-9)
        assert "emergency emitters of p.gldf" in e.source
        (tmp_path / "s.toml").write_text(body.replace("rated_duration_h = 1",
                                                      "emergency = false"))
        with pytest.raises(InputError, match="no emergency luminaire"):
            load_emergency(tmp_path / "s.toml")


@pytest.mark.parametrize("extra, message", [
    ('emergency_factor = 0.1\nemergency_file = "x.ies"',
     "give 'emergency_file' or 'emergency_factor', not both"),
    ("emergency_factor = 1.5", "expected 'emergency_factor' > 0 and <= 1, found 1.5"),
    ("rated_duration_h = 2", "a rated duration for a luminaire without emergency light: add "
                             "emergency = true, emergency_file or emergency_factor"),
    ('emergency = "yes"', "expected 'emergency' as true or false, found 'yes'"),
])
def test_luminaire_key_errors(tmp_path, extra, message):
    p = _scene(tmp_path, f'[[luminaire]]\nfile = "downlight.ies"\nposition = [3, 0, 3]\n'
                         f'{extra}\n' + _ROUTE)
    with pytest.raises(InputError) as err:
        load_emergency(p)
    assert str(err.value) == f"s.toml: [[luminaire]] #1: {message}"


@pytest.mark.parametrize("table, message", [
    ('[[escape_route]]\npoints = [[0, 0], [6, 0]]\nwidth = -1',
     "[[escape_route]] #1: expected 'width' > 0, found -1"),
    ('[[escape_route]]\npoints = [[0, 0]]\nwidth = 1',
     "[[escape_route]] #1: expected 'points' as at least 2 points [x, y], found [[0, 0]]"),
    ('[[escape_route]]\npoints = [[0, 0], [1, 0], [0, 0.05]]\nwidth = 1',
     "[[escape_route]] #1: escape route 'route 1': turns by 177 deg at point 2, more than "
     "MAX_TURN_DEG = 150; give it as two routes"),
    ('[[escape_route]]\npoints = [[0, 0], [6, 0]]\nwidth = 1\ncolour = "red"',
     "[[escape_route]] #1: unknown key 'colour' (valid: level, name, points, step, width, z)"),
    ('[[open_area]]\npolygon = [[0, 0], [0.8, 0], [0.8, 0.8], [0, 0.8]]',
     "[[open_area]] #1: open area 'open area 1': the border of 0.5 m leaves no core"),
    ('[[high_risk_area]]\npolygon = [[0, 0], [1, 0], [1, 1]]',
     "[[high_risk_area]] #1: missing 'task_illuminance'"),
    ('[[safety_point]]\nposition = [0, 0, 1]\nfacing = [0, 0, 1]',
     "[[safety_point]] #1: safety point 'safety point 1': 'facing' must point sideways (the "
     "equipment's face is vertical), found [0.0, 0.0, 1.0]"),
    ('[emergency]\nrules = ["en1838-2099"]',
     "[emergency]: unknown rule set 'en1838-2099' (valid: en1838-2013, en1838-2024, nfpa101)"),
])
def test_target_errors_name_the_table(tmp_path, table, message):
    body = '[[luminaire]]\nfile = "downlight.ies"\nposition = [3, 0, 3]\nemergency = true\n' \
        + (_ROUTE if "escape_route" not in table else "") + table + "\n"
    p = _scene(tmp_path, body)
    with pytest.raises(InputError) as err:
        load_emergency(p)
    assert str(err.value) == f"s.toml: {message}"


def test_without_the_hook_the_tables_are_unknown_keys(tmp_path):
    p = _scene(tmp_path, '[[luminaire]]\nfile = "downlight.ies"\nposition = [3, 0, 3]\n'
                         + _ROUTE)
    with pytest.raises(InputError, match="unknown key 'escape_route'"):
        luxkit.load_scene(p)
    assert len(parse_emergency(p.read_text().replace("[3, 0, 3]\n", "[3, 0, 3]\nemergency = "
                                                     "true\n"), source="s.toml",
                               base_dir=tmp_path).luminaires) == 1


def test_the_sample_scene_passes_both_editions():
    with warnings.catch_warnings():
        warnings.simplefilter("error", luxkit.LuxkitWarning)
        res = check(load_emergency(SCENES / "emergency.toml"))
    assert [a.rules.name for a in res.assessments] == ["EN 1838:2013", "EN 1838:2024"]
    assert res.passed and len(res.plan.luminaires) == 8


# -- spacing tables --------------------------------------------------------------------------

_CORPUS_FILES = ["photon-v2/1.ies", "eulumdat-py/sample5.ldt"]
_FLUX_LM = 120.0     # an emergency module's flux, for the real files' distributions


def _corpus(name: str):
    path = CORPUS / name
    if not path.is_file():
        pytest.skip("corpus not present")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return luxkit.read(path)


def _route_verdict(dist, lum_x, length, h, width=2.0) -> bool:
    """EN 1838:2013 on a route [0, length] with luminaires at lum_x, the engine's calculation
    of each placed luminaire (not the table's shortcut)."""
    lums = [Luminaire(dist, position=(x, 0, h), flux_lm=_FLUX_LM) for x in lum_x]
    route = EscapeRoute("r", [[0.0, 0.0], [length, 0.0]], width)
    return _check(_plan(lums, routes=[route])).assessments[0].passed


@pytest.mark.parametrize("name", _CORPUS_FILES)
def test_spacing_table_meets_at_its_spacing_and_not_0_1_m_more(name):
    dist = _corpus(name)
    heights = [2.5, 3.0, 4.0]
    table = spacing_table(dist, heights, 2.0, cases=("route", "end_wall"), flux_lm=_FLUX_LM)
    reach = REACH_MH
    for h in heights:
        s = table.row(h, "route").spacing_m
        assert s is not None and table.row(h, "route").next_spacing_m == pytest.approx(s + 0.01)

        def row_x(sp):  # the row within the reach of the span [0, sp], placed one by one
            k = np.arange(-int(reach * h / sp) - 1, int((sp + reach * h) / sp) + 2)
            x = k * sp
            return x[(x >= -reach * h - 1e-9) & (x <= sp + reach * h + 1e-9)]

        assert _route_verdict(dist, row_x(s), s, h), (name, h, s)
        assert not _route_verdict(dist, row_x(s + 0.1), s + 0.1, h), (name, h, s)
        d = table.row(h, "end_wall").spacing_m
        assert d is not None
        assert _route_verdict(dist, [d], d, h)
        assert not _route_verdict(dist, [d + 0.1], d + 0.1, h)


def test_spacing_table_open_area_against_placed_luminaires():
    """The open-area spacing: a grid placed one by one meets 0.5 lx at S, not at S + 0.1."""
    h, s = 3.0, None
    table = spacing_table(_iso(60.0), [h], cases=("open_area",))
    s = table.row(h, "open_area").spacing_m
    reach = REACH_MH * h

    def verdict(sp):
        k = np.arange(-int(reach / sp) - 1, int((sp + reach) / sp) + 2) * sp
        lums = [Luminaire(_iso(60.0), position=(x, y, h)) for x in k for y in k
                if math.hypot(max(0, -x, x - sp), max(0, -y, y - sp)) <= reach + 1e-9]
        cell = OpenArea("cell", [[0, 0], [sp, 0], [sp, sp], [0, sp]], border_m=0.0,
                        step_m=sp / 12)
        return _check(_plan(lums, opens=[cell])).assessments[0].passed

    assert verdict(s) and not verdict(s + 0.1)


def test_spacing_table_turns_the_c_plane_along_the_route():
    """A distribution throwing light along C90: with c_along_deg = 90 the row spaces wider,
    and luminaires placed with spin 90 meet at that spacing, not 0.1 m more."""
    d = Distribution.from_arrays([0.0, 90.0], [0.0, 30.0, 60.0, 90.0],
                                 [[30.0, 20.0, 2.0, 0.0], [30.0, 40.0, 60.0, 0.0]],
                                 symmetry="quadrant")
    h = 3.0
    along0 = spacing_table(d, [h], cases=("route",)).row(h, "route").spacing_m
    along90 = spacing_table(d, [h], cases=("route",), c_along_deg=90.0).row(h, "route").spacing_m
    assert along90 > along0 + 1.0
    reach = REACH_MH * h

    def verdict(sp):
        x = np.arange(-int(reach / sp) - 1, int((sp + reach) / sp) + 2) * sp
        x = x[(x >= -reach - 1e-9) & (x <= sp + reach + 1e-9)]
        lums = [Luminaire(d, position=(xi, 0, h), spin_deg=90.0) for xi in x]
        return _check(_plan(lums, routes=[EscapeRoute("r", [[0, 0], [sp, 0]], 2.0)])
                      ).assessments[0].passed

    assert verdict(along90) and not verdict(along90 + 0.1)


def test_spacing_table_rows_and_errors():
    t = spacing_table(_iso(30.0), [2.5, 3.0], 1.2, rules="nfpa101")
    assert [r.case for r in t.rows] == ["route", "end_wall", "open_area"] * 2
    assert t.row(3.0, "open_area").note == "the rule set has no limit for this case"
    assert "NFPA 101" in (t.row(3.0, "route").next_failure or "")
    with pytest.raises(InputError, match="unknown spacing case 'corridor'"):
        spacing_table(_iso(), [3.0], cases=("corridor",))
    with pytest.raises(InputError, match="heights_m must be numbers > 0 m"):
        spacing_table(_iso(), [0.0])


# -- outputs ---------------------------------------------------------------------------------

runner = CliRunner()


def _cli(*args):
    from cli.main import app

    return runner.invoke(app, [str(a) for a in args])


def test_cli_emergency_json_plan_and_report(tmp_path):
    plan, rep = tmp_path / "plan.png", tmp_path / "r.html"
    res = _cli("emergency", SCENES / "emergency.toml", "--rules", "en1838-2013,nfpa101",
               "--plan", plan, "--report", rep, "--json")
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert doc["rules"] == ["en1838-2013", "nfpa101"]
    assert [a["edition"] for a in doc["assessments"]] == ["EN 1838:2013", "NFPA 101"]
    assert doc["assessments"][0]["passed"] is True
    assert [o["path"] for o in doc["outputs"]] == [str(plan), str(rep)]
    html = rep.read_text()
    assert "EN 1838:2013: criteria" in html and "disability glare" in html
    from matplotlib.image import imread
    img = imread(plan)
    assert img.shape[0] > 500 and img[..., :3].std() > 0.05  # not blank
    text = _cli("emergency", SCENES / "emergency.toml")
    assert text.exit_code == 0 and "EN 1838:2013: PASS" in text.stdout


def test_cli_emergency_spacing(tmp_path):
    res = _cli("emergency-spacing", SCENES / "luminaires" / "downlight.ies", "--factor",
               "0.05", "--heights", "2.5,3", "--json")
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    flux = luxkit.luminous_flux(luxkit.read(SCENES / "luminaires" / "downlight.ies"))
    assert doc["flux_lm"] == pytest.approx(0.05 * flux, rel=1e-9) and len(doc["rows"]) == 6
    assert doc["emergency_light"] == "the file x EBLF 0.05"
    bad = _cli("emergency-spacing", SCENES / "luminaires" / "downlight.ies", "--factor", "2")
    assert bad.exit_code == 1 and "emergency ballast lumen factor in (0, 1]" in bad.stderr


def test_report_section_blocks_for_the_project_report():
    from luxkit.emergency.report import emergency_section
    from luxkit.report import Picture, Section, Table

    res = check(load_emergency(SCENES / "emergency.toml"))
    sec = emergency_section(res)
    assert isinstance(sec, Section) and sec.title == "Emergency lighting"
    titles = [b.title for b in sec.blocks]
    assert "EN 1838:2024: criteria" in titles and any(isinstance(b, Picture) for b in sec.blocks)
    results = next(b for b in sec.blocks if isinstance(b, Table) and b.title.startswith("Results"))
    assert results.header[0][-2:] == ("EN 1838:2013", "EN 1838:2024")
    assert [r[0] for r in results.rows] == ["corridor", "lobby", "extinguisher"]
