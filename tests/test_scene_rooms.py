"""Rooms and objects from dimensions, surfaces that know the room, points inside objects,
requirements and compliance (issue 24).

Independent truths: the sample office drawn with hand-made meshes (office_meshes.toml),
a point's place in a prism (inward normals), energy conservation and the integrating
sphere (a closed room of one reflectance rho lit by flux F receives F / (1 - rho) in all),
grid points counted by hand, EN 12464-1's grid rule, the published EN 12464-1:2021 values.
"""

from __future__ import annotations

import json
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from luxkit import Distribution, InputError, LuxkitWarning
from luxkit.scene import load_scene, parse_scene
from luxkit.scene.compliance import scene_compliance
from luxkit.scene.maintenance import MaintenanceFactors
from luxkit.scene.requirements import EN12464_2021, requirement_of
from luxkit.scene.rooms import Opening, Room, inside_polygon
from luxkit.surfaces import en12464_spacing, surface_stats

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "data" / "scenes"
needs_samples = pytest.mark.skipif(not (SCENES / "luminaires" / "downlight.ies").is_file(),
                                   reason="sample files not built")

L_CORNERS = [(0, 0), (8, 0), (8, 4), (4, 4), (4, 8), (0, 8)]


def iso(_path, cd=1000.0):
    """An isotropic point source of ``cd`` candela (4 pi cd lm), whatever the file."""
    return Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[cd, cd, cd]])


def _work_plane_only(text: str) -> str:
    """A scene file's text with only its "work plane" surface and no observers."""
    head, *surfaces = re.split(r"(?m)^\[\[surface\]\]\n", text)
    head = re.sub(r"(?ms)^\[\[observer\]\].*", "", head)
    keep = [s.split("[[observer]]")[0] for s in surfaces if s.startswith('name = "work plane"')]
    return head + "".join("[[surface]]\n" + s for s in keep)


# ---------------------------------------------------------------------------
# rooms from dimensions
# ---------------------------------------------------------------------------

@needs_samples
def test_office_from_dimensions_gives_the_hand_made_meshes_work_plane():
    """office.toml ([[room]] size = [6, 4, 2.8], the window as an opening, the desk as
    boxes) against office_meshes.toml (the PLY files): the direct light is the same to
    rounding, the total within the solver's tolerance (measured: Eavg 471.82 vs 471.87 lx,
    Emin 345.50 vs 345.58 lx, Emax 752.56 vs 752.61 lx)."""
    got = {}
    for name in ("office.toml", "office_meshes.toml"):
        text = _work_plane_only((SCENES / name).read_text())
        sc = parse_scene(text, source=name, base_dir=SCENES)
        got[name] = sc.compute()
    room, meshes = got["office.toml"], got["office_meshes.toml"]
    a, b = room.direct_stats[0], meshes.direct_stats[0]
    assert (a.points, a.area_m2) == (b.points, b.area_m2) == (45, 15.0)
    for key in ("e_min_lx", "e_avg_lx", "e_max_lx"):
        assert getattr(a, key) == pytest.approx(getattr(b, key), rel=1e-9)
    a, b = room.stats[0], meshes.stats[0]
    for key in ("e_min_lx", "e_avg_lx", "e_max_lx"):
        assert getattr(a, key) == pytest.approx(getattr(b, key), rel=5e-3), key
    assert a.u0 == pytest.approx(b.u0, abs=5e-3)


def test_l_shaped_room_faces_point_into_its_volume():
    """Every face of an L-shaped room (corners given clockwise, with a window and a door)
    has its normal into the room: a step along it from the face's centre is inside the
    prism, a step against it outside."""
    room = Room("L", L_CORNERS[::-1], 3.0, floor_z_m=0.5, openings=(
        Opening(1, 1.0, 0.9, 2.0, 1.2), Opening(4, 0.5, 0.0, 0.9, 2.1, "door")))
    mesh, part, wall = room.mesh()
    c, n = np.asarray(mesh.triangles_center), np.asarray(mesh.face_normals)

    def inside(p):
        return inside_polygon(p[:, :2], L_CORNERS) & (p[:, 2] > 0.5) & (p[:, 2] < 3.5)

    assert inside(c + 1e-4 * n).all() and not inside(c - 1e-4 * n).any()
    # floor 48 m^2, ceiling 48 m^2, walls 32 m x 3 m, less the window and the door
    assert float(mesh.area) == pytest.approx(48 + 48 + 96 - 2.4 - 0.9 * 2.1, rel=1e-12)
    assert set(np.unique(wall[part == 1])) == {1, 2, 3, 4, 5, 6}


