"""UGR at ``[[observer]]`` positions of a scene (CIE 117 with real positions)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh
from typer.testing import CliRunner

import luxkit
from cli.main import app
from luxkit.distribution import Distribution, LuminousOpening, Metadata
from luxkit.errors import InputError
from luxkit.glare import UGR_ROOMS, ugr_at_observer, ugr_table
from luxkit.scene import SEATED_EYE_HEIGHT_M, load_scene, parse_scene

UGR_DATA = Path(__file__).parent / "data" / "ugr"


def panel(flux_lm: float = 3000.0, side_m: float = 0.3) -> Distribution:
    g = np.arange(0.0, 181.0, 5.0)
    cd = np.where(g <= 90, flux_lm / np.pi * np.cos(np.radians(g)), 0.0)
    meta = Metadata("ies", "LM-63-2002",
                    opening=LuminousOpening("rectangular", side_m, side_m, 0.0))
    return Distribution.from_arrays([0.0], g, [cd], meta=meta)


def table_room_scene(folder: Path, lum_file: str, x_h: int, y_h: int, lb: float, *,
                     spin_deg: float = 0.0, shr: float = 0.25) -> Path:
    """The CIE 190 room X x Y (multiples of H = 2 m): luminaires 3.2 m up on the table's
    grid (spacing SHR x H, outer rows S/2 from the walls), the eye 1.2 m up (the default)
    at the middle of the wall of length X, looking along Y."""
    h, s = 2.0, shr * 2.0
    nx, ny = round(x_h * h / s), round(y_h * h / s)
    text = f"""
[[luminaire]]
file = "{lum_file}"
position = [{s / 2}, {s / 2}, 3.2]
direction = [0, 0, -1]
spin_deg = {spin_deg}
array = {{ count = [{nx}, {ny}], spacing = [{s}, {s}] }}

