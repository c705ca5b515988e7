"""Scene files (TOML), the sample scene and the ``luxkit illuminance`` command."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import trimesh
from typer.testing import CliRunner

from conftest import REPO, SAMPLES
from luxkit import Distribution, InputError
from luxkit.scene import load_scene, parse_scene

SCENES = REPO / "data" / "scenes"
ISO_CD = 1000.0


def iso(_path=None) -> Distribution:
    return Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[ISO_CD] * 3])


def scene(text: str, tmp_path: Path, **kw):
    return parse_scene(text, source="scene.toml", base_dir=tmp_path, reader=iso, **kw)


def floor_ply(tmp_path: Path) -> Path:
    m = trimesh.Trimesh([[0, 0, 0], [4, 0, 0], [4, 2, 0], [0, 2, 0]], [[0, 1, 2], [0, 2, 3]],
                        process=False)
    p = tmp_path / "floor.ply"
    p.write_bytes(trimesh.exchange.ply.export_ply(m))
    return p


BASE = """
maintenance_factor = 0.5
[[luminaire]]
file = "a.ies"
position = [1.0, 1.0, 2.0]
[[surface]]
name = "plane"
grid = { origin = [0, 0, 0], u = [2, 0, 0], v = [0, 2, 0], spacing = 1.0 }
"""


def test_scene_grid_luminaire_and_maintenance_factor(tmp_path):
    sc = scene(BASE, tmp_path)
    assert sc.maintenance_factor == 0.5 and len(sc.luminaires) == 1
    res = sc.compute()
    # four cell centres, each at horizontal distance sqrt(0.5) from the luminaire
    d2 = 0.5 + 4.0
    e = 0.5 * ISO_CD * 2.0 / d2**1.5
    np.testing.assert_allclose(res.lux[0], e, rtol=1e-12)
    st = res.stats[0]
    assert st.points == 4 and st.area_m2 == pytest.approx(4.0)
    assert st.u0 == pytest.approx(1.0) and st.e_avg_lx == pytest.approx(e)


def test_array_layout_moves_position_and_aim(tmp_path):
    text = """
[[luminaire]]
file = "a.ies"
position = [1.0, 1.0, 3.0]
aim = [1.0, 1.0, 0.0]
spin_deg = 15
flux_lm = 1000
array = { count = [3, 2], spacing = [2.0, 1.5] }
"""
    sc = scene(text, tmp_path)
    pos = np.array([lm.position for lm in sc.luminaires])
    expected = [[1 + 2 * i, 1 + 1.5 * j, 3.0] for j in range(2) for i in range(3)]
    np.testing.assert_allclose(pos, expected)
    for lm in sc.luminaires:
        np.testing.assert_allclose(lm.aim_direction, [0, 0, -1], atol=1e-12)
        assert lm.spin_deg == 15.0
        # the flux override: 1000 lm from an isotropic source (4 pi I)
        assert lm.scale * ISO_CD * 4 * math.pi == pytest.approx(1000.0, rel=1e-6)


def test_mesh_surface_transform_and_shadows(tmp_path):
    floor_ply(tmp_path)
    text = """
[[mesh]]
name = "floor"
file = "floor.ply"
transform = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]]
[[mesh]]
name = "shade"
file = "floor.ply"
transform = [[0.25, 0, 0, 0.5], [0, 0.5, 0, 0.5], [0, 0, 1, 1.5], [0, 0, 0, 1]]
[[luminaire]]
file = "a.ies"
position = [1.0, 1.0, 2.5]
[[surface]]
name = "floor"
mesh = "floor"
max_edge = 0.25
at = "vertices"
"""
    sc = scene(text, tmp_path)
    floor = sc.surfaces[0].surface
    assert np.all(floor.points[:, 2] == 0.5)                      # the transform applied
    res = sc.compute()
    free = sc.compute(shadows=False)
    # the shade (x 0.5..1.5, y 0.5..1.5 at z 1.5) darkens the floor right below it
    p = floor.points
    below = (np.abs(p[:, 0] - 1) < 0.4) & (np.abs(p[:, 1] - 1) < 0.4)
    assert below.any() and np.all(res.lux[0][below] == 0.0)
    far = p[:, 0] > 3.0
    np.testing.assert_array_equal(res.lux[0][far], free.lux[0][far])
    assert free.stats[0].area_m2 == pytest.approx(8.0)


def test_semicylindrical_surface_faces_its_grid_normal(tmp_path):
    sc = scene("""