def test_closed_l_room_keeps_every_lumen():
    """A closed L-shaped room of reflectance 0.5 around two 1000 cd sources: all the flux
    lands on its surfaces, none escapes, what is absorbed is what was emitted, and the
    surfaces receive F / (1 - rho) = 2 F in all (the integrating sphere), to 0.1 %."""
    sc = parse_scene("""
[[room]]
name = "L"
corners = [[0, 0], [8, 0], [8, 4], [4, 4], [4, 8], [0, 8]]
height = 3.0
reflectance = 0.5
[[luminaire]]
file = "a.ies"
position = [2.0, 2.0, 2.5]
[[luminaire]]
file = "a.ies"
position = [2.0, 6.0, 2.5]
""", reader=iso)
    sol = sc.solve_interreflections(tolerance=1e-4)
    flux = 2 * 4 * math.pi * 1000.0
    assert sol.emitted_lm == pytest.approx(flux, rel=1e-12)
    assert sol.direct_lm == pytest.approx(flux, rel=1e-9) and sol.escaped_lm == 0.0
    assert sol.absorbed_lm == pytest.approx(flux, rel=1e-3)
    received = np.sum(sol.areas_m2 * (sol.direct_lx + sol.indirect_lx))
    assert received == pytest.approx(flux / (1 - 0.5), rel=1e-3)


def test_room_errors_name_the_table_and_key():
    cases = {
        'size = [6, 4]': "expected 'size' as 3 numbers",
        'size = [6, 4, 2.8]\ncorners = [[0, 0], [1, 0], [0, 1]]': "give exactly one of 'size'",
        'corners = [[0, 0], [4, 0], [4, 4], [1, -2]]\nheight = 3': "walls 1 and 3 cross",
        'size = [6, 4, 2.8]\n[[room.opening]]\nwall = 5\nposition = [0, 0]\nsize = [1, 1]':
            "opening on wall 5, but the room has walls 1 to 4",
        'size = [6, 4, 2.8]\n[[room.opening]]\nwall = 1\nposition = [5.5, 0.9]\nsize = [1, 1]':
            "5.5 m to 6.5 m along it, but the wall is 6 m long",
    }
    for body, message in cases.items():
        with pytest.raises(InputError, match=re.escape(message)) as err:
            parse_scene(f'[[room]]\nname = "r"\n{body}\n', source="s.toml")
        assert str(err.value).startswith("s.toml: [[room]] #1"), str(err.value)


# ---------------------------------------------------------------------------
# surfaces that know the room; points inside objects
# ---------------------------------------------------------------------------

def test_work_plane_over_a_rectangle_room_is_en12464_grid():
    """over = room: the floor rectangle at 0.8 m, the 0.5 m band left out, EN 12464-1's
    spacing: a 11 m x 9 m room gives the 10 m x 8 m area, p = 0.2 x 5^log10(10) = 1 m."""
    sc = parse_scene('[[room]]\nname = "r"\nsize = [11, 9, 3]\n'
                     '[[surface]]\nname = "wp"\nover = "r"\n')
    g = sc.surfaces[0].surface
    assert g.shape == (10, 8) and g.area_m2 == pytest.approx(80.0)
    assert g.points[0].tolist() == pytest.approx([1.0, 1.0, 0.8])


def test_en12464_spacing_is_the_rule():
    """p = 0.2 x 5^log10(d), d the longer side below a ratio of 2 else the shorter, p <= 10 m;
    the standard's check values d = 1, 2, 5, 10, 25, 100 m -> p = 0.2, 0.3, 0.6, 1, 2, 5 m
    are those values rounded to one significant figure."""
    for d, p in ((1, 0.2), (2, 0.3), (5, 0.6), (10, 1.0), (25, 2.0), (100, 5.0)):
        got = en12464_spacing(d, 0.8 * d)
        assert got == pytest.approx(0.2 * 5 ** math.log10(d), rel=1e-12)
        assert float(f"{got:.1g}") == p
    assert en12464_spacing(10.0, 4.0) == pytest.approx(0.2 * 5 ** math.log10(4.0))  # ratio 2.5
    assert en12464_spacing(1e6, 1e6) == 10.0