[[observer]]
name = "table eye"
position = [{x_h * h / 2}, 0.0]
view = [0, 1, 0]
background_luminance = {lb!r}
"""
    path = folder / "room.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("room", [(4, 8), (2, 4), (8, 12)], ids=lambda r: f"{r[0]}Hx{r[1]}H")
def test_scene_reproduces_the_ugr_table_cell(tmp_path, room):
    dist = panel()
    luxkit.write(dist, tmp_path / "panel.ies")
    table = ugr_table(luxkit.read(tmp_path / "panel.ies"))
    row = UGR_ROOMS.index(room)
    lb = float(table.background_luminance_cd_m2[row, 0])     # 70/50/20, the table method
    scene = load_scene(table_room_scene(tmp_path, "panel.ies", *room, lb))
    (got,) = scene.observer_glare()
    assert got.background_source == "given"
    assert got.position_m[2] == pytest.approx(SEATED_EYE_HEIGHT_M)
    assert got.ugr == pytest.approx(table.value(*room), abs=0.5)
    assert got.luminaires_seen > 0
    assert got.luminaires_seen < len(scene.luminaires)      # those beside / behind: skipped


@pytest.mark.parametrize("view, spin", [("crosswise", 90.0), ("endwise", 0.0)])
def test_scene_reproduces_both_views_of_a_linear_luminaire(tmp_path, view, spin):
    # crosswise looks along C0 (the eye sees the C0 side): with the line of sight +y the
    # luminaires' C0 must point to -y, a spin of 90 deg from C0 = +x ... or 0 for endwise
    src = UGR_DATA / "sample_01.ldt"
    (tmp_path / "lum.ldt").write_bytes(src.read_bytes())
    table = ugr_table(luxkit.read(src))
    lb = float(table.background_luminance_cd_m2[UGR_ROOMS.index((4, 8)), 0])
    scene = load_scene(table_room_scene(tmp_path, "lum.ldt", 4, 8, lb, spin_deg=spin))
    (got,) = scene.observer_glare()
    assert got.ugr == pytest.approx(table.value(4, 8, view=view), abs=0.5)


def test_position_z_and_eye_height():
    base = '[[observer]]\nview = [1, 0, 0]\nbackground_luminance = 10\n'
    sc = parse_scene(base + "position = [1, 2]\n")
    assert sc.observers[0].position_m.tolist() == [1.0, 2.0, 1.2]
    sc = parse_scene(base + "position = [1, 2]\neye_height = 1.6\n")
    assert sc.observers[0].position_m.tolist() == [1.0, 2.0, 1.6]
    sc = parse_scene(base + "position = [1, 2, 1.7]\n")
    assert sc.observers[0].position_m.tolist() == [1.0, 2.0, 1.7]
    with pytest.raises(InputError, match="eye_height.*not both"):
        parse_scene(base + "position = [1, 2, 1.7]\neye_height = 1.6\n")
    with pytest.raises(InputError, match=r"\[\[observer\]\] #1: expected 'view' with a "
                                         "horizontal part"):
        parse_scene('[[observer]]\nposition = [1, 2]\nview = [0, 0, -1]\n')
    with pytest.raises(InputError, match=r"\[\[observer\]\] #1: unknown key 'height'"):
        parse_scene(base + "position = [1, 2]\nheight = 3\n")


def test_no_background_luminance_without_interreflections_is_an_error(tmp_path):
    luxkit.write(panel(), tmp_path / "panel.ies")
    path = table_room_scene(tmp_path, "panel.ies", 2, 2, 10.0)
    path.write_text(path.read_text().replace("background_luminance = 10.0\n", ""))
    with pytest.raises(InputError, match="'table eye': needs 'background_luminance'"):
        load_scene(path).observer_glare()


def test_background_luminance_from_interreflections(tmp_path):
    box = trimesh.creation.box(bounds=[(0, 0, 0), (4, 3, 2.5)])
    box = trimesh.Trimesh(box.vertices, box.faces[:, ::-1], process=False)   # facing in
    (tmp_path / "box.ply").write_bytes(trimesh.exchange.ply.export_ply(box))
    luxkit.write(panel(), tmp_path / "panel.ies")
    (tmp_path / "s.toml").write_text("""
[[mesh]]
name = "box"
file = "box.ply"
reflectance = 0.5

[[luminaire]]
file = "panel.ies"
position = [2.0, 2.0, 2.45]
direction = [0, 0, -1]

[[surface]]
name = "floor"
grid = { origin = [0.5, 0.5, 0.8], u = [3, 0, 0], v = [0, 2, 0], spacing = 1.0 }

[[observer]]
name = "door"
position = [2.0, 0.3]
view = [0, 1, 0]
""")
    scene = load_scene(tmp_path / "s.toml")
    result = scene.compute()
    (got,) = scene.observer_glare(result)
    eye = np.array([[2.0, 0.3, 1.2]])
    e = float(result.solution.indirect_illuminance(eye, np.array([[0.0, 1.0, 0.0]]))[0])
    assert got.background_source == "interreflections"
    assert got.background_luminance_cd_m2 == pytest.approx(e / math.pi)
    direct = ugr_at_observer(eye[0], (0, 1, 0), scene.luminaires,
                             background_luminance_cd_m2=e / math.pi)
    assert got.ugr == pytest.approx(direct.ugr) and got.luminaires_seen == 1
    with pytest.raises(InputError, match="needs 'background_luminance'"):
        scene.observer_glare(scene.compute(interreflections=False))
    # a value the file gives is used, never silently replaced by the interreflected one
    text = (tmp_path / "s.toml").read_text() + "background_luminance = 25.0\n"
    (tmp_path / "s.toml").write_text(text)
    scene = load_scene(tmp_path / "s.toml")
    (given,) = scene.observer_glare(scene.compute())
    assert given.background_source == "given" and given.background_luminance_cd_m2 == 25.0


def test_illuminance_command_reports_observers(tmp_path):
    luxkit.write(panel(), tmp_path / "panel.ies")
    table = ugr_table(luxkit.read(tmp_path / "panel.ies"))
    lb = float(table.background_luminance_cd_m2[UGR_ROOMS.index((2, 4)), 0])
    path = table_room_scene(tmp_path, "panel.ies", 2, 4, lb)
    path.write_text(path.read_text() + """
