"""Issue 10, defect 8: scenes are sized before they are computed, outputs are streamed."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh
from typer.testing import CliRunner

import luxkit.surfaces as surfaces
from cli.main import app
from luxkit.distribution import Distribution
from luxkit.errors import InputError
from luxkit.formats.ies_writer import format_ies
from luxkit.scene import ResourceLimits, parse_scene
from luxkit.surfaces import (Grid, csv_bytes, mesh_output_bytes, subdivided_face_count,
                             write_points_csv, write_surfaces)

runner = CliRunner()


def iso(_path=None) -> Distribution:
    return Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[100.0] * 3])


def scene(text: str, folder: Path, **kw):
    return parse_scene(text, source="s.toml", base_dir=folder, reader=iso, **kw)


def floor_ply(folder: Path) -> Path:
    m = trimesh.Trimesh([[0, 0, 0], [4, 0, 0], [4, 2, 0], [0, 2, 0]], [[0, 1, 2], [0, 2, 3]],
                        process=False)
    p = folder / "floor.ply"
    p.write_bytes(trimesh.exchange.ply.export_ply(m))
    return p


LUM = '[[luminaire]]\nfile = "a.ies"\nposition = [1.0, 1.0, 3.0]\n'
GRID = ('[[surface]]\nname = "g"\n'
        'grid = {{ origin = [0, 0, 0], u = [{u}, 0, 0], v = [0, {v}, 0], spacing = {p} }}\n')


def test_the_issue_array_of_1e10_luminaires_is_refused_before_placing_them(tmp_path):
    text = ('[[luminaire]]\nfile = "a.ies"\nposition = [0, 0, 3]\n'
            'array = { count = [100000, 100000], spacing = [1, 1] }\n')
    with pytest.raises(InputError) as info:
        scene(text, tmp_path)
    msg = str(info.value)
    assert "10,000,000,000" in msg and "100,000 luminaires" in msg
    assert "--limit luminaires=N" in msg and "ResourceLimits(luminaires=N)" in msg


def test_a_small_array_obeys_a_lowered_limit_and_a_raised_one(tmp_path):
    text = LUM + "array = { count = [4, 4], spacing = [1, 1] }\n"
    with pytest.raises(InputError, match="16, above the limit of 10 luminaires"):
        scene(text, tmp_path, limits=ResourceLimits(luminaires=10))
    assert len(scene(text, tmp_path, limits=ResourceLimits(luminaires=16)).luminaires) == 16


def test_the_issue_max_edge_subdivision_is_refused_before_subdividing(tmp_path):
    floor_ply(tmp_path)
    text = ('[[mesh]]\nname = "floor"\nfile = "floor.ply"\n' + LUM
            + '[[surface]]\nname = "f"\nmesh = "floor"\nmax_edge = 0.0005\n')
    with pytest.raises(InputError) as info:
        scene(text, tmp_path)
    assert "mesh faces after subdivision to max_edge 0.0005 m" in str(info.value)
    assert "--limit faces=N" in str(info.value)


def test_subdivided_face_count_bounds_what_trimesh_makes():
    m = trimesh.Trimesh([[0, 0, 0], [4, 0, 0], [4, 2, 0], [0, 2, 0]], [[0, 1, 2], [0, 2, 3]],
                        process=False)
    for edge in (3.0, 0.7, 0.2, 0.05):
        _, faces = trimesh.remesh.subdivide_to_size(m.vertices, m.faces, max_edge=edge,
                                                    max_iter=20)
        estimate = subdivided_face_count(m, edge)
        assert len(faces) <= estimate <= 4 * len(faces)


def test_grid_points_are_counted_without_building_them(tmp_path):
    with pytest.raises(InputError, match=r"10,017,225, above the limit of 2,000,000 points"):
        scene(LUM + GRID.format(u=100, v=100, p=0.0316), tmp_path)
    sc = scene(LUM + GRID.format(u=4, v=2, p=0.5), tmp_path,
               limits=ResourceLimits(points=32))
    est = sc.estimate()
    assert (est.points, est.luminaires, est.pairs) == (32, 1, 32)


def test_pairs_are_checked_by_compute(tmp_path):
    sc = scene(LUM + "array = { count = [3, 1], spacing = [1, 1] }\n"
               + GRID.format(u=4, v=2, p=0.5), tmp_path)
    with pytest.raises(InputError, match=r"\(32 points x 3 luminaires\): 96, above the limit of 50 pairs"):
        sc.compute(limits=ResourceLimits(pairs=50))
    assert len(sc.compute().lux[0]) == 32


def test_output_estimates_bound_the_files_written(tmp_path):
    floor_ply(tmp_path)
    sc = scene('[[mesh]]\nname = "floor"\nfile = "floor.ply"\n' + LUM
               + GRID.format(u=4, v=2, p=0.25)
               + '[[surface]]\nname = "f"\nmesh = "floor"\nat = "vertices"\nmax_edge = 0.5\n',
               tmp_path)
    est = sc.estimate()
    res = sc.compute()
    write_points_csv(tmp_path / "e.csv", [(s.name, s.surface.points, s.surface.normals, e)
                                          for s, e in zip(res.surfaces, res.lux)])
    write_surfaces(tmp_path / "e.vtk", [s.surface for s in res.surfaces], res.lux)
    csv_size = (tmp_path / "e.csv").stat().st_size
    vtk_size = (tmp_path / "e.vtk").stat().st_size
    assert csv_size <= est.csv_bytes <= 4 * csv_size
    assert vtk_size <= est.mesh_bytes <= 4 * vtk_size
    with pytest.raises(InputError, match="bytes of the CSV output"):
        sc.check_resources(limits=ResourceLimits(output_bytes=csv_size // 2), csv=True)


def test_cli_10m_point_grid_with_vtk_output_is_refused_before_computing(tmp_path):
    (tmp_path / "a.ies").write_text(format_ies(iso()))
    (tmp_path / "s.toml").write_text(LUM + GRID.format(u=100, v=100, p=0.0316))
    out = tmp_path / "x.vtk"
    res = runner.invoke(app, ["illuminance", str(tmp_path / "s.toml"), "--out", str(out)])
    assert res.exit_code == 1 and "above the limit of 2,000,000 points" in res.output
    res = runner.invoke(app, ["illuminance", str(tmp_path / "s.toml"), "--out", str(out),
                              "--limit", "points=2e7"])
    assert res.exit_code == 1 and "bytes of the mesh output" in res.output
    assert "--limit output_bytes=N" in res.output
    assert not out.exists()
    res = runner.invoke(app, ["illuminance", str(tmp_path / "s.toml"), "--limit", "points"])
    assert res.exit_code == 1 and "expected NAME=N" in res.output


def test_streamed_csv_and_vtk_do_not_depend_on_the_chunk_size(tmp_path, monkeypatch):
    g = Grid((0, 0, 0.8), (3, 0, 0), (0, 2, 0), spacing_m=0.1)
    lux = np.linspace(0.0, 500.0, len(g.points))
    blocks = [('desk "A" 100%', g.points, g.normals, lux)]
    write_points_csv(tmp_path / "whole.csv", blocks)
    write_surfaces(tmp_path / "whole.vtk", [g], [lux])
    monkeypatch.setattr(surfaces, "_CHUNK_ROWS", 7)
    write_points_csv(tmp_path / "chunked.csv", blocks)
    write_surfaces(tmp_path / "chunked.vtk", [g], [lux])
    assert (tmp_path / "whole.csv").read_bytes() == (tmp_path / "chunked.csv").read_bytes()
    assert (tmp_path / "whole.vtk").read_bytes() == (tmp_path / "chunked.vtk").read_bytes()
    rows = (tmp_path / "whole.csv").read_text().splitlines()
    assert len(rows) == 1 + len(lux)
    x, y, z = g.points[-1]
    assert rows[-1] == f"{x:.9g},{y:.9g},{z:.9g},0,0,1,500,\"desk 'A' 100%\""
    assert csv_bytes(len(lux), 'desk "A" 100%') >= (tmp_path / "whole.csv").stat().st_size
    assert mesh_output_bytes(31 * 21, 2 * 600) >= (tmp_path / "whole.vtk").stat().st_size


def test_limits_from_strings():
    lim = ResourceLimits.from_strings(["points=5e6", "output-bytes=100"])
    assert (lim.points, lim.output_bytes, lim.pairs) == (5_000_000, 100,
                                                         ResourceLimits().pairs)
    for bad in ("points=0", "points=1.5", "nope=3", "points=inf", "points"):
        with pytest.raises(InputError, match="--limit"):
            ResourceLimits.from_strings([bad])