[[luminaire]]
file = "a.ies"
position = [0.0, 0.5, 3.0]
[[surface]]
name = "semi"
grid = { origin = [2, 0, 1.0], u = [0, 1, 0], v = [0, 0, 0.5], spacing = 1.0, normal = [-1, 0, 0] }
mode = "semicylindrical"
""", tmp_path)
    e = sc.compute().lux[0]
    # one point (2, 0.5, 1.25), facing the luminaire's horizontal direction (phi = 0):
    # E = I sin(eps) (1 + cos 0) / (pi d^2)
    v = np.array([0.0, 0.5, 3.0]) - [2.0, 0.5, 1.25]
    d = np.linalg.norm(v)
    sin_eps = math.hypot(v[0], v[1]) / d
    assert e.tolist() == pytest.approx([ISO_CD * sin_eps * 2 / (math.pi * d * d)], rel=1e-12)


def test_cylindrical_surface(tmp_path):
    text = BASE + """
[[surface]]
name = "cyl"
grid = { origin = [0, 0, 0], u = [2, 0, 0], v = [0, 2, 0], spacing = 1.0 }
mode = "cylindrical"
"""
    res = scene(text, tmp_path).compute()
    d = math.sqrt(4.5)
    assert res.lux[1][0] == pytest.approx(0.5 * ISO_CD * (math.sqrt(0.5) / d) / (math.pi * d**2))


@pytest.mark.parametrize("text, message", [
    ("""[[luminaire]]
file = "a.ies"
position = [0, 0, 1]
[[luminaire]]
file = "a.ies"
position = "abc"
""", "scene.toml: [[luminaire]] #2: expected 'position' as 3 numbers, found 'abc'"),
    ("""[[luminaire]]
file = "a.ies"
position = [0, 0]
""", "scene.toml: [[luminaire]] #1: expected 'position' as 3 numbers, found [0, 0]"),
    ("""[[luminaire]]
file = "a.ies"
""", "scene.toml: [[luminaire]] #1: missing 'position'"),
    ("""[[luminaire]]
file = "a.ies"
position = [0, 0, 1]
aim = [0, 0, 0]
direction = [0, 0, -1]
""", "scene.toml: [[luminaire]] #1: give either 'aim' (a target point) or 'direction', not both"),
    ("""[[luminaire]]
file = "a.ies"
position = [0, 0, 1]
postion = [0, 0, 1]
""", "scene.toml: [[luminaire]] #1: unknown key 'postion' (valid: aim, array, direction, "
     "file, flux, flux_lm, maintenance_factor, name, point_source, position, ra, "
     "spectrum, spin_deg)"),
    ("""[[luminaire]]
file = "a.ies"
position = [0, 0, 1]
array = { count = [2, 0], spacing = [1, 1] }
""", "scene.toml: [[luminaire]] #1: expected 'array.count' as 2 integers >= 1, found [2, 0]"),
    ("""[[surface]]
name = "s"
mesh = "nope"
""", "scene.toml: [[surface]] #1: unknown mesh 'nope' (meshes: none)"),
    ("""[[surface]]
name = "s"
""", "scene.toml: [[surface]] #1: give exactly one of 'grid', 'mesh', 'over' (a work plane "
    "over a [[room]]) and 'room' (a part of a room)"),
    ("""[[surface]]
name = "s"
grid = { origin = [0, 0, 0], u = [1, 0, 0], v = [0, 1, 0], spacing = -1 }
""", "scene.toml: [[surface]] #1: expected 'grid.spacing' > 0, found -1"),
    ("""[[surface]]
name = "s"
grid = { origin = [0, 0, 0], u = [1, 0, 0], v = [2, 0, 0] }
""", "scene.toml: [[surface]] #1: grid edge vectors u and v must not be parallel"),
    ("""[[surface]]
name = "s"
grid = { origin = [0, 0, 0], u = [1, 0, 0], v = [0, 1, 0] }
mode = "spherical"
""", "scene.toml: [[surface]] #1: expected 'mode' as one of planar, cylindrical, "
     "semicylindrical, found 'spherical'"),
    ("""[[mesh]]
name = "m"
file = "missing.obj"
""", "scene.toml: [[mesh]] #1: mesh file"),
    ("""[[surface]]
