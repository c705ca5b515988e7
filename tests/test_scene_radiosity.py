"""Interreflections in scenes: ``reflectance`` on meshes, Scene.compute, the CLI and outputs.

The solver itself (closed forms, energy, Radiance) is tested in tests/test_radiosity.py;
here: the scene file's reflectances and their errors, total = direct + indirect through
Scene.compute and ``luxkit illuminance`` (text, JSON, CSV, VTK), ``--direct-only`` as the
report of a scene without reflectances, the cylindrical modes' indirect part, and the
sample office against the issue's Radiance figures.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import trimesh
from typer.testing import CliRunner

import luxkit
from luxkit import Distribution, InputError, Luminaire, LuxkitWarning
from luxkit.scene import (ResourceLimits, Scene, SceneSurface, face_orientation, load_scene,
                          parse_scene)
from luxkit.surfaces import Grid

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "data" / "scenes"
OFFICE = SCENES / "office_meshes.toml"  # the office of mesh files (office.toml: [[room]])

needs_samples = pytest.mark.skipif(not (SCENES / "luminaires" / "downlight.ies").is_file(),
                                   reason="sample files not built")


def _run(args):
    from cli.main import app

    return CliRunner().invoke(app, [str(a) for a in args], catch_exceptions=False)


def _office_copy(folder: Path, *, reflect: bool = True, zero: bool = False) -> Path:
    """The sample office in ``folder``: as shipped, without reflectances, or with all 0."""
    folder.mkdir(parents=True, exist_ok=True)
    for p in SCENES.glob("*.ply"):
        shutil.copy(p, folder / p.name)
    shutil.copytree(SCENES / "luminaires", folder / "luminaires", dirs_exist_ok=True)
    text = OFFICE.read_text()
    if not reflect:
        text = re.sub(r"(?m)^reflectance = .*\n", "", text)
    elif zero:
        text = re.sub(r"(?m)^reflectance = .*$", "reflectance = 0", text)
    out = folder / "office.toml"
    out.write_text(text)
    return out


def _isotropic(cd=100.0):
    return Distribution.from_arrays([0.0], [0.0, 180.0], [[cd, cd]])


def _inward(mesh):
    return trimesh.Trimesh(mesh.vertices, mesh.faces[:, ::-1], process=False)


# ---------------------------------------------------------------------------
# the scene file
# ---------------------------------------------------------------------------

def _floor_box_scene(tmp_path: Path, reflectance_line: str, extra: str = "") -> str:
    box = _inward(trimesh.creation.box(bounds=[(0, 0, 0), (4, 3, 2.5)]))
    (tmp_path / "box.ply").write_bytes(trimesh.exchange.ply.export_ply(box))
    return f"""