def test_work_plane_over_an_l_room_counts_only_the_cells_inside():
    """An L-shaped room (8 x 8 m less a 4 x 4 m corner), spacing 0.5 m, border 0.5 m: by
    hand, 14 x 6 cells in the lower arm and 6 x 8 in the upper one, 132 cells of 0.25 m^2
    (33 m^2 = 7 x 3 + 3 x 4); the other cells are no part of the surface."""
    sc = parse_scene("""
[[room]]
name = "L"
corners = [[0, 0], [8, 0], [8, 4], [4, 4], [4, 8], [0, 8]]
height = 3.0
[[luminaire]]
file = "a.ies"
position = [2.0, 2.0, 2.5]
[[surface]]
name = "wp"
over = "L"
spacing = 0.5
""", reader=iso)
    s = sc.surfaces[0]
    assert len(s.surface.points) == 196 and int(np.count_nonzero(~s.outside)) == 132
    assert s.area_m2 == pytest.approx(33.0)
    res = sc.compute(interreflections=False)
    st = res.stats[0]
    assert (st.points, st.area_m2) == (132, pytest.approx(33.0))
    kept = ~s.outside
    assert st.e_avg_lx == pytest.approx(float(np.mean(res.lux[0][kept])), rel=1e-12)


BOX_SCENE = """
[[luminaire]]
file = "a.ies"
position = [2.0, 2.0, 3.0]
[[box]]
name = "cabinet"
position = [1.5, 1.25, 0.0]          # x 1.0..2.0, y 1.0..1.5, z 0..1.0
size = [1.0, 0.5, 1.0]
{extra}
[[surface]]
name = "wp"
grid = {{ origin = [0, 0, 0.8], u = [4, 0, 0], v = [0, 4, 0], spacing = 0.25 }}
{keep}
"""


def test_box_on_the_work_plane_leaves_out_exactly_the_points_inside_it():
    """A 0.25 m grid at 0.8 m (cell centres 0.125, 0.375, ...) and a box over x 1..2,
    y 1..1.5, up to 1 m: by hand x in {1.125, 1.375, 1.625, 1.875} and y in {1.125,
    1.375}, 8 points. They leave the statistics; with keep_inside they count, the
    statistics of all 256 points (today's numbers), and a warning says so."""
    sc = parse_scene(BOX_SCENE.format(extra="", keep=""), reader=iso)
    s = sc.surfaces[0]
    hand = np.array([[x, y] for x in (1.125, 1.375, 1.625, 1.875) for y in (1.125, 1.375)])
    assert s.points_inside == 8
    assert np.array_equal(np.sort(s.surface.points[s.inside][:, :2], axis=0),
                          np.sort(hand, axis=0))
    res = sc.compute(interreflections=False)
    lux, w = res.lux[0], s.surface.weights
    st = res.stats[0]
    assert st.points == 248 and st.area_m2 == pytest.approx(16.0 - 8 * 0.0625)
    assert st.e_avg_lx == pytest.approx(np.mean(lux[~s.inside]), rel=1e-12)
    assert st.u0 == pytest.approx(lux[~s.inside].min() / np.mean(lux[~s.inside]), rel=1e-12)
    assert lux[s.inside].max() == 0.0           # the box shadows them: they would be 0 lx

    kept = parse_scene(BOX_SCENE.format(extra="", keep="keep_inside = true"), reader=iso)
    with pytest.warns(LuxkitWarning, match="8 of its 256 points lie inside solid objects"):
        res_k = kept.compute(interreflections=False)
    today = surface_stats(res_k.lux[0], w, name="wp", area_m2=16.0)
    assert res_k.stats[0] == today and today.e_min_lx == 0.0


def test_warehouse_racks_on_the_floor_are_not_zero_lux():
    """The issue's warehouse: racks standing on the floor and a floor-level grid. The
    points under the racks (on their bases) are inside them: left out and counted, not
    96 points of 0 lx pulling Eavg down and U0 to 0."""
    sc = parse_scene("""
[[room]]
name = "hall"
size = [20, 10, 8]
[[luminaire]]
file = "a.ies"
position = [10.0, 5.0, 7.5]
array = { count = [1, 1], spacing = [0, 0] }
[[box]]
name = "rack"
position = [5.0, 3.0, 0.0]
size = [8.0, 1.0, 5.0]
array = { count = [1, 3], spacing = [0, 2.0] }
[[surface]]
name = "floor"
over = "hall"
height = 0.0
border = 0
spacing = 0.5
""", reader=iso)
    s = sc.surfaces[0]
    # each rack covers x 1..9 (16 cell centres), y 2.5..3.5 and so on (2): 3 x 32 points
    assert s.points_inside == 96
    res = sc.compute(interreflections=False)
    lux = res.lux[0]
    assert lux[s.inside].max() == 0.0               # what they would have counted as
    st = res.stats[0]
    assert st.points == 800 - 96 and st.area_m2 == pytest.approx(200.0 - 96 * 0.25)
    assert st.e_avg_lx == pytest.approx(lux[~s.inside].mean(), rel=1e-12)
    assert st.e_avg_lx == pytest.approx(lux.mean() * 800 / 704, rel=1e-12)