name = "s"
grid = { origin = [0, 0, 1.5], u = [1, 0, 0], v = [0, 1, 0] }
mode = "semicylindrical"
""", "scene.toml: [[surface]] #1: mode 'semicylindrical' needs facing directions across the "
     "axis [0.0, 0.0, 1.0]; give the grid a 'normal'"),
    ("maintenance_factor = 'high'\n",
     "scene.toml: expected 'maintenance_factor' as a number, found 'high'"),
    ("lumnaire = 3\n", "scene.toml: unknown key 'lumnaire'"),
    ("[[luminaire]\n", "scene.toml: invalid TOML: "),
])
def test_scene_errors_name_file_table_and_key(tmp_path, text, message):
    with pytest.raises(InputError) as err:
        scene(text, tmp_path)
    assert str(err.value).startswith(message), str(err.value)


def test_missing_luminaire_file_with_the_real_reader(tmp_path):
    p = tmp_path / "scene.toml"
    p.write_text(BASE)
    with pytest.raises(InputError, match=r"scene.toml: \[\[luminaire\]\] #1: luminaire file "
                                         r"'a.ies' not found"):
        load_scene(p)
    with pytest.raises(InputError, match="scene file not found"):
        load_scene(tmp_path / "nope.toml")


# ---------------------------------------------------------------------------
# the sample scene and the CLI
# ---------------------------------------------------------------------------

def _write_ies(path: Path, dist: Distribution) -> Path:
    from luxkit.formats.ies_writer import format_ies

    path.write_text(format_ies(dist))
    return path


def _lambertian_file(tmp_path: Path) -> Path:
    g = np.arange(0.0, 90.01, 5.0)
    d = Distribution.from_arrays([0.0], g, (500.0 * np.cos(np.radians(g)))[None, :])
    return _write_ies(tmp_path / "lamb.ies", d)


def test_sample_scene_loads_with_a_stub_reader():
    sc = load_scene(SCENES / "office_meshes.toml", reader=iso)   # the office of mesh files
    names = [s.name for s in sc.surfaces]
    assert "work plane" in names and len(sc.luminaires) == 7
    assert set(sc.meshes) == {"room", "window_wall", "floor", "desk"}
    # every room surface faces inwards (towards the room centre)
    centre = np.array([3.0, 2.0, 1.4])
    for name in ("room", "window_wall", "floor"):
        m = sc.meshes[name]
        assert np.all(np.einsum("ij,ij->i", m.face_normals, centre - m.triangles_center) > 0)
    res = sc.compute(interreflections=False)   # the direct light: nothing under the desk
    floor = names.index("floor")
    assert res.stats[floor].e_min_lx == 0.0          # under the desk
    assert res.stats[names.index("work plane")].e_min_lx > 0


def _run(args):
    from cli.main import app

    return CliRunner().invoke(app, args, catch_exceptions=False)


@pytest.mark.skipif(not (SAMPLES / "downlight.ies").is_file(), reason="sample files not built")
def test_cli_sample_scene_table_json_csv_out(tmp_path):
    res = _run(["illuminance", str(SCENES / "office.toml")])
    assert res.exit_code == 0, res.output
    assert "work plane" in res.output and "Eavg" in res.output
    res = _run(["illuminance", str(SCENES / "office.toml"), "--json", "--csv",
                str(tmp_path / "p.csv"), "--out", str(tmp_path / "o.vtk")])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.output)
    s = {r["name"]: r for r in doc["surfaces"]}
    wp = s["work plane"]
    assert set(wp) == {"name", "area_m2", "points", "e_min_lx", "e_avg_lx", "e_max_lx", "u0",
                       "ud", "power_density_w_m2", "power_density_w_m2_per_100lx",
                       "points_inside_objects", "inside_objects_kept"}
    assert wp["e_min_lx"] <= wp["e_avg_lx"] <= wp["e_max_lx"]
    assert wp["u0"] == pytest.approx(wp["e_min_lx"] / wp["e_avg_lx"])
    rows = (tmp_path / "p.csv").read_text().splitlines()
    assert len(rows) == 1 + sum(r["points"] for r in doc["surfaces"])
    # the sample's meshes reflect: total light, with the direct and indirect parts
    assert rows[0] == "x,y,z,nx,ny,nz,lux,direct_lux,indirect_lux,surface"
    wp_rows = [[float(x) for x in r.split(",")[6:9]] for r in rows[1:]
               if r.endswith('"work plane"')]
    assert min(r[0] for r in wp_rows) == pytest.approx(wp["e_min_lx"], rel=1e-8)
    assert all(r[0] == pytest.approx(r[1] + r[2], rel=1e-8) for r in wp_rows)
    assert "POINT_DATA" in (tmp_path / "o.vtk").read_text()
    imp = json.loads(_run(["illuminance", str(SCENES / "office.toml"), "--json",
                           "--imperial"]).output)
    wpi = {r["name"]: r for r in imp["surfaces"]}["work plane"]
    assert wpi["e_avg_fc"] == pytest.approx(wp["e_avg_lx"] * 0.09290304, rel=1e-9)


def test_cli_scene_with_generated_files(tmp_path):
    _lambertian_file(tmp_path)
    floor_ply(tmp_path)
    (tmp_path / "s.toml").write_text("""
[[mesh]]
name = "floor"
file = "floor.ply"
[[luminaire]]
file = "lamb.ies"
position = [2.0, 1.0, 2.0]
[[surface]]
name = "floor"
mesh = "floor"
max_edge = 0.5
""")
    res = _run(["illuminance", str(tmp_path / "s.toml"), "--json", "--out",
                str(tmp_path / "o.ply")])
    assert res.exit_code == 0, res.output
    st = json.loads(res.output)["surfaces"][0]
    assert st["area_m2"] == pytest.approx(8.0)
    # the brightest face centre is near the foot: E <= I0 / h^2 = 125 lx
    assert 100.0 < st["e_max_lx"] <= 125.0
    m = trimesh.load(tmp_path / "o.ply", process=False)
    assert len(m.faces) == st["points"]


@pytest.mark.parametrize("option, target", [("--out", "floor.ply"), ("--csv", "floor.ply"),
                                            ("--csv", "lamb.ies"), ("--out", "s.toml")])
def test_cli_scene_outputs_never_overwrite_the_scenes_inputs(tmp_path, option, target):
    _lambertian_file(tmp_path)
    floor_ply(tmp_path)
    (tmp_path / "s.toml").write_text("""