[[surface]]
name = "floor"
grid = { origin = [0, 0, 0], u = [4, 0, 0], v = [0, 8, 0], spacing = 1.0 }
""")
    res = CliRunner().invoke(app, ["illuminance", str(path), "--json"])
    assert res.exit_code == 0, res.output
    (obs,) = json.loads(res.stdout)["observers"]
    assert obs["name"] == "table eye" and obs["position"] == [2.0, 0.0, 1.2]
    assert obs["view"] == [0.0, 1.0, 0.0] and obs["background_source"] == "given"
    assert obs["background_luminance_cd_m2"] == pytest.approx(lb)
    assert obs["ugr"] == pytest.approx(table.value(2, 4), abs=0.5)
    assert obs["luminaires_seen"] > 0
    text = CliRunner().invoke(app, ["illuminance", str(path)])
    assert text.exit_code == 0, text.output
    assert "UGR at the observers" in text.stdout
    row = next(x for x in text.stdout.splitlines() if "table eye" in x)
    assert f"{obs['ugr']:.1f}" in row


# -- occlusion: a luminaire behind a mesh is not in view ------------------------------------

def _wall(x0: float, x1: float, y: float, z1: float) -> trimesh.Trimesh:
    """A thin vertical wall across the line of sight, at ``y``, from x0 to x1 and up to z1."""
    return trimesh.creation.box(bounds=[(x0, y - 0.05, 0.0), (x1, y + 0.05, z1)])


def test_ugr_at_observer_leaves_out_a_luminaire_behind_a_wall():
    from luxkit import Luminaire
    near = Luminaire(panel(), position=(0.0, 3.0, 3.0))
    far = Luminaire(panel(), position=(0.5, 8.0, 3.0))
    eye, view = (0.0, 0.0, 1.2), (0.0, 1.0, 0.0)
    both = ugr_at_observer(eye, view, [near, far], background_luminance_cd_m2=20.0)
    alone = ugr_at_observer(eye, view, [near], background_luminance_cd_m2=20.0)
    assert both.counted == 2 and both.ugr > alone.ugr
    # a wall at y = 5 up to 2.8 m: the sight line to the far panel passes it at z = 2.3
    wall = _wall(-3.0, 3.0, 5.0, 2.8)
    got = ugr_at_observer(eye, view, [near, far], background_luminance_cd_m2=20.0,
                          occluders=wall)
    assert (got.counted, got.hidden, got.skipped) == (1, 1, 1)
    assert got.contributions[1] == 0.0
    assert got.ugr == alone.ugr
    # a lower wall (up to 2.0 m) leaves the sight line free: exactly the open result
    low = ugr_at_observer(eye, view, [near, far], background_luminance_cd_m2=20.0,
                          occluders=[_wall(-3.0, 3.0, 5.0, 2.0)])
    assert low.ugr == both.ugr and low.hidden == 0
    assert np.array_equal(low.contributions, both.contributions)


def _room_with_wall(folder: Path, wall: bool) -> Path:
    luxkit.write(panel(), folder / "panel.ies")
    mesh = ""
    if wall:
        (folder / "wall.ply").write_bytes(
            trimesh.exchange.ply.export_ply(_wall(0.0, 8.0, 4.0, 3.5)))
        mesh = '[[mesh]]\nname = "partition"\nfile = "wall.ply"\n'
    text = mesh + """
[[luminaire]]
file = "panel.ies"
position = [0.5, 1.0, 3.0]
direction = [0, 0, -1]
array = { count = [8, 8], spacing = [1.0, 1.0] }