def test_a_closed_mesh_is_solid_but_a_room_around_the_light_is_not(tmp_path):
    import trimesh

    box = trimesh.creation.box(bounds=[(1, 1, 0), (2, 2, 1)])
    (tmp_path / "crate.ply").write_bytes(trimesh.exchange.ply.export_ply(box))
    text = BOX_SCENE.format(extra='[[mesh]]\nname = "crate"\nfile = "crate.ply"\n', keep="")
    sc = parse_scene(text, base_dir=tmp_path, reader=iso)
    assert sc.surfaces[0].points_inside == 16    # the crate's 4 x 4 (the box's 8 among them)
    hall = trimesh.creation.box(bounds=[(-1, -1, 0), (5, 5, 4)])   # outward, around the light
    (tmp_path / "hall.ply").write_bytes(trimesh.exchange.ply.export_ply(hall))
    text = BOX_SCENE.format(extra='[[mesh]]\nname = "hall"\nfile = "hall.ply"\n', keep="")
    assert parse_scene(text, base_dir=tmp_path, reader=iso).surfaces[0].points_inside == 8


def test_room_walls_and_ceiling_surfaces():
    """part = "walls" / "ceiling" of a room: their area, and the reflected luminance of
    a wall point is rho E / pi with the wall's reflectance."""
    sc = parse_scene("""
[[room]]
name = "r"
size = [6, 4, 3]
reflectance = { ceiling = 0.8, walls = 0.5, floor = 0.2 }
[[room.opening]]
wall = 2
position = [1.0, 1.0]
size = [2.0, 1.5]
[[luminaire]]
file = "a.ies"
position = [3.0, 2.0, 2.5]
[[surface]]
name = "walls"
room = "r"
part = "walls"
[[surface]]
name = "ceiling"
room = "r"
part = "ceiling"
max_edge = 0.5
""", reader=iso)
    walls, ceiling = (s.surface for s in sc.surfaces)
    assert walls.area_m2 == pytest.approx(2 * (6 + 4) * 3 - 3.0)
    assert ceiling.area_m2 == pytest.approx(24.0)
    res = sc.compute(tolerance=1e-3)
    lum = res.luminance_cd_m2[0]
    assert lum == pytest.approx(0.5 * res.lux[0] / math.pi, rel=1e-12)


# ---------------------------------------------------------------------------
# requirements and compliance
# ---------------------------------------------------------------------------

COMPLIANCE_SCENE = """
[[room]]
name = "r"
size = [6, 4, 3]
[[luminaire]]
file = "luminaires/downlight.ies"
position = [1.5, 1.0, 2.9]
array = { count = [2, 2], spacing = [3.0, 2.0] }
[[surface]]
name = "wp"
over = "r"
[[observer]]
name = "eye"
position = [0.6, 2.0]
view = [1, 0, 0]
background_luminance = 20.0
"""


@needs_samples
def test_compliance_flips_from_pass_to_fail_past_the_computed_value():
    """Em, U0 (minima) and UGR (a maximum): a requirement just on the safe side of the
    computed value passes, just past it fails."""
    sc = parse_scene(COMPLIANCE_SCENE, base_dir=SCENES)
    res = sc.compute(interreflections=False)
    st = res.stats[0]
    glare = sc.observer_glare(res)
    ugr = glare[0].ugr
    assert ugr is not None
    for key, value, side in (("Em", st.e_avg_lx, "min"), ("U0", st.u0, "min"),
                             ("UGR_L", ugr, "max")):
        step = 1e-3 * value
        safe = value - step if side == "min" else value + step
        past = value + step if side == "min" else value - step
        for target, ok in ((safe, True), (past, False)):
            sc.requirement = requirement_of({key: target})
            checks = scene_compliance(sc, res, glare)
            assert [c.passed for c in checks] == [ok], (key, target, value)
            assert checks[0].computed == pytest.approx(value)
            assert checks[0].source == "scene file"