[[mesh]]
name = "floor"
file = "floor.ply"
[[luminaire]]
file = "lamb.ies"
position = [2.0, 1.0, 2.0]
[[surface]]
name = "floor"
mesh = "floor"
""")
    if target == "s.toml":
        (tmp_path / "s.ply").symlink_to(tmp_path / "floor.ply")
        target = "s.ply"                       # another name for the mesh file
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    res = CliRunner().invoke(__import__("cli.main").main.app,
                             ["illuminance", str(tmp_path / "s.toml"), option,
                              str(tmp_path / target)])
    assert res.exit_code == 1
    assert "refusing to overwrite" in res.output
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    sc = load_scene(tmp_path / "s.toml")
    assert {Path(p).resolve() for p in sc.files} == {
        (tmp_path / n).resolve() for n in ("s.toml", "floor.ply", "lamb.ies")}


def test_cli_quick_form(tmp_path):
    lum = _lambertian_file(tmp_path)
    pts = tmp_path / "pts.csv"
    pts.write_text("x,y,z,nx,ny,nz\n0,0,0,0,0,1\n3,0,0,0,0,1\n0,0,0,0,0,-1\n")
    res = _run(["illuminance", "--luminaire", str(lum), "--position", "0,0,3",
                "--points", str(pts), "--json"])
    assert res.exit_code == 0, res.output
    lux = json.loads(res.output)["lux"]
    # E = I0 cos^4(g) / h^2: at the foot 500/9; at 45 degrees 500 cos^4(45)/9
    assert lux == pytest.approx([500 / 9, 500 * 0.25 / 9, 0.0], rel=1e-9)
    # aimed at (3, 0, 0) with the Lambertian file: at the target I0 cos(theta) / d^2
    res = _run(["illuminance", "--luminaire", str(lum), "--position", "0,0,3", "--aim",
                "3,0,0", "--points", str(pts), "--json"])
    lux = json.loads(res.output)["lux"]
    assert lux[1] == pytest.approx(500 * math.cos(math.pi / 4) / 18, rel=1e-9)
    # --csv: the input columns and the illuminance
    res = _run(["illuminance", "--luminaire", str(lum), "--position", "0,0,3", "--points",
                str(pts), "--csv", str(tmp_path / "out.csv")])
    rows = (tmp_path / "out.csv").read_text().splitlines()
    assert rows[0] == "x,y,z,nx,ny,nz,lux" and len(rows) == 4
    assert float(rows[1].split(",")[6]) == pytest.approx(500 / 9, rel=1e-8)
    # plain output: a header, then x,y,z and the value per line
    res = _run(["illuminance", "--luminaire", str(lum), "--position", "0,0,3",
                "--points", str(pts)])
    lines = res.output.split()
    assert lines[0] == "x_m,y_m,z_m,lux"
    assert [float(x.split(",")[3]) for x in lines[1:]] == pytest.approx([500 / 9, 125 / 9, 0.0])


@pytest.mark.parametrize("args, message", [
    (["--position", "0,0", "--points", "P"], "--position: expected X,Y,Z"),
    (["--position", "0,0,3"], "give a scene file, or --luminaire"),
])
def test_cli_errors_are_one_line(tmp_path, args, message):
    lum = _lambertian_file(tmp_path)
    pts = tmp_path / "pts.csv"
    pts.write_text("0,0,0,0,0,1\n")
    args = [str(pts) if a == "P" else a for a in args]
    res = CliRunner().invoke(__import__("cli.main").main.app,
                             ["illuminance", "--luminaire", str(lum), *args])
    assert res.exit_code == 1
    assert message in res.output
    bad = tmp_path / "bad.csv"
    bad.write_text("0,0,0,0,0,1\n1,2,x,0,0,1\n")
    res = CliRunner().invoke(__import__("cli.main").main.app,
                             ["illuminance", "--luminaire", str(lum), "--position", "0,0,3",
                              "--points", str(bad)])
    assert res.exit_code == 1 and "bad.csv:2: expected 6 numbers" in res.output


# ---------------------------------------------------------------------------
# grid border band (EN 12464-1, standards.md 6.1)
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("where", ["grid", "surface"])
def test_scene_grid_border_in_the_grid_or_the_surface_table(tmp_path, where):
    grid = 'grid = { origin = [0, 0, 0.8], u = [6, 0, 0], v = [0, 4, 0]%s }'
    text = BASE.split("[[surface]]")[0] + '[[surface]]\nname = "wp"\n' + (
        grid % ", border = 0.5" if where == "grid" else grid % "" + "\nborder = 0.5")
    sc = scene(text, tmp_path)
    g = sc.surfaces[0].surface
    # 5 m x 3 m left: auto spacing of d = 5 m is 0.616 m -> 9 x 5 cells
    assert g.border_m == 0.5 and g.shape == (9, 5) and g.area_m2 == pytest.approx(15.0)
    np.testing.assert_allclose(sorted(set(np.round(g.points[:, 1], 9))),
                               [0.8, 1.4, 2.0, 2.6, 3.2])
    assert sc.compute().stats[0].area_m2 == pytest.approx(15.0)


@pytest.mark.parametrize("extra, match", [
    ("grid = { origin = [0, 0, 0], u = [2, 0, 0], v = [0, 2, 0], border = -0.5 }",
     r"\[\[surface\]\] #1: expected 'border' >= 0"),
    ("grid = { origin = [0, 0, 0], u = [2, 0, 0], v = [0, 2, 0], border = 'x' }",
     r"\[\[surface\]\] #1: expected 'border' as a number"),
    ("grid = { origin = [0, 0, 0], u = [2, 0, 0], v = [0, 2, 0], border = 1.0 }",
     r"\[\[surface\]\] #1: grid 'plane': a border of 1 m on every side leaves nothing"),
    ("grid = { origin = [0, 0, 0], u = [2, 0, 0], v = [0, 2, 0], border = 0.1 }\nborder = 0.1",
     r"give 'border' once"),
])
def test_scene_grid_border_errors(tmp_path, extra, match):
    text = BASE.split("[[surface]]")[0] + '[[surface]]\nname = "plane"\n' + extra + "\n"
    with pytest.raises(InputError, match=r"^scene\.toml: .*" + match):
        scene(text, tmp_path)


def test_scene_border_on_a_mesh_surface_is_an_error(tmp_path):
    floor_ply(tmp_path)
    text = ('[[mesh]]\nname = "floor"\nfile = "floor.ply"\n[[surface]]\nname = "f"\n'
            'mesh = "floor"\nborder = 0.5\n')
    with pytest.raises(InputError, match=r"'border' applies to grids only"):
        scene(text, tmp_path)


def test_sample_scene_work_plane_is_the_floor_minus_the_band():
    sc = load_scene(SCENES / "office.toml", reader=iso)
    wp = next(s for s in sc.surfaces if s.name == "work plane").surface
    # the 6 m x 4 m room with its 0.5 m band at the walls: 5 m x 3 m at 0.8 m
    assert wp.border_m == 0.5 and wp.area_m2 == pytest.approx(15.0) and wp.shape == (9, 5)
    lo, hi = wp.points.min(axis=0), wp.points.max(axis=0)
    np.testing.assert_allclose(lo, [0.5 + 5 / 18, 0.8, 0.8], atol=1e-12)
    np.testing.assert_allclose(hi, [5.5 - 5 / 18, 3.2, 0.8], atol=1e-12)


# ---------------------------------------------------------------------------
# luminaire schedule and power (standards.md 6.4)
# ---------------------------------------------------------------------------

def test_input_watts_rules():
    from luxkit.distribution import LampSet
    from luxkit.scene import input_watts

    d = iso()
    d.meta.format = "ies"
    assert input_watts(d) is None
    d.meta.input_watts = 38.0
    assert input_watts(d) == 38.0
    d.meta.input_watts = 0.0                      # 0 in a file means unknown
    assert input_watts(d) is None
    d.meta.format = "ldt"
    d.meta.lamps = [LampSet(2, 4000.0, 54.0), LampSet(1, 1000.0, 9.0)]
    assert input_watts(d) == 54.0                 # set 1's watts (line 26f)
    d.meta.lamps = [LampSet(1, 1000.0, 0.0)]
    assert input_watts(d) is None
    d.meta.lamps = []
    assert input_watts(d) is None


def test_power_density():
    from luxkit.scene import power_density

    assert power_density(152.0, 15.0, 400.0) == pytest.approx((152 / 15, 152 / 15 / 4))
    assert power_density(None, 15.0, 400.0) == (None, None)
    assert power_density(100.0, 10.0, 0.0) == (10.0, None)


@pytest.mark.skipif(not (SAMPLES / "downlight.ies").is_file(), reason="sample files not built")
def test_cli_sample_scene_schedule_and_power():
    import luxkit
    from luxkit.photometry import luminous_flux

    doc = json.loads(_run(["illuminance", str(SCENES / "office.toml"), "--json"]).output)
    # the existing keys are unchanged
    assert doc["luminaires"] == 7 and doc["maintenance_factor"] == 0.8
    sched = {r["name"]: r for r in doc["luminaire_schedule"]}
    assert list(sched) == ["downlight", "desk light"]
    down, desk = sched["downlight"], sched["desk light"]
    assert down["file"] == "luminaires/downlight.ies" and down["count"] == 6
    assert down["position"] == [1.0, 1.0, 2.75]
    # array count [3, 2], spacing [2, 2] from (1, 1): x in 1, 3, 5 and y in 1, 3
    assert sorted(map(tuple, down["positions"])) == sorted(
        (x, y, 2.75) for x in (1.0, 3.0, 5.0) for y in (1.0, 3.0))
    assert down["mounting_height_m"] == 2.75 and desk["mounting_height_m"] == 2.2
    # straight down: direction (0, 0, -1), and desk light aimed from z 2.2 at (3, 2, 0.75)
    for r in (down, desk):
        np.testing.assert_allclose(r["aim_direction"], [0, 0, -1], atol=1e-12)
        assert r["tilt_deg"] == pytest.approx(0.0, abs=1e-9)
        assert r["maintenance_factor"] == 0.8
    # make_samples.py: 2000 lm x 85 % LOR = 1700 lm at 19 W; 5000 lm x 90 % = 4500 lm at 38 W
    assert down["input_watts"] == 19.0 and down["power_w"] == 6 * 19.0
    assert desk["input_watts"] == 38.0 and desk["power_w"] == 38.0
    assert down["flux_lm"] == pytest.approx(1700.0, rel=1e-4)
    assert desk["flux_lm"] == pytest.approx(4500.0, rel=2e-3)
    assert desk["flux_lm"] == luminous_flux(luxkit.read(SAMPLES / "office.ies"))
    assert doc["total_power_w"] == 6 * 19.0 + 38.0 == 152.0
    s = {r["name"]: r for r in doc["surfaces"]}
    wp = s["work plane"]
    assert wp["area_m2"] == pytest.approx(15.0)
    # one power density for the room: over the largest planar surface facing up, the floor
    assert wp["power_density_w_m2"] is None and s["desk top"]["power_density_w_m2"] is None
    fl = s["floor"]
    assert fl["power_density_w_m2"] == pytest.approx(152.0 / 24.0)
    assert fl["power_density_w_m2_per_100lx"] == pytest.approx(
        152.0 / 24.0 / (fl["e_avg_lx"] / 100.0))
    assert doc["power_density"]["surface"] == "floor"
    # the human output: a luminaire table above the surface table
    out = _run(["illuminance", str(SCENES / "office.toml")]).output
    assert "total power 152 W" in out
    assert out.index("downlight.ies") < out.index("work plane")
    row = next(line for line in out.splitlines() if "downlight.ies" in line)
    cells = [c.strip() for c in row.strip("│ ").split("│")]
    assert cells[:7] == ["downlight", "downlight.ies", "6", "1700", "19", "114", "2.75"]
    wp_row = next(line for line in out.splitlines() if "work plane" in line)
    assert f"{152 / 15:.2f}" not in wp_row and "W/m²" not in out.split("power density:")[0]
    assert f"power density: {152 / 24:.2f} W/m²" in out    # once, over the floor


def test_cli_scene_with_a_file_without_watts(tmp_path):
    import luxkit
    from luxkit.photometry import luminous_flux

    _lambertian_file(tmp_path)                  # written without input watts
    sample = (tmp_path / "w.ies")
    d = Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[100.0, 100.0, 0.0]])
    d.meta.input_watts = 25.0
    _write_ies(sample, d)
    (tmp_path / "s.toml").write_text("""