[[mesh]]
name = "box"
file = "box.ply"
{reflectance_line}
{extra}
[[surface]]
name = "plane"
grid = {{ origin = [0.5, 0.5, 0.8], u = [3, 0, 0], v = [0, 2, 0], spacing = 0.5 }}
"""


def _parse(tmp_path, text):
    return parse_scene(text, source="room.toml", base_dir=tmp_path, reader=lambda p: _isotropic())


def test_face_orientation_classes_a_room():
    box = _inward(trimesh.creation.box(bounds=[(0, 0, 0), (4, 3, 2.5)]))
    kind = face_orientation(box.face_normals)
    z = box.face_normals[:, 2]
    assert np.all(kind[z < -0.99] == 0) and np.all(kind[z > 0.99] == 2)
    assert np.all(kind[np.abs(z) < 0.01] == 1)
    assert np.bincount(kind).tolist() == [2, 8, 2]


def test_reflectance_number_and_orientation_table(tmp_path):
    sc = _parse(tmp_path, _floor_box_scene(tmp_path, "reflectance = 0.6"))
    assert sc.reflects and np.all(sc.reflectance["box"] == 0.6)
    sc = _parse(tmp_path, _floor_box_scene(
        tmp_path, "reflectance = { ceiling = 0.7, walls = 0.5, floor = 0.2 }"))
    z = sc.meshes["box"].face_normals[:, 2]
    rho = sc.reflectance["box"]
    assert np.all(rho[z < -0.99] == 0.7) and np.all(rho[z > 0.99] == 0.2)
    assert np.all(rho[np.abs(z) < 0.01] == 0.5)
    # no reflectance: the mesh does not reflect and interreflections stay off
    sc = _parse(tmp_path, _floor_box_scene(tmp_path, ""))
    assert not sc.reflects and sc.reflectance == {}


def test_office_orientation_table_gives_the_solver_helpers_reflectances():
    # the solver's office tests gave 0.7 to the room's downward faces and 0.5 to the rest
    sc = load_scene(OFFICE, reader=lambda p: _isotropic())
    room = sc.meshes["room"]
    np.testing.assert_array_equal(sc.reflectance["room"],
                                  np.where(room.face_normals[:, 2] < -0.99, 0.7, 0.5))
    assert {k: float(v.mean()) for k, v in sc.reflectance.items() if k != "room"} == \
        pytest.approx({"window_wall": 0.5, "floor": 0.2, "desk": 0.4}, rel=1e-12)


@pytest.mark.parametrize("line, message", [
    ("reflectance = 1.5", "expected 'reflectance' <= 1, found 1.5"),
    ("reflectance = -0.1", "expected 'reflectance' >= 0, found -0.1"),
    ("reflectance = nan", "expected 'reflectance' as a number, found nan"),
    ("reflectance = inf", "expected 'reflectance' as a number, found inf"),
    ('reflectance = "white"', "expected 'reflectance' as a number, found 'white'"),
    ("reflectance = true", "expected 'reflectance' as a number, found True"),
    ("reflectance = [0.5]", "expected 'reflectance' as a number, found [0.5]"),
    ("reflectance = { ceiling = 0.7, walls = 1.2, floor = 0.2 }",
     "expected 'reflectance.walls' <= 1, found 1.2"),
    ("reflectance = { ceiling = 0.7, walls = 0.5 }",
     "'reflectance' gives no 'floor', but 2 faces of the mesh are floor"),
    ("reflectance = { ceiling = 0.7, walls = 0.5, floor = 0.2, roof = 0.1 }",
     "unknown key 'roof' (valid: ceiling, floor, walls)"),
])
def test_bad_reflectance_is_a_positioned_scene_error(tmp_path, line, message):
    with pytest.raises(InputError) as err:
        _parse(tmp_path, _floor_box_scene(tmp_path, line))
    assert str(err.value).startswith("room.toml: [[mesh]] #1")
    assert message in str(err.value)


def test_reflecting_mesh_must_cast_shadows(tmp_path):
    text = _floor_box_scene(tmp_path, "reflectance = 0.5", "casts_shadows = false")
    with pytest.raises(InputError, match=r"^room\.toml: \[\[mesh\]\] #1: a mesh with a "
                                         r"'reflectance' must block light"):
        _parse(tmp_path, text)


def _l_room_scene(folder: Path, *, inside_out: bool = False, rho: str = "{ ceiling = 0.8, "
                  "walls = 0.5, floor = 0.2 }") -> Path:
    """The closed L room of issue 22 (tests/_radiance_rooms.py) with one pendant, as a file."""
    import sys

    sys.path.insert(0, str(ROOT / "tests"))
    from _radiance_rooms import L_ROOM_PENDANTS, l_room, pendant

    folder.mkdir(parents=True, exist_ok=True)
    room = l_room()
    if inside_out:
        room.invert()
    (folder / "room.ply").write_bytes(trimesh.exchange.ply.export_ply(room))
    luxkit.write(pendant(), folder / "pendant.ies")
    x, y, z = L_ROOM_PENDANTS[1]
    out = folder / "room.toml"
    out.write_text(f"""