#: EN 12464-1:2021 values as published, read from public copies of the 2021 tables
#: (the tags of luxkit.scene.requirements): ref. no. -> {column: value}.
PUBLISHED = {
    # performanceinlighting.com, EN 12464-1, "requirements for offices" (P1):
    # "Filing, copying, etc. 300 500 0,40 80" (Em required, modified, Uo, Ra)
    "34.1": {"em_lx": 300, "em_modified_lx": 500, "uo": 0.40, "ra": 80},
    # hildiberg.is on prEN 12464-1 (P2): writing, typing, reading, data processing 500 lx,
    # upper value 1.000 lx; the EN 12464-1:2021 database (T3): Uo 0.6, UGR 19, Ra 80
    "34.2": {"em_lx": 500, "em_modified_lx": 1000, "uo": 0.60, "ugr_l": 19, "ra": 80},
    # TRILUX, corridors, entrance halls (P3): traffic areas and corridors 100 lx;
    # norms-data.js (T1): ref. 9.1, 100 lx at floor level, Uo 0.4
    "9.1": {"em_lx": 100, "uo": 0.40, "floor_level": True},
    # norms-data.js (T1): Table 44 ref. 44.1, Table 12 ref. 12.1, Table 19 ref. 19.5.2
    "44.1": {"em_lx": 500, "uo": 0.60},
    "12.1": {"em_lx": 100, "uo": 0.40},
    "19.5.2": {"em_lx": 500, "uo": 0.60},
    "34.3": {"em_lx": 750, "uo": 0.70},
}


def test_en12464_rows_are_the_published_values():
    for ref, values in PUBLISHED.items():
        row = EN12464_2021[ref]
        for key, value in values.items():
            assert getattr(row, key) == value, (ref, key)
    for ref, row in EN12464_2021.items():
        assert row.citation.startswith(f"EN 12464-1:2021 Table {ref.split('.')[0]}, ref. no. "
                                       f"{ref}")
        assert len(row.sources.split(", ")) >= 2, ref   # each value read in two sources
        assert 0 < row.uo < 1 and row.em_lx > 0


def test_task_reference_fills_the_row_and_numbers_override():
    r = requirement_of({"task": "34.2", "Em": 750})
    assert (r.em_lx, r.u0, r.ugr_l, r.ra) == (750.0, 0.6, 19.0, 80.0)
    assert r.sources["u0"] == "EN 12464-1:2021 Table 34, ref. no. 34.2"
    with pytest.raises(InputError, match=r"'task' '99\.9' is no EN 12464-1:2021 ref\. no\."):
        requirement_of({"task": "99.9"})
    with pytest.raises(InputError, match=r"unknown key 'UGR' \(valid: task, Em, U0, UGR_L"):
        requirement_of({"UGR": 19})
    with pytest.raises(InputError, match=r"expected 'U0' as a number from 0 to 1, found 6"):
        requirement_of({"U0": 6})


def test_cie97_maintenance_factor_is_the_product_of_its_factors():
    """A stated case: LLMF 0.90 (an LED module's L90), LSF 1.00 (spot replacement),
    LMF 0.89, RSMF 0.94 (as a designer reads them from CIE 97's tables, cited in
    sources): MF = 0.90 x 1.00 x 0.89 x 0.94 = 0.75294, applied to every luminaire."""
    sc = parse_scene("""
[maintenance]
llmf = 0.90
lsf = 1.0
lmf = 0.89
rsmf = 0.94
sources = { lmf = "CIE 97:2005 LMF table, luminaire type A, clean, 1 year" }
[[luminaire]]
file = "a.ies"
position = [0, 0, 3]
""", reader=iso)
    assert sc.maintenance_factor == pytest.approx(0.90 * 1.00 * 0.89 * 0.94, rel=1e-15)
    assert sc.luminaires[0].maintenance_factor == sc.maintenance_factor
    doc = sc.maintenance.as_dict()
    assert doc["maintenance_factor"] == pytest.approx(0.75294)
    assert doc["sources"]["lmf"].startswith("CIE 97:2005")
    assert MaintenanceFactors(0.9, 1.0, 0.89, 0.94).mf == pytest.approx(0.75294)
    with pytest.raises(InputError, match="give 'maintenance_factor' or a \\[maintenance\\]"):
        parse_scene("maintenance_factor = 0.8\n[maintenance]\nllmf = 1\nlsf = 1\nlmf = 1\n"
                    "rsmf = 1\n")
    with pytest.raises(InputError, match="missing 'rsmf' \\(CIE 97 needs all four"):
        parse_scene("[maintenance]\nllmf = 1\nlsf = 1\nlmf = 1\n")