maintenance_factor = 0.9
[[luminaire]]
name = "lamb"
file = "lamb.ies"
position = [1.0, 1.0, 3.0]
[[luminaire]]
name = "boosted"
file = "lamb.ies"
position = [2.0, 1.0, 2.5]
aim = [3.0, 1.0, 1.5]
flux_lm = 3000
maintenance_factor = 0.7
[[luminaire]]
name = "w"
file = "w.ies"
position = [0.0, 0.0, 2.0]
array = { count = [2, 1], spacing = [1.0, 1.0] }
[[surface]]
name = "plane"
grid = { origin = [0, 0, 0], u = [4, 0, 0], v = [0, 2, 0], spacing = 1.0 }
""")
    res = _run(["illuminance", str(tmp_path / "s.toml"), "--json"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.output)
    sched = {r["name"]: r for r in doc["luminaire_schedule"]}
    lamb, boost, w = sched["lamb"], sched["boosted"], sched["w"]
    assert lamb["input_watts"] is None and lamb["power_w"] is None
    # 500 cos(g) cd over the lower hemisphere: pi * 500 lm (the file's linear model: 0.06 %)
    assert lamb["flux_lm"] == pytest.approx(math.pi * 500.0, rel=1e-3)
    assert lamb["flux_lm"] == luminous_flux(luxkit.read(tmp_path / "lamb.ies"))
    assert boost["flux_lm"] == 3000.0 and boost["maintenance_factor"] == 0.7
    # aimed 45 degrees down towards +x
    np.testing.assert_allclose(boost["aim_direction"], [2 ** -0.5, 0, -(2 ** -0.5)])
    assert boost["tilt_deg"] == pytest.approx(45.0)
    assert lamb["maintenance_factor"] == 0.9
    assert w["count"] == 2 and w["input_watts"] == 25.0 and w["power_w"] == 50.0
    assert w["positions"] == [[0.0, 0.0, 2.0], [1.0, 0.0, 2.0]]
    # 100 cd below the horizon, linear in gamma to 0 at the zenith:
    # 2 pi 100 [int_0^90 sin g dg + int_0^90 (1 - t / 90) cos t dt] = 200 pi + 400 lm
    assert w["flux_lm"] == pytest.approx(200 * math.pi + 400, rel=1e-9)
    assert doc["luminaires"] == 4 and doc["total_power_w"] is None
    st = doc["surfaces"][0]
    assert st["power_density_w_m2"] is None and st["power_density_w_m2_per_100lx"] is None
    out = _run(["illuminance", str(tmp_path / "s.toml")]).output
    assert "total power unknown" in out
    row = next(line for line in out.splitlines() if "│ lamb " in line)
    assert [c.strip() for c in row.strip("│ ").split("│")][4:6] == ["-", "-"]


# ---------------------------------------------------------------------------
# issue 22, item 6: mesh faces embree would drop, vertices it cannot use
# ---------------------------------------------------------------------------

#: A 1000 cd isotropic source 3 m above the floor, and a shade at z = 1.5 over x < -0.2:
#: the floor point (-1, 0, 0) is in its shadow, (1, 0, 0) is not.
SHADE = [[-3, -2, 1.5], [-0.2, -2, 1.5], [-0.2, 2, 1.5], [-3, 2, 1.5]]
SHADE_FACES = [[0, 1, 2], [0, 2, 3]]
H_M = 3.0
UNBLOCKED_LX = ISO_CD * (H_M / math.hypot(1.0, H_M)) ** 3 / H_M ** 2   # I cos^3(gamma) / h^2


def ply_text(vertices, faces) -> str:
    """An ASCII PLY written by hand, so it can hold what trimesh would not export."""
    head = ["ply", "format ascii 1.0", f"element vertex {len(vertices)}", "property float x",
            "property float y", "property float z", f"element face {len(faces)}",
            "property list uchar int vertex_indices", "end_header"]
    return "\n".join(head + [" ".join(map(str, v)) for v in vertices]
                     + ["3 " + " ".join(map(str, f)) for f in faces]) + "\n"


def shade_scene(tmp_path: Path, vertices, faces, extra: str = "") -> str:
    (tmp_path / "shade.ply").write_text(ply_text(vertices, faces))
    return f"""