[[mesh]]
name = "room"
file = "room.ply"
reflectance = {rho}
[[luminaire]]
name = "pendant"
file = "pendant.ies"
position = [{x}, {y}, {z}]
[[surface]]
name = "work plane"
grid = {{ origin = [0, 0, 0.8], u = [8, 0, 0], v = [0, 4, 0], spacing = 0.5 }}
""")
    return out


@pytest.mark.parametrize("inside_out", [False, True])
def test_reflectance_table_classes_faces_by_their_place_in_the_room(tmp_path, inside_out):
    # issue 22 item 11: the old table went by the normal alone, so a room wound inside out
    # gave its ceiling the floor's 0.2 and its floor 0.8; the faces' heights say which is which
    sc = load_scene(_l_room_scene(tmp_path, inside_out=inside_out))
    mesh = sc.meshes["room"]
    z = mesh.triangles_center[:, 2]
    vertical = np.abs(mesh.face_normals[:, 2]) < 0.01
    expected = np.where(vertical, 0.5, np.where(z > 2.9, 0.8, 0.2))
    np.testing.assert_array_equal(sc.reflectance["room"], expected)
    assert (z > 2.9).sum() == 6 and (z < 0.1).sum() == 6


def test_a_room_wound_inside_out_is_an_error_on_the_cli(tmp_path):
    # issue 22 item 11: the old report was "total light" with an indirect part of 0
    # everywhere (0 sweeps), exit 0 and no warning
    res = _run(["illuminance", _l_room_scene(tmp_path, inside_out=True)])
    assert res.exit_code == 1
    line = res.output.strip().splitlines()[-1]       # after a "compiling ..." notice, if any
    assert line.startswith("luxkit: error: room.toml: mesh 'room' is wound inside out around "
                           "'pendant' at (4, 2, 2.9)")
    ok = _run(["illuminance", _l_room_scene(tmp_path / "ok"), "--json"])
    doc = json.loads(ok.stdout)
    assert ok.exit_code == 0 and doc["warnings"] == []
    assert doc["indirect"]["surfaces"][0]["e_min_lx"] > 0


def test_an_unconverged_or_lossless_solve_is_said_on_the_cli(tmp_path):
    # issue 22 item 7: a closed room of reflectance 0.999999 stops at the sweep limit with
    # all the flux unshot (the old report: 142,824 lx, warnings []); at 1.0 the light is
    # never absorbed and there is no finite answer
    scene = _l_room_scene(tmp_path, rho="0.999999")
    res = _run(["illuminance", scene])
    assert res.exit_code == 0
    assert ("luxkit: warning: interreflections not converged: the exchange stopped at "
            "max_iterations = 500 sweeps with 99.9") in res.output
    doc = json.loads(_run(["illuminance", scene, "--json"]).stdout)
    assert [w for w in doc["warnings"] if "not converged" in w]
    scene.write_text(scene.read_text().replace("0.999999", "1.0"))
    res = _run(["illuminance", scene])
    assert res.exit_code == 1
    assert res.output.strip().splitlines()[-1].startswith("luxkit: error: room.toml: "
                                                          "reflectance 1 on every "
                                         "face the light reaches ('room')")


@needs_samples
def test_cli_bad_reflectance_is_one_line_and_exit_1(tmp_path):
    scene = _office_copy(tmp_path)
    scene.write_text(scene.read_text().replace("reflectance = 0.2", "reflectance = 1.5"))
    res = _run(["illuminance", scene])
    assert res.exit_code == 1
    assert res.output.strip() == ("luxkit: error: office.toml: [[mesh]] #3: expected "
                                  "'reflectance' <= 1, found 1.5")


# ---------------------------------------------------------------------------
# Scene.compute
# ---------------------------------------------------------------------------

@needs_samples
def test_all_reflectances_zero_give_exactly_the_direct_result(tmp_path):
    zero = load_scene(_office_copy(tmp_path / "zero", zero=True))
    plain = load_scene(_office_copy(tmp_path / "plain", reflect=False))
    assert zero.reflects and not plain.reflects
    res = zero.compute()                         # auto: on, the solver runs
    ref = plain.compute()                        # today's path: direct light only
    assert res.interreflections and not ref.interreflections
    assert res.solution.iterations == 0 and res.solution.residual == 0.0
    for total, indirect, direct in zip(res.lux, res.indirect_lux, ref.lux):
        assert np.all(indirect == 0.0)
        np.testing.assert_array_equal(total, direct)
    assert [s.as_dict() for s in res.stats] == [s.as_dict() for s in ref.stats]
    assert all(np.all(L == 0.0) for L in res.luminance_cd_m2)


@needs_samples
def test_office_total_is_radiance_and_direct_is_unchanged():
    # the reference below emits from points (ies2rad -i 0.02): so do the luminaires here
    # (the area sources' office: tests/test_area_sources.py)
    sc = load_scene(OFFICE)
    sc.luminaires[:] = [dataclasses.replace(lum, point_source=True) for lum in sc.luminaires]
    res = sc.compute()
    direct = sc.compute(interreflections=False)
    st = {s.name: s for s in res.stats}
    dst = {s.name: s for s in res.direct_stats}
    ist = {s.name: s for s in res.indirect_stats}
    # the direct part is today's report, exactly
    assert [s.as_dict() for s in res.direct_stats] == [s.as_dict() for s in direct.stats]
    for t, d, i in zip(res.lux, res.direct_lux, res.indirect_lux):
        np.testing.assert_array_equal(t, d + i)
        assert np.all(i > 0)
    # the Radiance reference (rtrace -ab 10, converged): work plane 471 lx total,
    # 400 lx direct; docs/radiosity.md: desk top 664.0 lx
    assert dst["work plane"].e_avg_lx == pytest.approx(400.0, abs=1.0)
    assert st["work plane"].e_avg_lx == pytest.approx(471.0, rel=0.02)
    assert st["desk top"].e_avg_lx == pytest.approx(664.0, rel=0.02)
    assert ist["work plane"].e_avg_lx == pytest.approx(
        st["work plane"].e_avg_lx - dst["work plane"].e_avg_lx, rel=1e-12)
    # interreflections lift the darkest point most: U0 goes up
    assert st["work plane"].u0 > dst["work plane"].u0
    sol = res.solution
    assert sol.residual < 1e-3 and sol.iterations > 1
    assert sol.surface_names == ("room", "window_wall", "floor", "desk")


@needs_samples
def test_office_luminance_is_rho_e_over_pi():
    sc = load_scene(OFFICE)
    res = sc.compute()
    names = [s.name for s in res.surfaces]
    floor = names.index("floor")
    np.testing.assert_allclose(res.luminance_cd_m2[floor], 0.2 * res.lux[floor] / math.pi,
                               rtol=1e-12)
    assert np.all(res.luminance_cd_m2[names.index("work plane")] == 0.0)   # grids are virtual
    rows = {m["name"]: m for m in res.mesh_summary()}
    assert set(rows) == {"room", "window_wall", "floor", "desk"}
    for j, name in enumerate(res.solution.surface_names):
        m = rows[name]
        assert m["luminance_cd_m2"] == pytest.approx(
            res.solution.surface_luminance_cd_m2()[j], rel=1e-12)
    assert rows["floor"]["reflectance"] == pytest.approx(0.2)
    assert rows["floor"]["luminance_cd_m2"] == pytest.approx(
        0.2 * rows["floor"]["e_avg_lx"] / math.pi, rel=1e-9)
    # the floor's patch mean and the gather at its 4096 faces agree
    assert rows["floor"]["e_avg_lx"] == pytest.approx(res.stats[floor].e_avg_lx, rel=0.01)


def _sphere_scene(modes, *, grid_z_m: float = -0.5):
    sphere = _inward(trimesh.creation.icosphere(subdivisions=3, radius=2.0))
    lum = Luminaire(_isotropic(100.0), position=(0.0, 0.0, 0.0))
    # the grid faces up: below the source (the default) it faces it, above it it faces away
    # and is warned of as lit from behind only
    surfaces = [SceneSurface(mode, Grid((-0.5, -0.5, grid_z_m), (1, 0, 0), (0, 1, 0),
                                        spacing_m=0.5, normal=(0, -1, 0) if mode ==
                                        "semicylindrical" else None), mode=mode)
                for mode in modes]
    return Scene(meshes={"sphere": sphere}, occluders=[sphere], luminaires=[lum],
                 surfaces=surfaces, reflectance={"sphere": np.full(len(sphere.faces), 0.5)})


def test_cylindrical_indirect_in_a_uniform_field_is_the_closed_form():
    # an isotropic source at the centre of a closed sphere lights it evenly, so the
    # reflected luminance is the same in every direction at any point inside, and planar,
    # cylindrical and semi-cylindrical illuminance all equal Phi rho / (A (1 - rho))
    sc = _sphere_scene(["planar", "cylindrical", "semicylindrical"])
    res = sc.compute()
    sol = res.solution
    expected = sol.emitted_lm * 0.5 / (sc.meshes["sphere"].area * 0.5)
    for s, e in zip(res.surfaces, res.indirect_lux):
        assert np.mean(e) == pytest.approx(expected, rel=0.02), s.mode
        assert np.max(np.abs(e / expected - 1.0)) < 0.03, s.mode


def _quad(p0, u, v, n=8):
    """A rectangle p0 + [0,1]u + [0,1]v cut into 2 n^2 triangles, normal along u x v."""
    a, b = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1), indexing="ij")
    verts = np.asarray(p0, float) + a.reshape(-1, 1) * np.asarray(u, float) \
        + b.reshape(-1, 1) * np.asarray(v, float)
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    v00 = (i * (n + 1) + j).ravel()
    faces = np.r_[np.c_[v00, v00 + n + 1, v00 + n + 2], np.c_[v00, v00 + n + 2, v00 + 1]]
    return trimesh.Trimesh(verts, faces, process=False)


def test_cylindrical_indirect_under_a_bright_half_ceiling_is_the_integral():
    # a luminous rectangle x 0..4, y -4..4 one metre above the point (exitance B, facing
    # down): the gather's cylindrical and semi-cylindrical illuminance against direct
    # quadrature of (1/pi) int L sin(theta) (1 + cos(alpha)) dw, L = B / pi
    from luxkit.scene import gather

    ceiling = _quad((0, -4, 1), (0, 8, 0), (4, 0, 0))            # normal -z
    sol = luxkit.radiosity.solve([(ceiling, 1.0)], [Luminaire(_isotropic(), position=(2, 0, 0))],
                                 patch_size_m=1.0)
    b = 300.0
    sol.direct_lx[:] = b
    sol.indirect_lx[:] = 0.0
    sol._gather_lx = None                 # a uniform exitance by hand: no two-way estimate,
    sol._luminaires = []                  # and no luminaire detail across the patches
    x, y = np.meshgrid((np.arange(800) + 0.5) / 200, (np.arange(1600) + 0.5) / 200 - 4)
    da = 1 / 200 ** 2
    r2 = x * x + y * y + 1.0
    dw = da / r2 ** 1.5                                  # cos at the ceiling = 1 / r
    sin_t = np.sqrt((x * x + y * y) / r2)
    cos_a = x / np.sqrt(x * x + y * y)                   # azimuth from the facing +x
    lum = b / math.pi
    planar = np.sum(lum * dw / np.sqrt(r2))
    cyl = np.sum(lum * sin_t * dw) / math.pi
    semi = np.sum(lum * sin_t * (1 + cos_a) * dw) / math.pi
    point = dict(origin=(-0.01, -0.01, 0.0), u=(0.02, 0, 0), v=(0, 0.02, 0), spacing_m=0.02)
    surfaces = [SceneSurface("p", Grid(**point)),
                SceneSurface("c", Grid(**point), mode="cylindrical"),
                SceneSurface("s", Grid(**point, normal=(1, 0, 0)), mode="semicylindrical"),
                SceneSurface("s-", Grid(**point, normal=(-1, 0, 0)), mode="semicylindrical")]
    got = [float(e[0]) for e in gather(sol, surfaces)]
    assert got[0] == pytest.approx(planar, rel=1e-3)
    assert got[1] == pytest.approx(cyl, rel=0.01)
    assert got[2] == pytest.approx(semi, rel=0.01)
    assert got[3] == pytest.approx(2 * cyl - semi, rel=0.02)   # facing away from it
    assert got[2] > 1.5 * got[1] > 2 * got[3]                   # the modes really differ


def test_progress_reports_every_stage_in_order():
    sc = _sphere_scene(["planar"])
    seen = []
    sc.compute(progress=lambda stage, done, total: seen.append((stage, done, total)))
    stages = list(dict.fromkeys(s for s, _, _ in seen))
    assert stages == ["illuminance", "direct", "links", "exchange", "gather"]
    last = {s: (d, t) for s, d, t in seen}
    assert last["illuminance"][0] == last["illuminance"][1] == 4
    assert last["gather"] == (4, 4)


def test_compute_options_and_their_errors():
    sc = _sphere_scene(["planar"], grid_z_m=0.5)
    # the grid faces away from the source: without interreflections it gets nothing, and
    # says so (issue 17)
    dark = pytest.warns(LuxkitWarning, match="'planar' receives no light")
    with dark:
        assert sc.compute(interreflections=False).solution is None
    with dark:
        assert sc.compute(interreflections=False).indirect_lux is None
    with pytest.raises(InputError, match="interreflections need the meshes to block light"):
        sc.compute(shadows=False)
    with dark:
        assert sc.compute(shadows=False, interreflections=False).lux[0].shape == (4,)
    with pytest.raises(InputError, match="interreflections must be True, False or None"):
        sc.compute(interreflections="yes")
    with pytest.raises(InputError, match=r"mesh faces the interreflection solver cuts into "
                                         r"patches: 1,280, above the limit of 100 faces"):
        sc.compute(limits=ResourceLimits(faces=100))
    # interreflections=True on a scene without reflectances: the meshes absorb everything
    sc.reflectance = {}
    with dark:
        res = sc.compute(interreflections=True)
    assert res.solution is not None and np.all(res.indirect_lux[0] == 0.0)


def test_a_reflecting_mesh_that_casts_no_shadow_is_refused():
    sc = _sphere_scene(["planar"])
    sc.occluders = []
    with pytest.raises(InputError, match="mesh 'sphere' has a reflectance but casts no "
                                         "shadows"):
        sc.compute()


# ---------------------------------------------------------------------------
# the command line
# ---------------------------------------------------------------------------

@needs_samples
def test_cli_json_total_direct_indirect_solver_meshes():
    doc = json.loads(_run(["illuminance", OFFICE, "--json"]).output)
    assert doc["interreflections"] is True
    rows = {r["name"]: r for r in doc["surfaces"]}
    d = {r["name"]: r for r in doc["direct"]["surfaces"]}
    i = {r["name"]: r for r in doc["indirect"]["surfaces"]}
    assert list(rows) == list(d) == list(i)
    stats = {"name", "area_m2", "points", "e_min_lx", "e_avg_lx", "e_max_lx", "u0", "ud"}
    assert set(d["work plane"]) == set(i["work plane"]) == stats
    assert set(rows["work plane"]) == stats | {"power_density_w_m2",
                                               "power_density_w_m2_per_100lx",
                                               "points_inside_objects", "inside_objects_kept"}
    for name in rows:    # the mean is linear: total = direct + indirect
        assert rows[name]["e_avg_lx"] == pytest.approx(
            d[name]["e_avg_lx"] + i[name]["e_avg_lx"], rel=1e-9)
    assert rows["work plane"]["e_avg_lx"] == pytest.approx(471.0, rel=0.02)
    assert d["work plane"]["e_avg_lx"] == pytest.approx(400.0, abs=1.0)
    solver = doc["solver"]
    assert {"patches", "iterations", "residual", "seconds"} <= set(solver)
    assert solver["patches"] > 1000 and solver["iterations"] >= 1
    assert 0 <= solver["residual"] < 1e-3 and solver["seconds"] > 0
    meshes = {m["name"]: m for m in doc["meshes"]}
    assert set(meshes) == {"room", "window_wall", "floor", "desk"}
    assert meshes["desk"]["luminance_cd_m2"] == pytest.approx(
        0.4 * meshes["desk"]["e_avg_lx"] / math.pi, rel=1e-9)
    imp = json.loads(_run(["illuminance", OFFICE, "--json", "--imperial"]).output)
    fc = {r["name"]: r for r in imp["direct"]["surfaces"]}["work plane"]["e_avg_fc"]
    assert fc == pytest.approx(d["work plane"]["e_avg_lx"] * 0.09290304, rel=1e-9)


@needs_samples
def test_cli_text_shows_total_and_parts_and_mesh_luminance():
    out = _run(["illuminance", OFFICE]).output
    assert "total light (direct + interreflected)" in out
    assert "Eavg direct" in out and "Eavg indirect" in out
    row = next(line for line in out.splitlines() if line.startswith("│ work plane"))
    cells = [c.strip() for c in row.strip("│ ").split("│")]
    total, direct, indirect = float(cells[4]), float(cells[8]), float(cells[9])
    assert total == pytest.approx(direct + indirect, abs=0.11)
    assert "L cd/m²" in out and "patches" in out
    floor = next(line for line in out.splitlines() if line.startswith("│ floor") and
                 "0.20" in line)
    assert float(floor.strip("│ ").split("│")[4]) > 0


@needs_samples
def test_cli_direct_only_is_the_report_of_the_scene_without_reflectances(tmp_path):
    plain = _office_copy(tmp_path / "plain", reflect=False)
    shipped = _office_copy(tmp_path / "shipped")
    for extra in ([], ["--imperial"]):
        a = _run(["illuminance", shipped, "--direct-only", *extra])
        b = _run(["illuminance", plain, *extra])
        assert a.exit_code == b.exit_code == 0
        assert a.output == b.output
        ja = json.loads(_run(["illuminance", shipped, "--direct-only", "--json", *extra]).output)
        jb = json.loads(_run(["illuminance", plain, "--json", *extra]).output)
        assert ja.pop("scene") != jb.pop("scene")
        assert ja == jb
    assert "interreflections" not in ja and "direct" not in ja
    # ... and what --direct-only writes is the old file layout
    _run(["illuminance", shipped, "--direct-only", "--csv", tmp_path / "d.csv", "--out",
          tmp_path / "d.vtk"])
    assert (tmp_path / "d.csv").read_text().splitlines()[0] == "x,y,z,nx,ny,nz,lux,surface"
    assert "direct_illuminance" not in (tmp_path / "d.vtk").read_text()


@needs_samples
def test_cli_no_shadows_needs_direct_only(tmp_path):
    res = _run(["illuminance", OFFICE, "--no-shadows"])
    assert res.exit_code == 1
    assert "interreflections need the meshes to block light" in res.output
    assert "--direct-only" in res.output
    assert _run(["illuminance", OFFICE, "--no-shadows", "--direct-only"]).exit_code == 0


def _vtk_arrays(path: Path) -> dict:
    """{(section, name): values} of a legacy ASCII VTK file written by write_surfaces."""
    lines = path.read_text().splitlines()
    out, section, k = {}, None, 0
    while k < len(lines):
        head = lines[k].split()
        if head and head[0] in ("POINT_DATA", "CELL_DATA"):
            section, n = head[0], int(head[1])
        elif head and head[0] == "SCALARS":
            out[(section, head[1])] = np.array([float(x) for x in lines[k + 2:k + 2 + n]])
            k += 2 + n
            continue
        k += 1
    return out


@needs_samples
def test_cli_vtk_and_csv_carry_direct_indirect_total_and_luminance(tmp_path):
    res = _run(["illuminance", OFFICE, "--json", "--out", tmp_path / "o.vtk", "--csv",
                tmp_path / "p.csv"])
    assert res.exit_code == 0, res.output
    arrays = _vtk_arrays(tmp_path / "o.vtk")
    names = ["illuminance_lx", "direct_illuminance_lx", "indirect_illuminance_lx",
             "luminance_cd_m2", "surface"]
    assert sorted(n for s, n in arrays if s == "CELL_DATA") == sorted(names)
    assert sorted(n for s, n in arrays if s == "POINT_DATA") == sorted(names[:-1])
    for section in ("POINT_DATA", "CELL_DATA"):
        np.testing.assert_allclose(
            arrays[(section, "illuminance_lx")],
            arrays[(section, "direct_illuminance_lx")] +
            arrays[(section, "indirect_illuminance_lx")], rtol=1e-7)
    surface = arrays[("CELL_DATA", "surface")]
    cell_e = arrays[("CELL_DATA", "illuminance_lx")]
    cell_l = arrays[("CELL_DATA", "luminance_cd_m2")]
    floor = surface == 2                         # the third [[surface]]: the floor mesh
    np.testing.assert_allclose(cell_l[floor], 0.2 * cell_e[floor] / math.pi, rtol=1e-7)
    assert np.all(cell_l[surface == 0] == 0)     # the work plane grid is virtual
    rows = (tmp_path / "p.csv").read_text().splitlines()
    assert rows[0] == "x,y,z,nx,ny,nz,lux,direct_lux,indirect_lux,surface"
    doc = json.loads(res.output)
    wp = [r.split(",") for r in rows[1:] if r.endswith('"work plane"')]
    direct = np.array([float(r[7]) for r in wp])
    indirect = np.array([float(r[8]) for r in wp])
    d_stats = {r["name"]: r for r in doc["direct"]["surfaces"]}["work plane"]
    assert direct.min() == pytest.approx(d_stats["e_min_lx"], rel=1e-8)
    assert indirect.mean() == pytest.approx(
        {r["name"]: r for r in doc["indirect"]["surfaces"]}["work plane"]["e_avg_lx"],
        rel=1e-8)


def test_progress_bar_shows_each_stage_once_slow(monkeypatch):
    from cli._progress import Progress

    with Progress(enabled=True, delay_s=3600.0) as quiet:
        quiet("illuminance", 1, 10)
    assert quiet.bar is None and quiet.stages == ["illuminance"]
    with Progress(enabled=True, delay_s=0.0) as bar:
        for stage in ("illuminance", "direct", "links", "exchange", "exchange", "gather"):
            bar(stage, 1, 2)
        tasks = {t.description: t.completed for t in bar.bar.tasks}
    assert bar.stages == ["illuminance", "direct", "links", "exchange", "gather"]
    assert set(tasks) == {"direct light", "light on patches", "link rays", "exchange sweeps",
                          "final gather"}


# ---------------------------------------------------------------------------
# the render
# ---------------------------------------------------------------------------

def test_render_shows_total_light():
    pytest.importorskip("pyvista")
    from luxkit import viz

    sc = _sphere_scene(["planar"])
    both = viz.scene_render(sc, size_px=(320, 240), max_edge_m=1.0)
    info = both.luxkit_info
    both.close()
    assert info["interreflections"]
    lux, direct = info["lux"]["sphere"], info["direct_lux"]["sphere"]
    indirect = lux - direct
    expected = 100.0 * 4 * math.pi * 0.5 / (sc.meshes["sphere"].area * 0.5)
    # faces on the sphere itself: the gathered indirect part is the closed form there too
    assert np.mean(indirect) == pytest.approx(expected, rel=0.03)
    off = viz.scene_render(sc, size_px=(320, 240), max_edge_m=1.0, interreflections=False)
    info = off.luxkit_info
    off.close()
    assert not info["interreflections"]
    np.testing.assert_array_equal(info["lux"]["sphere"], direct)