[[observer]]
name = "desk"
position = [4.0, 0.0]
view = [0, 1, 0]
background_luminance = 30.0
"""
    (folder / "room.toml").write_text(text)
    return folder / "room.toml"


def test_scene_observer_glare_skips_luminaires_hidden_by_a_mesh(tmp_path):
    open_room = load_scene(_room_with_wall(tmp_path, wall=False))
    (before,) = open_room.observer_glare()
    walled = load_scene(_room_with_wall(tmp_path, wall=True))
    (after,) = walled.observer_glare()
    # a full-height partition at y = 4 hides the rows at and beyond it
    assert after.luminaires_hidden > 0
    assert after.luminaires_seen == before.luminaires_seen - after.luminaires_hidden
    assert after.ugr < before.ugr
    # the rows in front of the partition alone give the same UGR as the walled room
    front = [lum for lum in open_room.luminaires if lum.position[1] < 4.0]
    alone = ugr_at_observer(open_room.observers[0].position_m, (0, 1, 0), front,
                            background_luminance_cd_m2=30.0)
    assert after.ugr == pytest.approx(alone.ugr, abs=1e-12)
    # without shadows nothing is hidden: exactly the open room
    (no_shadows,) = walled.observer_glare(shadows=False)
    assert no_shadows.ugr == before.ugr and no_shadows.luminaires_hidden == 0
    assert before.as_dict()["luminaires_hidden"] == 0


def test_scene_observer_glare_in_an_open_room_is_unchanged_by_an_out_of_sight_mesh(tmp_path):
    open_room = load_scene(_room_with_wall(tmp_path, wall=False))
    (before,) = open_room.observer_glare()
    # a box behind the observer casts shadows but hides nothing in the field of view
    (tmp_path / "box.ply").write_bytes(trimesh.exchange.ply.export_ply(
        trimesh.creation.box(bounds=[(3.0, -3.0, 0.0), (5.0, -1.0, 1.0)])))
    path = tmp_path / "room.toml"
    path.write_text('[[mesh]]\nname = "cabinet"\nfile = "box.ply"\n' + path.read_text())
    (after,) = load_scene(path).observer_glare()
    assert after.ugr == before.ugr
    assert (after.luminaires_seen, after.luminaires_hidden) == (before.luminaires_seen, 0)


def test_an_observer_of_near_uplights_gets_no_negative_ugr(tmp_path):
    # panels sending 1 % of their light down (the rest up): the CIE 117 formula gives a
    # negative number at the eye; luxkit reports "< 10" (below the scale), in the JSON, the
    # terminal table and the compliance check against UGR_L (issue 22 item 1)
    g = np.arange(0.0, 181.0, 5.0)
    down = np.where(g < 90, 0.01 * np.cos(np.radians(g)), 0.0)
    up = np.where(g > 90, -np.cos(np.radians(g)), 0.0)
    meta = Metadata("ies", "LM-63-2002", opening=LuminousOpening("rectangular", 0.6, 0.6, 0.0))
    dist = Distribution.from_arrays([0.0], g, [1000.0 * (down + up)], meta=meta)
    luxkit.write(dist, tmp_path / "up.ies")
    scene = table_room_scene(tmp_path, "up.ies", 4, 8, 40.0)
    scene.write_text("requirement = { UGR_L = 19 }\n" + scene.read_text())  # before any table
    sc = load_scene(scene)
    raw = sc.observer_glare(sc.compute(interreflections=False))[0].ugr
    assert raw is not None and raw < 0  # the formula's own value
    res = CliRunner().invoke(app, ["illuminance", str(scene), "--json", "--direct-only"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert doc["observers"][0]["ugr"] == "< 10"
    (check,) = [c for c in doc["compliance"] if c["quantity"] == "UGR"]
    assert check["computed"] == "< 10" and check["passed"] is True
    res = CliRunner().invoke(app, ["illuminance", str(scene), "--direct-only"])
    assert res.exit_code == 0, res.output
    assert "< 10" in res.stdout and f"{raw:.1f}" not in res.stdout