[[mesh]]
name = "shade"
file = "shade.ply"
{extra}
[[luminaire]]
file = "a.ies"
position = [0.0, 0.0, {H_M}]
[[surface]]
name = "two points"
grid = {{ origin = [-1.5, -0.5, 0], u = [3, 0, 0], v = [0, 1, 0], spacing = 1.5 }}
"""


def test_valid_shade_gives_the_closed_form_in_and_out_of_its_shadow(tmp_path):
    res = scene(shade_scene(tmp_path, SHADE, SHADE_FACES), tmp_path).compute()
    # points (-0.75, 0, 0) and (0.75, 0, 0): the first behind the shade, the second lit
    e = ISO_CD * (H_M / math.hypot(0.75, H_M)) ** 3 / H_M ** 2
    np.testing.assert_allclose(res.lux[0], [0.0, e], rtol=1e-12)


BAD_MESHES = {
    "face index 7 of 5 vertices": (SHADE + [[0, 0, 1.5]], SHADE_FACES + [[0, 1, 7]],
                                   "face 2 is [0, 1, 7], but the mesh has 5 vertices"),
    "face index 2e9": (SHADE, SHADE_FACES + [[0, 1, 2_000_000_000]],
                       "face 2 is [0, 1, 2000000000], but the mesh has 4 vertices"),
    "face index -1": (SHADE, SHADE_FACES + [[0, 1, -1]],
                      "face 2 is [0, 1, -1], but the mesh has 4 vertices (indices 0 to 3)"),
    "NaN vertex": (SHADE + [["nan", 0, 1.5]], SHADE_FACES + [[0, 1, 4]],
                   "vertex 4 is [nan, 0.0, 1.5]; expected finite coordinates within +-1e+07 m"),
    "inf vertex": (SHADE + [[0, "-inf", 1.5]], SHADE_FACES + [[0, 1, 4]],
                   "vertex 4 is [0.0, -inf, 1.5]"),
    "1e30 vertex": (SHADE + [[1e30, 0, 1.5]], SHADE_FACES + [[0, 1, 4]],   # float32 in PLY
                    "vertex 4 is [1.0000000150474662e+30, 0.0, 1.5]"),
}


@pytest.mark.parametrize("reflectance", ["", "reflectance = 0.5"])
@pytest.mark.parametrize("case", list(BAD_MESHES))
def test_shade_with_faces_embree_drops_is_refused_where_it_is_named(tmp_path, case,
                                                                    reflectance):
    # before: the unblocked I cos^3(gamma) / h^2 behind the shade (its shadow vanished,
    # exit 0), or with a reflectance an IndexError
    vertices, faces, message = BAD_MESHES[case]
    text = shade_scene(tmp_path, vertices, faces, reflectance)
    with pytest.raises(InputError, match="^" + re.escape(
            "scene.toml: [[mesh]] #1: mesh file 'shade.ply': " + message)):
        scene(text, tmp_path).compute()


def test_transform_to_coordinates_beyond_the_bound_is_refused(tmp_path):
    text = shade_scene(tmp_path, SHADE, SHADE_FACES,
                       "transform = [[1e30, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]")
    with pytest.raises(InputError, match="^scene.toml: \\[\\[mesh\\]\\] #1: mesh file "
                                         "'shade.ply' after its 'transform': vertex 0 is "):
        scene(text, tmp_path)
    text = shade_scene(tmp_path, SHADE, SHADE_FACES,
                       "transform = [[nan, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]")
    with pytest.raises(InputError, match="after its 'transform': vertex 0 is \\[nan, "):
        scene(text, tmp_path)


def test_cli_bad_shade_is_one_positioned_line(tmp_path):
    text = shade_scene(tmp_path, *BAD_MESHES["NaN vertex"][:2], "reflectance = 0.5")
    (tmp_path / "s.toml").write_text(text.replace('"a.ies"', '"d.ies"'))
    (tmp_path / "d.ies").write_bytes((SAMPLES / "downlight.ies").read_bytes())
    from cli.main import app

    res = CliRunner().invoke(app, ["illuminance", str(tmp_path / "s.toml")])
    assert res.exit_code == 1 and res.stdout == ""
    assert res.stderr.splitlines() == [
        "luxkit: error: s.toml: [[mesh]] #1: mesh file 'shade.ply': vertex 4 is [nan, 0.0, "
        "1.5]; expected finite coordinates within +-1e+07 m"]


@pytest.mark.parametrize("name", ["shade.ply.bz2", "shade.zip", "shade.tar.gz", "shade.3mf"])
def test_compressed_and_archive_meshes_are_refused_before_reading(tmp_path, name):
    (tmp_path / name).write_bytes(b"never read")
    text = shade_scene(tmp_path, SHADE, SHADE_FACES).replace('"shade.ply"', f'"{name}"')
    suffix = name.rsplit(".", 1)[1]
    with pytest.raises(InputError, match=f"^scene.toml: \\[\\[mesh\\]\\] #1: mesh file "
                                         f"'{name}' is compressed or an archive \\(.{suffix}\\); "
                                         "luxkit reads meshes only uncompressed \\(.ply, .stl, "
                                         ".obj, .off, .glb, .gltf\\)"):
        scene(text, tmp_path)
    (tmp_path / "shade.dae").write_bytes(b"<COLLADA/>")
    with pytest.raises(InputError, match="mesh file 'shade.dae': expected one of .ply, .stl, "
                                         ".obj, .off, .glb, .gltf, found .dae"):
        scene(text.replace(f'"{name}"', '"shade.dae"'), tmp_path)


def test_the_schedule_says_the_ballast_factor_in_its_flux(tmp_path):
    # issue 22 item 2: a file's ballast factor changes the scene's flux and lux; the schedule
    # says so (JSON ballast_factor, a BF column). Truth: 100 cd everywhere x BF 1.06 gives
    # 1.06 x 400 pi lm, and E = 106 / 3^2 lx straight below at 3 m
    from test_cli_info import BALLAST_IES

    (tmp_path / "bf.ies").write_text(BALLAST_IES)
    (tmp_path / "s.toml").write_text("""
[[luminaire]]
file = "bf.ies"
position = [0, 0, 3]
point_source = true   # the truth below is the point source's (the file has a 0.5 m opening)

[[surface]]
name = "floor"
grid = { origin = [-0.5, -0.5, 0], u = [1, 0, 0], v = [0, 1, 0], spacing = 1.0 }
""")
    doc = json.loads(_run(["illuminance", str(tmp_path / "s.toml"), "--json"]).output)
    (row,) = doc["luminaire_schedule"]
    assert row["ballast_factor"] == 1.06
    assert row["flux_lm"] == pytest.approx(1.06 * 400 * math.pi, rel=1e-12)
    assert doc["surfaces"][0]["e_avg_lx"] == pytest.approx(106.0 / 9.0, rel=1e-9)  # at (0, 0)
    text = _run(["illuminance", str(tmp_path / "s.toml")]).output
    assert "BF" in text and "1.06" in text and "ballast factor" in text
    plain = _run(["illuminance", str(SCENES / "office.toml")]).output
    assert "ballast factor" not in plain  # no column, no note without a factor