@needs_samples
def test_cli_json_and_table_say_the_points_inside_and_the_compliance(tmp_path):
    from cli.main import app

    shutil.copytree(SCENES / "luminaires", tmp_path / "luminaires")
    text = COMPLIANCE_SCENE.replace('[[surface]]\nname = "wp"\nover = "r"\n', """[[surface]]
name = "wp"
over = "r"
spacing = 0.25
requirement = { task = "34.2", Em = 100 }
[[box]]
name = "cabinet"
position = [1.5, 1.25, 0.0]
size = [1.0, 0.5, 1.0]
""")
    (tmp_path / "s.toml").write_text(text)
    run = CliRunner().invoke(app, ["illuminance", str(tmp_path / "s.toml"), "--json"],
                             catch_exceptions=False)
    assert run.exit_code == 0, run.output
    doc = json.loads(run.output)
    wp = doc["surfaces"][0]
    # a 0.25 m grid over 5 x 3 m (from 0.5 m): x 1.125 .. 1.875 and y 1.125, 1.375 inside
    assert (wp["points_inside_objects"], wp["points"]) == (8, 20 * 12 - 8)
    checks = {c["quantity"]: c for c in doc["compliance"]}
    assert checks["Em"]["required"] == 100 and checks["Em"]["source"] == "scene file"
    assert checks["Em"]["passed"] is True and checks["Em"]["computed"] == wp["e_avg_lx"]
    assert checks["U0"]["source"] == "EN 12464-1:2021 Table 34, ref. no. 34.2"
    assert checks["Ra"]["passed"] is None and "Ra unknown" in checks["Ra"]["note"]
    assert set(checks) == {"Em", "U0", "UGR", "Ra"} and doc["maintenance"] is None
    text_run = CliRunner().invoke(app, ["illuminance", str(tmp_path / "s.toml")],
                                  catch_exceptions=False)
    assert "in objects" in text_run.output and "requirements (maintained values)" in \
        text_run.output


@needs_samples
def test_the_l_shaped_open_plan_sample_computes():
    sc = load_scene(SCENES / "open_plan.toml")
    names = [s.name for s in sc.surfaces]
    wp = sc.surfaces[names.index("work plane")]
    assert wp.outside is not None and wp.points_inside > 0     # the cabinets, the column
    mesh, *_ = sc.rooms["open plan"].room.mesh()
    c, n = np.asarray(mesh.triangles_center), np.asarray(mesh.face_normals)
    assert sc.rooms["open plan"].room.contains(c + 1e-4 * n).all()


@needs_samples
def test_ugr_that_cannot_be_computed_leaves_its_check_open():
    """UGR_L with an observer that has no background luminance, direct light only: the
    check is open (passed None) and says why; the other checks still pass or fail."""
    text = COMPLIANCE_SCENE.replace("background_luminance = 20.0\n", "")
    sc = parse_scene('requirement = { UGR_L = 19, Em = 1 }\n' + text, base_dir=SCENES)
    res = sc.compute(interreflections=False)
    checks = {c.quantity: c for c in res.compliance}
    assert checks["UGR"].passed is None and "background_luminance" in checks["UGR"].note
    assert checks["Em"].passed is True


def test_the_compliance_table_prints_notes_and_names_as_they_are(capsys):
    """A note naming a table ("no [[observer]]: ...") and a surface name with brackets are
    printed as they are: rich read them as markup (the office printed "no []: add one")."""
    from cli.illuminance import _print_compliance
    from luxkit.scene import ComplianceCheck

    _print_compliance([
        ComplianceCheck("observers", "UGR", 19.0, None, "max", None, "EN 12464-1:2021",
                        "no [[observer]]: add one"),
        ComplianceCheck("desk [b]", "Em", 500.0, 512.0, "min", True, "scene file")])
    out = capsys.readouterr().out
    assert "no [[observer]]: add one" in out and "desk [b]" in out
